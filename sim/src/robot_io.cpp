#include "hyq/sim/robot_io.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hyq/sim/robot_description.hpp"

namespace hyq::sim {

namespace {

constexpr double kTwoPi = 6.283185307179586;

Eigen::Quaterniond from_rotation_vector(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-15) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / angle));
}

/// The step of a first-order lag of cut-off f over dt, exact for a held input.
double lag_gain(double f_hz, double dt) { return f_hz > 0 ? 1.0 - std::exp(-kTwoPi * f_hz * dt) : 1.0; }

}  // namespace

// --- IMU ---------------------------------------------------------------------

ImuModel::ImuModel(const ImuParams& params, const Eigen::Vector3d& gravity_world)
    : params_(params), gravity_(gravity_world), gyro_bias_(params.gyro_bias), accel_bias_(params.accel_bias) {}

ImuReading ImuModel::measure(const BaseMotion& truth, double dt, NoiseSource& noise) {
  const ImuParams& p = params_;
  const Eigen::Matrix3d R_wb = truth.orientation.toRotationMatrix();
  const Eigen::Matrix3d R_bi = p.mount.linear();
  const Eigen::Matrix3d R_wi = R_wb * R_bi;
  // The unit's point: a = a_o + alpha x r + omega x (omega x r), r from the
  // base origin, world axes (a rigid trunk).
  const Eigen::Vector3d r = R_wb * p.mount.translation();
  const Eigen::Vector3d& w = truth.angular_velocity;
  const Eigen::Vector3d a_imu = truth.linear_acceleration + truth.angular_acceleration.cross(r) + w.cross(w.cross(r));

  ImuReading out;
  out.angular_velocity = R_wi.transpose() * w;
  out.linear_acceleration = R_wi.transpose() * (a_imu - gravity_);
  // The draws in a fixed order: white noises first (the order the ideal-bias
  // profile has always used), then the drifts.
  out.angular_velocity += gyro_bias_ + noise.gauss3(p.gyro_std);
  out.linear_acceleration += accel_bias_ + noise.gauss3(p.accel_std);
  const Eigen::Vector3d orientation_noise = noise.gauss3(p.orientation_std);
  const double sdt = std::sqrt(dt);
  gyro_bias_ += noise.gauss3(p.gyro_bias_walk * sdt);
  accel_bias_ += noise.gauss3(p.accel_bias_walk * sdt);
  if (p.tilt_drift_std > 0 && p.tilt_drift_time_s > 0) {
    // Gauss-Markov: x <- a x + sqrt(1 - a^2) sigma n keeps its std at sigma.
    const double a = std::exp(-dt / p.tilt_drift_time_s);
    const double s = p.tilt_drift_std * std::sqrt(1.0 - a * a);
    drift_.x() = a * drift_.x() + noise.gauss(s);
    drift_.y() = a * drift_.y() + noise.gauss(s);
  }
  drift_.z() += p.yaw_drift_rate * dt + noise.gauss(p.yaw_drift_walk * sdt);

  out.has_orientation = p.has_orientation;
  if (p.has_orientation) {
    // The filter's error is a small rotation in the world (its roll, pitch
    // and heading wrong), the white noise one in the unit's frame.
    const Eigen::Quaterniond q_wi = truth.orientation * Eigen::Quaterniond(R_bi);
    out.orientation = from_rotation_vector(drift_) * q_wi * from_rotation_vector(orientation_noise);
  }
  return out;
}

// --- joint encoders --------------------------------------------------------

EncoderModel::EncoderModel(const EncoderParams& params, int joints)
    : params_(params), previous_q_(Eigen::VectorXd::Zero(joints)), filtered_qd_(Eigen::VectorXd::Zero(joints)) {
  if (params.counts_per_rev < 0 || params.q_std < 0 || params.qd_std < 0 || params.velocity_filter_hz < 0)
    throw std::invalid_argument("encoder parameters must not be negative");
}

void EncoderModel::measure(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, double dt, NoiseSource& noise,
                           Eigen::VectorXd& q_measured, Eigen::VectorXd& qd_measured) {
  const double step = params_.counts_per_rev > 0 ? kTwoPi / params_.counts_per_rev : 0.0;
  const double alpha = lag_gain(params_.velocity_filter_hz, dt);
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    double angle = q[i] + noise.gauss(params_.q_std);
    if (step > 0) angle = step * std::round(angle / step);
    q_measured[i] = angle;
    if (!params_.differentiate) {
      qd_measured[i] = qd[i] + noise.gauss(params_.qd_std);
      continue;
    }
    const double raw = have_previous_ ? (angle - previous_q_[i]) / dt : 0.0;
    filtered_qd_[i] = have_previous_ ? filtered_qd_[i] + alpha * (raw - filtered_qd_[i]) : 0.0;
    previous_q_[i] = angle;
    qd_measured[i] = filtered_qd_[i];
  }
  have_previous_ = true;
}

// --- joint torque sensing ----------------------------------------------------

TorqueSensorModel::TorqueSensorModel(const TorqueSensorParams& params, int joints, NoiseSource& noise)
    : params_(params), offset_(joints), gain_(joints) {
  if (params.noise_std < 0 || params.offset_std < 0 || params.scale_error_std < 0)
    throw std::invalid_argument("torque sensor parameters must not be negative");
  for (int i = 0; i < joints; ++i) {
    offset_[i] = noise.gauss(params.offset_std);
    gain_[i] = 1.0 + noise.gauss(params.scale_error_std);
  }
}

void TorqueSensorModel::measure(const Eigen::VectorXd& tau, NoiseSource& noise, Eigen::VectorXd& tau_measured) const {
  for (Eigen::Index i = 0; i < tau.size(); ++i)
    tau_measured[i] = gain_[i] * tau[i] + offset_[i] + noise.gauss(params_.noise_std);
}

// --- actuators ---------------------------------------------------------------

ActuatorModel::ActuatorModel(const ActuatorParams& params, Eigen::VectorXd effort, Eigen::VectorXd velocity)
    : params_(params),
      effort_(std::move(effort)),
      velocity_(std::move(velocity)),
      lagged_(Eigen::VectorXd::Zero(effort_.size())) {
  if (params.bandwidth_hz < 0) throw std::invalid_argument("actuator bandwidth must not be negative");
  if (velocity_.size() != effort_.size()) throw std::invalid_argument("effort and velocity limits differ in size");
  if (params.limit_velocity && (velocity_.array() <= 0).any())
    throw std::invalid_argument("a joint has no velocity limit to enforce");
}

void ActuatorModel::apply(const Eigen::VectorXd& tau_command, const Eigen::VectorXd& qd, double dt,
                          Eigen::VectorXd& tau_applied) {
  const double alpha = lag_gain(params_.bandwidth_hz, dt);
  for (Eigen::Index i = 0; i < tau_command.size(); ++i) {
    lagged_[i] += alpha * (tau_command[i] - lagged_[i]);
    double lo = -effort_[i], hi = effort_[i];
    if (params_.limit_velocity) {
      const double ratio = qd[i] / velocity_[i];
      const double left = effort_[i] * std::max(0.0, 1.0 - ratio * ratio);
      if (qd[i] > 0) hi = left;
      if (qd[i] < 0) lo = -left;
    }
    tau_applied[i] = std::clamp(lagged_[i], lo, hi);
  }
}

CommandDelayLine::CommandDelayLine(int delay_steps, std::uint64_t period_ns, int joints)
    : delay_steps_(delay_steps), delay_ns_(static_cast<std::uint64_t>(delay_steps) * period_ns) {
  if (delay_steps < 0 || delay_steps > kMaxDelaySteps)
    throw std::invalid_argument("command delay must be 0.." + std::to_string(kMaxDelaySteps) + " steps");
  for (Entry& e : ring_) e.tau = Eigen::VectorXd::Zero(joints);
}

void CommandDelayLine::clear() { head_ = size_ = 0; }

bool CommandDelayLine::push(std::uint64_t stamp_ns, const Eigen::VectorXd& tau) {
  const int n = static_cast<int>(ring_.size());
  if (size_ > 0 && stamp_ns < ring_[(head_ + size_ - 1) % n].stamp_ns) return false;
  if (size_ == n) {  // the oldest is no longer needed once a newer one is due
    head_ = (head_ + 1) % n;
    --size_;
  }
  Entry& e = ring_[(head_ + size_) % n];
  e.stamp_ns = stamp_ns;
  e.tau = tau;
  ++size_;
  return true;
}

const CommandDelayLine::Entry* CommandDelayLine::due(std::uint64_t t_ns) const {
  const int n = static_cast<int>(ring_.size());
  for (int k = size_ - 1; k >= 0; --k) {
    const Entry& e = ring_[(head_ + k) % n];
    if (e.stamp_ns + delay_ns_ <= t_ns) return &e;
  }
  return nullptr;
}

// --- model error -------------------------------------------------------------

void apply_model_error(const ModelErrorParams& p, NoiseSource& noise, RobotDescription& robot) {
  if (!(p.payload_mass >= 0) || !(p.link_mass_error >= 0 && p.link_mass_error < 1) || !p.payload_position.allFinite())
    throw std::invalid_argument("model error: payload mass >= 0, link mass error in [0, 1), finite position");
  for (Body& b : robot.bodies) {
    const double scale = 1.0 + noise.uniform(p.link_mass_error);
    b.mass *= scale;
    b.inertia *= scale;
  }
  if (p.payload_mass > 0 && !robot.bodies.empty()) {
    // A point mass merged into the base body (parallel-axis theorem).
    Body& base = robot.bodies[0];
    const double m0 = base.mass, m = m0 + p.payload_mass;
    const Eigen::Vector3d com = (m0 * base.com + p.payload_mass * p.payload_position) / m;
    auto shift = [](double mass, const Eigen::Vector3d& d) {
      return mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    };
    base.inertia += shift(m0, base.com - com) + shift(p.payload_mass, p.payload_position - com);
    base.com = com;
    base.mass = m;
  }
  robot.total_mass = 0;
  for (const Body& b : robot.bodies) robot.total_mass += b.mass;
}

}  // namespace hyq::sim
