// hyq::sim::RobotDescription from config/robot/hyq.urdf: bodies, masses,
// joint limits, feet, forward kinematics, and errors naming the file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "hyq/model/hyq_model.hpp"
#include "sim_test_util.hpp"

using hyq::sim::RobotDescription;
using simtest::foot_names;
using simtest::joint_names;
using simtest::robot;
using ::testing::StartsWith;

namespace {

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct TempFile {
  std::string path;
  explicit TempFile(const std::string& text) {
    char name[] = "/tmp/hyq_urdf_test_XXXXXX";
    const int fd = mkstemp(name);
    if (fd >= 0) close(fd);
    path = name;
    std::ofstream(path) << text;
  }
  ~TempFile() { std::remove(path.c_str()); }
};

std::string load_error(const std::string& path, const std::vector<std::string>& joints = joint_names(),
                       const std::vector<std::string>& feet = foot_names()) {
  try {
    RobotDescription::from_urdf_file(path, joints, feet);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::runtime_error thrown";
  return "";
}

constexpr double kPi = 3.141592653589793;
double deg(double d) { return d * kPi / 180.0; }

}  // namespace

TEST(RobotDescription, ThirteenBodiesAndTheUrdfMasses) {
  const RobotDescription& r = robot();
  ASSERT_EQ(r.bodies.size(), 13u);
  // 58.96 (trunk) + 4 (2.93 + 2.638 + 0.881)
  EXPECT_NEAR(r.total_mass, 84.756, 1e-6);
  EXPECT_NEAR(r.bodies[0].mass, 58.96, 1e-9);
  EXPECT_EQ(r.bodies[0].parent_joint, -1);
  double sum = 0;
  for (const auto& b : r.bodies) sum += b.mass;
  EXPECT_NEAR(sum, 84.756, 1e-9);
  for (int j = 0; j < 12; ++j) {
    const double expect = j % 3 == 0 ? 2.93 : j % 3 == 1 ? 2.638 : 0.881;
    EXPECT_NEAR(r.bodies[static_cast<std::size_t>(r.joints[j].child_body)].mass, expect, 1e-9) << j;
  }
}

TEST(RobotDescription, JointsInTheRequestedOrderWithUrdfLimits) {
  const RobotDescription& r = robot();
  ASSERT_EQ(r.joints.size(), 12u);
  for (std::size_t j = 0; j < 12; ++j) {
    EXPECT_EQ(r.joints[j].name, joint_names()[j]);
    EXPECT_DOUBLE_EQ(r.joints[j].effort, 150.0);
    EXPECT_DOUBLE_EQ(r.joints[j].velocity, 12.0);
    EXPECT_DOUBLE_EQ(r.joints[j].damping, 0.1);
  }
  // hyq.urdf: haa [-70, 25] deg; front hfe [-50, 70], kfe [-140, -20]; hind hfe [-70, 50], kfe [20, 140]
  for (int leg = 0; leg < 4; ++leg) {
    const bool front = leg < 2;
    const auto& haa = r.joints[static_cast<std::size_t>(3 * leg)];
    const auto& hfe = r.joints[static_cast<std::size_t>(3 * leg + 1)];
    const auto& kfe = r.joints[static_cast<std::size_t>(3 * leg + 2)];
    EXPECT_NEAR(haa.lower, deg(-70), 1e-12);
    EXPECT_NEAR(haa.upper, deg(25), 1e-12);
    EXPECT_NEAR(hfe.lower, deg(front ? -50 : -70), 1e-12);
    EXPECT_NEAR(hfe.upper, deg(front ? 70 : 50), 1e-12);
    EXPECT_NEAR(kfe.lower, deg(front ? -140 : 20), 1e-12);
    EXPECT_NEAR(kfe.upper, deg(front ? -20 : 140), 1e-12);
  }
}

TEST(RobotDescription, JointOrderFollowsTheGivenNames) {
  std::vector<std::string> reversed(joint_names().rbegin(), joint_names().rend());
  const RobotDescription r = RobotDescription::from_urdf_file(HYQ_URDF, reversed, foot_names());
  for (std::size_t j = 0; j < 12; ++j) EXPECT_EQ(r.joints[j].name, reversed[j]);
  EXPECT_NEAR(r.total_mass, 84.756, 1e-6);
}

TEST(RobotDescription, FeetAreSpheresOnTheLowerLegs) {
  const RobotDescription& r = robot();
  ASSERT_EQ(r.feet.size(), 4u);
  for (std::size_t f = 0; f < 4; ++f) {
    EXPECT_EQ(r.feet[f].link, foot_names()[f]);
    EXPECT_NEAR(r.feet[f].radius, 0.02175, 1e-12);
    EXPECT_EQ(r.feet[f].body, r.joints[3 * f + 2].child_body);  // the KFE's child
    EXPECT_EQ(r.body_of_link(foot_names()[f]), r.feet[f].body);
    // lf_foot_joint origin: 0.341 m along the lower leg's x
    EXPECT_NEAR((r.feet[f].centre_in_body - Eigen::Vector3d(0.341, 0, 0)).norm(), 0.0, 1e-9);
  }
  EXPECT_EQ(r.body_of_link("trunk"), 0);
  EXPECT_EQ(r.body_of_link("base_link"), 0);
  EXPECT_EQ(r.body_of_link("no_such_link"), -1);
}

TEST(RobotDescription, FeetAgreeWithTheRigidBodyModel) {
  // two independent URDF readers: hyq_sim's forward kinematics and hyq_model's
  const hyq::model::Model m = hyq::model::Model::from_urdf_file(HYQ_URDF);
  hyq::model::Data d(m);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const auto p = simtest::posture(Eigen::Vector3d(0.3, -0.2, 1.1), simtest::random_q(rng, 0.0),
                                    simtest::random_orientation(rng));
    hyq::model::JointVector qj = p.q;
    hyq::model::forward_kinematics(m, d, hyq::model::make_configuration(p.base_position, p.base_orientation, qj));
    const auto feet = simtest::fk_feet(p);
    for (int f = 0; f < 4; ++f)
      EXPECT_LT((feet[static_cast<std::size_t>(f)] - d.foot_pos_world[static_cast<std::size_t>(f)]).norm(), 1e-9)
          << "trial " << trial << " foot " << f;
  }
}

TEST(RobotDescriptionErrors, MissingFileNamesIt) {
  const std::string path = "/nonexistent_dir_hyq/robot.urdf";
  EXPECT_THAT(load_error(path), StartsWith(path + ": "));
}

TEST(RobotDescriptionErrors, MalformedXmlNamesTheFile) {
  TempFile f("<robot name=\"x\"><link name=\"a\"></robot");
  EXPECT_THAT(load_error(f.path), StartsWith(f.path + ": "));
}

TEST(RobotDescriptionErrors, NotXmlAtAllNamesTheFile) {
  TempFile f("this is not a urdf\n");
  EXPECT_THAT(load_error(f.path), StartsWith(f.path + ": "));
}

TEST(RobotDescriptionErrors, UnknownJointNameNamesFileAndJoint) {
  std::vector<std::string> joints = joint_names();
  joints[4] = "no_such_joint";
  const std::string msg = load_error(HYQ_URDF, joints);
  EXPECT_THAT(msg, StartsWith(std::string(HYQ_URDF) + ": "));
  // names the unknown joint or the URDF joint it displaced
  EXPECT_THAT(msg, ::testing::AnyOf(::testing::HasSubstr("no_such_joint"), ::testing::HasSubstr("rf_hfe_joint")));
}

TEST(RobotDescriptionErrors, ExtraJointNameNamesFileAndJoint) {
  std::vector<std::string> joints = joint_names();
  joints.push_back("no_such_joint");
  const std::string msg = load_error(HYQ_URDF, joints);
  EXPECT_THAT(msg, StartsWith(std::string(HYQ_URDF) + ": "));
  EXPECT_THAT(msg, ::testing::HasSubstr("no_such_joint"));
}

TEST(RobotDescriptionErrors, UnknownFootNamesFileAndFoot) {
  std::vector<std::string> feet = foot_names();
  feet[2] = "no_such_foot";
  const std::string msg = load_error(HYQ_URDF, joint_names(), feet);
  EXPECT_THAT(msg, StartsWith(std::string(HYQ_URDF) + ": "));
  EXPECT_THAT(msg, ::testing::HasSubstr("no_such_foot"));
}

TEST(RobotDescriptionErrors, JointWithoutLimitNamesTheFile) {
  std::string xml = read(HYQ_URDF);
  const std::string limit =
      "<limit lower=\"-1.2217304763960306\" upper=\"0.4363323129985824\" effort=\"150.0\" velocity=\"12.0\"/>";
  const auto at = xml.find(limit);
  ASSERT_NE(at, std::string::npos);
  xml.replace(at, limit.size(), "");  // lf_haa_joint loses its <limit>
  TempFile f(xml);
  EXPECT_THAT(load_error(f.path), StartsWith(f.path + ": "));
}
