#pragma once
// The hyq_trace subcommands. Each returns the process exit code; errors
// are thrown (hyq::mcap::Error, hyq::idl::IdlError, ...) and reported by main.
#include <ostream>
#include <string>

namespace hyq::trace {

// hyq_trace info FILE [--json]
int run_info(const std::string& file, bool json, std::ostream& out);

// hyq_trace csv FILE TOPIC [-o OUT]; out_path "" or "-" = `out`.
int run_csv(const std::string& file, const std::string& topic, const std::string& out_path, std::ostream& out);

// hyq_trace recover FILE [-o OUT] [--force]: a complete MCAP file of every
// complete record of an unfinished one (a killed recorder's FILE.part);
// OUT defaults to FILE without ".part" (else FILE.recovered.mcap).
int run_recover(const std::string& file, const std::string& out_path, bool force, std::ostream& out);
std::string recovered_path(const std::string& file);

}  // namespace hyq::trace
