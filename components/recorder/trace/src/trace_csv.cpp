#include <cerrno>
#include <cstring>
#include <fstream>
#include <set>
#include <stdexcept>

#include "commands.hpp"
#include "hyq/idl/cdr.hpp"
#include "hyq/idl/csv.hpp"
#include "hyq/idl/idl.hpp"
#include "hyq/mcap/reader.hpp"

namespace hyq::trace {

int run_csv(const std::string& file, const std::string& topic, const std::string& out_path, std::ostream& out) {
  mcap::Reader reader(file);
  const mcap::Channel* channel = reader.find_channel(topic);
  if (channel == nullptr) {
    std::string known;
    for (const auto& [id, c] : reader.channels()) known += (known.empty() ? "" : ", ") + c.topic;
    throw std::runtime_error(file + ": no topic '" + topic + "' (topics: " + (known.empty() ? "none" : known) + ")");
  }
  const mcap::Schema* schema = reader.find_schema(channel->schema_id);
  if (schema == nullptr) throw std::runtime_error(file + ": topic '" + topic + "' has no schema");
  if (schema->encoding != "omgidl")
    throw std::runtime_error(file + ": topic '" + topic + "': schema encoding '" + schema->encoding +
                             "' is not supported (only omgidl)");
  if (channel->message_encoding != "cdr")
    throw std::runtime_error(file + ": topic '" + topic + "': message encoding '" + channel->message_encoding +
                             "' is not supported (only cdr)");

  idl::IdlSchema idl;
  try {
    idl = idl::parse_idl(schema->data);
  } catch (const idl::IdlError& e) {
    throw std::runtime_error(file + ": schema '" + schema->name + "': " + e.what());
  }
  const idl::StructDef* root = idl.find_struct(schema->name);
  if (root == nullptr)
    throw std::runtime_error(file + ": schema '" + schema->name + "' does not define a struct of that name");
  const idl::CsvLayout layout(*root);

  std::ofstream file_out;
  std::ostream* os = &out;
  if (!out_path.empty() && out_path != "-") {
    file_out.open(out_path, std::ios::binary | std::ios::trunc);
    if (!file_out) throw std::runtime_error(out_path + ": cannot create: " + std::strerror(errno));
    os = &file_out;
  }

  *os << "log_time_ns,publish_time_ns";
  for (const std::string& column : layout.columns()) *os << ',' << idl::csv_escape(column);
  *os << '\n';

  std::vector<std::string> cells;
  std::uint64_t index = 0;
  const std::set<std::uint16_t> wanted = {channel->id};
  reader.read_messages(
      [&](const mcap::MessageView& m) {
        try {
          layout.row(idl::decode_cdr(*root, m.data, m.size), cells);
        } catch (const idl::CdrError& e) {
          throw std::runtime_error(file + ": topic '" + topic + "', message " + std::to_string(index) + " (log time " +
                                   std::to_string(m.log_time) + " ns): " + e.what());
        }
        *os << m.log_time << ',' << m.publish_time;
        for (const std::string& cell : cells) *os << ',' << idl::csv_escape(cell);
        *os << '\n';
        ++index;
      },
      &wanted);
  os->flush();
  if (!*os) throw std::runtime_error((out_path.empty() ? std::string("standard output") : out_path) + ": write failed");
  return 0;
}

}  // namespace hyq::trace
