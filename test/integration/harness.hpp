#pragma once
// Integration-test harness: real processes from build/bin on a DDS domain of
// the test's own (so tests run in parallel beside other runs), and a DDS
// participant of the test to watch and prod them.
#include <gtest/gtest.h>
#include <hyq/msgs/StatusPubSubTypes.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "hyq/launcher/process_group.hpp"
#include "hyq/runtime/process.hpp"

namespace hyq::test {

inline std::string bin(const std::string& name) {
  return (std::filesystem::path(hyq::launcher::bin_dir()) / name).string();
}

class System {
 public:
  explicit System(const std::string& test_name)
      : log_dir_(std::filesystem::temp_directory_path() / ("hyq-test-" + test_name + "-" + std::to_string(getpid()))) {
    std::filesystem::create_directories(log_dir_);
    hyq::runtime::CommandLine cli;
    cli.domain = lease_.domain();
    cli.name = "test_" + test_name;
    cli.log_level = "warn";
    observer_ = std::make_unique<hyq::runtime::Process>("hyq_test", cli);
  }

  int domain() const { return lease_.domain(); }
  hyq::runtime::Process& dds() { return *observer_; }
  hyq::launcher::ProcessGroup& group() { return group_; }
  std::string log_path(const std::string& name) const { return (log_dir_ / (name + ".log")).string(); }

  // Starts build/bin/<exe> on the test's domain; name is its instance name.
  std::size_t start(const std::string& exe, const std::string& name, std::vector<std::string> args = {}) {
    hyq::launcher::ChildSpec spec;
    spec.name = name;
    spec.executable = bin(exe);
    spec.args = {"--domain", std::to_string(domain()), "--name", name};
    spec.args.insert(spec.args.end(), args.begin(), args.end());
    spec.log_path = log_path(name);
    return group_.start(spec);
  }

  // Polls cond every 2 ms until true or timeout (wall time).
  static bool wait_until(const std::function<bool()>& cond, std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      if (cond()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return cond();
  }

 private:
  hyq::launcher::DomainLease lease_;
  std::filesystem::path log_dir_;
  hyq::launcher::ProcessGroup group_;
  std::unique_ptr<hyq::runtime::Process> observer_;
};

// Latest status of every process on the domain.
class StatusWatch {
 public:
  explicit StatusWatch(hyq::runtime::Process& p)
      : reader_(p.reader_for<hyq::msg::StatusPubSubType>(hyq::runtime::topic::status)) {}
  void poll() {
    hyq::msg::Status s;
    while (reader_.take(s)) last_[s.name().to_string()] = s;
  }
  bool has(const std::string& name) {
    poll();
    return last_.count(name) != 0;
  }
  std::uint64_t counter(const std::string& name, const std::string& counter) {
    poll();
    auto it = last_.find(name);
    if (it == last_.end()) return 0;
    for (const auto& c : it->second.counters())
      if (c.name().to_string() == counter) return c.value();
    return 0;
  }
  // Waits until `name` has reported robot time `stamp_ns` or later: in
  // lockstep robot time runs ahead of the 2 Hz status.
  bool wait_fresh(const std::string& name, std::uint64_t stamp_ns, std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    do {
      poll();
      auto it = last_.find(name);
      if (it != last_.end() && it->second.header().stamp_ns() >= stamp_ns) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    } while (std::chrono::steady_clock::now() < until);
    return false;
  }
  hyq::msg::Status status(const std::string& name) {
    poll();
    return last_[name];
  }

 private:
  hyq::runtime::Reader<hyq::msg::StatusPubSubType> reader_;
  std::map<std::string, hyq::msg::Status> last_;
};

}  // namespace hyq::test
