#pragma once
// hyq_motion_generator's configuration and messages: the motion's phases or
// the walk from its YAML, and the topics' messages to and from the library.
#include <hyq/msgs/BalancerState.h>
#include <hyq/msgs/BaseState.h>
#include <hyq/msgs/JointState.h>
#include <hyq/msgs/MotionCommand.h>

#include <vector>

#include "hyq/motion_generator/line_walk.hpp"
#include "hyq/motion_generator/motion_generator.hpp"
#include "hyq/runtime/config.hpp"

namespace hyq::motion_generator::io {

std::vector<Phase> read_phases(const hyq::runtime::Config& cfg);
LineWalkParams read_walk(const hyq::runtime::Config& cfg);

// The posture (trunk from the base state, joints from the joint state) and the feet.
void fill_posture(const hyq::msg::BaseState& bs, const hyq::msg::JointState& js, MotionInput& in);
// What the walk reads besides: contacts, CoM, twist, and the balancer's state.
void fill_walk_inputs(const hyq::msg::BaseState& bs, const hyq::msg::BalancerState& b, WalkInput& in);
// The command of an output (stamp and session are the caller's).
void fill_command(const MotionOutput& m, hyq::msg::MotionCommand& cmd);

}  // namespace hyq::motion_generator::io
