#pragma once
// The subcommands of marblebot, each registered on the CLI11 app and run after parsing.
#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"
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
  bool marbles_known = false;  ///< --marbles-known: mission.marbles_known=true
  std::string world;           ///< --world clean|realistic: world.profile (empty: the config's)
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
  std::string localization_case;      ///< "" or tracking | global | kidnapped | soak
  std::optional<double> kidnap_at_s;  ///< kidnapped: sim second of the kidnapping [120]
};

int runCommand(const RunOptions& options);

/// A run's inputs, loaded and checked as `run` checks them before it touches --out.
struct PreparedRun {
  Config config;
  LoadedMap map;
  DistanceField field;  ///< of map.grid, made once for the checks and the mission
  Pose2 start;
  std::vector<std::string> command;  ///< runCommandLine of the options
};
/// Loads the config (defaults, --config, --set, --seed, ...), the map and the start pose;
/// throws InputError naming the file, key or value.
PreparedRun prepareRun(const RunOptions& options);
/// The argument list that remakes the run alone ("marblebot", "run", ...): the map, the
/// config file, seed, duration and marbles in force, the start, every module mode that is not
/// the default, --video, --carmen-log and every --set in order. Not --out, --quiet or --gui,
/// which change where and how a run is shown, not what it does.
std::vector<std::string> runCommandLine(const RunOptions& options, const Config& config);
/// `run`'s options from its arguments (after "run"), parsed as the command line parses them;
/// throws InputError on a usage error.
RunOptions parseRunArguments(const std::vector<std::string>& args);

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
