#pragma once
// The step loop every periodic consumer runs on (docs/time.md, "Inputs by
// stamp"). A trigger topic's stamps are the consumer's clock; the inputs of
// a step are declared once and taken by stamp:
//  - ScheduledInput: a periodic input that applies from its stamp + a delay
//    (an impedance reference, a motion command), through an InputSchedule;
//  - StampedInput: the sample of the step's own stamp (a base state), the
//    newest not after the step, later ones kept for their own step.
// With a lockstep backend, a step waits for every input that is due, all
// inputs under one wall-clock deadline (`lockstep_wait_s`). An input whose
// wait times out is out of sync and is not waited for again until it
// returns, so a dead producer costs one timeout, not one per step. A new
// backend session makes every input forget what it holds. The loop counts
// `input_waits` and `input_wait_timeouts` in the status; each input counts
// what it rejects (another session's samples, a failed conversion).
//
// Single-threaded: a loop and its inputs are used from the trigger reader's
// delivery thread only. No allocation after the inputs are declared.
#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hyq/runtime/input_schedule.hpp"
#include "hyq/runtime/process.hpp"
#include "hyq/runtime/pubsub.hpp"

namespace hyq::runtime {

class StepInput {
 public:
  explicit StepInput(std::string what) : what_(std::move(what)) {}
  virtual ~StepInput() = default;
  StepInput(const StepInput&) = delete;
  StepInput& operator=(const StepInput&) = delete;

  // "the motion command": named in the loop's warnings.
  const std::string& what() const { return what_; }
  // A new backend session whose first state is stamped first_stamp.
  virtual void reset(std::uint64_t session, std::uint64_t first_stamp, bool lockstep) = 0;
  // Takes what has arrived for the step stamped `stamp`; true when the input
  // is back in sync (it delivered again).
  virtual bool take(std::uint64_t stamp) = 0;
  // Nothing is due for the step stamped `stamp` that has not arrived.
  virtual bool ready(std::uint64_t stamp) const = 0;
  // Takes until ready(stamp) or the deadline; false when the deadline passed.
  virtual bool wait(std::uint64_t stamp, std::chrono::steady_clock::time_point deadline) = 0;

  bool sync_lost() const { return sync_lost_; }

 private:
  friend class StepLoop;
  std::string what_;
  bool sync_lost_ = false;
};

// A periodic input stamped s that applies from the step s + delay on; T is
// what the consumer keeps of it (with a `stamp_ns` member), made by
// `convert`, which may refuse a malformed message.
template <class PubSub, class T, std::size_t Capacity = 8>
class ScheduledInput final : public StepInput {
 public:
  using Msg = typename PubSub::type;
  using Convert = bool (*)(const Msg&, T&);

  ScheduledInput(std::string what, Process& p, const TopicInfo& topic, std::uint64_t delay_ns, std::uint64_t period_ns,
                 Convert convert, StatusBoard::CounterId rejected, const std::string& reader_profile = "stream.reader")
      : StepInput(std::move(what)),
        reader_(p.reader_for<PubSub>(topic, reader_profile)),
        status_(p.status()),
        schedule_(delay_ns, period_ns),
        convert_(convert),
        rejected_(rejected) {}

  void reset(std::uint64_t session, std::uint64_t first_stamp, bool lockstep) override {
    session_ = session;
    schedule_.reset();
    // In lockstep the producer answers every state from the backend's first
    // one on, so its first input is due (and waited for) too.
    if (lockstep && reader_.matched() > 0) schedule_.expect(first_stamp);
  }
  bool take(std::uint64_t) override {
    bool any = false;
    while (reader_.take(msg_)) {
      if (msg_.header().session_id() != session_ || !convert_(msg_, converted_)) {
        status_.increment(rejected_);
        continue;
      }
      schedule_.push(converted_);
      any = true;
    }
    return any;
  }
  bool ready(std::uint64_t stamp) const override { return !schedule_.awaiting(stamp); }
  bool wait(std::uint64_t stamp, std::chrono::steady_clock::time_point deadline) override {
    return reader_.wait_until([&] { take(stamp); }, [&] { return ready(stamp); }, deadline);
  }
  // The next input due at the step stamped `stamp`, oldest first.
  bool pop_due(std::uint64_t stamp, T& out) { return schedule_.pop_due(stamp, out); }
  int matched() const { return reader_.matched(); }

 private:
  Reader<PubSub> reader_;
  StatusBoard& status_;
  InputSchedule<T, Capacity> schedule_;
  Convert convert_;
  StatusBoard::CounterId rejected_;
  std::uint64_t session_ = 0;
  Msg msg_;
  T converted_;
};

// The sample of the step's own stamp: the newest of the session not after
// the step is current; samples ahead of the step (a producer that runs ahead
// of this consumer) wait in a queue for their own step.
template <class PubSub, std::size_t Pending = 16>
class StampedInput final : public StepInput {
 public:
  using Msg = typename PubSub::type;

  StampedInput(std::string what, Process& p, const TopicInfo& topic, std::optional<StatusBoard::CounterId> dropped,
               const std::string& reader_profile = "stream.reader")
      : StepInput(std::move(what)),
        reader_(p.reader_for<PubSub>(topic, reader_profile)),
        status_(p.status()),
        dropped_(dropped) {}

  void reset(std::uint64_t session, std::uint64_t, bool) override {
    session_ = session;
    have_ = false;
    pending_.reset();
  }
  bool take(std::uint64_t stamp) override {
    while (pending_.pop_due(stamp, due_)) keep_newest(due_.msg);
    while (reader_.take(in_)) {
      if (in_.header().session_id() != session_) continue;
      if (in_.header().stamp_ns() <= stamp)
        keep_newest(in_);
      else if (!pending_.push({in_.header().stamp_ns(), in_}) && dropped_)
        status_.increment(*dropped_);
    }
    return ready(stamp);
  }
  bool ready(std::uint64_t stamp) const override { return of_step(stamp); }
  bool wait(std::uint64_t stamp, std::chrono::steady_clock::time_point deadline) override {
    return reader_.wait_until([&] { take(stamp); }, [&] { return ready(stamp); }, deadline);
  }
  // A sample of the current backend session has been taken; latest() is the newest not after the step.
  bool has() const { return have_; }
  const Msg& latest() const { return current_; }
  bool of_step(std::uint64_t stamp) const { return have_ && current_.header().stamp_ns() == stamp; }

 private:
  struct Stamped {
    std::uint64_t stamp_ns = 0;
    Msg msg;
  };
  void keep_newest(const Msg& x) {
    if (!have_ || x.header().stamp_ns() >= current_.header().stamp_ns()) {
      current_ = x;
      have_ = true;
    }
  }
  Reader<PubSub> reader_;
  StatusBoard& status_;
  std::optional<StatusBoard::CounterId> dropped_;
  std::uint64_t session_ = 0;
  bool have_ = false;
  Msg in_, current_;
  InputSchedule<Stamped, Pending> pending_{0, 0};
  Stamped due_;
};

class StepLoop {
 public:
  // lockstep_wait_s: how long a step may wait, in wall time, for its inputs;
  // period_ns: the step's period in robot time (0: every trigger sample).
  StepLoop(Process& p, double lockstep_wait_s, std::uint64_t period_ns = 0)
      : StepLoop(p.status(), p.log(), lockstep_wait_s, period_ns) {}
  // The same over a status board and a log of one's own (tests).
  StepLoop(StatusBoard& status, spdlog::logger& log, double lockstep_wait_s, std::uint64_t period_ns = 0);

  // Declares an input; every input before the first step.
  void add(StepInput& input) { inputs_.push_back(&input); }

  // The session of the trigger sample stamped `stamp`: on the first sample
  // and on a new backend session every input is reset; true then.
  bool on_session(std::uint64_t session, std::uint64_t stamp, bool lockstep);
  // Takes every input for the step stamped `stamp`.
  void take(std::uint64_t stamp);
  // With a lockstep backend: waits, under one deadline, for every input in
  // sync that is due and has not arrived.
  void wait_due(std::uint64_t stamp, bool lockstep);
  // take() then wait_due().
  void gather(std::uint64_t stamp, bool lockstep) {
    take(stamp);
    wait_due(stamp, lockstep);
  }

  // A step falls due every period from the session's first sample on; true
  // (and the next one scheduled) when the sample stamped `stamp` is one.
  bool step_due(std::uint64_t stamp);
  // A step was answered: counts it (`steps`) and its execution time from
  // wall_start_ns (hyq::runtime::wall_ns()) in the status.
  void stepped(std::uint64_t stamp, std::uint64_t wall_start_ns);

  // The first trigger sample has come (session() is valid).
  bool started() const { return started_; }
  std::uint64_t session() const { return session_; }

 private:
  StatusBoard& status_;
  spdlog::logger& log_;
  std::chrono::nanoseconds lockstep_wait_;
  double lockstep_wait_s_;
  std::uint64_t period_ns_, next_step_ = 0;
  StatusBoard::CounterId c_steps_, c_waits_, c_wait_timeouts_;
  std::vector<StepInput*> inputs_;
  bool started_ = false;
  std::uint64_t session_ = 0;
};

}  // namespace hyq::runtime
