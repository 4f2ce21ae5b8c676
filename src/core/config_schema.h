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

// One function per config section, in the order of the sections in a config file.

template <class Visitor, class ConfigT>
void visitSimSection(ConfigT& c, Visitor& v) {
  v.section("sim");
  v.field("dt_s", c.sim.dt_s, aboveUpTo(0.0, 0.1), "fixed tick (s of sim time)");
  v.field("duration_s", c.sim.duration_s, between(0.0, 1e7),
          "time limit of a run (sim s); 0: the mission's own (mission.time_limit_factor), "
          "3600 s without a mission");
  v.field("seed", c.sim.seed, anyValue(), "run seed; every random stream derives from it");
}

template <class Visitor, class ConfigT>
void visitRobotSection(ConfigT& c, Visitor& v) {
  v.section("robot");
  v.field("radius_m", c.robot.radius_m, aboveUpTo(0.0, 5.0), "collision circle radius (m)");
  v.field("wheel_radius_m", c.robot.wheel_radius_m, aboveUpTo(0.0, 1.0), "wheel radius (m)");
  v.field("track_width_m", c.robot.track_width_m, aboveUpTo(0.0, 10.0),
          "distance between the wheels (m)");
  v.field("max_speed_m_s", c.robot.max_speed_m_s, aboveUpTo(0.0, 20.0), "speed limit (m/s)");
  v.field("max_turn_rate_rad_s", c.robot.max_turn_rate_rad_s, aboveUpTo(0.0, 50.0),
          "turn rate limit (rad/s)");
  v.field("mass_kg", c.robot.mass_kg, aboveUpTo(0.0, 1000.0), "body mass (kg)");
}

template <class Visitor, class ConfigT>
void visitMotorSection(ConfigT& c, Visitor& v) {
  v.section("motor");
  v.field("resistance_ohm", c.motor.resistance_ohm, aboveUpTo(0.0, 1e6),
          "armature resistance R (ohm)");
  v.field("inductance_h", c.motor.inductance_h, aboveUpTo(0.0, 1e6), "armature inductance L (H)");
  v.field("torque_constant_nm_per_a", c.motor.torque_constant_nm_per_a, aboveUpTo(0.0, 1e6),
          "torque constant Kt at the wheel (N m/A)");
  v.field("back_emf_v_s_per_rad", c.motor.back_emf_v_s_per_rad, aboveUpTo(0.0, 1e6),
          "back-EMF constant Ke at the wheel (V s/rad)");
  v.field("inertia_kg_m2", c.motor.inertia_kg_m2, aboveUpTo(0.0, 1e6),
          "inertia J at the wheel (kg m^2)");
  v.field("viscous_friction_nm_s", c.motor.viscous_friction_nm_s, between(0.0, 1e6),
          "viscous friction b (N m s)");
  v.field("supply_voltage_v", c.motor.supply_voltage_v, aboveUpTo(0.0, 1e6),
          "driver voltage limit (V)");
  v.field("relative_tolerance", c.motor.relative_tolerance, aboveUpTo(0.0, 0.1), "CVODE rtol");
  v.field("absolute_tolerance", c.motor.absolute_tolerance, aboveUpTo(0.0, 0.1), "CVODE atol");
}

template <class Visitor, class ConfigT>
void visitOdometrySection(ConfigT& c, Visitor& v) {
  v.section("odometry");
  v.field("wheel_radius_error_stddev", c.odometry.wheel_radius_error_stddev, between(0.0, 0.2),
          "relative wheel radius error, drawn once per run");
  v.field("track_width_error_stddev", c.odometry.track_width_error_stddev, between(0.0, 0.2),
          "relative track width error, drawn once per run");
  v.field("noise_per_sqrt_m", c.odometry.noise_per_sqrt_m, between(0.0, 1.0),
          "wheel travel noise (m per sqrt(m))");
}

template <class Visitor, class ConfigT>
void visitLidarSection(ConfigT& c, Visitor& v) {
  v.section("lidar");
  v.field("beams", c.lidar.beams, between(1, 10000), "number of beams");
  v.field("fov_deg", c.lidar.fov_deg, aboveUpTo(0.0, 360.0), "field of view (deg)");
  v.field("range_min_m", c.lidar.range_min_m, between(0.0, 1000.0), "shortest valid range (m)");
  v.field("range_max_m", c.lidar.range_max_m, aboveUpTo(0.0, 1000.0), "longest valid range (m)");
  v.field("noise_stddev_m", c.lidar.noise_stddev_m, between(0.0, 1.0), "range noise (m)");
  v.field("rate_hz", c.lidar.rate_hz, aboveUpTo(0.0, 1000.0), "scans per sim second");
  v.field("mount_x_m", c.lidar.mount_x_m, between(-5.0, 5.0),
          "forward offset of the scanner from the robot centre (m)");
  v.field("box2d_ray_cast", c.lidar.box2d_ray_cast, anyValue(),
          "cast beams with Box2D (faster) instead of the equal grid traversal");
  v.field("caster_by_cost", c.lidar.caster_by_cost, anyValue(),
          "with box2d_ray_cast: per map, the caster with the lower estimated cost per beam");
}

template <class Visitor, class ConfigT>
void visitMarblesSection(ConfigT& c, Visitor& v) {
  v.section("marbles");
  v.field("count", c.marbles.count, between(0, 10000), "marbles spawned");
  v.field("radius_m", c.marbles.radius_m, aboveUpTo(0.0, 10.0), "marble radius (m)");
  v.field("wall_clearance_m", c.marbles.wall_clearance_m, between(0.0, 1000.0),
          "gap between a marble and the nearest wall (m)");
  v.field("min_spacing_m", c.marbles.min_spacing_m, between(0.0, 1000.0),
          "gap between two marbles' surfaces (m)");
}

template <class Visitor, class ConfigT>
void visitMapSection(ConfigT& c, Visitor& v) {
  v.section("map");
  v.field("resolution_m", c.map.resolution_m, aboveUpTo(0.0, 100.0),
          "metres per pixel of a bare PNG");
  v.field("negate", c.map.negate, anyValue(),
          "bare PNG: true reads dark pixels as free (false: dark is wall)");
  v.field("occupied_thresh", c.map.occupied_thresh, between(0.0, 1.0),
          "bare PNG: occupancy above this is a wall");
  v.field("free_thresh", c.map.free_thresh, between(0.0, 1.0),
          "bare PNG: occupancy below this is free");
}

template <class Visitor, class ConfigT>
void visitWanderSection(ConfigT& c, Visitor& v) {
  v.section("wander");
  v.field("cruise_speed_m_s", c.wander.cruise_speed_m_s, aboveUpTo(0.0, 20.0),
          "forward speed (m/s)");
  v.field("stop_distance_m", c.wander.stop_distance_m, aboveUpTo(0.0, 1000.0),
          "front range that stops forward motion (m)");
  v.field("front_sector_deg", c.wander.front_sector_deg, aboveUpTo(0.0, 360.0),
          "front sector width (deg)");
  v.field("turn_rate_rad_s", c.wander.turn_rate_rad_s, aboveUpTo(0.0, 50.0),
          "turn rate when blocked (rad/s)");
  v.field("explore_min_s", c.wander.explore_min_s, between(0.1, 600.0),
          "shortest drive before turning into a side opening (sim s)");
  v.field("explore_max_s", c.wander.explore_max_s, between(0.1, 600.0),
          "longest drive before turning into a side opening (sim s; >= explore_min_s)");
  v.field("gap_range_m", c.wander.gap_range_m, aboveUpTo(0.0, 100.0),
          "a beam at least this long is open (m)");
  v.field("heading_change_s", c.wander.heading_change_s, between(1.0, 1e6),
          "mean time between changes of the preferred direction (sim s)");
  v.field("explore_random_share", c.wander.explore_random_share, between(0.0, 1.0),
          "share of side openings chosen at random, not by the preferred direction");
  v.field("min_beams", c.wander.min_beams, between(1, 2),
          "2: a return counts only when a neighbouring beam's return backs it (within 0.1 m in "
          "range); 1: any return");
}

template <class Visitor, class ConfigT>
void visitOutputSection(ConfigT& c, Visitor& v) {
  v.section("output");
  v.field("trajectory_rate_hz", c.output.trajectory_rate_hz, aboveUpTo(0.0, 1000.0),
          "trajectory rows per sim second");
  v.field("overview_max_px", c.output.overview_max_px, between(100, 20000),
          "longest side of overview.png (px)");
}

template <class Visitor, class ConfigT>
void visitCameraSection(ConfigT& c, Visitor& v) {
  v.section("camera");
  v.field("width_px", c.camera.width_px, between(8, 4096), "image width (px)");
  v.field("height_px", c.camera.height_px, between(8, 4096), "image height (px)");
  v.field("hfov_rad", c.camera.hfov_rad, aboveUpTo(0.0, 2.5), "horizontal field of view (rad)");
  v.field("cx_px", c.camera.cx_px, between(0.0, 4096.0), "principal point x (px)");
  v.field("cy_px", c.camera.cy_px, between(0.0, 4096.0), "principal point y (px)");
  v.field("k1", c.camera.k1, between(-2.0, 2.0), "radial distortion k1 (OpenCV)");
  v.field("k2", c.camera.k2, between(-2.0, 2.0), "radial distortion k2");
  v.field("p1", c.camera.p1, between(-0.1, 0.1), "tangential distortion p1");
  v.field("p2", c.camera.p2, between(-0.1, 0.1), "tangential distortion p2");
  v.field("k3", c.camera.k3, between(-2.0, 2.0), "radial distortion k3");
  v.field("mount_x_m", c.camera.mount_x_m, between(-5.0, 5.0),
          "forward offset of the camera from the robot centre (m)");
  v.field("mount_height_m", c.camera.mount_height_m, aboveUpTo(0.0, 10.0),
          "camera height above the floor (m), below the wall height");
  v.field("pitch_rad", c.camera.pitch_rad, between(-1.2, 1.2), "camera pitch, down positive (rad)");
  v.field("rate_hz", c.camera.rate_hz, aboveUpTo(0.0, 1000.0), "frames per sim second");
  v.field("wall_height_m", c.camera.wall_height_m, aboveUpTo(0.0, 100.0),
          "height the map's walls are extruded to (m)");
  v.field("max_range_m", c.camera.max_range_m, aboveUpTo(0.0, 1000.0),
          "longest distance walls are drawn at (m)");
  v.field("noise_stddev", c.camera.noise_stddev, between(0.0, 100.0),
          "Gaussian pixel noise (grey levels)");
  v.field("marble_b", c.camera.marble_b, between(0, 255), "marble colour, blue");
  v.field("marble_g", c.camera.marble_g, between(0, 255), "marble colour, green");
  v.field("marble_r", c.camera.marble_r, between(0, 255), "marble colour, red");
}

template <class Visitor, class ConfigT>
void visitVisionSection(ConfigT& c, Visitor& v) {
  v.section("vision");
  v.field("hough_gradient_alt", c.vision.hough_gradient_alt, anyValue(),
          "use HOUGH_GRADIENT_ALT instead of HOUGH_GRADIENT");
  v.field("blur_sigma_px", c.vision.blur_sigma_px, between(0.0, 10.0), "blur before Hough (px)");
  v.field("canny_threshold", c.vision.canny_threshold, aboveUpTo(0.0, 1000.0),
          "Hough param1: upper Canny threshold");
  v.field("accumulator_threshold", c.vision.accumulator_threshold, aboveUpTo(0.0, 1000.0),
          "Hough param2 (gradient_alt: perfectness, below 1)");
  v.field("min_radius_px", c.vision.min_radius_px, between(1.0, 1000.0), "smallest circle (px)");
  v.field("max_radius_px", c.vision.max_radius_px, between(1.0, 4000.0), "largest circle (px)");
  v.field("min_centre_distance_px", c.vision.min_centre_distance_px, aboveUpTo(0.0, 1000.0),
          "Hough minDist between centres (px)");
  v.field("max_edge_pixels", c.vision.max_edge_pixels, between(0, 100000000),
          "frames with more Canny edges give no detections (bounds the cost)");
  v.field("max_circles", c.vision.max_circles, between(1, 1000), "candidates examined per frame");
  v.field("min_colour_fraction", c.vision.min_colour_fraction, between(0.0, 1.0),
          "fraction of a circle's pixels that must have the marble colour");
  v.field("marble_b", c.vision.marble_b, between(0, 255), "expected marble colour, blue");
  v.field("marble_g", c.vision.marble_g, between(0, 255), "expected marble colour, green");
  v.field("marble_r", c.vision.marble_r, between(0, 255), "expected marble colour, red");
  v.field("marble_radius_m", c.vision.marble_radius_m, aboveUpTo(0.0, 10.0),
          "known marble radius (m)");
  v.field("max_range_m", c.vision.max_range_m, aboveUpTo(0.0, 1000.0), "farthest detection (m)");
  v.field("map_gate_m", c.vision.map_gate_m, aboveUpTo(0.0, 100.0),
          "association gate of the marble map (m)");
  v.field("bearing_sigma_rad", c.vision.bearing_sigma_rad, aboveUpTo(0.0, 1.0),
          "bearing noise for the marble map (rad)");
  v.field("range_sigma_rel", c.vision.range_sigma_rel, aboveUpTo(0.0, 1.0),
          "relative range noise for the marble map");
  v.field("robust_loss_scale", c.vision.robust_loss_scale, aboveUpTo(0.0, 100.0),
          "Huber loss scale (sigmas)");
  v.field("min_centre_clearance_fraction", c.vision.min_centre_clearance_fraction,
          between(0.0, 1.0),
          "a detection whose centre is closer to a wall than this share of the radius is dropped");
  v.field("max_hue_difference_rad", c.vision.max_hue_difference_rad, between(0.0, 3.15),
          "largest angle between the chroma of a candidate's coloured pixels and the marble's "
          "(rad)");
  v.field("min_saturation_fraction", c.vision.min_saturation_fraction, between(0.0, 1.0),
          "smallest saturation of a candidate's coloured pixels, as a share of the marble "
          "colour's");
  v.field("check_shape_and_ground", c.vision.check_shape_and_ground, anyValue(),
          "also reject candidates by the two checks below (off: clean detections as before)");
  v.field("max_limb_rms_fraction", c.vision.max_limb_rms_fraction, aboveUpTo(0.0, 10.0),
          "largest RMS residual of the limb's circle (cone) fit, as a share of its half-angle");
  v.field("limb_rms_floor_px", c.vision.limb_rms_floor_px, between(0.0, 100.0),
          "added to that bound as a length in the image (px): far marbles' limbs are no finer");
  v.field("max_centre_height_error_fraction", c.vision.max_centre_height_error_fraction,
          aboveUpTo(0.0, 100.0),
          "largest error of the fitted centre's height above the floor, as a share of the marble "
          "radius");
}

// localization: the sensor model, updates, resampling, recovery and the tracking status.
template <class Visitor, class ConfigT>
void visitLocalizationSensorKeys(ConfigT& c, Visitor& v) {
  v.field("max_beams", c.localization.max_beams, between(1, 10000), "beams used per update");
  v.field("sigma_hit_m", c.localization.sigma_hit_m, aboveUpTo(0.0, 10.0),
          "likelihood field: Gaussian width (m)");
  v.field("z_hit", c.localization.z_hit, between(0.0, 1.0), "likelihood field: hit weight");
  v.field("z_rand", c.localization.z_rand, between(0.0, 1.0),
          "likelihood field: random-measurement weight (unmapped obstacles)");
  v.field("beam_exponent", c.localization.beam_exponent, aboveUpTo(0.0, 1.0),
          "scale of each beam's log-likelihood (beams are not independent)");
  v.field("global_beam_exponent", c.localization.global_beam_exponent, aboveUpTo(0.0, 1.0),
          "beam_exponent while localizing globally or recovering (keeps hypotheses alive)");
  v.field("update_min_distance_m", c.localization.update_min_distance_m, between(0.0, 100.0),
          "travel that triggers a filter update (m)");
  v.field("update_min_angle_deg", c.localization.update_min_angle_deg, between(0.0, 360.0),
          "turn that triggers a filter update (deg)");
  v.field("resample_ess_fraction", c.localization.resample_ess_fraction, between(0.0, 1.0),
          "resample when the effective sample size falls below this fraction");
  v.field("kld_epsilon", c.localization.kld_epsilon, aboveUpTo(0.0, 1.0),
          "KLD-sampling error bound");
  v.field("kld_z", c.localization.kld_z, aboveUpTo(0.0, 10.0),
          "KLD-sampling standard normal quantile");
  v.field("kld_bin_m", c.localization.kld_bin_m, aboveUpTo(0.0, 100.0),
          "KLD-sampling bin size, x and y (m)");
  v.field("kld_bin_deg", c.localization.kld_bin_deg, aboveUpTo(0.0, 360.0),
          "KLD-sampling bin size, heading (deg)");
  v.field("alpha_slow", c.localization.alpha_slow, between(0.0, 1.0),
          "augmented MCL: long-term likelihood average rate");
  v.field("alpha_fast", c.localization.alpha_fast, between(0.0, 1.0),
          "augmented MCL: short-term likelihood average rate");
  v.field("recovery_threshold", c.localization.recovery_threshold, aboveUpTo(0.0, 1.0),
          "augmented MCL: inject random particles when w_fast / w_slow falls below this");
  v.field("recovery_candidates", c.localization.recovery_candidates, between(1, 10000),
          "an injected particle is the best-fitting of this many random poses");
  v.field("collapse_recovery_probability", c.localization.collapse_recovery_probability,
          between(0.0, 1.0),
          "augmented MCL: injection probability at least this after a weight collapse");
  v.field("free_space_clearance_m", c.localization.free_space_clearance_m, between(0.0, 100.0),
          "random poses keep this clearance from walls (m)");
  v.field("initial_stddev_m", c.localization.initial_stddev_m, between(0.0, 100.0),
          "spread of a start from a known pose, x and y (m)");
  v.field("initial_stddev_deg", c.localization.initial_stddev_deg, between(0.0, 360.0),
          "spread of a start from a known pose, heading (deg)");
  v.field("initial_particles", c.localization.initial_particles, between(1, 1000000),
          "particles of a start from a known pose (then kept within min_particles..max_particles)");
  v.field("tracking_cluster_weight", c.localization.tracking_cluster_weight, between(0.0, 1.0),
          "status tracking: the dominant cluster holds more than this share of the weight");
  v.field("tracking_spread_m", c.localization.tracking_spread_m, aboveUpTo(0.0, 100.0),
          "status tracking: ... its position spread sqrt(var x + var y) is below this (m)");
  v.field("tracking_heading_spread_rad", c.localization.tracking_heading_spread_rad,
          aboveUpTo(0.0, 10.0),
          "status tracking: ... its heading standard deviation is below this (rad)");
}

// localization: relocalization and the global search.
template <class Visitor, class ConfigT>
void visitLocalizationRecoveryKeys(ConfigT& c, Visitor& v) {
  v.field("relocalize_inlier_m", c.localization.relocalize_inlier_m, aboveUpTo(0.0, 10.0),
          "relocalization: a beam fits when its endpoint lies this near a wall (m)");
  v.field("relocalize_fraction", c.localization.relocalize_fraction, between(0.0, 1.0),
          "relocalization: the fit is poor when fewer beams than this share fit (0 disables)");
  v.field("relocalize_short_gate_m", c.localization.relocalize_short_gate_m, between(0.0, 100.0),
          "relocalization: a beam that does not fit and ends this far short of the map's wall "
          "is an unmapped obstacle, not counted in that share (m; 0: every beam counts)");
  v.field("relocalize_map_fraction", c.localization.relocalize_map_fraction, between(0.0, 1.0),
          "relocalization: ... and poor also among the other beams below this share (0: "
          "relocalize_fraction)");
  v.field("relocalize_long_share", c.localization.relocalize_long_share, between(0.0, 1.0),
          "relocalization: every beam counts when more than this share ends beyond the map's "
          "wall by relocalize_short_gate_m (a wrong pose)");
  v.field("relocalize_streak_leak", c.localization.relocalize_streak_leak, between(0, 100000),
          "relocalization: an update that fits takes this many off the poor-fit streak (0: it "
          "ends the streak)");
  v.field("relocalize_updates", c.localization.relocalize_updates, between(1, 100000),
          "relocalization: consecutive poor-fit updates that start a global search");
  v.field("relocalize_known_start_updates", c.localization.relocalize_known_start_updates,
          between(0, 100000),
          "relocalization: ... while tracking from a given start pose, no global search since "
          "(0: relocalize_updates)");
  v.field("relocalize_travel_m", c.localization.relocalize_travel_m, between(0.0, 1000.0),
          "relocalization: ... while driving this far (m; or 4x the updates turning on the spot)");
  v.field("relocalize_turning_factor", c.localization.relocalize_turning_factor, between(1, 1000),
          "relocalization: the 4x above: poor-fit updates, in relocalize_updates, that start a "
          "global search without the travel");
  v.field("relocalize_candidate_share", c.localization.relocalize_candidate_share,
          aboveUpTo(0.0, 1.0),
          "relocalization: the global candidates' share of the weight (the current particles "
          "keep the rest)");
  v.field("relocalize_local_candidates", c.localization.relocalize_local_candidates,
          between(0, 100000000),
          "relocalization: poses also scored near the current particles, among the uniform "
          "candidates (0: none)");
  v.field("relocalize_local_radius_m", c.localization.relocalize_local_radius_m,
          between(0.0, 1000.0), "relocalization: ... within this of a current particle (m)");
  v.field("relocalize_local_heading_deg", c.localization.relocalize_local_heading_deg,
          between(0.0, 180.0), "relocalization: ... and this of its heading (deg)");
  v.field("global_confirm_updates", c.localization.global_confirm_updates, between(1, 100000),
          "global localization ends after this many consecutive converged updates");
  v.field("global_confirm_weight", c.localization.global_confirm_weight, between(0.0, 1.0),
          "converged update: the dominant cluster holds more than this share of the weight");
  v.field("global_confirm_spread_m", c.localization.global_confirm_spread_m, aboveUpTo(0.0, 100.0),
          "converged update: ... its position spread sqrt(var x + var y) is below this (m)");
  v.field("global_confirm_heading_deg", c.localization.global_confirm_heading_deg,
          aboveUpTo(0.0, 360.0),
          "converged update: ... its heading standard deviation is below this (deg)");
  v.field("global_min_particles", c.localization.global_min_particles, between(1, 1000000),
          "KLD-sampling lower bound on particles while localizing globally or relocalizing");
  v.field("hypothesis_min_particles", c.localization.hypothesis_min_particles, between(1, 1000000),
          "after a global search: particles each hypothesis (cluster) keeps at least");
  v.field("hypothesis_min_weight", c.localization.hypothesis_min_weight, between(0.0, 0.1),
          "after a global search: a cluster with this share of the weight or more is a hypothesis");
  v.field("hypothesis_floor_share", c.localization.hypothesis_floor_share, aboveUpTo(0.0, 1.0),
          "after a global search: the hypotheses' particle floors take at most this share of "
          "max_particles");
}

template <class Visitor, class ConfigT>
void visitLocalizationSection(ConfigT& c, Visitor& v) {
  v.section("localization");
  v.field("min_particles", c.localization.min_particles, between(1, 1000000),
          "KLD-sampling lower bound on particles");
  v.field("max_particles", c.localization.max_particles, between(1, 1000000),
          "KLD-sampling upper bound on particles (and the size of a global start)");
  v.field("global_candidates", c.localization.global_candidates, between(1, 100000000),
          "uniform poses scored against the first scan for a global start");
  v.field(
      "global_sigma_hit_m", c.localization.global_sigma_hit_m, aboveUpTo(0.0, 10.0),
      "wide likelihood field that finds global and recovery candidates and starts their climb (m)");
  v.field("global_coarse_stride", c.localization.global_coarse_stride, between(1, 10000),
          "global search: every candidate is first scored on every this-many-th beam");
  v.field(
      "global_shortlist_factor", c.localization.global_shortlist_factor, between(1, 1000),
      "global search: the best (this x max_particles) candidates are scored again on all beams");
  v.field("climb_step_m", c.localization.climb_step_m, aboveUpTo(0.0, 10.0),
          "coordinate ascent to the best fit nearby: first x-y step, halved at each level (m)");
  v.field("climb_levels", c.localization.climb_levels, between(0, 30),
          "coordinate ascent: number of step sizes (0 disables the climb)");
  v.field("climb_fine_step_m", c.localization.climb_fine_step_m, between(0.0, 10.0),
          "coordinate ascent: steps up to this climb on the narrow field, longer on the wide (m)");
  v.field("climb_turn_rad_per_m", c.localization.climb_turn_rad_per_m, between(0.0, 100.0),
          "coordinate ascent: heading step per metre of x-y step (rad/m)");
  v.field("climb_max_moves", c.localization.climb_max_moves, between(0, 1000),
          "coordinate ascent: moves at most per step size");
  v.field("alpha1", c.localization.alpha1, between(0.0, 10.0),
          "odometry model: rotation noise from rotation");
  v.field("alpha2", c.localization.alpha2, between(0.0, 10.0),
          "odometry model: rotation noise from translation (rad^2/m^2)");
  v.field("alpha3", c.localization.alpha3, between(0.0, 10.0),
          "odometry model: translation noise from translation");
  v.field("alpha4", c.localization.alpha4, between(0.0, 10.0),
          "odometry model: translation noise from rotation (m^2/rad^2)");
  v.field(
      "motion_min_translation_m", c.localization.motion_min_translation_m, between(0.0, 10.0),
      "odometry model: a shorter move has no direction of its own (all rotation, rot1 = 0) (m)");
  visitLocalizationSensorKeys(c, v);
  visitLocalizationRecoveryKeys(c, v);
}

template <class Visitor, class ConfigT>
void visitRoomsSection(ConfigT& c, Visitor& v) {
  v.section("rooms");
  v.field("node_merge_distance_m", c.rooms.node_merge_distance_m, between(0.0, 100.0),
          "nodes closer than this merge (m)");
  v.field("coverage_range_m", c.rooms.coverage_range_m, aboveUpTo(0.0, 100.0),
          "camera's useful detection range for coverage (m)");
  v.field("clearance_margin_m", c.rooms.clearance_margin_m, between(0.0, 5.0),
          "clearance beyond robot.radius_m for nodes and paths (m)");
  v.field("sliver_width_m", c.rooms.sliver_width_m, between(0.0, 10.0),
          "cells narrower than this merge into a neighbour (m)");
  v.field("speck_max_cells", c.rooms.speck_max_cells, between(0, 10000),
          "wall and free specks up to this many cells are cleaned");
  v.field("geodesic_cell_m", c.rooms.geodesic_cell_m, aboveUpTo(0.0, 2.0),
          "cell of the grid the route's shortest paths run on (m)");
  v.field("tsp_restarts", c.rooms.tsp_restarts, between(1, 10000), "multi-start count of tsp");
  v.field("prune_redundant_nodes", c.rooms.prune_redundant_nodes, anyValue(),
          "drop nodes whose view adds nothing to the other nodes'");
}

template <class Visitor, class ConfigT>
void visitPlanningSection(ConfigT& c, Visitor& v) {
  v.section("planning");
  v.field("algorithm", c.planning.algorithm, anyValue(),
          "grid (A* on the clearance lattice, pulled taut), rrt_connect or lazy_prm_star");
  v.field("grid_cell_m", c.planning.grid_cell_m, aboveUpTo(0.0, 10.0),
          "grid: lattice spacing, rounded to whole map cells (m)");
  v.field("max_iterations", c.planning.max_iterations, between(1, 100000000),
          "rrt_connect / lazy_prm_star: planner iterations per query");
  v.field("simplify", c.planning.simplify, anyValue(),
          "rrt_connect / lazy_prm_star: OMPL's shortcutting");
}

template <class Visitor, class ConfigT>
void visitControlSection(ConfigT& c, Visitor& v) {
  v.section("control");
  v.field("settle_s", c.control.settle_s, between(0.0, 10.0),
          "open loop: coasting time measured after a command's end (s)");
  v.field("lookahead_min_m", c.control.lookahead_min_m, aboveUpTo(0.0, 5.0),
          "path follower: shortest look-ahead (m)");
  v.field("lookahead_time_s", c.control.lookahead_time_s, between(0.0, 5.0),
          "path follower: look-ahead added per m/s of speed (s)");
  v.field("max_speed_m_s", c.control.max_speed_m_s, aboveUpTo(0.0, 20.0),
          "path follower: cruise speed (m/s)");
  v.field("lateral_accel_m_s2", c.control.lateral_accel_m_s2, aboveUpTo(0.0, 20.0),
          "path follower: lateral acceleration limit in curves (m/s^2)");
  v.field("decel_m_s2", c.control.decel_m_s2, aboveUpTo(0.0, 20.0),
          "path follower: deceleration before corners and the goal (m/s^2)");
  v.field("corner_speed_m_s", c.control.corner_speed_m_s, between(0.0, 20.0),
          "path follower: speed at a corner of 90 deg or more (m/s)");
  v.field("goal_tolerance_m", c.control.goal_tolerance_m, aboveUpTo(0.0, 5.0),
          "path follower: arrival distance (m)");
  v.field("turn_in_place_rad", c.control.turn_in_place_rad, aboveUpTo(0.0, 3.1416),
          "path follower: heading error that turns on the spot (rad)");
  v.field("sharp_turn_deg", c.control.sharp_turn_deg, aboveUpTo(0.0, 180.0),
          "path follower: a turn of at least this (within the look-ahead at cruise speed) is "
          "driven to its first vertex, not cut (deg)");
  v.field("heading_gain", c.control.heading_gain, aboveUpTo(0.0, 100.0),
          "path follower: turn rate per rad of heading error on the spot (1/s)");
  v.field("slow_for_spot_turns", c.control.slow_for_spot_turns, anyValue(),
          "path follower: a corner turning more than turn_in_place_rad is approached at "
          "corner_speed_m_s, since the robot turns there on the spot (false: the speed falls "
          "linearly with the turn up to 90 deg)");
  v.field("min_pursuit_chord_m", c.control.min_pursuit_chord_m, between(0.0, 5.0),
          "path follower: pure pursuit's arc aims at a look-ahead point at least this far (m; "
          "0: as near as it is, a corner vertex held close ahead asks for a swerve)");
  v.field("narrow_room_m", c.control.narrow_room_m, between(0.0, 5.0),
          "path follower: > 0, at a vertex with less room than this beside the robot (the path's "
          "clearance beyond its radius; m) it turns on the spot from narrow_turn_in_place_rad "
          "(0: off)");
  v.field("narrow_turn_in_place_rad", c.control.narrow_turn_in_place_rad, aboveUpTo(0.0, 3.1416),
          "path follower: the heading error that turns on the spot at a narrow vertex (rad)");
  v.field("held_turn_from_heading", c.control.held_turn_from_heading, anyValue(),
          "path follower: the turn at the vertex the look-ahead point is held at is measured "
          "from the direction the robot comes to it in (false: from the path's leg before it)");
  v.field("turn_window_peak", c.control.turn_window_peak, anyValue(),
          "path follower: a turn over the look-ahead window is its largest heading change, so an "
          "S-bend counts as its first turn (false: the net change, an S-bend nets out)");
}

template <class Visitor, class ConfigT>
void visitAvoidanceSection(ConfigT& c, Visitor& v) {
  v.section("avoidance");
  v.field("rules_file", c.avoidance.rules_file, anyValue(),
          "fuzzylite FLL rule base (relative: against the data directory)");
  v.field("centre_fraction", c.avoidance.centre_fraction, aboveUpTo(0.0, 0.9),
          "share of the lidar field of view in the centre sector");
  v.field("escape_enter_m", c.avoidance.escape_enter_m, aboveUpTo(0.0, 10.0),
          "centre range that starts turning in place (m)");
  v.field("escape_exit_m", c.avoidance.escape_exit_m, aboveUpTo(0.0, 10.0),
          "centre range that ends turning in place (m)");
  v.field("escape_turn_rate_rad_s", c.avoidance.escape_turn_rate_rad_s, aboveUpTo(0.0, 50.0),
          "turn rate while escaping (rad/s)");
}

// mission: avoidance, the near-wall speed and the blocked passages (issue #19).
template <class Visitor, class ConfigT>
void visitMissionAvoidanceKeys(ConfigT& c, Visitor& v) {
  v.field("avoidance_engage_m", c.mission.avoidance_engage_m, between(0.0, 10.0),
          "front lidar range under which fuzzy avoidance shapes the command (m)");
  v.field("avoidance_unexplained_m", c.mission.avoidance_unexplained_m, between(0.0, 10.0),
          "a return this much shorter than the map's ray is not explained by the map (m)");
  v.field("avoidance_corridor_margin_m", c.mission.avoidance_corridor_margin_m, between(0.0, 10.0),
          "an unexplained return within the robot's radius plus this of its heading line, ahead "
          "and closer than radius + avoidance_engage_m, engages avoidance too (m; 0: off)");
  v.field("slow_for_unexplained_m", c.mission.slow_for_unexplained_m, between(0.0, 10.0),
          "> 0: the speed is held to what stops the robot (at control.decel_m_s2) this far short "
          "of touching the nearest unexplained return in its corridor ahead (m; 0: off)");
  v.field("avoidance_contact_margin_m", c.mission.avoidance_contact_margin_m, between(0.0, 1.0),
          "any return, mapped or not, within the robot's radius plus this of its heading line and "
          "closer ahead than radius + 0.15 m engages avoidance: about to touch (m; 0: off)");
  v.field("avoidance_min_beams", c.mission.avoidance_min_beams, between(1, 2),
          "2: an unexplained return engages avoidance only when a neighbouring beam's return "
          "backs it (within 0.1 m in range); 1: any return");
  v.field("avoidance_on_spot_turns", c.mission.avoidance_on_spot_turns, anyValue(),
          "false: a turn on the spot is left as the path follower commands it (turning in place "
          "touches nothing new); true: avoidance shapes it too");
  v.field("near_wall_margin_m", c.mission.near_wall_margin_m, between(0.0, 5.0),
          "> 0: closer than the robot's radius + this to a planning-map wall, the follower's "
          "command is slowed to near_wall_speed_m_s, its curvature kept (m); 0: off");
  v.field("near_wall_speed_m_s", c.mission.near_wall_speed_m_s, aboveUpTo(0.0, 20.0),
          "the speed there (m/s)");
  v.field("blocked_passages", c.mission.blocked_passages, anyValue(),
          "unexplained lidar returns across the path ahead, seen there a while (a closed door, a "
          "box; not a marble), are marked blocked in the planning map and the leg replanned");
  v.field("watch_doorways", c.mission.watch_doorways, anyValue(),
          "blocked passages: the map's doorways within lidar range whose beams end at them on 10 "
          "scans (a closed door) are marked blocked too, on the path or not");
  v.field("mark_when_stuck", c.mission.mark_when_stuck, anyValue(),
          "blocked passages: when stuck, the unexplained returns within 1 m of the robot's hull "
          "are marked blocked before it backs off, so the new leg keeps clear of them");
  v.field("blocked_corridor_margin_m", c.mission.blocked_corridor_margin_m, between(0.0, 10.0),
          "blocked passages: returns within the robot's radius plus this of the path count (m)");
  v.field("blocked_look_ahead_m", c.mission.blocked_look_ahead_m, aboveUpTo(0.0, 100.0),
          "blocked passages: how far along the path ahead returns count (m)");
  v.field("blocked_min_width_m", c.mission.blocked_min_width_m, between(0.0, 100.0),
          "blocked passages: the run of returns spans at least this (m)");
  v.field("blocked_marble_rms_m", c.mission.blocked_marble_rms_m, between(0.0, 1.0),
          "blocked passages: returns this close (RMS) to a circle of the marble's radius are a "
          "marble not mapped yet, not a blockage (m)");
  v.field("blocked_marble_radius_tolerance_m", c.mission.blocked_marble_radius_tolerance_m,
          between(0.0, 10.0), "blocked passages: ... of the marble's radius +- this (m)");
  v.field("blocked_min_returns", c.mission.blocked_min_returns, between(2, 10000),
          "blocked passages: returns in the path's corridor, at least");
}

// mission: the marble check (is a mapped marble one?) and the rest of the blocked passages'
// keys (issue #19).
template <class Visitor, class ConfigT>
void visitMissionMarbleCheckKeys(ConfigT& c, Visitor& v) {
  v.field("reject_unround_marbles", c.mission.reject_unround_marbles, anyValue(),
          "a mapped marble whose lidar returns are not a circle of its radius is dropped from the "
          "marble map (a red box or cylinder the detector took for a marble)");
  v.field("reject_unround_scans", c.mission.reject_unround_scans, between(1, 100000),
          "reject_unround_marbles: on this many scans in a row");
  v.field("mask_only_round_marbles", c.mission.mask_only_round_marbles, anyValue(),
          "reject_unround_marbles: avoidance masks only the goal marble and those whose returns "
          "were round once; the rest are avoided like any obstacle");
  v.field("round_fit_max_rms_m", c.mission.round_fit_max_rms_m, between(0.0, 1.0),
          "mask_only_round_marbles: above 0, round means a fit within this RMS (m) on two scans "
          "and on more scans than not round; 0: round once");
  v.field("reject_unround_leak", c.mission.reject_unround_leak, anyValue(),
          "reject_unround_marbles: a round scan takes one off the count of unround scans in a row "
          "instead of starting it over");
  v.field("see_through_search_m", c.mission.see_through_search_m, between(0.0, 2.0),
          "reject_unround_marbles: above 0, a scan is not round too when every place of a marble "
          "within this of the mapped one (m) has lidar beams through it; 0: off");
  v.field("unmask_doubted_goal", c.mission.unmask_doubted_goal, anyValue(),
          "mask_only_round_marbles: the goal marble is avoided like any obstacle while its returns "
          "were not round on two scans and on more scans than round");
  v.field("goal_round_proof_within_m", c.mission.goal_round_proof_within_m, between(0.0, 100.0),
          "mask_only_round_marbles: within this of the goal marble (m) it is masked only if its "
          "returns were judged round; 0: off");
  v.field("blocked_spare_masked_only", c.mission.blocked_spare_masked_only, anyValue(),
          "mask_only_round_marbles: the blocked-passage check spares only the marbles avoidance "
          "masks, not every pending one");
  v.field(
      "blocked_wait_s", c.mission.blocked_wait_s, between(0.0, 1e4),
      "blocked passages: with no path once a new one is marked, stand this long for it to clear "
      "(sim s; 0: no wait)");
  v.field("blocked_persist_s", c.mission.blocked_persist_s, between(0.0, 1e4),
          "blocked passages: seen on every scan this long before it is marked (sim s)");
  v.field("blocked_min_map_distance_m", c.mission.blocked_min_map_distance_m, between(0.0, 10.0),
          "blocked passages: returns this close to a wall of the planning map are the map's (m)");
  v.field("marble_mask_margin_m", c.mission.marble_mask_margin_m, between(0.0, 10.0),
          "lidar returns this close to a mapped marble's surface are not obstacles (m)");
}

// mission: stuck recovery, relocalization, Q-learning, video and the time limit.
template <class Visitor, class ConfigT>
void visitMissionRecoveryKeys(ConfigT& c, Visitor& v) {
  v.field("stuck_window_s", c.mission.stuck_window_s, aboveUpTo(0.0, 1e4),
          "window of the stuck test (sim s)");
  v.field("stuck_distance_m", c.mission.stuck_distance_m, between(0.0, 100.0),
          "moving less than this in the window while driving means stuck (m)");
  v.field("backoff_s", c.mission.backoff_s, between(0.0, 100.0),
          "when stuck, turn on the spot towards open space this long at most, then replan (s)");
  v.field("backoff_heading_tolerance_rad", c.mission.backoff_heading_tolerance_rad,
          between(0.0, 3.1416), "the back-off turn ends this close to the open bearing (rad)");
  v.field("backoff_open_half_window_beams", c.mission.backoff_open_half_window_beams,
          between(0, 1000),
          "open space: the beam whose range summed with this many neighbours each side is longest");
  v.field("lost_position_sd_m", c.mission.lost_position_sd_m, aboveUpTo(0.0, 1e3),
          "position spread of the estimate above which the robot stops to relocalize (m)");
  v.field("settled_sd_share", c.mission.settled_sd_share, between(0.0, 1.0),
          "relocalized when the spread is at most this share of lost_position_sd_m");
  v.field("relocalize_turn_rate_rad_s", c.mission.relocalize_turn_rate_rad_s, between(0.0, 10.0),
          "turn rate while relocalizing (rad/s)");
  v.field("relocalize_timeout_s", c.mission.relocalize_timeout_s, aboveUpTo(0.0, 1e5),
          "give up relocalizing and carry on after this (sim s)");
  v.field("qlearn_clusters", c.mission.qlearn_clusters, between(2, 20),
          "--route qlearn: rooms grouped into at most this many road-map nodes");
  v.field("qlearn_episodes", c.mission.qlearn_episodes, between(1, 100000000),
          "--route qlearn: Q-learning training episodes");
  v.field("video_frame_interval_s", c.mission.video_frame_interval_s, aboveUpTo(0.0, 1e4),
          "--video and --gui: sim seconds between frames");
  v.field("repeat_route", c.mission.repeat_route, anyValue(),
          "soak runs: start the route again when it is done (never mission_complete)");
  v.field("time_limit_factor", c.mission.time_limit_factor, between(1.0, 100.0),
          "sim.duration_s 0: the mission's time limit is this x its route's nominal time "
          "(geodesic length at half the cruise speed + a look-around per node), at least 3600 s");
}

// mission: issue #18's strategies.
template <class Visitor, class ConfigT>
void visitMissionStrategyKeys(ConfigT& c, Visitor& v) {
  v.field("view_turns", c.mission.view_turns, anyValue(),
          "at a node turn only as far as the places in view no frame has covered require, not "
          "look_turn_deg");
  v.field("skip_seen_nodes", c.mission.skip_seen_nodes, anyValue(),
          "pass over a route node whose view holds nothing unseen");
  v.field("fetch_on_the_way", c.mission.fetch_on_the_way, anyValue(),
          "fetch a mapped marble where it costs least in the rest of the route, not after "
          "look-arounds within fetch_radius_m");
  v.field("marbles_known", c.mission.marbles_known, anyValue(),
          "the robot is told marbles.count: the mission ends when that many are collected");
  v.field("fetch_min_observations_at_end", c.mission.fetch_min_observations_at_end,
          between(1, 1000),
          "when the route is done, pending marbles seen at least this often are fetched too");
  v.field("switch_settle_s", c.mission.switch_settle_s, between(0.0, 60.0),
          "skip_seen_nodes, fetch_on_the_way: a goal changed mid-leg, stop this long first (s)");
  v.field("view_fov_margin_deg", c.mission.view_fov_margin_deg, between(0.0, 45.0),
          "view_turns: the camera field's edges count this much less (deg)");
  v.field("view_frame_range_m", c.mission.view_frame_range_m, between(0.0, 100.0),
          "view_turns, skip_seen_nodes: a frame covers places up to this far (m; at least "
          "rooms.coverage_range_m)");
  v.field("view_min_unseen_m2", c.mission.view_min_unseen_m2, between(0.0, 100.0),
          "view_turns, skip_seen_nodes: unseen area of a 5-degree bearing bin worth turning or "
          "driving for (m^2)");
  v.field("view_whole_marble", c.mission.view_whole_marble, anyValue(),
          "view_turns, skip_seen_nodes: a frame covers a place only when a marble's whole width "
          "there is in its field and in line of sight");
}

template <class Visitor, class ConfigT>
void visitMissionSection(ConfigT& c, Visitor& v) {
  v.section("mission");
  v.field("look_turn_deg", c.mission.look_turn_deg, between(0.0, 720.0),
          "turn on the spot at each node (deg)");
  v.field("look_turn_rate_rad_s", c.mission.look_turn_rate_rad_s, aboveUpTo(0.0, 10.0),
          "turn rate while looking around (rad/s)");
  v.field("frame_rate_turning_hz", c.mission.frame_rate_turning_hz, between(0.0, 100.0),
          "camera frames per sim second while looking around a node");
  v.field("frame_rate_approach_hz", c.mission.frame_rate_approach_hz, between(0.0, 100.0),
          "camera frames per sim second while driving to a marble");
  v.field("frame_rate_driving_hz", c.mission.frame_rate_driving_hz, between(0.0, 100.0),
          "camera frames per sim second while driving between nodes");
  v.field("fetch_min_observations", c.mission.fetch_min_observations, between(1, 1000),
          "detections of a mapped marble before it is worth fetching");
  v.field("fetch_radius_m", c.mission.fetch_radius_m, between(0.0, 1e4),
          "after a look-around, fetch mapped marbles this close (m); the rest at the end");
  v.field("fetch_reach_m", c.mission.fetch_reach_m, aboveUpTo(0.0, 10.0),
          "a marble counts as fetched when the estimate is this close to it (m)");
  v.field("collector_reach_allowance_m", c.mission.collector_reach_allowance_m, between(0.0, 10.0),
          "the collector's report counts for a pending marble within touching distance + this (m)");
  v.field("max_attempts", c.mission.max_attempts, between(1, 100),
          "plans per goal (node or marble) before it is skipped");
  v.field("wide_clearance_margin_m", c.mission.wide_clearance_margin_m, between(0.0, 10.0),
          "paths first try to keep robot radius + this from walls (m)");
  v.field("comfortable_margin_share", c.mission.comfortable_margin_share, between(0.0, 1.0),
          "second try and look-out points keep robot radius + this share of the wide margin");
  v.field("clearance_cost_weight", c.mission.clearance_cost_weight, between(0.0, 100.0),
          "narrower legs keep toward the wide clearance: a metre at the bare one costs 1 + this "
          "(0: off)");
  v.field("valid_place_search_m", c.mission.valid_place_search_m, between(0.0, 10.0),
          "a start, goal or look-out point inside its clearance moves up to this far (m)");
  v.field("fine_lattice_cell_m", c.mission.fine_lattice_cell_m, between(0.0, 1.0),
          "a leg the grid planner finds no path for at the bare clearance is searched again on a "
          "lattice this fine (m; 0: not): a passage a little wider than the clearance can fall "
          "between the 0.1 m lattice's nodes");
  visitMissionAvoidanceKeys(c, v);
  visitMissionMarbleCheckKeys(c, v);
  visitMissionRecoveryKeys(c, v);
  visitMissionStrategyKeys(c, v);
}

template <class Visitor, class ConfigT>
void visitEnvSection(ConfigT& c, Visitor& v) {
  v.section("env");
  v.field("decision_period_s", c.env.decision_period_s, aboveUpTo(0.0, 60.0),
          "Python Env: an action is held this long (s, rounded to whole ticks, at least one)");
  v.field("time_limit_s", c.env.time_limit_s, aboveUpTo(0.0, 1e7),
          "Python Env: sim time at which an episode is truncated (s)");
  v.field("marble_reward", c.env.marble_reward, between(0.0, 1e6),
          "Python Env: reward per marble collected");
  v.field("collision_penalty", c.env.collision_penalty, between(0.0, 1e6),
          "Python Env: subtracted per new collision with a wall");
  v.field("time_penalty_per_s", c.env.time_penalty_per_s, between(0.0, 1e6),
          "Python Env: subtracted per sim second");
  v.field("terminate_on_collision", c.env.terminate_on_collision, anyValue(),
          "Python Env: a collision ends the episode (terminated)");
  v.field("max_detections", c.env.max_detections, between(0, 100),
          "Python Env: rows of the detections observation (nearest first)");
}

template <class Visitor, class ConfigT>
void visitWorldSection(ConfigT& c, Visitor& v) {
  v.section("world");
  v.field("profile", c.world.profile, anyValue(),
          "clean: the world is the map; realistic: the keys below apply (issue #19)");
  v.field("unmapped_boxes", c.world.unmapped_boxes, between(0, 1000),
          "realistic: boxes and chairs not in the map, at random free places");
  v.field("unmapped_box_min_m", c.world.unmapped_box_min_m, aboveUpTo(0.0, 10.0),
          "realistic: smallest side of an unmapped box (m)");
  v.field("unmapped_box_max_m", c.world.unmapped_box_max_m, aboveUpTo(0.0, 10.0),
          "realistic: largest side of an unmapped box (m)");
  v.field("moved_obstacle_share", c.world.moved_obstacle_share, between(0.0, 1.0),
          "realistic: share of the map's free-standing obstacles moved");
  v.field("moved_obstacle_max_m", c.world.moved_obstacle_max_m, between(0.0, 10.0),
          "realistic: farthest move of such an obstacle, each axis (m)");
  v.field("closed_door_share", c.world.closed_door_share, between(0.0, 1.0),
          "realistic: share of the map's doors closed in the world though open in the map");
  v.field("people", c.world.people, between(0, 100), "realistic: walking people");
  v.field("person_radius_m", c.world.person_radius_m, aboveUpTo(0.0, 2.0),
          "realistic: a person's radius (m)");
  v.field("person_speed_m_s", c.world.person_speed_m_s, between(0.0, 5.0),
          "realistic: walking speed (m/s)");
  v.field("person_pause_s", c.world.person_pause_s, between(0.0, 1e4),
          "realistic: a person stands this long at each place it walks to (s)");
  v.field("lidar_dropout_probability", c.world.lidar_dropout_probability, between(0.0, 1.0),
          "realistic: a beam returns nothing (reads beyond range_max)");
  v.field("lidar_short_return_probability", c.world.lidar_short_return_probability,
          between(0.0, 1.0), "realistic: a spurious return, uniform short of the surface");
  v.field("lidar_mixed_pixel_probability", c.world.lidar_mixed_pixel_probability, between(0.0, 1.0),
          "realistic: a beam at a depth edge reads between the two surfaces");
  v.field("lidar_depth_edge_m", c.world.lidar_depth_edge_m, between(0.0, 100.0),
          "realistic: neighbouring true ranges this far apart make a depth edge (m)");
  v.field("glass_walls", c.world.glass_walls, anyValue(),
          "realistic: the map's glass_image cells stop the robot but give the lidar no echo "
          "(off, or clean: glass is an ordinary wall)");
  v.field("camera_noise_stddev", c.world.camera_noise_stddev, between(0.0, 255.0),
          "realistic: Gaussian pixel noise (grey levels)");
  v.field("camera_gain_stddev", c.world.camera_gain_stddev, between(0.0, 1.0),
          "realistic: per-frame brightness gain, relative");
  v.field("camera_offset_stddev", c.world.camera_offset_stddev, between(0.0, 255.0),
          "realistic: per-frame exposure offset (grey levels)");
  v.field("camera_blur_px_per_rad_s", c.world.camera_blur_px_per_rad_s, between(0.0, 100.0),
          "realistic: horizontal motion blur length per rad/s of turn rate (px)");
  v.field("distractor_red_objects", c.world.distractor_red_objects, between(0, 1000),
          "realistic: red boxes and cylinders that are not marbles");
  v.field("distractor_spheres", c.world.distractor_spheres, between(0, 1000),
          "realistic: spheres of another colour than the marbles'");
  // ---- module sections: each module adds its section above this line ----
}

/// Calls visitor.section(name) then visitor.field(key, member, range, description) for each key.
/// Members may be double, int, std::uint64_t, bool or std::string (strings take anyValue()).
template <class Visitor, class ConfigT>
void visitConfig(ConfigT& c, Visitor& v) {
  visitSimSection(c, v);
  visitRobotSection(c, v);
  visitMotorSection(c, v);
  visitOdometrySection(c, v);
  visitLidarSection(c, v);
  visitMarblesSection(c, v);
  visitMapSection(c, v);
  visitWanderSection(c, v);
  visitOutputSection(c, v);
  visitCameraSection(c, v);
  visitVisionSection(c, v);
  visitLocalizationSection(c, v);
  visitRoomsSection(c, v);
  visitPlanningSection(c, v);
  visitControlSection(c, v);
  visitAvoidanceSection(c, v);
  visitMissionSection(c, v);
  visitEnvSection(c, v);
  visitWorldSection(c, v);
}

}  // namespace marblebot::config_schema
