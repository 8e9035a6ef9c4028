// hyq_recorder: subscribes to every topic of idl/ and writes an MCAP trace
// (mcap.dev): schema encoding "omgidl" with the type's self-contained IDL,
// message encoding "cdr" with the payload as it travelled, log time =
// receive time, publish time = the header stamp. The file is finalised on
// SIGINT/SIGTERM; until then it is PATH.part, so a killed recorder never
// leaves a half-written PATH.
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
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
#include <hyq/msgs/idl_schemas.hpp>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <thread>

#include "hyq/mcap/writer.hpp"
#include "hyq/runtime/process.hpp"
#include "hyq/runtime/pubsub.hpp"
#include "raw_type.hpp"

namespace {

namespace dds = eprosima::fastdds::dds;
using hyq::runtime::Process;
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

std::string default_output() {
  char buf[64];
  const std::time_t now = std::time(nullptr);
  std::strftime(buf, sizeof buf, "trace-%Y%m%d-%H%M%S.mcap", std::localtime(&now));
  return buf;
}

struct Channel {
  const hyq::runtime::TopicInfo* topic = nullptr;
  dds::DataReader* reader = nullptr;
  // The status topic also carries this process's own status, so its type is
  // the real one here; its samples are serialised again (the same CDR bytes).
  std::unique_ptr<dds::TopicDataType> real;
  void* real_sample = nullptr;
  std::uint16_t channel_id = 0;
  std::uint64_t count = 0;
  // The robot backend's own streams: how far they are recorded is this
  // process's lockstep progress.
  bool from_backend = false;
  std::uint64_t newest_stamp_ns = 0, newest_session = 0;
  // Each channel is drained in the DDS thread(s) delivering to its reader
  // (one at a time: file_mutex), into buffers of its own.
  hyq::recorder::RawSample sample;
  std::unique_ptr<eprosima::fastrtps::rtps::SerializedPayload_t> payload;
  dds::SampleInfo info;
  std::unique_ptr<hyq::runtime::DataCallback> callback;
};

int run(Process& p, const std::string& output_arg) {
  auto& log = p.log();
  const std::string configured_output = p.config().get<std::string>("output", default_output());
  const std::string output = output_arg.empty() ? configured_output : output_arg;

  hyq::mcap::WriterOptions wopt;
  wopt.chunk_size = p.config().get<std::size_t>("chunk_size_bytes", 1 << 20);
  // (read here, before the file is opened: a bad key leaves no file or directory behind)
  const auto hold = std::chrono::nanoseconds(static_cast<long>(p.config().get<double>("delivery_hold_s", 0.002) * 1e9));
  const std::int64_t fresh_ns = static_cast<std::int64_t>(p.config().get<double>("delivery_fresh_s", 0.0005) * 1e9);
  p.reject_unused_config();
  if (const auto dir = std::filesystem::path(output).parent_path(); !dir.empty())
    std::filesystem::create_directories(dir);
  hyq::mcap::Writer writer(wopt);
  try {
    writer.open(output, "", "hyq_recorder");
  } catch (const std::exception& e) {
    throw hyq::runtime::StartupError(e.what());
  }

  auto& st = p.status();
  const auto c_messages = st.add_counter("messages");
  const auto c_bad = st.add_counter("rejected_malformed");
  const auto c_lost = st.add_counter("samples_lost");
  const auto c_matched = st.add_counter("matched_writers");

  std::vector<Channel> channels;
  channels.reserve(hyq::runtime::kAllTopics.size());
  for (const auto& topic : hyq::runtime::kAllTopics) {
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
    dds::TypeSupport type(own_topic ? static_cast<dds::TopicDataType*>(real.release())
                                    : new hyq::recorder::RawType(std::move(real)));
    const std::string suffix = topic.family == "event" || topic.family == "truth"
                                   ? "reader"
                                   : "record.reader";
    ch.topic = &topic;
    ch.from_backend = topic.name == hyq::runtime::topic::joint_state.name ||
                      topic.name == hyq::runtime::topic::imu.name ||
                      topic.name == hyq::runtime::topic::ground_truth.name;
    ch.reader = p.create_reader(topic, type, suffix);
    const auto schema = writer.add_schema(topic.type_name, "omgidl", idl);
    ch.channel_id = writer.add_channel(topic.name, "cdr", schema, {{"qos_profile", std::string(topic.family) + "." + suffix}});
    channels.push_back(std::move(ch));
  }
  st.set_state(ProcessState::running, "recording to " + output);
  log.info("recording {} topics to {}", channels.size(), output);

  // Channels are drained in their readers' DDS delivery threads, one at a
  // time into the file.
  std::mutex file_mutex;
  auto take = [](Channel& ch) {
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
  };
  // Writes what the channel's reader holds; the source time of the newest
  // sample written (0: none).
  // A failure to write (a full disk) happens in a DDS thread: it is kept
  // here and ends the process from the main thread, with its one line.
  std::string write_error;
  struct Drained {
    std::int64_t newest_source_ns = 0;
    bool progress = false;  // the backend's streams are recorded up to `upto`
    std::uint64_t upto = 0, session = 0;
  };
  auto drain_locked = [&](Channel& ch) {
    std::lock_guard<std::mutex> lock(file_mutex);
    Drained d;
    std::int64_t& newest_source_ns = d.newest_source_ns;
    if (!write_error.empty()) return d;
    while (take(ch)) {
      if (!ch.info.valid_data) continue;
      // every topic starts with its header: stamp_ns, seq after the 4-byte encapsulation
      if (ch.sample.size < 4 + 24 || ch.sample.bytes[1] != 0x01) {
        st.increment(c_bad);
        continue;
      }
      std::uint64_t stamp = 0, seq = 0, session = 0;
      std::memcpy(&stamp, ch.sample.bytes.data() + 4, 8);
      std::memcpy(&seq, ch.sample.bytes.data() + 12, 8);
      std::memcpy(&session, ch.sample.bytes.data() + 20, 8);
      const std::uint64_t log_time = static_cast<std::uint64_t>(ch.info.reception_timestamp.to_ns());
      try {
        writer.write(ch.channel_id, static_cast<std::uint32_t>(seq), log_time, stamp, ch.sample.bytes.data(),
                     ch.sample.size);
      } catch (const std::exception& e) {
        write_error = e.what();
        p.request_stop();
        return d;
      }
      ++ch.count;
      st.increment(c_messages);
      newest_source_ns = ch.info.source_timestamp.to_ns();
      ch.newest_stamp_ns = stamp;
      ch.newest_session = session;
    }
    if (ch.from_backend && ch.count > 0) {
      // recorded up to the oldest of the backend's newest states (same session)
      std::uint64_t upto = ch.newest_stamp_ns;
      bool one_session = true;
      for (const Channel& other : channels)
        if (other.from_backend && other.count > 0) {
          one_session = one_session && other.newest_session == ch.newest_session;
          upto = std::min(upto, other.newest_stamp_ns);
        }
      d.progress = one_session;
      d.upto = upto;
      d.session = ch.newest_session;
    }
    return d;
  };
  // Reports outside file_mutex: the progress writer delivers to this
  // process's own reader of it in the writing thread.
  auto drain = [&](Channel& ch) {
    const Drained d = drain_locked(ch);
    if (d.progress) p.report_progress(d.upto, d.session);
    return d.newest_source_ns;
  };
  // Once a reader of a periodic stream has caught up with its writers (the
  // sample it just wrote is fresh), its delivery thread waits out
  // `delivery_hold_s` before it takes the next ones. A data-sharing writer
  // wakes a reader's delivery thread on every sample it writes if that
  // thread is waiting, and the wake costs the writer (the simulator, on the
  // 1 kHz path) more than the sample itself; meanwhile the samples wait in
  // the writer's history (250 to 1000 deep; over a transport, in its
  // buffers). A reader that falls behind finds its samples old and does not
  // hold, so holding never loses anything. The receive times in the trace
  // are then those of the batch, within delivery_hold_s. Status and events
  // never hold: they are rare, and they come through threads that others
  // share (the transport's receiver, this process's own status writer).
  for (Channel& ch : channels) {
    const bool may_hold = ch.topic->family != "status" && ch.topic->family != "event";
    ch.callback = std::make_unique<hyq::runtime::DataCallback>([&, chp = &ch, may_hold] {
      const std::int64_t newest = drain(*chp);
      if (!may_hold || newest == 0 || hold.count() <= 0) return;
      eprosima::fastrtps::rtps::Time_t now;
      eprosima::fastrtps::rtps::Time_t::now(now);
      const std::int64_t age = now.to_ns() - newest;
      if (age >= 0 && age < fresh_ns) std::this_thread::sleep_for(hold);
    });
    ch.reader->set_listener(ch.callback.get(), dds::StatusMask::data_available());
  }
  while (!p.stop_requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    {
      std::uint64_t matched = 0, lost = 0;
      for (const Channel& ch : channels) {
        dds::SubscriptionMatchedStatus ms;
        ch.reader->get_subscription_matched_status(ms);
        matched += static_cast<std::uint64_t>(ms.current_count);
        dds::SampleLostStatus ls;
        ch.reader->get_sample_lost_status(ls);
        lost += static_cast<std::uint64_t>(ls.total_count);
      }
      st.set(c_matched, matched);
      st.set(c_lost, lost);
    }
  }
  // No delivery thread writes any more; then what is left.
  for (Channel& ch : channels) {
    ch.reader->set_listener(nullptr);
    ch.callback->stop();
  }
  for (Channel& ch : channels) drain(ch);
  for (const Channel& ch : channels) {
    dds::SampleLostStatus ls;
    ch.reader->get_sample_lost_status(ls);
    if (ls.total_count > 0) log.warn("{}: {} samples lost", ch.topic->name, ls.total_count);
  }
  if (!write_error.empty()) throw hyq::runtime::StartupError(write_error);
  writer.close();
  for (Channel& ch : channels)
    if (ch.real) ch.real->deleteData(ch.real_sample);
  std::uint64_t total = 0;
  for (const Channel& ch : channels) total += ch.count;
  log.info("wrote {} messages to {}", total, output);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string output;
  return hyq::runtime::run_process(
      "hyq_recorder", argc, argv,
      [&](CLI::App& app) { app.add_option("-o,--output", output, "MCAP file to write (default: trace-DATE.mcap)"); },
      [&](Process& p) { return run(p, output); });
}
