#include "hyq/runtime/step_loop.hpp"

#include <spdlog/spdlog.h>

namespace hyq::runtime {

StepLoop::StepLoop(StatusBoard& status, spdlog::logger& log, double lockstep_wait_s, std::uint64_t period_ns)
    : status_(status),
      log_(log),
      lockstep_wait_(
          std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(lockstep_wait_s))),
      lockstep_wait_s_(lockstep_wait_s),
      period_ns_(period_ns),
      c_steps_(status.add_counter("steps")),
      c_waits_(status.add_counter("input_waits")),
      c_wait_timeouts_(status.add_counter("input_wait_timeouts")) {
  inputs_.reserve(8);
}

bool StepLoop::on_session(std::uint64_t session, std::uint64_t stamp, bool lockstep) {
  if (started_ && session == session_) return false;
  started_ = true;
  session_ = session;
  next_step_ = stamp;
  status_.set_session(session);
  for (StepInput* input : inputs_) {
    input->sync_lost_ = false;
    input->reset(session, stamp, lockstep);
  }
  return true;
}

bool StepLoop::step_due(std::uint64_t stamp) {
  if (stamp < next_step_) return false;
  next_step_ = stamp + period_ns_;
  return true;
}

void StepLoop::stepped(std::uint64_t stamp, std::uint64_t wall_start_ns) {
  status_.increment(c_steps_);
  status_.record_step(stamp, static_cast<double>(wall_ns() - wall_start_ns) * 1e-3);
}

void StepLoop::take(std::uint64_t stamp) {
  for (StepInput* input : inputs_)
    if (input->take(stamp)) input->sync_lost_ = false;
}

void StepLoop::wait_due(std::uint64_t stamp, bool lockstep) {
  if (!lockstep) return;
  const auto deadline = std::chrono::steady_clock::now() + lockstep_wait_;
  for (StepInput* input : inputs_) {
    if (input->sync_lost_ || input->ready(stamp)) continue;
    status_.increment(c_waits_);
    if (input->wait(stamp, deadline)) continue;
    input->sync_lost_ = true;
    status_.increment(c_wait_timeouts_);
    log_.warn(
        "t = {:.3f} s: the {} of this step did not come within {:.3f} s; not waiting for it again until one comes",
        stamp * 1e-9, input->what(), lockstep_wait_s_);
  }
}

}  // namespace hyq::runtime
