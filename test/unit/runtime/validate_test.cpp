// hyq::runtime::all_finite / all_within.
#include <gtest/gtest.h>

#include <array>
#include <limits>

#include "hyq/runtime/validate.hpp"

using hyq::runtime::all_finite;
using hyq::runtime::all_within;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

TEST(Validate, FiniteValuesPass) { EXPECT_TRUE(all_finite(std::array<double, 3>{0.0, -1e300, 1e-300})); }

TEST(Validate, NaNOrInfAnywhereFails) {
  for (int i = 0; i < 3; ++i) {
    std::array<double, 3> a{1, 2, 3};
    a[i] = kNaN;
    EXPECT_FALSE(all_finite(a)) << "NaN at " << i;
    a[i] = kInf;
    EXPECT_FALSE(all_finite(a)) << "+Inf at " << i;
    a[i] = -kInf;
    EXPECT_FALSE(all_finite(a)) << "-Inf at " << i;
  }
}

TEST(Validate, WithinIsInclusive) {
  EXPECT_TRUE(all_within(std::array<double, 3>{-1.0, 0.0, 1.0}, -1.0, 1.0));
  EXPECT_FALSE(all_within(std::array<double, 3>{-1.0, 0.0, 1.0000001}, -1.0, 1.0));
  EXPECT_FALSE(all_within(std::array<double, 2>{-1.5, 0.0}, -1.0, 1.0));
}

TEST(Validate, NaNIsNeverWithin) { EXPECT_FALSE(all_within(std::array<double, 2>{0.0, kNaN}, -kInf, kInf)); }

TEST(Validate, EmptyArrayPasses) {
  EXPECT_TRUE(all_finite(std::array<double, 0>{}));
  EXPECT_TRUE(all_within(std::array<double, 0>{}, 0, 1));
}
