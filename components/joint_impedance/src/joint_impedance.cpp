#include "hyq/joint_impedance/joint_impedance.hpp"

#include <algorithm>
#include <cmath>

namespace hyq::joint_impedance {

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::ok:
      return "ok";
    case Verdict::not_finite:
      return "not finite";
    case Verdict::out_of_range:
      return "out of range";
    case Verdict::stale:
      return "stale";
    case Verdict::wrong_session:
      return "wrong session";
  }
  return "?";
}

const char* to_string(Source s) {
  switch (s) {
    case Source::standing:
      return "standing posture";
    case Source::reference:
      return "reference";
    case Source::hold_last:
      return "holding the last reference";
    case Source::fallback_ramp:
      return "returning to the standing posture";
    case Source::hold_measured:
      return "holding the measured posture";
  }
  return "?";
}

JointImpedance::JointImpedance(const Params& params) : p_(params) {}

Verdict JointImpedance::check(const Reference& r, std::uint64_t now_ns, std::uint64_t session_id) const {
  if (!r.q_des.allFinite() || !r.qd_des.allFinite() || !r.tau_ff.allFinite() || !r.kp.allFinite() || !r.kd.allFinite())
    return Verdict::not_finite;
  if ((r.q_des.array() < p_.limits.lower.array() - p_.q_margin).any() ||
      (r.q_des.array() > p_.limits.upper.array() + p_.q_margin).any() ||
      (r.tau_ff.array().abs() > p_.limits.effort.array()).any() || (r.kp.array() < 0).any() ||
      (r.kp.array() > p_.kp_max).any() || (r.kd.array() < 0).any() || (r.kd.array() > p_.kd_max).any())
    return Verdict::out_of_range;
  if (r.session_id != session_id) return Verdict::wrong_session;
  if (r.stamp_ns > now_ns || now_ns - r.stamp_ns > p_.stale_after_ns) return Verdict::stale;
  return Verdict::ok;
}

Verdict JointImpedance::offer(const Reference& ref, std::uint64_t now_ns, std::uint64_t session_id) {
  const Verdict v = check(ref, now_ns, session_id);
  if (v == Verdict::ok) {
    ref_ = ref;
    has_ref_ = true;
    holding_measured_ = false;
    fallback_started_ = false;
  }
  return v;
}

const Vec12& JointImpedance::step(std::uint64_t stamp_ns, std::uint64_t session_id, const Vec12& q, const Vec12& qd,
                                  const Vec12& gravity_ff) {
  // A new backend session (a swapped robot): forget the reference and hold
  // where the robot is until a reference of the new session arrives.
  if (has_session_ && session_id != session_) {
    has_ref_ = false;
    holding_measured_ = true;
    hold_q_ = q;
    fallback_started_ = false;
  }
  has_session_ = true;
  session_ = session_id;

  Vec12 q_des, qd_des = Vec12::Zero(), ff, kp, kd;
  if (has_ref_ && stamp_ns >= ref_.stamp_ns && stamp_ns - ref_.stamp_ns <= p_.stale_after_ns) {
    source_ = Source::reference;
    q_des = ref_.q_des;
    qd_des = ref_.qd_des;
    ff = ref_.tau_ff;
    kp = ref_.kp;
    kd = ref_.kd;
  } else if (has_ref_ && stamp_ns - ref_.stamp_ns <= p_.fallback_after_ns) {
    source_ = Source::hold_last;  // a short gap: hold the last posture
    q_des = ref_.q_des;
    ff = gravity_ff;
    kp = ref_.kp;
    kd = ref_.kd;
  } else if (has_ref_) {
    // A long gap: bring the legs to the standing posture, smoothly.
    if (!fallback_started_) {
      fallback_started_ = true;
      fallback_start_ns_ = stamp_ns;
      fallback_from_ = ref_.q_des;
    }
    source_ = Source::fallback_ramp;
    const double s = std::clamp((stamp_ns - fallback_start_ns_) * 1e-9 / p_.fallback_ramp_s, 0.0, 1.0);
    const double w = s * s * (3 - 2 * s);  // smoothstep
    q_des = fallback_from_ + w * (p_.q_stand - fallback_from_);
    ff = gravity_ff;
    kp = p_.kp_default;
    kd = p_.kd_default;
  } else if (holding_measured_) {
    source_ = Source::hold_measured;
    q_des = hold_q_;
    ff = gravity_ff;
    kp = p_.kp_default;
    kd = p_.kd_default;
  } else {
    source_ = Source::standing;
    q_des = p_.q_stand;
    ff = gravity_ff;
    kp = p_.kp_default;
    kd = p_.kd_default;
  }
  q_des = q_des.cwiseMax(p_.limits.lower).cwiseMin(p_.limits.upper);
  tau_ = kp.cwiseProduct(q_des - q) + kd.cwiseProduct(qd_des - qd) + ff;
  for (int i = 0; i < 12; ++i) {
    // At or past a position limit, never push further out.
    if (q[i] >= p_.limits.upper[i] && tau_[i] > 0) tau_[i] = std::min(tau_[i], kp[i] * (p_.limits.upper[i] - q[i]));
    if (q[i] <= p_.limits.lower[i] && tau_[i] < 0) tau_[i] = std::max(tau_[i], kp[i] * (p_.limits.lower[i] - q[i]));
    tau_[i] = std::clamp(tau_[i], -p_.limits.effort[i], p_.limits.effort[i]);
  }
  return tau_;
}

}  // namespace hyq::joint_impedance
