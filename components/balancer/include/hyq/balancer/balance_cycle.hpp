#pragma once
// One cycle of the balancer process, from its inputs to its impedance
// reference: balance on the commanded stance pair when the base state is
// fresh and converged (hyq/balancer/balancer.hpp), otherwise hold the
// posture it had on entering full stance over four feet with gravity
// compensation. A posture that cannot balance is refused (the balancer's own
// hold of the measured posture), never divided by. While balancing, a stale
// base state (a stalled estimator) repeats the last reference rather than
// drop the lifted legs into another mode's posture.
//
// Also the encoder rates' low-pass (JointRateFilter) that runs on every
// joint state. Plain C++ over Eigen: no DDS, no clock; no allocation in
// step() (describe() allocates, for the log, when the mode changes).
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "hyq/balancer/balancer.hpp"

namespace hyq::balancer {

// Two first-order low-passes in series (critically damped, no overshoot) of
// the differentiated encoder rates, run at the joint states' rate.
class JointRateFilter {
 public:
  // cutoff_hz <= 0: off (the rates pass unchanged).
  explicit JointRateFilter(double cutoff_hz) : cutoff_hz_(cutoff_hz) {}
  // The filtered rates after the joint state stamped stamp_ns. It starts
  // afresh (from qd) on `restart`, on a stamp not after the last one, and
  // after a gap of more than 50 ms.
  const model::JointVector& update(std::uint64_t stamp_ns, const model::JointVector& qd, bool restart);
  bool enabled() const { return cutoff_hz_ > 0; }

 private:
  double cutoff_hz_;
  bool started_ = false;
  std::uint64_t last_stamp_ = 0;
  model::JointVector stage1_ = model::JointVector::Zero(), stage2_ = model::JointVector::Zero();
};

// What the cycle does (the balancer state's mode).
enum class CycleMode : int { idle, full_stance, balance, lift_off, touch_down, refused };
// The motion command's phase, as far as the balancer cares.
enum class MotionPhase : int { other, lift_off, touch_down };

// The motion command in effect.
struct CycleCommand {
  bool present = false;
  std::optional<StancePair> pair;  ///< none: full stance
  MotionPhase phase = MotionPhase::other;
  PreviewWindow preview;
  MotionVector y_m_ref = MotionVector::Zero(), yd_m_ref = MotionVector::Zero(), ydd_m_ff = MotionVector::Zero();
};

// The estimator's base state of the step.
struct CycleBaseState {
  bool usable = false;  ///< present, fresh and converged
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();   ///< world
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< base
  std::array<bool, 4> contact{};
};

struct CycleOutput {
  bool repeat_last = false;  ///< send the last reference again, re-stamped; nothing else below is new
  model::JointVector q_des = model::JointVector::Zero(), qd_des = model::JointVector::Zero();
  model::JointVector tau_ff = model::JointVector::Zero(), kp = model::JointVector::Zero(),
                     kd = model::JointVector::Zero();
  model::StanceSet stance{true, true, true, true};
  CycleMode mode = CycleMode::idle;
  bool mode_changed = false;  ///< the mode, the pair, the refusal or the base state's use changed
  bool balancing = false;     ///< the balancer ran this cycle (state.stance_pair is the pair)
  bool valid = false;         ///< balancing and not refused: the virtual states below mean something
  std::optional<StancePair> pair;
  BalancerVerdict verdict = BalancerVerdict::Ok;
  bool base_state_usable = false;
  const BalancerOutput* balancer = nullptr;  ///< when balancing
};

class BalanceCycle {
 public:
  // period_ns: the balancer's period (a longer pause restarts the observer).
  BalanceCycle(const model::Model& model, const BalancerParams& params, std::uint64_t period_ns);

  // A new backend session: idle again, nothing balanced yet.
  void reset();
  const CycleOutput& step(std::uint64_t stamp_ns, const model::JointVector& q, const model::JointVector& qd,
                          const CycleBaseState& base, const CycleCommand& command);
  const BalancerParams& params() const { return balancer_.params(); }

 private:
  void set_mode(CycleMode mode, std::optional<StancePair> pair, BalancerVerdict verdict, bool usable);
  const model::Model& model_;
  Balancer balancer_;
  std::uint64_t period_ns_;
  model::Data data_;
  model::GravityCompensation gc_;
  model::JointVector kp_full_, kd_full_, q_hold_ = model::JointVector::Zero();
  BalancerInput in_;
  BalancerOutput out_;
  CycleOutput cycle_;
  std::optional<std::uint64_t> last_balance_stamp_;
  bool published_balance_ = false;
  // the mode of the last cycle, and what made its description
  CycleMode mode_ = CycleMode::idle;
  std::optional<StancePair> last_pair_;
  BalancerVerdict last_verdict_ = BalancerVerdict::Ok;
  bool last_usable_ = false;
};

// One line for the log and the status: "lifting off, balancing on RF_LH",
// "refused: ...", "full stance (no converged base state yet)".
std::string describe(const CycleOutput& out);

}  // namespace hyq::balancer
