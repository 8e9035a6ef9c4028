// Estimator::step does not allocate (allocations counted by
// test/support/alloc_counter.hpp), around the first (initialising) step, regular steps, a swing, a
// rejected sample and a reset.
#include <vector>

#include "alloc_counter.hpp"
#include "estimator_test_util.hpp"

using hyq::test::AllocationCount;

namespace {

using namespace esttest;

TEST(NoAllocation, CountersWork) {
  HYQ_SKIP_WITHOUT_ALLOCATION_COUNTING();
  AllocationCount c;
  auto* p = new std::vector<int>(100);
  Eigen::VectorXd x(1000);
  x.setZero();
  delete p;
  EXPECT_GE(c.news(), 1);
  EXPECT_GE(c.mallocs(), 3);
}

TEST(NoAllocation, Step) {
  HYQ_SKIP_WITHOUT_ALLOCATION_COUNTING();
  for (bool imu : {true, false}) {
    synth::Config cfg;
    cfg.noise = synth::Noise::realistic();
    cfg.imu_has_orientation = imu;
    cfg.swings[0].push_back({0.3, 0.6, Eigen::Vector3d(0.02, 0, 0), 0.05});
    cfg.swings[3].push_back({0.3, 0.6, Eigen::Vector3d(0.02, 0, 0), 0.05});
    synth::SyntheticRobot robot(hyq_model(), cfg);
    const std::vector<synth::Sample> samples = robot.generate(1000);
    he::EstimatorInput bad = samples[500].input;
    bad.gyro.x() = std::numeric_limits<double>::quiet_NaN();
    he::Estimator est(hyq_model(), he::EstimatorParams{});
    double sink = 0.0;

    AllocationCount c;
    for (size_t k = 0; k < samples.size(); ++k) {
      if (k == 500) sink += est.step(bad) == he::StepVerdict::Rejected ? 1.0 : 0.0;
      if (k == 800) est.reset();
      sink += est.step(samples[k].input) == he::StepVerdict::Ok ? 1.0 : 0.0;
      sink += est.output().com_position.x();
    }
    const long news = c.news(), mallocs = c.mallocs();
    EXPECT_EQ(news, 0) << "imu orientation " << imu;
    EXPECT_EQ(mallocs, 0) << "imu orientation " << imu;
    EXPECT_TRUE(std::isfinite(sink));
  }
}

}  // namespace
