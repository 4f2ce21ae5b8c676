#pragma once
// The subcommands of marblebot, each registered on the CLI11 app and run after parsing.
#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "subcommand.h"

namespace marblebot::app {

/// Options of `marblebot run`.
struct RunOptions {
  std::string config_path;
  std::string map_path = "maps/bigworld.yaml";
  std::string start;
  std::optional<unsigned long long> seed;
  std::optional<double> duration_s;
  std::optional<int> marbles;
  std::string out_dir = "out";
  std::string localization = "pf";
  std::string route = "tsp";
  std::string planner = "ompl";
  std::string avoidance = "fuzzy";
  std::string vision = "on";
  std::string collect = "on";
  bool video = false;
  bool gui = false;
  std::string carmen_log;
  bool quiet = false;
  bool print_config = false;
  std::vector<std::string> overrides;
};

int runCommand(const RunOptions& options);

/// Every subcommand, registered on the app.
class Commands {
 public:
  explicit Commands(CLI::App& app);
  /// Runs the subcommand the user chose; returns the exit code.
  int runSelected();

 private:
  std::vector<Subcommand> subcommands_;
};

}  // namespace marblebot::app
