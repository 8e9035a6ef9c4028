#pragma once
// The simulated robot as the controllers meet it: the physics (SimWorld),
// the sensors and actuators between it and them (robot_io.hpp), the torque
// commands on their way to the joints, the low-level watchdog and the pushes
// of a scenario. Plain C++: no DDS, no clock; the process around it decides
// when a step is taken and publishes what it measures.
//
// Every seeded draw comes from the one NoiseSource the backend owns, in a
// fixed order (the torque sensors' offsets at construction, then per state
// the encoders, the torque sensors and the IMU), so a seed is a robot.
#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hyq/sim/robot_io.hpp"
#include "hyq/sim/sim_world.hpp"

namespace hyq::sim {

struct BackendParams {
  SimParams sim;
  ImuParams imu;
  EncoderParams encoders;
  TorqueSensorParams torque_sensors;
  ActuatorParams actuators;
  // The command answering the state stamped s drives the steps from
  // s + delay on (lockstep; 0 in real time, where the transport is the delay).
  int command_delay_steps = 0;
  // No command younger than this (robot time) at a step: joint damping only,
  // as the robot's low-level controller does.
  std::uint64_t watchdog_ns = 10'000'000;
  double watchdog_damping = 40.0;  // N m s/rad
};

// What the robot's sensors report of the current state.
struct Measurement {
  Eigen::VectorXd q, qd, tau;  // encoders (angles, rates) and joint torque sensing
  ImuReading imu;
};

// A push on one body over a window of robot time.
struct Push {
  int body = -1;
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  std::uint64_t start_ns = 0, end_ns = 0;
};

class SimBackend {
 public:
  // What a step changed about the watchdog.
  enum class Watchdog { unchanged, tripped, resumed };
  static constexpr std::size_t kMaxPushes = 64;  // a scenario's force ramp is sent ahead, one push per level

  // robot: the simulated robot (a model error already applied with `noise`);
  // throws std::invalid_argument for parameters the sensors or actuators refuse.
  SimBackend(RobotDescription robot, const BackendParams& params, NoiseSource noise);

  // A new start from `posture`: the world, the encoders' history, the
  // actuators' lag and the pushes; commands already received stay.
  void reset(const Posture& posture);
  // The command answering the state stamped stamp_ns (stamps must not decrease).
  void command(std::uint64_t stamp_ns, const Eigen::VectorXd& tau);
  // A push from start_ns (0: now) for duration_ns; false (nothing applied)
  // for an unknown link or a non-finite wrench. Expired pushes go first; a
  // full list drops its oldest.
  bool push(const std::string& link, const Eigen::Vector3d& force, const Eigen::Vector3d& torque,
            std::uint64_t start_ns, std::uint64_t duration_ns);
  // One control period from time_ns(): the due command or, when the watchdog
  // has tripped, damping; the active pushes.
  Watchdog step();
  // The sensors' reading of the current state (draws their noise: once per state).
  const Measurement& measure();

  const WorldState& truth() const { return world_.state(); }
  const SimWorld& world() const { return world_; }
  std::uint64_t time_ns() const { return t_ns_; }
  std::uint64_t period_ns() const { return dt_ns_; }
  bool damping() const { return damping_; }
  int command_delay_steps() const { return commands_.delay_steps(); }
  const std::vector<Push>& pushes() const { return pushes_; }
  const ImuParams& imu_params() const { return params_.imu; }

  std::uint64_t steps() const { return steps_; }
  std::uint64_t watchdog_trips() const { return watchdog_trips_; }
  // The longest robot time a step was driven by a command older than the
  // previous state's (0 while every step had its fresh command).
  std::uint64_t longest_command_gap_ns() const { return longest_gap_ns_; }

 private:
  BackendParams params_;
  SimWorld world_;
  NoiseSource noise_;
  ImuModel imu_;
  EncoderModel encoders_;
  TorqueSensorModel torque_sensors_;
  ActuatorModel actuators_;
  CommandDelayLine commands_;
  std::uint64_t dt_ns_, arrival_delay_ns_;
  std::uint64_t t_ns_ = 0;
  bool damping_ = true;  // until the first command
  Eigen::VectorXd tau_wanted_, tau_applied_;
  Measurement measurement_;
  std::vector<Push> pushes_;
  std::uint64_t steps_ = 0, watchdog_trips_ = 0, longest_gap_ns_ = 0;
};

}  // namespace hyq::sim
