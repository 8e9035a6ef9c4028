#include "sim_app.hpp"

#include <spdlog/spdlog.h>
#include <time.h>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>

#include <cmath>
#include <random>
#include <thread>

#include "hyq/runtime/eigen_msg.hpp"
#include "hyq/runtime/validate.hpp"

namespace hyq::sim {

namespace {

using hyq::runtime::ProcessState;
using hyq::runtime::wall_ns;
namespace topic = hyq::runtime::topic;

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

std::uint64_t seconds_to_ns(double s) { return static_cast<std::uint64_t>(std::llround(s * 1e9)); }

}  // namespace

SimApp::SimApp(hyq::runtime::Process& p, const SimSetup& setup, SimBackend& backend)
    : p_(p),
      setup_(setup),
      backend_(backend),
      session_(random_session_id()),
      js_writer_(p.make_writer<hyq::msg::JointStatePubSubType>(topic::joint_state)),
      imu_writer_(p.make_writer<hyq::msg::ImuPubSubType>(topic::imu)),
      gt_writer_(p.make_writer<hyq::msg::GroundTruthPubSubType>(topic::ground_truth)),
      cmd_reader_(p.reader_for<hyq::msg::TorqueCommandPubSubType>(topic::torque_command)),
      dist_reader_(p.reader_for<hyq::msg::DisturbancePubSubType>(topic::disturbance)),
      ctl_reader_(p.reader_for<hyq::msg::SimControlPubSubType>(topic::sim_control)),
      progress_reader_(p.reader_for<hyq::msg::LockstepProgressPubSubType>(topic::lockstep_progress)),
      tau_received_(Eigen::VectorXd::Zero(12)),
      paused_(setup.start_paused),
      round_trip_(std::make_unique<hyq::runtime::LatencyHistogram>()),
      follower_lag_ns_(seconds_to_ns(setup.follower_lag_s)),
      follower_timeout_ns_(seconds_to_ns(setup.follower_timeout_s)) {
  {
    // the states a follower may lag by must still be in the writers' history
    const auto depth = js_writer_.raw()->get_qos().history().depth;
    const double history_s = depth * setup.backend.sim.dt;
    if (!(setup.follower_lag_s + 1e-9 * hyq::runtime::Process::kProgressPeriodNs <= 0.9 * history_s))
      p.config().fail("lockstep.follower_lag_s",
                      "plus one progress period must be within 90 % of the robot writers' history (" +
                          std::to_string(depth) + " states, " + std::to_string(history_s) + " s)");
  }
  auto& st = p.status();
  st.set_session(session_);
  c_steps_ = st.add_counter("sim_steps");
  c_missed_ = st.add_counter("torque_commands_missed");
  c_nan_ = st.add_counter("rejected_nan");
  c_session_ = st.add_counter("rejected_session");
  c_future_ = st.add_counter("rejected_future_stamp");
  c_watchdog_ = st.add_counter("watchdog_trips");
  c_dist_ = st.add_counter("disturbances");
  c_dist_rejected_ = st.add_counter("rejected_disturbances");
  c_resync_ = st.add_counter("startup_resends");
  c_rt_median_ = st.add_counter("round_trip_median_ns");
  c_rt_p99_ = st.add_counter("round_trip_p99_ns");
  c_follower_holds_ = st.add_counter("follower_holds");
  c_follower_timeouts_ = st.add_counter("follower_timeouts");
  c_gap_ = st.add_counter("longest_command_gap_ns");
  c_wall_ = st.add_counter("stepping_wall_ns");       // wall time from the first step to the last
  c_overruns_ = st.add_counter("realtime_overruns");  // the realtime schedule slipped
  js_.header().session_id(session_);
  imu_.header().session_id(session_);
  // the IMU's mounting is fixed: written into the message once
  const Eigen::Isometry3d& mount = backend.imu_params().mount;
  hyq::runtime::put(imu_.mount_position(), mount.translation());
  hyq::runtime::put(imu_.mount_orientation(), Eigen::Quaterniond(mount.linear()));
  gt_.header().session_id(session_);
  const auto& sp = setup.backend.sim;
  p.log().info("{} mode, world '{}', dt {} s x {} substeps, session {:016x}, seed {}",
               setup.lockstep ? "lockstep" : "realtime", setup.world, sp.dt, sp.substeps, session_, setup.seed);
}

int SimApp::run() { return setup_.lockstep ? run_lockstep() : run_realtime(); }

// The joint state first: it is what the 1 kHz loop answers, and every
// notification of a reader costs the writer a wake-up; the estimator pairs
// the joint state and the IMU by stamp, in either order.
void SimApp::write_state() {
  js_writer_.write(js_);
  imu_writer_.write(imu_);
  gt_writer_.write(gt_);
}

void SimApp::publish() {
  eprosima::fastrtps::rtps::Time_t now_utc;
  eprosima::fastrtps::rtps::Time_t::now(now_utc);
  published_at_utc_ = static_cast<std::uint64_t>(now_utc.to_ns());
  using hyq::runtime::put;
  const std::uint64_t stamp = backend_.time_ns();
  const Measurement& m = backend_.measure();
  js_.header().stamp_ns(stamp);
  js_.mode(backend_.damping() ? hyq::msg::BACKEND_DAMPING : hyq::msg::BACKEND_TORQUE);
  js_.lockstep(setup_.lockstep);
  put(js_.q(), m.q);
  put(js_.qd(), m.qd);
  put(js_.tau(), m.tau);
  imu_.header().stamp_ns(stamp);
  imu_.has_orientation(m.imu.has_orientation);
  if (m.imu.has_orientation)
    put(imu_.orientation(), m.imu.orientation);
  else
    imu_.orientation() = {1, 0, 0, 0};
  put(imu_.angular_velocity(), m.imu.angular_velocity);
  put(imu_.linear_acceleration(), m.imu.linear_acceleration);

  const WorldState& s = backend_.truth();
  gt_.header().stamp_ns(stamp);
  put(gt_.base_position(), s.base_position);
  put(gt_.base_orientation(), s.base_orientation);
  put(gt_.base_linear_velocity(), s.base_linear_velocity);
  put(gt_.base_angular_velocity(), s.base_angular_velocity);
  put(gt_.com_position(), s.com);
  put(gt_.com_velocity(), s.com_velocity);
  for (std::size_t f = 0; f < 4; ++f) {
    put(gt_.feet_position(), s.feet[f], 3 * f);
    put(gt_.foot_force(), s.foot_force[f], 3 * f);
    gt_.foot_contact()[f] = s.foot_contact[f];
  }
  gt_.non_foot_contact(s.non_foot_contact);
  gt_.non_foot_contact_links(s.non_foot_contact_bodies);
  gt_.self_contact_links(s.self_contact_bodies);
  write_state();
  p_.status().set_stamp(stamp);
}

// A command is applied only when it is whole, finite, ours and not from the future.
bool SimApp::accept(const hyq::msg::TorqueCommand& c) {
  auto& st = p_.status();
  if (c.header().session_id() != session_) {
    st.increment(c_session_);
    return false;
  }
  if (!hyq::runtime::all_finite(c.tau())) {
    st.increment(c_nan_);
    return false;
  }
  if (c.header().stamp_ns() > backend_.time_ns()) {
    st.increment(c_future_);
    return false;
  }
  return true;
}

void SimApp::handle_control(const hyq::msg::SimControl& c) {
  auto& log = p_.log();
  const double t = backend_.time_ns() * 1e-9;
  switch (c.command()) {
    case hyq::msg::SIM_PAUSE:
      paused_ = true;
      log.info("paused at t = {:.3f} s", t);
      break;
    case hyq::msg::SIM_RESUME:
      paused_ = false;
      p_.status().set_state(backend_.damping() ? ProcessState::degraded : ProcessState::running,
                            setup_.lockstep ? "lockstep" : "realtime");
      log.info("resumed at t = {:.3f} s", t);
      break;
    case hyq::msg::SIM_RESET: {
      Posture post = setup_.initial;
      if (c.has_posture()) {
        if (!hyq::runtime::all_finite(c.q()) || !hyq::runtime::all_finite(c.base_position()) ||
            !hyq::runtime::all_finite(c.base_orientation())) {
          log.warn("reset with a non-finite posture rejected");
          break;
        }
        post.base_position = hyq::runtime::to_vec3(c.base_position());
        post.base_orientation = hyq::runtime::to_quaternion(c.base_orientation()).normalized();
        post.q = Eigen::Map<const Eigen::VectorXd>(c.q().data(), 12);
      }
      backend_.reset(post);
      world_reset_pending_ = true;
      log.info("reset at t = {:.3f} s", t);
      break;
    }
  }
}

void SimApp::handle_disturbance(const hyq::msg::Disturbance& d) {
  auto& st = p_.status();
  const std::string link = d.body().to_string();
  const Eigen::Vector3d force = hyq::runtime::to_vec3(d.force()), torque = hyq::runtime::to_vec3(d.torque());
  if (!backend_.push(link, force, torque, d.start_ns(), d.duration_ns())) {
    st.increment(c_dist_rejected_);
    p_.log().warn("disturbance on '{}' rejected (unknown link or non-finite wrench)", link);
    return;
  }
  st.increment(c_dist_);
  const std::uint64_t start = d.start_ns() == 0 ? backend_.time_ns() : d.start_ns();
  p_.log().info("disturbance on '{}': force ({:.1f}, {:.1f}, {:.1f}) N from t = {:.3f} s for {:.3f} s", link, force.x(),
                force.y(), force.z(), start * 1e-9, d.duration_ns() * 1e-9);
}

void SimApp::handle_events() {
  while (ctl_reader_.take(ctl_)) handle_control(ctl_);
  while (dist_reader_.take(dist_)) handle_disturbance(dist_);
}

// One physics step with the command in effect (or damping).
void SimApp::step() {
  auto& st = p_.status();
  const double t = backend_.time_ns() * 1e-9;
  switch (backend_.step()) {
    case SimBackend::Watchdog::tripped:
      st.set(c_watchdog_, backend_.watchdog_trips());
      st.set_state(ProcessState::degraded, "watchdog: no torque command, damping only");
      p_.log().warn("watchdog: no torque command for {:.1f} ms of robot time at t = {:.3f} s: joint damping only",
                    setup_.backend.watchdog_ns * 1e-6, t);
      break;
    case SimBackend::Watchdog::resumed:
      st.set_state(ProcessState::running, setup_.lockstep ? "lockstep" : "realtime");
      p_.log().info("torque commands at t = {:.3f} s: control resumed", t);
      break;
    case SimBackend::Watchdog::unchanged:
      break;
  }
  st.set(c_gap_, backend_.longest_command_gap_ns());
  st.set(c_steps_, backend_.steps());
}

void SimApp::report_gauges() {
  auto& st = p_.status();
  st.set(c_rt_median_, static_cast<std::uint64_t>(round_trip_->percentile(0.5) * 1e3));
  st.set(c_rt_p99_, static_cast<std::uint64_t>(round_trip_->percentile(0.99) * 1e3));
}

bool SimApp::finish_if_done() {
  const std::uint64_t t_ns = backend_.time_ns();
  if (!setup_.stop_after_ns || t_ns < setup_.stop_after_ns) return false;
  auto& st = p_.status();
  finished_ = true;
  const double wall_s = (wall_ns() - wall_first_step_) * 1e-9;
  st.set(c_wall_, wall_ns() - wall_first_step_);
  report_gauges();
  if (!setup_.lockstep) announce_finished();
  if (setup_.lockstep)
    p_.log().info(
        "stopped stepping at t = {:.3f} s ({} steps) after {:.2f} s wall (real-time factor {:.1f}); "
        "round trip state -> command median {:.0f} us, p99 {:.0f} us",
        t_ns * 1e-9, st.counter(c_steps_), wall_s, t_ns * 1e-9 / wall_s, round_trip_->percentile(0.5),
        round_trip_->percentile(0.99));
  else
    p_.log().info("stopped stepping at t = {:.3f} s ({} steps) after {:.2f} s wall; {} steps without their command",
                  t_ns * 1e-9, st.counter(c_steps_), wall_s, st.counter(c_missed_));
  return true;
}

// A scenario ends its processes once the backend says "finished": in
// lockstep, only once every follower has read the last state (or is gone),
// else its last outputs would be lost.
void SimApp::announce_finished() {
  finish_announced_ = true;
  p_.status().set_state(ProcessState::waiting, "finished");
  p_.publish_status();
}

void SimApp::announce_finished_once_read() {
  if (!live_follower_behind(0)) announce_finished();
}

// --- real time: steps paced by the wall clock, with the newest command
int SimApp::run_realtime() {
  auto& st = p_.status();
  st.set_state(ProcessState::running, "realtime");
  const std::uint64_t dt_ns = backend_.period_ns();
  std::uint64_t wall_tick = wall_ns();
  bool published = false;
  while (!p_.stop_requested()) {
    handle_events();
    if (paused_ || finished_) {
      if (paused_) st.set_state(ProcessState::waiting, "paused");
      ctl_reader_.wait(std::chrono::milliseconds(20));
      wall_tick = wall_ns();
      continue;
    }
    if (!published) {
      publish();
      published = true;
    }
    const std::uint64_t stamp = backend_.time_ns();
    wall_tick += dt_ns;
    sleep_until_ns(wall_tick);
    const std::uint64_t step_start = wall_ns();
    if (wall_first_step_ == 0) wall_first_step_ = step_start;
    // Behind the wall clock (the machine stalled us): the schedule slips
    // rather than bursting steps, so the controllers still get a whole
    // control period for each state, as on the robot. Counted.
    if (step_start > wall_tick + 2 * dt_ns) {
      wall_tick = step_start;
      st.increment(c_overruns_);
    }
    bool answered = false;
    while (cmd_reader_.take(cmd_)) {
      if (!accept(cmd_)) continue;
      if (!last_cmd_stamp_ || cmd_.header().stamp_ns() >= *last_cmd_stamp_) {
        tau_received_ = hyq::runtime::to_vector<12>(cmd_.tau());
        backend_.command(cmd_.header().stamp_ns(), tau_received_);
        last_cmd_stamp_ = cmd_.header().stamp_ns();
        answered = cmd_.header().stamp_ns() == stamp;
      }
    }
    if (!answered && last_cmd_stamp_) st.increment(c_missed_);
    step();
    st.record_step(backend_.time_ns(), (wall_ns() - step_start) * 1e-3);
    publish();
    if ((st.counter(c_steps_) & 1023) == 0) report_gauges();
    finish_if_done();
  }
  return 0;
}

// --- lockstep, driven by the answers: the command's delivery thread applies
// it, steps and publishes the next state (no hand-over to another thread on
// the 1 kHz path). The main thread handles events, follower holds, and a
// step whose answer does not come within the timeout (it then goes on with
// the command it has, counted as missed).
//
// Readers off the control loop that must see every state (the estimator
// under a posture script, the recorder) report how far they have read; the
// next step waits while one of them is more than follower_lag_s behind, so
// that the writers' history always holds what it has not read yet. A
// follower silent for follower_timeout_s of wall time (killed) is not waited
// for again until it reports (docs/lockstep.md).
int SimApp::run_lockstep() {
  auto& st = p_.status();
  // Lockstep needs its controller before the first step.
  st.set_state(ProcessState::waiting, "waiting for a torque-command writer");
  while (!p_.stop_requested() && (cmd_reader_.matched() < 1 || js_writer_.matched() < 1))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  st.set_state(ProcessState::running, "lockstep");

  cmd_reader_.on_data([this] { on_command(); });
  int busy_tries = 0;
  while (!p_.stop_requested()) {
    {
      // Rather than wait for the step under way, look again in 1 ms: a
      // waiter here costs the delivery thread a futex wake and a context
      // switch when it unlocks. Busy means running; but after 10 busy looks
      // in a row wait for the lock, so that an event (pause, reset) is
      // handled within ~10 ms of wall time however fast the steps follow.
      std::unique_lock<std::mutex> lock(step_mutex_, std::try_to_lock);
      if (!lock.owns_lock() && ++busy_tries < 10) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        continue;
      }
      if (!lock.owns_lock()) lock.lock();
      busy_tries = 0;
      lockstep_tick();
    }
    std::this_thread::sleep_for(degraded_ ? std::chrono::microseconds(200) : std::chrono::milliseconds(2));
  }
  // No callback may outlive what it uses.
  cmd_reader_.stop_callbacks();
  return 0;
}

// Each sample is taken before step_mutex_ is locked: the delivery thread
// holds the reader's own lock while it calls this, and a take under
// step_mutex_ would order the two locks both ways.
void SimApp::on_command() {
  std::optional<std::uint64_t> answered;  // the state the answer is for
  std::uint64_t received_utc = 0;
  eprosima::fastdds::dds::SampleInfo info;
  while (cmd_reader_.take(cmd_, info)) {
    std::lock_guard<std::mutex> lock(step_mutex_);
    if (!accept(cmd_) || cmd_.header().stamp_ns() != awaiting_) continue;  // late answers to older states
    answered = awaiting_;
    received_utc = static_cast<std::uint64_t>(info.reception_timestamp.to_ns());
    tau_received_ = hyq::runtime::to_vector<12>(cmd_.tau());
  }
  std::lock_guard<std::mutex> lock(step_mutex_);
  if (answered != awaiting_ || !cycling_ || finished_ || held_) return;
  backend_.command(awaiting_, tau_received_);
  // from the state's write to the command's arrival in this process
  round_trip_->add(received_utc > published_at_utc_ ? (received_utc - published_at_utc_) * 1e-3 : 0.0);
  last_cmd_stamp_ = awaiting_;
  degraded_ = false;
  if (paused_) {
    answered_while_paused_ = true;
    return;
  }
  advance_or_hold();
}

// The main thread's look, under step_mutex_: events, then whatever is due.
void SimApp::lockstep_tick() {
  const bool was_paused = paused_;
  const std::uint64_t before = backend_.time_ns();
  handle_events();
  if (backend_.time_ns() != before || world_reset_pending_) {
    world_reset_pending_ = false;
    if (cycling_) start_cycle();  // a reset: start again from the new state
  }
  if (paused_) {
    p_.status().set_state(ProcessState::waiting, "paused");
    return;
  }
  if (finished_) {
    if (!finish_announced_) announce_finished_once_read();
    return;
  }
  if (!cycling_) {
    start_cycle();
  } else if (was_paused) {
    if (answered_while_paused_)
      advance_or_hold();
    else
      arm_deadline();
    answered_while_paused_ = false;
  } else if (held_) {
    release_hold();
  } else if (wall_ns() >= deadline_) {
    answer_missed();
  }
}

// The first follower more than lag_ns behind that has reported within
// follower_timeout_s; one silent longer is gone (killed) and forgotten.
const hyq::runtime::LockstepFollowers::Follower* SimApp::live_follower_behind(std::uint64_t lag_ns) {
  const auto* late = follower_behind(lag_ns);
  while (late && wall_ns() - late->reported_at_ns > follower_timeout_ns_) {
    p_.status().increment(c_follower_timeouts_);
    p_.log().warn("{} has reported nothing past t = {:.3f} s for {:.1f} s of wall time: going on without it",
                  late->name, late->stamp_ns * 1e-9, setup_.follower_timeout_s);
    followers_.forget(late->key);
    late = follower_behind(lag_ns);
  }
  return late;
}

// Held for a follower: go on once none is behind (or the late one is gone).
void SimApp::release_hold() {
  const auto* late = live_follower_behind(follower_lag_ns_);
  const double t = backend_.time_ns() * 1e-9;
  if (late && !hold_logged_ && wall_ns() - held_since_ > 1'000'000'000) {
    p_.log().info("t = {:.3f} s: waiting for {}, which has read up to t = {:.3f} s", t, late->name,
                  late->stamp_ns * 1e-9);
    hold_logged_ = true;
  }
  if (late) return;
  held_ = false;
  const double held_s = (wall_ns() - held_since_) * 1e-9;
  if (held_s > 0.1) p_.log().info("t = {:.3f} s: held {:.2f} s for {}", t, held_s, held_for_);
  advance();
}

// The answer did not come within the timeout.
void SimApp::answer_missed() {
  if (!last_cmd_stamp_) {
    // Nothing answered since start: the controller may still be discovering
    // us. Send the state again rather than go on without it.
    p_.status().increment(c_resync_);
    write_state();
    arm_deadline();
    return;
  }
  p_.status().increment(c_missed_);
  if (!degraded_) {
    degraded_ = true;
    p_.log().warn("no torque command for t = {:.3f} s within {:.3f} s of wall time", awaiting_ * 1e-9,
                  setup_.lockstep_timeout_s);
  }
  advance_or_hold();
}

const hyq::runtime::LockstepFollowers::Follower* SimApp::follower_behind(std::uint64_t lag_ns) {
  eprosima::fastdds::dds::SampleInfo info;
  while (progress_reader_.take(progress_, info)) {
    hyq::runtime::LockstepFollowers::Key key{};
    const auto& handle = info.publication_handle.value;
    for (std::size_t i = 0; i < key.size(); ++i) key[i] = handle[i];
    followers_.report(key, progress_.name().to_string(), progress_.header().session_id(), progress_.header().stamp_ns(),
                      wall_ns());
  }
  return followers_.behind(backend_.time_ns(), session_, lag_ns);
}

void SimApp::arm_deadline() {
  const double wait_s = degraded_ ? setup_.degraded_timeout_s : setup_.lockstep_timeout_s;
  deadline_ = wall_ns() + static_cast<std::uint64_t>(wait_s * 1e9);
}

// After the answer to awaiting_ (or its timeout): advance one step.
void SimApp::advance() {
  auto& st = p_.status();
  const std::uint64_t step_start = wall_ns();
  if (backend_.command_delay_steps() >= 1) {
    // the step from awaiting_ is done (with the previous command): send its
    // result, then compute the next step with the command just come, while
    // the controller answers
    publish();
    awaiting_ = backend_.time_ns();
    if (!finish_if_done()) step();
  } else {
    step();
    publish();
    awaiting_ = backend_.time_ns();
    finish_if_done();
  }
  st.record_step(backend_.time_ns(), (wall_ns() - step_start) * 1e-3);
  if ((st.counter(c_steps_) & 1023) == 0) report_gauges();
  arm_deadline();
}

// Every step on goes through here: held while a follower is behind.
void SimApp::advance_or_hold() {
  if (const auto* late = follower_behind(follower_lag_ns_)) {
    held_for_ = late->name;
    held_ = true;
    hold_logged_ = false;
    held_since_ = wall_ns();
    p_.status().increment(c_follower_holds_);
    return;
  }
  advance();
}

// (Re)starts the cycle from the current world state.
void SimApp::start_cycle() {
  held_ = false;
  publish();
  awaiting_ = backend_.time_ns();
  if (wall_first_step_ == 0) wall_first_step_ = wall_ns();
  if (backend_.command_delay_steps() >= 1 && !finish_if_done()) step();
  cycling_ = true;
  arm_deadline();
}

}  // namespace hyq::sim
