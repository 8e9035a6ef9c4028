#include "hyq/balancer/balance_cycle.hpp"

#include <cmath>

#include "hyq/model/configuration.hpp"

namespace hyq::balancer {

const model::JointVector& JointRateFilter::update(std::uint64_t stamp_ns, const model::JointVector& qd, bool restart) {
  constexpr std::uint64_t kMaxGapNs = 50'000'000;
  if (cutoff_hz_ <= 0 || restart || !started_ || stamp_ns <= last_stamp_ || stamp_ns - last_stamp_ > kMaxGapNs) {
    stage1_ = stage2_ = qd;
    started_ = true;
  } else {
    const double dt = static_cast<double>(stamp_ns - last_stamp_) * 1e-9;
    const double alpha = 1.0 - std::exp(-2.0 * M_PI * cutoff_hz_ * dt);
    stage1_ += alpha * (qd - stage1_);
    stage2_ += alpha * (stage1_ - stage2_);
  }
  last_stamp_ = stamp_ns;
  return stage2_;
}

BalanceCycle::BalanceCycle(const model::Model& model, const BalancerParams& params, std::uint64_t period_ns)
    : model_(model), balancer_(model, params), period_ns_(period_ns), data_(model) {
  const BalancerParams& bp = balancer_.params();
  for (int leg = 0; leg < 4; ++leg) {
    kp_full_.segment<3>(3 * leg) = bp.kp_stance;
    kd_full_.segment<3>(3 * leg) = bp.kd_stance;
  }
}

void BalanceCycle::reset() {
  mode_ = CycleMode::idle;
  published_balance_ = false;
}

void BalanceCycle::set_mode(CycleMode mode, std::optional<StancePair> pair, BalancerVerdict verdict, bool usable) {
  const bool balance_family =
      mode == CycleMode::balance || mode == CycleMode::lift_off || mode == CycleMode::touch_down;
  cycle_.mode_changed = mode != mode_ || (balance_family && pair != last_pair_) ||
                        (mode == CycleMode::refused && verdict != last_verdict_) ||
                        (mode == CycleMode::full_stance && usable != last_usable_);
  mode_ = mode;
  last_pair_ = pair;
  last_verdict_ = verdict;
  last_usable_ = usable;
  cycle_.mode = mode;
}

const CycleOutput& BalanceCycle::step(std::uint64_t stamp_ns, const model::JointVector& q, const model::JointVector& qd,
                                      const CycleBaseState& base, const CycleCommand& command) {
  CycleOutput& c = cycle_;
  c.mode_changed = false;
  c.base_state_usable = base.usable;
  const bool balance_commanded = command.present && command.pair.has_value();
  if (balance_commanded && !base.usable && published_balance_) {
    c.repeat_last = true;
    return c;
  }
  c.repeat_last = false;
  const bool balance = base.usable && balance_commanded;
  c.balancing = balance;
  c.balancer = nullptr;
  c.stance = {true, true, true, true};
  c.qd_des.setZero();
  c.kp = kp_full_;
  c.kd = kd_full_;
  c.pair.reset();
  c.verdict = BalancerVerdict::Ok;
  const Eigen::Quaterniond orientation = base.usable ? base.orientation : Eigen::Quaterniond::Identity();
  if (balance) {
    in_.base_position = base.position;
    in_.base_orientation = orientation;
    in_.base_linear_velocity = base.linear_velocity;
    in_.base_angular_velocity = base.angular_velocity;
    in_.q = q;
    in_.qd = qd;
    in_.stance = *command.pair;
    const model::StanceSet on_line = stance_set(in_.stance);
    in_.other_feet_loaded = false;
    for (std::size_t f = 0; f < 4; ++f) in_.other_feet_loaded |= base.contact[f] && !on_line[f];
    in_.y_h_reference = command.preview;
    in_.y_m_ref = command.y_m_ref;
    in_.yd_m_ref = command.yd_m_ref;
    in_.ydd_m_ff = command.ydd_m_ff;
    // the observer restarts after a pause longer than a few periods
    in_.dt_s =
        last_balance_stamp_ && stamp_ns > *last_balance_stamp_ && stamp_ns - *last_balance_stamp_ <= 3 * period_ns_
            ? static_cast<double>(stamp_ns - *last_balance_stamp_) * 1e-9
            : 0.0;
    last_balance_stamp_ = stamp_ns;
    const BalancerVerdict verdict = balancer_.step(in_, out_);
    c.balancer = &out_;
    c.q_des = out_.q_vip;
    c.qd_des = out_.qd_vip;
    c.tau_ff = out_.tau_ff;
    c.kp = out_.kp;
    c.kd = out_.kd;
    c.stance = stance_set(in_.stance);
    c.pair = in_.stance;
    c.verdict = verdict;
    if (verdict == BalancerVerdict::Ok) {
      const CycleMode m = command.phase == MotionPhase::lift_off     ? CycleMode::lift_off
                          : command.phase == MotionPhase::touch_down ? CycleMode::touch_down
                                                                     : CycleMode::balance;
      set_mode(m, c.pair, verdict, base.usable);
    } else {
      set_mode(CycleMode::refused, c.pair, verdict, base.usable);
    }
  } else {
    // full stance: hold the posture of the entry into it, weight on four feet
    if (mode_ != CycleMode::full_stance) q_hold_ = q;
    c.q_des = q_hold_;
    model::compute_gravity_compensation(
        model_, data_, model::make_configuration(Eigen::Vector3d::Zero(), orientation, c.q_des), c.stance, gc_);
    c.tau_ff = gc_.tau;
    set_mode(CycleMode::full_stance, std::nullopt, BalancerVerdict::Ok, base.usable);
  }
  c.valid = balance && c.mode != CycleMode::refused;
  published_balance_ = balance;
  return c;
}

std::string describe(const CycleOutput& out) {
  switch (out.mode) {
    case CycleMode::idle:
      return "idle";
    case CycleMode::full_stance:
      return out.base_state_usable ? "full stance" : "full stance (no converged base state yet)";
    case CycleMode::refused:
      return std::string("refused: ") + to_string(out.verdict);
    case CycleMode::lift_off:
      return std::string("lifting off, balancing on ") + to_string(*out.pair);
    case CycleMode::touch_down:
      return std::string("touching down, balancing on ") + to_string(*out.pair);
    case CycleMode::balance:
      return std::string("balancing on ") + to_string(*out.pair);
  }
  return "";
}

}  // namespace hyq::balancer
