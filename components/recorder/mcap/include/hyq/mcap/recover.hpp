#pragma once
// Recovery of an MCAP file that was never finished: the PATH.part of a
// recorder that was killed, or a file cut short. Every complete record from
// the start of the data section on is kept (a Chunk only whole and with a
// matching CRC); the scan stops at the first incomplete or damaged record,
// and what it read is written to a new, complete MCAP file.
#include <cstdint>
#include <string>

namespace hyq::mcap {

struct RecoveryReport {
  std::uint64_t file_size = 0;
  std::uint64_t bytes_used = 0;  ///< the file's prefix whose records were all complete
  std::uint64_t messages = 0;
  std::uint64_t chunks = 0;
  std::uint64_t channels = 0;
  std::uint64_t messages_without_channel = 0;  ///< left out: their Channel record was lost
  std::uint64_t first_log_time = 0, last_log_time = 0;
  bool complete = false;   ///< the data section ended with its Data End record: nothing was lost
  std::string stopped_at;  ///< why the scan ended before the end of the file ("" if it did not)
};

/// Reads `path` and writes the messages of its complete records to
/// `out_path` (as out_path.part, renamed when done). Throws Error naming the
/// file if it is not an MCAP file at all (bad magic, no complete Header).
RecoveryReport recover(const std::string& path, const std::string& out_path);

}  // namespace hyq::mcap
