// Base position/velocity Kalman filter with the footholds (see leg_odometry_filter.hpp).
#include "hyq/estimator/leg_odometry_filter.hpp"

#include <Eigen/LU>

#include <limits>

namespace hyq::estimator {

void LegOdometryFilter::initialise(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                                   const std::array<Eigen::Vector3d, model::kNumLegs>& feet_world) {
  x_.setZero();
  x_.segment<3>(kPos) = position;
  x_.segment<3>(kVel) = velocity;
  P_.setZero();
  const auto sq = [](double s) { return s * s; };
  P_.block<3, 3>(kPos, kPos).diagonal().setConstant(sq(params_->initial_position_std));
  P_.block<3, 3>(kVel, kVel).diagonal().setConstant(sq(params_->initial_velocity_std));
  P_.block<3, 3>(kAccelBias, kAccelBias).diagonal().setConstant(sq(params_->initial_accel_bias_std));
  for (int leg = 0; leg < model::kNumLegs; ++leg) anchor_foot(leg, feet_world[leg] - position);
}

void LegOdometryFilter::anchor_foot(int leg, const Eigen::Vector3d& relative_world) {
  // p_i = p + r + n_kin: its covariance with everything is p's, its own
  // variance that of p plus the kinematics noise.
  const int f = foot_index(leg);
  x_.segment<3>(f) = x_.segment<3>(kPos) + relative_world;
  P_.middleRows<3>(f) = P_.middleRows<3>(kPos);
  P_.middleCols<3>(f) = P_.middleCols<3>(kPos);  // rows f now give P_ff = P_pp
  const double s = params_->kinematics_noise;
  P_.block<3, 3>(f, f).diagonal().array() += s * s;
}

void LegOdometryFilter::predict(const Eigen::Matrix3d& R, const Eigen::Vector3d& specific_force_body,
                                const model::StanceSet& stance, double dt,
                                const std::array<Eigen::Vector3d, model::kNumLegs>* stance_foot_velocity_world) {
  // Bloesch 2013 eq. 27-31 (orientation given): a = R (f - b_a) + g.
  const Eigen::Vector3d accel = R * (specific_force_body - x_.segment<3>(kAccelBias)) + gravity_;
  x_.segment<3>(kPos) += dt * x_.segment<3>(kVel) + (0.5 * dt * dt) * accel;
  x_.segment<3>(kVel) += dt * accel;
  // Known motion of the stance foot centres (rolling): p_i += u_i dt, F unchanged.
  if (stance_foot_velocity_world)
    for (int leg = 0; leg < model::kNumLegs; ++leg)
      if (stance[leg]) x_.segment<3>(foot_index(leg)) += dt * (*stance_foot_velocity_world)[leg];

  // P <- F P F^T with F = I except F_pv = dt I, F_pb = -dt^2/2 R, F_vb = -dt R:
  // only the p and v rows (then columns) change, so update those blocks.
  const Eigen::Matrix3d Fpb = -0.5 * dt * dt * R, Fvb = -dt * R;
  const Eigen::Matrix<double, 3, kStateSize> bias_rows = P_.middleRows<3>(kAccelBias);
  P_.middleRows<3>(kPos) += dt * P_.middleRows<3>(kVel);
  P_.middleRows<3>(kPos).noalias() += Fpb * bias_rows;
  P_.middleRows<3>(kVel).noalias() += Fvb * bias_rows;
  const Eigen::Matrix<double, kStateSize, 3> bias_cols = P_.middleCols<3>(kAccelBias);
  P_.middleCols<3>(kPos) += dt * P_.middleCols<3>(kVel);
  P_.middleCols<3>(kPos).noalias() += bias_cols * Fpb.transpose();
  P_.middleCols<3>(kVel).noalias() += bias_cols * Fvb.transpose();

  // Q: white acceleration noise integrated exactly (p, v), random walks (b_a, feet).
  const double qa = params_->accel_noise * params_->accel_noise;
  P_.block<3, 3>(kPos, kPos).diagonal().array() += qa * dt * dt * dt / 3.0;
  P_.block<3, 3>(kPos, kVel).diagonal().array() += qa * dt * dt / 2.0;
  P_.block<3, 3>(kVel, kPos).diagonal().array() += qa * dt * dt / 2.0;
  P_.block<3, 3>(kVel, kVel).diagonal().array() += qa * dt;
  const double qb = params_->accel_bias_noise * params_->accel_bias_noise;
  P_.block<3, 3>(kAccelBias, kAccelBias).diagonal().array() += qb * dt;
  const double q_stance = params_->foot_drift_noise * params_->foot_drift_noise;
  const double q_swing = params_->swing_foot_noise * params_->swing_foot_noise;
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    const int f = foot_index(leg);
    P_.block<3, 3>(f, f).diagonal().array() += (stance[leg] ? q_stance : q_swing) * dt;
  }
}

void LegOdometryFilter::apply_update(const Eigen::Matrix<double, kStateSize, 3>& PHt, const Eigen::Matrix3d& S,
                                     const Eigen::Vector3d& innovation) {
  const Eigen::Matrix<double, kStateSize, 3> K = PHt * S.inverse();
  x_.noalias() += K * innovation;
  P_.noalias() -= K * PHt.transpose();
}

void LegOdometryFilter::update_foot_position(int leg, const Eigen::Vector3d& relative_world) {
  // h(x) = p_i - p, H = [-I at p, +I at p_i] (Bloesch 2013 eq. 36 in world axes).
  const int f = foot_index(leg);
  const Eigen::Matrix<double, kStateSize, 3> PHt = P_.middleCols<3>(f) - P_.middleCols<3>(kPos);
  Eigen::Matrix3d S = PHt.middleRows<3>(f) - PHt.middleRows<3>(kPos);
  const double s = params_->kinematics_noise;
  S.diagonal().array() += s * s;
  apply_update(PHt, S, relative_world - (x_.segment<3>(f) - x_.segment<3>(kPos)));
}

void LegOdometryFilter::update_velocity(const Eigen::Vector3d& velocity_world) {
  const Eigen::Matrix<double, kStateSize, 3> PHt = P_.middleCols<3>(kVel);
  Eigen::Matrix3d S = PHt.middleRows<3>(kVel);
  const double s = params_->odometry_velocity_noise;
  S.diagonal().array() += s * s;
  apply_update(PHt, S, velocity_world - x_.segment<3>(kVel));
}

void LegOdometryFilter::symmetrize() {
  // In place: each (i, j), j > i, pair once.
  for (int i = 0; i < kStateSize; ++i)
    for (int j = i + 1; j < kStateSize; ++j) P_(i, j) = P_(j, i) = 0.5 * (P_(i, j) + P_(j, i));
}

double LegOdometryFilter::relative_position_variance_trace(const model::StanceSet& use) const {
  // d = p - (1/n) sum p_i:  tr(H P H^T) with H = [I, 0, 0, -1/n I (used feet)].
  int n = 0;
  for (bool u : use) n += u ? 1 : 0;
  if (n == 0) return std::numeric_limits<double>::infinity();
  double cross = 0.0, feet = 0.0;
  for (int i = 0; i < model::kNumLegs; ++i) {
    if (!use[i]) continue;
    cross += P_.block<3, 3>(kPos, foot_index(i)).trace();
    for (int j = 0; j < model::kNumLegs; ++j)
      if (use[j]) feet += P_.block<3, 3>(foot_index(i), foot_index(j)).trace();
  }
  return P_.block<3, 3>(kPos, kPos).trace() - 2.0 * cross / n + feet / (n * n);
}

}  // namespace hyq::estimator
