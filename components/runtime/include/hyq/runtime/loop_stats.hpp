#pragma once
// Loop statistics of a data-driven process: the robot-time period between
// steps (mean, max, jitter = standard deviation) and the wall time spent in
// a step. Plain arithmetic, no allocation: safe in a 1 kHz loop.
#include <cmath>
#include <cstdint>

namespace hyq::runtime {

class LoopStats {
 public:
  // Call once per step with the step's robot stamp and its wall duration.
  void add(std::uint64_t stamp_ns, double exec_us) {
    if (has_last_ && stamp_ns > last_stamp_ns_) {
      const double period_us = static_cast<double>(stamp_ns - last_stamp_ns_) * 1e-3;
      ++n_periods_;
      const double delta = period_us - period_mean_us_;
      period_mean_us_ += delta / static_cast<double>(n_periods_);
      period_m2_ += delta * (period_us - period_mean_us_);  // Welford
      if (period_us > period_max_us_) period_max_us_ = period_us;
    }
    has_last_ = true;
    last_stamp_ns_ = stamp_ns;
    ++count_;
    exec_mean_us_ += (exec_us - exec_mean_us_) / static_cast<double>(count_);
    if (exec_us > exec_max_us_) exec_max_us_ = exec_us;
  }
  // Forget the previous stamp (e.g. after a reset of robot time).
  void restart_period() { has_last_ = false; }

  std::uint64_t count() const { return count_; }
  std::uint64_t last_stamp_ns() const { return last_stamp_ns_; }
  double period_mean_us() const { return period_mean_us_; }
  double period_max_us() const { return period_max_us_; }
  double jitter_std_us() const {
    return n_periods_ > 1 ? std::sqrt(period_m2_ / static_cast<double>(n_periods_ - 1)) : 0.0;
  }
  double exec_mean_us() const { return exec_mean_us_; }
  double exec_max_us() const { return exec_max_us_; }

 private:
  bool has_last_ = false;
  std::uint64_t last_stamp_ns_ = 0;
  std::uint64_t count_ = 0;
  std::uint64_t n_periods_ = 0;
  double period_mean_us_ = 0, period_m2_ = 0, period_max_us_ = 0;
  double exec_mean_us_ = 0, exec_max_us_ = 0;
};

}  // namespace hyq::runtime
