// One Estimator::step on realistic input: the synthetic robot of the unit
// tests (sway on four feet, then a diagonal pair lifted, simulator-level
// sensor noise and biases). Target: <= 20 us per step.
//   build/bin/bench_estimator --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <vector>

#include "synthetic_robot.hpp"

namespace {

namespace hm = hyq::model;
namespace he = hyq::estimator;

const hm::Model& model() {
  static const hm::Model m = hm::Model::from_urdf_file(HYQ_BENCH_URDF);
  return m;
}

/// 2 s of samples: four feet, then LF and RH in swing (support line) from 1.2 s to 1.6 s.
const std::vector<synth::Sample>& samples(bool imu_orientation) {
  static std::vector<synth::Sample> with, without;
  std::vector<synth::Sample>& s = imu_orientation ? with : without;
  if (s.empty()) {
    synth::Config c;
    c.noise = synth::Noise::realistic();
    c.imu_has_orientation = imu_orientation;
    synth::FootSwing sw;
    sw.t_lift = 1.2;
    sw.t_land = 1.6;
    sw.displacement = Eigen::Vector3d(0.03, 0.0, 0.0);
    c.swings[hm::leg_index(hm::Leg::LF)].push_back(sw);
    c.swings[hm::leg_index(hm::Leg::RH)].push_back(sw);
    synth::SyntheticRobot robot(model(), c);
    s = robot.generate(2000);
  }
  return s;
}

void run_steps(benchmark::State& state, bool imu_orientation, bool rolling_compensation = true) {
  const std::vector<synth::Sample>& s = samples(imu_orientation);
  he::EstimatorParams params;
  params.foot_rolling_compensation = rolling_compensation;
  he::Estimator est(model(), params);
  const int64_t period_ns = s.back().input.stamp_ns + 1000000;
  int64_t offset = 0;
  size_t k = 0;
  he::EstimatorInput in;
  for (auto _ : state) {
    // Replay the samples with stamps that keep increasing (wrap-around jumps
    // by one sample period), so every step is a regular one.
    in = s[k].input;
    in.stamp_ns += offset;
    benchmark::DoNotOptimize(est.step(in));
    benchmark::DoNotOptimize(est.output().position.data());
    if (++k == s.size()) {
      k = 0;
      offset += period_ns;
    }
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_EstimatorStep(benchmark::State& state) { run_steps(state, true); }
void BM_EstimatorStepNoImuOrientation(benchmark::State& state) { run_steps(state, false); }
/// Without the foot rolling compensation (its cost).
void BM_EstimatorStepNoRollingCompensation(benchmark::State& state) { run_steps(state, true, false); }

}  // namespace

BENCHMARK(BM_EstimatorStep)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EstimatorStepNoImuOrientation)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EstimatorStepNoRollingCompensation)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
