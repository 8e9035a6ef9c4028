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
#include <chrono>
#include <ctime>
#include <filesystem>

#include "hyq/mcap/writer.hpp"
#include "hyq/runtime/process.hpp"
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
};

int run(Process& p, const std::string& output_arg) {
  auto& log = p.log();
  const std::string output = output_arg.empty() ? p.config().get<std::string>("output", default_output()) : output_arg;
  if (const auto dir = std::filesystem::path(output).parent_path(); !dir.empty())
    std::filesystem::create_directories(dir);

  hyq::mcap::WriterOptions wopt;
  wopt.chunk_size = p.config().get<std::size_t>("chunk_size_bytes", 1 << 20);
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
    const bool own_topic = topic.name == hyq::runtime::topic::status.name;
    Channel ch;
    if (own_topic) {
      ch.real = make_type(topic.type_name);
      ch.real_sample = ch.real->createData();
    }
    dds::TypeSupport type(own_topic ? static_cast<dds::TopicDataType*>(real.release())
                                    : new hyq::recorder::RawType(std::move(real)));
    const std::string suffix = topic.family == "event" || topic.family == "status" || topic.family == "truth"
                                   ? "reader"
                                   : "record.reader";
    ch.topic = &topic;
    ch.reader = p.create_reader(topic, type, suffix);
    const auto schema = writer.add_schema(topic.type_name, "omgidl", idl);
    ch.channel_id = writer.add_channel(topic.name, "cdr", schema, {{"qos_profile", std::string(topic.family) + "." + suffix}});
    channels.push_back(std::move(ch));
  }
  st.set_state(ProcessState::running, "recording to " + output);
  log.info("recording {} topics to {}", channels.size(), output);

  hyq::recorder::RawSample sample;
  sample.bytes.resize(1 << 16);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(1 << 16);
  dds::SampleInfo info;
  auto take = [&](Channel& ch) {
    if (!ch.real) return ch.reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK;
    if (ch.reader->take_next_sample(ch.real_sample, &info) != ReturnCode_t::RETCODE_OK) return false;
    payload.length = 0;
    payload.pos = 0;
    if (info.valid_data && ch.real->serialize(ch.real_sample, &payload)) {
      std::memcpy(sample.bytes.data(), payload.data, payload.length);
      sample.size = payload.length;
    } else {
      sample.size = 0;
    }
    return true;
  };
  auto drain = [&] {
    for (Channel& ch : channels) {
      while (take(ch)) {
        if (!info.valid_data) continue;
        // every topic starts with its header: stamp_ns, seq after the 4-byte encapsulation
        if (sample.size < 4 + 24 || sample.bytes[1] != 0x01) {
          st.increment(c_bad);
          continue;
        }
        std::uint64_t stamp = 0, seq = 0;
        std::memcpy(&stamp, sample.bytes.data() + 4, 8);
        std::memcpy(&seq, sample.bytes.data() + 12, 8);
        const std::uint64_t log_time = static_cast<std::uint64_t>(info.reception_timestamp.to_ns());
        writer.write(ch.channel_id, static_cast<std::uint32_t>(seq), log_time, stamp, sample.bytes.data(), sample.size);
        ++ch.count;
        st.increment(c_messages);
      }
    }
  };
  auto last_check = std::chrono::steady_clock::now();
  // Poll instead of waking on every sample: a wake-up per message costs the
  // whole system more than the recorder's own work (4 topics at 1 kHz times
  // the lockstep speed-up); the readers' histories hold what arrives between polls.
  const auto poll = std::chrono::microseconds(static_cast<long>(p.config().get<double>("poll_period_s", 0.005) * 1e6));
  while (!p.stop_requested()) {
    std::this_thread::sleep_for(poll);
    drain();
    const auto now = std::chrono::steady_clock::now();
    if (now - last_check > std::chrono::milliseconds(250)) {
      last_check = now;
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
  drain();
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
