// One Balancer::step (virtual states, mapping, model terms, virtual dynamics,
// gains, preview over 128 samples, solve, IK, both feedforwards). Run e.g.
//   bench_balancer --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "hyq/balancer/hyq_balancer.hpp"
#include "hyq/model/hyq_model.hpp"

namespace hm = hyq::model;
namespace hb = hyq::balancer;

namespace {

const hm::Model& model() {
  static const hm::Model m = hm::Model::from_urdf_file(HYQ_BENCH_URDF);
  return m;
}

/// Home posture on the RF-LH pair, swing legs retracted, leaning and moving a little.
hb::BalancerInput bench_input() {
  const hm::Model& m = model();
  hm::Data d(m);
  const hb::StancePair pair = hb::StancePair::RF_LH;
  hm::JointVector j = hm::home_joint_positions();
  j[hm::joint_index(hm::Leg::LF, hm::LegJoint::KFE)] = -2.1;
  j[hm::joint_index(hm::Leg::RH, hm::LegJoint::KFE)] = 2.1;
  hm::ConfigVector q = hm::make_configuration(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), j);
  hm::forward_kinematics(m, d, q);
  q[2] = -d.foot_pos_world[hm::leg_index(hm::Leg::RF)].z();
  hm::forward_kinematics(m, d, q);
  const hb::SupportLine line =
      hb::make_support_line(d.foot_pos_world[hm::leg_index(hm::Leg::RF)], d.foot_pos_world[hm::leg_index(hm::Leg::LH)]);
  hb::VirtualVector y = hb::virtual_coordinates(line, pair, q);
  y[hb::kYp] += 0.02;
  y[hb::kYh] -= 0.03;
  hb::configuration_from_virtual(m, line, pair, y, q.tail<hm::kNumJoints>(), q);
  hm::forward_kinematics(m, d, q);
  hm::foot_jacobians_from_kinematics(m, d, false);
  hb::KinematicMapping km;
  hb::compute_mapping(d, line, pair, 0.0, km);
  hb::VirtualVector yd = hb::VirtualVector::Zero();
  yd[hb::kYp] = 0.1;
  yd[hb::kYh] = -0.2;
  yd[hb::kYm + hb::kMswing] = 0.3;
  const hm::TangentVector v = km.G * yd;
  hb::BalancerInput in;
  in.base_position = q.head<3>();
  in.base_orientation = hm::base_quaternion(q);
  in.base_linear_velocity = in.base_orientation.toRotationMatrix() * v.head<3>();
  in.base_angular_velocity = v.segment<3>(3);
  in.q = q.tail<hm::kNumJoints>();
  in.qd = v.tail<hm::kNumJoints>();
  in.stance = pair;
  in.y_m_ref = y.tail<hb::kNumMotion>();
  in.y_h_reference.count = hb::kMaxPreviewSamples;
  in.y_h_reference.dt = 0.012;
  for (int k = 0; k < in.y_h_reference.count; ++k) in.y_h_reference.y_d[k] = k > 60 ? 0.05 : 0.0;
  return in;
}

void BM_BalancerStep(benchmark::State& st) {
  hb::BalancerParams p;
  p.pole_factor = 3.0;
  hb::Balancer bal(model(), p);
  const hb::BalancerInput in = bench_input();
  hb::BalancerOutput out;
  if (bal.step(in, out) != hb::BalancerVerdict::Ok) {
    st.SkipWithError(hb::to_string(out.verdict));
    return;
  }
  for (auto _ : st) {
    benchmark::DoNotOptimize(bal.step(in, out));
    benchmark::DoNotOptimize(out.tau_ff.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_BalancerStep)->Unit(benchmark::kMicrosecond);

}  // namespace
BENCHMARK_MAIN();
