// The lockstep QoS file is the real-time one without the wall-clock monitors
// (config/dds/hyq_qos_lockstep.xml says why): the two files must not drift
// apart in anything else.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "hyq/runtime/process.hpp"

namespace {

std::string read(const std::string& relative) {
  std::ifstream in(hyq::runtime::Process::config_path(relative));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string strip(std::string xml, bool monitors) {
  xml = std::regex_replace(xml, std::regex(R"(<!--[\s\S]*?-->)"), "");
  if (monitors) {
    xml = std::regex_replace(xml, std::regex(R"(<deadline>[\s\S]*?</deadline>)"), "");
    xml = std::regex_replace(xml, std::regex(R"(<liveliness>[\s\S]*?</liveliness>)"), "");
  }
  return std::regex_replace(xml, std::regex(R"(\s+)"), "");
}

TEST(QosFiles, LockstepIsTheRealTimeFileWithoutDeadlineAndLiveliness) {
  const std::string realtime = read("dds/hyq_qos.xml");
  const std::string lockstep = read("dds/hyq_qos_lockstep.xml");
  ASSERT_FALSE(realtime.empty());
  ASSERT_FALSE(lockstep.empty());
  const std::string rt_plain = strip(realtime, false);
  const std::string ls_plain = strip(lockstep, false);
  // the real-time profiles do monitor the loop; the lockstep ones do not
  EXPECT_NE(rt_plain.find("<deadline>"), std::string::npos);
  EXPECT_NE(rt_plain.find("<liveliness>"), std::string::npos);
  EXPECT_EQ(ls_plain.find("<deadline>"), std::string::npos);
  EXPECT_EQ(ls_plain.find("<liveliness>"), std::string::npos);
  // and in all else they are the same
  EXPECT_EQ(strip(realtime, true), strip(lockstep, true));
}

}  // namespace
