#include <cinttypes>
#include <cstdio>
#include <map>
#include <sstream>
#include <vector>

#include "commands.hpp"
#include "hyq/mcap/reader.hpp"

namespace hyq::trace {
namespace {

struct TopicSummary {
  const mcap::Channel* channel = nullptr;
  std::string type;  // schema name
  std::uint64_t count = 0;
  std::uint64_t first = 0;
  std::uint64_t last = 0;
  // Messages per second over the topic's own span: (count - 1) / (last - first).
  bool has_rate() const { return count >= 2 && last > first; }
  double rate_hz() const { return static_cast<double>(count - 1) / (static_cast<double>(last - first) * 1e-9); }
};

// Nanoseconds as seconds with all nine decimals: 12.000500000.
std::string seconds(std::uint64_t ns) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%" PRIu64 ".%09" PRIu64, ns / 1000000000u, ns % 1000000000u);
  return buf;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

int run_info(const std::string& file, bool json, std::ostream& out) {
  mcap::Reader reader(file);
  std::map<std::uint16_t, TopicSummary> topics;
  for (const auto& [id, channel] : reader.channels()) {
    TopicSummary& t = topics[id];
    t.channel = &channel;
    const mcap::Schema* schema = reader.find_schema(channel.schema_id);
    t.type = schema ? schema->name : "";
  }
  std::uint64_t total = 0, start = 0, end = 0;
  reader.read_messages([&](const mcap::MessageView& m) {
    TopicSummary& t = topics[m.channel->id];
    if (t.count == 0 || m.log_time < t.first) t.first = m.log_time;
    if (t.count == 0 || m.log_time > t.last) t.last = m.log_time;
    ++t.count;
    if (total == 0 || m.log_time < start) start = m.log_time;
    if (total == 0 || m.log_time > end) end = m.log_time;
    ++total;
  });
  const std::uint64_t duration = end - start;

  if (json) {
    out << "{\n";
    out << "  \"file\": " << json_string(file) << ",\n";
    out << "  \"profile\": " << json_string(reader.header().profile) << ",\n";
    out << "  \"library\": " << json_string(reader.header().library) << ",\n";
    out << "  \"message_count\": " << total << ",\n";
    out << "  \"chunk_count\": " << reader.chunk_indexes().size() << ",\n";
    out << "  \"start_time_ns\": " << start << ",\n";
    out << "  \"end_time_ns\": " << end << ",\n";
    out << "  \"duration_s\": " << fixed(static_cast<double>(duration) * 1e-9, 9) << ",\n";
    out << "  \"topics\": [";
    bool first = true;
    for (const auto& [id, t] : topics) {
      out << (first ? "\n" : ",\n");
      first = false;
      out << "    {\"topic\": " << json_string(t.channel->topic) << ", \"type\": " << json_string(t.type)
          << ", \"message_encoding\": " << json_string(t.channel->message_encoding)
          << ", \"message_count\": " << t.count << ", \"rate_hz\": " << (t.has_rate() ? fixed(t.rate_hz(), 3) : "null")
          << ", \"first_log_time_ns\": " << (t.count ? std::to_string(t.first) : "null")
          << ", \"last_log_time_ns\": " << (t.count ? std::to_string(t.last) : "null") << "}";
    }
    out << (first ? "]\n" : "\n  ]\n") << "}\n";
    return 0;
  }

  out << "file:      " << file << '\n';
  out << "library:   " << reader.header().library
      << (reader.header().profile.empty() ? "" : "  (profile " + reader.header().profile + ")") << '\n';
  out << "messages:  " << total << '\n';
  out << "chunks:    " << reader.chunk_indexes().size() << '\n';
  out << "start:     " << seconds(start) << " s\n";
  out << "end:       " << seconds(end) << " s\n";
  out << "duration:  " << seconds(duration) << " s\n\n";

  // Table, columns sized to their content.
  std::vector<std::vector<std::string>> rows = {{"topic", "type", "messages", "rate_hz", "first_s", "last_s"}};
  for (const auto& [id, t] : topics)
    rows.push_back({t.channel->topic, t.type, std::to_string(t.count), t.has_rate() ? fixed(t.rate_hz(), 3) : "-",
                    t.count ? seconds(t.first) : "-", t.count ? seconds(t.last) : "-"});
  std::vector<std::size_t> widths(rows[0].size(), 0);
  for (const auto& row : rows)
    for (std::size_t c = 0; c < row.size(); ++c) widths[c] = std::max(widths[c], row[c].size());
  for (const auto& row : rows) {
    std::ostringstream line;
    for (std::size_t c = 0; c < row.size(); ++c) {
      const std::size_t pad = widths[c] - row[c].size();
      if (c >= 2)
        line << std::string(pad, ' ') << row[c];  // numbers right-aligned
      else
        line << row[c] << std::string(pad, ' ');
      if (c + 1 < row.size()) line << "  ";
    }
    out << line.str() << '\n';
  }
  return 0;
}

}  // namespace hyq::trace
