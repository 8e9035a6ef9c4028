#pragma once
// Typed writers and readers over Fast DDS, created from XML profiles by
// hyq::runtime::Process. T is a fastddsgen PubSubType (T::type the message).
#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <thread>

namespace hyq::runtime {

template <class PubSub>
class Writer {
 public:
  using Msg = typename PubSub::type;
  Writer() = default;
  explicit Writer(eprosima::fastdds::dds::DataWriter* w) : writer_(w) {}

  // Stamps the per-writer sequence number into the header and publishes.
  bool write(Msg& msg) {
    msg.header().seq(++seq_);
    return writer_->write(&msg);
  }
  // The same with the robot-time stamp and the backend session of the header.
  bool write(Msg& msg, std::uint64_t stamp_ns, std::uint64_t session_id) {
    msg.header().stamp_ns(stamp_ns);
    msg.header().session_id(session_id);
    return write(msg);
  }
  // Readers currently matched.
  int matched() const {
    eprosima::fastdds::dds::PublicationMatchedStatus s;
    writer_->get_publication_matched_status(s);
    return s.current_count;
  }
  std::uint64_t sequence() const { return seq_; }
  eprosima::fastdds::dds::DataWriter* raw() const { return writer_; }
  explicit operator bool() const { return writer_ != nullptr; }

 private:
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::uint64_t seq_ = 0;
};

// Calls a function when a reader has data, in the DDS thread that delivered
// it (no hand-over to another thread: one wake-up less per message).
// stop() makes sure no call is under way or still to come, so that what f
// uses may go.
class DataCallback : public eprosima::fastdds::dds::DataReaderListener {
 public:
  explicit DataCallback(std::function<void()> f) : f_(std::move(f)) {}
  void on_data_available(eprosima::fastdds::dds::DataReader*) override {
    active_.fetch_add(1);
    if (!stopped_.load()) f_();
    active_.fetch_sub(1);
  }
  void stop() {
    stopped_.store(true);
    // a delivery thread may hold the listener pointer without having entered yet
    for (int quiet = 0; quiet < 3;) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      quiet = active_.load() == 0 ? quiet + 1 : 0;
    }
  }

 private:
  std::function<void()> f_;
  std::atomic<bool> stopped_{false};
  std::atomic<int> active_{0};
};

template <class PubSub>
class Reader {
 public:
  using Msg = typename PubSub::type;
  Reader() = default;
  explicit Reader(eprosima::fastdds::dds::DataReader* r) : reader_(r) {
    auto& cond = reader_->get_statuscondition();
    cond.set_enabled_statuses(eprosima::fastdds::dds::StatusMask::data_available());
    waitset_.attach_condition(cond);
  }
  Reader(Reader&&) = delete;  // the waitset holds the condition: keep in place

  // Takes the next valid sample; false when there is none.
  bool take(Msg& out) {
    eprosima::fastdds::dds::SampleInfo info;
    return take(out, info);
  }
  // The same, with the sample's DDS info (reception time, writer, ...).
  bool take(Msg& out, eprosima::fastdds::dds::SampleInfo& info) {
    while (reader_->take_next_sample(&out, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) return true;
    return false;
  }
  // Takes everything pending and keeps the newest; false when there was none.
  bool take_latest(Msg& out) {
    bool any = false;
    while (take(out)) any = true;
    return any;
  }
  // Blocks until data is available or the timeout passes.
  bool wait(std::chrono::nanoseconds timeout) {
    eprosima::fastdds::dds::ConditionSeq active;
    const auto secs = std::chrono::duration_cast<std::chrono::seconds>(timeout);
    eprosima::fastrtps::Duration_t d(static_cast<std::int32_t>(secs.count()),
                                     static_cast<std::uint32_t>((timeout - secs).count()));
    return waitset_.wait(active, d) == ReturnCode_t::RETCODE_OK;
  }
  // Lockstep: waits for data and takes it with `take` until `ready()` holds;
  // false if the wall-clock `deadline` passes first (one deadline for all the
  // inputs of a step, so a step never waits longer than its consumer does).
  template <class Take, class Ready>
  bool wait_until(Take&& take, Ready&& ready, std::chrono::steady_clock::time_point deadline) {
    while (!ready()) {
      const auto left = deadline - std::chrono::steady_clock::now();
      if (left <= std::chrono::nanoseconds(0)) return false;
      wait(std::chrono::duration_cast<std::chrono::nanoseconds>(left));
      take();
    }
    return true;
  }
  // Runs f in the delivering DDS thread whenever data arrives (instead of
  // wait()); f must take the samples.
  void on_data(std::function<void()> f) {
    callback_ = std::make_unique<DataCallback>(std::move(f));
    reader_->set_listener(callback_.get(), eprosima::fastdds::dds::StatusMask::data_available());
  }
  // Detaches the callback and waits until no call of it is under way. Call
  // before what the callback uses goes out of scope.
  void stop_callbacks() {
    if (!reader_ || !callback_) return;
    reader_->set_listener(nullptr);
    callback_->stop();
  }
  ~Reader() { stop_callbacks(); }
  int matched() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus s;
    reader_->get_subscription_matched_status(s);
    return s.current_count;
  }
  eprosima::fastdds::dds::DataReader* raw() const { return reader_; }

 private:
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  eprosima::fastdds::dds::WaitSet waitset_;
  std::unique_ptr<DataCallback> callback_;
};

}  // namespace hyq::runtime
