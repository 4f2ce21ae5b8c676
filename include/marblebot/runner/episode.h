#pragma once
// The episode: one simulator and one robot stack, advanced one fixed tick at a time (DESIGN.md,
// "One tick"). Every command (run, wander, openloop, each eval, sweeps, the Python Env) drives
// an Episode with its own behaviour and observers; Episode::run holds the project's only tick
// loop. One tick, like Box2D's b2World_Step, is a pipeline of named phases, each timed into
// the profile:
//   simulate   Simulator::step with the command decided last tick: motor dynamics, physics,
//              contacts, the sensors that are due (sim/simulator.h)
//   localize   the pose estimate from odometry and, when due, the scan (particle filter,
//              odometry alone, or ground truth as a comparison)
//   see        the collector switch; a camera frame when the behaviour wants one, rendered
//              from the true pose, then detection and the marble map (vision/marble_vision.h)
//   decide     the behaviour's command from what the robot perceives (mission/behaviour.h)
//   record     the observers: trajectory, metrics, logs, live view, progress
// The robot stack (localization, vision, behaviour) is handed sensor readings only; ground
// truth is read by observers, which are evaluation and reports (DESIGN.md, the one rule).
// An episode holds no process-wide state of its own (OMPL's seed is process-wide: see
// planning/path_planner.h).
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "marblebot/core/belief.h"
#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/mission/behaviour.h"
#include "marblebot/sim/simulator.h"
#include "marblebot/sim/world_changes.h"

namespace marblebot {

class MarbleVision;
class MonteCarloLocalizer;
struct CameraImage;

/// The robot's pose estimate: its particle filter, wheel odometry composed onto the known
/// start, or ground truth (a comparison that reads the simulator; said in summary.json).
enum class LocalizationMode { kParticleFilter, kOdometry, kTruth };
/// "pf" | "odom" | "truth".
const char* localizationModeName(LocalizationMode mode);

struct EpisodeSpec {
  const OccupancyGrid* grid = nullptr;  ///< the map: the world is built from it, the robot knows it
  /// The map's distance field, shared by the world and the robot stack; null: computed here.
  const DistanceField* field = nullptr;
  /// The map's glass (LoadedMap::glass, issue #19), for the simulated world only (the robot's
  /// map has glass as walls); null or empty: none.
  const GlassMask* glass = nullptr;
  Config config;
  Pose2 start;  ///< true start pose; the robot is told it unless global_localization
  LocalizationMode localization = LocalizationMode::kOdometry;
  bool global_localization = false;  ///< pf: start uniform over free space instead of at `start`
  bool vision = false;               ///< camera frames -> detection -> the robot's marble map
  /// Camera frames (when the behaviour wants one) even without vision: rendered and handed to
  /// no detector (the Python Env's camera observation). Implied by `vision`.
  bool camera = false;
  /// Ticks at most (the time limit); 0: config.sim.duration_s / config.sim.dt_s, or when that
  /// is 0 too, the behaviour's own time limit (Behaviour::timeLimitS).
  std::uint64_t max_ticks = 0;
  /// Builds the behaviour on a second thread while the world and the robot stack are built
  /// (a mission's rooms and route are most of the setup). Only for a behaviour factory that may
  /// run off the caller's thread (not one that calls back into Python); the result is the same.
  bool parallel_setup = false;
};

/// Ticks in `duration_s` of sim time at `dt_s` per tick (rounded to the nearest).
std::uint64_t ticksIn(double duration_s, double dt_s);

/// What one tick produced, as the observers see it.
struct TickRecord {
  std::uint64_t tick = 0;            ///< 1 after the first tick
  double t_s = 0.0;                  ///< sim time at the end of the tick
  const StepResult* step = nullptr;  ///< the simulator's readings of this tick
  Pose2 estimate;                    ///< the robot's pose estimate (world)
  Pose2 odometry_world;              ///< raw odometry composed onto the start pose
  PoseBelief belief;
  VelocityCommand command;  ///< what the robot will do next tick
};

class Episode;

/// Watches the ticks of an episode: evaluation and reports (they may read ground truth through
/// Episode::simulator()). Each observer's time is profiled under its name().
class TickObserver {
 public:
  virtual ~TickObserver() = default;
  virtual std::string name() const = 0;
  /// Before the first tick.
  virtual void onStart(Episode& /*episode*/) {}
  virtual void onTick(Episode& episode, const TickRecord& tick) = 0;
  /// After the last tick.
  virtual void onFinish(Episode& /*episode*/) {}
};

/// Wall seconds per phase of the robot-stack side of the tick (the simulator keeps its own).
struct EpisodeProfile {
  double behaviour_setup_s = 0.0;  ///< making the behaviour (the mission plans its route then)
  double localize_s = 0.0;
  double camera_render_s = 0.0;
  double vision_s = 0.0;
  double decide_s = 0.0;
  std::vector<std::pair<std::string, double>> observers_s;  ///< per observer, in order added
};

/// Makes the behaviour once the world and the rest of the robot stack exist.
using BehaviourFactory = std::function<std::unique_ptr<Behaviour>()>;

class Episode {
 public:
  /// Builds the world (marbles placed from the run seed) and the robot stack, then the
  /// behaviour. Throws InputError on bad input (e.g. marbles that do not fit).
  Episode(const EpisodeSpec& spec, const BehaviourFactory& make_behaviour);
  Episode(const EpisodeSpec& spec, std::unique_ptr<Behaviour> behaviour);
  ~Episode();
  Episode(const Episode&) = delete;
  Episode& operator=(const Episode&) = delete;

  /// Observers are called in the order added; not owned (they must outlive the run).
  void addObserver(TickObserver& observer);

  /// The tick loop: ticks until the time limit, the behaviour finishing, or *stop_requested
  /// turning true (checked before each tick). Returns the exit reason: "time_limit",
  /// "interrupted" or the behaviour's finishReason(). Calls the observers' onStart / onFinish.
  std::string run(const std::atomic<bool>* stop_requested = nullptr);
  /// One tick: simulate, localize, see, decide, record.
  const TickRecord& step();
  /// The time limit is reached or the behaviour is finished.
  bool finished() const;
  /// Replaces the command decided in the last tick's decide phase: the next tick simulates
  /// `command`. For a decider outside the tick (the Python Env's agent acts between ticks); the
  /// behaviour decides again from the next tick's decide phase on.
  void setNextCommand(const VelocityCommand& command);

  const EpisodeSpec& spec() const { return spec_; }
  std::uint64_t ticks() const;
  std::uint64_t maxTicks() const { return max_ticks_; }
  /// The time limit in force (sim s): config.sim.duration_s, or the behaviour's own when that
  /// is 0 (EpisodeSpec::max_ticks aside).
  double timeLimitS() const;
  const EpisodeProfile& profile() const { return profile_; }
  /// The last tick's record (the start's before the first tick).
  const TickRecord& lastTick() const { return record_; }

  // ---- the robot stack: what the robot has ----
  Behaviour& behaviour() { return *behaviour_; }
  const Behaviour& behaviour() const { return *behaviour_; }
  const Pose2& estimate() const { return record_.estimate; }
  const PoseBelief& belief() const { return record_.belief; }
  /// The particle filter (localization pf), else null.
  const MonteCarloLocalizer* filter() const;
  /// The particles' poses (empty without the filter).
  std::vector<Pose2> particles() const;
  /// Vision (spec.vision), else null.
  const MarbleVision* vision() const;
  /// The last camera frame rendered (null before the first or without a camera).
  const CameraImage* lastFrame() const;

  // ---- the simulator: ground truth, for evaluation and reports only ----
  const Simulator& simulator() const { return *sim_; }
  /// The realistic world's changes to the map (world.profile realistic), else null.
  const WorldChanges* worldChanges() const { return world_.get(); }
  /// Moves the robot instantly (kidnapping experiments); the robot stack is not told.
  void teleportRobot(const Pose2& pose);

 private:
  void simulate();
  void localize();
  void see();
  void decide();
  void record();
  Perception perception() const;

  struct RobotStack;
  struct CameraFeed;
  EpisodeSpec spec_;
  std::uint64_t max_ticks_ = 0;
  std::unique_ptr<WorldChanges> world_;  ///< realistic profile: the world the simulator builds
  std::unique_ptr<Simulator> sim_;
  std::unique_ptr<CameraFeed> camera_;  ///< the simulator's side: renders the true world
  std::unique_ptr<RobotStack> stack_;
  std::unique_ptr<Behaviour> behaviour_;
  std::vector<TickObserver*> observers_;
  EpisodeProfile profile_;
  StepResult step_;
  TickRecord record_;
  VelocityCommand command_;
};

}  // namespace marblebot
