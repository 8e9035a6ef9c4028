#pragma once
// Scenario metrics and pass criteria: plain accumulators over the ground
// truth and the processes' final status (no DDS here), and a flat JSON
// writer for metrics.json.
#include <Eigen/Core>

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
  bool non_foot_contact = false;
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
  std::uint64_t non_foot_samples_ = 0;
  std::uint64_t n_ = 0, n_total_ = 0, last_stamp_ = 0;
  double mean_ = 0, m2_ = 0, min_ = 1e9, max_ = -1e9;
};

struct Criterion {
  std::string metric;
  std::string op;     // "equals", "max", "min"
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
