// Deployment manifests (see manifest.hpp).
#include "hyq/launcher/manifest.hpp"
#include "hyq/runtime/process.hpp"

#include <yaml-cpp/yaml.h>

#include <sched.h>

#include <cctype>
#include <filesystem>
#include <set>

namespace hyq::launcher {
namespace {

// a name that is also a file name (the process's log) and a status key
bool plain_name(const std::string& n) {
  if (n.empty()) return false;
  for (const char ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_' && ch != '-') return false;
  return true;
}

ManifestProcess read_process(const hyq::runtime::Config& c) {
  ManifestProcess p;
  p.executable = c.get<std::string>("executable");
  if (p.executable.empty()) c.fail("executable", "must not be empty");
  p.name = c.get<std::string>("name", std::filesystem::path(p.executable).filename().string());
  if (!plain_name(p.name)) c.fail("name", "must be letters, digits, '_' and '-' ('" + p.name + "')");
  p.config = c.get<std::string>("config", "");
  const YAML::Node args = c.get<YAML::Node>("args", YAML::Node(YAML::NodeType::Sequence));
  if (!args.IsSequence()) c.fail("args", "must be a list of strings");
  for (const auto& a : args) {
    if (!a.IsScalar() || a.Tag() == "~" || a.Scalar() == "~" || a.Scalar().empty())
      c.fail("args", "must be a list of non-empty strings");
    for (const char* own : {"--name", "--domain", "--profile", "--config"})
      if (a.Scalar() == own)
        c.fail("args", std::string("must not give ") + own + ": hyq_launch passes it (name, domain, profile, config)");
    if (a.Scalar() == "--discovery-server" || a.Scalar() == "--peers")
      c.fail("args", "must not give " + a.Scalar() + ": hyq_launch passes the manifest's discovery");
    p.args.push_back(a.Scalar());
  }
  const YAML::Node set = c.get<YAML::Node>("set", YAML::Node(YAML::NodeType::Map));
  if (!set.IsMap()) c.fail("set", "must be a mapping of KEY: VALUE");
  for (const auto& kv : set) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "";
    if (key.empty() || key.find_first_of("=[]") != std::string::npos)
      c.fail("set", "keys must be dotted names without '=', '[' or ']' ('" + key + "')");
    if (!kv.second || kv.second.IsNull()) c.fail("set." + key, "must have a value");
    // a mapping replaces the process's whole subtree at that key (--set)
    p.args.insert(p.args.end(), {"--set", key + "=" + hyq::runtime::to_flow_yaml(kv.second)});
  }
  p.nice = c.get<int>("nice", 0);
  if (p.nice < -20 || p.nice > 19) c.fail("nice", "must be within -20..19");
  p.rt_priority = c.get<int>("rt_priority", 0);
  if (p.rt_priority < 0 || p.rt_priority > 99) c.fail("rt_priority", "must be within 0..99");
  std::set<int> cpus;
  for (const int cpu : c.get<std::vector<int>>("cpus", {})) {
    if (cpu < 0 || cpu >= CPU_SETSIZE) c.fail("cpus", "must be CPU numbers, 0.." + std::to_string(CPU_SETSIZE - 1));
    if (!cpus.insert(cpu).second) c.fail("cpus", "names CPU " + std::to_string(cpu) + " twice");
    p.cpus.push_back(cpu);
  }
  return p;
}

}  // namespace

Manifest read_manifest(const hyq::runtime::Config& cfg) {
  Manifest m;
  m.domain = cfg.get<int>("domain", 0);
  if (m.domain < 0 || m.domain > 232) cfg.fail("domain", "must be a DDS domain id, 0..232");
  const hyq::runtime::Config hosts = cfg.child("hosts");
  if (hosts.root().size() == 0) cfg.fail("hosts", "must name at least one host");
  std::set<std::string> all_names;  // instance names are status keys on the one domain
  for (const auto& kv : hosts.root()) {
    const std::string host_name = kv.first.IsScalar() ? kv.first.Scalar() : "";
    if (!plain_name(host_name))
      cfg.fail("hosts", "host names must be letters, digits, '_' and '-' ('" + host_name + "')");
    const hyq::runtime::Config h = hosts.child(host_name);
    ManifestHost host;
    host.profile = h.get<std::string>("profile", host.profile);
    const YAML::Node list = h.node("processes");
    if (!list || !list.IsSequence() || list.size() == 0) h.fail("processes", "must be a non-empty list");
    std::set<std::string> names;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string where = "processes[" + std::to_string(i) + "]";
      ManifestProcess p = read_process(h.child(where));
      if (!names.insert(p.name).second) h.fail(where + ".name", "'" + p.name + "' is used twice on this host");
      if (!all_names.insert(p.name).second)
        h.fail(where + ".name", "'" + p.name + "' is used on another host too (names are status keys on the domain)");
      host.processes.push_back(std::move(p));
    }
    m.hosts.emplace(host_name, std::move(host));
  }
  if (cfg.has("discovery.peers") && cfg.has("discovery.server"))
    cfg.fail("discovery", "gives both peers and server: one way of discovery, please");
  if (cfg.has("discovery.peers")) {
    std::string peers;
    for (const auto& address : cfg.get<std::vector<std::string>>("discovery.peers")) {
      if (!hyq::runtime::is_ipv4_address(address))
        cfg.fail("discovery.peers", "must be IPv4 addresses ('" + address + "')");
      peers += (peers.empty() ? "" : ",") + address;
    }
    if (peers.empty()) cfg.fail("discovery.peers", "must name the hosts' addresses (without it: multicast)");
    for (auto& [name, host] : m.hosts) host.peers = peers;
  }
  if (cfg.has("discovery.server")) {
    const hyq::runtime::Config server = cfg.child("discovery").child("server");
    const std::string host_name = server.get<std::string>("host");
    if (!m.hosts.count(host_name)) server.fail("host", "'" + host_name + "' is not one of the hosts");
    const std::string address = server.get<std::string>("address");
    if (!hyq::runtime::is_ipv4_address(address))
      server.fail("address", "must be an IPv4 address, as the other hosts reach the server ('" + address + "')");
    const int port = server.get<int>("port", 11811);
    if (port < 1 || port > 65535) server.fail("port", "must be a UDP port, 1..65535");
    const std::string locator = address + ":" + std::to_string(port);
    ManifestProcess p;
    p.name = p.executable = "hyq_discovery_server";
    p.args = {"--listen", locator};
    p.is_discovery_server = true;
    if (!all_names.insert(p.name).second)
      server.fail("host", "a process is already named '" + p.name + "', the name of the discovery server");
    auto& procs = m.hosts.at(host_name).processes;
    procs.insert(procs.begin(), std::move(p));  // up before its clients
    for (auto& [name, host] : m.hosts) host.discovery_server = locator;
  }
  const auto unused = cfg.unused_keys();
  if (!unused.empty()) throw hyq::runtime::ConfigError(cfg.origin() + ": unknown key '" + unused.front() + "'");
  return m;
}

ChildSpec child_spec(const ManifestProcess& p, const ManifestHost& host, int domain, const std::string& bin_dir,
                     const std::string& config_dir, const std::string& log_dir) {
  ChildSpec spec;
  spec.name = p.name;
  const std::filesystem::path exe(p.executable);
  spec.executable = exe.is_absolute() ? exe.string() : (std::filesystem::path(bin_dir) / exe).string();
  spec.args = {"--name", p.name, "--domain", std::to_string(domain), "--profile", host.profile};
  if (!p.config.empty()) {
    const std::filesystem::path c(p.config);
    spec.args.insert(spec.args.end(),
                     {"--config", c.is_absolute() ? c.string() : (std::filesystem::path(config_dir) / c).string()});
  }
  if (!host.peers.empty()) spec.args.insert(spec.args.end(), {"--peers", host.peers});
  if (!host.discovery_server.empty() && !p.is_discovery_server)
    spec.args.insert(spec.args.end(), {"--discovery-server", host.discovery_server});
  spec.args.insert(spec.args.end(), p.args.begin(), p.args.end());
  if (!log_dir.empty()) spec.log_path = (std::filesystem::path(log_dir) / (p.name + ".log")).string();
  spec.nice = p.nice;
  spec.rt_priority = p.rt_priority;
  spec.cpus = p.cpus;
  return spec;
}

}  // namespace hyq::launcher
