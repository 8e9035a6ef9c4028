// hyq_launch: starts one host's share of a deployment (manifest.hpp) and
// keeps it running until SIGINT or SIGTERM, then stops it (SIGINT, then
// SIGKILL after 10 s). A process that ends on its own is reported and the
// others go on, so that one can be swapped by hand while the rest runs.
//
//   hyq_launch deploy/manifests/onboard_offboard.yaml --host onboard [--domain N] [--log-dir DIR]
//   hyq_launch MANIFEST --list      the hosts and each process's command line
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <thread>

#include "hyq/launcher/manifest.hpp"
#include "hyq/runtime/process.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

std::string quoted(const hyq::launcher::ChildSpec& s) {
  std::string line = s.executable;
  for (const auto& a : s.args) line += " " + (a.find_first_of(" {}[],:") == std::string::npos ? a : "'" + a + "'");
  return line;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hyq_launch — starts one host's processes of a deployment manifest"};
  std::string manifest_path, host_name, log_dir;
  int domain = -1;
  bool list = false;
  app.add_option("manifest", manifest_path, "Deployment manifest (deploy/manifests/*.yaml)")->required();
  app.add_option("--host", host_name, "The host whose processes to start");
  app.add_option("--domain", domain, "DDS domain id (default: $HYQ_DOMAIN, else the manifest's)");
  app.add_option("--log-dir", log_dir, "One log file per process here (default: this terminal)");
  app.add_flag("--list", list, "Print the hosts and their command lines, start nothing");
  CLI11_PARSE(app, argc, argv);

  hyq::launcher::Manifest manifest;
  try {
    manifest = hyq::launcher::readManifest(hyq::runtime::Config::load(manifest_path));
  } catch (const hyq::runtime::ConfigError& e) {
    std::cerr << "hyq_launch: error: " << e.what() << std::endl;
    return 2;
  }
  if (domain < 0) domain = std::getenv("HYQ_DOMAIN") ? std::atoi(std::getenv("HYQ_DOMAIN")) : manifest.domain;
  const std::string bin_dir = hyq::launcher::bin_dir();
  const std::string config_dir = hyq::runtime::Process::config_path("");

  if (list) {
    for (const auto& [name, host] : manifest.hosts) {
      std::cout << name << " (profile " << host.profile << "):\n";
      for (const auto& p : host.processes)
        std::cout << "  " << quoted(hyq::launcher::childSpec(p, host, domain, bin_dir, config_dir, "")) << "\n";
    }
    return 0;
  }
  const auto it = manifest.hosts.find(host_name);
  if (it == manifest.hosts.end()) {
    std::string names;
    for (const auto& [name, host] : manifest.hosts) names += (names.empty() ? "" : ", ") + name;
    std::cerr << "hyq_launch: error: " << manifest_path << ": no host '" << host_name << "' (hosts: " << names << ")"
              << std::endl;
    return 2;
  }
  if (!log_dir.empty()) std::filesystem::create_directories(log_dir);

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  hyq::launcher::ProcessGroup group;
  try {
    for (const auto& p : it->second.processes) {
      const auto spec = hyq::launcher::childSpec(p, it->second, domain, bin_dir, config_dir, log_dir);
      group.start(spec);
      std::cout << "hyq_launch: started " << p.name << ": " << quoted(spec) << std::endl;
    }
  } catch (const std::exception& e) {
    std::cerr << "hyq_launch: error: " << e.what() << std::endl;
    return 2;  // the group stops what did start
  }

  std::vector<bool> reported(group.size(), false);
  bool any_failed = false;
  while (!g_stop.load()) {
    std::size_t running = 0;
    for (std::size_t i = 0; i < group.size(); ++i) {
      if (group.running(i)) {
        ++running;
      } else if (!reported[i]) {
        reported[i] = true;
        const auto& info = group.info(i);
        any_failed |= info.code != 0;
        std::cerr << "hyq_launch: " << group.spec(i).name << " ended"
                  << (info.signal ? " by signal " + std::to_string(info.signal) : " with status " + std::to_string(info.code))
                  << "; the others go on" << std::endl;
      }
    }
    if (running == 0) return any_failed ? 1 : 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (std::size_t i = group.size(); i-- > 0;)
    if (group.running(i)) group.stop(i);
  std::cout << "hyq_launch: stopped " << host_name << std::endl;
  return 0;
}
