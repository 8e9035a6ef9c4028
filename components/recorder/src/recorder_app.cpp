#include "recorder_app.hpp"

#include <hyq/msgs/BalancerStatePubSubTypes.h>
#include <hyq/msgs/BaseStatePubSubTypes.h>
#include <hyq/msgs/DisturbancePubSubTypes.h>
#include <hyq/msgs/GroundTruthPubSubTypes.h>
#include <hyq/msgs/ImpedanceReferencePubSubTypes.h>
#include <hyq/msgs/ImuPubSubTypes.h>
#include <hyq/msgs/JointStatePubSubTypes.h>
#include <hyq/msgs/MotionCommandPubSubTypes.h>
#include <hyq/msgs/SimControlPubSubTypes.h>
#include <hyq/msgs/StatusPubSubTypes.h>
#include <hyq/msgs/TorqueCommandPubSubTypes.h>
#include <spdlog/spdlog.h>
#include <hyq/msgs/idl_schemas.hpp>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <thread>

namespace hyq::recorder {

namespace {
namespace dds = eprosima::fastdds::dds;
using hyq::runtime::ProcessState;

// The generated type of each topic's type name.
std::unique_ptr<dds::TopicDataType> make_type(std::string_view type_name) {
  using namespace hyq::msg;
  if (type_name == "hyq::msg::JointState") return std::make_unique<JointStatePubSubType>();
  if (type_name == "hyq::msg::Imu") return std::make_unique<ImuPubSubType>();
  if (type_name == "hyq::msg::TorqueCommand") return std::make_unique<TorqueCommandPubSubType>();
  if (type_name == "hyq::msg::BaseState") return std::make_unique<BaseStatePubSubType>();
  if (type_name == "hyq::msg::ImpedanceReference") return std::make_unique<ImpedanceReferencePubSubType>();
  if (type_name == "hyq::msg::BalancerState") return std::make_unique<BalancerStatePubSubType>();
  if (type_name == "hyq::msg::MotionCommand") return std::make_unique<MotionCommandPubSubType>();
  if (type_name == "hyq::msg::GroundTruth") return std::make_unique<GroundTruthPubSubType>();
  if (type_name == "hyq::msg::Disturbance") return std::make_unique<DisturbancePubSubType>();
  if (type_name == "hyq::msg::SimControl") return std::make_unique<SimControlPubSubType>();
  if (type_name == "hyq::msg::Status") return std::make_unique<StatusPubSubType>();
  return nullptr;
}

}  // namespace

TraceRecorder::TraceRecorder(hyq::runtime::Process& p, const std::string& output,
                             const hyq::mcap::WriterOptions& options, std::chrono::nanoseconds delivery_hold,
                             std::int64_t delivery_fresh_ns)
    : p_(p), output_(output), writer_(options), hold_(delivery_hold), fresh_ns_(delivery_fresh_ns) {
  if (const auto dir = std::filesystem::path(output).parent_path(); !dir.empty())
    std::filesystem::create_directories(dir);
  try {
    writer_.open(output, "", "hyq_recorder");
  } catch (const std::exception& e) {
    throw hyq::runtime::StartupError(e.what());
  }
  auto& st = p.status();
  c_messages_ = st.add_counter("messages");
  c_bad_ = st.add_counter("rejected_malformed");
  c_lost_ = st.add_counter("samples_lost");
  c_matched_ = st.add_counter("matched_writers");
  channels_.reserve(hyq::runtime::kAllTopics.size());
  for (const auto& topic : hyq::runtime::kAllTopics) add_channel(topic);
  st.set_state(ProcessState::running, "recording to " + output);
  p.log().info("recording {} topics to {}", channels_.size(), output);
}

void TraceRecorder::add_channel(const hyq::runtime::TopicInfo& topic) {
  auto real = make_type(topic.type_name);
  const char* idl = hyq::msgs::idl_schema(std::string(topic.type_name).c_str());
  if (!real || !idl) throw hyq::runtime::StartupError("no type support for " + std::string(topic.type_name));
  // the topic this process also writes: its type is the real one here
  const bool own_topic = topic.name == hyq::runtime::topic::status.name;
  Channel ch;
  ch.sample.bytes.resize(1 << 16);
  if (own_topic) {
    ch.real = make_type(topic.type_name);
    ch.real_sample = ch.real->createData();
    ch.payload = std::make_unique<eprosima::fastrtps::rtps::SerializedPayload_t>(1 << 16);
  }
  dds::TypeSupport type(own_topic ? static_cast<dds::TopicDataType*>(real.release()) : new RawType(std::move(real)));
  const std::string suffix = topic.family == "event" || topic.family == "truth" ? "reader" : "record.reader";
  ch.topic = &topic;
  ch.from_backend = topic.name == hyq::runtime::topic::joint_state.name ||
                    topic.name == hyq::runtime::topic::imu.name || topic.name == hyq::runtime::topic::ground_truth.name;
  ch.reader = p_.create_reader(topic, type, suffix);
  const auto schema = writer_.add_schema(topic.type_name, "omgidl", idl);
  ch.channel_id =
      writer_.add_channel(topic.name, "cdr", schema, {{"qos_profile", std::string(topic.family) + "." + suffix}});
  channels_.push_back(std::move(ch));
}

bool TraceRecorder::take(Channel& ch) {
  if (!ch.real) return ch.reader->take_next_sample(&ch.sample, &ch.info) == ReturnCode_t::RETCODE_OK;
  if (ch.reader->take_next_sample(ch.real_sample, &ch.info) != ReturnCode_t::RETCODE_OK) return false;
  ch.payload->length = 0;
  ch.payload->pos = 0;
  if (ch.info.valid_data && ch.real->serialize(ch.real_sample, ch.payload.get())) {
    std::memcpy(ch.sample.bytes.data(), ch.payload->data, ch.payload->length);
    ch.sample.size = ch.payload->length;
  } else {
    ch.sample.size = 0;
  }
  return true;
}

// Writes what the channel's reader holds. Each sample is taken before
// file_mutex_ is locked: the delivery thread holds the reader's own lock
// while it calls this, and a take under file_mutex_ would order the two
// locks both ways. The channel's buffers need no lock of ours: its reader's
// deliveries come one at a time, and finish() drains once they have stopped.
std::int64_t TraceRecorder::drain(Channel& ch) {
  std::int64_t newest_source_ns = 0;
  while (take(ch)) {
    if (!ch.info.valid_data) continue;
    std::lock_guard<std::mutex> lock(file_mutex_);
    if (!write_error_.empty()) return newest_source_ns;
    if (!write_sample(ch)) continue;
    newest_source_ns = ch.info.source_timestamp.to_ns();
  }
  if (!ch.from_backend) return newest_source_ns;
  // recorded up to the oldest of the backend's newest states (same session)
  bool progress = false;
  std::uint64_t upto = 0, session = 0;
  {
    std::lock_guard<std::mutex> lock(file_mutex_);
    if (ch.count > 0) {
      progress = true;
      upto = ch.newest_stamp_ns;
      session = ch.newest_session;
      for (const Channel& other : channels_)
        if (other.from_backend && other.count > 0) {
          progress = progress && other.newest_session == session;
          upto = std::min(upto, other.newest_stamp_ns);
        }
    }
  }
  // outside file_mutex_: the progress writer delivers to this process's own
  // reader of it in the writing thread
  if (progress) p_.report_progress(upto, session);
  return newest_source_ns;
}

// The sample just taken into the file (under file_mutex_); false when it is malformed.
bool TraceRecorder::write_sample(Channel& ch) {
  // every topic starts with its header: stamp_ns, seq after the 4-byte encapsulation
  if (ch.sample.size < 4 + 24 || ch.sample.bytes[1] != 0x01) {
    p_.status().increment(c_bad_);
    return false;
  }
  std::uint64_t stamp = 0, seq = 0, session = 0;
  std::memcpy(&stamp, ch.sample.bytes.data() + 4, 8);
  std::memcpy(&seq, ch.sample.bytes.data() + 12, 8);
  std::memcpy(&session, ch.sample.bytes.data() + 20, 8);
  const std::uint64_t log_time = static_cast<std::uint64_t>(ch.info.reception_timestamp.to_ns());
  try {
    writer_.write(ch.channel_id, static_cast<std::uint32_t>(seq), log_time, stamp, ch.sample.bytes.data(),
                  ch.sample.size);
  } catch (const std::exception& e) {
    write_error_ = e.what();  // the main thread stops the process (no stop from a delivery thread)
    write_failed_.store(true);
    return false;
  }
  ++ch.count;
  p_.status().increment(c_messages_);
  ch.newest_stamp_ns = stamp;
  ch.newest_session = session;
  return true;
}

// Once a reader of a periodic stream has caught up with its writers (the
// sample it just wrote is fresh), its delivery thread waits out
// `delivery_hold_s` before it takes the next ones: a data-sharing writer
// wakes a waiting reader thread on every sample, and the wake costs the
// writer (the simulator, on the 1 kHz path) more than the sample itself
// (docs/time.md, "The recorder's delivery hold"). A reader that falls behind
// finds its samples old and does not hold, so holding never loses anything.
// Status and events never hold: they are rare, and they come through threads
// that others share (the transport's receiver, this process's own status writer).
void TraceRecorder::start_callbacks() {
  for (Channel& ch : channels_) {
    const bool may_hold = ch.topic->family != "status" && ch.topic->family != "event";
    ch.callback = std::make_unique<hyq::runtime::DataCallback>([this, chp = &ch, may_hold] {
      const std::int64_t newest = drain(*chp);
      if (!may_hold || newest == 0 || hold_.count() <= 0) return;
      eprosima::fastrtps::rtps::Time_t now;
      eprosima::fastrtps::rtps::Time_t::now(now);
      const std::int64_t age = now.to_ns() - newest;
      if (age >= 0 && age < fresh_ns_) std::this_thread::sleep_for(hold_);
    });
    ch.reader->set_listener(ch.callback.get(), dds::StatusMask::data_available());
  }
}

void TraceRecorder::update_counters() {
  std::uint64_t matched = 0, lost = 0;
  for (const Channel& ch : channels_) {
    dds::SubscriptionMatchedStatus ms;
    ch.reader->get_subscription_matched_status(ms);
    matched += static_cast<std::uint64_t>(ms.current_count);
    dds::SampleLostStatus ls;
    ch.reader->get_sample_lost_status(ls);
    lost += static_cast<std::uint64_t>(ls.total_count);
  }
  p_.status().set(c_matched_, matched);
  p_.status().set(c_lost_, lost);
}

// No delivery thread writes any more; then what is left, and the file's summary.
void TraceRecorder::finish() {
  for (Channel& ch : channels_) {
    ch.reader->set_listener(nullptr);
    ch.callback->stop();
  }
  for (Channel& ch : channels_) drain(ch);
  for (const Channel& ch : channels_) {
    dds::SampleLostStatus ls;
    ch.reader->get_sample_lost_status(ls);
    if (ls.total_count > 0) p_.log().warn("{}: {} samples lost", ch.topic->name, ls.total_count);
  }
  if (!write_error_.empty()) throw hyq::runtime::StartupError(write_error_);
  writer_.close();
  for (Channel& ch : channels_)
    if (ch.real) ch.real->deleteData(ch.real_sample);
  std::uint64_t total = 0;
  for (const Channel& ch : channels_) total += ch.count;
  p_.log().info("wrote {} messages to {}", total, output_);
}

int TraceRecorder::run() {
  start_callbacks();
  while (!p_.stop_requested() && !write_failed_.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    update_counters();
  }
  finish();
  return 0;
}

}  // namespace hyq::recorder
