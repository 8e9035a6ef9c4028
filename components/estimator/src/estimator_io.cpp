#include "estimator_io.hpp"

#include "hyq/runtime/eigen_msg.hpp"
#include "hyq/runtime/process.hpp"

namespace hyq::estimator::io {

namespace {
using hyq::runtime::Config;
}  // namespace

EstimatorParams read_params(const Config& cfg) {
  hyq::estimator::EstimatorParams p;
  p.max_dt_s = cfg.get<double>("max_dt_s", p.max_dt_s);
  p.subtract_joint_damping = cfg.get<bool>("subtract_joint_damping", p.subtract_joint_damping);
  p.use_imu_orientation = cfg.get<bool>("orientation.use_imu_orientation", p.use_imu_orientation);
  p.imu_orientation_kp = cfg.get<double>("orientation.imu_orientation_kp", p.imu_orientation_kp);
  p.imu_orientation_ki = cfg.get<double>("orientation.imu_orientation_ki", p.imu_orientation_ki);
  p.copy_imu_orientation = cfg.get<bool>("orientation.copy_imu_orientation", p.copy_imu_orientation);
  p.orientation_kp = cfg.get<double>("orientation.kp", p.orientation_kp);
  p.orientation_ki = cfg.get<double>("orientation.ki", p.orientation_ki);
  p.gravity_tolerance = cfg.get<double>("orientation.gravity_tolerance", p.gravity_tolerance);
  p.gravity_settle_s = cfg.get<double>("orientation.gravity_settle_s", p.gravity_settle_s);
  p.bias_learning_max_rate = cfg.get<double>("orientation.bias_learning_max_rate", p.bias_learning_max_rate);
  p.accel_compensation_time_constant_s =
      cfg.get<double>("orientation.accel_compensation_time_constant_s", p.accel_compensation_time_constant_s);
  p.foothold_yaw_kp = cfg.get<double>("orientation.foothold_yaw_kp", p.foothold_yaw_kp);
  p.foothold_yaw_ki = cfg.get<double>("orientation.foothold_yaw_ki", p.foothold_yaw_ki);
  p.foothold_settle_time_s = cfg.get<double>("orientation.foothold_settle_time_s", p.foothold_settle_time_s);
  p.alignment_s = cfg.get<double>("orientation.alignment.duration_s", p.alignment_s);
  p.alignment_gain_factor = cfg.get<double>("orientation.alignment.gain_factor", p.alignment_gain_factor);
  p.max_gyro_bias = cfg.get<double>("orientation.max_gyro_bias", p.max_gyro_bias);
  p.accel_noise = cfg.get<double>("kalman.accel_noise", p.accel_noise);
  p.accel_bias_noise = cfg.get<double>("kalman.accel_bias_noise", p.accel_bias_noise);
  p.foot_drift_noise = cfg.get<double>("kalman.foot_drift_noise", p.foot_drift_noise);
  p.swing_foot_noise = cfg.get<double>("kalman.swing_foot_noise", p.swing_foot_noise);
  p.kinematics_noise = cfg.get<double>("kalman.kinematics_noise", p.kinematics_noise);
  p.odometry_velocity_noise = cfg.get<double>("kalman.odometry_velocity_noise", p.odometry_velocity_noise);
  p.contact_force_on_n = cfg.get<double>("contact.force_on_n", p.contact_force_on_n);
  p.contact_force_off_n = cfg.get<double>("contact.force_off_n", p.contact_force_off_n);
  p.foot_radius = cfg.get<double>("foot_radius", p.foot_radius);
  p.foot_rolling_compensation = cfg.get<bool>("foot_rolling_compensation", p.foot_rolling_compensation);
  p.converge_time_s = cfg.get<double>("convergence.time_s", p.converge_time_s);
  p.converge_position_var = cfg.get<double>("convergence.position_var", p.converge_position_var);
  p.converge_velocity_var = cfg.get<double>("convergence.velocity_var", p.converge_velocity_var);
  auto& co = p.com_offset;
  co.time_constant_s = cfg.get<double>("com_offset.time_constant_s", co.time_constant_s);
  co.max_speed_mps = cfg.get<double>("com_offset.max_speed_mps", co.max_speed_mps);
  co.max_rate_rps = cfg.get<double>("com_offset.max_rate_rps", co.max_rate_rps);
  co.min_load_fraction = cfg.get<double>("com_offset.min_load_fraction", co.min_load_fraction);
  co.max_offset_m = cfg.get<double>("com_offset.max_offset_m", co.max_offset_m);
  if (const char* problem = hyq::estimator::validate_params(p); problem && *problem)
    throw hyq::runtime::StartupError(cfg.origin() + ": " + problem);
  return p;
}

void fill_input(const hyq::msg::JointState& js, const hyq::msg::Imu& imu, EstimatorInput& in) {
  using hyq::runtime::to_vec3;
  using hyq::runtime::to_vector;
  in.stamp_ns = static_cast<std::int64_t>(js.header().stamp_ns());
  in.q = to_vector<12>(js.q());
  in.qd = to_vector<12>(js.qd());
  in.tau = to_vector<12>(js.tau());
  in.imu_has_orientation = imu.has_orientation();
  in.imu_orientation = hyq::runtime::to_quaternion(imu.orientation());
  in.gyro = to_vec3(imu.angular_velocity());
  in.accel = to_vec3(imu.linear_acceleration());
  in.imu_mount_position = to_vec3(imu.mount_position());
  in.imu_mount_orientation = hyq::runtime::to_quaternion(imu.mount_orientation());
}

void fill_base_state(const EstimatorOutput& e, hyq::msg::BaseState& out) {
  out.converged(e.converged);
  for (int k = 0; k < 3; ++k) {
    out.position()[k] = e.position[k];
    out.linear_velocity()[k] = e.linear_velocity[k];
    out.angular_velocity()[k] = e.angular_velocity[k];
    out.com_position()[k] = e.com_position[k];
    out.com_velocity()[k] = e.com_velocity[k];
  }
  out.orientation() = {e.orientation.w(), e.orientation.x(), e.orientation.y(), e.orientation.z()};
  for (int f = 0; f < 4; ++f) {
    for (int k = 0; k < 3; ++k) {
      out.feet_position_world()[3 * f + k] = e.feet_position_world[f][k];
      out.feet_position_base()[3 * f + k] = e.feet_position_base[f][k];
    }
    out.contact()[f] = e.contact[f];
  }
  out.support_line_valid(e.support_line_valid);
  for (int k = 0; k < 3; ++k) out.com_offset()[k] = e.com_offset_base[k];
  out.com_offset_valid(e.com_offset_valid);
  for (int k = 0; k < 3; ++k) {
    out.support_line()[k] = e.support_line[0][k];
    out.support_line()[3 + k] = e.support_line[1][k];
  }
}

}  // namespace hyq::estimator::io
