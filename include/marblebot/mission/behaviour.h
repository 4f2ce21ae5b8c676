#pragma once
// What decides the robot's command: the mission, the reactive wander, the fuzzy wander, an
// open-loop script, or a learning agent's actions (the Python Env). The episode
// (runner/episode.h) calls a behaviour once per tick, after localization and vision, with what
// the robot perceives; it never sees ground truth (DESIGN.md, the one rule).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "marblebot/core/belief.h"
#include "marblebot/core/pose.h"
#include "marblebot/core/sensors.h"

namespace marblebot {

class MarbleMap;
struct MarbleDetection;

/// What the robot stack knows at the end of a tick.
struct Perception {
  std::uint64_t tick = 0;                     ///< ticks simulated so far (1 after the first)
  double t_s = 0.0;                           ///< sim time (s)
  PoseBelief belief;                          ///< the localization's estimate now
  const OdometryReading* odometry = nullptr;  ///< this tick's wheel odometry
  const LaserScan* scan = nullptr;            ///< this tick's scan; null when none was due
  const MarbleMap* marbles = nullptr;         ///< the robot's marble map; null without vision
};

class Behaviour {
 public:
  virtual ~Behaviour() = default;

  /// The command for the first tick (before anything was perceived).
  virtual VelocityCommand initialCommand() const { return {}; }
  /// The collector switch fired: a marble was picked up (the sensor gives no identity).
  virtual void collectorTriggered(const Perception& /*now*/) {}
  /// Whether a camera frame is wanted at t_s (the behaviour sets where the camera time goes).
  virtual bool wantsFrame(double /*t_s*/) const { return false; }
  /// Whether a frame taken from this belief may go into the marble map.
  virtual bool trustsPose(const PoseBelief& /*belief*/) const { return true; }
  /// A camera frame was taken; `kept`: the detections vision added to the marble map (empty
  /// when none, or when the pose was not trusted).
  virtual void frameTaken(const Perception& /*now*/, const std::vector<MarbleDetection>& /*kept*/) {
  }
  /// The command from the next tick on; nullopt keeps the current one.
  virtual std::optional<VelocityCommand> decide(const Perception& now) = 0;
  /// True when the behaviour has nothing left to do (the episode then ends).
  virtual bool finished() const { return false; }
  /// The episode's exit_reason when finished() ended it.
  virtual std::string finishReason() const { return "behaviour_done"; }
  /// The time limit (sim s) the behaviour needs when the run leaves it to the behaviour
  /// (sim.duration_s 0); nullopt: kDefaultTimeLimitS.
  virtual std::optional<double> timeLimitS() const { return std::nullopt; }
  /// For the live view: the path being followed (world m), and a word on what it is doing.
  virtual const std::vector<Point2>* currentPath() const { return nullptr; }
  virtual std::string statusText() const { return {}; }
};

}  // namespace marblebot
