#pragma once
// What stands between the simulated physics and the controllers on a real
// HyQ: the sensors (IMU, joint encoders, joint torque sensing) and the
// actuators (hydraulic torque tracking with a bandwidth, the flow limit on
// joint speed, the effort limits, a command delay). Each block is a small
// class with immutable parameters and its own state, no DDS, no clock:
// the simulator's main feeds it the world's truth once per control period.
// Every random draw comes from one NoiseSource, in a fixed order, so a seed
// gives the same robot and the same noise every run. All off by default
// (ideal sensors and actuators); docs/realistic_robot.md gives the figures
// of the realistic profile and their sources.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <random>
#include <vector>

namespace hyq::sim {

/// One seeded Gaussian generator for every sensor and model error.
class NoiseSource {
 public:
  explicit NoiseSource(std::uint64_t seed) : rng_(seed) {}
  /// N(0, std^2); draws nothing when std is 0 (so a block that is off does not
  /// shift the sequence of the others).
  double gauss(double std) { return std > 0 ? std * normal_(rng_) : 0.0; }
  Eigen::Vector3d gauss3(double std) { return Eigen::Vector3d(gauss(std), gauss(std), gauss(std)); }
  /// Uniform in [-half_width, half_width]; nothing drawn when half_width is 0.
  double uniform(double half_width) { return half_width > 0 ? half_width * (2.0 * uniform_(rng_) - 1.0) : 0.0; }

 private:
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

// --- IMU ---------------------------------------------------------------------

struct ImuParams {
  /// White noise of one sample [rad/s], [m/s^2] (density * sqrt(rate)).
  double gyro_std = 0, accel_std = 0;
  /// Bias at start [rad/s], [m/s^2] (IMU frame).
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero(), accel_bias = Eigen::Vector3d::Zero();
  /// Bias random walk [rad/s/sqrt(s)], [m/s^2/sqrt(s)]: the in-run drift.
  double gyro_bias_walk = 0, accel_bias_walk = 0;
  /// The IMU's own orientation output (an AHRS filter inside the unit).
  bool has_orientation = true;
  /// White noise of that orientation, per axis [rad].
  double orientation_std = 0;
  /// Its roll and pitch error: gravity keeps it bounded, a first-order
  /// Gauss-Markov process of this steady-state std [rad] and correlation time [s].
  double tilt_drift_std = 0, tilt_drift_time_s = 10.0;
  /// Its yaw error: nothing bounds it (no magnetometer near hydraulics): a
  /// constant rate [rad/s] plus a random walk [rad/sqrt(s)].
  double yaw_drift_rate = 0, yaw_drift_walk = 0;
  /// The IMU frame in the base frame (where the unit is bolted on the trunk).
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
};

/// The base's motion from the physics, world frame, of the base origin.
struct BaseMotion {
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< base -> world
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();       ///< world
  Eigen::Vector3d angular_acceleration = Eigen::Vector3d::Zero();   ///< world
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();    ///< world, of the base origin
};

struct ImuReading {
  bool has_orientation = true;
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< IMU frame -> world
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();       ///< IMU frame [rad/s]
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();    ///< specific force, IMU frame [m/s^2]
};

class ImuModel {
 public:
  /// gravity_world: (0, 0, -9.81) on Earth.
  ImuModel(const ImuParams& params, const Eigen::Vector3d& gravity_world);
  /// One sample at the end of a control period of dt [s].
  ImuReading measure(const BaseMotion& truth, double dt, NoiseSource& noise);
  const ImuParams& params() const { return params_; }
  /// The biases and orientation error the unit has now (for tests).
  const Eigen::Vector3d& gyro_bias() const { return gyro_bias_; }
  const Eigen::Vector3d& accel_bias() const { return accel_bias_; }
  /// Roll, pitch and yaw error of the unit's orientation filter [rad], world axes.
  const Eigen::Vector3d& orientation_drift() const { return drift_; }

 private:
  ImuParams params_;
  Eigen::Vector3d gravity_;
  Eigen::Vector3d gyro_bias_, accel_bias_;
  Eigen::Vector3d drift_ = Eigen::Vector3d::Zero();
};

// --- joint encoders --------------------------------------------------------

struct EncoderParams {
  /// Counts per joint revolution; 0: no quantisation.
  double counts_per_rev = 0;
  /// White noise of one angle sample [rad] (electrical noise, backlash).
  double q_std = 0;
  /// true: the rate is the driver's backward difference of the measured
  /// angles, low-passed at velocity_filter_hz (0: unfiltered); false: the
  /// true rate plus qd_std of white noise.
  bool differentiate = false;
  double velocity_filter_hz = 0;
  double qd_std = 0;
};

class EncoderModel {
 public:
  EncoderModel(const EncoderParams& params, int joints);
  /// Measured angles and rates for the true ones at the end of a period of dt.
  void measure(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, double dt, NoiseSource& noise,
               Eigen::VectorXd& q_measured, Eigen::VectorXd& qd_measured);
  /// Forget the previous sample (a reset of the world).
  void reset() { have_previous_ = false; }

 private:
  EncoderParams params_;
  Eigen::VectorXd previous_q_, filtered_qd_;
  bool have_previous_ = false;
};

// --- joint torque sensing ----------------------------------------------------

struct TorqueSensorParams {
  /// White noise of one sample [N m].
  double noise_std = 0;
  /// Each joint's offset is drawn once, N(0, offset_std^2) [N m]; its gain
  /// 1 + N(0, scale_error_std^2) (calibration error of the load cell and of
  /// the lever arm that turns its force into a torque).
  double offset_std = 0, scale_error_std = 0;
};

class TorqueSensorModel {
 public:
  /// Draws the joints' offsets and gains from noise.
  TorqueSensorModel(const TorqueSensorParams& params, int joints, NoiseSource& noise);
  /// The measured torque for the torque the actuator applies.
  void measure(const Eigen::VectorXd& tau, NoiseSource& noise, Eigen::VectorXd& tau_measured) const;
  const Eigen::VectorXd& offsets() const { return offset_; }
  const Eigen::VectorXd& gains() const { return gain_; }

 private:
  TorqueSensorParams params_;
  Eigen::VectorXd offset_, gain_;
};

// --- actuators ---------------------------------------------------------------

struct ActuatorParams {
  /// Closed-loop torque bandwidth [Hz] of a first-order lag; 0: ideal (the
  /// command is applied at once).
  double bandwidth_hz = 0;
  /// A valve's flow limits the joint speed: at rate qd a joint can push in
  /// the direction of motion with at most effort (1 - (qd / velocity)^2)
  /// (the load pressure left at that flow), and not at all past velocity;
  /// braking is limited by the effort only. velocity from the URDF.
  bool limit_velocity = false;
};

class ActuatorModel {
 public:
  /// effort, velocity: each joint's URDF limits [N m], [rad/s].
  ActuatorModel(const ActuatorParams& params, Eigen::VectorXd effort, Eigen::VectorXd velocity);
  /// The torque the joints apply over the next period of dt for a commanded
  /// torque at joint rates qd.
  void apply(const Eigen::VectorXd& tau_command, const Eigen::VectorXd& qd, double dt, Eigen::VectorXd& tau_applied);
  /// The lag starts from this torque (a reset of the world: zero).
  void reset() { lagged_.setZero(); }

 private:
  ActuatorParams params_;
  Eigen::VectorXd effort_, velocity_, lagged_;
};

/// The torque commands on their way to the joints: the command answering
/// the state of stamp s drives the steps from s + delay on. Fixed capacity
/// (no allocation once built); stamps must not decrease.
class CommandDelayLine {
 public:
  static constexpr int kMaxDelaySteps = 10;
  /// delay_steps in [0, kMaxDelaySteps].
  CommandDelayLine(int delay_steps, std::uint64_t period_ns, int joints);
  void clear();
  /// A command answering the state of stamp_ns; an older stamp than the
  /// newest held is ignored (returns false).
  bool push(std::uint64_t stamp_ns, const Eigen::VectorXd& tau);
  /// The newest command due for the step from t_ns (stamp + delay <= t_ns),
  /// nullptr when none is due yet.
  struct Entry {
    std::uint64_t stamp_ns = 0;
    Eigen::VectorXd tau;
  };
  const Entry* due(std::uint64_t t_ns) const;
  std::uint64_t delay_ns() const { return delay_ns_; }
  int delay_steps() const { return delay_steps_; }

 private:
  int delay_steps_;
  std::uint64_t delay_ns_;
  std::array<Entry, kMaxDelaySteps + 6> ring_;
  int head_ = 0, size_ = 0;  // ring_[head_] is the oldest
};

// --- model error -------------------------------------------------------------

struct RobotDescription;

struct ModelErrorParams {
  /// A point mass fixed to the trunk [kg] at this position in the base frame [m].
  double payload_mass = 0;
  Eigen::Vector3d payload_position = Eigen::Vector3d::Zero();
  /// Each body's mass and inertia scaled by 1 + u, u uniform in
  /// [-link_mass_error, link_mass_error], drawn once.
  double link_mass_error = 0;
};

/// The robot the simulator runs: the URDF's, with the payload added to the
/// base body and each body's mass error applied (total mass updated).
void apply_model_error(const ModelErrorParams& params, NoiseSource& noise, RobotDescription& robot);

}  // namespace hyq::sim
