// hyq_launch: starts one host's share of a deployment (manifest.hpp) and
// keeps it running until SIGINT, SIGTERM or SIGHUP, then stops it (SIGINT to
// every process in reverse order, SIGKILL to what runs after 10 s or a
// second signal). A process that ends on its own is reported and the others
// go on, so that one can be swapped by hand while the rest runs. Exit
// status: 0 when every process ended cleanly, 1 otherwise, 2 when the
// manifest or the command line is wrong (nothing started).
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

#include <unistd.h>

#include "hyq/launcher/manifest.hpp"
#include "hyq/runtime/process.hpp"

namespace {

std::atomic<int> g_signals{0};
void on_signal(int) { g_signals.fetch_add(1); }

// a word as a POSIX shell reads it: as it is when plain, else in single quotes
std::string shell_word(const std::string& w) {
  if (!w.empty() && w.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=,@%+") ==
                        std::string::npos)
    return w;
  std::string out = "'";
  for (const char c : w) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// the command line, to paste into a shell
std::string quoted(const hyq::launcher::ChildSpec& s) {
  std::string line = shell_word(s.executable);
  for (const auto& a : s.args) line += " " + shell_word(a);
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
    manifest = hyq::launcher::read_manifest(hyq::runtime::Config::load(manifest_path));
  } catch (const hyq::runtime::ConfigError& e) {
    std::cerr << "hyq_launch: error: " << e.what() << std::endl;
    return 2;
  }
  if (domain < 0) domain = std::getenv("HYQ_DOMAIN") ? std::atoi(std::getenv("HYQ_DOMAIN")) : manifest.domain;
  if (domain < 0 || domain > 232) {
    std::cerr << "hyq_launch: error: DDS domain " << domain << ": must be 0..232" << std::endl;
    return 2;
  }
  const std::string bin_dir = hyq::launcher::bin_dir();
  const std::string config_dir = hyq::runtime::Process::config_path("");

  if (list) {
    for (const auto& [name, host] : manifest.hosts) {
      std::cout << name << " (profile " << host.profile << "):\n";
      for (const auto& p : host.processes)
        std::cout << "  " << quoted(hyq::launcher::child_spec(p, host, domain, bin_dir, config_dir, "")) << "\n";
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
  std::vector<hyq::launcher::ChildSpec> specs;
  for (const auto& p : it->second.processes) {
    specs.push_back(hyq::launcher::child_spec(p, it->second, domain, bin_dir, config_dir, log_dir));
    // a missing executable stops the launch before anything runs
    if (access(specs.back().executable.c_str(), X_OK) != 0) {
      std::cerr << "hyq_launch: error: " << manifest_path << ": " << p.name << ": no executable "
                << specs.back().executable << std::endl;
      return 2;
    }
  }
  std::error_code ec;
  if (!log_dir.empty() && (std::filesystem::create_directories(log_dir, ec), ec)) {
    std::cerr << "hyq_launch: error: --log-dir " << log_dir << ": " << ec.message() << std::endl;
    return 2;
  }

  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) std::signal(sig, on_signal);  // SIGHUP: a dropped terminal
  hyq::launcher::ProcessGroup group;
  // Stops every child: SIGINT to all in reverse order, one deadline of 10 s
  // for them together (a second signal: at once), then SIGKILL. True when
  // each ended cleanly (status 0, not killed).
  const auto stop_all = [&group] {
    const int signals_before = g_signals.load();
    for (std::size_t i = group.size(); i-- > 0;)
      if (group.running(i)) group.signal(i, SIGINT);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    bool clean = true;
    for (std::size_t i = group.size(); i-- > 0;) {
      while (group.running(i) && std::chrono::steady_clock::now() < deadline && g_signals.load() == signals_before)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      const auto info = group.running(i) ? group.kill(i) : group.info(i);
      clean &= !info.killed && info.signal == 0 && info.code == 0;
    }
    return clean;
  };
  try {
    for (const auto& spec : specs) {
      if (g_signals.load() > 0) break;
      group.start(spec);
      std::cout << "hyq_launch: started " << spec.name << ": " << quoted(spec) << std::endl;
    }
  } catch (const std::exception& e) {
    std::cerr << "hyq_launch: error: " << e.what() << std::endl;
    stop_all();
    return 2;
  }

  std::vector<bool> reported(group.size(), false);
  bool any_failed = false;
  while (g_signals.load() == 0) {
    std::size_t running = 0;
    for (std::size_t i = 0; i < group.size(); ++i) {
      if (group.running(i)) {
        ++running;
      } else if (!reported[i]) {
        reported[i] = true;
        const auto& info = group.info(i);
        any_failed |= info.code != 0;
        std::cerr << "hyq_launch: " << group.spec(i).name << " ended"
                  << (info.signal ? " by signal " + std::to_string(info.signal)
                                  : " with status " + std::to_string(info.code))
                  << "; the others go on" << std::endl;
      }
    }
    if (running == 0) return any_failed ? 1 : 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const bool clean = stop_all();
  std::cout << "hyq_launch: stopped " << host_name << (clean && !any_failed ? "" : " (not every process ended cleanly)")
            << std::endl;
  return clean && !any_failed ? 0 : 1;
}
