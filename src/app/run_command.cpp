// `marblebot run`: validate everything first (no output folder is touched on bad input), then
// run the tick loop and write the outputs.
#include <atomic>
#include <charconv>
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "commands.h"
#include "localization_case_run.h"
#include "marblebot/core/error.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/report/run_video.h"
#include "marblebot/runner/run.h"
#include "stop_signal.h"

namespace marblebot::app {
namespace {

// --gui needs a display: without one, a clear error before anything runs (OpenCV's Qt
// backend would abort the process).
void checkGui(const RunOptions& o) {
  std::string why_not;
  if (o.gui && !displayAvailable(why_not))
    throw InputError("--gui: " + why_not + "; use --video to record the same view to video.mp4");
}

// The avoidance rule base named in the config, resolved against the data directory.
void resolveRulesFile(Config& config) {
  config.avoidance.rules_file = resolveDataPath(config.avoidance.rules_file);
}

// Shortest text that reads back as the same double (std::to_string keeps only 6 decimals).
std::string exactText(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

// --marbles-known as the config value it sets (so the recorded command keeps option-value pairs).
const char* const kMarblesKnown = "mission.marbles_known=true";

std::vector<std::string> configOverrides(const RunOptions& o) {
  std::vector<std::string> overrides = o.overrides;
  if (o.seed) overrides.push_back("sim.seed=" + std::to_string(*o.seed));
  if (o.duration_s) overrides.push_back("sim.duration_s=" + exactText(*o.duration_s));
  if (o.marbles) overrides.push_back("marbles.count=" + std::to_string(*o.marbles));
  if (o.marbles_known) overrides.push_back(kMarblesKnown);
  if (!o.world.empty()) overrides.push_back("world.profile=" + o.world);
  return overrides;
}

// Where a mode differs from run's default, as the option that selects it.
void addModuleOptions(const RunOptions& o, std::vector<std::string>& args) {
  const RunOptions defaults;
  const std::pair<const char*, std::pair<const std::string*, const std::string*>> modes[] = {
      {"--localization", {&o.localization, &defaults.localization}},
      {"--route", {&o.route, &defaults.route}},
      {"--planner", {&o.planner, &defaults.planner}},
      {"--avoidance", {&o.avoidance, &defaults.avoidance}},
      {"--vision", {&o.vision, &defaults.vision}},
      {"--collect", {&o.collect, &defaults.collect}}};
  for (const auto& [flag, values] : modes)
    if (*values.first != *values.second) args.insert(args.end(), {flag, *values.first});
}

}  // namespace

std::vector<std::string> runCommandLine(const RunOptions& o, const Config& config) {
  std::vector<std::string> args{"marblebot", "run", "--map", o.map_path};
  if (!o.config_path.empty()) args.insert(args.end(), {"--config", o.config_path});
  args.insert(args.end(), {"--seed", std::to_string(config.sim.seed), "--duration",
                           exactText(config.sim.duration_s), "--marbles",
                           std::to_string(config.marbles.count)});
  if (!o.start.empty()) args.insert(args.end(), {"--start", o.start});
  addModuleOptions(o, args);
  if (o.video) args.push_back("--video");
  if (!o.carmen_log.empty()) args.insert(args.end(), {"--carmen-log", o.carmen_log});
  if (!o.localization_case.empty())
    args.insert(args.end(), {"--localization-case", o.localization_case});
  if (o.kidnap_at_s) args.insert(args.end(), {"--kidnap-at", exactText(*o.kidnap_at_s)});
  for (const std::string& assignment : o.overrides) args.insert(args.end(), {"--set", assignment});
  if (o.marbles_known) args.insert(args.end(), {"--set", kMarblesKnown});
  if (!o.world.empty()) args.insert(args.end(), {"--world", o.world});
  return args;
}

PreparedRun prepareRun(const RunOptions& o) {
  checkLocalizationCase(o);
  PreparedRun run;
  run.config = loadConfig(resolveDataPath(o.config_path), configOverrides(o));
  run.map = loadMapForConfig(o.map_path, run.config);
  run.field = DistanceField(run.map.grid);
  const DistanceField& field = run.field;
  checkMapFitsRobot(run.map, field, run.config.robot.radius_m);
  checkMemoryBudget(run.config, run.map);
  std::optional<Pose2> requested_start;
  if (!o.start.empty()) requested_start = parsePose(o.start, "--start");
  run.start = chooseStartPose(requested_start, run.map, field, run.config.robot.radius_m);
  run.start = localizationCaseStartFor(o, run);
  run.command = runCommandLine(o, run.config);
  return run;
}

int runCommand(const RunOptions& o) {
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  if (!o.print_config) checkGui(o);
  if (o.print_config) {
    std::cout << configToYaml(loadConfig(resolveDataPath(o.config_path), configOverrides(o)));
    return 0;
  }
  const PreparedRun prepared = prepareRun(o);
  const LoadedMap& map = prepared.map;
  RunRequest request;
  request.config = prepared.config;
  request.start = prepared.start;
  request.command = prepared.command;
  request.map = &map;
  request.field = &prepared.field;
  request.out_dir = o.out_dir;
  request.localization = o.localization == "truth" ? LocalizationMode::kTruth
                         : o.localization == "pf"  ? LocalizationMode::kParticleFilter
                                                   : LocalizationMode::kOdometry;
  request.carmen_log_path = o.carmen_log;
  request.behaviour.mission = o.route != "none";
  if (request.behaviour.mission) request.behaviour.options.route = parseRouteMode(o.route);
  request.behaviour.options.ompl = o.planner == "ompl";
  request.behaviour.options.avoidance = o.avoidance == "fuzzy";
  request.behaviour.options.vision = o.vision == "on";
  request.behaviour.options.collect = o.collect == "on";
  if (request.behaviour.options.avoidance) resolveRulesFile(request.config);
  if (o.video) request.video_path = "video.mp4";
  request.gui = o.gui;
  request.modules = {{"localization", o.localization},
                     {"route", o.route},
                     {"planner", o.planner},
                     {"avoidance", o.avoidance},
                     {"vision", o.vision},
                     {"collect", o.collect},
                     {"behaviour", request.behaviour.mission ? "mission" : "wander (no route)"}};
  request.show_progress = !o.quiet && stderrIsTerminal();
  request.stop_requested = installStopHandlers();
  const LocalizationCaseHandle localization_case = attachLocalizationCase(o, prepared, request);

  const RunOutcome outcome = runMission(request);
  if (!o.quiet) {
    const RunSummary& s = outcome.summary;
    std::cerr << "marblebot: " << (outcome.completed ? "finished" : "stopped") << " ("
              << outcome.exit_reason << ") after " << s.sim_time_s << " sim s at "
              << static_cast<long>(s.real_time_factor) << "x real time: " << s.collisions
              << " collisions, " << s.marbles_collected << "/" << s.marbles_total
              << " marbles collected; outputs in " << o.out_dir << "/\n";
  }
  return outcome.completed ? 0 : 1;
}

void addRunOptions(CLI::App* run, RunOptions& o) {
  run->add_option("--config", o.config_path,
                  "YAML config over the built-in defaults (config/default.yaml lists every key)");
  run->add_option("--map", o.map_path, "Map: ROS map_server YAML or PNG")->capture_default_str();
  run->add_option("--start", o.start,
                  "Start pose x,y[,theta] in m, m, rad (default: the map's start, else the most "
                  "open free place)");
  run->add_option("--seed", o.seed, "Run seed (sim.seed)");  // checked by addSeedChecks
  run->add_option(
      "--duration", o.duration_s,
      "Time limit in sim seconds (sim.duration_s; 0: the mission's own, from its route)");
  run->add_option("--marbles", o.marbles, "Number of marbles (marbles.count)");
  run->add_flag("--marbles-known", o.marbles_known,
                "Tell the robot how many marbles there are: the mission ends when all are "
                "collected (mission.marbles_known)");
  run->add_option("--world", o.world,
                  "clean (the world is the map: the default) | realistic (unmapped boxes, moved "
                  "furniture, closed doors, people, lidar and camera faults: the world section "
                  "of the config; world.profile)")
      ->check(CLI::IsMember({"clean", "realistic"}));
  run->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  run->add_option("--localization", o.localization,
                  "pf (particle filter) | odom (wheel odometry) | truth (ground truth, for "
                  "comparison)")
      ->check(CLI::IsMember({"pf", "odom", "truth"}))
      ->capture_default_str();
  run->add_option("--route", o.route,
                  "tsp (shortest tour) | greedy (seed 2.2) | qlearn (Q-learned order of room "
                  "groups) | none (no mission: reactive wander)")
      ->check(CLI::IsMember({"tsp", "greedy", "qlearn", "none"}))
      ->capture_default_str();
  run->add_option("--planner", o.planner,
                  "ompl (RRT-Connect, simplified) | straight (straight segments, followed even "
                  "when blocked)")
      ->check(CLI::IsMember({"ompl", "straight"}))
      ->capture_default_str();
  run->add_option("--avoidance", o.avoidance,
                  "fuzzy (fuzzylite rules shape the command near unexpected obstacles) | off")
      ->check(CLI::IsMember({"fuzzy", "off"}))
      ->capture_default_str();
  run->add_option("--vision", o.vision,
                  "on (camera + Hough detection -> marble map) | off (no mapping: only marbles "
                  "touched by chance count)")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  run->add_option("--collect", o.collect,
                  "on (drive to each mapped marble) | off (map only; touching still collects)")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  run->add_flag("--video", o.video,
                "Write video.mp4: map view and camera view, a frame every "
                "mission.video_frame_interval_s sim seconds");
  run->add_flag("--gui", o.gui, "Show the same view live in a window (needs a display)");
  run->add_option("--carmen-log", o.carmen_log,
                  "Also write odometry and scans as a CARMEN log (ROBOTLASER1 lines) to FILE");
  run->add_flag("--quiet", o.quiet, "No progress or closing message");
  run->add_flag("--print-config", o.print_config,
                "Print the config in force (defaults + --config + --set) as YAML and exit");
  run->add_option("--set", o.overrides, "Any config value: section.key=value (repeatable)");
  run->add_option("--localization-case", o.localization_case,
                  "A case of eval localization as a run (with --route none --localization pf): "
                  "tracking | global (random start, filter not told) | kidnapped | soak; also "
                  "writes localization.json")
      ->check(CLI::IsMember({"tracking", "global", "kidnapped", "soak"}));
  run->add_option("--kidnap-at", o.kidnap_at_s,
                  "With --localization-case kidnapped: sim second of the kidnapping [120]")
      ->check(CLI::Range(1.0, 1e6));
}

RunOptions parseRunArguments(const std::vector<std::string>& args) {
  CLI::App parser{"marblebot run"};
  RunOptions o;
  addRunOptions(&parser, o);
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    parser.parse(reversed);
  } catch (const CLI::ParseError& e) {
    throw InputError(std::string(e.what()));
  }
  return o;
}

Subcommand addRunCommand(CLI::App& app) {
  CLI::App* run = app.add_subcommand("run", "Run the mission on a map and write its outputs");
  auto options = std::make_shared<RunOptions>();
  addRunOptions(run, *options);
  return {run, [options] { return runCommand(*options); }};
}

}  // namespace marblebot::app
