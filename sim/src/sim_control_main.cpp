// hyq_sim_control: pauses or resumes the simulator (hyq/sim/control), as the
// scenario runner does, for a deployment started by hand or by hyq_launch:
// the simulator of a manifest starts paused, and once every process of the
// deployment has reported its status, this resumes it, and it ends once the
// simulator's status confirms it.
//
//   hyq_sim_control resume --wait-for hyq_joint_impedance,hyq_estimator,hyq_balancer,hyq_motion_generator
//   hyq_sim_control pause
#include <CLI/CLI.hpp>

#include <hyq/msgs/SimControlPubSubTypes.h>
#include <hyq/msgs/StatusPubSubTypes.h>

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "hyq/runtime/process.hpp"

int main(int argc, char** argv) {
  std::string command;
  std::vector<std::string> wait_for;
  double timeout_s = 60.0;
  std::string sim_name = "hyq_sim";
  return hyq::runtime::run_process(
      "hyq_sim_control", argc, argv,
      [&](CLI::App& app) {
        app.add_option("command", command, "resume or pause")->required()->check(CLI::IsMember({"resume", "pause"}));
        app.add_option("--wait-for", wait_for, "Instance names that must have reported their status first")
            ->delimiter(',');
        app.add_option("--timeout", timeout_s, "Give up after this many seconds (exit 1)")->capture_default_str();
        app.add_option("--sim", sim_name,
                       "Instance name of the simulator, whose status confirms the command (\"\": send once, "
                       "unconfirmed)")
            ->capture_default_str();
      },
      [&](hyq::runtime::Process& p) {
        p.reject_unused_config();
        auto& log = p.log();
        hyq::runtime::Reader<hyq::msg::StatusPubSubType> status_reader{
            p.reader_for<hyq::msg::StatusPubSubType>(hyq::runtime::topic::status)};
        auto writer = p.make_writer<hyq::msg::SimControlPubSubType>(hyq::runtime::topic::sim_control);
        const std::set<std::string> wanted(wait_for.begin(), wait_for.end());
        std::set<std::string> seen;
        // the newest status seen of each process: a late joiner is sent the
        // writers' kept history, and only a status after the command answers it
        std::map<std::string, std::uint64_t> newest_seq;
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
        hyq::msg::Status s;
        // every process reported and the simulator's control reader matched
        for (;;) {
          while (status_reader.take(s)) {
            seen.insert(s.name().to_string());
            auto& seq = newest_seq[s.name().to_string()];
            seq = std::max(seq, static_cast<std::uint64_t>(s.header().seq()));
          }
          bool all = writer.matched() >= 1;
          for (const auto& n : wanted) all = all && seen.count(n);
          if (all) {
            // the rest of a late joiner's history comes in the same burst
            const auto settle = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
            while (std::chrono::steady_clock::now() < settle) {
              while (status_reader.take(s)) {
                auto& seq = newest_seq[s.name().to_string()];
                seq = std::max(seq, static_cast<std::uint64_t>(s.header().seq()));
              }
              std::this_thread::sleep_for(std::chrono::milliseconds(20));
            }
            break;
          }
          if (p.stop_requested()) return 1;
          if (std::chrono::steady_clock::now() > deadline) {
            std::ostringstream missing;
            if (writer.matched() < 1) missing << " the simulator";
            for (const auto& n : wanted)
              if (!seen.count(n)) missing << " " << n;
            log.error("gave up after {} s waiting for:{}", timeout_s, missing.str());
            return 1;
          }
          std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        // Sent until the simulator's status says it was obeyed: the control
        // reader that matched may be another's (the recorder's), and the
        // simulator's may match later, as through a discovery server.
        hyq::msg::SimControl ctl;
        ctl.command(command == "resume" ? hyq::msg::SIM_RESUME : hyq::msg::SIM_PAUSE);
        const bool want_paused = command == "pause";
        if (sim_name.empty()) {  // a backend without that status (a robot's driver): sent once
          writer.write(ctl);
          std::this_thread::sleep_for(std::chrono::milliseconds(200));  // delivered before the writer goes
          log.info("sent {}", command);
          return 0;
        }
        // obeyed: paused, or stepping (running, or degraded: e.g. no torque
        // commands yet, in damping); not the lockstep wait for a controller
        const auto obeyed = [&](const hyq::msg::Status& st) {
          if (want_paused) return st.detail().to_string() == "paused";
          return st.state() == hyq::msg::PROCESS_RUNNING || st.state() == hyq::msg::PROCESS_DEGRADED;
        };
        for (int sent = 1;; ++sent) {
          writer.write(ctl);
          const auto resend = std::chrono::steady_clock::now() + std::chrono::milliseconds(1500);
          while (std::chrono::steady_clock::now() < resend) {
            while (status_reader.take(s))
              if (s.name().to_string() == sim_name && s.header().seq() > newest_seq[sim_name] && obeyed(s)) {
                log.info("sent {}{}: {} is {}", command, sent > 1 ? " (" + std::to_string(sent) + " times)" : "",
                         sim_name, want_paused ? "paused" : "running");
                return 0;
              }
            if (p.stop_requested()) return 1;
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
          }
          if (std::chrono::steady_clock::now() > deadline) {
            log.error("gave up after {} s: {} did not report that it {}", timeout_s, sim_name,
                      want_paused ? "paused" : "resumed");
            return 1;
          }
        }
      });
}
