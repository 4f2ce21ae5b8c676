#pragma once
// The reference the agent env (agent_env.h) is checked against: the same actions played
// through a plain Episode by a behaviour that decides them in its decide phase (the command
// decided after tick t is simulated in tick t + 1), with the env's timing (one standing tick,
// then each action for ticks_per_step ticks). It shares no code with AgentEnv beyond the
// Episode, so the determinism tests (tests/runner/agent_env_test, tests/python) compare two
// independent paths.
#include <cstdint>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"
#include "marblebot/map/occupancy_grid.h"

namespace marblebot {

struct ReferenceRollout {
  /// Per observation (after the standing tick, then after each action): the last scan's
  /// ranges as float (no return: range_max_m), and odometry composed onto the start.
  std::vector<std::vector<float>> lidar;
  std::vector<Pose2> odometry;
  std::vector<int> marbles_collected;  ///< cumulative, per observation
};

/// Plays `commands` (speed m/s, turn rate rad/s), each for config.env.decision_period_s, from
/// `start` with run seed `seed`, odometry localization, no camera.
ReferenceRollout referenceRollout(const OccupancyGrid& grid, const Config& config,
                                  const Pose2& start, std::uint64_t seed,
                                  const std::vector<VelocityCommand>& commands);

}  // namespace marblebot
