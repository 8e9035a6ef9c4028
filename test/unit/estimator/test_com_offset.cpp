// ComOffsetEstimator: the true CoM's offset from the model's, from the centre
// of pressure while standing still.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "hyq/estimator/com_offset_estimator.hpp"

namespace {

using hyq::estimator::ComOffsetEstimator;
using hyq::estimator::ComOffsetParams;

constexpr double kWeight = 90.0 * 9.81;

struct Stand {
  std::array<Eigen::Vector3d, 4> feet, forces;
  std::array<bool, 4> contact{true, true, true, true};
};

// Four feet at (+-0.35, +-0.3) m carrying kWeight with their centre of
// pressure at `cop` (bilinear shares).
Stand stand_over(const Eigen::Vector2d& cop) {
  Stand s;
  const double hx = 0.35, hy = 0.3;
  const double ux = (cop.x() + hx) / (2 * hx), uy = (cop.y() + hy) / (2 * hy);
  const double share[4] = {ux * uy, ux * (1 - uy), (1 - ux) * uy, (1 - ux) * (1 - uy)};  // lf, rf, lh, rh
  const double x[4] = {hx, hx, -hx, -hx}, y[4] = {hy, -hy, hy, -hy};
  for (int i = 0; i < 4; ++i) {
    s.feet[i] = Eigen::Vector3d(x[i], y[i], 0.0);
    s.forces[i] = Eigen::Vector3d(0.0, 0.0, share[i] * kWeight);
  }
  return s;
}

TEST(ComOffsetEstimator, FindsThePayloadsOffsetFromTheCentreOfPressure) {
  ComOffsetEstimator e{ComOffsetParams{}};
  const Eigen::Vector3d com_model(0.01, -0.02, 0.6);
  const Eigen::Vector2d offset(0.002, 0.005);
  const Stand s = stand_over(com_model.head<2>() + offset);
  for (int k = 0; k < 3000; ++k)
    e.update(s.feet, s.forces, s.contact, com_model, Eigen::Matrix3d::Identity(), 0.0, 0.0, kWeight, 0.001);
  EXPECT_TRUE(e.valid());
  EXPECT_NEAR(e.offset_base().x(), 0.002, 1e-9);
  EXPECT_NEAR(e.offset_base().y(), 0.005, 1e-9);
  EXPECT_EQ(e.offset_base().z(), 0.0);
}

TEST(ComOffsetEstimator, TheOffsetIsInTheBaseFrame) {
  ComOffsetEstimator e{ComOffsetParams{}};
  const Eigen::Vector3d com_model(0.0, 0.0, 0.6);
  const Stand s = stand_over(Eigen::Vector2d(0.004, 0.0));  // 4 mm along world x
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (int k = 0; k < 100; ++k) e.update(s.feet, s.forces, s.contact, com_model, R, 0.0, 0.0, kWeight, 0.001);
  // the base's x is world y: world x is base -y
  EXPECT_NEAR(e.offset_base().x(), 0.0, 1e-12);
  EXPECT_NEAR(e.offset_base().y(), -0.004, 1e-12);
}

TEST(ComOffsetEstimator, LearnsOnlyStandingStillOnThreeFeetOrMore) {
  ComOffsetEstimator e{ComOffsetParams{}};
  const Eigen::Vector3d com_model(0.0, 0.0, 0.6);
  Stand s = stand_over(Eigen::Vector2d(0.0, 0.01));
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  e.update(s.feet, s.forces, s.contact, com_model, I, 0.1, 0.0, kWeight, 0.001);  // moving
  e.update(s.feet, s.forces, s.contact, com_model, I, 0.0, 0.5, kWeight, 0.001);  // turning
  e.update(s.feet, s.forces, s.contact, com_model, I, 0.0, 0.0, 2.0 * kWeight,
           0.001);  // the feet carry half the weight
  Stand two = s;
  two.contact = {false, true, true, false};  // a diagonal pair: the CoP is on the line, not under the CoM
  e.update(two.feet, two.forces, two.contact, com_model, I, 0.0, 0.0, kWeight, 0.001);
  EXPECT_EQ(e.still_time(), 0.0);
  EXPECT_EQ(e.offset_base().norm(), 0.0);
  e.update(s.feet, s.forces, s.contact, com_model, I, 0.0, 0.0, kWeight, 0.001);
  EXPECT_NEAR(e.offset_base().y(), 0.01, 1e-12);  // the first still moment is the mean so far
  EXPECT_FALSE(e.valid());
}

TEST(ComOffsetEstimator, AfterOneTimeConstantItIsALowPass) {
  ComOffsetParams p;
  p.time_constant_s = 1.0;
  ComOffsetEstimator e{p};
  const Eigen::Vector3d com_model(0.0, 0.0, 0.6);
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Stand a = stand_over(Eigen::Vector2d(0.0, 0.0)), b = stand_over(Eigen::Vector2d(0.0, 0.01));
  for (int k = 0; k < 1000; ++k) e.update(a.feet, a.forces, a.contact, com_model, I, 0.0, 0.0, kWeight, 0.001);
  for (int k = 0; k < 1000; ++k) e.update(b.feet, b.forces, b.contact, com_model, I, 0.0, 0.0, kWeight, 0.001);
  EXPECT_NEAR(e.offset_base().y(), 0.01 * (1.0 - std::exp(-1.0)), 2e-5);  // one time constant of a step
}

TEST(ComOffsetEstimator, ABadForceReadingIsClamped) {
  ComOffsetEstimator e{ComOffsetParams{}};
  Stand s = stand_over(Eigen::Vector2d(0.0, 0.0));
  s.forces[0].z() += 5.0 * kWeight;  // a wild load cell: the CoP at the lf foot
  e.update(s.feet, s.forces, s.contact, Eigen::Vector3d(0.0, 0.0, 0.6), Eigen::Matrix3d::Identity(), 0.0, 0.0, kWeight,
           0.001);
  EXPECT_LE(e.offset_base().cwiseAbs().maxCoeff(), ComOffsetParams{}.max_offset_m + 1e-15);
}

TEST(ComOffsetEstimator, ParametersAreChecked) {
  ComOffsetParams p;
  EXPECT_STREQ(hyq::estimator::validate_com_offset_params(p), "");
  p.min_load_fraction = 1.5;
  EXPECT_STRNE(hyq::estimator::validate_com_offset_params(p), "");
}

}  // namespace
