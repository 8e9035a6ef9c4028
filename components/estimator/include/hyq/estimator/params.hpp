#pragma once
#include "hyq/estimator/com_offset_estimator.hpp"
// Every tunable of the state estimator, with its unit and default.
//
// Noise figures follow one rule: process noises are continuous-time
// densities (they scale with the step length, so the filter behaves the same
// at any rate); measurement noises are standard deviations of one sample.
// To turn a sensor's per-sample white-noise std sigma at sample period T into
// a density: density = sigma * sqrt(T) (e.g. 0.05 m/s^2 at 1 kHz ->
// 0.0016 m/s^2/sqrt(Hz)). The defaults are deliberately a little pessimistic
// with respect to the simulator's sensor noise so that the real robot's
// unmodelled effects (compliance, slipping, IMU lever arm) are covered.
#include <Eigen/Core>

namespace hyq::estimator {

struct EstimatorParams {
  // --- input validation -------------------------------------------------
  /// A step whose dt (from the previous accepted stamp) exceeds this is
  /// rejected [s]. Since every later sample is then also too far from the
  /// last accepted one, the caller must reset() after such a gap.
  double max_dt_s = 0.05;
  /// | |q| - 1 | above this rejects the IMU orientation (when it is used).
  double quaternion_norm_tolerance = 1e-3;

  // --- orientation (Mahony et al. 2008, explicit complementary filter) -----
  /// Use the IMU's own orientation when the sample has one (Imu.has_orientation).
  bool use_imu_orientation = true;
  /// Gain pulling the gyro-integrated orientation to the IMU orientation [1/s]
  /// (a complementary filter: the IMU's white orientation noise is smoothed
  /// over ~1/kp). > 0.
  double imu_orientation_kp = 4.0;
  /// Gyro-bias integral gain against the IMU orientation [1/s^2]. 0: no bias estimate from it.
  double imu_orientation_ki = 4.0;
  /// Output (and use for the position filter) the IMU orientation exactly as
  /// measured instead of the filtered one; the filter still runs for the gyro bias.
  bool copy_imu_orientation = false;
  /// Gravity-direction (accelerometer) correction gain when no IMU orientation is used [1/s].
  double orientation_kp = 2.0;
  /// Gyro-bias integral gain of the gravity correction [1/s^2] (kp^2/4: critically damped).
  double orientation_ki = 1.0;
  /// The accelerometer corrects only while |specific force - base acceleration|
  /// is within this fraction of g (impacts and free fall are skipped).
  double gravity_tolerance = 0.2;
  /// Nor for this long after the contact set changed (a landing, a lift-off,
  /// a touch-down), and the reference restarts at the change: the leg
  /// odometry's velocity steps there (a landing's fall speed was never in
  /// it) while the specific force does not, and through the 50 ms low-pass
  /// that step would tilt the estimate by degrees [s]. 0: always used, no restart.
  double gravity_settle_s = 0.1;
  /// The base acceleration removed from the accelerometer before it is taken
  /// as the gravity direction is the derivative of the leg-odometry velocity;
  /// both are low-passed by two first-order stages of this time constant [s].
  /// <= 0: no compensation (plain Mahony, the accelerometer taken as gravity).
  double accel_compensation_time_constant_s = 0.05;
  /// Yaw correction towards the stance footholds (Mahony's vector measurements
  /// with the foot-to-foot vectors of the stance feet, the footholds stored
  /// at touch-down; only when no IMU orientation is used, since then yaw has
  /// no other reference) [1/s].
  double foothold_yaw_kp = 2.0;
  /// Its gyro-bias integral gain (makes the yaw-rate bias observable) [1/s^2].
  double foothold_yaw_ki = 1.0;
  /// A new foothold is averaged over this time after touch-down before it
  /// serves as a yaw reference [s].
  double foothold_settle_time_s = 0.05;
  /// Alignment: for this long after (re)initialisation the IMU-orientation
  /// and foothold corrections' kp is multiplied by alignment_gain_factor and
  /// their ki by the factor squared (those loops' poles that many times
  /// faster; the gravity loop keeps its gains: with its low-pass in the loop
  /// a faster one is under-damped), so that the gyro bias is learnt before the estimate is used
  /// [s]; 0: off. converged stays false until it is over. The time counts
  /// while at least three feet are in stance (standing: a robot dropped or
  /// lifted does not learn its bias from the landing's impacts). With the nominal IMU gains (double pole at
  /// 2/s) three quarters of a 0.01 rad/s bias are still unlearnt after 0.5 s
  /// and the roll estimate lags by ~2 mrad: 1 mm of the CoM's distance to a
  /// two-foot support line, which a balancer reads as a push.
  double alignment_s = 0.0;
  /// >= 1.
  double alignment_gain_factor = 5.0;
  /// The gravity and foothold corrections' bias integrals learn only while
  /// the base turns slower than this [rad/s]: in a lift-off's or a landing's
  /// fast turns those references (gravity less the odometry's acceleration,
  /// footholds that drag) are the least reliable, and a bias learnt there stays for the integral's time
  /// constant. <= 0: always.
  double bias_learning_max_rate = 0.5;
  /// Gyro bias at (re)initialisation [rad/s], base frame.
  Eigen::Vector3d initial_gyro_bias = Eigen::Vector3d::Zero();
  /// Each component of the gyro-bias estimate is clamped to +- this [rad/s].
  double max_gyro_bias = 0.2;

  // --- position / velocity Kalman filter (Bloesch et al. 2013, without the
  //     orientation in the state) --------------------------------------------
  /// Accelerometer white noise density (process input) [m/s^2/sqrt(Hz)].
  double accel_noise = 0.01;
  /// Accelerometer bias random walk [m/s^2/sqrt(s)].
  double accel_bias_noise = 0.001;
  /// Drift of a stance foot (slipping, soft ground; rolling too unless
  /// foot_rolling_compensation) [m/sqrt(s)].
  double foot_drift_noise = 0.002;
  /// Drift of a swing foot: large, the foot is free [m/sqrt(s)].
  double swing_foot_noise = 1.0;
  /// Std of the foot position from the leg kinematics (encoders, model) [m], per axis.
  double kinematics_noise = 0.005;
  /// Std of one foot's leg-odometry base velocity -R (J qd + w x p) [m/s], per
  /// axis (encoder-rate noise through the leg Jacobian, ~0.4 m * 0.05 rad/s in
  /// the simulator, plus impacts, and foot rolling unless compensated).
  double odometry_velocity_noise = 0.05;
  /// Initial standard deviations (at (re)initialisation).
  double initial_position_std = 0.01;   ///< [m]
  double initial_velocity_std = 0.2;    ///< [m/s]
  double initial_accel_bias_std = 0.1;  ///< [m/s^2]

  // --- contact detection ---------------------------------------------------
  /// A foot goes into contact when its estimated ground reaction force's
  /// world z-component rises above on, and out of contact when it falls
  /// below off (hysteresis; off < on) [N]. HyQ weighs ~85 kg: ~210 N per foot
  /// on four feet, ~420 N on two.
  double contact_force_on_n = 80.0;
  double contact_force_off_n = 40.0;
  /// The joints transmit tau - D qd, D = the URDF <dynamics damping> (the
  /// simulator applies it on top of the torque it reports); false when tau
  /// is measured at the joint (torque sensors after the friction).
  bool subtract_joint_damping = true;
  /// Damping of the leg-Jacobian inverse used for the foot force near a
  /// singular (stretched) leg [m].
  double leg_jacobian_damping = 1e-3;

  // --- initialisation ------------------------------------------------------
  /// Foot sphere radius (URDF <leg>_foot collision sphere) [m]: the ground is
  /// this far below the foot centres at initialisation.
  double foot_radius = 0.02175;
  /// The foot states of the position filter are the sphere centres. A sphere
  /// rolling on the ground without slipping has a stationary material contact
  /// point, so its centre moves with v_c = foot_radius (omega_shank x e_up),
  /// omega_shank = the world angular velocity of the lower leg it is fixed to
  /// (HyQ's shanks turn ~0.2 rad when the trunk shifts by 10 cm: ~4 mm).
  /// true: each stance foot state moves by v_c dt in the prediction (a known
  /// input; the foot_drift_noise stays) and v_c is added to the leg-odometry
  /// velocity measurement v = v_c - R (J qd + w x p^B); false: the centres
  /// are taken as stationary in stance (point feet).
  bool foot_rolling_compensation = true;
  /// Base x, y in world at initialisation [m] (the height comes from the feet).
  Eigen::Vector2d initial_position_xy = Eigen::Vector2d::Zero();

  // --- convergence ---------------------------------------------------------
  /// Time with at least 2 stance feet (since the last reset) before converged [s].
  double converge_time_s = 0.5;
  /// Max trace of the covariance of the base position relative to the stance
  /// footholds [m^2] (the absolute position is unobservable, its variance grows forever).
  double converge_position_var = 1e-4;
  /// Max trace of the base velocity covariance [m^2/s^2].
  double converge_velocity_var = 1e-3;

  // --- CoM offset (com_offset_estimator.hpp) ------------------------------
  ComOffsetParams com_offset;
};

/// Empty when the parameters are usable, else a static description of the
/// first problem (negative noise, off >= on, ...).
const char* validate_params(const EstimatorParams& params);

}  // namespace hyq::estimator
