#include "marblebot/runner/episode.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <optional>

#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/localization/monte_carlo_localizer.h"
#include "marblebot/sim/camera.h"
#include "marblebot/sim/camera_effects.h"
#include "marblebot/vision/marble_vision.h"

namespace marblebot {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Odometry and truth have no spread of their own: odometry cannot know its drift (a fixed small
// spread), truth is exact.
constexpr double kOdometryPositionSdM = 0.05;
constexpr double kOdometryHeadingSdRad = 0.01;

// The robot's pose estimate. `pf` is the robot stack's particle filter, fed odometry every tick
// and each scan; `odom` composes wheel odometry onto the known start; `truth` is the comparison
// that reads ground truth (and says so in summary.json).
class PoseEstimator {
 public:
  PoseEstimator(const EpisodeSpec& spec, const DistanceField& field)
      : mode_(spec.localization), start_(spec.start) {
    if (mode_ != LocalizationMode::kParticleFilter) return;
    const LocalizationConfig& options = spec.config.localization;
    filter_ = std::make_unique<MonteCarloLocalizer>(
        *spec.grid, field, options, deriveSeed(spec.config.sim.seed, "localization"));
    if (spec.global_localization) {
      filter_->initialiseGlobal();
      return;
    }
    const double s = options.initial_stddev_m;
    filter_->initialiseAt(start_, diagonalCovariance(s, s, degToRad(options.initial_stddev_deg)));
  }

  Pose2 update(const StepResult& step, const Simulator& sim) {
    switch (mode_) {
      case LocalizationMode::kTruth:
        return sim.truePose();
      case LocalizationMode::kOdometry:
        return start_.compose(step.odometry.pose);
      case LocalizationMode::kParticleFilter:
        filter_->addOdometry(step.odometry);
        if (step.scan) filter_->addScan(*step.scan);
        return filter_->estimate();
    }
    return start_;
  }

  /// The estimate with its spread: the filter's is that of its dominant cluster at the last
  /// update.
  PoseBelief belief(const Pose2& estimate) const {
    PoseBelief b;
    b.pose = estimate;
    if (!filter_) {
      const bool exact = mode_ == LocalizationMode::kTruth;
      b.position_sd_m = exact ? 0.0 : kOdometryPositionSdM;
      b.heading_sd_rad = exact ? 0.0 : kOdometryHeadingSdRad;
      return b;
    }
    const LocalizationEstimate& e = filter_->lastEstimate();
    b.position_sd_m = std::sqrt(std::max({e.covariance[0], e.covariance[4], 0.0}));
    b.heading_sd_rad = std::sqrt(std::max(e.covariance[8], 0.0));
    b.lost = filter_->status() == LocalizerStatus::kLost;
    return b;
  }

  const MonteCarloLocalizer* filter() const { return filter_.get(); }

 private:
  LocalizationMode mode_;
  Pose2 start_;
  std::unique_ptr<MonteCarloLocalizer> filter_;
};

}  // namespace

const char* localizationModeName(LocalizationMode mode) {
  switch (mode) {
    case LocalizationMode::kParticleFilter:
      return "pf";
    case LocalizationMode::kTruth:
      return "truth";
    case LocalizationMode::kOdometry:
      return "odom";
  }
  return "odom";
}

double Episode::timeLimitS() const {
  if (spec_.config.sim.duration_s > 0.0) return spec_.config.sim.duration_s;
  return behaviour_->timeLimitS().value_or(kDefaultTimeLimitS);
}

std::uint64_t ticksIn(double duration_s, double dt_s) {
  return static_cast<std::uint64_t>(std::llround(duration_s / dt_s));
}

// Camera frames for the robot stack, rendered from the true pose (the simulator's side).
struct Episode::CameraFeed {
  /// `world`: the grid of the true world (the map, or the realistic profile's world);
  /// `changes`: the realistic profile's world (its distractors are drawn), else null; `glass`:
  /// the map's glass, which the camera sees through where the lidar does (transparentGlass).
  CameraFeed(const EpisodeSpec& spec, const OccupancyGrid& world, const WorldChanges* changes,
             const GlassMask& glass)
      : seen_through(seenThrough(world, glass, spec.config.world)),
        renderer(seen_through ? *seen_through : world, spec.config.camera,
                 spec.config.marbles.radius_m),
        noise(spec.config.sim.seed, "camera"),
        noisy(spec.config.camera.noise_stddev > 0),
        effects(CameraEffects::fromWorld(spec.config.world)),
        effects_random(spec.config.sim.seed, "camera-effects") {
    if (changes)
      for (const Distractor& d : changes->distractors) objects.push_back(sceneObjectOf(d));
  }
  const CameraImage& render(const Simulator& sim) {
    const std::vector<SceneObject>& drawn = withPeople(sim.people());
    last = renderer.render(sim.truePose(), sim.marbles(), drawn, noisy ? &noise : nullptr);
    applyCameraEffects(last, effects, sim.trueVelocity().turn_rate_rad_s, effects_random);
    return last;
  }
  // The distractors and (realistic profile) the people where they are at this frame's time:
  // vertical cylinders of a person's height in clothes of no marble's colour.
  static constexpr double kPersonHeightM = 1.7;
  static constexpr std::array<std::uint8_t, 3> kClothesBgr{160, 130, 110};  // blue-grey
  const std::vector<SceneObject>& withPeople(const std::vector<Person>& people) {
    if (people.empty()) return objects;
    frame_objects = objects;
    for (const Person& p : people)
      frame_objects.push_back(
          SceneObject::cylinder(p.position, p.radius_m, kPersonHeightM, kClothesBgr));
    return frame_objects;
  }

  // The world's walls without the glass the camera sees through; nullopt: no such glass.
  static std::optional<OccupancyGrid> seenThrough(const OccupancyGrid& world,
                                                  const GlassMask& glass,
                                                  const WorldConfig& config) {
    const GlassMask clear = transparentGlass(world, glass, config);
    if (clear.empty()) return std::nullopt;
    return withoutGlass(world, clear);
  }
  static SceneObject sceneObjectOf(const Distractor& d) {
    const std::array<std::uint8_t, 3> bgr{d.b, d.g, d.r};
    switch (d.shape) {
      case Distractor::Shape::kBox:
        return SceneObject::box(d.at, d.length_m, d.width_m, d.height_m, d.yaw_rad, bgr);
      case Distractor::Shape::kCylinder:
        return SceneObject::cylinder(d.at, 0.5 * d.length_m, d.height_m, bgr);
      case Distractor::Shape::kSphere:
        break;
    }
    return SceneObject::sphere(d.at, 0.5 * d.length_m, bgr);
  }
  std::optional<OccupancyGrid> seen_through;  ///< the renderer's walls when glass is see-through
  CameraRenderer renderer;                    ///< keeps a reference to its grid
  RandomStream noise;
  bool noisy;
  CameraEffects effects;             ///< all zero in the clean profile: nothing drawn or applied
  RandomStream effects_random;       ///< the realistic camera's own stream
  std::vector<SceneObject> objects;  ///< the world's distractors
  std::vector<SceneObject> frame_objects;  ///< distractors and people of the last frame
  CameraImage last;
};

// What the robot has: its localization and, with a camera, its vision (which keeps the map's
// distance field for its veto on detections).
struct Episode::RobotStack {
  RobotStack(const EpisodeSpec& spec, const DistanceField& map_field)
      : field(map_field), localization(spec, field) {
    if (!spec.vision) return;
    vision =
        std::make_unique<MarbleVision>(*spec.grid, field, spec.config.camera, spec.config.vision);
  }
  DistanceField field;  // shares the map's tables
  PoseEstimator localization;
  std::unique_ptr<MarbleVision> vision;
};

Episode::Episode(const EpisodeSpec& spec, std::unique_ptr<Behaviour> behaviour)
    : Episode(spec, [&behaviour] { return std::move(behaviour); }) {}

Episode::Episode(const EpisodeSpec& spec, const BehaviourFactory& make_behaviour) : spec_(spec) {
  MB_ASSERT(spec_.grid != nullptr, "episode without a map");
  // One distance field for the world and the robot stack (copies share its tables).
  const DistanceField field = spec_.field ? *spec_.field : DistanceField(*spec_.grid);
  spec_.field = nullptr;  // the caller's may not outlive the episode
  auto build_behaviour = [this, &make_behaviour] {
    const auto t0 = Clock::now();
    behaviour_ = make_behaviour();
    profile_.behaviour_setup_s = secondsSince(t0);
  };
  // The simulated world: the map itself, or (realistic profile) the map with the changes the
  // robot is not told of; the robot stack and the behaviour keep the map.
  const OccupancyGrid* world_grid = spec_.grid;
  const GlassMask glass = spec_.glass ? *spec_.glass : GlassMask();
  auto build_world = [&] {
    if (!spec_.config.world.realistic()) {
      sim_ = std::make_unique<Simulator>(*spec_.grid, field, spec_.config, spec_.start, glass);
      return;
    }
    world_ = std::make_unique<WorldChanges>(
        makeRealisticWorld(*spec_.grid, field, spec_.config.world, spec_.config.robot.radius_m,
                           spec_.start, spec_.config.sim.seed));
    world_grid = &world_->grid;
    sim_ = std::make_unique<Simulator>(world_->body_grid, DistanceField(world_->body_grid),
                                       spec_.config, spec_.start, glass);
  };
  if (spec_.parallel_setup) {
    // The three parts read the map and the field and share nothing else. An error of the world
    // or the stack is reported before one of the behaviour's, as when they are built in turn
    // (the future's destructor waits for the behaviour either way).
    std::future<void> behaviour_built = std::async(std::launch::async, build_behaviour);
    build_world();
    stack_ = std::make_unique<RobotStack>(spec_, field);
    behaviour_built.get();
  } else {
    build_world();
    stack_ = std::make_unique<RobotStack>(spec_, field);
    build_behaviour();
  }
  MB_ASSERT(behaviour_ != nullptr, "episode without a behaviour");
  max_ticks_ = spec_.max_ticks > 0 ? spec_.max_ticks : ticksIn(timeLimitS(), spec_.config.sim.dt_s);
  if (spec_.vision || spec_.camera)
    camera_ = std::make_unique<CameraFeed>(spec_, *world_grid, world_.get(), glass);
  record_.estimate = spec_.start;
  record_.odometry_world = spec_.start;
  record_.belief = stack_->localization.belief(spec_.start);
  command_ = behaviour_->initialCommand();
  record_.command = command_;
}

Episode::~Episode() = default;

void Episode::addObserver(TickObserver& observer) {
  observers_.push_back(&observer);
  profile_.observers_s.emplace_back(observer.name(), 0.0);
}

std::string Episode::run(const std::atomic<bool>* stop_requested) {
  for (TickObserver* o : observers_) o->onStart(*this);
  std::string exit_reason = "time_limit";
  while (ticks() < max_ticks_) {
    if (stop_requested && stop_requested->load()) {
      exit_reason = "interrupted";
      break;
    }
    step();
    if (behaviour_->finished()) {
      exit_reason = behaviour_->finishReason();
      break;
    }
  }
  for (TickObserver* o : observers_) o->onFinish(*this);
  return exit_reason;
}

const TickRecord& Episode::step() {
  simulate();
  localize();
  see();
  decide();
  record();
  return record_;
}

bool Episode::finished() const {
  return ticks() >= max_ticks_ || behaviour_->finished();
}

void Episode::setNextCommand(const VelocityCommand& command) {
  command_ = command;
  record_.command = command;
}

std::uint64_t Episode::ticks() const {
  return sim_->ticks();
}

void Episode::simulate() {
  step_ = sim_->step(command_);
  record_.tick = sim_->ticks();
  record_.t_s = step_.time_s;
  record_.step = &step_;
}

void Episode::localize() {
  const auto t0 = Clock::now();
  record_.odometry_world = spec_.start.compose(step_.odometry.pose);
  record_.estimate = stack_->localization.update(step_, *sim_);
  record_.belief = stack_->localization.belief(record_.estimate);
  profile_.localize_s += secondsSince(t0);
}

Perception Episode::perception() const {
  Perception now;
  now.tick = record_.tick;
  now.t_s = record_.t_s;
  now.belief = record_.belief;
  now.odometry = &step_.odometry;
  now.scan = step_.scan ? &*step_.scan : nullptr;
  now.marbles = stack_->vision ? &stack_->vision->map() : nullptr;
  return now;
}

void Episode::see() {
  const Perception now = perception();
  for (std::size_t i = 0; i < step_.collected_marbles.size(); ++i)
    behaviour_->collectorTriggered(now);
  if (!camera_ || !behaviour_->wantsFrame(now.t_s)) return;
  auto t0 = Clock::now();
  const CameraImage& frame = camera_->render(*sim_);
  profile_.camera_render_s += secondsSince(t0);
  if (!stack_->vision) {
    behaviour_->frameTaken(now, {});
    return;
  }
  t0 = Clock::now();
  MarbleVision& vision = *stack_->vision;
  if (behaviour_->trustsPose(now.belief))
    vision.process({frame.bgr.data(), frame.width, frame.height}, now.belief);
  else
    vision.skipFrame();
  behaviour_->frameTaken(now, vision.lastDetections());
  profile_.vision_s += secondsSince(t0);
}

void Episode::decide() {
  const auto t0 = Clock::now();
  if (const std::optional<VelocityCommand> next = behaviour_->decide(perception()))
    command_ = *next;
  record_.command = command_;
  profile_.decide_s += secondsSince(t0);
}

void Episode::record() {
  for (std::size_t i = 0; i < observers_.size(); ++i) {
    const auto t0 = Clock::now();
    observers_[i]->onTick(*this, record_);
    profile_.observers_s[i].second += secondsSince(t0);
  }
}

const MonteCarloLocalizer* Episode::filter() const {
  return stack_->localization.filter();
}

std::vector<Pose2> Episode::particles() const {
  std::vector<Pose2> poses;
  if (const MonteCarloLocalizer* f = filter())
    for (const Particle& p : f->particles()) poses.push_back(p.pose);
  return poses;
}

const MarbleVision* Episode::vision() const {
  return stack_->vision.get();
}

const CameraImage* Episode::lastFrame() const {
  return camera_ && !camera_->last.bgr.empty() ? &camera_->last : nullptr;
}

void Episode::teleportRobot(const Pose2& pose) {
  sim_->teleport(pose);
}

}  // namespace marblebot
