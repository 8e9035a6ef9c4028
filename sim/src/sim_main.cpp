// hyq_sim: the robot backend in simulation. Publishes joint state, IMU and
// ground truth every 1 ms of robot time and applies the torque command that
// answers them (docs/architecture.md, "Time"): in lockstep each step waits for
// that command (deterministic, faster than real time); in real time steps
// are paced by the wall clock. A robot-time watchdog falls back to joint
// damping when commands stop, as a real robot's low-level controller does.
#include <hyq/msgs/DisturbancePubSubTypes.h>
#include <hyq/msgs/GroundTruthPubSubTypes.h>
#include <hyq/msgs/ImuPubSubTypes.h>
#include <hyq/msgs/JointStatePubSubTypes.h>
#include <hyq/msgs/LockstepProgressPubSubTypes.h>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <hyq/msgs/SimControlPubSubTypes.h>
#include <hyq/msgs/TorqueCommandPubSubTypes.h>
#include <spdlog/spdlog.h>
#include <time.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <atomic>
#include <mutex>
#include <random>

#include "hyq/runtime/latency_histogram.hpp"
#include "hyq/runtime/lockstep_followers.hpp"
#include "hyq/runtime/process.hpp"
#include "hyq/runtime/validate.hpp"
#include "hyq/sim/sim_world.hpp"
#include "hyq/sim/robot_io.hpp"

namespace {

using hyq::runtime::Process;
using hyq::runtime::ProcessState;
using hyq::runtime::StartupError;
namespace topic = hyq::runtime::topic;
using Vec12 = Eigen::Matrix<double, 12, 1>;

struct CliExtras {
  bool lockstep = false, realtime = false;
  std::optional<std::uint64_t> seed;
  std::string world;
};

hyq::sim::ContactParams read_contact(const hyq::runtime::Config& c, const std::string& key,
                                     const hyq::sim::ContactParams& d) {
  hyq::sim::ContactParams p;
  p.mu = c.get<double>(key + ".mu", d.mu);
  p.kp = c.get<double>(key + ".kp", d.kp);
  p.kd = c.get<double>(key + ".kd", d.kd);
  if (!(p.mu >= 0 && p.kp > 0 && p.kd >= 0)) c.fail(key, "needs mu >= 0, kp > 0, kd >= 0");
  return p;
}

Eigen::Vector3d vector3(const hyq::runtime::Config& c, const std::string& key, const Eigen::Vector3d& d) {
  const auto v = c.get_vector(key, 3, {d.x(), d.y(), d.z()});
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

hyq::sim::Posture read_posture(const hyq::runtime::Config& c, const std::string& key) {
  hyq::sim::Posture p;
  const auto pos = c.get_vector(key + ".base_position", 3);
  const auto ori = c.get_vector(key + ".base_orientation", 4, {1, 0, 0, 0});
  const auto q = c.get_vector(key + ".q", 12);
  p.base_position = Eigen::Vector3d(pos[0], pos[1], pos[2]);
  p.base_orientation = Eigen::Quaterniond(ori[0], ori[1], ori[2], ori[3]);
  if (p.base_orientation.norm() < 1e-6) c.fail(key + ".base_orientation", "is not a rotation");
  p.base_orientation.normalize();
  p.q = Eigen::Map<const Eigen::VectorXd>(q.data(), 12);
  return p;
}

std::uint64_t random_session_id() {
  std::random_device rd;
  return (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^ 0x9e3779b97f4a7c15ull;
}

void sleep_until_ns(std::uint64_t wall_deadline_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(wall_deadline_ns / 1000000000ull);
  ts.tv_nsec = static_cast<long>(wall_deadline_ns % 1000000000ull);
  clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
}

template <std::size_t N>
void put(std::array<double, N>& dst, std::size_t offset, const Eigen::Vector3d& v) {
  dst[offset] = v.x();
  dst[offset + 1] = v.y();
  dst[offset + 2] = v.z();
}

int run(Process& p, const CliExtras& extras) {
  const auto& cfg = p.config();
  auto& log = p.log();

  // --- the robot and the world
  std::string urdf = cfg.get<std::string>("urdf", "robot/hyq.urdf");
  if (!std::filesystem::path(urdf).is_absolute()) urdf = Process::config_path(urdf);
  // The system's joint and foot order (docs/architecture.md, "Topics").
  const auto joints = cfg.get<std::vector<std::string>>(
      "joints", {"lf_haa_joint", "lf_hfe_joint", "lf_kfe_joint", "rf_haa_joint", "rf_hfe_joint", "rf_kfe_joint",
                 "lh_haa_joint", "lh_hfe_joint", "lh_kfe_joint", "rh_haa_joint", "rh_hfe_joint", "rh_kfe_joint"});
  const auto feet = cfg.get<std::vector<std::string>>("feet", {"lf_foot", "rf_foot", "lh_foot", "rh_foot"});
  if (joints.size() != 12) cfg.fail("joints", "must name the 12 joints");
  if (feet.size() != 4) cfg.fail("feet", "must name the 4 feet");
  hyq::sim::RobotDescription robot;
  try {
    robot = hyq::sim::RobotDescription::from_urdf_file(urdf, joints, feet);
  } catch (const std::runtime_error& e) {
    throw StartupError(e.what());
  }

  hyq::sim::SimParams sp;
  sp.dt = cfg.get<double>("control_period_s", 0.001);
  sp.substeps = cfg.get<int>("physics_substeps", 1);
  if (!(sp.dt > 0 && sp.dt <= 0.01)) cfg.fail("control_period_s", "must be in (0, 0.01]");
  if (sp.substeps < 1 || sp.substeps > 100) cfg.fail("physics_substeps", "must be 1..100");
  const auto solver = cfg.get<std::string>("solver", "step");
  if (solver != "step" && solver != "quickstep") cfg.fail("solver", "must be step or quickstep");
  sp.quickstep = solver == "quickstep";
  sp.quickstep_iterations = cfg.get<int>("quickstep_iterations", sp.quickstep_iterations);
  sp.foot = read_contact(cfg, "contact.foot", {1.0, 1e6, 100});
  sp.leg = read_contact(cfg, "contact.lowerleg", {1.0, 1e6, 100});
  sp.body = read_contact(cfg, "contact.other", {1.5, 1e6, 100});
  sp.self_collision = cfg.get<bool>("contact.self_collision", true);
  // (the file's value is read, and so checked, even when the command line's wins)
  const std::string configured_world = cfg.get<std::string>("world.kind", "flat");
  const std::string world_kind = extras.world.empty() ? configured_world : extras.world;
  if (world_kind == "bridge") {
    sp.world.kind = hyq::sim::WorldParams::Kind::bridge;
  } else if (world_kind != "flat") {
    cfg.fail("world.kind", "must be flat or bridge");
  }
  sp.world.height = cfg.get<double>("world.bridge.height", sp.world.height);
  sp.world.bridge_length = cfg.get<double>("world.bridge.length", sp.world.bridge_length);
  sp.world.bridge_width = cfg.get<double>("world.bridge.width", sp.world.bridge_width);
  sp.world.bridge_start_x = cfg.get<double>("world.bridge.start_x", sp.world.bridge_start_x);
  sp.world.platform_length = cfg.get<double>("world.bridge.platform_length", sp.world.platform_length);
  sp.world.platform_width = cfg.get<double>("world.bridge.platform_width", sp.world.platform_width);

  // --- modes and safety
  bool lockstep = cfg.get<std::string>("mode", "lockstep") == "lockstep";
  if (extras.lockstep) lockstep = true;
  if (extras.realtime) lockstep = false;
  const double lockstep_timeout_s = cfg.get<double>("lockstep.timeout_s", 0.5);
  const int command_delay = cfg.get<int>("lockstep.command_delay_steps", 1);
  if (command_delay < 0 || command_delay > hyq::sim::CommandDelayLine::kMaxDelaySteps)
    cfg.fail("lockstep.command_delay_steps", "must be 0.." + std::to_string(hyq::sim::CommandDelayLine::kMaxDelaySteps));
  const double degraded_timeout_s = cfg.get<double>("lockstep.degraded_timeout_s", 0.001);
  const double follower_lag_s = cfg.get<double>("lockstep.follower_lag_s", 0.5);
  const double follower_timeout_s = cfg.get<double>("lockstep.follower_timeout_s", 5.0);
  // a follower reports every kProgressPeriodNs: the lag must leave room for two reports
  if (!(follower_lag_s >= 2e-9 * hyq::runtime::Process::kProgressPeriodNs))
    cfg.fail("lockstep.follower_lag_s", "must be at least two progress periods (0.1 s)");
  if (!(follower_timeout_s > 0.0 && follower_timeout_s <= 3600.0))
    cfg.fail("lockstep.follower_timeout_s", "must be in (0, 3600] s");
  const auto watchdog_ns = static_cast<std::uint64_t>(std::llround(cfg.get<double>("watchdog.timeout_s", 0.010) * 1e9));
  const double watchdog_damping = cfg.get<double>("watchdog.damping", 40.0);
  const double stop_after_s = cfg.get<double>("stop_after_s", 0.0);
  bool paused = cfg.get<bool>("start_paused", false);
  const auto dt_ns = static_cast<std::uint64_t>(std::llround(sp.dt * 1e9));
  const std::uint64_t stop_after_ns =
      stop_after_s > 0 ? static_cast<std::uint64_t>(std::llround(stop_after_s * 1e9)) : 0;

  // --- the robot's imperfections (sim/include/hyq/sim/robot_io.hpp): every
  // seeded draw from one source, the model error first, so a seed is a robot.
  const std::uint64_t configured_seed = cfg.get<std::uint64_t>("seed", 1);
  const std::uint64_t seed = extras.seed ? *extras.seed : configured_seed;
  hyq::sim::NoiseSource noise(seed);
  hyq::sim::ModelErrorParams mp;
  mp.payload_mass = cfg.get<double>("model_error.payload_mass_kg", 0.0);
  mp.payload_position = vector3(cfg, "model_error.payload_position", Eigen::Vector3d::Zero());
  mp.link_mass_error = cfg.get<double>("model_error.link_mass_error", 0.0);
  try {
    hyq::sim::apply_model_error(mp, noise, robot);
  } catch (const std::invalid_argument& e) {
    cfg.fail("model_error", e.what());
  }
  const bool noisy = cfg.get<bool>("noise.enabled", false);
  const double scale = cfg.get<double>("noise.scale", 1.0);
  if (!(scale >= 0)) cfg.fail("noise.scale", "must be >= 0");
  const double k = noisy ? scale : 0.0;  // every noise, bias and drift figure times this
  hyq::sim::ImuParams ip;
  ip.gyro_std = k * cfg.get<double>("noise.gyro_std", 0.0);
  ip.accel_std = k * cfg.get<double>("noise.accel_std", 0.0);
  ip.gyro_bias = k * vector3(cfg, "noise.gyro_bias", Eigen::Vector3d::Zero());
  ip.accel_bias = k * vector3(cfg, "noise.accel_bias", Eigen::Vector3d::Zero());
  ip.gyro_bias_walk = k * cfg.get<double>("noise.gyro_bias_walk", 0.0);
  ip.accel_bias_walk = k * cfg.get<double>("noise.accel_bias_walk", 0.0);
  ip.orientation_std = k * cfg.get<double>("noise.orientation_std", 0.0);
  ip.tilt_drift_std = k * cfg.get<double>("noise.orientation_drift.tilt_std", 0.0);
  ip.tilt_drift_time_s = cfg.get<double>("noise.orientation_drift.tilt_time_constant_s", 10.0);
  ip.yaw_drift_rate = k * cfg.get<double>("noise.orientation_drift.yaw_rate", 0.0);
  ip.yaw_drift_walk = k * cfg.get<double>("noise.orientation_drift.yaw_walk", 0.0);
  if (!(ip.tilt_drift_time_s > 0)) cfg.fail("noise.orientation_drift.tilt_time_constant_s", "must be > 0");
  ip.has_orientation = cfg.get<bool>("imu_has_orientation", true);
  const Eigen::Vector3d mount_rpy = vector3(cfg, "imu_mount.rpy", Eigen::Vector3d::Zero());
  ip.mount.translation() = vector3(cfg, "imu_mount.position", Eigen::Vector3d::Zero());
  ip.mount.linear() = (Eigen::AngleAxisd(mount_rpy.z(), Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(mount_rpy.y(), Eigen::Vector3d::UnitY()) *
                       Eigen::AngleAxisd(mount_rpy.x(), Eigen::Vector3d::UnitX()))
                          .toRotationMatrix();
  const Eigen::Quaterniond mount_q(ip.mount.linear());
  hyq::sim::ImuModel imu_model(ip, Eigen::Vector3d(0, 0, -9.81));
  hyq::sim::EncoderParams ep;
  ep.q_std = k * cfg.get<double>("noise.encoder_q_std", 0.0);
  ep.qd_std = k * cfg.get<double>("noise.encoder_qd_std", 0.0);
  // (every key is read whether or not noise is on: an unread key is refused)
  const double counts_per_rev = cfg.get<double>("noise.encoder_counts_per_rev", 0.0);
  const bool differentiate = cfg.get<bool>("noise.encoder_velocity.differentiate", false);
  ep.counts_per_rev = noisy ? counts_per_rev : 0.0;
  ep.differentiate = noisy && differentiate;
  ep.velocity_filter_hz = cfg.get<double>("noise.encoder_velocity.filter_hz", 0.0);
  hyq::sim::TorqueSensorParams tp;
  tp.noise_std = k * cfg.get<double>("noise.torque.noise_std", 0.0);
  tp.offset_std = k * cfg.get<double>("noise.torque.offset_std", 0.0);
  tp.scale_error_std = k * cfg.get<double>("noise.torque.scale_error_std", 0.0);
  hyq::sim::ActuatorParams ap;
  ap.bandwidth_hz = cfg.get<double>("actuators.bandwidth_hz", 0.0);
  ap.limit_velocity = cfg.get<bool>("actuators.limit_velocity", false);
  Eigen::VectorXd effort(12), velocity(12);
  for (int i = 0; i < 12; ++i) {
    effort[i] = robot.joints[i].effort;
    velocity[i] = robot.joints[i].velocity;
  }
  std::optional<hyq::sim::EncoderModel> encoders;
  std::optional<hyq::sim::TorqueSensorModel> torque_sensors;
  std::optional<hyq::sim::ActuatorModel> actuators;
  try {
    encoders.emplace(ep, 12);
    torque_sensors.emplace(tp, 12, noise);
    actuators.emplace(ap, effort, velocity);
  } catch (const std::invalid_argument& e) {
    cfg.fail("noise / actuators", e.what());
  }

  hyq::sim::SimWorld world(robot, sp);
  const hyq::sim::Posture initial = read_posture(cfg, "initial_posture");
  world.reset(initial);

  const std::uint64_t session = random_session_id();
  p.status().set_session(session);

  p.reject_unused_config();  // every key is read by now, before any endpoint exists
  // --- DDS
  auto js_writer = p.make_writer<hyq::msg::JointStatePubSubType>(topic::joint_state);
  auto imu_writer = p.make_writer<hyq::msg::ImuPubSubType>(topic::imu);
  {
    // the states a follower may lag by must still be in the writers' history
    const auto depth = js_writer.raw()->get_qos().history().depth;
    const double history_s = depth * sp.dt;
    if (!(follower_lag_s + 1e-9 * hyq::runtime::Process::kProgressPeriodNs <= 0.9 * history_s))
      cfg.fail("lockstep.follower_lag_s", "plus one progress period must be within 90 % of the robot writers' history (" +
                                              std::to_string(depth) + " states, " + std::to_string(history_s) + " s)");
  }
  auto gt_writer = p.make_writer<hyq::msg::GroundTruthPubSubType>(topic::ground_truth);
  hyq::runtime::Reader<hyq::msg::TorqueCommandPubSubType> cmd_reader{
      p.reader_for<hyq::msg::TorqueCommandPubSubType>(topic::torque_command)};
  hyq::runtime::Reader<hyq::msg::DisturbancePubSubType> dist_reader{
      p.reader_for<hyq::msg::DisturbancePubSubType>(topic::disturbance)};
  hyq::runtime::Reader<hyq::msg::SimControlPubSubType> ctl_reader{
      p.reader_for<hyq::msg::SimControlPubSubType>(topic::sim_control)};
  hyq::runtime::Reader<hyq::msg::LockstepProgressPubSubType> progress_reader{
      p.reader_for<hyq::msg::LockstepProgressPubSubType>(topic::lockstep_progress)};

  auto& st = p.status();
  const auto c_steps = st.add_counter("sim_steps");
  const auto c_missed = st.add_counter("torque_commands_missed");
  const auto c_nan = st.add_counter("rejected_nan");
  const auto c_session = st.add_counter("rejected_session");
  const auto c_future = st.add_counter("rejected_future_stamp");
  const auto c_watchdog = st.add_counter("watchdog_trips");
  const auto c_dist = st.add_counter("disturbances");
  const auto c_dist_rejected = st.add_counter("rejected_disturbances");
  const auto c_resync = st.add_counter("startup_resends");
  const auto c_rt_median = st.add_counter("round_trip_median_ns");
  const auto c_rt_p99 = st.add_counter("round_trip_p99_ns");
  const auto c_follower_holds = st.add_counter("follower_holds");
  const auto c_follower_timeouts = st.add_counter("follower_timeouts");
  // longest robot time a step was driven by a command older than the
  // previous state's (0 when every step had its fresh command)
  const auto c_gap = st.add_counter("longest_command_gap_ns");
  const auto c_wall = st.add_counter("stepping_wall_ns");  // wall time from the first step to the last
  const auto c_overruns = st.add_counter("realtime_overruns");  // the realtime schedule slipped

  log.info("{} mode, world '{}', dt {} s x {} substeps, session {:016x}, seed {}",
           lockstep ? "lockstep" : "realtime", world_kind, sp.dt, sp.substeps, session, seed);

  hyq::msg::JointState js;
  hyq::msg::Imu imu;
  hyq::msg::GroundTruth gt;
  hyq::msg::TorqueCommand cmd;
  hyq::msg::Disturbance dist;
  hyq::msg::SimControl ctl;
  js.header().session_id(session);
  imu.header().session_id(session);
  gt.header().session_id(session);

  struct ActiveWrench {
    int body;
    Eigen::Vector3d force, torque;
    std::uint64_t start_ns, end_ns;
  };
  std::vector<ActiveWrench> wrenches;
  wrenches.reserve(64);  // a force ramp of a scenario is sent ahead as one disturbance per level

  std::uint64_t t_ns = 0;
  Eigen::VectorXd tau_wanted = Eigen::VectorXd::Zero(12);   // the command in effect, or the damping
  Eigen::VectorXd tau_applied = Eigen::VectorXd::Zero(12);  // what the actuators give
  Eigen::VectorXd q_measured(12), qd_measured(12), tau_measured(12);
  // In lockstep the command answering state k drives the steps from state
  // k + delay on; in real time the transport is the delay (0 added).
  hyq::sim::CommandDelayLine commands(lockstep ? command_delay : 0, dt_ns, 12);
  const std::uint64_t arrival_delay_ns = commands.delay_steps() > 1 ? (commands.delay_steps() - 1) * dt_ns : 0;
  Eigen::VectorXd tau_received(12);
  std::optional<std::uint64_t> last_cmd_stamp;
  bool damping = true;      // until the first command
  bool degraded = false;    // lockstep after a miss: short waits
  bool finished = false;
  std::uint8_t last_mode = hyq::msg::BACKEND_DAMPING;

  // The joint state first: it is what the 1 kHz loop answers, and every
  // notification of a reader costs the writer a wake-up; the estimator pairs
  // the joint state and the IMU by stamp, in either order.
  auto write_state = [&] {
    js_writer.write(js);
    imu_writer.write(imu);
    gt_writer.write(gt);
  };
  auto publish_state = [&](std::uint64_t stamp) {
    const auto& s = world.state();
    js.header().stamp_ns(stamp);
    js.mode(last_mode);
    js.lockstep(lockstep);
    encoders->measure(s.q, s.qd, sp.dt, noise, q_measured, qd_measured);
    torque_sensors->measure(tau_applied, noise, tau_measured);
    for (int i = 0; i < 12; ++i) {
      js.q()[i] = q_measured[i];
      js.qd()[i] = qd_measured[i];
      js.tau()[i] = tau_measured[i];
    }
    hyq::sim::BaseMotion motion;
    motion.orientation = s.base_orientation;
    motion.angular_velocity = s.base_angular_velocity;
    motion.angular_acceleration = s.base_angular_acceleration;
    motion.linear_acceleration = s.base_linear_acceleration;
    const hyq::sim::ImuReading r = imu_model.measure(motion, sp.dt, noise);
    imu.header().stamp_ns(stamp);
    imu.has_orientation(r.has_orientation);
    imu.orientation() = {r.orientation.w(), r.orientation.x(), r.orientation.y(), r.orientation.z()};
    if (!r.has_orientation) imu.orientation() = {1, 0, 0, 0};
    imu.angular_velocity() = {r.angular_velocity.x(), r.angular_velocity.y(), r.angular_velocity.z()};
    imu.linear_acceleration() = {r.linear_acceleration.x(), r.linear_acceleration.y(), r.linear_acceleration.z()};
    imu.mount_position() = {ip.mount.translation().x(), ip.mount.translation().y(), ip.mount.translation().z()};
    imu.mount_orientation() = {mount_q.w(), mount_q.x(), mount_q.y(), mount_q.z()};

    gt.header().stamp_ns(stamp);
    put(gt.base_position(), 0, s.base_position);
    gt.base_orientation() = {s.base_orientation.w(), s.base_orientation.x(), s.base_orientation.y(),
                             s.base_orientation.z()};
    put(gt.base_linear_velocity(), 0, s.base_linear_velocity);
    put(gt.base_angular_velocity(), 0, s.base_angular_velocity);
    put(gt.com_position(), 0, s.com);
    put(gt.com_velocity(), 0, s.com_velocity);
    for (int f = 0; f < 4; ++f) {
      put(gt.feet_position(), 3 * f, s.feet[f]);
      put(gt.foot_force(), 3 * f, s.foot_force[f]);
      gt.foot_contact()[f] = s.foot_contact[f];
    }
    gt.non_foot_contact(s.non_foot_contact);
    gt.non_foot_contact_links(s.non_foot_contact_bodies);
    gt.self_contact_links(s.self_contact_bodies);
    write_state();
    p.status().set_stamp(stamp);
  };

  // A command is applied only when it is whole, finite, ours and not from the future.
  auto accept = [&](const hyq::msg::TorqueCommand& c) {
    if (c.header().session_id() != session) {
      st.increment(c_session);
      return false;
    }
    if (!hyq::runtime::all_finite(c.tau())) {
      st.increment(c_nan);
      return false;
    }
    if (c.header().stamp_ns() > t_ns) {
      st.increment(c_future);
      return false;
    }
    return true;
  };

  bool world_reset_pending = false;  // a reset came: the lockstep cycle restarts from it
  auto handle_events = [&] {
    while (ctl_reader.take(ctl)) {
      switch (ctl.command()) {
        case hyq::msg::SIM_PAUSE:
          paused = true;
          log.info("paused at t = {:.3f} s", t_ns * 1e-9);
          break;
        case hyq::msg::SIM_RESUME:
          paused = false;
          st.set_state(damping ? ProcessState::degraded : ProcessState::running, lockstep ? "lockstep" : "realtime");
          log.info("resumed at t = {:.3f} s", t_ns * 1e-9);
          break;
        case hyq::msg::SIM_RESET: {
          hyq::sim::Posture post = initial;
          if (ctl.has_posture()) {
            const auto& bp = ctl.base_position();
            const auto& bo = ctl.base_orientation();
            if (!hyq::runtime::all_finite(ctl.q()) || !hyq::runtime::all_finite(bp) ||
                !hyq::runtime::all_finite(bo)) {
              log.warn("reset with a non-finite posture rejected");
              break;
            }
            post.base_position = Eigen::Vector3d(bp[0], bp[1], bp[2]);
            post.base_orientation = Eigen::Quaterniond(bo[0], bo[1], bo[2], bo[3]).normalized();
            post.q = Eigen::Map<const Eigen::VectorXd>(ctl.q().data(), 12);
          }
          world.reset(post);
          encoders->reset();
          actuators->reset();
          wrenches.clear();
          world_reset_pending = true;
          log.info("reset at t = {:.3f} s", t_ns * 1e-9);
          break;
        }
      }
    }
    while (dist_reader.take(dist)) {
      const int body = world.robot().body_of_link(dist.body().to_string());
      if (body < 0 || !hyq::runtime::all_finite(dist.force()) || !hyq::runtime::all_finite(dist.torque())) {
        st.increment(c_dist_rejected);
        log.warn("disturbance on '{}' rejected (unknown link or non-finite wrench)", dist.body().to_string());
        continue;
      }
      const std::uint64_t start = dist.start_ns() == 0 ? t_ns : dist.start_ns();
      // expired pushes go first; only a full list of pending ones drops its oldest
      wrenches.erase(std::remove_if(wrenches.begin(), wrenches.end(), [&](const ActiveWrench& w) { return w.end_ns <= t_ns; }),
                     wrenches.end());
      if (wrenches.size() == wrenches.capacity()) wrenches.erase(wrenches.begin());
      wrenches.push_back({body, Eigen::Vector3d(dist.force()[0], dist.force()[1], dist.force()[2]),
                          Eigen::Vector3d(dist.torque()[0], dist.torque()[1], dist.torque()[2]), start,
                          start + dist.duration_ns()});
      st.increment(c_dist);
      log.info("disturbance on '{}': force ({:.1f}, {:.1f}, {:.1f}) N from t = {:.3f} s for {:.3f} s",
               dist.body().to_string(), dist.force()[0], dist.force()[1], dist.force()[2], start * 1e-9,
               dist.duration_ns() * 1e-9);
    }
  };

  // Lockstep needs its controller before the first step.
  if (lockstep) {
    st.set_state(ProcessState::waiting, "waiting for a torque-command writer");
    while (!p.stop_requested() && (cmd_reader.matched() < 1 || js_writer.matched() < 1))
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  st.set_state(ProcessState::running, lockstep ? "lockstep" : "realtime");

  std::uint64_t wall_tick = hyq::runtime::wall_ns();
  std::uint64_t wall_first_step = 0;
  bool published = false;  // state t_ns is out
  std::uint64_t published_at = 0;       // monotonic, for the lockstep timeout
  std::uint64_t published_at_utc = 0;   // system clock, as DDS stamps receptions
  auto round_trip = std::make_unique<hyq::runtime::LatencyHistogram>();  // state out -> its command in

  auto publish = [&] {
    published_at = hyq::runtime::wall_ns();
    eprosima::fastrtps::rtps::Time_t now_utc;
    eprosima::fastrtps::rtps::Time_t::now(now_utc);
    published_at_utc = static_cast<std::uint64_t>(now_utc.to_ns());
    publish_state(t_ns);
    published = true;
  };
  auto resend = write_state;  // the same state again, unchanged

  // One physics step from t_ns with the current command (or damping).
  auto physics_step = [&] {
    // The command in effect reached the joints `arrival_delay_ns` after its
    // stamp (one control period of a lockstep delay is the step it overlaps).
    const hyq::sim::CommandDelayLine::Entry* due = commands.due(t_ns);
    const bool stale = !due || t_ns - due->stamp_ns - arrival_delay_ns >= watchdog_ns;
    if (due) {
      const std::uint64_t age = t_ns - due->stamp_ns, fresh = commands.delay_ns();
      if (age > fresh && age - fresh > st.counter(c_gap)) st.set(c_gap, age - fresh);
    }
    if (stale && !damping) {
      damping = true;
      st.increment(c_watchdog);
      st.set_state(ProcessState::degraded, "watchdog: no torque command, damping only");
      log.warn("watchdog: no torque command for {:.1f} ms of robot time at t = {:.3f} s: joint damping only",
               watchdog_ns * 1e-6, t_ns * 1e-9);
    } else if (!stale && damping) {
      damping = false;
      st.set_state(ProcessState::running, lockstep ? "lockstep" : "realtime");
      log.info("torque commands at t = {:.3f} s: control resumed", t_ns * 1e-9);
    }
    if (damping) {
      tau_wanted = -watchdog_damping * world.state().qd;
      last_mode = hyq::msg::BACKEND_DAMPING;
    } else {
      tau_wanted = due->tau;
      last_mode = hyq::msg::BACKEND_TORQUE;
    }
    actuators->apply(tau_wanted, world.state().qd, sp.dt, tau_applied);
    for (auto it = wrenches.begin(); it != wrenches.end();) {
      if (t_ns >= it->end_ns) {
        it = wrenches.erase(it);
        continue;
      }
      if (t_ns >= it->start_ns) world.add_wrench(it->body, it->force, it->torque);
      ++it;
    }
    world.step(tau_applied);
    t_ns += dt_ns;
    st.increment(c_steps);
  };

  auto report_gauges = [&] {
    st.set(c_rt_median, static_cast<std::uint64_t>(round_trip->percentile(0.5) * 1e3));
    st.set(c_rt_p99, static_cast<std::uint64_t>(round_trip->percentile(0.99) * 1e3));
  };
  auto finish_if_done = [&] {
    if (!stop_after_ns || t_ns < stop_after_ns) return false;
    finished = true;
    const double wall_s = (hyq::runtime::wall_ns() - wall_first_step) * 1e-9;
    st.set(c_wall, hyq::runtime::wall_ns() - wall_first_step);
    report_gauges();
    st.set_state(ProcessState::waiting, "finished");
    p.publish_status();
    if (lockstep)
      log.info("stopped stepping at t = {:.3f} s ({} steps) after {:.2f} s wall (real-time factor {:.1f}); "
               "round trip state -> command median {:.0f} us, p99 {:.0f} us",
               t_ns * 1e-9, st.counter(c_steps), wall_s, t_ns * 1e-9 / wall_s, round_trip->percentile(0.5),
               round_trip->percentile(0.99));
    else
      log.info("stopped stepping at t = {:.3f} s ({} steps) after {:.2f} s wall; {} steps without their command",
               t_ns * 1e-9, st.counter(c_steps), wall_s, st.counter(c_missed));
    return true;
  };

  if (!lockstep) {
    // --- real time: steps paced by the wall clock, with the newest command
    while (!p.stop_requested()) {
      handle_events();
      if (paused || finished) {
        if (paused) st.set_state(ProcessState::waiting, "paused");
        ctl_reader.wait(std::chrono::milliseconds(20));
        wall_tick = hyq::runtime::wall_ns();
        continue;
      }
      if (!published) publish();
      const std::uint64_t stamp = t_ns;
      wall_tick += dt_ns;
      sleep_until_ns(wall_tick);
      const std::uint64_t step_start = hyq::runtime::wall_ns();
      if (wall_first_step == 0) wall_first_step = step_start;
      // Behind the wall clock (the machine stalled us): the schedule slips
      // rather than bursting steps, so the controllers still get a whole
      // control period for each state, as on the robot. Counted.
      if (step_start > wall_tick + 2 * dt_ns) {
        wall_tick = step_start;
        st.increment(c_overruns);
      }
      bool answered = false;
      while (cmd_reader.take(cmd)) {
        if (!accept(cmd)) continue;
        if (!last_cmd_stamp || cmd.header().stamp_ns() >= *last_cmd_stamp) {
          for (int i = 0; i < 12; ++i) tau_received[i] = cmd.tau()[i];
          commands.push(cmd.header().stamp_ns(), tau_received);
          last_cmd_stamp = cmd.header().stamp_ns();
          answered = cmd.header().stamp_ns() == stamp;
        }
      }
      if (!answered && last_cmd_stamp) st.increment(c_missed);
      physics_step();
      st.record_step(t_ns, (hyq::runtime::wall_ns() - step_start) * 1e-3);
      publish();
      if ((st.counter(c_steps) & 1023) == 0) report_gauges();
      finish_if_done();
    }
    return 0;
  }

  // --- lockstep, driven by the answers: the command's delivery thread
  // applies it, steps and publishes the next state (no hand-over to another
  // thread on the 1 kHz path). The main thread handles events, and a step
  // whose answer does not come within the timeout (then it goes on with the
  // command it has, counted as missed).
  std::mutex step_mutex;  // everything below, and the world
  std::uint64_t awaiting = 0;     // stamp of the published state whose answer is due
  bool cycling = false;           // states are out and answers expected
  bool answered_while_paused = false;
  std::uint64_t deadline = 0;     // wall time the answer is due by

  // Readers off the control loop that must see every state (the estimator
  // under a posture script, the recorder) report how far they have read; the
  // next step waits while one of them is more than follower_lag_s behind, so
  // that the writers' history (1000 states) always holds what it has not
  // read yet. A follower silent for follower_timeout_s of wall time (killed)
  // is not waited for again until it reports.
  hyq::runtime::LockstepFollowers followers;
  hyq::msg::LockstepProgress progress;
  eprosima::fastdds::dds::SampleInfo progress_info;
  const auto follower_lag_ns = static_cast<std::uint64_t>(std::llround(follower_lag_s * 1e9));
  const auto follower_timeout_ns = static_cast<std::uint64_t>(std::llround(follower_timeout_s * 1e9));
  bool held = false;              // answered, but a follower is behind
  bool hold_logged = false;
  std::uint64_t held_since = 0;   // wall time
  std::string held_for;           // the follower the hold began for
  auto follower_behind = [&]() -> const hyq::runtime::LockstepFollowers::Follower* {
    while (progress_reader.take(progress, progress_info)) {
      hyq::runtime::LockstepFollowers::Key key{};
      const auto& handle = progress_info.publication_handle.value;
      for (std::size_t i = 0; i < key.size(); ++i) key[i] = handle[i];
      followers.report(key, progress.name().to_string(), progress.header().session_id(), progress.header().stamp_ns(),
                       hyq::runtime::wall_ns());
    }
    return followers.behind(t_ns, session, follower_lag_ns);
  };

  auto arm_deadline = [&] {
    const double wait_s = degraded ? degraded_timeout_s : lockstep_timeout_s;
    deadline = hyq::runtime::wall_ns() + static_cast<std::uint64_t>(wait_s * 1e9);
  };
  // After the answer to `awaiting` (or its timeout): advance one step.
  auto advance = [&] {
    const std::uint64_t step_start = hyq::runtime::wall_ns();
    if (command_delay >= 1) {
      // the step from `awaiting` is done (with the previous command): send
      // its result, then compute the next step with the command just come,
      // while the controller answers
      publish();
      awaiting = t_ns;
      if (!finish_if_done()) physics_step();
    } else {
      physics_step();
      publish();
      awaiting = t_ns;
      finish_if_done();
    }
    st.record_step(t_ns, (hyq::runtime::wall_ns() - step_start) * 1e-3);
    if ((st.counter(c_steps) & 1023) == 0) report_gauges();
    arm_deadline();
  };
  // Every step on goes through here: held while a follower is behind.
  auto advance_or_hold = [&] {
    if (const auto* late = follower_behind()) {
      held_for = late->name;
      held = true;
      hold_logged = false;
      held_since = hyq::runtime::wall_ns();
      st.increment(c_follower_holds);
      return;
    }
    advance();
  };
  // (Re)starts the cycle from the current world state.
  auto start_cycle = [&] {
    held = false;
    publish();
    awaiting = t_ns;
    if (wall_first_step == 0) wall_first_step = hyq::runtime::wall_ns();
    if (command_delay >= 1 && !finish_if_done()) physics_step();
    cycling = true;
    arm_deadline();
  };

  eprosima::fastdds::dds::SampleInfo info;
  cmd_reader.on_data([&] {
    std::lock_guard<std::mutex> lock(step_mutex);
    bool answered = false;
    std::uint64_t received_utc = 0;
    while (cmd_reader.take(cmd, info)) {
      if (!accept(cmd) || cmd.header().stamp_ns() != awaiting) continue;  // late answers to older states
      answered = true;
      received_utc = static_cast<std::uint64_t>(info.reception_timestamp.to_ns());
      for (int i = 0; i < 12; ++i) tau_received[i] = cmd.tau()[i];
    }
    if (!answered || !cycling || finished || held) return;
    commands.push(awaiting, tau_received);
    // from the state's write to the command's arrival in this process
    round_trip->add(received_utc > published_at_utc ? (received_utc - published_at_utc) * 1e-3 : 0.0);
    last_cmd_stamp = awaiting;
    degraded = false;
    if (paused) {
      answered_while_paused = true;
      return;
    }
    advance_or_hold();
  });

  int busy_tries = 0;
  while (!p.stop_requested()) {
    {
      // Rather than wait for the step under way, look again in 1 ms: a
      // waiter here costs the delivery thread a futex wake and a context
      // switch when it unlocks. Busy means running; but after 10 busy looks
      // in a row wait for the lock, so that an event (pause, reset) is
      // handled within ~10 ms of wall time however fast the steps follow.
      std::unique_lock<std::mutex> lock(step_mutex, std::try_to_lock);
      if (!lock.owns_lock() && ++busy_tries < 10) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        continue;
      }
      if (!lock.owns_lock()) lock.lock();
      busy_tries = 0;
      const bool was_paused = paused;
      const std::uint64_t before = t_ns;
      handle_events();
      if (t_ns != before || (world_reset_pending)) {
        world_reset_pending = false;
        if (cycling) start_cycle();  // a reset: start again from the new state
      }
      if (!paused && !finished) {
        if (!cycling) {
          start_cycle();
        } else if (was_paused) {
          if (answered_while_paused) advance_or_hold();
          else arm_deadline();
          answered_while_paused = false;
        } else if (held) {
          const auto* late = follower_behind();
          if (late && !hold_logged && hyq::runtime::wall_ns() - held_since > 1'000'000'000) {
            log.info("t = {:.3f} s: waiting for {}, which has read up to t = {:.3f} s", t_ns * 1e-9, late->name,
                     late->stamp_ns * 1e-9);
            hold_logged = true;
          }
          // one that has not reported for the timeout is gone (killed)
          while (late && hyq::runtime::wall_ns() - late->reported_at_ns > follower_timeout_ns) {
            st.increment(c_follower_timeouts);
            log.warn("{} has reported nothing past t = {:.3f} s for {:.1f} s of wall time: going on without it",
                     late->name, late->stamp_ns * 1e-9, follower_timeout_s);
            followers.forget(late->key);
            late = follower_behind();
          }
          if (!late) {
            held = false;
            const double held_s = (hyq::runtime::wall_ns() - held_since) * 1e-9;
            if (held_s > 0.1) log.info("t = {:.3f} s: held {:.2f} s for {}", t_ns * 1e-9, held_s, held_for);
            advance();
          }
        } else if (hyq::runtime::wall_ns() >= deadline) {
          if (!last_cmd_stamp) {
            // Nothing answered since start: the controller may still be
            // discovering us. Send the state again rather than go on without it.
            st.increment(c_resync);
            resend();
            arm_deadline();
          } else {
            st.increment(c_missed);
            if (!degraded) {
              degraded = true;
              log.warn("no torque command for t = {:.3f} s within {:.3f} s of wall time", awaiting * 1e-9,
                       lockstep_timeout_s);
            }
            advance_or_hold();
          }
        }
      } else if (paused) {
        st.set_state(ProcessState::waiting, "paused");
      }
    }
    std::this_thread::sleep_for(degraded ? std::chrono::microseconds(200) : std::chrono::milliseconds(2));
  }
  // No callback may outlive what it uses.
  cmd_reader.stop_callbacks();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CliExtras extras;
  return hyq::runtime::run_process(
      "hyq_sim", argc, argv,
      [&](CLI::App& app) {
        auto* ls = app.add_flag("--lockstep", extras.lockstep, "Each step waits for the command answering the last state");
        auto* rt = app.add_flag("--realtime", extras.realtime, "Steps paced at the wall-clock control rate");
        ls->excludes(rt);
        app.add_option("--seed", extras.seed, "Seed of the sensor noise");
        app.add_option("--world", extras.world, "flat or bridge");
      },
      [&](Process& p) { return run(p, extras); });
}
