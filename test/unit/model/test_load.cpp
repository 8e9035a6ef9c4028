// URDF loading, the model's structure, and the sanity list of hyq-parameters.md,
// checked both on the URDF through urdfdom and on the model.
#include <urdf_parser/urdf_parser.h>

#include <cmath>

#include "test_util.hpp"

using testutil::hyq_model;

namespace {

constexpr double kDeg = M_PI / 180.0;

struct Published {
  double lo, hi;
};
// hyq-parameters.md, "Joints": limits with their signs.
Published published_limits(hm::Leg leg, hm::LegJoint j) {
  const bool front = leg == hm::Leg::LF || leg == hm::Leg::RF;
  switch (j) {
    case hm::LegJoint::HAA:
      return {-70 * kDeg, 25 * kDeg};
    case hm::LegJoint::HFE:
      return front ? Published{-50 * kDeg, 70 * kDeg} : Published{-70 * kDeg, 50 * kDeg};
    case hm::LegJoint::KFE:
      return front ? Published{-140 * kDeg, -20 * kDeg} : Published{20 * kDeg, 140 * kDeg};
  }
  return {0, 0};
}

std::string joint_name(hm::Leg leg, hm::LegJoint j) {
  return std::string(hm::leg_name(leg)) + "_" + hm::leg_joint_name(j) + "_joint";
}

hm::ConfigVector home_config() {
  return hm::make_configuration(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), hm::home_joint_positions());
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (size_t pos = 0; (pos = s.find(from, pos)) != std::string::npos; pos += to.size())
    s.replace(pos, from.size(), to);
  return s;
}

}  // namespace

TEST(ModelLoad, StructureAndNames) {
  const hm::Model& m = hyq_model();
  EXPECT_EQ(m.name(), "hyq");
  EXPECT_EQ(m.num_bodies(), hm::kNumBodies);
  EXPECT_EQ(m.body(0).parent, -1);
  for (hm::Leg leg : hm::kAllLegs)
    for (int k = 0; k < 3; ++k) {
      const auto j = static_cast<hm::LegJoint>(k);
      const int idx = hm::joint_index(leg, j);
      EXPECT_EQ(m.joint(idx).name, joint_name(leg, j));
      EXPECT_EQ(m.joint_id(joint_name(leg, j)), idx);
      EXPECT_EQ(m.joint(idx).body, idx + 1);
      EXPECT_LT(m.body(idx + 1).parent, idx + 1);
      EXPECT_DOUBLE_EQ(m.effort_limits()[idx], 150.0);
      EXPECT_DOUBLE_EQ(m.velocity_limits()[idx], 12.0);
      EXPECT_DOUBLE_EQ(m.damping()[idx], 0.1);
    }
  // Fixed links became frames on their parent body.
  EXPECT_EQ(m.body_id("base_link"), 0);
  EXPECT_EQ(m.body_id("trunk"), 0);
  for (hm::Leg leg : hm::kAllLegs) {
    const std::string foot = std::string(hm::leg_name(leg)) + "_foot";
    ASSERT_GE(m.frame_id(foot), 0);
    EXPECT_EQ(m.body_id(foot), m.foot_body(leg));
    EXPECT_EQ(m.body(m.foot_body(leg)).name, std::string(hm::leg_name(leg)) + "_lowerleg");
    EXPECT_NEAR(m.leg(leg).foot.norm(), 0.341, 1e-12);
  }
}

TEST(ModelLoad, TotalMass) {
  EXPECT_NEAR(hyq_model().total_mass(), 84.76, 0.01);
  // Independently through urdfdom: the sum of the links' masses.
  const auto urdf = urdf::parseURDF(testutil::read_file(HYQ_TEST_URDF));
  ASSERT_TRUE(urdf);
  double mass = 0.0;
  for (const auto& kv : urdf->links_)
    if (kv.second->inertial) mass += kv.second->inertial->mass;
  EXPECT_NEAR(mass, 84.76, 0.01);
  EXPECT_NEAR(mass, hyq_model().total_mass(), 1e-12);
  hm::Data d(hyq_model());
  hm::compute_center_of_mass(hyq_model(), d, home_config());
  EXPECT_NEAR(d.mass, mass, 1e-12);
}

TEST(ModelSanity, HomeFeetLevelSymmetricAndBelowTrunk) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  hm::forward_kinematics(m, d, home_config());
  const auto& f = d.foot_pos_world;
  const int lf = 0, rf = 1, lh = 2, rh = 3;
  for (int k = 1; k < 4; ++k) EXPECT_NEAR(f[k].z(), f[0].z(), 1e-9) << "foot " << k << " height";
  // Left/right mirror: (x, y, z) -> (x, -y, z).
  const Eigen::Vector3d mirror(1, -1, 1);
  EXPECT_LT((f[lf].cwiseProduct(mirror) - f[rf]).norm(), 1e-9);
  EXPECT_LT((f[lh].cwiseProduct(mirror) - f[rh]).norm(), 1e-9);
  // Trunk 0.5-0.6 m above the feet.
  const double height = d.oMi[0].p.z() - f[0].z();
  EXPECT_GT(height, 0.5);
  EXPECT_LT(height, 0.6);
  // Feet in front of / behind the hips, outside the hips laterally, in their own quadrant.
  EXPECT_GT(f[lf].x(), 0.0);
  EXPECT_LT(f[lh].x(), 0.0);
  EXPECT_GT(f[lf].y(), 0.0);
  EXPECT_LT(f[rf].y(), 0.0);
}

TEST(ModelSanity, HomeMassDistributionMirrorSymmetric) {
  // Each left link's CoM is the mirror image of its right counterpart's.
  const hm::Model& m = hyq_model();
  const testutil::BodyPoses p = testutil::body_poses(m, home_config());
  const Eigen::Vector3d mirror(1, -1, 1);
  for (hm::Leg left : {hm::Leg::LF, hm::Leg::LH}) {
    const hm::Leg right = left == hm::Leg::LF ? hm::Leg::RF : hm::Leg::RH;
    for (int k = 0; k < 3; ++k) {
      const int bl = 1 + hm::joint_index(left, static_cast<hm::LegJoint>(k));
      const int br = 1 + hm::joint_index(right, static_cast<hm::LegJoint>(k));
      EXPECT_NEAR(m.body(bl).inertia.m, m.body(br).inertia.m, 1e-12);
      // The published lower-leg CoM has small offsets (4e-5, -1e-4) m of the same
      // sign on both sides: a 0.2 mm asymmetry of the figures themselves.
      const double tol = k == 2 ? 3e-4 : 1e-9;
      EXPECT_LT((p.com[bl].cwiseProduct(mirror) - p.com[br]).norm(), tol) << m.body(bl).name;
    }
  }
  hm::Data d(m);
  hm::compute_center_of_mass(m, d, home_config());
  EXPECT_NEAR(d.com.y(), 0.0, 1e-4);
}

TEST(ModelSanity, JointLimitsInsidePublishedRangesWithSigns) {
  const auto urdf = urdf::parseURDF(testutil::read_file(HYQ_TEST_URDF));
  ASSERT_TRUE(urdf);
  const hm::Model& m = hyq_model();
  const double tol = 1e-9;
  for (hm::Leg leg : hm::kAllLegs)
    for (int k = 0; k < 3; ++k) {
      const auto j = static_cast<hm::LegJoint>(k);
      const Published pub = published_limits(leg, j);
      const std::string name = joint_name(leg, j);
      const auto uj = urdf->getJoint(name);
      ASSERT_TRUE(uj) << name;
      EXPECT_EQ(uj->type, urdf::Joint::REVOLUTE) << name;
      ASSERT_TRUE(uj->limits) << name;
      EXPECT_EQ(Eigen::Vector3d(uj->axis.x, uj->axis.y, uj->axis.z), Eigen::Vector3d::UnitZ()) << name;
      for (double lim : {uj->limits->lower, uj->limits->upper}) {
        EXPECT_GE(lim, pub.lo - tol) << name;
        EXPECT_LE(lim, pub.hi + tol) << name;
      }
      EXPECT_LT(uj->limits->lower, uj->limits->upper) << name;
      // The model carries the same limits.
      const int idx = hm::joint_index(leg, j);
      EXPECT_DOUBLE_EQ(m.lower_limits()[idx], uj->limits->lower);
      EXPECT_DOUBLE_EQ(m.upper_limits()[idx], uj->limits->upper);
      // Signs: knees of the front legs only negative, of the hind legs only positive.
      if (j == hm::LegJoint::KFE) {
        const bool front = leg == hm::Leg::LF || leg == hm::Leg::RF;
        if (front) {
          EXPECT_LT(m.upper_limits()[idx], 0.0) << name;
        } else {
          EXPECT_GT(m.lower_limits()[idx], 0.0) << name;
        }
      }
    }
  // The home posture is inside the limits.
  const hm::JointVector home = hm::home_joint_positions();
  for (int i = 0; i < hm::kNumJoints; ++i) {
    EXPECT_GT(home[i], m.lower_limits()[i]);
    EXPECT_LT(home[i], m.upper_limits()[i]);
  }
}

TEST(ModelLoad, MalformedUrdfsGiveOneLineErrorsNamingTheSource) {
  const std::string good = testutil::read_file(HYQ_TEST_URDF);
  struct Case {
    std::string xml, expect;
  };
  const std::vector<Case> cases = {
      {"<robot name='x'><link name='a'", "malformed URDF"},
      {"not xml at all", "malformed URDF"},
      {replace_all(good, "rh_kfe_joint", "rh_knee_joint"), "rh_kfe_joint"},
      {replace_all(good, "name=\"lf_hfe_joint\" type=\"revolute\"", "name=\"lf_hfe_joint\" type=\"prismatic\""),
       "lf_hfe_joint"},
      {replace_all(good, "<mass value=\"58.96\"/>", "<mass value=\"-1\"/>"), "mass"},
      {replace_all(good, "\"lf_foot\"", "\"lf_toe\""), "lf_foot"},
  };
  for (const Case& c : cases) {
    try {
      (void)hm::Model::from_urdf_string(c.xml, "test.urdf");
      ADD_FAILURE() << "no error for a case expecting '" << c.expect << "'";
    } catch (const hm::ModelError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("test.urdf: ", 0), 0u) << what;
      EXPECT_NE(what.find(c.expect), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
  EXPECT_THROW((void)hm::Model::from_urdf_file("/nonexistent/hyq.urdf"), hm::ModelError);
}

TEST(ModelLoad, WithGravityAndCopies) {
  const hm::Model zero_g = hyq_model().with_gravity(Eigen::Vector3d::Zero());
  EXPECT_EQ(zero_g.gravity(), Eigen::Vector3d::Zero());
  EXPECT_EQ(hyq_model().gravity(), Eigen::Vector3d(0, 0, -9.81));
  hm::Data d(zero_g);
  EXPECT_LT(hm::compute_generalized_gravity(zero_g, d, home_config()).norm(), 1e-15);
}

TEST(Configuration, RpyRoundTripAndIntegrate) {
  std::mt19937 rng(3);
  for (int n = 0; n < 100; ++n) {
    hm::RpyConfigVector x;
    for (int i = 0; i < 18; ++i) x[i] = testutil::uniform(rng, -1.2, 1.2);
    const hm::ConfigVector q = hm::configuration_from_rpy(x);
    EXPECT_LT((hm::configuration_to_rpy(q) - x).norm(), 1e-12);
    EXPECT_LT((hm::rpy_to_rotation(x.segment<3>(3)) - hm::base_quaternion(q).toRotationMatrix()).norm(), 1e-12);
  }
  // integrate: composition of constant-velocity motions, and p_dot = R v_lin at t = 0.
  const hm::ConfigVector q = testutil::random_config(rng);
  const hm::TangentVector v = testutil::random_velocity(rng);
  const hm::ConfigVector a = hm::integrate(hm::integrate(q, v, 0.3), v, 0.4);
  const hm::ConfigVector b = hm::integrate(q, v, 0.7);
  EXPECT_LT((a.head<3>() - b.head<3>()).norm(), 1e-12);
  EXPECT_LT(hm::base_quaternion(a).angularDistance(hm::base_quaternion(b)), 1e-12);
  const Eigen::MatrixXd qdot =
      testutil::fd_along([](const hm::ConfigVector& x) { return Eigen::VectorXd(x); }, q, v, 1e-6);
  EXPECT_LT(testutil::rel_err(qdot, hm::configuration_derivative(q, v)), 1e-8);
}
