// hyq_discovery_server: a Fast DDS discovery server for deployments on
// networks without multicast (Wi-Fi links, switches that drop it). The
// processes of every host, started with --discovery-server ADDR:PORT (a
// manifest's `discovery: server:` does it for them), send their discovery
// data to it instead of multicasting it; the data itself still goes directly
// from writer to reader. Once matched, they keep talking if the server stops;
// only processes started later need it.
//
//   hyq_discovery_server --listen 10.0.0.1:11811
#include <CLI/CLI.hpp>

#include <spdlog/spdlog.h>

#include <chrono>
#include <thread>

#include "hyq/runtime/process.hpp"

int main(int argc, char** argv) {
  std::string listen;
  int id = 0;
  return hyq::runtime::run_process(
      "hyq_discovery_server", argc, argv,
      [&](CLI::App& app) {
        app.add_option("--listen", listen, "IPv4 ADDRESS:PORT the clients reach this server at")->required();
        app.add_option("--id", id, "Server id: its position in the clients' --discovery-server list")
            ->capture_default_str();
      },
      [&](hyq::runtime::Process& p) {
        p.reject_unused_config();
        while (!p.stop_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
        p.log().info("stopped");
        return 0;
      },
      [&](hyq::runtime::CommandLine& cli) {
        cli.discovery_listen = listen;
        cli.discovery_server_id = id;
        cli.discovery_servers.clear();  // a server, not a client
      });
}
