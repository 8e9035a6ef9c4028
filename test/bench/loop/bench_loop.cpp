// Round trip of the 1 kHz loop over DDS, as the simulator sees it: a joint
// state published -> the torque command answering it received, with the
// real hyq_joint_impedance process on the other side (its own DDS domain).
// Reports the median and p99 of the round trip (counters rt_median_us,
// rt_p99_us) besides Google Benchmark's mean.
#include <benchmark/benchmark.h>
#include <hyq/msgs/JointStatePubSubTypes.h>
#include <hyq/msgs/TorqueCommandPubSubTypes.h>

#include <chrono>
#include <memory>
#include <thread>

#include "hyq/launcher/process_group.hpp"
#include "hyq/runtime/latency_histogram.hpp"
#include "hyq/runtime/process.hpp"

namespace {

namespace topic = hyq::runtime::topic;

void BM_LoopRoundTrip(benchmark::State& state) {
  hyq::launcher::DomainLease lease;
  hyq::launcher::ProcessGroup group;
  hyq::launcher::ChildSpec spec;
  spec.name = "impedance";
  spec.executable = hyq::launcher::bin_dir() + "/hyq_joint_impedance";
  spec.args = {"--domain", std::to_string(lease.domain())};
  spec.log_path = "/tmp/bench_loop_impedance.log";
  group.start(spec);

  hyq::runtime::CommandLine cli;
  cli.domain = lease.domain();
  cli.name = "bench_backend";
  cli.log_level = "warn";
  hyq::runtime::Process p("hyq_bench", cli);
  auto js_writer = p.make_writer<hyq::msg::JointStatePubSubType>(topic::joint_state);
  hyq::runtime::Reader<hyq::msg::TorqueCommandPubSubType> cmd_reader{
      p.reader_for<hyq::msg::TorqueCommandPubSubType>(topic::torque_command)};
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while ((js_writer.matched() < 1 || cmd_reader.matched() < 1) && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (js_writer.matched() < 1 || cmd_reader.matched() < 1) {
    state.SkipWithError("the joint impedance did not match");
    return;
  }

  hyq::msg::JointState js;
  const double home[12] = {-0.2, 0.75, -1.5, -0.2, 0.75, -1.5, -0.2, -0.75, 1.5, -0.2, -0.75, 1.5};
  for (int i = 0; i < 12; ++i) js.q()[i] = home[i];
  js.header().session_id(0x1234);
  hyq::msg::TorqueCommand cmd;
  auto hist = std::make_unique<hyq::runtime::LatencyHistogram>();
  std::uint64_t stamp = 0, lost = 0;
  // one answered exchange first: the path is warm when timing starts
  auto exchange = [&]() -> bool {
    stamp += 1'000'000;
    js.header().stamp_ns(stamp);
    js_writer.write(js);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
    while (std::chrono::steady_clock::now() < deadline) {
      while (cmd_reader.take(cmd))
        if (cmd.header().stamp_ns() == stamp) return true;
      cmd_reader.wait(std::chrono::milliseconds(50));
    }
    return false;
  };
  for (int i = 0; i < 200; ++i) exchange();
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = exchange();
    const auto t1 = std::chrono::steady_clock::now();
    if (ok)
      hist->add(std::chrono::duration<double, std::micro>(t1 - t0).count());
    else
      ++lost;
  }
  state.counters["rt_median_us"] = hist->percentile(0.5);
  state.counters["rt_p99_us"] = hist->percentile(0.99);
  state.counters["lost"] = static_cast<double>(lost);
  group.stop(0);
}
BENCHMARK(BM_LoopRoundTrip)->Iterations(20000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
