#pragma once
// The 1 kHz joint-impedance law of every joint:
//   tau = Kp (q_des - q) + Kd (qd_des - qd) + tau_ff,
// clamped to the URDF's torque limits and kept inside its position limits.
// Plain library: Eigen in, Eigen out; no DDS, no clock (stamps are inputs).
#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>

#include "hyq/runtime/input_schedule.hpp"

namespace hyq::joint_impedance {

using Vec12 = Eigen::Matrix<double, 12, 1>;

struct Limits {
  Vec12 lower, upper;  // position limits, rad
  Vec12 effort;        // torque limits, N m
};

struct Params {
  Limits limits;
  Vec12 q_stand;                                  // the standing posture held without a reference
  Vec12 kp_default, kd_default;                   // its gains
  double kp_max = 2000, kd_max = 200;             // references asking for more are rejected
  double q_margin = 0.1;                          // q_des may exceed a limit by this much (then clamped)
  std::uint64_t stale_after_ns = 20'000'000;      // 5 balancer periods
  std::uint64_t fallback_after_ns = 500'000'000;  // then bring the legs to the standing posture
  double fallback_ramp_s = 1.0;
};

struct Reference {
  std::uint64_t stamp_ns = 0;
  std::uint64_t session_id = 0;
  Vec12 q_des = Vec12::Zero(), qd_des = Vec12::Zero(), tau_ff = Vec12::Zero();
  Vec12 kp = Vec12::Zero(), kd = Vec12::Zero();
  std::array<bool, 4> stance{true, true, true, true};  // feet carrying the weight (gravity compensation)
};

// When a reference applies (a reference stamped s from the state s + delay
// on) and when the next one is due: hyq/runtime/input_schedule.hpp.
using ReferenceSchedule = runtime::InputSchedule<Reference>;

enum class Verdict { ok, not_finite, out_of_range, stale, wrong_session };
const char* to_string(Verdict v);

enum class Source { standing, reference, hold_last, fallback_ramp, hold_measured };
const char* to_string(Source s);

class JointImpedance {
 public:
  explicit JointImpedance(const Params& params);

  // Checks a reference against the current joint-state stamp and session.
  Verdict check(const Reference& ref, std::uint64_t now_ns, std::uint64_t session_id) const;
  // Offers a reference; it is kept only when check() says ok.
  Verdict offer(const Reference& ref, std::uint64_t now_ns, std::uint64_t session_id);

  // One step on a joint state (stamp, session, q, qd): the joint torques.
  // gravity_ff is added to the standing/hold postures (zero without a model).
  const Vec12& step(std::uint64_t stamp_ns, std::uint64_t session_id, const Vec12& q, const Vec12& qd,
                    const Vec12& gravity_ff = Vec12::Zero());

  Source source() const { return source_; }
  bool has_reference() const { return has_ref_; }
  const Vec12& tau() const { return tau_; }
  const Params& params() const { return p_; }

 private:
  Params p_;
  Reference ref_;
  bool has_ref_ = false;
  bool has_session_ = false;
  std::uint64_t session_ = 0;
  Vec12 hold_q_ = Vec12::Zero();  // measured posture held after a backend swap
  bool holding_measured_ = false;
  Vec12 fallback_from_ = Vec12::Zero();
  bool fallback_started_ = false;
  std::uint64_t fallback_start_ns_ = 0;
  Source source_ = Source::standing;
  Vec12 tau_ = Vec12::Zero();
};

}  // namespace hyq::joint_impedance
