#pragma once
// hyq_balancer's configuration and messages: config/balancer.yaml into the
// balancer's parameters, and the topics' messages to and from BalanceCycle.
#include <hyq/msgs/BalancerState.h>
#include <hyq/msgs/BaseState.h>
#include <hyq/msgs/ImpedanceReference.h>
#include <hyq/msgs/MotionCommand.h>

#include <cstdint>

#include "hyq/balancer/balance_cycle.hpp"
#include "hyq/runtime/config.hpp"

namespace hyq::balancer::io {

BalancerParams read_params(const hyq::runtime::Config& cfg);

// The motion command as the input schedule keeps it.
struct Command {
  std::uint64_t stamp_ns = 0;
  std::uint64_t session_id = 0;
  std::uint8_t mode = hyq::msg::MOTION_FULL_STANCE;
  std::uint8_t stance_pair = hyq::msg::STANCE_NONE;
  PreviewWindow preview;
  MotionVector y_m_ref = MotionVector::Zero(), yd_m_ref = MotionVector::Zero(), ydd_m_ff = MotionVector::Zero();
};
// False for a malformed command (a stance pair or preview out of range, a non-finite value).
bool to_command(const hyq::msg::MotionCommand& m, Command& c);
CycleCommand to_cycle_command(const Command& c);
CycleBaseState to_base_state(const hyq::msg::BaseState& bs, bool usable);
void fill_reference(const CycleOutput& c, hyq::msg::ImpedanceReference& ref);
void fill_state(const CycleOutput& c, hyq::msg::BalancerState& state);

}  // namespace hyq::balancer::io
