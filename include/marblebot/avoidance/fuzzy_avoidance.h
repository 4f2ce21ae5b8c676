#pragma once
// Fuzzy obstacle avoidance (seed section 5; rule bases in config/*.fll, read with fuzzylite
// 6.0's FLL importer; fuzzy control after Passino & Yurkovich, Fuzzy Control, ch. 2).
// Inputs: the three lidar sectors (lidar_sectors.h) and, if the rule base has it, the goal's
// bearing; outputs mSpeed (fraction of the robot's top speed) and mSteer (0.5 straight, below
// left, above right: the seed's convention), turned into a VelocityCommand (CCW positive).
// Around the engine, one small state: when the centre is closer than escape_enter_m the robot
// turns in place towards the side that was more open when it began, until the centre is
// clearer than escape_exit_m (corners and dead ends). No fuzzylite types in this header.
#include <memory>
#include <optional>
#include <string>

#include "marblebot/avoidance/lidar_sectors.h"
#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"
#include "marblebot/core/sensors.h"

namespace marblebot {

/// The engine's raw outputs for one set of inputs.
struct FuzzyOutputs {
  double speed_fraction = 0.0;  ///< mSpeed
  double steer = 0.5;           ///< mSteer, 0.5 straight, < 0.5 left
  bool defaulted = false;       ///< no rule fired for an output (fuzzylite returned NaN)
};

/// One loaded rule base. Build on one thread (fuzzylite's factory is process-wide).
class FuzzyRuleBase {
 public:
  /// Loads and checks an FLL file: it must define inputs obstacleLeft, obstacleCenter,
  /// obstacleRight (and optionally goalDirection, rad), outputs mSpeed and mSteer, nothing
  /// else, and every rule block must have a conjunction. Throws InputError naming the file
  /// and carrying fuzzylite's message when it is missing, malformed or does not match.
  explicit FuzzyRuleBase(const std::string& fll_path);
  ~FuzzyRuleBase();
  FuzzyRuleBase(const FuzzyRuleBase&) = delete;
  FuzzyRuleBase& operator=(const FuzzyRuleBase&) = delete;

  /// Runs the engine (engine.process()). goal_direction_rad is ignored if the rule base has
  /// no goalDirection input.
  FuzzyOutputs evaluate(const SectorRanges& sectors, double goal_direction_rad);
  bool hasGoalInput() const;
  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// What the avoidance did in the last call, for reports.
struct AvoidanceStatus {
  SectorRanges sectors;
  FuzzyOutputs outputs;
  bool escaping = false;  ///< turning in place out of a corner or dead end
};

class FuzzyAvoidance {
 public:
  /// Loads config.rules_file as given (the app resolves relative paths). Throws InputError.
  FuzzyAvoidance(const AvoidanceConfig& config, const RobotConfig& robot);

  /// The command for this scan. goal_direction_rad: bearing of the goal in the robot frame
  /// (rad, CCW positive), or none (wander: treated as straight ahead).
  VelocityCommand decide(const LaserScan& scan, std::optional<double> goal_direction_rad = {});
  const AvoidanceStatus& status() const { return status_; }

 private:
  AvoidanceConfig config_;
  RobotConfig robot_;
  std::shared_ptr<FuzzyRuleBase> rules_;
  AvoidanceStatus status_;
  int escape_direction_ = 0;  ///< +1 turning left, -1 right, 0 not escaping
};

}  // namespace marblebot
