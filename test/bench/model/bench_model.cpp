// Benchmarks of the model's hot calls. Run e.g.
//   bench_model --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <random>

#include "hyq/model/hyq_model.hpp"

namespace hm = hyq::model;

namespace {

const hm::Model& model() {
  static const hm::Model m = hm::Model::from_urdf_file(HYQ_BENCH_URDF);
  return m;
}

struct State {
  hm::ConfigVector q;
  hm::TangentVector v;
};

State random_state() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  hm::JointVector j = hm::home_joint_positions();
  for (int i = 0; i < hm::kNumJoints; ++i) j[i] += 0.2 * u(rng);
  const Eigen::Quaterniond quat(1.0, 0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng));
  State s{hm::make_configuration(Eigen::Vector3d(0.1, 0.2, 0.6), quat, j), hm::TangentVector::Zero()};
  for (int i = 0; i < hm::kNv; ++i) s.v[i] = u(rng);
  return s;
}

void BM_CrbaRneaFootJacobians(benchmark::State& st) {
  const hm::Model& m = model();
  hm::Data d(m);
  const State s = random_state();
  for (auto _ : st) {
    hm::crba(m, d, s.q);
    hm::non_linear_effects(m, d, s.q, s.v);
    hm::compute_foot_jacobians(m, d, s.q, s.v);
    benchmark::DoNotOptimize(d.M.data());
    benchmark::DoNotOptimize(d.nle.data());
    benchmark::DoNotOptimize(d.J_foot_world[3].data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_CrbaRneaFootJacobians);

void BM_ComputeAllTerms(benchmark::State& st) {
  const hm::Model& m = model();
  hm::Data d(m);
  const State s = random_state();
  for (auto _ : st) {
    hm::compute_all_terms(m, d, s.q, s.v);
    benchmark::DoNotOptimize(d.M.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ComputeAllTerms);

void BM_ForwardKinematics(benchmark::State& st) {
  const hm::Model& m = model();
  hm::Data d(m);
  const State s = random_state();
  for (auto _ : st) {
    hm::forward_kinematics(m, d, s.q);
    benchmark::DoNotOptimize(d.foot_pos_world[0].data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ForwardKinematics);

void BM_ForwardKinematicsVelocity(benchmark::State& st) {
  const hm::Model& m = model();
  hm::Data d(m);
  const State s = random_state();
  for (auto _ : st) {
    hm::forward_kinematics(m, d, s.q, s.v);
    benchmark::DoNotOptimize(d.v[12].ang.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ForwardKinematicsVelocity);

void BM_Crba(benchmark::State& st) {
  const hm::Model& m = model();
  hm::Data d(m);
  const State s = random_state();
  for (auto _ : st) {
    benchmark::DoNotOptimize(hm::crba(m, d, s.q).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Crba);

void BM_Rnea(benchmark::State& st) {
  const hm::Model& m = model();
  hm::Data d(m);
  const State s = random_state();
  for (auto _ : st) {
    benchmark::DoNotOptimize(hm::non_linear_effects(m, d, s.q, s.v).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Rnea);

void BM_ForwardDynamics(benchmark::State& st) {
  const hm::Model& m = model();
  hm::Data d(m);
  const State s = random_state();
  const hm::TangentVector tau = hm::TangentVector::Zero();
  for (auto _ : st) {
    benchmark::DoNotOptimize(hm::forward_dynamics(m, d, s.q, s.v, tau).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ForwardDynamics);

void BM_GravityCompensation(benchmark::State& st) {
  const hm::Model& m = model();
  hm::Data d(m);
  const State s = random_state();
  hm::GravityCompensation gc;
  const hm::StanceSet stance{true, false, false, true};
  for (auto _ : st) {
    hm::compute_gravity_compensation(m, d, s.q, stance, gc);
    benchmark::DoNotOptimize(gc.tau.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_GravityCompensation);

void BM_LegIk(benchmark::State& st) {
  const hm::Model& m = model();
  const Eigen::Vector3d home = hm::home_joint_positions().head<3>();
  Eigen::Vector3d target = hm::leg_forward_kinematics(m, hm::Leg::LF, home);
  for (auto _ : st) {
    benchmark::DoNotOptimize(target);
    const hm::LegIkResult r = hm::leg_inverse_kinematics(m, hm::Leg::LF, target, home);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_LegIk);

void BM_LegJacobian(benchmark::State& st) {
  const hm::Model& m = model();
  Eigen::Vector3d q = hm::home_joint_positions().head<3>();
  for (auto _ : st) {
    benchmark::DoNotOptimize(q);
    const hm::LegJacobian lj = hm::leg_jacobian(m, hm::Leg::LF, q);
    benchmark::DoNotOptimize(lj);
  }
}
BENCHMARK(BM_LegJacobian);

}  // namespace

BENCHMARK_MAIN();
