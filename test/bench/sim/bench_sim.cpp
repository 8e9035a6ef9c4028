// Physics cost of one 1 ms control period of HyQ standing on flat ground
// (ODE, built from the URDF), with the exact LCP solver and with quickstep.
#include <benchmark/benchmark.h>

#include "hyq/sim/sim_world.hpp"

namespace {

const std::vector<std::string> kJoints{"lf_haa_joint", "lf_hfe_joint", "lf_kfe_joint", "rf_haa_joint",
                                       "rf_hfe_joint", "rf_kfe_joint", "lh_haa_joint", "lh_hfe_joint",
                                       "lh_kfe_joint", "rh_haa_joint", "rh_hfe_joint", "rh_kfe_joint"};
const std::vector<std::string> kFeet{"lf_foot", "rf_foot", "lh_foot", "rh_foot"};

void BM_SimStep(benchmark::State& state) {
  hyq::sim::SimParams params;
  params.quickstep = state.range(0) != 0;
  params.substeps = static_cast<int>(state.range(1));
  hyq::sim::SimWorld world(hyq::sim::RobotDescription::from_urdf_file(HYQ_URDF, kJoints, kFeet), params);
  hyq::sim::Posture p;
  p.base_position = {0, 0, 0.6};
  p.q.resize(12);
  p.q << -0.2, 0.75, -1.5, -0.2, 0.75, -1.5, -0.2, -0.75, 1.5, -0.2, -0.75, 1.5;
  world.reset(p);
  Eigen::VectorXd tau(12);
  // settle on the ground first: the benchmark is of a robot in contact
  for (int i = 0; i < 500; ++i) {
    tau = 400.0 * (p.q - world.state().q) - 12.0 * world.state().qd;
    world.step(tau);
  }
  for (auto _ : state) {
    tau = 400.0 * (p.q - world.state().q) - 12.0 * world.state().qd;
    world.step(tau);
    benchmark::DoNotOptimize(world.state().q.data());
  }
}
BENCHMARK(BM_SimStep)
    ->ArgNames({"quickstep", "substeps"})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Args({0, 2})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
