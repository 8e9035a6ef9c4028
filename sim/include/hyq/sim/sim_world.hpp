#pragma once
// The physics of hyq_sim: HyQ as an ODE articulated body built from its
// RobotDescription, in a world of flat ground or a narrow bridge over a pit.
// No DDS, no clock: step() advances one control period.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "hyq/sim/robot_description.hpp"

#include "hyq/sim/world.hpp"

namespace hyq::sim {

struct ContactParams {
  double mu = 1.0;    // Coulomb friction
  double kp = 1e6;    // contact stiffness, N/m
  double kd = 100.0;  // contact damping, N s/m
};

struct SimParams {
  double dt = 0.001;       // control period, s
  int substeps = 1;        // physics steps per control period
  bool quickstep = false;  // ODE's iterative solver instead of the exact LCP
  int quickstep_iterations = 50;
  ContactParams foot, leg, body;  // feet; lower legs; other links
  // Contacts between the robot's own bodies: those of different legs, and a
  // lower leg (with its foot) and the trunk. Not tested: the bodies of one
  // leg (their joint limits keep them apart), and the trunk with a hip
  // assembly or an upper leg (the URDF's simple hip cylinder overlaps the
  // trunk's box in ordinary postures: by 12 mm in the walk's in-line one; an
  // upper leg reaches the box only at its stops). Cylinder-cylinder contacts
  // (leg against leg) need ODE built with libccd: without it the simulator
  // refuses to start with self_collision on.
  bool self_collision = true;
  WorldParams world;
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};  // world frame, m/s^2
  std::string lower_leg_suffix = "_lowerleg";
};

struct Posture {
  Eigen::Vector3d base_position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond base_orientation = Eigen::Quaterniond::Identity();
  Eigen::VectorXd q;
};

// Four zero vectors (a default-constructed Eigen vector is left uninitialised).
inline std::array<Eigen::Vector3d, 4> zero_per_foot() {
  std::array<Eigen::Vector3d, 4> v;
  for (Eigen::Vector3d& x : v) x.setZero();
  return v;
}

// What the world knows after a step.
struct WorldState {
  Eigen::VectorXd q, qd;  // joint angles and rates
  Eigen::Vector3d base_position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond base_orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d base_linear_velocity = Eigen::Vector3d::Zero();       // world
  Eigen::Vector3d base_angular_velocity = Eigen::Vector3d::Zero();      // world
  Eigen::Vector3d base_linear_acceleration = Eigen::Vector3d::Zero();   // world, of the base origin
  Eigen::Vector3d base_angular_acceleration = Eigen::Vector3d::Zero();  // world, over the last step
  Eigen::Vector3d com = Eigen::Vector3d::Zero(), com_velocity = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, 4> feet = zero_per_foot();
  std::array<Eigen::Vector3d, 4> foot_force = zero_per_foot();  // ground force on each foot, world
  std::array<bool, 4> foot_contact{};
  bool non_foot_contact = false;
  std::uint32_t non_foot_contact_bodies = 0;  // bit i: body i
  std::uint32_t self_contact_bodies = 0;      // bit i: body i touches another body of the robot
};

class SimWorld {
 public:
  SimWorld(RobotDescription robot, const SimParams& params);
  ~SimWorld();
  SimWorld(const SimWorld&) = delete;
  SimWorld& operator=(const SimWorld&) = delete;

  // Places the robot at rest in the posture.
  void reset(const Posture& posture);
  // One control period with joint torques tau (N m, clamped to the URDF's
  // effort limits) plus the URDF's viscous damping; wrenches added with
  // add_wrench act during this period only.
  void step(const Eigen::VectorXd& tau);
  void add_wrench(int body, const Eigen::Vector3d& force, const Eigen::Vector3d& torque);

  const WorldState& state() const { return state_; }
  const RobotDescription& robot() const { return robot_; }
  const SimParams& params() const { return params_; }
  std::size_t num_joints() const { return robot_.joints.size(); }
  // Accelerations of the last step (for comparing with a model's forward dynamics).
  const Eigen::VectorXd& last_qdd() const { return qdd_; }

 private:
  struct Impl;
  struct Wrench {
    int body;
    Eigen::Vector3d force, torque, at;
  };
  void read_state();
  std::vector<Wrench> pending_;
  Eigen::VectorXd qd_before_;
  RobotDescription robot_;
  SimParams params_;
  std::unique_ptr<Impl> impl_;
  WorldState state_;
  Eigen::VectorXd qdd_;
};

}  // namespace hyq::sim
