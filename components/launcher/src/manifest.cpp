// Deployment manifests (see manifest.hpp).
#include "hyq/launcher/manifest.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>

namespace hyq::launcher {
namespace {

std::string inlineYaml(const YAML::Node& n) {
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

ManifestProcess readProcess(const hyq::runtime::Config& c) {
  ManifestProcess p;
  p.executable = c.get<std::string>("executable");
  if (p.executable.empty()) c.fail("executable", "must not be empty");
  p.name = c.get<std::string>("name", std::filesystem::path(p.executable).filename().string());
  p.config = c.get<std::string>("config", "");
  p.args = c.get<std::vector<std::string>>("args", {});
  const YAML::Node set = c.get<YAML::Node>("set", YAML::Node(YAML::NodeType::Map));
  if (!set.IsMap()) c.fail("set", "must be a mapping of KEY: VALUE");
  for (const auto& kv : set) p.args.insert(p.args.end(), {"--set", kv.first.as<std::string>() + "=" + inlineYaml(kv.second)});
  p.nice = c.get<int>("nice", 0);
  if (p.nice < -20 || p.nice > 19) c.fail("nice", "must be within -20..19");
  p.rt_priority = c.get<int>("rt_priority", 0);
  if (p.rt_priority < 0 || p.rt_priority > 99) c.fail("rt_priority", "must be within 0..99");
  for (const double cpu : c.get<std::vector<double>>("cpus", {})) p.cpus.push_back(static_cast<int>(cpu));
  return p;
}

}  // namespace

Manifest readManifest(const hyq::runtime::Config& cfg) {
  Manifest m;
  m.domain = cfg.get<int>("domain", 0);
  if (m.domain < 0 || m.domain > 232) cfg.fail("domain", "must be a DDS domain id, 0..232");
  const hyq::runtime::Config hosts = cfg.child("hosts");
  if (hosts.root().size() == 0) cfg.fail("hosts", "must name at least one host");
  for (const auto& kv : hosts.root()) {
    const std::string host_name = kv.first.as<std::string>();
    const hyq::runtime::Config h = hosts.child(host_name);
    ManifestHost host;
    host.profile = h.get<std::string>("profile", host.profile);
    const YAML::Node list = h.node("processes");
    if (!list || !list.IsSequence() || list.size() == 0) h.fail("processes", "must be a non-empty list");
    std::set<std::string> names;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string where = "processes[" + std::to_string(i) + "]";
      ManifestProcess p = readProcess(h.child(where));
      if (!names.insert(p.name).second) h.fail(where + ".name", "'" + p.name + "' is used twice on this host");
      host.processes.push_back(std::move(p));
    }
    m.hosts.emplace(host_name, std::move(host));
  }
  const auto unused = cfg.unused_keys();
  if (!unused.empty()) throw hyq::runtime::ConfigError(cfg.origin() + ": unknown key '" + unused.front() + "'");
  return m;
}

ChildSpec childSpec(const ManifestProcess& p, const ManifestHost& host, int domain, const std::string& bin_dir,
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
  spec.args.insert(spec.args.end(), p.args.begin(), p.args.end());
  if (!log_dir.empty()) spec.log_path = (std::filesystem::path(log_dir) / (p.name + ".log")).string();
  spec.nice = p.nice;
  spec.rt_priority = p.rt_priority;
  spec.cpus = p.cpus;
  return spec;
}

}  // namespace hyq::launcher
