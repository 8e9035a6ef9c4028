#pragma once
// Shared helpers of the hyq_estimator tests: the model, a run of the
// estimator over synthetic samples and its error statistics.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "synthetic_robot.hpp"

namespace esttest {

namespace hm = hyq::model;
namespace he = hyq::estimator;

inline const hm::Model& hyq_model() {
  static const hm::Model model = hm::Model::from_urdf_file(HYQ_TEST_URDF);
  return model;
}

inline constexpr double kDeg = 180.0 / M_PI;

/// Error statistics of a run, over the samples with t >= settle_s.
struct RunStats {
  double orientation_rms_deg = 0, tilt_rms_deg = 0, yaw_rms_deg = 0;
  double velocity_rms = 0, angular_velocity_rms = 0;
  double position_rms = 0, position_final_error = 0, height_final_error = 0;
  double com_rms = 0, com_velocity_rms = 0, com_max = 0;
  double feet_world_rms = 0;
  double first_converged_t = -1;
  int rejected = 0;
  bool converged_at_end = false;
  Eigen::Vector3d gyro_bias_final = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_final = Eigen::Vector3d::Zero();
};

/// Tilt error: the angle between the world vertical seen in the estimated
/// and in the true base frame (independent of yaw). Yaw error: the twist
/// about the world vertical of the world-frame error R_est R_true^T.
inline void tilt_yaw_error(const Eigen::Quaterniond& est, const Eigen::Quaterniond& truth, double& tilt, double& yaw) {
  const Eigen::Vector3d up_est = est.conjugate() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up_true = truth.conjugate() * Eigen::Vector3d::UnitZ();
  tilt = std::atan2(up_est.cross(up_true).norm(), up_est.dot(up_true));
  Eigen::Quaterniond e = est * truth.conjugate();
  if (e.w() < 0) e.coeffs() = -e.coeffs();
  yaw = std::abs(2.0 * std::atan2(e.z(), e.w()));
}

/// Steps est through samples; `each` (optional) sees every accepted output with its truth.
using SampleCheck = std::function<void(const he::EstimatorOutput&, const synth::Truth&)>;
inline RunStats run(he::Estimator& est, const std::vector<synth::Sample>& samples, double settle_s,
                    const SampleCheck& each = nullptr) {
  RunStats s;
  int n = 0;
  double so = 0, st = 0, sy = 0, sv = 0, sw = 0, sp = 0, sc = 0, scv = 0, sf = 0;
  for (const synth::Sample& smp : samples) {
    if (est.step(smp.input) != he::StepVerdict::Ok) {
      ++s.rejected;
      continue;
    }
    const he::EstimatorOutput& o = est.output();
    const synth::Truth& t = smp.truth;
    if (each) each(o, t);
    if (o.converged && s.first_converged_t < 0) s.first_converged_t = t.t;
    if (t.t < settle_s) continue;
    ++n;
    const double ang = synth::angle_between(o.orientation, t.orientation);
    double tilt, yaw;
    tilt_yaw_error(o.orientation, t.orientation, tilt, yaw);
    so += ang * ang;
    st += tilt * tilt;
    sy += yaw * yaw;
    sv += (o.linear_velocity - t.linear_velocity).squaredNorm();
    sw += (o.angular_velocity - t.angular_velocity).squaredNorm();
    sp += (o.position - t.position).squaredNorm();
    sc += (o.com_position - t.com).squaredNorm();
    s.com_max = std::max(s.com_max, (o.com_position - t.com).norm());
    scv += (o.com_velocity - t.com_velocity).squaredNorm();
    for (int i = 0; i < hm::kNumLegs; ++i) sf += (o.feet_position_world[i] - t.feet_world[i]).squaredNorm() / 4.0;
  }
  if (n > 0) {
    s.orientation_rms_deg = std::sqrt(so / n) * kDeg;
    s.tilt_rms_deg = std::sqrt(st / n) * kDeg;
    s.yaw_rms_deg = std::sqrt(sy / n) * kDeg;
    s.velocity_rms = std::sqrt(sv / n);
    s.angular_velocity_rms = std::sqrt(sw / n);
    s.position_rms = std::sqrt(sp / n);
    s.com_rms = std::sqrt(sc / n);
    s.com_velocity_rms = std::sqrt(scv / n);
    s.feet_world_rms = std::sqrt(sf / n);
  }
  const he::EstimatorOutput& o = est.output();
  s.position_final_error = (o.position - samples.back().truth.position).norm();
  s.height_final_error = std::abs(o.position.z() - samples.back().truth.position.z());
  s.converged_at_end = o.converged;
  s.gyro_bias_final = o.gyro_bias;
  s.accel_bias_final = o.accel_bias;
  return s;
}

inline std::ostream& operator<<(std::ostream& os, const RunStats& s) {
  os << "orientation rms " << s.orientation_rms_deg << " deg (tilt " << s.tilt_rms_deg << ", yaw " << s.yaw_rms_deg
     << "), velocity rms " << s.velocity_rms << " m/s, angular velocity rms " << s.angular_velocity_rms
     << " rad/s, position rms " << s.position_rms << " m, final " << s.position_final_error << " m (z "
     << s.height_final_error << "), CoM rms " << s.com_rms << " m (max " << s.com_max << "), CoM velocity rms "
     << s.com_velocity_rms << " m/s, feet rms " << s.feet_world_rms << " m, converged at " << s.first_converged_t
     << " s, gyro bias " << s.gyro_bias_final.transpose() << ", accel bias " << s.accel_bias_final.transpose()
     << ", rejected " << s.rejected;
  return os;
}

}  // namespace esttest
