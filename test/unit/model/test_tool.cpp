// The hyq_model command-line tool.
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>

#include "test_util.hpp"

namespace {

struct ToolRun {
  int status = -1;
  std::string out;
};

ToolRun run(const std::string& args) {
  ToolRun r;
  const std::string cmd = std::string(HYQ_MODEL_TOOL) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

double json_number_after(const std::string& s, const std::string& key) {
  const size_t k = s.find("\"" + key + "\"");
  if (k == std::string::npos) return NAN;
  const size_t c = s.find_first_of("-0123456789", s.find(':', k));
  return std::stod(s.substr(c));
}

}  // namespace

TEST(Tool, Info) {
  const ToolRun r = run("--urdf " HYQ_TEST_URDF " info");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("mass: 84.7560 kg"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("lf:"), std::string::npos);
  EXPECT_NE(r.out.find("CoM"), std::string::npos);
}

TEST(Tool, EvalJson) {
  std::string q = "0 0 0.6 0.1 -0.2 0.3";
  for (int j = 0; j < 12; ++j) q += " " + std::to_string(hm::home_joint_positions()[j]);
  std::string qd;
  for (int i = 0; i < 18; ++i) qd += " " + std::to_string(0.1 * (i % 5) - 0.2);
  const ToolRun r = run("--urdf " HYQ_TEST_URDF " eval --q " + q + " --qd" + qd + " --json");
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* key : {"\"H\"", "\"bias\"", "\"feet\"", "\"jacobian_world\"", "\"jacobian_base\"", "\"com\"",
                          "\"angular_momentum_base_origin\"", "\"base\""})
    EXPECT_NE(r.out.find(key), std::string::npos) << key;
  EXPECT_NEAR(json_number_after(r.out, "mass"), 84.756, 1e-9);
  // The lf foot position agrees with the library.
  const hm::Model& m = testutil::hyq_model();
  hm::Data d(m);
  hm::RpyConfigVector x;
  x << 0, 0, 0.6, 0.1, -0.2, 0.3, hm::home_joint_positions();
  hm::forward_kinematics(m, d, hm::configuration_from_rpy(x));
  const size_t lf = r.out.find("\"lf\"");
  ASSERT_NE(lf, std::string::npos);
  EXPECT_NEAR(json_number_after(r.out.substr(lf), "position_world"), d.foot_pos_world[0].x(), 1e-12);
}

TEST(Tool, MalformedUrdfExitsNonZeroWithOneLine) {
  const std::string path = ::testing::TempDir() + "hyq_bad.urdf";
  {
    FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_TRUE(f);
    std::fputs("<robot name='bad'><link name='a'><joint></robot>", f);
    std::fclose(f);
  }
  const ToolRun r = run("--urdf " + path + " info");
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_NE(r.out.find(path), std::string::npos) << r.out;
  const ToolRun missing = run("--urdf /nonexistent.urdf info");
  EXPECT_NE(missing.status, 0);
  EXPECT_EQ(std::count(missing.out.begin(), missing.out.end(), '\n'), 1) << missing.out;
  EXPECT_NE(missing.out.find("/nonexistent.urdf"), std::string::npos);
}

TEST(Tool, EvalRejectsWrongArity) { EXPECT_NE(run("--urdf " HYQ_TEST_URDF " eval --q 1 2 3").status, 0); }
