#pragma once
// The simulator as an environment for an external agent (issue #16): the C++ side of the
// Python module's Env and VectorEnv (src/python). It is built on the Episode (episode.h) with
// an ExternalCommandBehaviour (mission/behaviours.h): the agent's action becomes the robot's
// command, held for env.decision_period_s (whole ticks); reset() rebuilds the episode with a
// new seed, so the marbles, the sensor noise and the odometry errors are drawn afresh.
//
// Timing. reset() runs one tick with the robot standing still, so the first observation holds
// a scan (the lidar fires on the first tick and every 1 / rate_hz after). step() sets the
// command for the next tick (Episode::setNextCommand: the agent decides between ticks) and
// runs ticksPerStep() ticks, fewer when the episode ends inside them. With the defaults (10 ms
// ticks, 10 Hz lidar, 0.1 s period) every step's last tick holds a fresh scan.
//
// Observation (what the robot perceives; never ground truth):
//   lidar      the last scan's ranges (m); a beam with no return reads range_max_m
//   odometry   wheel odometry composed onto the known start: x, y (m), theta (rad)
//   velocity   measured forward speed (m/s) and turn rate (rad/s) of the last tick
//   estimate   the particle filter's pose (localization pf only)
//   camera     the frame rendered at the step's last tick, H x W x 3 RGB (camera only)
//   detections the marbles vision kept from that frame, nearest first: range (m), bearing
//              (rad, CCW from forward), rows of zeros past their count (detections only)
// On a step that ends early (all marbles collected, or a collision with
// env.terminate_on_collision) the camera frame and detections are the previous step's.
//
// Reward: env.marble_reward per marble collected - env.collision_penalty per new collision
// - env.time_penalty_per_s per sim second. Terminated: every marble placed is collected (none
// placed: never), or a collision with env.terminate_on_collision. Truncated: sim time reached
// env.time_limit_s. Ground truth (pose, marbles) is read only through episode().simulator(),
// for evaluation (the Python Env's truth_in_info).
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/runner/episode.h"

namespace marblebot {

class ExternalCommandBehaviour;

/// What an action is: (speed m/s, turn rate rad/s, CCW positive) or the surface speeds of the
/// (left, right) wheels (m/s), converted with the nominal track width.
enum class ActionKind { kVelocity, kWheelSpeeds };

struct AgentEnvSpec {
  const OccupancyGrid* grid = nullptr;  ///< not owned; must outlive the env
  const GlassMask* glass = nullptr;     ///< the map's glass (simulator only); null: none
  Config config;                        ///< sim.seed is the first reset's default seed
  Pose2 start;                          ///< true start pose, known to the robot
  ActionKind action = ActionKind::kVelocity;
  /// kOdometry or kParticleFilter (kTruth would hand ground truth to the agent: InputError).
  LocalizationMode localization = LocalizationMode::kOdometry;
  bool camera = false;      ///< a camera frame per step
  bool detections = false;  ///< vision on every frame (detection, marble map); implies camera
};

/// Caller-owned buffers an observation is written into (null: not wanted). Sizes: lidar
/// beams(); odometry, estimate 3; velocity 2; camera cameraHeight() x cameraWidth() x 3;
/// detections maxDetections() x 2.
struct ObservationBuffers {
  float* lidar = nullptr;
  double* odometry = nullptr;
  double* velocity = nullptr;
  double* estimate = nullptr;
  std::uint8_t* camera = nullptr;
  float* detections = nullptr;
  std::int32_t* detection_count = nullptr;
};

/// What one step did.
struct AgentStepResult {
  double reward = 0.0;
  bool terminated = false;
  bool truncated = false;
  int ticks = 0;       ///< ticks run (ticksPerStep() unless the episode ended inside the step)
  int marbles = 0;     ///< marbles collected in this step
  int collisions = 0;  ///< new collisions in this step
};

class AgentEnv {
 public:
  /// Validates the spec (InputError naming the key or value). No episode until reset().
  explicit AgentEnv(const AgentEnvSpec& spec);
  ~AgentEnv();
  AgentEnv(const AgentEnv&) = delete;
  AgentEnv& operator=(const AgentEnv&) = delete;

  /// A new episode with this run seed (every random stream derives from it), then one tick.
  /// Throws InputError when the marbles do not fit the map.
  void reset(std::uint64_t seed);
  /// Holds the action for one decision period. Throws InputError on a non-finite action, and
  /// RunError before the first reset or after the episode ended (reset first). Actions beyond
  /// actionLow() / actionHigh() are clipped to them.
  AgentStepResult step(const std::array<double, 2>& action);
  /// Writes the current observation into the buffers given.
  void observe(const ObservationBuffers& out) const;

  // ---- sizes and bounds ----
  const AgentEnvSpec& spec() const { return spec_; }
  int beams() const { return spec_.config.lidar.beams; }
  bool hasCamera() const { return spec_.camera || spec_.detections; }
  int cameraWidth() const { return spec_.config.camera.width_px; }
  int cameraHeight() const { return spec_.config.camera.height_px; }
  int maxDetections() const { return spec_.config.env.max_detections; }
  int ticksPerStep() const { return ticks_per_step_; }
  std::array<double, 2> actionLow() const;
  std::array<double, 2> actionHigh() const;

  // ---- the episode now ----
  bool started() const { return episode_ != nullptr; }
  /// The last step ended the episode (terminated or truncated): reset before stepping again.
  bool done() const { return done_; }
  std::uint64_t seed() const { return seed_; }
  double timeS() const;
  std::uint64_t ticks() const;
  int marblesCollected() const { return marbles_collected_; }
  int collisions() const { return collisions_; }
  int marblesPlaced() const;
  /// The episode (null before the first reset); its simulator is ground truth (evaluation).
  const Episode* episode() const { return episode_.get(); }

 private:
  void runTick(AgentStepResult& result);
  VelocityCommand command(const std::array<double, 2>& action) const;

  AgentEnvSpec spec_;
  int ticks_per_step_ = 1;
  std::uint64_t time_limit_ticks_ = 0;
  std::unique_ptr<Episode> episode_;
  ExternalCommandBehaviour* behaviour_ = nullptr;  ///< owned by the episode
  std::vector<double> last_ranges_;
  std::uint64_t seed_ = 0;
  bool done_ = false;
  int marbles_collected_ = 0;
  int collisions_ = 0;
};

}  // namespace marblebot
