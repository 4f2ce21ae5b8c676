// `marblebot eval mission` (issue #8): the whole mission over seeds and maps, with all modules
// on and with each module off or swapped: marbles mapped (within 0.3 m) and collected, their
// position error, collisions, distance, sim time, real-time factor. Each run keeps its own
// outputs under --out/runs/; the table goes to stdout, mission_runs.csv, mission_summary.csv and
// mission.png to --out.
//
// Runs share one process, so OMPL's process-wide random stream (seeded once) continues from
// run to run: a run here may take other (equally valid) paths than the same seed run alone.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "cli_common.h"
#include "marblebot/control/chart.h"
#include "marblebot/core/error.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/runner/run.h"
#include "subcommand.h"

namespace marblebot::app {
namespace {

struct EvalMissionOptions {
  int runs = 10;
  std::vector<std::string> maps = {"maps/bigworld.yaml"};
  std::vector<std::string> variants = {"all"};
  unsigned long long seed = 1;
  std::string config_path;
  std::vector<std::string> overrides;
  std::string out_dir = "out-eval-mission";
  bool quiet = false;
};

// One module setting away from the defaults ("all-on": none).
struct Variant {
  std::string name;
  std::string module;  // "" for all-on
  std::string mode;
};

const std::vector<Variant>& knownVariants() {
  static const std::vector<Variant> kVariants = {
      {"all-on", "", ""},
      {"localization-odom", "localization", "odom"},
      {"localization-truth", "localization", "truth"},
      {"route-greedy", "route", "greedy"},
      {"route-qlearn", "route", "qlearn"},
      {"planner-straight", "planner", "straight"},
      {"avoidance-off", "avoidance", "off"},
      {"vision-off", "vision", "off"},
      {"collect-off", "collect", "off"},
  };
  return kVariants;
}

std::vector<Variant> chosenVariants(const std::vector<std::string>& names) {
  if (names.size() == 1 && names[0] == "all") return knownVariants();
  std::vector<Variant> chosen;
  for (const std::string& name : names) {
    bool found = false;
    for (const Variant& v : knownVariants())
      if (v.name == name) chosen.push_back(v), found = true;
    if (!found) {
      std::string known;
      for (const Variant& v : knownVariants()) known += (known.empty() ? "" : ", ") + v.name;
      throw InputError("--variants '" + name + "': expected all or any of " + known);
    }
  }
  return chosen;
}

struct RunRow {
  std::string map, variant;
  std::uint64_t seed = 0;
  RunSummary s;
};

std::string fmt(double value, int digits = 3) {
  if (!std::isfinite(value)) return "";
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(digits);
  out << value;
  return out.str();
}

std::string stem(const std::string& path) {
  return std::filesystem::path(path).stem().string();
}

RunRequest makeRequest(const Config& base, const LoadedMap& map, const Pose2& start,
                       const Variant& v, std::uint64_t seed, const std::string& out_dir) {
  RunRequest r;
  r.config = base;
  r.config.sim.seed = seed;
  r.config.avoidance.rules_file = resolveDataPath(r.config.avoidance.rules_file);
  r.map = &map;
  r.start = start;
  r.out_dir = out_dir;
  std::map<std::string, std::string> modes{{"localization", "pf"}, {"route", "tsp"},
                                           {"planner", "ompl"},    {"avoidance", "fuzzy"},
                                           {"vision", "on"},       {"collect", "on"}};
  if (!v.module.empty()) modes[v.module] = v.mode;
  r.localization = modes["localization"] == "pf"      ? LocalizationMode::kParticleFilter
                   : modes["localization"] == "truth" ? LocalizationMode::kTruth
                                                      : LocalizationMode::kOdometry;
  r.behaviour.options.route = parseRouteMode(modes["route"]);
  r.behaviour.options.ompl = modes["planner"] == "ompl";
  r.behaviour.options.avoidance = modes["avoidance"] == "fuzzy";
  r.behaviour.options.vision = modes["vision"] == "on";
  r.behaviour.options.collect = modes["collect"] == "on";
  for (const auto& [module, mode] : modes) r.modules.emplace_back(module, mode);
  r.modules.emplace_back("behaviour", "mission");
  return r;
}

struct Aggregate {
  std::string map, variant;
  int runs = 0, completed = 0, mission_complete = 0, collisions = 0, runs_with_collision = 0;
  double marbles = 0, mapped_03 = 0, collected = 0, error_sum = 0;
  int error_runs = 0;
  double distance = 0, sim_time = 0, wall_time = 0, max_sim_time = 0;
};

std::string runsCsvHeader() {
  return "map,variant,seed,completed,exit_reason,sim_time_s,wall_time_s,real_time_factor,"
         "collisions,distance_m,rooms_total,rooms_visited,marbles_total,marbles_mapped,"
         "marbles_mapped_within_0_3m,marbles_false,marbles_collected,position_error_m,"
         "localization_rmse_m\n";
}

std::string runsCsvRow(const RunRow& r) {
  const RunSummary& s = r.s;
  std::ostringstream out;
  out << r.map << ',' << r.variant << ',' << r.seed << ',' << (s.completed ? 1 : 0) << ','
      << s.exit_reason << ',' << fmt(s.sim_time_s, 2) << ',' << fmt(s.wall_time_s, 3) << ','
      << fmt(s.real_time_factor, 1) << ',' << s.collisions << ',' << fmt(s.distance_m, 2) << ','
      << s.rooms_total << ',' << s.rooms_visited << ',' << s.marbles_total << ','
      << s.marbles_mapped << ',' << s.marbles_mapped_within_0_3m << ','
      << (s.marbles_false < 0 ? "" : std::to_string(s.marbles_false)) << ',' << s.marbles_collected
      << ',' << (s.marble_position_error_m < 0 ? "" : fmt(s.marble_position_error_m, 4)) << ','
      << fmt(s.localization.rmse_m, 4) << '\n';
  return out.str();
}

void addToAggregate(Aggregate& g, const RunSummary& s) {
  ++g.runs;
  g.completed += s.completed;
  g.mission_complete += s.exit_reason == "mission_complete";
  g.collisions += s.collisions;
  g.runs_with_collision += s.collisions > 0;
  g.marbles += s.marbles_total;
  g.mapped_03 += s.marbles_mapped_within_0_3m;
  g.collected += s.marbles_collected;
  if (s.marble_position_error_m >= 0) g.error_sum += s.marble_position_error_m, ++g.error_runs;
  g.distance += s.distance_m;
  g.sim_time += s.sim_time_s;
  g.wall_time += s.wall_time_s;
  g.max_sim_time = std::max(g.max_sim_time, s.sim_time_s);
}

void printTable(const std::vector<Aggregate>& table) {
  std::cout << "map        variant              runs  done  mapped<=0.3m  collected  err_m  "
               "collisions  distance_m  sim_s(max)      rtf\n";
  for (const Aggregate& g : table) {
    char line[320];
    std::snprintf(
        line, sizeof line,
        "%-10s %-20s %4d  %4d  %11.1f%%  %8.1f%%  %5s  %10d  %10.0f  %5.0f(%4.0f)  %7.0f\n",
        g.map.c_str(), g.variant.c_str(), g.runs, g.mission_complete,
        100 * g.mapped_03 / std::max(1.0, g.marbles), 100 * g.collected / std::max(1.0, g.marbles),
        g.error_runs ? fmt(g.error_sum / g.error_runs, 3).c_str() : "-", g.collisions,
        g.distance / g.runs, g.sim_time / g.runs, g.max_sim_time,
        g.wall_time > 0 ? g.sim_time / g.wall_time : 0.0);
    std::cout << line;
  }
}

std::string summaryCsv(const std::vector<Aggregate>& table) {
  std::ostringstream out;
  out << "map,variant,runs,completed,mission_complete,marbles,mapped_within_0_3m_share,"
         "collected_share,position_error_m,collisions,runs_with_collision,distance_m_mean,"
         "sim_time_s_mean,sim_time_s_max,real_time_factor\n";
  for (const Aggregate& g : table)
    out << g.map << ',' << g.variant << ',' << g.runs << ',' << g.completed << ','
        << g.mission_complete << ',' << g.marbles << ',' << fmt(g.mapped_03 / g.marbles, 4) << ','
        << fmt(g.collected / g.marbles, 4) << ','
        << (g.error_runs ? fmt(g.error_sum / g.error_runs, 4) : "") << ',' << g.collisions << ','
        << g.runs_with_collision << ',' << fmt(g.distance / g.runs, 2) << ','
        << fmt(g.sim_time / g.runs, 2) << ',' << fmt(g.max_sim_time, 2) << ','
        << fmt(g.wall_time > 0 ? g.sim_time / g.wall_time : 0.0, 1) << '\n';
  return out.str();
}

void writeChart(const std::vector<Aggregate>& table, int runs, const OutputDirectory& out) {
  BarChart chart;
  chart.title = "eval mission: " + std::to_string(runs) + " seeds per map and variant";
  chart.y_label = "share of the marbles / of the runs";
  ChartSeries mapped{"mapped within 0.3 m", {}}, collected{"collected", {}},
      complete{"missions complete", {}}, collided{"runs with collision", {}};
  for (const Aggregate& g : table) {
    chart.categories.push_back(g.map + " " + g.variant);
    mapped.values.push_back(g.mapped_03 / g.marbles);
    collected.values.push_back(g.collected / g.marbles);
    complete.values.push_back(static_cast<double>(g.mission_complete) / g.runs);
    collided.values.push_back(static_cast<double>(g.runs_with_collision) / g.runs);
  }
  chart.series = {mapped, collected, complete, collided};
  chart.reference_line = 0.9;
  writeBarChartPng(chart, out.temporaryPath("mission.png"));
  out.commit("mission.png");
}

int runEvalMission(const EvalMissionOptions& o) {
  if (o.runs < 1 || o.runs > 1000)
    throw InputError("--runs " + std::to_string(o.runs) + ": expected 1 to 1000");
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  const std::vector<Variant> variants = chosenVariants(o.variants);
  const Config config = loadConfig(resolveDataPath(o.config_path), o.overrides);
  struct MapEntry {
    LoadedMap map;
    Pose2 start;
  };
  std::vector<std::unique_ptr<MapEntry>> maps;
  for (const std::string& path : o.maps) {
    auto entry = std::make_unique<MapEntry>();
    entry->map = loadMapForConfig(path, config);
    const DistanceField field(entry->map.grid);
    checkMapFitsRobot(entry->map, field, config.robot.radius_m);
    entry->start = chooseStartPose(std::nullopt, entry->map, field, config.robot.radius_m);
    maps.push_back(std::move(entry));
  }
  const OutputDirectory out(o.out_dir, {"mission_runs.csv", "mission_summary.csv", "mission.png"});
  std::ostringstream runs_csv;
  runs_csv << runsCsvHeader();
  std::vector<Aggregate> table;
  for (std::size_t m = 0; m < maps.size(); ++m) {
    const std::string map_name = stem(o.maps[m]);
    for (const Variant& v : variants) {
      Aggregate g;
      g.map = map_name;
      g.variant = v.name;
      for (int i = 0; i < o.runs; ++i) {
        const std::uint64_t seed = o.seed + static_cast<std::uint64_t>(i);
        const std::string run_dir =
            out.file("runs/" + map_name + "_" + v.name + "_" + std::to_string(seed));
        const RunOutcome outcome =
            runMission(makeRequest(config, maps[m]->map, maps[m]->start, v, seed, run_dir));
        runs_csv << runsCsvRow({map_name, v.name, seed, outcome.summary});
        addToAggregate(g, outcome.summary);
        if (!o.quiet)
          std::cerr << "eval mission: " << map_name << " " << v.name << " seed " << seed << ": "
                    << outcome.summary.marbles_mapped_within_0_3m << "/"
                    << outcome.summary.marbles_total << " mapped, "
                    << outcome.summary.marbles_collected << " collected, "
                    << outcome.summary.collisions << " collisions, "
                    << fmt(outcome.summary.sim_time_s, 0) << " sim s, "
                    << fmt(outcome.summary.real_time_factor, 0) << "x\n";
      }
      table.push_back(g);
    }
  }
  printTable(table);
  out.writeText("mission_runs.csv", runs_csv.str());
  out.writeText("mission_summary.csv", summaryCsv(table));
  writeChart(table, o.runs, out);
  if (!o.quiet) std::cerr << "eval mission: outputs in " << o.out_dir << "/\n";
  return 0;
}

}  // namespace

Subcommand addEvalMissionCommand(CLI::App& eval) {
  CLI::App* cmd = eval.add_subcommand(
      "mission", "The whole mission over seeds and maps, each module on and off (issue #8)");
  auto options = std::make_shared<EvalMissionOptions>();
  EvalMissionOptions& o = *options;
  cmd->add_option("--runs", o.runs, "Seeds per map and variant")->capture_default_str();
  cmd->add_option("--maps", o.maps, "Maps (YAML or PNG), comma separated or repeated")
      ->delimiter(',')
      ->capture_default_str();
  std::string names;
  for (const Variant& v : knownVariants()) names += (names.empty() ? "" : ", ") + v.name;
  cmd->add_option("--variants", o.variants, "all, or any of (comma separated): " + names)
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--seed", o.seed, "Seed of the first run (then +1 per run)")
      ->capture_default_str();
  cmd->add_option("--config", o.config_path, "YAML config over the built-in defaults");
  cmd->add_option("--set", o.overrides, "Any config value: section.key=value (repeatable)");
  cmd->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  cmd->add_flag("--quiet", o.quiet, "No progress lines");
  return {cmd, [options] { return runEvalMission(*options); }};
}

}  // namespace marblebot::app
