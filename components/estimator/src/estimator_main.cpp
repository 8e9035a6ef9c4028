// hyq_estimator: the state estimator process. Pairs each joint state with the
// IMU sample of the same stamp, steps the estimator library on it and
// publishes hyq/estimator/base_state with that stamp. A new backend session
// id (a swapped robot) re-initialises the filter.
#include <hyq/msgs/BaseStatePubSubTypes.h>
#include <hyq/msgs/ImuPubSubTypes.h>
#include <hyq/msgs/JointStatePubSubTypes.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <array>
#include <vector>
#include <mutex>
#include <optional>

#include "hyq/estimator/estimator.hpp"
#include "hyq/model/hyq_model.hpp"
#include "hyq/runtime/process.hpp"
#include "hyq/runtime/robot_model.hpp"
#include "hyq/runtime/stamp_pairing.hpp"
#include "hyq/runtime/step_loop.hpp"

namespace {

using hyq::runtime::Config;
using hyq::runtime::Process;
using hyq::runtime::ProcessState;
namespace topic = hyq::runtime::topic;
using Vec12 = hyq::model::JointVector;

template <class A>
Vec12 from_array(const A& a) {
  return Eigen::Map<const Vec12>(a.data());
}

hyq::estimator::EstimatorParams read_params(const Config& cfg) {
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
  if (const char* problem = hyq::estimator::validateParams(p); problem && *problem)
    throw hyq::runtime::StartupError(cfg.origin() + ": " + problem);
  return p;
}

int run(Process& p) {
  const auto& cfg = p.config();
  auto& log = p.log();
  const std::optional<hyq::model::Model> model = hyq::runtime::load_robot_model(cfg);
  hyq::estimator::Estimator estimator(*model, read_params(cfg));

  p.reject_unused_config();  // every key is read by now, before any endpoint exists
  hyq::runtime::Reader<hyq::msg::JointStatePubSubType> js_reader{
      p.reader_for<hyq::msg::JointStatePubSubType>(topic::joint_state, "stream.reader")};
  hyq::runtime::Reader<hyq::msg::ImuPubSubType> imu_reader{p.reader_for<hyq::msg::ImuPubSubType>(topic::imu, "stream.reader")};
  auto writer = p.make_writer<hyq::msg::BaseStatePubSubType>(topic::base_state);

  auto& st = p.status();
  hyq::runtime::StepLoop loop(p, 0.0);  // no inputs to wait for: the pair is the step
  const auto c_rejected = st.add_counter("rejected_input");
  const auto c_unpaired = st.add_counter("unpaired_samples");
  const auto c_resets = st.add_counter("session_changes");
  const auto c_converged = st.add_counter("converged");
  const auto c_gaps = st.add_counter("stream_gaps");
  const auto c_repeats = st.add_counter("repeated_samples");
  bool have_stepped = false;
  std::uint64_t last_stepped = 0;
  st.set_state(ProcessState::waiting, "waiting for joint states and IMU");

  // The two topics arrive in their own delivery threads; each callback takes
  // only from its own reader, then pairs under `mutex` (never taking from a
  // reader while holding it: Fast DDS calls listeners under the reader's lock).
  std::mutex mutex;
  hyq::msg::JointState js_in, js;
  hyq::msg::Imu imu_in, imu;
  bool converged = false;
  hyq::estimator::EstimatorInput in;
  hyq::msg::BaseState out;

  auto step_pair = [&] {  // under mutex; js and imu share a stamp
    const std::uint64_t t0 = hyq::runtime::wall_ns();
    const std::uint64_t stamp = js.header().stamp_ns();
    const bool first = !loop.started();
    const std::uint64_t previous_session = loop.session();
    if (loop.on_session(js.header().session_id(), stamp, js.lockstep())) {
      if (!first) {
        st.increment(c_resets);
        log.warn("t = {:.3f} s: backend session {:016x} -> {:016x}: re-initialising", stamp * 1e-9, previous_session,
                 js.header().session_id());
      }
      estimator.reset();
      converged = false;
      have_stepped = false;
    }
    p.report_progress(stamp, loop.session());  // both topics are taken up to here
    // a backend sends its first state again until a controller answers: a
    // repeat of a stamp already stepped is not new input
    if (have_stepped && stamp <= last_stepped) {
      st.increment(c_repeats);
      return;
    }
    in.stamp_ns = static_cast<std::int64_t>(stamp);
    in.q = from_array(js.q());
    in.qd = from_array(js.qd());
    in.tau = from_array(js.tau());
    in.imu_has_orientation = imu.has_orientation();
    const auto& o = imu.orientation();
    in.imu_orientation = Eigen::Quaterniond(o[0], o[1], o[2], o[3]);
    in.gyro = Eigen::Vector3d(imu.angular_velocity()[0], imu.angular_velocity()[1], imu.angular_velocity()[2]);
    in.accel = Eigen::Vector3d(imu.linear_acceleration()[0], imu.linear_acceleration()[1], imu.linear_acceleration()[2]);
    const auto& mp = imu.mount_position();
    const auto& mo = imu.mount_orientation();
    in.imu_mount_position = Eigen::Vector3d(mp[0], mp[1], mp[2]);
    in.imu_mount_orientation = Eigen::Quaterniond(mo[0], mo[1], mo[2], mo[3]);
    auto verdict = estimator.step(in);
    if (verdict != hyq::estimator::StepVerdict::Ok &&
        estimator.lastRejectReason() == hyq::estimator::RejectReason::DtTooLarge) {
      // a gap in the robot's stream (paused backend, lost samples): start afresh
      st.increment(c_gaps);
      log.warn("t = {:.3f} s: a gap in the joint states; re-initialising", stamp * 1e-9);
      estimator.reset();
      converged = false;
      verdict = estimator.step(in);
    }
    if (verdict != hyq::estimator::StepVerdict::Ok) {
      st.increment(c_rejected);
      return;
    }
    have_stepped = true;
    last_stepped = stamp;
    const auto& e = estimator.output();
    out.header().stamp_ns(stamp);
    out.header().session_id(loop.session());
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
    writer.write(out);
    loop.stepped(stamp, t0);
    if (e.converged != converged) {
      converged = e.converged;
      if (converged) st.increment(c_converged);
      st.set_state(ProcessState::running, converged ? "converged" : "converging");
      log.info("t = {:.3f} s: {}", stamp * 1e-9, converged ? "converged" : "not converged");
    }
  };
  // One topic's delivery thread may run ahead of the other's by up to the
  // writers' history (1000 samples in config/dds/hyq_qos*.xml): in lockstep a
  // reliable writer waits for this reader, so nothing is lost if a whole
  // history's worth can wait for its partner.
  hyq::runtime::StampPairer<hyq::msg::JointState, hyq::msg::Imu> pairer(1024);
  js_reader.on_data([&] {
    while (js_reader.take(js_in)) {
      std::lock_guard<std::mutex> lock(mutex);
      if (pairer.offer_first(js_in, imu)) {
        js = js_in;
        step_pair();
      }
      st.set(c_unpaired, pairer.unpaired());
    }
  });
  imu_reader.on_data([&] {
    while (imu_reader.take(imu_in)) {
      std::lock_guard<std::mutex> lock(mutex);
      if (pairer.offer_second(imu_in, js)) {
        imu = imu_in;
        step_pair();
      }
      st.set(c_unpaired, pairer.unpaired());
    }
  });
  p.wait_for_stop();
  js_reader.stop_callbacks();
  imu_reader.stop_callbacks();
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return hyq::runtime::run_process("hyq_estimator", argc, argv, {}, run); }
