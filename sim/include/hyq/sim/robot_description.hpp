#pragma once
// The robot as the simulator needs it, read from the URDF (no hand-coded
// robot): rigid bodies (links joined by fixed joints merged), revolute
// joints with limits and damping, collision shapes, the feet.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace hyq::sim {

struct Shape {
  enum class Kind { box, cylinder, sphere } kind = Kind::box;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();             // box: x y z; cylinder: radius, length; sphere: radius
  Eigen::Isometry3d in_body = Eigen::Isometry3d::Identity();  // in the body's reference frame
  std::string link;                                           // URDF link it belongs to
  int foot = -1;                                              // index in RobotDescription::feet, or -1
};

struct Body {
  std::string name;       // reference link (child of the moving joint, or the root)
  int parent_joint = -1;  // index into joints, -1 for the floating base
  double mass = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      // in the reference frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the CoM, reference-frame axes
  std::vector<Shape> shapes;
};

struct Joint {
  std::string name;
  int parent_body = -1, child_body = -1;
  Eigen::Isometry3d origin_in_parent = Eigen::Isometry3d::Identity();  // joint frame in parent body frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();                     // in the joint frame
  double lower = 0, upper = 0, effort = 0, velocity = 0, damping = 0;
};

struct Foot {
  std::string link;
  int body = -1;
  Eigen::Vector3d centre_in_body = Eigen::Vector3d::Zero();
  double radius = 0;
};

struct RobotDescription {
  std::vector<Body> bodies;   // bodies[0] is the floating base
  std::vector<Joint> joints;  // in the order asked for (docs/architecture.md, "Topics")
  std::vector<Foot> feet;     // in the order asked for
  double total_mass = 0;
  std::vector<std::pair<std::string, int>> link_body;  // every URDF link and the body it is part of

  int body_of_link(const std::string& link) const {
    for (const auto& [name, b] : link_body)
      if (name == link) return b;
    return -1;
  }

  // Reads the URDF; joints and feet are ordered by the given names.
  // Throws std::runtime_error "<file>: <problem>" on any problem.
  static RobotDescription from_urdf_file(const std::string& path, const std::vector<std::string>& joint_order,
                                         const std::vector<std::string>& foot_links);

  // World pose of each body's reference frame for a base pose and joint angles.
  void forward_kinematics(const Eigen::Isometry3d& base, const Eigen::VectorXd& q,
                          std::vector<Eigen::Isometry3d>& body_poses) const;
};

}  // namespace hyq::sim
