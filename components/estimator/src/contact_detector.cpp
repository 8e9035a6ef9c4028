// Foot force estimate and contact hysteresis (see contact_detector.hpp).
#include "hyq/estimator/contact_detector.hpp"

#include <Eigen/Cholesky>

namespace hyq::estimator {

Eigen::Vector3d estimate_foot_force(const Eigen::Matrix3d& leg_jacobian, const Eigen::Vector3d& tau_leg,
                                    const Eigen::Vector3d& bias_leg, double damping) {
  // J^T f = -(tau - h): the damped least-squares solution
  // f = J (J^T J + lambda^2 I)^-1 (-(tau - h)), equal to J^-T (...) when J is regular.
  Eigen::Matrix3d JtJ = leg_jacobian.transpose() * leg_jacobian;
  JtJ.diagonal().array() += damping * damping;
  const Eigen::Vector3d rhs = bias_leg - tau_leg;
  return leg_jacobian * JtJ.llt().solve(rhs);
}

void ContactDetector::initialise(const std::array<double, model::kNumLegs>& normal_force_n) {
  for (int i = 0; i < model::kNumLegs; ++i) contact_[i] = normal_force_n[i] > on_n_;
}

const model::StanceSet& ContactDetector::update(const std::array<double, model::kNumLegs>& normal_force_n) {
  for (int i = 0; i < model::kNumLegs; ++i) {
    if (contact_[i]) {
      if (normal_force_n[i] < off_n_) contact_[i] = false;
    } else if (normal_force_n[i] > on_n_) {
      contact_[i] = true;
    }
  }
  return contact_;
}

}  // namespace hyq::estimator
