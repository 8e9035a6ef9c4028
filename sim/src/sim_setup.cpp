#include "sim_setup.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "hyq/model/types.hpp"
#include "hyq/runtime/posture.hpp"
#include "hyq/runtime/process.hpp"

namespace hyq::sim {

namespace {

using hyq::runtime::Config;

ContactParams read_contact(const Config& c, const std::string& key, const ContactParams& d) {
  ContactParams p;
  p.mu = c.get<double>(key + ".mu", d.mu);
  p.kp = c.get<double>(key + ".kp", d.kp);
  p.kd = c.get<double>(key + ".kd", d.kd);
  if (!(p.mu >= 0 && p.kp > 0 && p.kd >= 0)) c.fail(key, "needs mu >= 0, kp > 0, kd >= 0");
  return p;
}

Eigen::Vector3d vector3(const Config& c, const std::string& key, const Eigen::Vector3d& d) {
  const auto v = c.get_vector(key, 3, {d.x(), d.y(), d.z()});
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

Posture sim_posture(const Config& c, const std::string& key) {
  const hyq::runtime::Posture named = hyq::runtime::read_posture(c, key);
  Posture p;
  p.base_position = named.base_position;
  p.base_orientation = named.base_orientation;
  p.q = named.q;
  return p;
}

RobotDescription read_robot(const Config& cfg) {
  std::string urdf = cfg.get<std::string>("urdf", "robot/hyq.urdf");
  if (!std::filesystem::path(urdf).is_absolute()) urdf = hyq::runtime::Process::config_path(urdf);
  // The system's joint and foot order (docs/architecture.md, "Topics").
  const auto joints = cfg.get<std::vector<std::string>>("joints", hyq::model::urdf_joint_names());
  const auto feet = cfg.get<std::vector<std::string>>("feet", hyq::model::foot_link_names());
  if (joints.size() != 12) cfg.fail("joints", "must name the 12 joints");
  if (feet.size() != 4) cfg.fail("feet", "must name the 4 feet");
  try {
    return RobotDescription::from_urdf_file(urdf, joints, feet);
  } catch (const std::runtime_error& e) {
    throw hyq::runtime::StartupError(e.what());
  }
}

SimParams read_physics(const Config& cfg, const std::string& world) {
  SimParams sp;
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
  sp.world = read_world(world);
  return sp;
}

// The robot's imperfections (hyq/sim/robot_io.hpp); `k` scales every noise,
// bias and drift figure (0 with the noise off).
void read_imperfections(const Config& cfg, BackendParams& b) {
  const bool noisy = cfg.get<bool>("noise.enabled", false);
  const double scale = cfg.get<double>("noise.scale", 1.0);
  if (!(scale >= 0)) cfg.fail("noise.scale", "must be >= 0");
  const double k = noisy ? scale : 0.0;
  ImuParams& ip = b.imu;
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
  EncoderParams& ep = b.encoders;
  ep.q_std = k * cfg.get<double>("noise.encoder_q_std", 0.0);
  ep.qd_std = k * cfg.get<double>("noise.encoder_qd_std", 0.0);
  // (every key is read whether or not noise is on: an unread key is refused)
  const double counts_per_rev = cfg.get<double>("noise.encoder_counts_per_rev", 0.0);
  const bool differentiate = cfg.get<bool>("noise.encoder_velocity.differentiate", false);
  ep.counts_per_rev = noisy ? counts_per_rev : 0.0;
  ep.differentiate = noisy && differentiate;
  ep.velocity_filter_hz = cfg.get<double>("noise.encoder_velocity.filter_hz", 0.0);
  TorqueSensorParams& tp = b.torque_sensors;
  tp.noise_std = k * cfg.get<double>("noise.torque.noise_std", 0.0);
  tp.offset_std = k * cfg.get<double>("noise.torque.offset_std", 0.0);
  tp.scale_error_std = k * cfg.get<double>("noise.torque.scale_error_std", 0.0);
  b.actuators.bandwidth_hz = cfg.get<double>("actuators.bandwidth_hz", 0.0);
  b.actuators.limit_velocity = cfg.get<bool>("actuators.limit_velocity", false);
}

}  // namespace

SimSetup read_sim_setup(const Config& cfg, const SimCommandLine& cli) {
  SimSetup s;
  s.robot = read_robot(cfg);
  // (the file's value is read, and so checked, even when the command line's wins)
  const std::string configured_world = cfg.get<std::string>("world", "flat");
  s.world = cli.world.empty() ? configured_world : cli.world;
  s.backend.sim = read_physics(cfg, s.world);

  // --- modes and safety
  s.lockstep = cfg.get<std::string>("mode", "lockstep") == "lockstep";
  if (cli.lockstep) s.lockstep = true;
  if (cli.realtime) s.lockstep = false;
  s.lockstep_timeout_s = cfg.get<double>("lockstep.timeout_s", 0.5);
  const int command_delay = cfg.get<int>("lockstep.command_delay_steps", 1);
  if (command_delay < 0 || command_delay > CommandDelayLine::kMaxDelaySteps)
    cfg.fail("lockstep.command_delay_steps", "must be 0.." + std::to_string(CommandDelayLine::kMaxDelaySteps));
  // In real time the transport is the delay: none is added.
  s.backend.command_delay_steps = s.lockstep ? command_delay : 0;
  s.degraded_timeout_s = cfg.get<double>("lockstep.degraded_timeout_s", 0.001);
  s.follower_lag_s = cfg.get<double>("lockstep.follower_lag_s", 0.5);
  s.follower_timeout_s = cfg.get<double>("lockstep.follower_timeout_s", 5.0);
  // a follower reports every kProgressPeriodNs: the lag must leave room for two reports
  if (!(s.follower_lag_s >= 2e-9 * hyq::runtime::Process::kProgressPeriodNs))
    cfg.fail("lockstep.follower_lag_s", "must be at least two progress periods (0.1 s)");
  if (!(s.follower_timeout_s > 0.0 && s.follower_timeout_s <= 3600.0))
    cfg.fail("lockstep.follower_timeout_s", "must be in (0, 3600] s");
  s.backend.watchdog_ns = static_cast<std::uint64_t>(std::llround(cfg.get<double>("watchdog.timeout_s", 0.010) * 1e9));
  s.backend.watchdog_damping = cfg.get<double>("watchdog.damping", 40.0);
  const double stop_after_s = cfg.get<double>("stop_after_s", 0.0);
  s.stop_after_ns = stop_after_s > 0 ? static_cast<std::uint64_t>(std::llround(stop_after_s * 1e9)) : 0;
  s.start_paused = cfg.get<bool>("start_paused", false);

  // --- the robot's imperfections, every seeded draw from one source
  const std::uint64_t configured_seed = cfg.get<std::uint64_t>("seed", 1);
  s.seed = cli.seed ? *cli.seed : configured_seed;
  s.model_error.payload_mass = cfg.get<double>("model_error.payload_mass_kg", 0.0);
  s.model_error.payload_position = vector3(cfg, "model_error.payload_position", Eigen::Vector3d::Zero());
  s.model_error.link_mass_error = cfg.get<double>("model_error.link_mass_error", 0.0);
  read_imperfections(cfg, s.backend);
  s.initial = sim_posture(cfg, "initial_posture");
  return s;
}

std::unique_ptr<SimBackend> make_backend(const Config& cfg, const SimSetup& setup) {
  // The model error first, so a seed is a robot.
  NoiseSource noise(setup.seed);
  RobotDescription robot = setup.robot;
  try {
    apply_model_error(setup.model_error, noise, robot);
  } catch (const std::invalid_argument& e) {
    cfg.fail("model_error", e.what());
  }
  std::unique_ptr<SimBackend> backend;
  try {
    backend = std::make_unique<SimBackend>(std::move(robot), setup.backend, std::move(noise));
  } catch (const std::invalid_argument& e) {
    throw hyq::runtime::StartupError(cfg.origin() + ": " + e.what());
  }
  backend->reset(setup.initial);
  return backend;
}

}  // namespace hyq::sim
