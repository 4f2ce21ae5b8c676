#pragma once
// The one list of every config key: section, key, member, allowed range and meaning.
// Readers, writers and validators all walk it, so a key is declared once.
#include <limits>

#include "marblebot/core/config.h"

namespace marblebot::config_schema {

/// Allowed values of a number: [min, max], with optional open ends.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;
};
inline Range atLeast(double min) {
  return {min, std::numeric_limits<double>::infinity()};
}
inline Range above(double min) {
  return {min, std::numeric_limits<double>::infinity(), true};
}
inline Range between(double min, double max) {
  return {min, max};
}
inline Range aboveUpTo(double min, double max) {
  return {min, max, true, false};
}
inline Range anyValue() {
  return {};
}

/// Calls visitor.section(name) then visitor.field(key, member, range, description) for each key.
/// Members may be double, int, std::uint64_t, bool or std::string (strings take anyValue()).
template <class Visitor, class ConfigT>
void visitConfig(ConfigT& c, Visitor& v) {
  v.section("sim");
  v.field("dt_s", c.sim.dt_s, aboveUpTo(0.0, 0.1), "fixed tick (s of sim time)");
  v.field("duration_s", c.sim.duration_s, aboveUpTo(0.0, 1e7), "time limit of a run (sim s)");
  v.field("seed", c.sim.seed, anyValue(), "run seed; every random stream derives from it");

  v.section("robot");
  v.field("radius_m", c.robot.radius_m, aboveUpTo(0.0, 5.0), "collision circle radius (m)");
  v.field("wheel_radius_m", c.robot.wheel_radius_m, aboveUpTo(0.0, 1.0), "wheel radius (m)");
  v.field("track_width_m", c.robot.track_width_m, aboveUpTo(0.0, 10.0),
          "distance between the wheels (m)");
  v.field("max_speed_m_s", c.robot.max_speed_m_s, aboveUpTo(0.0, 20.0), "speed limit (m/s)");
  v.field("max_turn_rate_rad_s", c.robot.max_turn_rate_rad_s, aboveUpTo(0.0, 50.0),
          "turn rate limit (rad/s)");
  v.field("mass_kg", c.robot.mass_kg, aboveUpTo(0.0, 1000.0), "body mass (kg)");

  v.section("motor");
  v.field("resistance_ohm", c.motor.resistance_ohm, above(0.0), "armature resistance R (ohm)");
  v.field("inductance_h", c.motor.inductance_h, above(0.0), "armature inductance L (H)");
  v.field("torque_constant_nm_per_a", c.motor.torque_constant_nm_per_a, above(0.0),
          "torque constant Kt at the wheel (N m/A)");
  v.field("back_emf_v_s_per_rad", c.motor.back_emf_v_s_per_rad, above(0.0),
          "back-EMF constant Ke at the wheel (V s/rad)");
  v.field("inertia_kg_m2", c.motor.inertia_kg_m2, above(0.0), "inertia J at the wheel (kg m^2)");
  v.field("viscous_friction_nm_s", c.motor.viscous_friction_nm_s, atLeast(0.0),
          "viscous friction b (N m s)");
  v.field("supply_voltage_v", c.motor.supply_voltage_v, above(0.0), "driver voltage limit (V)");
  v.field("relative_tolerance", c.motor.relative_tolerance, aboveUpTo(0.0, 0.1), "CVODE rtol");
  v.field("absolute_tolerance", c.motor.absolute_tolerance, aboveUpTo(0.0, 0.1), "CVODE atol");

  v.section("odometry");
  v.field("wheel_radius_error_stddev", c.odometry.wheel_radius_error_stddev, between(0.0, 0.2),
          "relative wheel radius error, drawn once per run");
  v.field("track_width_error_stddev", c.odometry.track_width_error_stddev, between(0.0, 0.2),
          "relative track width error, drawn once per run");
  v.field("noise_per_sqrt_m", c.odometry.noise_per_sqrt_m, between(0.0, 1.0),
          "wheel travel noise (m per sqrt(m))");

  v.section("lidar");
  v.field("beams", c.lidar.beams, between(1, 10000), "number of beams");
  v.field("fov_deg", c.lidar.fov_deg, aboveUpTo(0.0, 360.0), "field of view (deg)");
  v.field("range_min_m", c.lidar.range_min_m, atLeast(0.0), "shortest valid range (m)");
  v.field("range_max_m", c.lidar.range_max_m, aboveUpTo(0.0, 1000.0), "longest valid range (m)");
  v.field("noise_stddev_m", c.lidar.noise_stddev_m, between(0.0, 1.0), "range noise (m)");
  v.field("rate_hz", c.lidar.rate_hz, aboveUpTo(0.0, 1000.0), "scans per sim second");
  v.field("mount_x_m", c.lidar.mount_x_m, between(-5.0, 5.0),
          "forward offset of the scanner from the robot centre (m)");
  v.field("box2d_ray_cast", c.lidar.box2d_ray_cast, anyValue(),
          "cast beams with Box2D (faster) instead of the equal grid traversal");

  v.section("marbles");
  v.field("count", c.marbles.count, between(0, 10000), "marbles spawned");
  v.field("radius_m", c.marbles.radius_m, aboveUpTo(0.0, 10.0), "marble radius (m)");
  v.field("wall_clearance_m", c.marbles.wall_clearance_m, atLeast(0.0),
          "gap between a marble and the nearest wall (m)");
  v.field("min_spacing_m", c.marbles.min_spacing_m, atLeast(0.0),
          "gap between two marbles' surfaces (m)");

  v.section("map");
  v.field("resolution_m", c.map.resolution_m, aboveUpTo(0.0, 100.0),
          "metres per pixel of a bare PNG");
  v.field("negate", c.map.negate, anyValue(),
          "bare PNG: true reads dark pixels as free (false: dark is wall)");
  v.field("occupied_thresh", c.map.occupied_thresh, between(0.0, 1.0),
          "bare PNG: occupancy above this is a wall");
  v.field("free_thresh", c.map.free_thresh, between(0.0, 1.0),
          "bare PNG: occupancy below this is free");

  v.section("wander");
  v.field("cruise_speed_m_s", c.wander.cruise_speed_m_s, above(0.0), "forward speed (m/s)");
  v.field("stop_distance_m", c.wander.stop_distance_m, above(0.0),
          "front range that stops forward motion (m)");
  v.field("front_sector_deg", c.wander.front_sector_deg, aboveUpTo(0.0, 360.0),
          "front sector width (deg)");
  v.field("turn_rate_rad_s", c.wander.turn_rate_rad_s, above(0.0),
          "turn rate when blocked (rad/s)");

  v.section("output");
  v.field("trajectory_rate_hz", c.output.trajectory_rate_hz, aboveUpTo(0.0, 1000.0),
          "trajectory rows per sim second");
  v.field("overview_max_px", c.output.overview_max_px, between(100, 20000),
          "longest side of overview.png (px)");
  // ---- module sections: each module adds its section above this line ----
}

}  // namespace marblebot::config_schema
