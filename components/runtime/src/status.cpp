#include "hyq/runtime/status.hpp"

#include <hyq/msgs/Status.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace hyq::runtime {

const char* to_string(ProcessState s) {
  switch (s) {
    case ProcessState::starting:
      return "starting";
    case ProcessState::waiting:
      return "waiting";
    case ProcessState::running:
      return "running";
    case ProcessState::degraded:
      return "degraded";
    case ProcessState::stopping:
      return "stopping";
  }
  return "?";
}

StatusBoard::CounterId StatusBoard::add_counter(std::string name) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (n_counters_ == kMaxCounters) throw std::logic_error("too many status counters");
  names_[n_counters_] = std::move(name);
  return n_counters_++;
}

std::uint64_t StatusBoard::counter(std::string_view name) const {
  for (std::size_t i = 0; i < n_counters_; ++i)
    if (names_[i] == name) return counter(i);
  return 0;
}

void StatusBoard::set_state(ProcessState state, std::string_view detail) {
  std::lock_guard<std::mutex> lock(mutex_);
  state_ = state;
  const std::size_t n = std::min(detail.size(), detail_.size() - 1);
  if (n > 0) std::memcpy(detail_.data(), detail.data(), n);  // an empty view may hold no pointer
  detail_[n] = '\0';
}

ProcessState StatusBoard::state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_;
}

void StatusBoard::record_step(std::uint64_t stamp_ns, double exec_us) {
  std::lock_guard<std::mutex> lock(mutex_);
  loop_.add(stamp_ns, exec_us);
  stamp_ns_.store(stamp_ns, std::memory_order_relaxed);
}

void StatusBoard::fill(hyq::msg::Status& msg) const {
  std::lock_guard<std::mutex> lock(mutex_);
  msg.header().stamp_ns(stamp_ns_.load(std::memory_order_relaxed));
  msg.header().session_id(session_id_.load(std::memory_order_relaxed));
  msg.state(static_cast<std::uint8_t>(state_));
  msg.detail(detail_.data());
  msg.ownership_strength(strength_.load(std::memory_order_relaxed));
  msg.loop_count(loop_.count());
  msg.loop_period_mean_us(loop_.period_mean_us());
  msg.loop_period_max_us(loop_.period_max_us());
  msg.loop_jitter_std_us(loop_.jitter_std_us());
  msg.exec_time_mean_us(loop_.exec_mean_us());
  msg.exec_time_max_us(loop_.exec_max_us());
  msg.counters().resize(n_counters_);
  for (std::size_t i = 0; i < n_counters_; ++i) {
    msg.counters()[i].name(names_[i]);
    msg.counters()[i].value(counters_[i].load(std::memory_order_relaxed));
  }
}

}  // namespace hyq::runtime
