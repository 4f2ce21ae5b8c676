// `marblebot eval fuzzy`: journal A7 redone (issue #4). N runs x M sim-minutes of fuzzy
// avoidance alone on each map, for each rule base, from seeded random start poses: collisions,
// minimum and 5th-percentile clearance (distance field at the true pose minus the robot's
// radius), mean speed, time stuck (moved < 0.2 m in the last 10 s), share of the reachable
// free area covered (within 1 m of the true path). Table on stdout, fuzzy_runs.csv,
// fuzzy_summary.csv and fuzzy.png in --out.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>

#include "cli_common.h"
#include "marblebot/avoidance/fuzzy_avoidance.h"
#include "marblebot/control/chart.h"
#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/raster.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/runner/run.h"
#include "marblebot/sim/simulator.h"
#include "subcommand.h"

namespace marblebot::app {
namespace {

constexpr double kStuckWindowS = 10.0;  // issue #4: moved < 0.2 m in 10 s
constexpr double kStuckDistanceM = 0.2;
constexpr double kCoverRadiusM = 1.0;     // a free cell this close to the path counts as covered
constexpr double kSampleS = 0.1;          // stuck / coverage sampling period
constexpr double kStartClearanceM = 0.6;  // random starts at least this far from walls

struct EvalFuzzyOptions {
  int runs = 20;
  double minutes = 10.0;
  std::vector<std::string> maps = {"maps/bigworld.yaml", "maps/smallworld.yaml",
                                   "maps/fixtures/dead_end.yaml", "maps/fixtures/corridor.yaml"};
  std::vector<std::string> rules = {"config/avoidance.fll", "config/avoidance-seed.fll"};
  unsigned long long seed = 1;
  std::string config_path;
  std::vector<std::string> overrides;
  std::string out_dir = "out-eval-fuzzy";
  bool quiet = false;
};

struct RunMetrics {
  int collisions = 0;
  double min_clearance_m = INFINITY;
  std::vector<float> clearances;  // per tick
  double mean_speed_m_s = 0.0;
  double stuck_share = 0.0;
  double coverage_share = 0.0;
  double escaping_share = 0.0;
  Pose2 start;
};

struct Arena {
  std::string name;
  LoadedMap map;
  DistanceField field;
  FreeRegions regions;
  std::vector<std::size_t> start_cells;  // free cells with clearance >= kStartClearanceM
  int reachable_cells = 0;
};

Arena loadArena(const std::string& path, const Config& config) {
  Arena a;
  a.name = path;
  a.map = loadMapForConfig(path, config);
  a.field = DistanceField(a.map.grid);
  checkMapFitsRobot(a.map, a.field, config.robot.radius_m);
  a.regions = findFreeRegions(a.map.grid, a.field, config.robot.radius_m);
  const int cols = a.map.grid.cols();
  for (std::size_t i = 0; i < a.regions.label.size(); ++i) {
    if (a.regions.label[i] != a.regions.largest) continue;
    ++a.reachable_cells;
    const CellIndex c{static_cast<int>(i % cols), static_cast<int>(i / cols)};
    if (a.field.at(c) >= kStartClearanceM) a.start_cells.push_back(i);
  }
  if (a.start_cells.empty())
    throw InputError(path + ": no free place with " + std::to_string(kStartClearanceM) +
                     " m clearance for a random start");
  return a;
}

// Marks the reachable cells within kCoverRadiusM of p; returns how many were new.
int cover(const Arena& a, Point2 p, std::vector<std::uint8_t>& covered) {
  const OccupancyGrid& g = a.map.grid;
  const CellIndex centre = g.worldToCell(p);
  const int r = static_cast<int>(std::ceil(kCoverRadiusM / g.resolution()));
  int added = 0;
  for (int dr = -r; dr <= r; ++dr)
    for (int dc = -r; dc <= r; ++dc) {
      const CellIndex c{centre.col + dc, centre.row + dr};
      if (!g.contains(c) ||
          (dr * dr + dc * dc) * g.resolution() * g.resolution() > kCoverRadiusM * kCoverRadiusM)
        continue;
      const std::size_t i = static_cast<std::size_t>(c.row) * g.cols() + c.col;
      if (a.regions.label[i] != a.regions.largest || covered[i]) continue;
      covered[i] = 1;
      ++added;
    }
  return added;
}

RunMetrics runOnce(const Arena& a, Config config, const std::string& rules_file, int run,
                   double duration_s, unsigned long long base_seed) {
  config.sim.seed = deriveSeed(base_seed, "eval_fuzzy/" + a.name + "/" + std::to_string(run));
  config.marbles.count = 0;  // walls only: the marbles would be collected, not avoided
  config.avoidance.rules_file = rules_file;
  RandomStream random(config.sim.seed, "start");
  const std::size_t cell = a.start_cells[random.uniformIndex(a.start_cells.size())];
  const int cols = a.map.grid.cols();
  const Point2 centre =
      a.map.grid.cellCentre({static_cast<int>(cell % cols), static_cast<int>(cell / cols)});
  RunMetrics m;
  m.start = {centre.x, centre.y, random.uniform(-kPi, kPi)};
  Simulator sim(a.map.grid, config, m.start);
  FuzzyAvoidance avoidance(config.avoidance, config.robot);
  const double dt = config.sim.dt_s;
  const auto ticks = static_cast<std::uint64_t>(std::llround(duration_s / dt));
  const auto sample_every = std::max<std::uint64_t>(1, std::llround(kSampleS / dt));
  const std::size_t window = static_cast<std::size_t>(std::llround(kStuckWindowS / kSampleS));
  std::deque<Point2> recent;
  std::vector<std::uint8_t> covered(a.regions.label.size(), 0);
  int covered_cells = 0;
  std::uint64_t stuck_samples = 0, judged_samples = 0, scans = 0, escaping = 0;
  double distance_m = 0.0;
  VelocityCommand command;
  m.clearances.reserve(ticks);
  for (std::uint64_t k = 0; k < ticks; ++k) {
    const StepResult step = sim.step(command);
    if (step.scan) {
      command = avoidance.decide(*step.scan);
      ++scans;
      escaping += avoidance.status().escaping;
    }
    const Pose2 truth = sim.truePose();
    const Point2 p{truth.x, truth.y};
    distance_m += std::abs(sim.trueVelocity().speed_m_s) * dt;
    const double clearance = a.field.atWorld(p) - config.robot.radius_m;
    m.min_clearance_m = std::min(m.min_clearance_m, clearance);
    m.clearances.push_back(static_cast<float>(clearance));
    if ((k + 1) % sample_every != 0) continue;
    covered_cells += cover(a, p, covered);
    recent.push_back(p);
    if (recent.size() > window + 1) recent.pop_front();
    if (recent.size() == window + 1) {
      ++judged_samples;
      stuck_samples += distance(recent.front(), recent.back()) < kStuckDistanceM;
    }
  }
  m.collisions = sim.collisionCount();
  m.mean_speed_m_s = distance_m / sim.time();
  m.stuck_share = judged_samples ? double(stuck_samples) / judged_samples : 0.0;
  m.coverage_share = a.reachable_cells ? double(covered_cells) / a.reachable_cells : 0.0;
  m.escaping_share = scans ? double(escaping) / scans : 0.0;
  return m;
}

struct Aggregate {
  std::string map, rules;
  int runs = 0, collisions = 0, runs_with_collision = 0;
  double min_clearance = INFINITY, p5_clearance = 0, mean_speed = 0, stuck = 0, max_stuck = 0,
         coverage = 0, escaping = 0;
};

std::string fmt(double v, int decimals = 3) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

std::string shortName(const std::string& path) {
  std::string name = path.substr(path.find_last_of('/') + 1);
  const std::size_t dot = name.find_last_of('.');
  return dot == std::string::npos ? name : name.substr(0, dot);
}

int runEvalFuzzy(const EvalFuzzyOptions& o) {
  if (o.runs < 1 || o.runs > 10000)
    throw InputError("--runs " + std::to_string(o.runs) + ": expected 1..10000");
  if (!(o.minutes > 0.0) || o.minutes > 1000)
    throw InputError("--minutes " + std::to_string(o.minutes) + ": expected in (0, 1000]");
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  const Config config = loadConfig(resolveDataPath(o.config_path), o.overrides);
  std::vector<std::string> rule_files;
  for (const std::string& r : o.rules) {
    rule_files.push_back(resolveDataPath(r));
    AvoidanceConfig check = config.avoidance;
    check.rules_file = rule_files.back();
    FuzzyAvoidance probe(check, config.robot);  // bad files fail before any run
  }
  std::vector<Arena> arenas;
  for (const std::string& m : o.maps) arenas.push_back(loadArena(m, config));
  const OutputDirectory out(o.out_dir, {"fuzzy_summary.csv", "fuzzy_runs.csv", "fuzzy.png"});

  std::ostringstream runs_csv;
  runs_csv << "map,rules,run,start_x,start_y,start_theta,collisions,min_clearance_m,"
              "p5_clearance_m,mean_speed_m_s,stuck_share,coverage_share,escaping_share\n";
  std::vector<Aggregate> table;
  for (const Arena& a : arenas) {
    for (std::size_t r = 0; r < rule_files.size(); ++r) {
      Aggregate g;
      g.map = shortName(a.name);
      g.rules = shortName(o.rules[r]);
      std::vector<float> pooled;
      for (int run = 0; run < o.runs; ++run) {
        const RunMetrics m = runOnce(a, config, rule_files[r], run, o.minutes * 60.0, o.seed);
        std::vector<float> sorted = m.clearances;
        const std::size_t p5_index = sorted.size() / 20;
        std::nth_element(sorted.begin(), sorted.begin() + p5_index, sorted.end());
        runs_csv << g.map << "," << g.rules << "," << run << "," << fmt(m.start.x) << ","
                 << fmt(m.start.y) << "," << fmt(m.start.theta) << "," << m.collisions << ","
                 << fmt(m.min_clearance_m) << "," << fmt(sorted[p5_index]) << ","
                 << fmt(m.mean_speed_m_s) << "," << fmt(m.stuck_share, 4) << ","
                 << fmt(m.coverage_share, 4) << "," << fmt(m.escaping_share, 4) << "\n";
        ++g.runs;
        g.collisions += m.collisions;
        g.runs_with_collision += m.collisions > 0;
        g.min_clearance = std::min(g.min_clearance, m.min_clearance_m);
        g.mean_speed += m.mean_speed_m_s / o.runs;
        g.stuck += m.stuck_share / o.runs;
        g.max_stuck = std::max(g.max_stuck, m.stuck_share);
        g.coverage += m.coverage_share / o.runs;
        g.escaping += m.escaping_share / o.runs;
        pooled.insert(pooled.end(), m.clearances.begin(), m.clearances.end());
      }
      const std::size_t p5 = pooled.size() / 20;
      std::nth_element(pooled.begin(), pooled.begin() + p5, pooled.end());
      g.p5_clearance = pooled[p5];
      table.push_back(g);
      if (!o.quiet) std::cerr << "eval fuzzy: " << g.map << " / " << g.rules << " done\n";
    }
  }
  std::ostringstream summary;
  summary << "map,rules,runs,minutes,collisions,runs_with_collision,min_clearance_m,"
             "p5_clearance_m,mean_speed_m_s,speed_share_of_top,stuck_share_mean,"
             "stuck_share_max,coverage_share,escaping_share\n";
  std::cout << "map          rules            runs  collisions  min_clr_m  p5_clr_m  "
               "speed_m/s  speed/top  stuck%  stuck%max  covered%\n";
  for (const Aggregate& g : table) {
    const double share = g.mean_speed / config.robot.max_speed_m_s;
    summary << g.map << "," << g.rules << "," << g.runs << "," << fmt(o.minutes, 2) << ","
            << g.collisions << "," << g.runs_with_collision << "," << fmt(g.min_clearance) << ","
            << fmt(g.p5_clearance) << "," << fmt(g.mean_speed) << "," << fmt(share) << ","
            << fmt(g.stuck, 4) << "," << fmt(g.max_stuck, 4) << "," << fmt(g.coverage, 4) << ","
            << fmt(g.escaping, 4) << "\n";
    char line[256];
    std::snprintf(line, sizeof line,
                  "%-12s %-16s %4d  %10d  %9.3f  %8.3f  %9.3f  %9.2f  %6.2f  %9.2f  %8.1f\n",
                  g.map.c_str(), g.rules.c_str(), g.runs, g.collisions, g.min_clearance,
                  g.p5_clearance, g.mean_speed, share, 100 * g.stuck, 100 * g.max_stuck,
                  100 * g.coverage);
    std::cout << line;
  }
  out.writeText("fuzzy_runs.csv", runs_csv.str());
  out.writeText("fuzzy_summary.csv", summary.str());
  BarChart chart;
  chart.title = "eval fuzzy: " + std::to_string(o.runs) + " runs x " + fmt(o.minutes, 1) +
                " sim-min per map and rule base";
  chart.y_label = "share (speed: of top speed)";
  ChartSeries speed{"mean speed / top", {}}, stuck{"time stuck", {}}, coverage{"area covered", {}},
      collided{"runs with collision", {}};
  for (const Aggregate& g : table) {
    chart.categories.push_back(g.map + " " + g.rules);
    speed.values.push_back(g.mean_speed / config.robot.max_speed_m_s);
    stuck.values.push_back(g.stuck);
    coverage.values.push_back(g.coverage);
    collided.values.push_back(double(g.runs_with_collision) / g.runs);
  }
  chart.series = {speed, stuck, coverage, collided};
  chart.reference_line = 0.5;
  writeBarChartPng(chart, out.temporaryPath("fuzzy.png"));
  out.commit("fuzzy.png");
  if (!o.quiet) std::cerr << "eval fuzzy: outputs in " << o.out_dir << "/\n";
  return 0;
}

}  // namespace

Subcommand addEvalFuzzyCommand(CLI::App& eval) {
  CLI::App* cmd = eval.add_subcommand("fuzzy", "Fuzzy avoidance rule bases (journal A7)");
  auto options = std::make_shared<EvalFuzzyOptions>();
  EvalFuzzyOptions& o = *options;
  cmd->add_option("--runs", o.runs, "Runs per map and rule base")->capture_default_str();
  cmd->add_option("--minutes", o.minutes, "Sim minutes per run")->capture_default_str();
  cmd->add_option("--maps", o.maps, "Maps (YAML or PNG)")->capture_default_str();
  cmd->add_option("--rules", o.rules, "FLL rule bases")->capture_default_str();
  cmd->add_option("--seed", o.seed, "Base seed of the runs")->capture_default_str();
  cmd->add_option("--config", o.config_path, "YAML config over the built-in defaults");
  cmd->add_option("--set", o.overrides, "Any config value: section.key=value (repeatable)");
  cmd->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  cmd->add_flag("--quiet", o.quiet, "No progress lines");
  return {cmd, [options] { return runEvalFuzzy(*options); }};
}

}  // namespace marblebot::app
