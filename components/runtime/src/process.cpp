#include "hyq/runtime/process.hpp"

#include "hyq/runtime/lockstep_followers.hpp"

#include <arpa/inet.h>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastrtps/utils/IPLocator.h>
#include <hyq/msgs/LockstepProgressPubSubTypes.h>
#include <hyq/msgs/StatusPubSubTypes.h>
#include <pthread.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <sstream>

#ifndef HYQ_CONFIG_DIR
#error "HYQ_CONFIG_DIR must be defined by the build"
#endif

namespace hyq::runtime {

namespace dds = eprosima::fastdds::dds;

std::uint64_t wall_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(ts.tv_nsec);
}

namespace {

// Fast DDS's own log goes through spdlog so a process has one log format.
class SpdlogConsumer : public dds::LogConsumer {
 public:
  explicit SpdlogConsumer(std::shared_ptr<spdlog::logger> log) : log_(std::move(log)) {}
  void Consume(const dds::Log::Entry& entry) override {
    const auto level = entry.kind == dds::Log::Kind::Error     ? spdlog::level::err
                       : entry.kind == dds::Log::Kind::Warning ? spdlog::level::warn
                                                               : spdlog::level::debug;
    log_->log(level, "fastdds [{}] {}", entry.context.category ? entry.context.category : "", entry.message);
  }

 private:
  std::shared_ptr<spdlog::logger> log_;
};

std::atomic<Process*> g_signal_target{nullptr};

// SIGINT/SIGTERM are blocked in every thread (the mask is set before DDS
// creates its threads) and taken by this one thread with sigwait.
void start_signal_thread() {
  static std::once_flag once;
  std::call_once(once, [] {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    std::thread([set] {
      for (;;) {
        int sig = 0;
        if (sigwait(&set, &sig) != 0) continue;
        if (Process* p = g_signal_target.load()) p->request_stop();
      }
    }).detach();
  });
}

std::string hostname() {
  char buf[256] = {};
  if (gethostname(buf, sizeof(buf) - 1) != 0) return "unknown";
  return buf;
}

}  // namespace

std::string Process::config_path(const std::string& relative) {
  if (const char* dir = std::getenv("HYQ_CONFIG_DIR")) return (std::filesystem::path(dir) / relative).string();
  return (std::filesystem::path(HYQ_CONFIG_DIR) / relative).string();
}

Process::Process(std::string kind, const CommandLine& cli) : kind_(std::move(kind)), cli_(cli) {
  start_signal_thread();
  if (cli_.name.empty()) cli_.name = kind_;

  log_ = spdlog::stderr_color_mt(cli_.name);
  log_->set_pattern("%H:%M:%S.%e %n %^%l%$: %v");
  log_->set_level(spdlog::level::from_str(cli_.log_level));

  // Configuration: the process's YAML, then --set overrides.
  const std::string config_file =
      cli_.config_path.empty() ? config_path(kind_.substr(kind_.find('_') + 1) + ".yaml") : cli_.config_path;
  if (!cli_.config_path.empty() || std::filesystem::exists(config_file)) {
    config_ = Config::load(config_file);
  } else {
    config_ = Config::from_string("{}", config_file);
  }
  for (const auto& o : cli_.overrides) config_.apply_override(o);

  // every dds.* key is read here, also when the command line's value wins,
  // so that each is checked (reject_unused_config)
  const int configured_domain = config_.get<int>("dds.domain", 0);
  const std::string configured_qos_file = config_.get<std::string>("dds.qos_file", config_path("dds/hyq_qos.xml"));
  if (config_.has("dds.ownership_strength")) {
    const auto configured_strength = config_.get<std::uint32_t>("dds.ownership_strength");
    if (!cli_.strength) cli_.strength = configured_strength;
  }
  const std::string configured_servers = config_.get<std::string>("dds.discovery_server", "");
  if (cli_.discovery_servers.empty()) cli_.discovery_servers = configured_servers;
  const std::string configured_peers = config_.get<std::string>("dds.peers", "");
  if (cli_.peers.empty()) cli_.peers = configured_peers;
  domain_ = cli_.domain;
  if (domain_ < 0) {
    const char* env = std::getenv("HYQ_DOMAIN");
    domain_ = env ? std::atoi(env) : configured_domain;
  }
  if (domain_ < 0 || domain_ > 232) throw StartupError("--domain " + std::to_string(domain_) + ": must be 0..232");

  // QoS: the XML profiles. Fast DDS reports XML problems on its own log in
  // several lines; keep it quiet here and give one line instead.
  qos_file_ = cli_.qos_file.empty() ? configured_qos_file : cli_.qos_file;
  dds::Log::ClearConsumers();
  dds::Log::SetVerbosity(dds::Log::Kind::Error);
  if (!std::filesystem::exists(qos_file_)) throw StartupError(qos_file_ + ": cannot open the file");
  auto* factory = dds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(qos_file_) != ReturnCode_t::RETCODE_OK)
    throw StartupError(qos_file_ + ": not a valid Fast DDS XML profile file");
  dds::Log::RegisterConsumer(std::make_unique<SpdlogConsumer>(log_));
  dds::Log::SetVerbosity(dds::Log::Kind::Error);

  dds::DomainParticipantQos pqos;
  if (factory->get_participant_qos_from_profile(cli_.profile, pqos) != ReturnCode_t::RETCODE_OK)
    throw StartupError(qos_file_ + ": no participant profile '" + cli_.profile + "'");
  pqos.name(cli_.name);
  apply_discovery(pqos);
  participant_ = factory->create_participant(static_cast<dds::DomainId_t>(domain_), pqos);
  if (!participant_) throw StartupError(qos_file_ + ": participant profile '" + cli_.profile + "' cannot be created");
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);

  host_ = hostname();
  status_msg_ = std::make_unique<hyq::msg::Status>();
  status_writer_ = create_writer(topic::status, type_support<hyq::msg::StatusPubSubType>());
  progress_msg_ = std::make_unique<hyq::msg::LockstepProgress>();
  progress_msg_->name(cli_.name);
  progress_writer_ = create_writer(topic::lockstep_progress, type_support<hyq::msg::LockstepProgressPubSubType>());
  g_signal_target.store(this);
  log_->debug("up: domain {}, participant profile '{}', qos {}", domain_, cli_.profile, qos_file_);
  status_thread_ = std::thread([this] { status_loop(); });
}

Process::~Process() {
  status_.set_state(ProcessState::stopping);
  status_thread_stop_.store(true);
  if (status_thread_.joinable()) status_thread_.join();
  // The last status holds the final counters: a scenario's metrics are read
  // from it, so it must reach the readers before the participant goes.
  publish_status();
  if (status_writer_) status_writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, 200'000'000));
  {
    // a follower that leaves says so, and a lockstep backend stops waiting for it
    std::lock_guard<std::mutex> lock(progress_mutex_);
    if (progress_writer_ && progress_msg_->header().seq() != 0) {
      progress_msg_->header().stamp_ns(LockstepFollowers::kLeft);
      progress_msg_->header().seq(progress_msg_->header().seq() + 1);
      progress_writer_->write(progress_msg_.get());
      progress_writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, 200'000'000));
    }
  }
  g_signal_target.store(nullptr);
  if (participant_) {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  dds::Log::Flush();
  dds::Log::ClearConsumers();
  log_->flush();
  spdlog::drop(cli_.name);
}

dds::Topic* Process::topic_for(const TopicInfo& topic, dds::TypeSupport& type) {
  const std::string name(topic.name);
  auto it = topics_.find(name);
  if (it != topics_.end()) return it->second;
  if (type.get_type_name() != std::string(topic.type_name))
    throw StartupError("topic " + name + ": type " + type.get_type_name() + " is not " + std::string(topic.type_name));
  type.register_type(participant_);
  dds::Topic* t = participant_->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  if (!t) throw StartupError("topic " + name + ": cannot be created");
  topics_.emplace(name, t);
  return t;
}

dds::DataWriter* Process::create_writer(const TopicInfo& topic, dds::TypeSupport type) {
  const std::string profile = std::string(topic.family) + ".writer";
  dds::DataWriterQos qos;
  if (publisher_->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw StartupError(qos_file_ + ": no data_writer profile '" + profile + "' (topic " + std::string(topic.name) +
                       ")");
  if (qos.ownership().kind == dds::EXCLUSIVE_OWNERSHIP_QOS) {
    // --strength, else dds.ownership_strength (read in the constructor)
    if (cli_.strength) qos.ownership_strength().value = *cli_.strength;
    status_.set_ownership_strength(qos.ownership_strength().value);
  }
  dds::DataWriter* w = publisher_->create_datawriter(topic_for(topic, type), qos);
  if (!w)
    throw StartupError(qos_file_ + ": profile '" + profile + "' cannot make a writer for " + std::string(topic.name));
  std::lock_guard<std::mutex> lock(endpoints_mutex_);
  endpoints_.push_back({std::string(topic.name), w, nullptr});
  return w;
}

dds::DataReader* Process::create_reader(const TopicInfo& topic, dds::TypeSupport type,
                                        const std::string& reader_suffix) {
  const std::string profile = std::string(topic.family) + "." + reader_suffix;
  dds::DataReaderQos qos;
  if (subscriber_->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw StartupError(qos_file_ + ": no data_reader profile '" + profile + "' (topic " + std::string(topic.name) +
                       ")");
  dds::DataReader* r = subscriber_->create_datareader(topic_for(topic, type), qos);
  if (!r)
    throw StartupError(qos_file_ + ": profile '" + profile + "' cannot make a reader for " + std::string(topic.name));
  std::lock_guard<std::mutex> lock(endpoints_mutex_);
  endpoints_.push_back({std::string(topic.name), nullptr, r});
  return r;
}

void Process::publish_status() {
  if (!status_writer_) return;
  std::lock_guard<std::mutex> lock(status_msg_mutex_);  // the status thread's and the body's
  hyq::msg::Status& m = *status_msg_;
  status_.fill(m);
  m.name(cli_.name);
  m.host(host_);
  m.pid(static_cast<std::uint32_t>(getpid()));
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  m.wall_time_ns(static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(ts.tv_nsec));
  m.header().seq(m.header().seq() + 1);
  status_writer_->write(&m);
}

void Process::report_progress(std::uint64_t stamp_ns, std::uint64_t session_id) {
  std::lock_guard<std::mutex> lock(progress_mutex_);
  progress_pending_ = {stamp_ns, session_id};
  const auto& h = progress_msg_->header();
  if (h.seq() != 0 && session_id == h.session_id() && stamp_ns >= h.stamp_ns() &&
      stamp_ns < h.stamp_ns() + kProgressPeriodNs)
    return;
  write_progress_locked();
}

// What the rate limit held back goes out within a status tick (50 ms of
// wall time): a backend that has stopped stepping waits for its followers to
// have read its last state.
void Process::flush_progress() {
  std::lock_guard<std::mutex> lock(progress_mutex_);
  if (!progress_pending_) return;
  const auto& h = progress_msg_->header();
  if (h.seq() != 0 && progress_pending_->session_id == h.session_id() && progress_pending_->stamp_ns == h.stamp_ns())
    return;
  write_progress_locked();
}

void Process::write_progress_locked() {
  hyq::msg::LockstepProgress& m = *progress_msg_;
  m.header().stamp_ns(progress_pending_->stamp_ns);
  m.header().session_id(progress_pending_->session_id);
  m.header().seq(m.header().seq() + 1);
  progress_writer_->write(&m);
}

namespace {
const char* qos_policy_name(dds::QosPolicyId_t id) {
  switch (id) {
    case dds::DURABILITY_QOS_POLICY_ID:
      return "DURABILITY";
    case dds::DEADLINE_QOS_POLICY_ID:
      return "DEADLINE";
    case dds::OWNERSHIP_QOS_POLICY_ID:
      return "OWNERSHIP";
    case dds::LIVELINESS_QOS_POLICY_ID:
      return "LIVELINESS";
    case dds::RELIABILITY_QOS_POLICY_ID:
      return "RELIABILITY";
    case dds::DESTINATIONORDER_QOS_POLICY_ID:
      return "DESTINATION_ORDER";
    case dds::DATAREPRESENTATION_QOS_POLICY_ID:
      return "DATA_REPRESENTATION";
    default:
      return "other";
  }
}
}  // namespace

void Process::check_qos_matches() {
  std::lock_guard<std::mutex> lock(endpoints_mutex_);
  for (Endpoint& e : endpoints_) {
    std::int32_t count = 0;
    dds::QosPolicyId_t policy = dds::INVALID_QOS_POLICY_ID;
    if (e.writer) {
      dds::OfferedIncompatibleQosStatus s;
      if (e.writer->get_offered_incompatible_qos_status(s) != ReturnCode_t::RETCODE_OK) continue;
      count = s.total_count;
      policy = s.last_policy_id;
    } else {
      dds::RequestedIncompatibleQosStatus s;
      if (e.reader->get_requested_incompatible_qos_status(s) != ReturnCode_t::RETCODE_OK) continue;
      count = s.total_count;
      policy = s.last_policy_id;
    }
    if (count <= e.incompatible_seen) continue;
    e.incompatible_seen = count;
    log_->warn(
        "{} {}: a remote {} has incompatible QoS (policy {}, {} so far) and is not connected; "
        "do all processes use the same QoS file ({})?",
        e.topic, e.writer ? "writer" : "reader", e.writer ? "reader" : "writer", qos_policy_name(policy), count,
        qos_file_);
  }
}

void Process::wait_for_stop() const {
  while (!stop_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
}

void Process::status_loop() {
  // 2 Hz, on the wall clock: status is for people and monitors, not control.
  while (!status_thread_stop_.load()) {
    publish_status();
    check_qos_matches();
    for (int i = 0; i < 10 && !status_thread_stop_.load(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      flush_progress();
    }
  }
}

void Process::reject_unused_config() const {
  const std::vector<std::string> unused = config_.unused_keys();
  if (unused.empty()) return;
  std::string list;
  bool from_file = false;
  for (const auto& key : unused) {
    const bool overridden = config_.overridden(key);
    from_file |= !overridden;
    list += (list.empty() ? "'" : ", '") + key + (overridden ? "' (given with --set)" : "'");
  }
  // a key only given with --set is not the file's
  const std::string where = from_file ? config_.origin() : "--set";
  throw ConfigError(where + ": unknown key" + (unused.size() > 1 ? "s " : " ") + list + ", not read by " + kind_);
}

// Discovery: by multicast (the profile's SIMPLE); on networks without
// multicast (Wi-Fi, routed links, some switches) by unicast to the peers'
// addresses, or through Fast DDS discovery servers. The servers' list has the
// format of Fast DDS's ROS_DISCOVERY_SERVER, whose default server GUID
// prefixes (by position) hyq_discovery_server uses too.
bool is_ipv4_address(const std::string& address) {
  in_addr parsed{};
  return inet_pton(AF_INET, address.c_str(), &parsed) == 1;
}

namespace {

// "ADDRESS:PORT;ADDRESS:PORT...": every entry an IPv4 address and a UDP port
bool server_list(const std::string& list) {
  std::stringstream in(list);
  int entries = 0;
  for (std::string entry; std::getline(in, entry, ';'); ++entries) {
    const auto colon = entry.rfind(':');
    if (colon == std::string::npos || !is_ipv4_address(entry.substr(0, colon))) return false;
    const std::string port = entry.substr(colon + 1);
    if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos) return false;
    if (const int n = std::stoi(port); n < 1 || n > 65535) return false;
  }
  return entries > 0;
}

}  // namespace

void Process::apply_discovery(dds::DomainParticipantQos& pqos) {
  namespace rtps = eprosima::fastdds::rtps;
  auto& discovery = pqos.wire_protocol().builtin.discovery_config;
  if (!cli_.peers.empty() && !cli_.discovery_servers.empty())
    throw StartupError("--peers and --discovery-server (or dds.peers and dds.discovery_server): give one of them");
  // Fast DDS lets that variable turn a SIMPLE participant into a client and
  // add servers to a server's list, whatever else it was given
  const std::string& env_servers = rtps::ros_discovery_server_env();
  if (!env_servers.empty() && (!cli_.peers.empty() || !cli_.discovery_listen.empty()))
    throw StartupError("ROS_DISCOVERY_SERVER=" + env_servers +
                       " is set: Fast DDS would mix those servers into this participant's discovery; unset it");
  if (!cli_.discovery_listen.empty()) {
    rtps::RemoteServerList_t listen;
    if (!server_list(cli_.discovery_listen) || !rtps::load_environment_server_info(cli_.discovery_listen, listen) ||
        listen.size() != 1)
      throw StartupError("--listen " + cli_.discovery_listen + ": not an IPv4 ADDRESS:PORT");
    if (!rtps::get_server_client_default_guidPrefix(cli_.discovery_server_id, pqos.wire_protocol().prefix))
      throw StartupError("--id " + std::to_string(cli_.discovery_server_id) + ": must be 0..255");
    discovery.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::SERVER;
    pqos.wire_protocol().builtin.metatrafficUnicastLocatorList = listen.front().metatrafficUnicastLocatorList;
    log_->info("discovery server {} at {}", cli_.discovery_server_id, cli_.discovery_listen);
  } else if (!cli_.discovery_servers.empty()) {
    rtps::RemoteServerList_t servers;
    if (!server_list(cli_.discovery_servers) || !rtps::load_environment_server_info(cli_.discovery_servers, servers))
      throw StartupError("--discovery-server " + cli_.discovery_servers +
                         ": not a list of IPv4 ADDRESS:PORT separated by ';'");
    discovery.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
    discovery.m_DiscoveryServers = servers;
    log_->debug("discovery through the server(s) {}", cli_.discovery_servers);
  } else if (!cli_.peers.empty()) {
    // The well-known metatraffic unicast ports (RTPS 9.6.1.1, the profile's
    // port parameters) of the first participants of each host; and of this
    // host's own over loopback, so that its processes find each other also
    // when its address is not in the list. (A host whose address changes
    // must restart its processes: they announce the address they started
    // with.)
    constexpr std::uint32_t kParticipantsPerHost = 32;
    const auto& port = pqos.wire_protocol().port;
    auto& peers = pqos.wire_protocol().builtin.initialPeersList;
    std::stringstream list(cli_.peers + ",127.0.0.1");
    for (std::string address; std::getline(list, address, ',');) {
      eprosima::fastrtps::rtps::Locator_t locator;
      if (!is_ipv4_address(address) || !eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, address))
        throw StartupError("--peers " + cli_.peers + ": '" + address + "' is not an IPv4 address");
      for (std::uint32_t id = 0; id < kParticipantsPerHost; ++id) {
        locator.port = port.portBase + port.domainIDGain * static_cast<std::uint32_t>(domain_) + port.offsetd1 +
                       port.participantIDGain * id;
        peers.push_back(locator);
      }
    }
    log_->debug("discovery by unicast to {} and this host", cli_.peers);
  } else if (!env_servers.empty()) {
    log_->warn("ROS_DISCOVERY_SERVER={} is set: Fast DDS discovers through those servers, not by multicast",
               env_servers);
  }
}

int run_process(const std::string& kind, int argc, char** argv, const std::function<void(CLI::App&)>& add_options,
                const std::function<int(Process&)>& body, const std::function<void(CommandLine&)>& adjust) {
  CLI::App app{kind + " — a process of the HyQ line-walking system"};
  CommandLine cli;
  app.add_option("--config", cli.config_path, "YAML configuration file (default: config/<name>.yaml)");
  app.add_option("--set", cli.overrides, "Override a configuration key: KEY=VALUE (repeatable)");
  app.add_option("--domain", cli.domain, "DDS domain id (default: $HYQ_DOMAIN, dds.domain, or 0)");
  app.add_option("--profile", cli.profile, "Fast DDS participant profile name")->capture_default_str();
  app.add_option("--qos-file", cli.qos_file, "Fast DDS XML profile file (default: config/dds/hyq_qos.xml)");
  app.add_option("--log-level", cli.log_level, "trace, debug, info, warn, error, critical, off")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.add_option("--name", cli.name, "Instance name in status and logs (default: the process kind)");
  app.add_option("--strength", cli.strength, "Ownership strength of this instance's writers");
  app.add_option("--peers", cli.peers,
                 "Discover by unicast to these hosts, ADDR,ADDR... (default: dds.peers; none: multicast)");
  app.add_option("--discovery-server", cli.discovery_servers,
                 "Discover through Fast DDS discovery servers, ADDR:PORT[;ADDR:PORT...] (default: "
                 "dds.discovery_server; none: multicast)");
  if (add_options) add_options(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (adjust) adjust(cli);
    Process process(kind, cli);
    return body(process);
  } catch (const ConfigError& e) {
    std::cerr << kind << ": error: " << e.what() << std::endl;
  } catch (const StartupError& e) {
    std::cerr << kind << ": error: " << e.what() << std::endl;
  } catch (const std::exception& e) {
    std::cerr << kind << ": error: " << e.what() << std::endl;
  }
  return 2;
}

}  // namespace hyq::runtime
