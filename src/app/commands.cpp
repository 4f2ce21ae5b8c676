#include "commands.h"

#include <charconv>

#include "marblebot/core/error.h"

namespace marblebot::app {

Commands::Commands(CLI::App& app) {
  addRun(app);
  addNotYetBuilt(app, "rooms", "Decomposition, nodes, coverage and route for a map", "#3");
  addNotYetBuilt(app, "openloop", "Run a script of timed commands: commanded vs achieved", "#4");
  addNotYetBuilt(app, "wander", "Fuzzy obstacle avoidance alone, no goal", "#4");
  addNotYetBuilt(app, "qlearn", "Train and evaluate Q-learning on a road map", "#6");
  addNotYetBuilt(app, "camera", "Render one camera frame with marble projections", "#7");
  addNotYetBuilt(app, "calibrate", "Calibrate the camera from rendered checkerboards", "#7");
  addNotYetBuilt(app, "eval", "The seed's experiments over seeds: tables, CSV, plots", "#3-#8");
}

void Commands::addRun(CLI::App& app) {
  CLI::App* run = app.add_subcommand("run", "Run the mission on a map and write its outputs");
  run_command_ = run;
  RunOptions& o = run_;
  run->add_option("--config", o.config_path,
                  "YAML config over the built-in defaults (config/default.yaml lists every key)");
  run->add_option("--map", o.map_path, "Map: ROS map_server YAML or PNG")->capture_default_str();
  run->add_option("--start", o.start,
                  "Start pose x,y[,theta] in m, m, rad (default: the map's start, else the most "
                  "open free place)");
  // CLI11 converts "-1" to 2^64-1 and saturates values above it: accept only what fits.
  const CLI::Validator seed_check(
      [](std::string& text) -> std::string {
        unsigned long long value = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, error] = std::from_chars(text.data(), end, value);
        if (error != std::errc() || ptr != end)
          return "'" + text + "' is not an integer in [0, 18446744073709551615]";
        return {};
      },
      "");
  run->add_option("--seed", o.seed, "Run seed (sim.seed)")->check(seed_check);
  run->add_option("--duration", o.duration_s, "Time limit in sim seconds (sim.duration_s)");
  run->add_option("--marbles", o.marbles, "Number of marbles (marbles.count)");
  run->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  run->add_option("--localization", o.localization,
                  "pf (particle filter, not built yet) | odom (wheel odometry) | truth (ground "
                  "truth, for comparison)")
      ->check(CLI::IsMember({"pf", "odom", "truth"}))
      ->capture_default_str();
  run->add_option("--route", o.route,
                  "tsp | greedy | qlearn (rooms module, not built yet) | none (wander)")
      ->check(CLI::IsMember({"tsp", "greedy", "qlearn", "none"}))
      ->capture_default_str();
  run->add_option("--planner", o.planner, "ompl (not built yet) | straight")
      ->check(CLI::IsMember({"ompl", "straight"}))
      ->capture_default_str();
  run->add_option("--avoidance", o.avoidance, "fuzzy (not built yet) | off")
      ->check(CLI::IsMember({"fuzzy", "off"}))
      ->capture_default_str();
  run->add_option("--vision", o.vision, "on (not built yet) | off")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  run->add_option("--collect", o.collect,
                  "on | off: drive to mapped marbles (touching always collects)")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  run->add_flag("--video", o.video, "Write video.mp4 (not built yet)");
  run->add_flag("--gui", o.gui, "Show the run live in a window (not built yet)");
  run->add_flag("--quiet", o.quiet, "No progress or closing message");
  run->add_flag("--print-config", o.print_config,
                "Print the config in force (defaults + --config + --set) as YAML and exit");
  run->add_option("--set", o.overrides, "Any config value: section.key=value (repeatable)");
}

void Commands::addNotYetBuilt(CLI::App& app, const std::string& name,
                              const std::string& description, const std::string& issue) {
  CLI::App* sub = app.add_subcommand(name, description + " (not built yet)");
  sub->allow_extras();
  pending_.emplace_back(sub, issue);
}

int Commands::runSelected() {
  if (run_command_->parsed()) return runCommand(run_);
  for (const auto& [sub, issue] : pending_)
    if (sub->parsed())
      throw InputError("marblebot " + sub->get_name() + ": not built yet (issue " + issue + ")");
  throw InputError("no subcommand given (see marblebot --help)");
}

}  // namespace marblebot::app
