// hyq_recorder: subscribes to every topic of idl/ and writes an MCAP trace
// (mcap.dev): schema encoding "omgidl" with the type's self-contained IDL,
// message encoding "cdr" with the payload as it travelled, log time =
// receive time, publish time = the header stamp. The file is finalised on
// SIGINT/SIGTERM; until then it is PATH.part, so a killed recorder never
// leaves a half-written PATH (docs/recording.md).
#include <CLI/CLI.hpp>
#include <chrono>
#include <ctime>

#include "hyq/runtime/process.hpp"
#include "recorder_app.hpp"

namespace {

std::string default_output() {
  char buf[64];
  const std::time_t now = std::time(nullptr);
  std::strftime(buf, sizeof buf, "trace-%Y%m%d-%H%M%S.mcap", std::localtime(&now));
  return buf;
}

int run(hyq::runtime::Process& p, const std::string& output_arg) {
  const auto& cfg = p.config();
  const std::string configured_output = cfg.get<std::string>("output", default_output());
  const std::string output = output_arg.empty() ? configured_output : output_arg;
  hyq::mcap::WriterOptions options;
  options.chunk_size = cfg.get<std::size_t>("chunk_size_bytes", 1 << 20);
  // (read here, before the file is opened: a bad key leaves no file or directory behind)
  const auto hold = std::chrono::nanoseconds(static_cast<long>(cfg.get<double>("delivery_hold_s", 0.002) * 1e9));
  const auto fresh_ns = static_cast<std::int64_t>(cfg.get<double>("delivery_fresh_s", 0.0005) * 1e9);
  p.reject_unused_config();
  hyq::recorder::TraceRecorder recorder(p, output, options, hold, fresh_ns);
  return recorder.run();
}

}  // namespace

int main(int argc, char** argv) {
  std::string output;
  return hyq::runtime::run_process(
      "hyq_recorder", argc, argv,
      [&](CLI::App& app) { app.add_option("-o,--output", output, "MCAP file to write (default: trace-DATE.mcap)"); },
      [&](hyq::runtime::Process& p) { return run(p, output); });
}
