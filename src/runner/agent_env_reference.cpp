#include "marblebot/runner/agent_env_reference.h"

#include <cmath>
#include <memory>

#include "marblebot/mission/behaviour.h"
#include "marblebot/runner/episode.h"

namespace marblebot {
namespace {

// Decides, after tick t, the command of tick t + 1: the standing start for tick 1, then
// command k for ticks 2 + k n .. 1 + (k + 1) n.
class PlaybackBehaviour final : public Behaviour {
 public:
  PlaybackBehaviour(const std::vector<VelocityCommand>& commands, std::uint64_t ticks_per_step)
      : commands_(commands), ticks_per_step_(ticks_per_step) {}
  std::optional<VelocityCommand> decide(const Perception& now) override {
    const std::uint64_t k = (now.tick - 1) / ticks_per_step_;
    if (k >= commands_.size()) return VelocityCommand{};
    return commands_[k];
  }

 private:
  const std::vector<VelocityCommand>& commands_;
  std::uint64_t ticks_per_step_;
};

}  // namespace

ReferenceRollout referenceRollout(const OccupancyGrid& grid, const Config& config,
                                  const Pose2& start, std::uint64_t seed,
                                  const std::vector<VelocityCommand>& commands) {
  EpisodeSpec spec;
  spec.grid = &grid;
  spec.config = config;
  spec.config.sim.seed = seed;
  spec.start = start;
  const std::uint64_t n = ticksIn(config.env.decision_period_s, config.sim.dt_s);
  spec.max_ticks = 1 + n * commands.size();
  Episode episode(spec, std::make_unique<PlaybackBehaviour>(commands, n));
  ReferenceRollout out;
  std::vector<float> ranges(static_cast<std::size_t>(config.lidar.beams),
                            static_cast<float>(config.lidar.range_max_m));
  int collected = 0;
  while (episode.ticks() < spec.max_ticks) {
    const TickRecord& tick = episode.step();
    collected += static_cast<int>(tick.step->collected_marbles.size());
    if (tick.step->scan)
      for (std::size_t i = 0; i < ranges.size(); ++i) {
        const double r = tick.step->scan->ranges[i];
        ranges[i] = static_cast<float>(std::isfinite(r) ? r : tick.step->scan->range_max_m);
      }
    if ((tick.tick - 1) % n != 0) continue;
    out.lidar.push_back(ranges);
    out.odometry.push_back(tick.odometry_world);
    out.marbles_collected.push_back(collected);
  }
  return out;
}

}  // namespace marblebot
