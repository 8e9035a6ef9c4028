// hyq::joint_impedance::JointImpedance: the law against hand computation,
// limits, reference checks and the sources over time.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "hyq/joint_impedance/joint_impedance.hpp"

namespace ji = hyq::joint_impedance;
using ji::JointImpedance;
using ji::Reference;
using ji::Source;
using ji::Vec12;
using ji::Verdict;

namespace {

constexpr std::uint64_t kMs = 1'000'000;
constexpr std::uint64_t kSession = 77;

Vec12 vec12(std::initializer_list<double> v) {
  Vec12 out;
  int i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

// HyQ's limits (config/robot/hyq.urdf) and home posture.
ji::Params hyq_params() {
  ji::Params p;
  const double haa_lo = -1.2217304763960306, haa_hi = 0.4363323129985824;
  const double fhfe_lo = -0.8726646259971648, fhfe_hi = 1.2217304763960306;
  const double fkfe_lo = -2.443460952792061, fkfe_hi = -0.3490658503988659;
  p.limits.lower = vec12({haa_lo, fhfe_lo, fkfe_lo, haa_lo, fhfe_lo, fkfe_lo,  //
                          haa_lo, -fhfe_hi, -fkfe_hi, haa_lo, -fhfe_hi, -fkfe_hi});
  p.limits.upper = vec12({haa_hi, fhfe_hi, fkfe_hi, haa_hi, fhfe_hi, fkfe_hi,  //
                          haa_hi, -fhfe_lo, -fkfe_lo, haa_hi, -fhfe_lo, -fkfe_lo});
  p.limits.effort = Vec12::Constant(150.0);
  p.q_stand = vec12({-0.2, 0.75, -1.5, -0.2, 0.75, -1.5, -0.2, -0.75, 1.5, -0.2, -0.75, 1.5});
  p.kp_default = Vec12::Constant(400.0);
  p.kd_default = Vec12::Constant(12.0);
  return p;  // kp_max 2000, kd_max 200, margin 0.1, stale 20 ms, fallback 500 ms, ramp 1 s
}

// A valid reference near the home posture.
Reference good_reference(std::uint64_t stamp_ns, std::uint64_t session = kSession) {
  Reference r;
  r.stamp_ns = stamp_ns;
  r.session_id = session;
  const ji::Params p = hyq_params();
  for (int i = 0; i < 12; ++i) {
    r.q_des[i] = p.q_stand[i] + 0.01 * (i + 1);
    r.qd_des[i] = 0.1 * (i % 3) - 0.1;
    r.tau_ff[i] = 2.0 * i - 10.0;
    r.kp[i] = 100.0 + 10.0 * i;
    r.kd[i] = 2.0 + 0.5 * i;
  }
  return r;
}

// tau_i = kp (q_des - q) + kd (qd_des - qd) + ff, one joint, by hand.
double law(double kp, double q_des, double q, double kd, double qd_des, double qd, double ff) {
  return kp * (q_des - q) + kd * (qd_des - qd) + ff;
}

}  // namespace

// ---- the law -----------------------------------------------------------------

TEST(JointImpedanceLaw, MatchesHandComputation) {
  const ji::Params p = hyq_params();
  JointImpedance c(p);
  Reference r = good_reference(0);
  // joint 0 by hand: kp 100, kd 2, q_des -0.19, q -0.3, qd_des -0.1, qd 0.5, ff -10:
  // 100 * 0.11 + 2 * (-0.6) - 10 = -0.2
  ASSERT_EQ(c.offer(r, 0, kSession), Verdict::ok);
  Vec12 q = p.q_stand, qd = Vec12::Zero();
  q[0] = -0.3;
  qd[0] = 0.5;
  for (int i = 1; i < 12; ++i) {
    q[i] = p.q_stand[i] - 0.02;
    qd[i] = 0.05 * i;
  }
  const Vec12& tau = c.step(1 * kMs, kSession, q, qd);
  EXPECT_EQ(c.source(), Source::reference);
  EXPECT_NEAR(tau[0], -0.2, 1e-12);
  for (int i = 0; i < 12; ++i)
    EXPECT_NEAR(tau[i], law(r.kp[i], r.q_des[i], q[i], r.kd[i], r.qd_des[i], qd[i], r.tau_ff[i]), 1e-12) << i;
}

TEST(JointImpedanceLaw, StandingPostureUsesDefaultGainsAndGravity) {
  const ji::Params p = hyq_params();
  JointImpedance c(p);
  Vec12 q = p.q_stand, qd = Vec12::Zero(), g = Vec12::Constant(3.0);
  q[4] = 0.70;  // 0.05 below q_stand
  qd[4] = -0.5;
  const Vec12& tau = c.step(0, kSession, q, qd, g);
  EXPECT_EQ(c.source(), Source::standing);
  EXPECT_FALSE(c.has_reference());
  EXPECT_NEAR(tau[4], 400 * 0.05 + 12 * 0.5 + 3.0, 1e-9);  // 29
  EXPECT_NEAR(tau[0], 3.0, 1e-12);
}

TEST(JointImpedanceLaw, TorqueIsClampedToTheEffortLimit) {
  const ji::Params p = hyq_params();
  JointImpedance c(p);
  Reference r = good_reference(0);
  r.kp = Vec12::Constant(2000.0);
  r.tau_ff = Vec12::Constant(0.0);
  r.qd_des.setZero();
  r.kd.setZero();
  r.q_des = p.q_stand;
  ASSERT_EQ(c.offer(r, 0, kSession), Verdict::ok);
  Vec12 q = p.q_stand;
  q[1] -= 0.2;   // wants +400 N m
  q[2] += 0.2;   // wants -400 N m
  q[3] -= 0.05;  // wants +100 N m: inside the limit
  const Vec12& tau = c.step(0, kSession, q, Vec12::Zero());
  EXPECT_DOUBLE_EQ(tau[1], 150.0);
  EXPECT_DOUBLE_EQ(tau[2], -150.0);
  EXPECT_NEAR(tau[3], 100.0, 1e-9);
}

TEST(JointImpedanceLaw, FeedforwardPlusGravityIsClampedToo) {
  const ji::Params p = hyq_params();
  JointImpedance c(p);
  const Vec12 g = Vec12::Constant(-200.0);
  const Vec12& tau = c.step(0, kSession, p.q_stand, Vec12::Zero(), g);
  for (int i = 0; i < 12; ++i) EXPECT_DOUBLE_EQ(tau[i], -150.0) << i;
}

TEST(JointImpedanceLaw, DesiredPositionIsClampedIntoTheLimits) {
  const ji::Params p = hyq_params();
  JointImpedance c(p);
  Reference r = good_reference(0);
  r.q_des[0] = p.limits.upper[0] + 0.05;  // accepted (within the margin), then clamped
  r.q_des[1] = p.limits.lower[1] - 0.05;
  ASSERT_EQ(c.offer(r, 0, kSession), Verdict::ok);
  Vec12 q = p.q_stand, qd = Vec12::Zero();
  q[0] = p.limits.upper[0] - 0.1;
  q[1] = p.limits.lower[1] + 0.1;
  const Vec12& tau = c.step(0, kSession, q, qd);
  EXPECT_NEAR(tau[0], r.kp[0] * 0.1 + r.kd[0] * r.qd_des[0] + r.tau_ff[0], 1e-9);
  EXPECT_NEAR(tau[1], r.kp[1] * -0.1 + r.kd[1] * r.qd_des[1] + r.tau_ff[1], 1e-9);
}

TEST(JointImpedanceLaw, PastTheUpperLimitNeverPushesFurtherOut) {
  const ji::Params p = hyq_params();
  JointImpedance c(p);
  Reference r = good_reference(0);
  r.q_des[5] = p.limits.upper[5];
  r.tau_ff[5] = 100.0;  // pushes outwards
  r.qd_des[5] = 1.0;    // so does the damping term
  ASSERT_EQ(c.offer(r, 0, kSession), Verdict::ok);
  Vec12 q = p.q_stand;
  q[5] = p.limits.upper[5] + 0.01;
  EXPECT_LE(c.step(0, kSession, q, Vec12::Zero())[5], 0.0);
  q[5] = p.limits.upper[5];  // exactly at the limit
  EXPECT_LE(c.step(0, kSession, q, Vec12::Zero())[5], 0.0);
}

TEST(JointImpedanceLaw, PastTheLowerLimitNeverPushesFurtherOut) {
  const ji::Params p = hyq_params();
  JointImpedance c(p);
  Reference r = good_reference(0);
  r.q_des[7] = p.limits.lower[7];
  r.tau_ff[7] = -100.0;
  ASSERT_EQ(c.offer(r, 0, kSession), Verdict::ok);
  Vec12 q = p.q_stand;
  q[7] = p.limits.lower[7] - 0.02;
  EXPECT_GE(c.step(0, kSession, q, Vec12::Zero())[7], 0.0);
}

TEST(JointImpedanceLaw, PastALimitStillPullsBackIn) {
  const ji::Params p = hyq_params();
  JointImpedance c(p);
  Reference r = good_reference(0);
  r.q_des[0] = p.limits.upper[0] - 0.1;
  r.kp[0] = 100.0;
  r.kd[0] = 0.0;
  r.tau_ff[0] = 0.0;
  ASSERT_EQ(c.offer(r, 0, kSession), Verdict::ok);
  Vec12 q = p.q_stand;
  q[0] = p.limits.upper[0] + 0.01;  // past the limit, the reference is inside: pull back in full
  const double tau = c.step(0, kSession, q, Vec12::Zero())[0];
  EXPECT_NEAR(tau, -11.0, 1e-9);  // 100 * (-0.1 - 0.01)
}

// ---- check() -----------------------------------------------------------------

TEST(JointImpedanceCheck, GoodReferenceIsOk) {
  JointImpedance c(hyq_params());
  EXPECT_EQ(c.check(good_reference(100 * kMs), 100 * kMs, kSession), Verdict::ok);
}

TEST(JointImpedanceCheck, NaNOrInfInAnyFieldIsNotFinite) {
  JointImpedance c(hyq_params());
  Vec12 Reference::*fields[] = {&Reference::q_des, &Reference::qd_des, &Reference::tau_ff, &Reference::kp,
                                &Reference::kd};
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (std::size_t f = 0; f < std::size(fields); ++f)
    for (double b : bad)
      for (int j : {0, 11}) {
        Reference r = good_reference(0);
        (r.*fields[f])[j] = b;
        EXPECT_EQ(c.check(r, 0, kSession), Verdict::not_finite) << "field " << f << " joint " << j << " value " << b;
      }
}

TEST(JointImpedanceCheck, DesiredPositionBeyondLimitPlusMarginIsOutOfRange) {
  const ji::Params p = hyq_params();
  JointImpedance c(p);
  Reference r = good_reference(0);
  r.q_des[2] = p.limits.upper[2] + 0.09;
  EXPECT_EQ(c.check(r, 0, kSession), Verdict::ok);
  r.q_des[2] = p.limits.upper[2] + 0.11;
  EXPECT_EQ(c.check(r, 0, kSession), Verdict::out_of_range);
  r = good_reference(0);
  r.q_des[9] = p.limits.lower[9] - 0.11;
  EXPECT_EQ(c.check(r, 0, kSession), Verdict::out_of_range);
}

TEST(JointImpedanceCheck, NegativeOrTooLargeGainsAreOutOfRange) {
  JointImpedance c(hyq_params());
  auto with = [](Vec12 Reference::*field, int j, double v) {
    Reference r = good_reference(0);
    (r.*field)[j] = v;
    return r;
  };
  EXPECT_EQ(c.check(with(&Reference::kp, 3, -1.0), 0, kSession), Verdict::out_of_range);
  EXPECT_EQ(c.check(with(&Reference::kp, 3, 2000.5), 0, kSession), Verdict::out_of_range);
  EXPECT_EQ(c.check(with(&Reference::kp, 3, 2000.0), 0, kSession), Verdict::ok);
  EXPECT_EQ(c.check(with(&Reference::kd, 8, -0.1), 0, kSession), Verdict::out_of_range);
  EXPECT_EQ(c.check(with(&Reference::kd, 8, 200.5), 0, kSession), Verdict::out_of_range);
  EXPECT_EQ(c.check(with(&Reference::kp, 3, 0.0), 0, kSession), Verdict::ok);
}

TEST(JointImpedanceCheck, FeedforwardAboveEffortIsOutOfRange) {
  JointImpedance c(hyq_params());
  Reference r = good_reference(0);
  r.tau_ff[6] = 150.0;
  EXPECT_EQ(c.check(r, 0, kSession), Verdict::ok);
  r.tau_ff[6] = 150.5;
  EXPECT_EQ(c.check(r, 0, kSession), Verdict::out_of_range);
  r.tau_ff[6] = -150.5;
  EXPECT_EQ(c.check(r, 0, kSession), Verdict::out_of_range);
}

TEST(JointImpedanceCheck, OlderThanStaleAfterIsStale) {
  JointImpedance c(hyq_params());
  const std::uint64_t now = 1000 * kMs;
  EXPECT_EQ(c.check(good_reference(now - 20 * kMs), now, kSession), Verdict::ok);
  EXPECT_EQ(c.check(good_reference(now - 20 * kMs - 1), now, kSession), Verdict::stale);
}

TEST(JointImpedanceCheck, FromTheFutureIsStale) {
  JointImpedance c(hyq_params());
  EXPECT_EQ(c.check(good_reference(1000 * kMs + 1), 1000 * kMs, kSession), Verdict::stale);
}

TEST(JointImpedanceCheck, OtherSessionIsWrongSession) {
  JointImpedance c(hyq_params());
  EXPECT_EQ(c.check(good_reference(0, kSession + 1), 0, kSession), Verdict::wrong_session);
}

TEST(JointImpedanceOffer, KeepsOnlyOkReferences) {
  const ji::Params p = hyq_params();
  JointImpedance c(p);
  Reference bad = good_reference(0);
  bad.kp[0] = -5;
  EXPECT_EQ(c.offer(bad, 0, kSession), Verdict::out_of_range);
  EXPECT_FALSE(c.has_reference());

  const Reference good = good_reference(0);
  EXPECT_EQ(c.offer(good, 0, kSession), Verdict::ok);
  EXPECT_TRUE(c.has_reference());

  Reference nan = good_reference(1 * kMs);
  nan.q_des.setConstant(0.0);
  nan.q_des[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(c.offer(nan, 1 * kMs, kSession), Verdict::not_finite);
  // still driven by the good reference
  const Vec12& tau = c.step(1 * kMs, kSession, p.q_stand, Vec12::Zero());
  EXPECT_EQ(c.source(), Source::reference);
  EXPECT_NEAR(tau[1], law(good.kp[1], good.q_des[1], p.q_stand[1], good.kd[1], good.qd_des[1], 0, good.tau_ff[1]),
              1e-12);
}

// ---- sources over time -----------------------------------------------------------

TEST(JointImpedanceSources, StandingThenReferenceThenHoldThenFallback) {
  const ji::Params p = hyq_params();
  JointImpedance c(p);
  const Vec12 q = p.q_stand, qd = Vec12::Zero();
  const std::uint64_t t0 = 1000 * kMs;
  c.step(t0 - kMs, kSession, q, qd);
  EXPECT_EQ(c.source(), Source::standing);

  ASSERT_EQ(c.offer(good_reference(t0), t0, kSession), Verdict::ok);
  c.step(t0, kSession, q, qd);
  EXPECT_EQ(c.source(), Source::reference);
  c.step(t0 + 20 * kMs, kSession, q, qd);
  EXPECT_EQ(c.source(), Source::reference);
  c.step(t0 + 21 * kMs, kSession, q, qd);
  EXPECT_EQ(c.source(), Source::hold_last);
  c.step(t0 + 500 * kMs, kSession, q, qd);
  EXPECT_EQ(c.source(), Source::hold_last);
  c.step(t0 + 501 * kMs, kSession, q, qd);
  EXPECT_EQ(c.source(), Source::fallback_ramp);
}

TEST(JointImpedanceSources, HoldLastKeepsReferencePostureAndGainsWithGravity) {
  const ji::Params p = hyq_params();
  JointImpedance c(p);
  const Reference r = good_reference(0);
  ASSERT_EQ(c.offer(r, 0, kSession), Verdict::ok);
  Vec12 q = p.q_stand, qd = Vec12::Constant(0.2), g = Vec12::Constant(5.0);
  const Vec12& tau = c.step(100 * kMs, kSession, q, qd, g);
  ASSERT_EQ(c.source(), Source::hold_last);
  for (int i = 0; i < 12; ++i)  // no qd_des, no tau_ff: a hold of the posture, with gravity
    EXPECT_NEAR(tau[i], law(r.kp[i], r.q_des[i], q[i], r.kd[i], 0.0, qd[i], g[i]), 1e-12) << i;
}

TEST(JointImpedanceSources, FallbackRampIsASmoothstepToStanding) {
  const ji::Params p = hyq_params();
  JointImpedance c(p);
  const Reference r = good_reference(0);
  ASSERT_EQ(c.offer(r, 0, kSession), Verdict::ok);
  // a measured posture away from both, so tau shows q_des
  const Vec12 q = p.q_stand + Vec12::Constant(0.03), qd = Vec12::Zero();
  std::uint64_t start = 0;
  for (std::uint64_t t = 0; t <= 2500 * kMs; t += kMs) {  // 1 kHz, as the loop
    const Vec12& tau = c.step(t, kSession, q, qd);
    if (c.source() == Source::fallback_ramp && start == 0) start = t;
    if (start == 0) continue;
    const double s = (t - start) * 1e-9;  // ramp time, s (ramp 1 s)
    Vec12 expect_q_des;
    if (t == start + 250 * kMs)
      expect_q_des = r.q_des + 0.15625 * (p.q_stand - r.q_des);  // 3 (1/4)^2 - 2 (1/4)^3
    else if (t == start + 500 * kMs)
      expect_q_des = 0.5 * (r.q_des + p.q_stand);  // midpoint
    else if (t == start || t >= start + 1000 * kMs)
      expect_q_des = s == 0 ? r.q_des : p.q_stand;
    else
      continue;
    for (int i = 0; i < 12; ++i)  // default gains in the ramp
      EXPECT_NEAR(tau[i], 400.0 * (expect_q_des[i] - q[i]), 1e-9) << "joint " << i << " at ramp time " << s;
  }
  EXPECT_EQ(start, 501 * kMs);  // first step after fallback_after
  EXPECT_EQ(c.source(), Source::fallback_ramp);
}

TEST(JointImpedanceSources, NewReferenceEndsTheFallback) {
  const ji::Params p = hyq_params();
  JointImpedance c(p);
  ASSERT_EQ(c.offer(good_reference(0), 0, kSession), Verdict::ok);
  c.step(600 * kMs, kSession, p.q_stand, Vec12::Zero());
  ASSERT_EQ(c.source(), Source::fallback_ramp);
  ASSERT_EQ(c.offer(good_reference(601 * kMs), 601 * kMs, kSession), Verdict::ok);
  c.step(602 * kMs, kSession, p.q_stand, Vec12::Zero());
  EXPECT_EQ(c.source(), Source::reference);
}

TEST(JointImpedanceSources, SessionChangeForgetsReferenceAndHoldsMeasuredPosture) {
  const ji::Params p = hyq_params();
  JointImpedance c(p);
  ASSERT_EQ(c.offer(good_reference(0), 0, kSession), Verdict::ok);
  c.step(1 * kMs, kSession, p.q_stand, Vec12::Zero());
  ASSERT_EQ(c.source(), Source::reference);

  const std::uint64_t other = kSession + 1;
  const Vec12 q_swap = p.q_stand + Vec12::Constant(0.04);  // where the new robot is
  const Vec12 g = Vec12::Constant(1.5);
  const Vec12& tau0 = c.step(2 * kMs, other, q_swap, Vec12::Zero(), g);
  EXPECT_EQ(c.source(), Source::hold_measured);
  EXPECT_FALSE(c.has_reference());
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(tau0[i], 1.5, 1e-12) << i;  // holds where it is, plus gravity

  const Vec12 q_later = q_swap - Vec12::Constant(0.01);
  const Vec12& tau1 = c.step(3 * kMs, other, q_later, Vec12::Zero(), g);
  EXPECT_EQ(c.source(), Source::hold_measured);
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(tau1[i], 400.0 * 0.01 + 1.5, 1e-9) << i;  // back to q_swap

  // the old session's references are refused, the new one's accepted
  EXPECT_EQ(c.offer(good_reference(3 * kMs, kSession), 3 * kMs, other), Verdict::wrong_session);
  EXPECT_EQ(c.offer(good_reference(3 * kMs, other), 3 * kMs, other), Verdict::ok);
  c.step(4 * kMs, other, q_later, Vec12::Zero(), g);
  EXPECT_EQ(c.source(), Source::reference);
}

TEST(JointImpedanceSources, GravityIsAddedOnlyWhenNoReferenceDrives) {
  const ji::Params p = hyq_params();
  const Vec12 q = p.q_stand, qd = Vec12::Zero(), zero = Vec12::Zero(), g = Vec12::Constant(7.0);
  auto tau_diff = [&](std::uint64_t t, bool with_reference) {
    JointImpedance a(p), b(p);
    if (with_reference) {
      a.offer(good_reference(0), 0, kSession);
      b.offer(good_reference(0), 0, kSession);
    }
    const Vec12 d = a.step(t, kSession, q, qd, g) - b.step(t, kSession, q, qd, zero);
    return std::make_pair(a.source(), d);
  };
  const auto [src_ref, d_ref] = tau_diff(5 * kMs, true);
  EXPECT_EQ(src_ref, Source::reference);
  EXPECT_NEAR(d_ref.cwiseAbs().maxCoeff(), 0.0, 1e-12);  // the reference brings its own feedforward

  for (const auto& [t, with_ref, src] :
       {std::make_tuple(5 * kMs, false, Source::standing), std::make_tuple(100 * kMs, true, Source::hold_last),
        std::make_tuple(900 * kMs, true, Source::fallback_ramp)}) {
    const auto [s, d] = tau_diff(t, with_ref);
    EXPECT_EQ(s, src);
    EXPECT_NEAR((d - g).cwiseAbs().maxCoeff(), 0.0, 1e-12) << ji::to_string(s);
  }
}

// ReferenceSchedule: which reference applies to which joint state, and when
// one is due.
namespace {
hyq::joint_impedance::Reference stamped(std::uint64_t s) {
  hyq::joint_impedance::Reference r;
  r.stamp_ns = s;
  return r;
}
}  // namespace

TEST(ReferenceSchedule, AReferenceAppliesFromItsStampPlusTheDelay) {
  hyq::joint_impedance::ReferenceSchedule s(1'000'000, 4'000'000);
  hyq::joint_impedance::Reference out;
  s.push(stamped(8'000'000));
  EXPECT_FALSE(s.pop_due(8'000'000, out));  // arrived early: held back
  EXPECT_EQ(s.pending(), 1u);
  EXPECT_TRUE(s.pop_due(9'000'000, out));
  EXPECT_EQ(out.stamp_ns, 8'000'000u);
  EXPECT_FALSE(s.pop_due(9'000'000, out));
}

TEST(ReferenceSchedule, TheNextReferenceIsDueOnePeriodLater) {
  hyq::joint_impedance::ReferenceSchedule s(1'000'000, 4'000'000);
  EXPECT_FALSE(s.awaiting(50'000'000));  // nothing seen: nothing expected
  s.push(stamped(8'000'000));
  EXPECT_FALSE(s.awaiting(12'000'000));
  EXPECT_TRUE(s.awaiting(13'000'000));  // 12 ms + 1 ms delay
  EXPECT_EQ(s.expected_stamp(), 12'000'000u);
  s.push(stamped(12'000'000));
  EXPECT_FALSE(s.awaiting(13'000'000));
  s.reset();
  EXPECT_FALSE(s.awaiting(13'000'000));
  EXPECT_EQ(s.pending(), 0u);
}

TEST(ReferenceSchedule, AnAnnouncedFirstReferenceIsAwaitedBeforeAnyHasArrived) {
  hyq::joint_impedance::ReferenceSchedule s(1'000'000, 4'000'000);
  s.expect(0);                         // the producer answers the state at t = 0
  EXPECT_FALSE(s.awaiting(0));         // not due yet: the state at 0 goes on without it
  EXPECT_TRUE(s.awaiting(1'000'000));  // due at 0 + 1 ms delay
  EXPECT_EQ(s.expected_stamp(), 0u);
  s.push(stamped(0));
  EXPECT_FALSE(s.awaiting(4'000'000));
  EXPECT_TRUE(s.awaiting(5'000'000));  // then one per period, as after any arrival
  s.expect(0);                         // an announcement behind what arrived changes nothing
  EXPECT_EQ(s.expected_stamp(), 4'000'000u);
  s.reset();  // a new session: nothing expected until announced again
  EXPECT_FALSE(s.awaiting(50'000'000));
}

TEST(ReferenceSchedule, OrderIsKeptAndAFullQueueDropsTheOldest) {
  hyq::joint_impedance::ReferenceSchedule s(0, 1);
  for (std::uint64_t k = 1; k <= 10; ++k) EXPECT_EQ(s.push(stamped(k)), k <= 8);
  hyq::joint_impedance::Reference out;
  std::uint64_t expect = 3;
  while (s.pop_due(100, out)) EXPECT_EQ(out.stamp_ns, expect++);
  EXPECT_EQ(expect, 11u);
}
