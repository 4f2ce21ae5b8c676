#include "marblebot/eval/wander_drive.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/eval/metrics.h"
#include "marblebot/map/raster.h"
#include "marblebot/mission/behaviours.h"
#include "marblebot/runner/episode.h"
#include "marblebot/runner/observers.h"

namespace marblebot::eval {
namespace {

constexpr double kCoverRadiusM = 1.0;  // a free cell this close to the true path is covered
constexpr double kCoverEveryS = 0.1;   // coverage sampling period (sim s)

// Distance, the least clearance and coverage along the true path.
class WanderMetrics final : public TickObserver {
 public:
  WanderMetrics(const OccupancyGrid& grid, const DistanceField& field, const Config& config)
      : field_(field),
        robot_radius_m_(config.robot.radius_m),
        dt_s_(config.sim.dt_s),
        cover_every_(std::max<std::uint64_t>(1, ticksIn(kCoverEveryS, config.sim.dt_s))),
        regions_(findFreeRegions(grid, field, config.robot.radius_m)),
        coverage_(grid, regions_, kCoverRadiusM) {}
  std::string name() const override { return "wander_metrics"; }
  void onTick(Episode& episode, const TickRecord& tick) override {
    const Pose2 truth = episode.simulator().truePose();
    if ((tick.tick - 1) % cover_every_ == 0) coverage_.cover({truth.x, truth.y});
    distance_m += std::abs(episode.simulator().trueVelocity().speed_m_s) * dt_s_;
    min_clearance_m =
        std::min(min_clearance_m, field_.atWorld({truth.x, truth.y}) - robot_radius_m_);
  }
  double coverageShare() const { return coverage_.share(); }
  double distance_m = 0.0;
  double min_clearance_m = std::numeric_limits<double>::infinity();

 private:
  const DistanceField& field_;
  double robot_radius_m_, dt_s_;
  std::uint64_t cover_every_;
  FreeRegions regions_;
  CoverageCounter coverage_;
};

std::string jsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string jsonString(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

void WanderDriveOptions::validate() const {
  if (!(duration_s > 0.0) || duration_s > 1e6)
    throw InputError("--duration " + std::to_string(duration_s) + ": expected in (0, 1e6] s");
  if (behaviour != "fuzzy" && behaviour != "reactive")
    throw InputError("--behaviour " + behaviour + ": expected fuzzy or reactive");
}

struct WanderDrive::Impl {
  Impl(const LoadedMap& map, const DistanceField& field, const Config& config, const Pose2& start,
       const WanderDriveOptions& options)
      : map(map),
        config(config),
        options(options),
        fuzzy(options.behaviour == "fuzzy"),
        episode(makeSpec(start), [this] { return makeBehaviour(); }),
        trajectory(TrajectoryRecorder::everyFor(config.output.trajectory_rate_hz, config.sim.dt_s),
                   TrajectoryRecorder::Layout::kFromFirstTick),
        metrics(map.grid, field, config) {
    episode.addObserver(trajectory);
    episode.addObserver(metrics);
  }
  EpisodeSpec makeSpec(const Pose2& start) const {
    EpisodeSpec spec;
    spec.grid = &map.grid;
    spec.glass = &map.glass;
    spec.config = config;
    spec.start = start;
    spec.max_ticks = ticksIn(options.duration_s, config.sim.dt_s);
    return spec;
  }
  std::unique_ptr<Behaviour> makeBehaviour() {
    if (!fuzzy)
      return std::make_unique<ReactiveWanderBehaviour>(config.wander, config.robot,
                                                       RandomStream(config.sim.seed, "behaviour"));
    auto behaviour = std::make_unique<FuzzyWanderBehaviour>(config.avoidance, config.robot);
    fuzzy_wander = behaviour.get();
    return behaviour;
  }
  double escapingShare() const {
    if (!fuzzy_wander || fuzzy_wander->scans() == 0) return 0.0;
    return double(fuzzy_wander->escapingScans()) / fuzzy_wander->scans();
  }

  const LoadedMap& map;
  Config config;
  WanderDriveOptions options;
  bool fuzzy;
  const FuzzyWanderBehaviour* fuzzy_wander = nullptr;
  Episode episode;
  TrajectoryRecorder trajectory;
  WanderMetrics metrics;
  std::unique_ptr<TrajectoryFiles> files;
  std::unique_ptr<OverviewPath> path;
  std::string exit_reason;
};

WanderDrive::WanderDrive(const LoadedMap& map, const DistanceField& field, const Config& config,
                         const Pose2& start, const WanderDriveOptions& options)
    : impl_(std::make_unique<Impl>(map, field, config, start, options)) {}

WanderDrive::~WanderDrive() = default;

void WanderDrive::streamInto(const OutputDirectory& out) {
  Impl& m = *impl_;
  m.files = std::make_unique<TrajectoryFiles>(out.file("trajectory.csv"));
  m.path = std::make_unique<OverviewPath>(m.map.grid, m.config.output.overview_max_px);
  m.trajectory.streamTo(m.files.get(), m.path.get());
}

std::string WanderDrive::run(const std::atomic<bool>* stop_requested) {
  impl_->exit_reason = impl_->episode.run(stop_requested);
  return impl_->exit_reason;
}

bool WanderDrive::completed() const {
  return impl_->exit_reason != "interrupted";
}

std::vector<std::string> WanderDrive::outputFiles() {
  return {"summary.json", "trajectory.csv", "overview.png", "config.yaml"};
}

void WanderDrive::writeOutputs(const std::string& map_name, const OutputDirectory& out) const {
  const Impl& m = *impl_;
  const Simulator& sim = m.episode.simulator();
  out.writeText("config.yaml", configToYaml(m.config));
  if (m.files)
    m.files->close();
  else
    out.writeText("trajectory.csv", trajectoryCsv(m.trajectory.samples()));
  OverviewContent overview;
  overview.grid = &m.map.grid;
  overview.trajectory = &m.trajectory.samples();
  overview.path = m.path.get();
  const std::vector<MarbleRecord> no_marbles;
  overview.marbles = &no_marbles;
  overview.collisions = &sim.collisionPoints();
  overview.robot_radius_m = m.config.robot.radius_m;
  overview.title = map_name + "  wander " +
                   (m.fuzzy ? m.config.avoidance.rules_file : std::string("reactive")) + "  " +
                   std::to_string(static_cast<long>(m.options.duration_s)) + " s  collisions " +
                   std::to_string(sim.collisionCount());
  writeOverviewPng(overview, m.config.output.overview_max_px, out.file("overview.png"));
  const double mean_speed = m.metrics.distance_m / sim.time();
  std::ostringstream json;
  json << "{\n  \"map\": " << jsonString(map_name)
       << ",\n  \"behaviour\": " << jsonString(m.options.behaviour)
       << ",\n  \"rules_file\": " << jsonString(m.fuzzy ? m.config.avoidance.rules_file : "")
       << ",\n  \"seed\": " << m.config.sim.seed
       << ",\n  \"sim_time_s\": " << jsonNumber(sim.time())
       << ",\n  \"collisions\": " << sim.collisionCount()
       << ",\n  \"distance_m\": " << jsonNumber(m.metrics.distance_m)
       << ",\n  \"mean_speed_m_s\": " << jsonNumber(mean_speed)
       << ",\n  \"min_clearance_m\": " << jsonNumber(m.metrics.min_clearance_m)
       << ",\n  \"coverage_share\": " << jsonNumber(m.metrics.coverageShare())
       << ",\n  \"escaping_share\": " << jsonNumber(m.escapingShare())
       << ",\n  \"completed\": " << (completed() ? "true" : "false")
       << ",\n  \"exit_reason\": " << jsonString(m.exit_reason) << "\n}\n";
  out.writeText("summary.json", json.str());
}

std::string WanderDrive::closingLine(const std::string& out_dir) const {
  const Impl& m = *impl_;
  const Simulator& sim = m.episode.simulator();
  std::ostringstream line;
  line << "marblebot wander: " << sim.time() << " sim s, " << sim.collisionCount()
       << " collisions, mean speed " << m.metrics.distance_m / sim.time() << " m/s, min clearance "
       << m.metrics.min_clearance_m << " m, coverage " << 100.0 * m.metrics.coverageShare()
       << "%; outputs in " << out_dir << "/\n";
  return line.str();
}

}  // namespace marblebot::eval
