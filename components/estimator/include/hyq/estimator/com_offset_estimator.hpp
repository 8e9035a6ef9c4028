#pragma once
// The offset of the robot's true CoM from its model's, from the centre of
// pressure while it stands still on three or four feet: standing still, the
// ground's vertical forces balance gravity about the CoM, so the CoM's ground
// projection is the centre of pressure of the feet (sum f_z p / sum f_z). The
// difference to the model's CoM, taken into the base frame and low-passed over
// the still moments, is a payload's or a model error's offset (the paper's
// "wrong CoM estimate"). Only its horizontal part is observable; z is 0.
// No DDS, no clock, no I/O; no allocation in update().
#include <Eigen/Core>
#include <array>

namespace hyq::estimator {

struct ComOffsetParams {
  double time_constant_s = 2.0;    ///< low-pass over the still moments [s]
  double max_speed_mps = 0.05;     ///< still: base speed below this [m/s] ...
  double max_rate_rps = 0.2;       ///< ... and rotation rate below this [rad/s]
  double min_load_fraction = 0.8;  ///< ... and the feet carry at least this of the weight
  double max_offset_m = 0.05;      ///< larger estimates are clamped (a bad force reading)
};

/// Empty when usable, else the first problem.
const char* validate_com_offset_params(const ComOffsetParams& p);

class ComOffsetEstimator {
 public:
  explicit ComOffsetEstimator(const ComOffsetParams& p) : p_(p) {}
  void reset();
  /// One step: feet (world), the ground's forces on them (world), which are
  /// in contact, the model's CoM (world), the base rotation (base -> world),
  /// the base speed and rotation rate, the robot's weight m g and dt.
  void update(const std::array<Eigen::Vector3d, 4>& feet_world, const std::array<Eigen::Vector3d, 4>& forces_world,
              const std::array<bool, 4>& contact, const Eigen::Vector3d& com_model_world, const Eigen::Matrix3d& R,
              double speed, double rate, double weight, double dt);
  /// True CoM minus the model's, base frame [m] (z = 0).
  const Eigen::Vector3d& offset_base() const { return offset_base_; }
  /// Still time the estimate has averaged over, saturating at 10 time constants [s].
  double still_time() const { return still_s_; }
  /// Averaged over at least one time constant.
  bool valid() const { return still_s_ >= p_.time_constant_s; }

 private:
  ComOffsetParams p_;
  Eigen::Vector3d offset_base_ = Eigen::Vector3d::Zero();
  double still_s_ = 0.0;
};

}  // namespace hyq::estimator
