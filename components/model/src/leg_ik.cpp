// Analytic leg inverse kinematics (derivation in leg_ik.hpp).
#include "hyq/model/leg_ik.hpp"

#include <cmath>
#include <sstream>

namespace hyq::model {

namespace {

constexpr double kPi = 3.14159265358979323846;

inline double wrap(double a) {
  // to (-pi, pi]
  if (a > kPi || a <= -kPi) a = std::remainder(a, 2.0 * kPi);
  return a;
}

inline bool inside(double x, double lo, double hi) { return x >= lo - 1e-12 && x <= hi + 1e-12; }

/// Steps 2-3 for a given q_haa (given with its cosine and sine).
LegIkResult solve_knee_and_hip(const Model::LegGeometry& g, const Eigen::Vector3d& t, double q1, double c1, double s1,
                               double knee_sign, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  LegIkResult r;
  r.q[0] = q1;
  const Eigen::Vector3d u(c1 * t.x() + s1 * t.y(), -s1 * t.x() + c1 * t.y(), t.z());  // Rz(-q1) t
  const Eigen::Vector3d sv = g.hfe.R.transpose() * (u - g.hfe.p);
  const double r2 = sv.x() * sv.x() + sv.y() * sv.y();
  double cg = (r2 - g.L1 * g.L1 - g.L2 * g.L2) / (2.0 * g.L1 * g.L2);
  if (cg > 1.0 + 1e-12 || cg < -1.0 - 1e-12) {
    r.status = IkStatus::Unreachable;
    return r;
  }
  cg = std::min(1.0, std::max(-1.0, cg));
  const double sgam = knee_sign * std::sqrt(std::max(0.0, 1.0 - cg * cg));
  const double gamma = std::atan2(sgam, cg);
  const double q3 = wrap(gamma - g.beta - g.phi2 + g.phi1);
  // w_xy = p_kfe_xy + L2 (cos, sin)(gamma + phi1): the foot in the upper-leg plane.
  const double cphi = g.kfe.p.x() / g.L1, sphi = g.kfe.p.y() / g.L1;  // (cos, sin) phi1
  const double wx = g.kfe.p.x() + g.L2 * (cphi * cg - sphi * sgam);
  const double wy = g.kfe.p.y() + g.L2 * (sphi * cg + cphi * sgam);
  // q_hfe rotates w onto sv: angle between them.
  const double q2 = std::atan2(wx * sv.y() - wy * sv.x(), wx * sv.x() + wy * sv.y());
  r.q[1] = q2;
  r.q[2] = q3;
  for (int k = 0; k < 3; ++k)
    if (!inside(r.q[k], lo[k], hi[k])) {
      r.status = IkStatus::OutOfLimits;
      r.joint = k;
      return r;
    }
  r.status = IkStatus::Ok;
  return r;
}

}  // namespace

const char* to_string(IkStatus status) {
  switch (status) {
    case IkStatus::Ok:
      return "ok";
    case IkStatus::Unreachable:
      return "foot target unreachable (outside the leg's workspace)";
    case IkStatus::OutOfLimits:
      return "foot target reachable only outside the joint limits";
    case IkStatus::NotSupported:
      return "leg geometry not supported by the analytic inverse kinematics";
    case IkStatus::InvalidInput:
      return "invalid input (NaN or Inf)";
  }
  return "unknown";
}

const char* LegIkResult::message() const { return to_string(status); }

std::string describe(const Model& model, Leg leg, const LegIkResult& r) {
  std::ostringstream os;
  os << "leg " << leg_name(leg) << ": " << to_string(r.status);
  if (r.status == IkStatus::OutOfLimits && r.joint >= 0) {
    const int j = joint_index(leg, static_cast<LegJoint>(r.joint));
    os << " (" << model.joint(j).name << " = " << r.q[r.joint] << " rad, limits [" << model.lower_limits()[j] << ", "
       << model.upper_limits()[j] << "])";
  }
  return os.str();
}

LegIkResult leg_inverse_kinematics(const Model& model, Leg leg, const Eigen::Vector3d& foot_base,
                                   const Eigen::Vector3d& q_current) {
  LegIkResult r;
  if (!foot_base.allFinite() || !q_current.allFinite()) {
    r.status = IkStatus::InvalidInput;
    return r;
  }
  const Model::LegGeometry& g = model.leg(leg);
  if (!g.ik_supported) {
    r.status = IkStatus::NotSupported;
    return r;
  }
  const int j0 = joint_index(leg, LegJoint::HAA);
  const Eigen::Vector3d lo = model.lower_limits().segment<3>(j0);
  const Eigen::Vector3d hi = model.upper_limits().segment<3>(j0);

  // Step 1: abduction angle.
  const Eigen::Vector3d t = g.haa.R.transpose() * (foot_base - g.haa.p);
  const double rho2 = t.x() * t.x() + t.y() * t.y();
  const double s2 = rho2 - g.d * g.d;
  if (!(s2 > 1e-18)) {
    r.status = IkStatus::Unreachable;
    return r;
  }
  const double s = std::sqrt(s2);
  // Candidate hip-frame foot directions u_xy = d e2 +- s e3; Rz(q1) u_xy = t_xy
  // gives cos/sin of q1 without trigonometry, |u_xy| = |t_xy| = rho.
  double cand[2], cand_c[2], cand_s[2];
  for (int c = 0; c < 2; ++c) {
    const double sg = c == 0 ? 1.0 : -1.0;
    const double ux = g.d * g.e2.x() - sg * s * g.e2.y();  // e3 = z x e2 = (-e2.y, e2.x)
    const double uy = g.d * g.e2.y() + sg * s * g.e2.x();
    cand_c[c] = (ux * t.x() + uy * t.y()) / rho2;
    cand_s[c] = (ux * t.y() - uy * t.x()) / rho2;
    cand[c] = std::atan2(cand_s[c], cand_c[c]);
  }
  // Prefer the candidate inside the HAA limits, then the one nearest the current angle.
  const bool in0 = inside(cand[0], lo[0], hi[0]), in1 = inside(cand[1], lo[0], hi[0]);
  const double d0 = std::abs(wrap(cand[0] - q_current[0])), d1 = std::abs(wrap(cand[1] - q_current[0]));
  const int first = ((in0 != in1) ? in0 : d0 <= d1) ? 0 : 1;

  // Knee branch of the current leg angles (limits' middle if the knee is straight).
  double gamma_cur = wrap(q_current[2] + g.beta + g.phi2 - g.phi1);
  if ((std::abs(gamma_cur) < 1e-9 || std::abs(std::abs(gamma_cur) - kPi) < 1e-9) && std::isfinite(lo[2] + hi[2]))
    gamma_cur = wrap(0.5 * (lo[2] + hi[2]) + g.beta + g.phi2 - g.phi1);
  const double knee_sign = gamma_cur >= 0.0 ? 1.0 : -1.0;

  const LegIkResult r0 = solve_knee_and_hip(g, t, cand[first], cand_c[first], cand_s[first], knee_sign, lo, hi);
  if (r0.ok()) return r0;
  const int second = 1 - first;
  const LegIkResult r1 = solve_knee_and_hip(g, t, cand[second], cand_c[second], cand_s[second], knee_sign, lo, hi);
  if (r1.ok()) return r1;
  return r0;
}

LegIkResult leg_inverse_kinematics(const Model& model, Leg leg, const Eigen::Vector3d& foot_base) {
  const int j0 = joint_index(leg, LegJoint::HAA);
  Eigen::Vector3d mid;
  for (int k = 0; k < 3; ++k) {
    const double lo = model.lower_limits()[j0 + k], hi = model.upper_limits()[j0 + k];
    mid[k] = std::isfinite(lo + hi) ? 0.5 * (lo + hi) : 0.0;
  }
  return leg_inverse_kinematics(model, leg, foot_base, mid);
}

}  // namespace hyq::model
