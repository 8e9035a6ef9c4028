#pragma once
// When a periodic input applies, so a run is the same whatever the delivery
// timing (docs/architecture.md, "Time"): an input stamped s applies from the
// state stamped s + delay on. Knowing the producer's period, the consumer also
// knows when the next one is due: `awaiting` says that an input should have
// arrived before this state is answered (with a lockstep backend the consumer
// then waits for it). Arrived inputs wait here until due. A consumer that
// knows the producer's phase before its first input (in lockstep, a producer
// answers every state from the backend's first one) says so with `expect`, so
// that the first input is waited for too. Header-only, no allocation; T needs
// a `stamp_ns` member.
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
    if (!expecting_ || x.stamp_ns + period_ > next_) next_ = x.stamp_ns + period_;
    expecting_ = true;
    return kept_all;
  }
  // An input stamped first_stamp is due (and, after it, one per period),
  // before any has arrived; a later push moves the expectation on as usual.
  void expect(std::uint64_t first_stamp) {
    if (!expecting_ || first_stamp > next_) next_ = first_stamp;
    expecting_ = true;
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
  bool awaiting(std::uint64_t now_ns) const { return expecting_ && next_ + delay_ <= now_ns; }
  // The stamp a due input is still missing for (valid when awaiting).
  std::uint64_t expected_stamp() const { return next_; }
  void reset() {
    head_ = size_ = 0;
    expecting_ = false;
    next_ = 0;
  }
  std::size_t pending() const { return size_; }

 private:
  std::uint64_t delay_, period_;
  std::array<T, Capacity> ring_{};
  std::size_t head_ = 0, size_ = 0;
  bool expecting_ = false;  // an input has arrived or been announced
  std::uint64_t next_ = 0;  // stamp of the next expected input
};

}  // namespace hyq::runtime
