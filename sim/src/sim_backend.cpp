#include "hyq/sim/sim_backend.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hyq::sim {

namespace {
Eigen::VectorXd joint_limits(const RobotDescription& robot, bool effort) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(robot.joints.size()));
  for (std::size_t i = 0; i < robot.joints.size(); ++i)
    v[static_cast<Eigen::Index>(i)] = effort ? robot.joints[i].effort : robot.joints[i].velocity;
  return v;
}
}  // namespace

SimBackend::SimBackend(RobotDescription robot, const BackendParams& params, NoiseSource noise)
    : params_(params),
      world_(robot, params.sim),
      noise_(std::move(noise)),
      imu_(params.imu, params.sim.gravity),
      encoders_(params.encoders, static_cast<int>(robot.joints.size())),
      torque_sensors_(params.torque_sensors, static_cast<int>(robot.joints.size()), noise_),
      actuators_(params.actuators, joint_limits(robot, true), joint_limits(robot, false)),
      commands_(params.command_delay_steps, static_cast<std::uint64_t>(std::llround(params.sim.dt * 1e9)),
                static_cast<int>(robot.joints.size())),
      dt_ns_(static_cast<std::uint64_t>(std::llround(params.sim.dt * 1e9))),
      // One control period of a delay is the step the command overlaps; the
      // rest it spends on its way.
      arrival_delay_ns_(commands_.delay_steps() > 1 ? (commands_.delay_steps() - 1) * dt_ns_ : 0) {
  const auto n = static_cast<Eigen::Index>(robot.joints.size());
  tau_wanted_ = Eigen::VectorXd::Zero(n);
  tau_applied_ = Eigen::VectorXd::Zero(n);
  measurement_.q = measurement_.qd = measurement_.tau = Eigen::VectorXd::Zero(n);
  pushes_.reserve(kMaxPushes);
}

void SimBackend::reset(const Posture& posture) {
  world_.reset(posture);
  encoders_.reset();
  actuators_.reset();
  pushes_.clear();
}

void SimBackend::command(std::uint64_t stamp_ns, const Eigen::VectorXd& tau) { commands_.push(stamp_ns, tau); }

bool SimBackend::push(const std::string& link, const Eigen::Vector3d& force, const Eigen::Vector3d& torque,
                      std::uint64_t start_ns, std::uint64_t duration_ns) {
  const int body = world_.robot().body_of_link(link);
  if (body < 0 || !force.allFinite() || !torque.allFinite()) return false;
  const std::uint64_t start = start_ns == 0 ? t_ns_ : start_ns;
  pushes_.erase(std::remove_if(pushes_.begin(), pushes_.end(), [&](const Push& w) { return w.end_ns <= t_ns_; }),
                pushes_.end());
  if (pushes_.size() == kMaxPushes) pushes_.erase(pushes_.begin());
  pushes_.push_back({body, force, torque, start, start + duration_ns});
  return true;
}

SimBackend::Watchdog SimBackend::step() {
  const CommandDelayLine::Entry* due = commands_.due(t_ns_);
  const bool stale = !due || t_ns_ - due->stamp_ns - arrival_delay_ns_ >= params_.watchdog_ns;
  if (due) {
    const std::uint64_t age = t_ns_ - due->stamp_ns, fresh = commands_.delay_ns();
    if (age > fresh) longest_gap_ns_ = std::max(longest_gap_ns_, age - fresh);
  }
  Watchdog change = Watchdog::unchanged;
  if (stale && !damping_) {
    damping_ = true;
    ++watchdog_trips_;
    change = Watchdog::tripped;
  } else if (!stale && damping_) {
    damping_ = false;
    change = Watchdog::resumed;
  }
  if (damping_)
    tau_wanted_ = -params_.watchdog_damping * world_.state().qd;
  else
    tau_wanted_ = due->tau;
  actuators_.apply(tau_wanted_, world_.state().qd, params_.sim.dt, tau_applied_);
  for (auto it = pushes_.begin(); it != pushes_.end();) {
    if (t_ns_ >= it->end_ns) {
      it = pushes_.erase(it);
      continue;
    }
    if (t_ns_ >= it->start_ns) world_.add_wrench(it->body, it->force, it->torque);
    ++it;
  }
  world_.step(tau_applied_);
  t_ns_ += dt_ns_;
  ++steps_;
  return change;
}

const Measurement& SimBackend::measure() {
  const WorldState& s = world_.state();
  encoders_.measure(s.q, s.qd, params_.sim.dt, noise_, measurement_.q, measurement_.qd);
  torque_sensors_.measure(tau_applied_, noise_, measurement_.tau);
  BaseMotion motion;
  motion.orientation = s.base_orientation;
  motion.angular_velocity = s.base_angular_velocity;
  motion.angular_acceleration = s.base_angular_acceleration;
  motion.linear_acceleration = s.base_linear_acceleration;
  measurement_.imu = imu_.measure(motion, params_.sim.dt, noise_);
  return measurement_;
}

}  // namespace hyq::sim
