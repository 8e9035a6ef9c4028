// CoM offset from the centre of pressure (com_offset_estimator.hpp).
#include "hyq/estimator/com_offset_estimator.hpp"

#include <algorithm>
#include <cmath>

namespace hyq::estimator {

const char* validate_com_offset_params(const ComOffsetParams& p) {
  if (!(p.time_constant_s > 0.0)) return "com_offset.time_constant_s must be > 0";
  if (!(p.max_speed_mps > 0.0)) return "com_offset.max_speed_mps must be > 0";
  if (!(p.max_rate_rps > 0.0)) return "com_offset.max_rate_rps must be > 0";
  if (!(p.min_load_fraction > 0.0 && p.min_load_fraction <= 1.0))
    return "com_offset.min_load_fraction must be in (0, 1]";
  if (!(p.max_offset_m > 0.0)) return "com_offset.max_offset_m must be > 0";
  return "";
}

void ComOffsetEstimator::reset() {
  offset_base_.setZero();
  still_s_ = 0.0;
}

void ComOffsetEstimator::update(const std::array<Eigen::Vector3d, 4>& feet_world,
                                const std::array<Eigen::Vector3d, 4>& forces_world, const std::array<bool, 4>& contact,
                                const Eigen::Vector3d& com_model_world, const Eigen::Matrix3d& R, double speed,
                                double rate, double weight, double dt) {
  if (!(dt > 0.0) || speed > p_.max_speed_mps || rate > p_.max_rate_rps) return;
  int feet = 0;
  double fz = 0.0;
  Eigen::Vector2d moment = Eigen::Vector2d::Zero();
  for (int i = 0; i < 4; ++i) {
    if (!contact[i] || !(forces_world[i].z() > 0.0)) continue;
    ++feet;
    fz += forces_world[i].z();
    moment += forces_world[i].z() * feet_world[i].head<2>();
  }
  if (feet < 3 || fz < p_.min_load_fraction * weight) return;
  const Eigen::Vector2d cop = moment / fz;
  Eigen::Vector3d measured =
      R.transpose() * Eigen::Vector3d(cop.x() - com_model_world.x(), cop.y() - com_model_world.y(), 0.0);
  measured.z() = 0.0;
  for (int k = 0; k < 2; ++k) measured[k] = std::clamp(measured[k], -p_.max_offset_m, p_.max_offset_m);
  // the mean of the still moments so far until one time constant, then a low-pass
  still_s_ = std::min(still_s_ + dt, 10.0 * p_.time_constant_s);
  offset_base_ += (dt / std::min(still_s_, p_.time_constant_s)) * (measured - offset_base_);
}

}  // namespace hyq::estimator
