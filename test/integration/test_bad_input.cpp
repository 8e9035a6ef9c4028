// Malformed files stop a process at start: non-zero exit, one line naming
// the file and the problem.
#include <fstream>
#include <sstream>

#include "harness.hpp"

namespace {

using hyq::test::System;
using namespace std::chrono_literals;

std::string write_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("hyq-bad-" + std::to_string(getpid()) + "-" + name);
  std::ofstream(path) << text;
  return path.string();
}

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) lines.push_back(l);
  return lines;
}

struct Case {
  std::string exe, file;
  std::vector<std::string> args;
};

// Starts exe with args and waits for it to end; its exit and its log's lines.
struct Ended {
  hyq::launcher::ExitInfo info;
  std::vector<std::string> lines;
};
Ended run_to_exit(const std::string& test, const std::string& exe, const std::vector<std::string>& args) {
  System sys(test);
  const auto i = sys.start(exe, "p", args);
  Ended e{sys.group().wait(i, 20s), {}};
  e.lines = lines_of(sys.log_path("p"));
  return e;
}

void expect_one_line_error(const Case& c) {
  const Ended e = run_to_exit("bad-" + c.exe, c.exe, c.args);
  const auto& info = e.info;
  const auto& lines = e.lines;
  ASSERT_TRUE(info.exited) << c.exe << " kept running";
  EXPECT_NE(info.code, 0);
  ASSERT_EQ(lines.size(), 1u) << c.exe << " printed:\n"
                              << [&] {
                                   std::string all;
                                   for (const auto& l : lines) all += l + "\n";
                                   return all;
                                 }();
  EXPECT_NE(lines[0].find(c.file), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("error"), std::string::npos) << lines[0];
}

const char* kProcesses[] = {"hyq_sim",      "hyq_joint_impedance",  "hyq_recorder",      "hyq_estimator",
                            "hyq_balancer", "hyq_motion_generator", "hyq_posture_player"};

TEST(BadInput, MalformedYamlStopsEveryProcess) {
  const std::string yaml = write_file("bad.yaml", "mode: [lockstep\nwatchdog: {timeout_s: 0.01\n");
  for (const char* exe : kProcesses) expect_one_line_error({exe, yaml, {"--config", yaml}});
}

TEST(BadInput, WrongTypeInYamlNamesTheKey) {
  const std::string yaml = write_file("wrongtype.yaml", "physics_substeps: many\n");
  const auto [info, lines] = run_to_exit("bad-type", "hyq_sim", {"--config", yaml});
  ASSERT_TRUE(info.exited);
  EXPECT_NE(info.code, 0);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find(yaml), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("physics_substeps"), std::string::npos) << lines[0];
}

TEST(BadInput, MalformedUrdfStopsTheProcessesThatLoadIt) {
  const std::string urdf = write_file("bad.urdf", "<robot name=\"hyq\"><link name=\"trunk\"><inertial>\n");
  for (const char* exe : {"hyq_sim", "hyq_joint_impedance", "hyq_estimator", "hyq_balancer", "hyq_motion_generator",
                          "hyq_posture_player"})
    expect_one_line_error({exe, urdf, {"--set", "urdf=" + urdf}});
  const std::string missing_joint =
      write_file("nojoint.urdf", "<robot name=\"hyq\"><link name=\"base_link\"/></robot>\n");
  expect_one_line_error({"hyq_sim", missing_joint, {"--set", "urdf=" + missing_joint}});
}

TEST(BadInput, MalformedQosProfileStopsEveryProcess) {
  const std::string xml =
      write_file("bad.xml", "<?xml version=\"1.0\"?><dds><profiles><participant profile_name=\"x\">");
  for (const char* exe : kProcesses) expect_one_line_error({exe, xml, {"--qos-file", xml}});
  // a valid file without the profiles the process needs
  const std::string empty =
      write_file("empty.xml",
                 "<?xml version=\"1.0\"?><dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\"><profiles>"
                 "<participant profile_name=\"hyq\"><rtps/></participant></profiles></dds>");
  expect_one_line_error({"hyq_sim", empty, {"--qos-file", empty}});
}

}  // namespace

// Configurations that parse but cannot work stop the new processes at start,
// naming the file: an unreachable posture script, a phase list that lifts
// twice, estimator thresholds the wrong way round.
TEST(BadInput, UnusableComponentConfigurationsNameTheFile) {
  const std::string script =
      write_file("unreachable.yaml",
                 "nominal_posture: [-0.2, 0.75, -1.5, -0.2, 0.75, -1.5, -0.2, -0.75, 1.5, -0.2, -0.75, 1.5]\n"
                 "kp: [400, 400, 400, 400, 400, 400, 400, 400, 400, 400, 400, 400]\n"
                 "kd: [12, 12, 12, 12, 12, 12, 12, 12, 12, 12, 12, 12]\n"
                 "keyframes:\n  - {t: 0.0}\n  - {t: 1.0, trunk: [0, 0, 0.5, 0, 0, 0]}\n");
  expect_one_line_error({"hyq_posture_player", script, {"--config", script}});
  const std::string phases = write_file("phases.yaml",
                                        "phases:\n  - {kind: lift_off, pair: RF_LH, duration_s: 1.0}\n  - {kind: "
                                        "lift_off, pair: RF_LH, duration_s: 1.0}\n");
  expect_one_line_error({"hyq_motion_generator", phases, {"--config", phases}});
  const std::string est = write_file("estimator_bad.yaml", "contact: {force_on_n: 10.0, force_off_n: 40.0}\n");
  expect_one_line_error({"hyq_estimator", est, {"--config", est}});
}

// A key that a process does not read (misspelt, or meant for another section
// or process) stops it at start, naming the file and the key, whether it is
// in the file or given with --set; it is never ignored in silence.
TEST(BadInput, AKeyTheProcessDoesNotReadStopsItNamingTheFileAndTheKey) {
  for (const char* exe : kProcesses) {
    const auto [info, lines] =
        run_to_exit(std::string("bad-key-") + exe, exe, {"--set", "no_such_section.no_such_key=1"});
    ASSERT_TRUE(info.exited) << exe << " kept running";
    EXPECT_EQ(info.code, 2) << exe;
    ASSERT_EQ(lines.size(), 1u) << exe;
    EXPECT_NE(lines[0].find("unknown key 'no_such_section.no_such_key'"), std::string::npos) << lines[0];
    EXPECT_NE(lines[0].find("(given with --set)"), std::string::npos) << lines[0];
  }
  // the runtime's own keys count as read, also when the command line's value wins
  {
    System sys("good-dds-keys");
    const auto i = sys.start("hyq_joint_impedance", "p",
                             {"--set", "dds.domain=0", "--set", "dds.ownership_strength=3", "--set",
                              "dds.qos_file=" + hyq::runtime::Process::config_path("dds/hyq_qos.xml")});
    const auto info = sys.group().wait(i, 3s);
    EXPECT_FALSE(info.exited) << "exited with " << info.code;
    sys.group().stop(i);
  }
  // in the file: the simulator's own file with one key misspelt
  std::ifstream in(hyq::runtime::Process::config_path("sim.yaml"));
  std::stringstream text;
  text << in.rdbuf();
  const std::string yaml = write_file("typo.yaml", text.str() + "\nphysics_substep: 4\n");
  const auto [info, lines] = run_to_exit("bad-key-file", "hyq_sim", {"--config", yaml});
  ASSERT_TRUE(info.exited);
  EXPECT_EQ(info.code, 2);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find(yaml + ": unknown key 'physics_substep'"), std::string::npos) << lines[0];
}
