// Round trip of the 1 kHz loop over DDS, as the simulator sees it: a joint
// state published -> the torque command answering it received, with the
// real hyq_joint_impedance process on the other side (its own DDS domain).
// Reports the median and p99 of the round trip (counters rt_median_us,
// rt_p99_us, from the state's write to the answer's arrival in its delivery
// thread) besides Google Benchmark's mean (which adds the hand-over to the
// benchmark's thread).
#include <benchmark/benchmark.h>
#include <hyq/msgs/JointStatePubSubTypes.h>
#include <hyq/msgs/TorqueCommandPubSubTypes.h>

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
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
  // 0: the real-time profiles (config/dds/hyq_qos.xml), 1: the lockstep ones
  const std::string qos_file =
      hyq::runtime::Process::config_path(state.range(0) == 0 ? "dds/hyq_qos.xml" : "dds/hyq_qos_lockstep.xml");
  state.SetLabel(state.range(0) == 0 ? "hyq_qos.xml" : "hyq_qos_lockstep.xml");
  // Fast DDS keeps the first file's profiles for the whole process (a second
  // file of the same names does not replace them): one file per run.
  static std::string loaded_qos_file;
  if (!loaded_qos_file.empty() && loaded_qos_file != qos_file) {
    state.SkipWithError("one QoS file per process: run again with --benchmark_filter=BM_LoopRoundTrip/1");
    return;
  }
  loaded_qos_file = qos_file;
  spec.args = {"--domain", std::to_string(lease.domain()), "--qos-file", qos_file};
  spec.log_path = "/tmp/bench_loop_impedance.log";
  group.start(spec);

  hyq::runtime::CommandLine cli;
  cli.domain = lease.domain();
  cli.qos_file = qos_file;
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

  // As hyq_sim does in lockstep: the answer is taken in its delivery thread,
  // which sends the next state at once (no hand-over to another thread).
  std::mutex mutex;
  std::condition_variable done_cv;
  std::uint64_t stamp = 0;
  std::int64_t remaining = 0;  // exchanges still to do
  bool timing = false;
  auto t_sent = std::chrono::steady_clock::now();
  auto send = [&] {
    stamp += 1'000'000;
    js.header().stamp_ns(stamp);
    t_sent = std::chrono::steady_clock::now();
    js_writer.write(js);
  };
  cmd_reader.on_data([&] {
    // each sample taken before `mutex` is locked: Fast DDS calls this holding the reader's own lock
    std::uint64_t answered = 0;  // the stamp answered
    while (cmd_reader.take(cmd)) {
      std::lock_guard<std::mutex> lock(mutex);
      if (cmd.header().stamp_ns() == stamp) answered = stamp;
    }
    std::lock_guard<std::mutex> lock(mutex);
    if (answered == 0 || answered != stamp || remaining <= 0) return;
    if (timing) hist->add(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t_sent).count());
    if (--remaining > 0)
      send();
    else
      done_cv.notify_one();
  });
  auto run = [&](std::int64_t n, bool time_it) {
    std::unique_lock<std::mutex> lock(mutex);
    remaining = n;
    timing = time_it;
    send();
    // a lost sample would stall the ping-pong: resend after 200 ms
    while (remaining > 0)
      if (!done_cv.wait_for(lock, std::chrono::milliseconds(200), [&] { return remaining <= 0; }) && remaining > 0)
        send();
  };
  run(500, false);  // warm
  for (auto _ : state) run(1, true);
  cmd_reader.stop_callbacks();
  state.counters["rt_median_us"] = hist->percentile(0.5);
  state.counters["rt_p99_us"] = hist->percentile(0.99);
  group.stop(0);
}
BENCHMARK(BM_LoopRoundTrip)->Arg(0)->Arg(1)->Iterations(20000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
