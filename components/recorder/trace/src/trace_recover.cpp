#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "hyq/mcap/recover.hpp"
#include "hyq/mcap/types.hpp"

namespace hyq::trace {

std::string recovered_path(const std::string& file) {
  const std::string part = ".part";
  if (file.size() > part.size() && file.compare(file.size() - part.size(), part.size(), part) == 0)
    return file.substr(0, file.size() - part.size());
  return file + ".recovered.mcap";
}

int run_recover(const std::string& file, const std::string& out_path, bool force, std::ostream& out) {
  const std::string target = out_path.empty() ? recovered_path(file) : out_path;
  if (!force && std::filesystem::exists(target)) throw mcap::Error(target + ": exists (--force replaces it)");
  const mcap::RecoveryReport r = mcap::recover(file, target);
  char line[256];
  std::snprintf(line, sizeof line, "%s: %llu messages on %llu channels in %llu chunks, log time %.3f .. %.3f s\n",
                target.c_str(), static_cast<unsigned long long>(r.messages),
                static_cast<unsigned long long>(r.channels), static_cast<unsigned long long>(r.chunks),
                static_cast<double>(r.first_log_time) * 1e-9, static_cast<double>(r.last_log_time) * 1e-9);
  out << line;
  std::snprintf(line, sizeof line, "read %llu of %llu bytes (%.1f %%)", static_cast<unsigned long long>(r.bytes_used),
                static_cast<unsigned long long>(r.file_size),
                r.file_size ? 100.0 * static_cast<double>(r.bytes_used) / static_cast<double>(r.file_size) : 100.0);
  out << line;
  if (r.complete)
    out << ": the file was complete, nothing was lost\n";
  else
    out << "; the rest is lost, from " << r.stopped_at << "\n";
  if (r.messages_without_channel > 0)
    out << r.messages_without_channel << " messages left out: their channel's record was lost\n";
  return 0;
}

}  // namespace hyq::trace
