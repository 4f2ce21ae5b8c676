#pragma once
// The simulated world: a Box2D world built from the occupancy grid (walls as merged boxes,
// closed at the map border), a differential-drive robot whose wheels are driven by DC motor
// dynamics (integrated with CVODE), a lidar cast against the world, wheel odometry with
// systematic and random error, and marbles that the robot collects by touching them.
//
// The robot stack sees only StepResult (sensor readings). Everything under "ground truth"
// below is for evaluation and reports only (DESIGN.md, the one rule). No Box2D types here.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>
#include "marblebot/sim/simulator_side.h"

#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"
#include "marblebot/core/sensors.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/motor/dc_motor.h"

namespace marblebot {

/// A marble in the world (ground truth).
struct Marble {
  int id = 0;
  Point2 position;  ///< centre on the floor (m)
  bool collected = false;
  double collected_at_s = -1.0;
};

/// A walking person of the realistic world (ground truth; src/sim/people.h): a circle on the
/// floor that the lidar, the camera (a cylinder) and the robot's body meet.
struct Person {
  Point2 position;        ///< centre on the floor (world m)
  Point2 velocity;        ///< over the last tick (world m/s)
  double radius_m = 0.0;  ///< world.person_radius_m
  bool standing = true;   ///< at a place, or waiting for the robot
};

/// What one tick produced for the robot stack.
struct StepResult {
  double time_s = 0.0;            ///< sim time at the end of the tick
  OdometryReading odometry;       ///< every tick
  std::optional<LaserScan> scan;  ///< when the lidar was due this tick
  int new_collisions = 0;         ///< robot-wall (and robot-into-person) contacts begun this tick
  std::vector<int> collected_marbles;  ///< ids of marbles touched this tick
};

/// Wall time spent per phase of Simulator::step (s), for the profile.
struct SimulatorProfile {
  double motor_s = 0.0;
  double physics_s = 0.0;
  double lidar_s = 0.0;
  double odometry_s = 0.0;
  std::uint64_t ticks = 0;
  std::uint64_t scans = 0;
};

/// How the world was built: sizes a user may want to see.
struct WorldInfo {
  int wall_boxes = 0;  ///< Box2D fixtures for the walls
  /// The lidar caster's cost model (deterministic: from the map alone): estimated microseconds
  /// per beam of each caster, and the caster used (true: Box2D).
  double grid_cast_cost_us = 0.0;
  double box2d_cast_cost_us = 0.0;
  bool box2d_caster = true;
  int marbles_placed = 0;
  int glass_cells = 0;  ///< wall cells the lidar sees through (transparentGlass), issue #19
};

class Simulator {
 public:
  /// Builds the world. `start` must be free with clearance >= robot radius (the app checks);
  /// marbles are placed at random reachable places from the run seed. Throws InputError if
  /// the requested number of marbles does not fit.
  Simulator(const OccupancyGrid& grid, const Config& config, const Pose2& start);
  /// Same, with the map's distance field already computed (`field` of `grid`), and the
  /// world's glass (`glass`: the size of `grid`, or empty). Glass cells that are walls of `grid`
  /// stop the robot like any wall; with transparentGlass (the realistic profile and
  /// world.glass_walls) the lidar sees through them, otherwise they are ordinary walls.
  Simulator(const OccupancyGrid& grid, const DistanceField& field, const Config& config,
            const Pose2& start, const GlassMask& glass = {});
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// One tick of config.sim.dt_s: command limits, motor dynamics, physics, contacts, odometry,
  /// and the sensors that are due.
  StepResult step(const VelocityCommand& command);

  double time() const;
  std::uint64_t ticks() const;
  const WorldInfo& info() const;
  const SimulatorProfile& profile() const;
  const MotorIntegratorStats& motorStats() const;

  // ---- ground truth: evaluation and reports only ----
  Pose2 truePose() const;
  /// True forward speed (m/s) and turn rate (rad/s) of the body in the last tick.
  VelocityCommand trueVelocity() const;
  int collisionCount() const;
  /// Positions where each collision began.
  const std::vector<Point2>& collisionPoints() const;
  const std::vector<Marble>& marbles() const;
  /// The realistic profile's people at the end of the last tick (none in the clean profile).
  const std::vector<Person>& people() const;
  /// Contacts a person began with the robot while the robot was not driving toward it (the
  /// robot stopped, turning or moving away): not collisions. A contact begun while the robot's
  /// true velocity toward the person exceeds 0.05 m/s is a collision (collisionCount()).
  int personContactCount() const;
  /// The collisions (of collisionCount()) that the robot drove into a person.
  int personCollisionCount() const;
  /// Puts person `index` at waypoints[0] and walks it along the rest (tests and scenarios);
  /// `yields` false: it never stands for the robot.
  void routePerson(int index, const std::vector<Point2>& waypoints, bool yields = true);
  /// The glass cells the lidar sees through (transparentGlass of the constructor's); empty: none.
  const GlassMask& glassSeenThrough() const;
  /// Moves the robot instantly (kidnapping tests); its wheels keep turning.
  void teleport(const Pose2& pose);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The glass the lidar and the camera see through in a world of walls `world` (issue #19): the
/// cells of `glass` that are not free in `world`, in the realistic profile with
/// world.glass_walls; an empty mask otherwise (the clean profile: glass is an ordinary wall).
GlassMask transparentGlass(const OccupancyGrid& world, const GlassMask& glass,
                           const WorldConfig& config);

}  // namespace marblebot
