#pragma once
// A scenario's metrics from its trace (the runner reads no 1 kHz topic
// live): the ground truth, and the estimator's, balancer's and motion
// generator's topics as far as the plan's kinds need them, decoded from the
// trace's CDR payloads and fed to the metrics of hyq/scenario/metrics.hpp.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "hyq/scenario/metrics.hpp"
#include "hyq/scenario/scenario_spec.hpp"

namespace hyq::scenario {

class TraceMetrics {
 public:
  // limits: the URDF's joint limits, for the walk's stance margin.
  TraceMetrics(const MetricsPlan& plan, const BridgeGeometry& bridge, const std::optional<JointLimits>& limits);
  ~TraceMetrics();
  // Reads the trace; throws std::runtime_error naming the file when it
  // lacks a topic the plan needs or cannot be read. What was read before
  // stays counted.
  void read(const std::string& trace_path);
  // The plan's metrics (stand's always).
  void write(Metrics& m) const;
  // The last ground-truth stamp read (0: none).
  std::uint64_t last_stamp_ns() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hyq::scenario
