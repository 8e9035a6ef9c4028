#pragma once
// hyq_sim's application: the DDS side of the simulated robot. It publishes
// what the backend measures (joint state, IMU, ground truth) and applies the
// torque commands that answer it, paced either by the wall clock (real
// time) or by the answers themselves (lockstep, docs/time.md), and it takes
// the scenario's events (pause, resume, reset, pushes).
#include <hyq/msgs/DisturbancePubSubTypes.h>
#include <hyq/msgs/GroundTruthPubSubTypes.h>
#include <hyq/msgs/ImuPubSubTypes.h>
#include <hyq/msgs/JointStatePubSubTypes.h>
#include <hyq/msgs/LockstepProgressPubSubTypes.h>
#include <hyq/msgs/SimControlPubSubTypes.h>
#include <hyq/msgs/TorqueCommandPubSubTypes.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "hyq/runtime/latency_histogram.hpp"
#include "hyq/runtime/lockstep_followers.hpp"
#include "hyq/runtime/process.hpp"
#include "sim_setup.hpp"

namespace hyq::sim {

class SimApp {
 public:
  SimApp(hyq::runtime::Process& p, const SimSetup& setup, SimBackend& backend);
  int run();

 private:
  using Counter = hyq::runtime::StatusBoard::CounterId;

  void publish();
  void write_state();
  bool accept(const hyq::msg::TorqueCommand& c);
  void handle_events();
  void handle_control(const hyq::msg::SimControl& c);
  void handle_disturbance(const hyq::msg::Disturbance& d);
  void step();
  void report_gauges();
  bool finish_if_done();
  int run_realtime();

  // lockstep
  int run_lockstep();
  void on_command();
  void lockstep_tick();
  void release_hold();
  void answer_missed();
  const hyq::runtime::LockstepFollowers::Follower* follower_behind(std::uint64_t lag_ns);
  const hyq::runtime::LockstepFollowers::Follower* live_follower_behind(std::uint64_t lag_ns);
  void announce_finished();
  void announce_finished_once_read();
  void arm_deadline();
  void advance();
  void advance_or_hold();
  void start_cycle();

  hyq::runtime::Process& p_;
  const SimSetup& setup_;
  SimBackend& backend_;
  const std::uint64_t session_;

  hyq::runtime::Writer<hyq::msg::JointStatePubSubType> js_writer_;
  hyq::runtime::Writer<hyq::msg::ImuPubSubType> imu_writer_;
  hyq::runtime::Writer<hyq::msg::GroundTruthPubSubType> gt_writer_;
  hyq::runtime::Reader<hyq::msg::TorqueCommandPubSubType> cmd_reader_;
  hyq::runtime::Reader<hyq::msg::DisturbancePubSubType> dist_reader_;
  hyq::runtime::Reader<hyq::msg::SimControlPubSubType> ctl_reader_;
  hyq::runtime::Reader<hyq::msg::LockstepProgressPubSubType> progress_reader_;

  Counter c_steps_, c_missed_, c_nan_, c_session_, c_future_, c_watchdog_, c_dist_, c_dist_rejected_, c_resync_,
      c_rt_median_, c_rt_p99_, c_follower_holds_, c_follower_timeouts_, c_gap_, c_wall_, c_overruns_;

  hyq::msg::JointState js_;
  hyq::msg::Imu imu_;
  hyq::msg::GroundTruth gt_;
  hyq::msg::TorqueCommand cmd_;
  hyq::msg::Disturbance dist_;
  hyq::msg::SimControl ctl_;
  Eigen::VectorXd tau_received_;

  bool paused_;
  bool finished_ = false;             // stepping has stopped
  bool finish_announced_ = false;     // ... and the status says so
  bool world_reset_pending_ = false;  // a reset came: the lockstep cycle restarts from it
  std::optional<std::uint64_t> last_cmd_stamp_;
  std::uint64_t wall_first_step_ = 0;
  std::uint64_t published_at_utc_ = 0;                          // system clock, as DDS stamps receptions
  std::unique_ptr<hyq::runtime::LatencyHistogram> round_trip_;  // state out -> its command in

  // lockstep: everything below, and the backend, under step_mutex_
  std::mutex step_mutex_;
  std::atomic<bool> degraded_{false};  // after a miss: short waits (also read by the main thread's pacing)
  std::uint64_t awaiting_ = 0;         // stamp of the published state whose answer is due
  bool cycling_ = false;               // states are out and answers expected
  bool answered_while_paused_ = false;
  std::uint64_t deadline_ = 0;  // wall time the answer is due by
  hyq::runtime::LockstepFollowers followers_;
  hyq::msg::LockstepProgress progress_;
  std::uint64_t follower_lag_ns_, follower_timeout_ns_;
  bool held_ = false;  // answered, but a follower is behind
  bool hold_logged_ = false;
  std::uint64_t held_since_ = 0;  // wall time
  std::string held_for_;          // the follower the hold began for
};

}  // namespace hyq::sim
