#pragma once
// Named postures (config/robot/postures.yaml): HyQ's base pose and its 12
// joint angles. A key that takes a posture (a simulator's initial_posture, a
// joint impedance's standing_posture, a posture player's nominal_posture)
// takes either a name from that file or the posture itself. A bad name or a
// malformed posture is a ConfigError naming the file and the key.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "hyq/runtime/config.hpp"

namespace hyq::runtime {

struct Posture {
  Eigen::Vector3d base_position = Eigen::Vector3d::Zero();                ///< world [m]
  Eigen::Quaterniond base_orientation = Eigen::Quaterniond::Identity();   ///< base -> world
  Eigen::Matrix<double, 12, 1> q = Eigen::Matrix<double, 12, 1>::Zero();  ///< lf_haa ... rh_kfe [rad]
};

/// The postures file's path (config/robot/postures.yaml).
std::string postures_file();
/// The names the postures file defines, in its order.
std::vector<std::string> posture_names();
/// `key` as a posture: a name ("home"), a mapping {base_position,
/// base_orientation (w x y z, default level), q}, or a mapping with a `name`
/// whose fields replace that posture's ({name: home, base_position: [0, 0, 2]}).
Posture read_posture(const Config& cfg, const std::string& key);
/// `key` as joint angles: a posture's name (its q) or a list of 12 numbers.
Eigen::Matrix<double, 12, 1> read_joint_posture(const Config& cfg, const std::string& key);

}  // namespace hyq::runtime
