#pragma once
// hyq_recorder's application: one MCAP channel per topic of the system, each
// drained in its reader's DDS delivery thread (one at a time into the file),
// the lockstep progress of the backend's streams reported, the file
// finalised when the process stops (docs/recording.md).
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "hyq/mcap/writer.hpp"
#include "hyq/runtime/process.hpp"
#include "hyq/runtime/pubsub.hpp"
#include "raw_type.hpp"

namespace hyq::recorder {

class TraceRecorder {
 public:
  // Opens `output` (as OUTPUT.part until close) and subscribes to every topic.
  TraceRecorder(hyq::runtime::Process& p, const std::string& output, const hyq::mcap::WriterOptions& options,
                std::chrono::nanoseconds delivery_hold, std::int64_t delivery_fresh_ns);
  // Records until the process is asked to stop, then finalises the file.
  int run();

 private:
  struct Channel {
    const hyq::runtime::TopicInfo* topic = nullptr;
    eprosima::fastdds::dds::DataReader* reader = nullptr;
    // The status topic also carries this process's own status, so its type is
    // the real one here; its samples are serialised again (the same CDR bytes).
    std::unique_ptr<eprosima::fastdds::dds::TopicDataType> real;
    void* real_sample = nullptr;
    std::uint16_t channel_id = 0;
    std::uint64_t count = 0;
    // The robot backend's own streams: how far they are recorded is this
    // process's lockstep progress.
    bool from_backend = false;
    std::uint64_t newest_stamp_ns = 0, newest_session = 0;
    // Each channel's buffers of its own (its deliveries come one at a time).
    RawSample sample;
    std::unique_ptr<eprosima::fastrtps::rtps::SerializedPayload_t> payload;
    eprosima::fastdds::dds::SampleInfo info;
    std::unique_ptr<hyq::runtime::DataCallback> callback;
  };
  void add_channel(const hyq::runtime::TopicInfo& topic);
  static bool take(Channel& ch);
  // Returns the source time of the newest sample written (0: none).
  std::int64_t drain(Channel& ch);
  bool write_sample(Channel& ch);
  void start_callbacks();
  void update_counters();
  void finish();

  hyq::runtime::Process& p_;
  std::string output_;
  hyq::mcap::Writer writer_;
  std::chrono::nanoseconds hold_;
  std::int64_t fresh_ns_;
  hyq::runtime::StatusBoard::CounterId c_messages_, c_bad_, c_lost_, c_matched_;
  std::vector<Channel> channels_;
  std::mutex file_mutex_;
  // A failure to write (a full disk) happens in a DDS thread: it is kept
  // here and ends the process from the main thread, with its one line.
  std::string write_error_;
  std::atomic<bool> write_failed_{false};
};

}  // namespace hyq::recorder
