#pragma once
// The status every process reports on hyq/system/status at 2 Hz: state,
// detail, loop statistics and counters (rejected inputs and other events).
// Updated from the process's loop, published from the runtime's status
// thread; nothing here allocates after the counters are registered.
#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <string>
#include <string_view>
#include <type_traits>

#include "hyq/runtime/loop_stats.hpp"

namespace hyq::msg {
class Status;
class LockstepProgress;
}  // namespace hyq::msg

namespace hyq::runtime {

enum class ProcessState : std::uint8_t { starting, waiting, running, degraded, stopping };
const char* to_string(ProcessState s);

class StatusBoard {
 public:
  static constexpr std::size_t kMaxCounters = 16;
  using CounterId = std::size_t;

  // Registers a named counter (at start, before the loop runs).
  CounterId add_counter(std::string name);
  // Registers one counter per field of Ids (a struct of CounterId fields),
  // named in the fields' order:
  //   struct Counters { CounterId refused, repeated; };
  //   const auto c = status.add_counters<Counters>({"refused_steps", "repeated_references"});
  template <class Ids, std::size_t N>
  Ids add_counters(const char* const (&names)[N]) {
    static_assert(std::is_trivially_copyable_v<Ids> && sizeof(Ids) == N * sizeof(CounterId),
                  "one name for each CounterId field");
    std::array<CounterId, N> ids{};
    for (std::size_t i = 0; i < N; ++i) ids[i] = add_counter(names[i]);
    Ids out;
    std::memcpy(&out, ids.data(), sizeof out);
    return out;
  }
  void increment(CounterId id, std::uint64_t n = 1) { counters_[id].fetch_add(n, std::memory_order_relaxed); }
  // For gauges reported beside the counters (e.g. a latency percentile).
  void set(CounterId id, std::uint64_t value) { counters_[id].store(value, std::memory_order_relaxed); }
  std::uint64_t counter(CounterId id) const { return counters_[id].load(std::memory_order_relaxed); }
  // Value of a counter by name; 0 when there is none.
  std::uint64_t counter(std::string_view name) const;

  void set_state(ProcessState state, std::string_view detail = {});
  ProcessState state() const;
  void record_step(std::uint64_t stamp_ns, double exec_us);
  void set_session(std::uint64_t session_id) { session_id_.store(session_id, std::memory_order_relaxed); }
  void set_stamp(std::uint64_t stamp_ns) { stamp_ns_.store(stamp_ns, std::memory_order_relaxed); }
  void set_ownership_strength(std::uint32_t s) { strength_.store(s, std::memory_order_relaxed); }

  // Fills a Status message (name, host and pid come from the caller).
  void fill(hyq::msg::Status& msg) const;

 private:
  std::array<std::string, kMaxCounters> names_{};
  std::array<std::atomic<std::uint64_t>, kMaxCounters> counters_{};
  std::size_t n_counters_ = 0;
  mutable std::mutex mutex_;
  ProcessState state_ = ProcessState::starting;
  std::array<char, 128> detail_{};
  LoopStats loop_;
  std::atomic<std::uint64_t> session_id_{0};
  std::atomic<std::uint64_t> stamp_ns_{0};
  std::atomic<std::uint32_t> strength_{0};
};

}  // namespace hyq::runtime
