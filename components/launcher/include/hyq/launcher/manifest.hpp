#pragma once
// A deployment manifest (deploy/manifests/*.yaml): the hosts of a deployment,
// the processes each one runs and the DDS participant profile they use
// (docs/architecture.md, "Deployment"). Each host starts its share with
// `hyq_launch MANIFEST --host NAME` (by hand, or from a service unit), and
// DDS discovery joins the hosts.
//
//   domain: 0                       # unless --domain or $HYQ_DOMAIN
//   hosts:
//     onboard:
//       profile: hyq.udp            # participant profile (config/dds/hyq_qos.xml)
//       processes:
//         - executable: hyq_sim     # in build/bin (or an absolute path)
//           name: sim               # instance name (default: the executable)
//           config: sim.yaml        # relative to config/ (default: the process's own)
//           args: [--realtime]      # passed as they are
//           set: {watchdog.timeout_s: 0.02}   # --set KEY=VALUE each
//           nice: -10               # and rt_priority, cpus: as in scenario files
//   discovery:                      # optional; without it DDS discovers by multicast
//     peers: [10.0.0.1, 10.0.0.2]   # or:
//     server: {host: onboard, address: 10.0.0.1, port: 11811}
//
// For networks without multicast. With `peers`, every process of every host
// is started with --peers (simple discovery by unicast to those addresses).
// With `server`, that host runs hyq_discovery_server first, listening at
// address:port, and every process of every host is started with
// --discovery-server address:port. The addresses are the hosts' as the other
// hosts reach them.
#include <map>
#include <string>
#include <vector>

#include "hyq/launcher/process_group.hpp"
#include "hyq/runtime/config.hpp"

namespace hyq::launcher {

struct ManifestProcess {
  std::string name, executable, config;
  std::vector<std::string> args;  ///< the manifest's args, then --set KEY=VALUE for each `set`
  int nice = 0, rt_priority = 0;
  std::vector<int> cpus;
  bool is_discovery_server = false;  ///< the manifest's discovery server (not its client)
};

struct ManifestHost {
  std::string profile = "hyq";
  std::string discovery_server;  ///< ADDRESS:PORT of the discovery server; empty: multicast
  std::string peers;             ///< ADDRESS,ADDRESS...: unicast discovery to these hosts; empty: multicast
  std::vector<ManifestProcess> processes;
};

struct Manifest {
  int domain = 0;
  std::map<std::string, ManifestHost> hosts;
};

/// Reads and checks a manifest: every host has at least one process, names are
/// unique within a host, and no key is left unread. Throws
/// hyq::runtime::ConfigError naming the file and the key.
Manifest read_manifest(const hyq::runtime::Config& cfg);

/// The command line of one process of a host: the runtime's common options
/// (--name, --domain, --profile, --config) and the manifest's own.
ChildSpec child_spec(const ManifestProcess& p, const ManifestHost& host, int domain, const std::string& bin_dir,
                     const std::string& config_dir, const std::string& log_dir);

}  // namespace hyq::launcher
