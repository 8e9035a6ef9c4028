#pragma once
// When a periodic input applies, so a run is the same whatever the delivery
// timing (architecture note, "Time"): an input stamped s applies from the
// state stamped s + delay on. Knowing the producer's period, the consumer also
// knows when the next one is due: `awaiting` says that an input should have
// arrived before this state is answered (with a lockstep backend the consumer
// then waits for it). Arrived inputs wait here until due. Header-only, no
// allocation; T needs a `stamp_ns` member.
#include <array>
#include <cstddef>
#include <cstdint>

namespace hyq::runtime {

template <class T, std::size_t Capacity = 8>
class InputSchedule {
 public:
  InputSchedule(std::uint64_t delay_ns, std::uint64_t period_ns) : delay_(delay_ns), period_(period_ns) {}

  // An input as it arrives; a full queue drops its oldest (returns false).
  bool push(const T& x) {
    bool kept_all = true;
    if (size_ == Capacity) {
      head_ = (head_ + 1) % Capacity;
      --size_;
      kept_all = false;
    }
    ring_[(head_ + size_) % Capacity] = x;
    ++size_;
    if (!seen_ || x.stamp_ns > newest_) newest_ = x.stamp_ns;
    seen_ = true;
    return kept_all;
  }
  // The next due input for the state stamped now_ns, oldest first.
  bool pop_due(std::uint64_t now_ns, T& out) {
    if (size_ == 0 || ring_[head_].stamp_ns + delay_ > now_ns) return false;
    out = ring_[head_];
    head_ = (head_ + 1) % Capacity;
    --size_;
    return true;
  }
  // An input is due before now_ns and has not arrived yet.
  bool awaiting(std::uint64_t now_ns) const { return seen_ && newest_ + period_ + delay_ <= now_ns; }
  // The stamp a due input is still missing for (valid when awaiting).
  std::uint64_t expected_stamp() const { return newest_ + period_; }
  void reset() {
    head_ = size_ = 0;
    seen_ = false;
    newest_ = 0;
  }
  std::size_t pending() const { return size_; }

 private:
  std::uint64_t delay_, period_;
  std::array<T, Capacity> ring_{};
  std::size_t head_ = 0, size_ = 0;
  bool seen_ = false;
  std::uint64_t newest_ = 0;  // newest stamp pushed
};

}  // namespace hyq::runtime
