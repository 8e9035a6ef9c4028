// Analytic leg IK: round trips, branches, errors, and independence from the
// URDF's particular lengths.
#include "test_util.hpp"

using testutil::hyq_model;

namespace {

void round_trip(const hm::Model& m, unsigned seed, int n) {
  std::mt19937 rng(seed);
  double worst_pos = 0.0, worst_q = 0.0;
  for (int i = 0; i < n; ++i) {
    const hm::JointVector j = testutil::random_joints(rng, m);
    const hm::JointVector current = testutil::random_joints(rng, m);
    for (hm::Leg leg : hm::kAllLegs) {
      const int k = hm::leg_index(leg);
      const Eigen::Vector3d q = j.segment<3>(3 * k);
      const Eigen::Vector3d target = hm::leg_forward_kinematics(m, leg, q);
      for (int variant = 0; variant < 2; ++variant) {
        const hm::LegIkResult r = variant == 0 ? hm::leg_inverse_kinematics(m, leg, target, current.segment<3>(3 * k))
                                               : hm::leg_inverse_kinematics(m, leg, target);
        ASSERT_TRUE(r.ok()) << hm::describe(m, leg, r) << " q " << q.transpose();
        worst_pos = std::max(worst_pos, (hm::leg_forward_kinematics(m, leg, r.q) - target).norm());
        worst_q = std::max(worst_q, (r.q - q).norm());
      }
    }
  }
  EXPECT_LT(worst_pos, 1e-9);
  EXPECT_LT(worst_q, 1e-6);  // unique solution within the limits
}

}  // namespace

TEST(LegIk, RoundTripOverRandomReachableTargets) { round_trip(hyq_model(), 30, 2000); }

TEST(LegIk, HomePostureAndKneeDirections) {
  const hm::Model& m = hyq_model();
  const hm::JointVector home = hm::home_joint_positions();
  for (hm::Leg leg : hm::kAllLegs) {
    const int k = hm::leg_index(leg);
    const Eigen::Vector3d q = home.segment<3>(3 * k);
    const hm::LegIkResult r = hm::leg_inverse_kinematics(m, leg, hm::leg_forward_kinematics(m, leg, q));
    ASSERT_TRUE(r.ok());
    EXPECT_LT((r.q - q).norm(), 1e-9);
    const bool front = leg == hm::Leg::LF || leg == hm::Leg::RF;
    EXPECT_EQ(r.q[2] < 0.0, front);  // front knees negative, hind positive
  }
}

TEST(LegIk, UnreachableTargets) {
  const hm::Model& m = hyq_model();
  for (hm::Leg leg : hm::kAllLegs) {
    const hm::Model::LegGeometry& g = m.leg(leg);
    const Eigen::Vector3d hip = g.haa.p;
    // Far away.
    hm::LegIkResult r = hm::leg_inverse_kinematics(m, leg, hip + Eigen::Vector3d(0.1, 0.0, -1.5));
    EXPECT_EQ(r.status, hm::IkStatus::Unreachable);
    EXPECT_FALSE(r.ok());
    EXPECT_NE(std::string(r.message()).find("unreachable"), std::string::npos);
    // At the HFE joint itself (closer than |L1 - L2|).
    const Eigen::Vector3d hfe_home = g.haa.act(Eigen::Vector3d(g.hfe.p));
    r = hm::leg_inverse_kinematics(m, leg, hfe_home);
    EXPECT_EQ(r.status, hm::IkStatus::Unreachable);
    // On the HAA axis.
    r = hm::leg_inverse_kinematics(m, leg, hip + 0.3 * g.haa.R.col(2));
    EXPECT_EQ(r.status, hm::IkStatus::Unreachable);
    // Invalid.
    r = hm::leg_inverse_kinematics(m, leg, Eigen::Vector3d(NAN, 0, 0));
    EXPECT_EQ(r.status, hm::IkStatus::InvalidInput);
  }
}

TEST(LegIk, OutOfLimitTargets) {
  const hm::Model& m = hyq_model();
  for (hm::Leg leg : hm::kAllLegs) {
    const int j0 = 3 * hm::leg_index(leg);
    const Eigen::Vector3d lo = m.lower_limits().segment<3>(j0), hi = m.upper_limits().segment<3>(j0);
    const Eigen::Vector3d mid = 0.5 * (lo + hi);
    for (int joint = 0; joint < 3; ++joint) {
      // Beyond the upper / lower limit of one joint, the others in the middle.
      for (double side : {1.0, -1.0}) {
        Eigen::Vector3d q = mid;
        q[joint] = side > 0 ? hi[joint] + 0.1 : lo[joint] - 0.1;
        if (joint == 2 && std::abs(q[2]) < 0.05) continue;  // would be a straight knee
        // Keep the knee on the URDF's side so the geometric solution is q itself.
        if (joint == 2 && (q[2] > 0) != (mid[2] > 0)) continue;
        const hm::LegIkResult r = hm::leg_inverse_kinematics(m, leg, hm::leg_forward_kinematics(m, leg, q), mid);
        ASSERT_EQ(r.status, hm::IkStatus::OutOfLimits)
            << hm::leg_name(leg) << " joint " << joint << " q " << q.transpose();
        EXPECT_EQ(r.joint, joint);
        EXPECT_LT((r.q - q).norm(), 1e-9);
        const std::string msg = hm::describe(m, leg, r);
        EXPECT_NE(msg.find(m.joint(j0 + joint).name), std::string::npos) << msg;
      }
    }
  }
}

TEST(LegIk, GeometryIsReadFromTheModel) {
  // Longer upper legs, shorter lower legs and a moved hip: IK still inverts FK.
  std::string xml = testutil::read_file(HYQ_TEST_URDF);
  auto replace_all = [&](const std::string& from, const std::string& to) {
    for (size_t pos = 0; (pos = xml.find(from, pos)) != std::string::npos; pos += to.size())
      xml.replace(pos, from.size(), to);
  };
  replace_all("<origin xyz=\"0.35 0 0\" rpy=\"0 0 0\"/>", "<origin xyz=\"0.42 0 0\" rpy=\"0 0 0\"/>");
  replace_all("<origin xyz=\"0.341 0 0\"", "<origin xyz=\"0.30 0 0\"");
  replace_all("<origin xyz=\"0.08 0 0\"", "<origin xyz=\"0.10 0 0\"");
  replace_all("0.3735 0.207", "0.40 0.25");
  const hm::Model m = hm::Model::from_urdf_string(xml, "modified.urdf");
  EXPECT_NEAR(m.leg(hm::Leg::LF).L1, 0.42, 1e-12);
  EXPECT_NEAR(m.leg(hm::Leg::LF).L2, 0.30, 1e-12);
  round_trip(m, 31, 300);
}
