// StampPairer: the joint state and IMU of one robot state, paired by stamp.
#include "hyq/runtime/stamp_pairing.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace {

struct Header {
  std::uint64_t stamp = 0, session = 1;
  std::uint64_t stamp_ns() const { return stamp; }
  std::uint64_t session_id() const { return session; }
};
struct Js {
  Header h;
  int tag = 0;
  const Header& header() const { return h; }
};
struct Imu {
  Header h;
  int tag = 0;
  const Header& header() const { return h; }
};
Js js(std::uint64_t stamp, int tag = 0, std::uint64_t session = 1) { return {{stamp, session}, tag}; }
Imu imu(std::uint64_t stamp, int tag = 0, std::uint64_t session = 1) { return {{stamp, session}, tag}; }

using Pairer = hyq::runtime::StampPairer<Js, Imu>;

TEST(StampPairer, PairsInEitherArrivalOrder) {
  Pairer p(8);
  Imu i;
  Js j;
  EXPECT_FALSE(p.offer_first(js(1, 10), i));
  ASSERT_TRUE(p.offer_second(imu(1, 20), j));
  EXPECT_EQ(j.tag, 10);
  EXPECT_FALSE(p.offer_second(imu(2, 21), j));
  ASSERT_TRUE(p.offer_first(js(2, 11), i));
  EXPECT_EQ(i.tag, 21);
  EXPECT_EQ(p.unpaired(), 0u);
  EXPECT_EQ(p.waiting_first() + p.waiting_second(), 0u);
}

TEST(StampPairer, AStreamRunningAheadWaitsForItsPartners) {
  Pairer p(8);
  Imu i;
  Js j;
  for (std::uint64_t s = 1; s <= 5; ++s) EXPECT_FALSE(p.offer_first(js(s, static_cast<int>(s)), i));
  for (std::uint64_t s = 1; s <= 5; ++s) {
    ASSERT_TRUE(p.offer_second(imu(s), j));
    EXPECT_EQ(j.tag, static_cast<int>(s));
  }
  EXPECT_EQ(p.unpaired(), 0u);
}

TEST(StampPairer, OlderUnmatchedSamplesAreDroppedAndCountedWhenALaterPairCompletes) {
  Pairer p(8);
  Imu i;
  Js j;
  EXPECT_FALSE(p.offer_first(js(1), i));    // its IMU never comes
  EXPECT_FALSE(p.offer_second(imu(2), j));  // its joint state never comes
  EXPECT_FALSE(p.offer_first(js(3), i));
  EXPECT_TRUE(p.offer_second(imu(3), j));
  EXPECT_EQ(p.unpaired(), 2u);
  EXPECT_EQ(p.waiting_first() + p.waiting_second(), 0u);
}

TEST(StampPairer, AnotherSessionsSampleOfTheSameStampIsNoPartner) {
  Pairer p(8);
  Imu i;
  Js j;
  EXPECT_FALSE(p.offer_first(js(1, 0, 1), i));
  EXPECT_FALSE(p.offer_second(imu(1, 0, 2), j));
  EXPECT_TRUE(p.offer_second(imu(1, 0, 1), j));
}

TEST(StampPairer, AFullSideDropsItsOldest) {
  Pairer p(3);
  Imu i;
  Js j;
  for (std::uint64_t s = 1; s <= 4; ++s) EXPECT_FALSE(p.offer_first(js(s, static_cast<int>(s)), i));
  EXPECT_EQ(p.unpaired(), 1u);  // stamp 1
  EXPECT_EQ(p.waiting_first(), 3u);
  EXPECT_FALSE(p.offer_second(imu(1), j));  // its partner is gone
  ASSERT_TRUE(p.offer_second(imu(2), j));
  EXPECT_EQ(j.tag, 2);
}

}  // namespace
