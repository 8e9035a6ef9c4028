#pragma once
// The one runtime every process of the system is built on: command line,
// configuration, logging, DDS participant and endpoints from XML profiles,
// status reporting and clean shutdown on SIGINT/SIGTERM.
//
//   int main(int argc, char** argv) {
//     return hyq::runtime::run_process("hyq_x", argc, argv, add_options,
//                                      [&](hyq::runtime::Process& p) { ...; return 0; });
//   }
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "hyq/runtime/config.hpp"
#include "hyq/runtime/pubsub.hpp"
#include "hyq/runtime/status.hpp"
#include "hyq/runtime/topics.hpp"
#include "hyq/runtime/type_support.hpp"

namespace CLI {
class App;
}
namespace spdlog {
class logger;
}

namespace hyq::runtime {

// A problem that stops a process at start (bad file, profile, URDF, ...):
// what() is one line naming the file and the problem.
class StartupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CommandLine {
  std::string name;                       // instance name (default: the process kind)
  std::string config_path;                // --config
  std::vector<std::string> overrides;     // --set KEY=VALUE
  int domain = -1;                        // --domain (default: $HYQ_DOMAIN or 0)
  std::string profile = "hyq";            // --profile: participant profile name
  std::string qos_file;                   // --qos-file (default: config/dds/hyq_qos.xml)
  std::string log_level = "info";         // --log-level
  std::optional<std::uint32_t> strength;  // --strength: ownership strength of this instance's writers
  // --discovery-server ADDR:PORT[;ADDR:PORT...]: discover the other participants
  // through these Fast DDS discovery servers (a CLIENT of each; the position
  // in the list is the server's id) instead of by multicast (default: dds.discovery_server)
  std::string discovery_servers;
  // --peers ADDR,ADDR...: simple discovery by unicast to these hosts instead of
  // multicast (default: dds.peers)
  std::string peers;
  // Set by hyq_discovery_server only: this participant is discovery server
  // discovery_server_id, listening for its clients at ADDR:PORT.
  std::string discovery_listen;
  int discovery_server_id = 0;
};

class Process {
 public:
  Process(std::string kind, const CommandLine& cli);
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  const std::string& kind() const { return kind_; }
  const std::string& name() const { return cli_.name; }
  const Config& config() const { return config_; }
  spdlog::logger& log() const { return *log_; }
  StatusBoard& status() { return status_; }
  int domain() const { return domain_; }
  eprosima::fastdds::dds::DomainParticipant& participant() { return *participant_; }

  // Endpoints from the topic's profile family: "<family>.writer" and
  // "<family>.<reader_suffix>" ("reader" or "record.reader").
  eprosima::fastdds::dds::DataWriter* create_writer(const TopicInfo& topic, eprosima::fastdds::dds::TypeSupport type);
  eprosima::fastdds::dds::DataReader* create_reader(const TopicInfo& topic, eprosima::fastdds::dds::TypeSupport type,
                                                    const std::string& reader_suffix = "reader");
  template <class PubSub>
  Writer<PubSub> make_writer(const TopicInfo& topic) {
    return Writer<PubSub>(create_writer(topic, type_support<PubSub>()));
  }
  template <class PubSub>
  eprosima::fastdds::dds::DataReader* reader_for(const TopicInfo& topic, const std::string& suffix = "reader") {
    return create_reader(topic, type_support<PubSub>(), suffix);
  }

  bool stop_requested() const { return stop_.load(std::memory_order_relaxed); }
  // Returns once SIGINT/SIGTERM (or request_stop) asked the process to stop:
  // the body of a process whose work runs in its readers' callbacks.
  void wait_for_stop() const;
  void request_stop() { stop_.store(true); }
  // Stops the process at start (ConfigError, one line naming the file) when
  // its configuration holds a key that it has not read: a misspelt key, or
  // one meant for another process. Called once the body has read its
  // configuration, before it starts its loops.
  void reject_unused_config() const;
  // Publishes the status now (also done at 2 Hz by the status thread).
  void publish_status();
  // For a process that must see every state of the robot backend but is not
  // on the control loop (the estimator under a posture script, the
  // recorder): the stamp and session of the newest state it has taken. Sent
  // on hyq/system/lockstep_progress every kProgressPeriodNs of robot time, so
  // that a lockstep backend waits for it instead of overrunning the history
  // of its readers, and within 50 ms of wall time when no later state comes
  // (the backend's last). Thread-safe; cheap when nothing is due.
  void report_progress(std::uint64_t stamp_ns, std::uint64_t session_id);
  static constexpr std::uint64_t kProgressPeriodNs = 50'000'000;
  // Resolves a path relative to the configuration directory.
  static std::string config_path(const std::string& relative);

 private:
  eprosima::fastdds::dds::Topic* topic_for(const TopicInfo& topic, eprosima::fastdds::dds::TypeSupport& type);
  void status_loop();
  void flush_progress();
  void write_progress_locked();
  void apply_discovery(eprosima::fastdds::dds::DomainParticipantQos& pqos);
  // Logs a warning when an endpoint meets a remote one of incompatible QoS
  // (e.g. processes started with different QoS files): DDS then silently
  // does not connect them.
  void check_qos_matches();

  std::string kind_;
  CommandLine cli_;
  Config config_;
  std::shared_ptr<spdlog::logger> log_;
  int domain_ = 0;
  std::string qos_file_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  struct Endpoint {
    std::string topic;
    eprosima::fastdds::dds::DataWriter* writer = nullptr;
    eprosima::fastdds::dds::DataReader* reader = nullptr;
    std::int32_t incompatible_seen = 0;
  };
  std::mutex endpoints_mutex_;
  std::vector<Endpoint> endpoints_;
  StatusBoard status_;
  eprosima::fastdds::dds::DataWriter* status_writer_ = nullptr;
  std::unique_ptr<hyq::msg::Status> status_msg_;
  std::mutex status_msg_mutex_;
  std::mutex progress_mutex_;
  eprosima::fastdds::dds::DataWriter* progress_writer_ = nullptr;
  std::unique_ptr<hyq::msg::LockstepProgress> progress_msg_;
  struct Progress {
    std::uint64_t stamp_ns, session_id;
  };
  std::optional<Progress> progress_pending_;  // the newest reported, written or not
  std::string host_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> status_thread_stop_{false};
  std::thread status_thread_;
};

// Parses the command line (the common options plus the process's own, added
// by add_options), builds the Process and runs body. Returns the exit code:
// body's, 0 for --help, 1 for a command-line error, 2 for a StartupError or
// ConfigError (printed as one line: "<kind>: error: <file>: <problem>").
// adjust, if given, may change the parsed common options before the Process
// is built (e.g. a runner choosing its own domain).
int run_process(const std::string& kind, int argc, char** argv, const std::function<void(CLI::App&)>& add_options,
                const std::function<int(Process&)>& body, const std::function<void(CommandLine&)>& adjust = {});

// True for a dotted-quad IPv4 address (the discovery settings' addresses).
bool is_ipv4_address(const std::string& address);

// Nanoseconds of the monotonic wall clock (for pacing and exec-time
// statistics only; control never steps on it).
std::uint64_t wall_ns();

}  // namespace hyq::runtime
