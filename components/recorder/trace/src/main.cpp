// hyq_trace: lists and exports the recorder's MCAP traces, from the trace
// alone (schemas are read from the file). See README.md beside this file and docs/recording.md.
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"List and export hyq MCAP traces"};
  app.name("hyq_trace");
  app.require_subcommand(1);

  std::string file;
  bool json = false;
  CLI::App* info = app.add_subcommand("info", "Topics, types, message counts, rates and time span of a trace");
  info->add_option("FILE", file, "MCAP trace")->required();
  info->add_flag("--json", json, "Print JSON instead of a table");

  std::string topic;
  std::string out_path;
  CLI::App* csv = app.add_subcommand("csv", "Every field of every message of one topic as CSV");
  csv->add_option("FILE", file, "MCAP trace")->required();
  csv->add_option("TOPIC", topic, "Topic to export, e.g. hyq/robot/joint_state")->required();
  csv->add_option("-o,--output", out_path, "Output file (default: standard output)");

  bool force = false;
  CLI::App* recover =
      app.add_subcommand("recover", "A complete trace from an unfinished one (a killed recorder's .part)");
  recover->add_option("FILE", file, "unfinished MCAP file")->required();
  recover->add_option("-o,--output", out_path, "Output file (default: FILE without .part)");
  recover->add_flag("--force", force, "Replace the output file if it exists");

  CLI11_PARSE(app, argc, argv);

  try {
    if (info->parsed()) return hyq::trace::run_info(file, json, std::cout);
    if (recover->parsed()) return hyq::trace::run_recover(file, out_path, force, std::cout);
    return hyq::trace::run_csv(file, topic, out_path, std::cout);
  } catch (const std::exception& e) {
    std::cout.flush();
    std::cerr << "hyq_trace: " << e.what();
    if (!recover->parsed() && file.size() > 5 && file.compare(file.size() - 5, 5, ".part") == 0)
      std::cerr << " (an unfinished trace: `hyq_trace recover " << file << "` writes what it holds)";
    std::cerr << '\n';
    return 1;
  }
}
