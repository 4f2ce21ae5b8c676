#include "marblebot/eval/fuzzy_experiment.h"

#include "marblebot/eval/interruption.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <sstream>

#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/eval/metrics.h"
#include "marblebot/eval/table.h"
#include "marblebot/mission/behaviours.h"
#include "marblebot/report/charts.h"
#include "marblebot/runner/episode.h"
#include "marblebot/runner/run.h"

namespace marblebot::eval {
namespace {

constexpr double kStuckWindowS = 10.0;  // issue #4: moved < 0.2 m in 10 s
constexpr double kStuckDistanceM = 0.2;
constexpr double kCoverRadiusM = 1.0;     // a free cell this close to the path counts as covered
constexpr double kSampleS = 0.1;          // stuck / coverage sampling period
constexpr double kStartClearanceM = 0.6;  // random starts at least this far from walls

// Per tick: clearance and distance; every kSampleS: coverage and the stuck window.
class FuzzyMetrics final : public TickObserver {
 public:
  FuzzyMetrics(const FuzzyArena& arena, const Config& config, std::uint64_t ticks)
      : arena_(arena),
        robot_radius_m_(config.robot.radius_m),
        dt_s_(config.sim.dt_s),
        sample_every_(std::max<std::uint64_t>(1, std::llround(kSampleS / config.sim.dt_s))),
        coverage_(arena.map.grid, arena.regions, kCoverRadiusM),
        stuck_(static_cast<std::size_t>(std::llround(kStuckWindowS / kSampleS)), kStuckDistanceM) {
    clearances.reserve(ticks);
  }
  std::string name() const override { return "fuzzy_metrics"; }
  void onTick(Episode& episode, const TickRecord& tick) override {
    const Pose2 truth = episode.simulator().truePose();
    const Point2 p{truth.x, truth.y};
    distance_m += std::abs(episode.simulator().trueVelocity().speed_m_s) * dt_s_;
    const double clearance = arena_.field.atWorld(p) - robot_radius_m_;
    min_clearance_m = std::min(min_clearance_m, clearance);
    clearances.push_back(static_cast<float>(clearance));
    if (tick.tick % sample_every_ != 0) return;
    coverage_.cover(p);
    stuck_.add(p);
  }
  double coverageShare() const {
    return arena_.reachable_cells ? double(coverage_.coveredCells()) / arena_.reachable_cells : 0.0;
  }
  double stuckShare() const { return stuck_.share(); }

  double distance_m = 0.0;
  double min_clearance_m = std::numeric_limits<double>::infinity();
  std::vector<float> clearances;

 private:
  const FuzzyArena& arena_;
  double robot_radius_m_, dt_s_;
  std::uint64_t sample_every_;
  CoverageCounter coverage_;
  StuckCounter stuck_;
};

Pose2 randomStart(const FuzzyArena& a, RandomStream& random) {
  const std::size_t cell = a.start_cells[random.uniformIndex(a.start_cells.size())];
  const int cols = a.map.grid.cols();
  const Point2 centre =
      a.map.grid.cellCentre({static_cast<int>(cell % cols), static_cast<int>(cell / cols)});
  return {centre.x, centre.y, random.uniform(-kPi, kPi)};
}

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

void addRun(FuzzyAggregate& g, const FuzzyRun& m, int runs) {
  ++g.runs;
  g.collisions += m.collisions;
  g.runs_with_collision += m.collisions > 0;
  g.min_clearance = std::min(g.min_clearance, m.min_clearance_m);
  g.mean_speed += m.mean_speed_m_s / runs;
  g.stuck += m.stuck_share / runs;
  g.max_stuck = std::max(g.max_stuck, m.stuck_share);
  g.coverage += m.coverage_share / runs;
  g.escaping += m.escaping_share / runs;
}

std::string runRow(const FuzzyAggregate& g, int run, const FuzzyRun& m) {
  std::ostringstream row;
  row << g.map << "," << g.rules << "," << run << "," << fmt(m.start.x) << "," << fmt(m.start.y)
      << "," << fmt(m.start.theta) << "," << m.collisions << "," << fmt(m.min_clearance_m) << ","
      << fmt(nthSmallest(m.clearances, m.clearances.size() / 20)) << "," << fmt(m.mean_speed_m_s)
      << "," << fmt(m.stuck_share, 4) << "," << fmt(m.coverage_share, 4) << ","
      << fmt(m.escaping_share, 4) << "\n";
  return row.str();
}

}  // namespace

void FuzzyExperimentOptions::validate() const {
  if (runs < 1 || runs > 10000)
    throw InputError("--runs " + std::to_string(runs) + ": expected 1..10000");
  if (!(minutes > 0.0) || minutes > 1000)
    throw InputError("--minutes " + std::to_string(minutes) + ": expected in (0, 1000]");
}

FuzzyArena makeFuzzyArena(std::string name, LoadedMap map, const Config& config) {
  FuzzyArena a;
  a.name = std::move(name);
  a.map = std::move(map);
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
    throw InputError(a.name + ": no free place with " + std::to_string(kStartClearanceM) +
                     " m clearance for a random start");
  return a;
}

FuzzyRun runFuzzyOnce(const FuzzyArena& a, Config config, const std::string& rules_file, int run,
                      const FuzzyExperimentOptions& options) {
  config.sim.seed = deriveSeed(options.seed, "eval_fuzzy/" + a.name + "/" + std::to_string(run));
  config.marbles.count = 0;  // walls only: the marbles would be collected, not avoided
  config.avoidance.rules_file = rules_file;
  RandomStream random(config.sim.seed, "start");
  FuzzyRun m;
  m.start = randomStart(a, random);
  EpisodeSpec spec;
  spec.grid = &a.map.grid;
  spec.config = config;
  spec.start = m.start;
  spec.max_ticks = ticksIn(options.minutes * 60.0, config.sim.dt_s);
  auto behaviour = std::make_unique<FuzzyWanderBehaviour>(config.avoidance, config.robot);
  const FuzzyWanderBehaviour& wander = *behaviour;
  Episode episode(spec, std::move(behaviour));
  FuzzyMetrics metrics(a, config, spec.max_ticks);
  episode.addObserver(metrics);
  episode.run(options.stop_requested);
  const Simulator& sim = episode.simulator();
  m.collisions = sim.collisionCount();
  m.min_clearance_m = metrics.min_clearance_m;
  m.clearances = std::move(metrics.clearances);
  m.mean_speed_m_s = metrics.distance_m / sim.time();
  m.stuck_share = metrics.stuckShare();
  m.coverage_share = metrics.coverageShare();
  m.escaping_share = wander.scans() ? double(wander.escapingScans()) / wander.scans() : 0.0;
  return m;
}

FuzzyResults runFuzzyExperiment(const std::vector<FuzzyArena>& arenas,
                                const std::vector<std::string>& rule_names,
                                const std::vector<std::string>& rule_files, const Config& config,
                                const FuzzyExperimentOptions& o,
                                const std::function<void(const FuzzyAggregate&)>& progress) {
  FuzzyResults results;
  std::ostringstream runs_csv;
  runs_csv << "map,rules,run,start_x,start_y,start_theta,collisions,min_clearance_m,"
              "p5_clearance_m,mean_speed_m_s,stuck_share,coverage_share,escaping_share\n";
  for (const FuzzyArena& a : arenas) {
    for (std::size_t r = 0; r < rule_files.size(); ++r) {
      FuzzyAggregate g;
      g.map = shortName(a.name);
      g.rules = shortName(rule_names[r]);
      g.min_clearance = INFINITY;
      std::vector<float> pooled;
      for (int run = 0; run < o.runs; ++run) {
        const FuzzyRun m = runFuzzyOnce(a, config, rule_files[r], run, o);
        if (stopRequested(o.stop_requested)) {
          results.completed = false;
          results.runs_csv = runs_csv.str();
          return results;
        }
        runs_csv << runRow(g, run, m);
        addRun(g, m, o.runs);
        pooled.insert(pooled.end(), m.clearances.begin(), m.clearances.end());
      }
      const std::size_t p5 = pooled.size() / 20;
      g.p5_clearance = nthSmallest(std::move(pooled), p5);
      results.table.push_back(g);
      if (progress) progress(g);
    }
  }
  results.runs_csv = runs_csv.str();
  return results;
}

std::string fuzzySummaryCsv(const std::vector<FuzzyAggregate>& table, double minutes,
                            double max_speed_m_s) {
  std::ostringstream summary;
  summary << "map,rules,runs,minutes,collisions,runs_with_collision,min_clearance_m,"
             "p5_clearance_m,mean_speed_m_s,speed_share_of_top,stuck_share_mean,"
             "stuck_share_max,coverage_share,escaping_share\n";
  for (const FuzzyAggregate& g : table)
    summary << g.map << "," << g.rules << "," << g.runs << "," << fmt(minutes, 2) << ","
            << g.collisions << "," << g.runs_with_collision << "," << fmt(g.min_clearance) << ","
            << fmt(g.p5_clearance) << "," << fmt(g.mean_speed) << ","
            << fmt(g.mean_speed / max_speed_m_s) << "," << fmt(g.stuck, 4) << ","
            << fmt(g.max_stuck, 4) << "," << fmt(g.coverage, 4) << "," << fmt(g.escaping, 4)
            << "\n";
  return summary.str();
}

std::string fuzzyTableText(const std::vector<FuzzyAggregate>& table, double max_speed_m_s) {
  std::string text =
      "map          rules            runs  collisions  min_clr_m  p5_clr_m  "
      "speed_m/s  speed/top  stuck%  stuck%max  covered%\n";
  for (const FuzzyAggregate& g : table) {
    char line[256];
    std::snprintf(line, sizeof line,
                  "%-12s %-16s %4d  %10d  %9.3f  %8.3f  %9.3f  %9.2f  %6.2f  %9.2f  %8.1f\n",
                  g.map.c_str(), g.rules.c_str(), g.runs, g.collisions, g.min_clearance,
                  g.p5_clearance, g.mean_speed, g.mean_speed / max_speed_m_s, 100 * g.stuck,
                  100 * g.max_stuck, 100 * g.coverage);
    text += line;
  }
  return text;
}

std::vector<std::string> fuzzyOutputFiles() {
  return {"fuzzy_summary.csv", "fuzzy_runs.csv", "fuzzy.png"};
}

void writeFuzzyOutputs(const FuzzyResults& results, const FuzzyExperimentOptions& o,
                       double max_speed_m_s, const OutputDirectory& out) {
  out.writeText("fuzzy_runs.csv", results.runs_csv);
  out.writeText("fuzzy_summary.csv", fuzzySummaryCsv(results.table, o.minutes, max_speed_m_s));
  BarChart chart;
  chart.title = "eval fuzzy: " + std::to_string(o.runs) + " runs x " + fmt(o.minutes, 1) +
                " sim-min per map and rule base";
  chart.y_label = "share (speed: of top speed)";
  ChartSeries speed{"mean speed / top", {}}, stuck{"time stuck", {}}, coverage{"area covered", {}},
      collided{"runs with collision", {}};
  for (const FuzzyAggregate& g : results.table) {
    chart.categories.push_back(g.map + " " + g.rules);
    speed.values.push_back(g.mean_speed / max_speed_m_s);
    stuck.values.push_back(g.stuck);
    coverage.values.push_back(g.coverage);
    collided.values.push_back(double(g.runs_with_collision) / g.runs);
  }
  chart.series = {speed, stuck, coverage, collided};
  chart.reference_line = 0.5;
  writeBarChartPng(chart, out.temporaryPath("fuzzy.png"));
  out.commit("fuzzy.png");
}

}  // namespace marblebot::eval
