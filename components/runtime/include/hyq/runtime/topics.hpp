#pragma once
// The topics of the system (docs/architecture.md, "Topics") and the XML profile
// family each one uses (config/dds/hyq_qos.xml). Names only: QoS values live
// in the XML.
#include <array>
#include <string_view>

namespace hyq::runtime {

struct TopicInfo {
  std::string_view name;       // DDS topic name
  std::string_view type_name;  // fully qualified IDL type name
  std::string_view family;     // profile family: "<family>.writer", ".reader", ".record.reader"
};

namespace topic {
inline constexpr TopicInfo joint_state{"hyq/robot/joint_state", "hyq::msg::JointState", "robot"};
inline constexpr TopicInfo imu{"hyq/robot/imu", "hyq::msg::Imu", "robot"};
inline constexpr TopicInfo torque_command{"hyq/robot/torque_command", "hyq::msg::TorqueCommand", "command"};
inline constexpr TopicInfo base_state{"hyq/estimator/base_state", "hyq::msg::BaseState", "estimate"};
inline constexpr TopicInfo impedance_reference{"hyq/balancer/impedance_reference", "hyq::msg::ImpedanceReference",
                                               "control"};
inline constexpr TopicInfo balancer_state{"hyq/balancer/state", "hyq::msg::BalancerState", "control"};
inline constexpr TopicInfo motion_command{"hyq/motion/command", "hyq::msg::MotionCommand", "control"};
inline constexpr TopicInfo ground_truth{"hyq/sim/ground_truth", "hyq::msg::GroundTruth", "truth"};
inline constexpr TopicInfo disturbance{"hyq/sim/disturbance", "hyq::msg::Disturbance", "event"};
inline constexpr TopicInfo sim_control{"hyq/sim/control", "hyq::msg::SimControl", "event"};
inline constexpr TopicInfo status{"hyq/system/status", "hyq::msg::Status", "status"};
inline constexpr TopicInfo lockstep_progress{"hyq/system/lockstep_progress", "hyq::msg::LockstepProgress", "progress"};
}  // namespace topic

// The topics a trace records. Not hyq/system/lockstep_progress: it paces a
// lockstep backend (docs/lockstep.md) and says nothing about the robot.
inline constexpr std::array<TopicInfo, 11> kAllTopics{topic::joint_state,
                                                      topic::imu,
                                                      topic::torque_command,
                                                      topic::base_state,
                                                      topic::impedance_reference,
                                                      topic::balancer_state,
                                                      topic::motion_command,
                                                      topic::ground_truth,
                                                      topic::disturbance,
                                                      topic::sim_control,
                                                      topic::status};

}  // namespace hyq::runtime
