#pragma once
// Run configuration: plain structs with units and defaults (STYLE.md habit 3). The defaults
// here equal config/default.yaml; a test checks that they agree. Read and validated once by
// loadConfig(), which names the file, key and value of anything wrong (InputError).
#include <cstdint>
#include <string>
#include <vector>

namespace marblebot {

/// Simulation loop.
struct SimConfig {
  double dt_s = 0.01;          ///< fixed tick (s), sim time only
  double duration_s = 3600.0;  ///< time limit of a run (sim s)
  std::uint64_t seed = 1;      ///< run seed; every random stream derives from it
};

/// Two-wheeled differential-drive robot (true geometry; odometry uses the nominal values and
/// carries its own errors, see OdometryConfig).
struct RobotConfig {
  double radius_m = 0.25;            ///< collision circle radius
  double wheel_radius_m = 0.08;      ///< nominal wheel radius
  double track_width_m = 0.42;       ///< distance between the wheels' contact points
  double max_speed_m_s = 1.2;        ///< command limit, forward and backward
  double max_turn_rate_rad_s = 2.0;  ///< command limit, either way
  double mass_kg = 12.0;             ///< body mass in the physics world
};

/// One DC motor per wheel, parameters referred to the wheel shaft (gearbox included):
///   L di/dt = V - R i - Ke w,   J dw/dt = Kt i - b w.
/// Electrical time constant L/R, mechanical J R / (Kt Ke + b R). The driver applies the
/// steady-state voltage for the wheel speed asked for, limited to +-supply (open-loop drive).
struct MotorConfig {
  double resistance_ohm = 1.0;
  double inductance_h = 0.002;            ///< L/R = 2 ms
  double torque_constant_nm_per_a = 0.5;  ///< Kt
  double back_emf_v_s_per_rad = 0.5;      ///< Ke
  double inertia_kg_m2 = 0.05;            ///< J: rotor, gearbox and a share of the body
  double viscous_friction_nm_s = 0.01;    ///< b
  double supply_voltage_v = 12.0;         ///< driver limit
  double relative_tolerance = 1e-4;       ///< CVODE rtol
  double absolute_tolerance = 1e-6;       ///< CVODE atol (A and rad/s)
};

/// Wheel odometry: what encoders report. Systematic per-run errors (drawn once from the seed)
/// plus random noise per tick, so odometry drifts like a real robot's.
struct OdometryConfig {
  double wheel_radius_error_stddev = 0.002;  ///< relative, per wheel, drawn once per run
  double track_width_error_stddev = 0.005;   ///< relative, drawn once per run
  double noise_per_sqrt_m = 0.01;            ///< wheel travel noise stddev (m per sqrt(m))
};

/// Planar lidar: beams evenly spread over fov centred on the robot's heading (the uncovered
/// part is behind). Ranges outside [range_min, range_max] come back as +infinity.
struct LidarConfig {
  int beams = 200;
  double fov_deg = 270.0;
  double range_min_m = 0.08;
  double range_max_m = 10.0;
  double noise_stddev_m = 0.01;
  double rate_hz = 10.0;
  double mount_x_m = 0.1;  ///< forward offset of the scanner from the robot centre
  /// Cast beams with Box2D's world ray cast (its tree of wall boxes: about 5x faster on
  /// bigworld, sim_bench pattern 0 vs 2); false casts them on the grid (exact traversal plus
  /// ray-sphere tests for marbles). tests/sim/lidar_test checks that the two agree.
  bool box2d_ray_cast = true;
};

/// Marbles: spheres resting on the floor, spawned at random reachable free places.
struct MarbleConfig {
  int count = 20;
  double radius_m = 0.5;          ///< seed: 1 m diameter
  double wall_clearance_m = 0.3;  ///< gap between a marble and the nearest wall
  double min_spacing_m = 1.0;     ///< gap between two marbles' surfaces
};

/// Map loading. A ROS map YAML carries its own values; these apply to a bare PNG.
struct MapConfig {
  double resolution_m = 0.05;  ///< metres per pixel for a bare PNG
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
};

/// The placeholder behaviour of `run` until the mission lands: drive, and turn away on the
/// spot when the lidar sees something close ahead.
struct WanderConfig {
  double cruise_speed_m_s = 0.8;
  double stop_distance_m = 0.9;    ///< closest range in the front sector that stops forward motion
  double front_sector_deg = 60.0;  ///< width of the front sector
  double turn_rate_rad_s = 1.2;
};

/// Output files.
struct OutputConfig {
  double trajectory_rate_hz = 10.0;  ///< rows per sim second in trajectory.csv and the .tum files
  int overview_max_px = 1600;        ///< longest side of overview.png
};

// ---- module config structs: each module adds its struct above this line ----

struct Config {
  SimConfig sim;
  RobotConfig robot;
  MotorConfig motor;
  OdometryConfig odometry;
  LidarConfig lidar;
  MarbleConfig marbles;
  MapConfig map;
  WanderConfig wander;
  OutputConfig output;
  // ---- module config members: each module adds its member above this line ----
};

/// Loads config: the built-in defaults, then `path` (if not empty), then each override
/// "section.key=value" in order. Unknown sections or keys, wrong types and values out of range
/// throw InputError naming the file (or override), the key, the value and the expectation.
Config loadConfig(const std::string& path, const std::vector<std::string>& overrides = {});

/// Checks every value of a config; throws InputError on the first out of range.
void validateConfig(const Config& config);

/// The config as YAML (every key, with the values in force), e.g. for the run's output folder.
std::string configToYaml(const Config& config);

}  // namespace marblebot
