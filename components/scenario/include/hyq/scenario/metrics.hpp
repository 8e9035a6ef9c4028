#pragma once
// Scenario metrics and pass criteria: plain accumulators over the ground
// truth and the processes' final status (no DDS here), and a flat JSON
// writer for metrics.json.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace hyq::scenario {

using Value = std::variant<bool, double, std::string>;
using Metrics = std::map<std::string, Value>;

// One ground-truth sample, as the metrics need it.
struct TruthSample {
  std::uint64_t stamp_ns = 0;
  Eigen::Vector3d base_position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond base_orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d base_linear_velocity = Eigen::Vector3d::Zero();  ///< world
  Eigen::Vector3d com_position = Eigen::Vector3d::Zero();
  std::array<bool, 4> foot_contact{};
  std::array<Eigen::Vector3d, 4> feet_position{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                               Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  ///< world
  bool non_foot_contact = false;
  bool self_contact = false;  ///< two of the robot's own bodies touch
};

// One balancer state (hyq/balancer/state), as the metrics need it.
struct BalancerSample {
  std::uint64_t stamp_ns = 0;
  int mode = 0;         ///< hyq::msg::BalancerMode value
  int stance_pair = 0;  ///< hyq::msg::StancePair value: 0 none, 1 LF-RH, 2 RF-LH
  double L = 0, L_dot = 0, y_p = 0, y_h = 0, y_c = 0, com_line_distance = 0;
};

// Balancing on a diagonal pair: time spent balancing, the CoM's
// distance to the line through the stance feet after settling (ground
// truth), contacts of the swing feet and of non-foot bodies, and how far L
// and L_dot settle. A balancing stretch starts when the balancer reports
// BALANCE (mode 3) and ends when it stops doing so.
class BalanceMetrics {
 public:
  static constexpr int kModeBalance = 3;  ///< BALANCER_BALANCE (checked where traces are decoded)
  BalanceMetrics(double settle_s, double fall_height_m) : settle_ns_(settle_s * 1e9), fall_height_(fall_height_m) {}
  void add_truth(const TruthSample& s) { truth_.push_back(s); }
  void add_balancer(const BalancerSample& s) { balancer_.push_back(s); }
  void write(Metrics& m) const;

 private:
  double settle_ns_, fall_height_;
  std::vector<TruthSample> truth_;
  std::vector<BalancerSample> balancer_;
};

// One state-estimator sample (hyq/estimator/base_state), as the metrics need it.
struct EstimateSample {
  std::uint64_t stamp_ns = 0;
  bool converged = false;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();  ///< world
  Eigen::Vector3d com_position = Eigen::Vector3d::Zero();
  std::array<bool, 4> contact{};
  Eigen::Vector3d com_offset_base = Eigen::Vector3d::Zero();  ///< estimated true-minus-model CoM
  bool com_offset_valid = false;
};

// State-estimator accuracy against the ground truth of the same stamp
//: orientation error (angle of q_est^-1 q_true) RMS, base velocity
// error RMS, the largest horizontal CoM error, and the fraction of foot
// samples whose contact flag matches the simulator's contact. Samples before
// settle_s are left out (the drop onto the ground at the start).
class EstimatorMetrics {
 public:
  explicit EstimatorMetrics(double settle_s) : settle_ns_(settle_s * 1e9) {}
  void add_truth(const TruthSample& s);
  void add_estimate(const EstimateSample& s);
  // Pairs by stamp and writes the metrics (call once, after all samples).
  void write(Metrics& m) const;

 private:
  double settle_ns_;
  std::vector<TruthSample> truth_;
  std::vector<EstimateSample> estimates_;
};

// Trunk height statistics after a settling time, and falls.
class StandMetrics {
 public:
  StandMetrics(double settle_s, double fall_height_m) : settle_ns_(settle_s * 1e9), fall_height_(fall_height_m) {}
  void add(const TruthSample& s);
  void write(Metrics& m) const;
  bool fell() const { return fell_; }
  std::uint64_t samples() const { return n_total_; }
  std::uint64_t last_stamp_ns() const { return last_stamp_; }

 private:
  double settle_ns_, fall_height_;
  bool fell_ = false;
  std::uint64_t non_foot_samples_ = 0, self_contact_samples_ = 0;
  std::uint64_t n_ = 0, n_total_ = 0, n_stamps_ = 0, last_stamp_ = 0;
  double mean_ = 0, m2_ = 0, min_ = 1e9, max_ = -1e9;
};

// The paper's Fig. 4 experiment: a constant push rising level by
// level; a level is survived when, over its whole duration, no swing foot
// and no other body touches the ground and the trunk stays up. max_force_n is
// the last level survived with every level before it survived too.
struct ForceLevel {
  double force_n = 0;
  std::uint64_t start_ns = 0, end_ns = 0;
};

class DisturbanceMetrics {
 public:
  DisturbanceMetrics(std::vector<ForceLevel> levels, double fall_height_m, double steady_s)
      : levels_(std::move(levels)), fall_height_(fall_height_m), steady_ns_(steady_s * 1e9) {}
  void add_truth(const TruthSample& s) { truth_.push_back(s); }
  void add_balancer(const BalancerSample& s) { balancer_.push_back(s); }
  void write(Metrics& m) const;

 private:
  std::vector<ForceLevel> levels_;
  double fall_height_, steady_ns_;
  std::vector<TruthSample> truth_;
  std::vector<BalancerSample> balancer_;
};

// The paper's Fig. 5 experiment: y_h tracking its reference y_d
// (the motion command's y_h_preview[0]). Ramps are found in y_d itself (a
// stretch where it changes, between holds); a ramp is fast when it lasts at
// most fast_ramp_max_s. Overshoot after a ramp of size D: the largest
// excursion of y_h beyond its end value, in the ramp's direction, over the
// hold that follows, in % of |D|. lean_before_ramp: before every ramp starts,
// the pivot y_p is already moving the way it will have moved by the middle of
// the hold after it (the robot leans in anticipation). tracking_rms_rad: RMS of
// y_h - y_d while balancing.
struct ReferenceSample {
  std::uint64_t stamp_ns = 0;
  double y_d = 0;
  bool balancing = false;
};

class TrackingMetrics {
 public:
  TrackingMetrics(double fast_ramp_max_s, double lean_window_s)
      : fast_max_ns_(fast_ramp_max_s * 1e9), lean_ns_(lean_window_s * 1e9) {}
  void add_reference(const ReferenceSample& r) { ref_.push_back(r); }
  void add_balancer(const BalancerSample& s) { balancer_.push_back(s); }
  /// With the ground truth, y_h and y_p are the true ones (eqs. 1-5 on the
  /// true feet and trunk, at each balancer sample's stamp and stance pair);
  /// the balancer's own figures are then reported as *_estimated.
  void add_truth(const TruthSample& t) { truth_.push_back(t); }
  void write(Metrics& m) const;

 private:
  void write_series(const std::vector<BalancerSample>& sorted, const std::string& suffix, Metrics& m) const;
  double fast_max_ns_, lean_ns_;
  std::vector<ReferenceSample> ref_;
  std::vector<BalancerSample> balancer_;
  std::vector<TruthSample> truth_;
};

// The Ninja walk on the bridge world: whether all four feet end
// on the far platform in contact, the time from the first lift-off to the
// final full stance (the paper counts "from the initial to the final
// full-stance configurations"), foot contacts outside the bridge's top while
// over the pit (counted per touch: a contact episode of one foot), the
// smallest distance of a touching foot's centre from the bridge's edge,
// non-foot contacts, the walk's steps and cycles, and the largest |L_dot| per
// motion mode (the paper's Fig. 6). The motion mode in force at a stamp is the
// newest motion command not after it.
struct BridgeGeometry {
  double start_x = 0.0, length = 1.5, width = 0.06, height = 0.6;  ///< m; the bridge along +x centred on y = 0
  double foot_radius = 0.0;                                        ///< the URDF's foot sphere
};

struct ModeSample {
  std::uint64_t stamp_ns = 0;
  int mode = 0;  ///< hyq::msg::MotionMode value
};

// One joint state (hyq/robot/joint_state): positions in the model's order,
// LF, RF, LH, RH x HAA, HFE, KFE.
struct JointSample {
  std::uint64_t stamp_ns = 0;
  std::array<double, 12> q{};
};

// Position limits of the 12 joints (the URDF's), same order.
struct JointLimits {
  std::array<double, 12> lower{}, upper{};
};

class WalkMetrics {
 public:
  WalkMetrics(const BridgeGeometry& bridge, double fall_height_m) : bridge_(bridge), fall_height_(fall_height_m) {}
  void add_truth(const TruthSample& s) { truth_.push_back(s); }
  void add_balancer(const BalancerSample& s) { balancer_.push_back(s); }
  void add_mode(const ModeSample& s) { modes_.push_back(s); }
  /// With limits and joint states: the stance legs' smallest distance from a
  /// joint limit while walking (in the in-line posture the stance HAA joints
  /// work close to their adduction stop; how close bounds the pushes the walk
  /// can take).
  void set_joint_limits(const JointLimits& l) {
    limits_ = l;
    has_limits_ = true;
  }
  void add_joints(const JointSample& s) { joints_.push_back(s); }
  void write(Metrics& m) const;
  /// Metric-name suffix of a motion mode: FS, LO14, MAL23, LI14, TD14, LO23, MAL14, LI23, TD23, BAL.
  static const char* mode_name(int mode);

 private:
  struct Span {  // from the first lift-off to the final FullStance
    bool walking = false, finished = false;
    std::uint64_t start_ns = 0, end_ns = 0;
  };
  Span write_timing(const std::vector<ModeSample>& modes, Metrics& m) const;
  void write_mode_peaks(const std::vector<ModeSample>& modes, const std::vector<BalancerSample>& bal, Metrics& m) const;
  void write_swing_touches(const std::vector<ModeSample>& modes, const std::vector<TruthSample>& truth,
                           Metrics& m) const;
  void write_joint_margins(const std::vector<BalancerSample>& bal, const Span& span, Metrics& m) const;
  void write_bridge_contacts(const std::vector<TruthSample>& truth, Metrics& m) const;
  BridgeGeometry bridge_;
  double fall_height_;
  std::vector<TruthSample> truth_;
  std::vector<BalancerSample> balancer_;
  std::vector<ModeSample> modes_;
  JointLimits limits_;
  bool has_limits_ = false;
  std::vector<JointSample> joints_;
};

struct Criterion {
  std::string metric;
  std::string op;  // "equals", "max", "min"
  Value value;
};

struct Verdict {
  bool pass = true;
  std::vector<std::string> failures;  // one line each
};

Verdict evaluate(const Metrics& m, const std::vector<Criterion>& criteria);
std::string to_json(const Metrics& m);
std::string to_string(const Value& v);

}  // namespace hyq::scenario
