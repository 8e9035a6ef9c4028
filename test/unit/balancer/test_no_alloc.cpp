// Balancer::step does not allocate (allocations counted by test/support/alloc_counter.hpp).
#include <vector>

#include "alloc_counter.hpp"
#include "test_util.hpp"

using hyq::test::AllocationCount;

TEST(NoAllocation, CountersWork) {
  HYQ_SKIP_WITHOUT_ALLOCATION_COUNTING();
  AllocationCount c;
  auto* p = new std::vector<int>(100);
  Eigen::VectorXd x(1000);
  x.setZero();
  delete p;
  EXPECT_GE(c.news(), 1);
  EXPECT_GE(c.mallocs(), 2);
}

TEST(NoAllocation, BalancerStep) {
  HYQ_SKIP_WITHOUT_ALLOCATION_COUNTING();
  const hm::Model& m = btest::hyq_model();
  hb::BalancerParams params;
  hb::Balancer bal(m, params);
  hb::BalancerParams paper = params;
  paper.feedforward = hb::Feedforward::Paper;
  hb::Balancer bal_paper(m, paper);
  std::mt19937 rng(41);
  std::vector<hb::BalancerInput> inputs;
  for (int n = 0; n < 6; ++n) {
    const hb::StancePair pair = n % 2 ? hb::StancePair::RF_LH : hb::StancePair::LF_RH;
    const hm::ConfigVector q = btest::random_stance(rng, pair);
    hm::TangentVector v;
    for (int i = 0; i < hm::kNv; ++i) v[i] = btest::uniform(rng, -0.3, 0.3);
    hb::BalancerInput in = btest::input_from(q, v, pair);
    in.y_m_ref = hb::virtual_coordinates(btest::line_of(q, pair), pair, q).tail<hb::kNumMotion>();
    in.y_h_reference.count = hb::kMaxPreviewSamples;
    for (int k = 0; k < in.y_h_reference.count; ++k) in.y_h_reference.y_d[k] = 0.001 * k;
    inputs.push_back(in);
  }
  hb::BalancerInput bad = inputs[0];
  bad.qd[2] = std::nan("");
  inputs.push_back(bad);
  hb::BalancerInput unreachable = inputs[1];
  unreachable.y_m_ref[hb::kMl] = 3.0;
  inputs.push_back(unreachable);
  hb::BalancerOutput out;
  double sink = 0.0;
  int ok = 0;

  AllocationCount c;
  for (const hb::BalancerInput& in : inputs) {
    ok += bal.step(in, out) == hb::BalancerVerdict::Ok;
    sink += out.tau_ff.sum() + out.L;
    ok += bal_paper.step(in, out) == hb::BalancerVerdict::Ok;
    sink += out.tau_ff.sum();
  }
  const long news = c.news(), mallocs = c.mallocs();

  EXPECT_EQ(news, 0);
  EXPECT_EQ(mallocs, 0);
  EXPECT_EQ(ok, 12);
  EXPECT_TRUE(std::isfinite(sink));
}
