#pragma once
// Run configuration: plain structs with units and defaults (STYLE.md habit 3). The defaults
// here equal config/default.yaml; a test checks that they agree. Read and validated once by
// loadConfig(), which names the file, key and value of anything wrong (InputError).
#include <cstdint>
#include <string>
#include <vector>

namespace marblebot {

/// The time limit of a run that leaves it to the behaviour (sim.duration_s 0) when the
/// behaviour names none, and the least a mission's own limit is (sim s).
inline constexpr double kDefaultTimeLimitS = 3600.0;

/// Simulation loop.
struct SimConfig {
  double dt_s = 0.01;  ///< fixed tick (s), sim time only
  /// Time limit of a run (sim s). 0: the behaviour's own (a mission: mission.time_limit_factor
  /// x its route's nominal time, at least kDefaultTimeLimitS), else kDefaultTimeLimitS.
  double duration_s = 0.0;
  std::uint64_t seed = 1;  ///< run seed; every random stream derives from it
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
  /// Cast beams with Box2D's world ray cast (its tree of wall boxes: about 2x faster on
  /// bigworld's 255 boxes); false casts them on the grid (exact traversal plus ray-sphere tests
  /// for marbles). tests/sim/lidar_test checks that the two agree.
  bool box2d_ray_cast = true;
  /// With box2d_ray_cast true, choose the caster per map by a deterministic cost model (issue
  /// #14: estimated work per beam of each caster from the map alone, constants fitted on
  /// bigworld and generated scan plans; src/sim/simulator.cpp); false: Box2D whatever the map.
  bool caster_by_cost = true;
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
  /// Exploration: after driving a random time in [explore_min_s, explore_max_s] (sim s, drawn
  /// from the behaviour's RandomStream) it turns into a randomly chosen side opening of the
  /// scan (beams at least gap_range_m long, wide enough for the robot), so it leaves corridors
  /// through doors instead of shuttling along them.
  double explore_min_s = 1.0;
  double explore_max_s = 3.0;
  double gap_range_m = 2.0;
  /// The opening taken is the one nearest a preferred direction (odometry-free: the heading is
  /// dead-reckoned from its own turn commands), redrawn every 0.5-1.5 x this (sim s), so the
  /// robot crosses rooms and corridors instead of random-walking inside one room.
  double heading_change_s = 60.0;
  double explore_random_share = 0.1;  ///< share of openings taken at random instead
  /// 2: a return counts only when a neighbouring beam's return backs it (within 0.1 m in
  /// range), so a lone spurious lidar return does not stop the robot; 1: every return counts.
  int min_beams = 1;
};

/// Output files.
struct OutputConfig {
  double trajectory_rate_hz = 10.0;  ///< rows per sim second in trajectory.csv and the .tum files
  int overview_max_px = 1600;        ///< longest side of overview.png
};

/// Robot camera (rendered by the simulator, read by vision): OpenCV pinhole model with Brown
/// distortion (k1, k2, p1, p2, k3) in focal-normalised coordinates; fx = fy from the horizontal
/// FOV (seed section 7.1: f = width / (2 tan(hfov / 2)) = 277.2 px). Pixel centres at integer
/// coordinates (OpenCV). Mounting in the robot frame; pitch down positive.
struct CameraConfig {
  int width_px = 320;
  int height_px = 240;
  double hfov_rad = 1.047;
  double cx_px = 160.0;
  double cy_px = 120.0;
  double k1 = 0.25;
  double k2 = -0.12;
  double p1 = -0.00028;
  double p2 = -0.00005;
  double k3 = 0.0;
  double mount_x_m = 0.1;       ///< forward offset of the optical centre from the robot centre
  double mount_height_m = 0.4;  ///< optical centre above the floor
  double pitch_rad = 0.0;       ///< tilt of the optical axis, down positive
  double rate_hz = 5.0;         ///< frames per sim second
  double wall_height_m = 2.5;   ///< walls extruded from the map to this height
  double max_range_m = 40.0;    ///< walls farther than this along a ray are not drawn (sky)
  double noise_stddev = 0.0;    ///< Gaussian pixel noise (grey levels, 0 = none)
  int marble_b = 40;            ///< marble albedo (BGR, 0..255): one distinct colour
  int marble_g = 40;
  int marble_r = 220;
};

/// Marble vision (robot stack): undistort, Hough circles on a marble-colour contrast image,
/// sub-pixel limb refinement, range/bearing, marble map.
struct VisionConfig {
  bool hough_gradient_alt = false;      ///< false: HOUGH_GRADIENT, true: HOUGH_GRADIENT_ALT
  double blur_sigma_px = 1.0;           ///< Gaussian blur before Hough
  double canny_threshold = 60.0;        ///< Hough param1 (upper Canny threshold)
  double accumulator_threshold = 12.0;  ///< Hough param2 (gradient_alt: circle perfectness < 1)
  double min_radius_px = 3.0;
  double max_radius_px = 200.0;
  double min_centre_distance_px = 6.0;
  int max_edge_pixels = 12000;       ///< frames with more edges are rejected (bounds Hough's cost)
  int max_circles = 20;              ///< Hough candidates examined per frame
  double min_colour_fraction = 0.7;  ///< of the pixels inside a circle matching the marble colour
  int marble_b = 40;                 ///< expected marble colour (BGR)
  int marble_g = 40;
  int marble_r = 220;
  double marble_radius_m = 0.5;      ///< known marble radius
  double max_range_m = 12.0;         ///< detections farther than this are dropped
  double map_gate_m = 1.0;           ///< a detection within this of a mapped marble is associated
  double bearing_sigma_rad = 0.003;  ///< bearing measurement noise for the map
  double range_sigma_rel = 0.01;     ///< relative range noise for the map
  double robust_loss_scale = 2.0;    ///< Huber loss scale (in sigmas)
  /// A detection whose centre is closer to a wall than this share of the marble radius is
  /// dropped (the map rules it out: vision/marble_vision.h).
  double min_centre_clearance_fraction = 0.8;
  // Rejecting what is red but not a marble, or a sphere but not red (issue #19; the detector's
  // header explains each test).
  /// Largest angle between the chroma (colour minus its grey level) of a candidate's coloured
  /// pixels and the marble's (rad): another hue (orange, magenta) is not a marble.
  double max_hue_difference_rad = 0.12;
  /// Smallest saturation (chroma length over grey level) of a candidate's coloured pixels, as a
  /// share of the marble colour's: a paler object of the marble's hue is not a marble.
  double min_saturation_fraction = 0.5;
  /// Also apply the two checks below (shape, size against the ground). Off by default: on the
  /// clean world they drop a few true views (two marbles overlapping in the image, a limb cut by
  /// a wall's edge), which changes clean runs; the realistic world's red boxes and cylinders
  /// need them (eval hough --world realistic turns them on).
  bool check_shape_and_ground = false;
  /// Largest RMS residual of the limb's cone fit as a share of the fitted half-angle: the
  /// outline of a box or a cylinder is no circle.
  double max_limb_rms_fraction = 0.012;
  /// Added to that bound, as a length in the image (px): far marbles' limbs are no finer.
  double limb_rms_floor_px = 0.1;
  /// Largest error of the fitted centre's height above the floor, as a share of the marble
  /// radius (a marble's centre is one radius up): image size and image row disagree for a
  /// sphere of another size, or for a box or cylinder.
  double max_centre_height_error_fraction = 0.08;
};

/// Monte Carlo localization (issue #5; include/marblebot/localization/monte_carlo_localizer.h
/// documents each parameter's meaning and source). Units: m, rad unless named _deg.
struct LocalizationConfig {
  int min_particles = 500;             ///< KLD lower bound
  int max_particles = 20000;           ///< KLD upper bound (also the size of a global start)
  int global_candidates = 2000000;     ///< uniform poses scored against the first scan (global)
  double global_sigma_hit_m = 0.3;     ///< wide likelihood field to find global / random poses
  int global_coarse_stride = 4;        ///< global search: candidates first scored on every Nth beam
  int global_shortlist_factor = 4;     ///< ... the best (this x max_particles) again on all beams
  double climb_step_m = 0.2;           ///< coordinate ascent: first x-y step (m), halved per level
  int climb_levels = 4;                ///< ... number of step sizes (0.2, 0.1, 0.05, 0.025 m)
  double climb_fine_step_m = 0.05;     ///< ... steps up to this climb on the narrow field (m)
  double climb_turn_rad_per_m = 0.35;  ///< ... heading step per metre of x-y step (rad/m)
  int climb_max_moves = 4;             ///< ... moves per step size at most
  double alpha1 = 0.005;               ///< rotation noise from rotation (sd form, -)
  double alpha2 = 0.01;                ///< rotation noise from translation (rad^2/m^2)
  double alpha3 = 0.002;               ///< translation noise from translation (-)
  double alpha4 = 0.001;               ///< translation noise from rotation (m^2/rad^2)
  double motion_min_translation_m = 0.01;  ///< shorter odometry moves have no direction (rot1 0)
  int max_beams = 60;                      ///< beams used per update (evenly subsampled)
  double sigma_hit_m = 0.08;               ///< likelihood-field Gaussian width
  double z_hit = 0.9;                      ///< weight of the hit component
  double z_rand = 0.1;                     ///< weight of the random component (marbles, clutter)
  double beam_exponent = 0.3;              ///< per-beam log-likelihood scale (beams are correlated)
  double global_beam_exponent = 0.03;      ///< same while localizing globally or recovering
  double update_min_distance_m = 0.1;      ///< travel that triggers an update
  double update_min_angle_deg = 6.0;       ///< turn that triggers an update
  double resample_ess_fraction = 0.5;      ///< resample when ESS < fraction * particles
  double kld_epsilon = 0.05;               ///< KLD bound on the KL divergence
  double kld_z = 2.33;                     ///< standard normal quantile (0.99)
  double kld_bin_m = 0.5;                  ///< KLD histogram bin, x and y
  double kld_bin_deg = 10.0;               ///< KLD histogram bin, heading
  double alpha_slow = 0.001;               ///< long-term likelihood average rate
  double alpha_fast = 0.1;                 ///< short-term likelihood average rate
  double recovery_threshold = 0.2;  ///< inject when w_fast / w_slow falls below this (Thrun: 1)
  int recovery_candidates = 20;     ///< an injected particle is the best of this many poses
  double collapse_recovery_probability = 0.5;  ///< injection probability after a weight collapse
  double free_space_clearance_m = 0.25;        ///< random poses keep this clearance from walls
  double initial_stddev_m = 0.1;               ///< initialiseAt default spread (runner), x and y
  double initial_stddev_deg = 5.0;             ///< same, heading
  int initial_particles = 1000;  ///< particles of a start from a known pose (within min..max)
  double tracking_cluster_weight = 0.9;      ///< status tracking: dominant cluster's share above
  double tracking_spread_m = 0.5;            ///< ... its sqrt(var x + var y) below this (m)
  double tracking_heading_spread_rad = 0.2;  ///< ... its heading standard deviation below (rad)
  double relocalize_inlier_m = 0.15;         ///< a beam fits when its endpoint is this near a wall
  double relocalize_fraction = 0.5;          ///< poor fit: fewer beams than this share fit
  /// A beam that does not fit and ends this much short of the wall the map shows from the
  /// estimate is an unmapped obstacle (a box, a person, a marble), left out of the share that
  /// decides a relocalization (0: every beam counts); issue #19.
  double relocalize_short_gate_m = 0.3;
  /// The fit among those beams is poor below this share (0: relocalize_fraction). A wrong pose
  /// in a look-alike office leaves 60-80% of them fitting, a right one in the realistic world
  /// 85% or more (issue #19; robust.yaml sets 0.8).
  double relocalize_map_fraction = 0.0;
  /// Every beam counts when more than this share ends beyond the map's wall by
  /// relocalize_short_gate_m: what a wrong pose gives and an unmapped obstacle never.
  double relocalize_long_share = 0.2;
  /// An update that fits takes this many off the poor-fit streak (0: it ends the streak). A wrong
  /// pose near the threshold fits now and then, and a streak that ends on each left kidnapped
  /// robots unnoticed for minutes (issue #19).
  int relocalize_streak_leak = 0;
  int relocalize_updates = 10;  ///< consecutive poor-fit updates that start a global search
  /// ... while the filter tracks from a given start pose and has run no global search since
  /// (0: relocalize_updates). Such a pose is wrong only when the robot was kidnapped, where a
  /// global start converges in a look-alike place now and then: a crowd of unmapped obstacles
  /// left a pose tracked to 2 cm fitting poorly for 4 s, and the search put it 52 m away
  /// (issue #19, bigworld tracking seed 5, 10 updates), while a wrong global start on office_5
  /// must be left soon (seed 7, 15 updates: not within 30 s).
  int relocalize_known_start_updates = 0;
  double relocalize_travel_m = 0.5;   ///< ... while driving this far (or 4x the updates turning)
  int relocalize_turning_factor = 4;  ///< that 4x: relocalize_updates x this without the travel
  double relocalize_candidate_share = 0.5;  ///< candidates' weight share (current keep the rest)
  /// A relocalization also scores this many poses near the current particles (within
  /// relocalize_local_radius_m and relocalize_local_heading_deg of a random one) among the
  /// uniform candidates: a robot shoved or slipping against an obstacle is most likely near
  /// where it thought, and a look-alike room 24 m away won over its true pose 0.7 m off
  /// (issue #19, office_2 seed 2). 0: none.
  int relocalize_local_candidates = 0;
  double relocalize_local_radius_m = 1.5;      ///< ... within this of a current particle (m)
  double relocalize_local_heading_deg = 30.0;  ///< ... and this of its heading (deg)
  int global_confirm_updates = 30;          ///< global mode ends after this many converged updates
  double global_confirm_weight = 0.95;      ///< converged: dominant cluster's share above this
  double global_confirm_spread_m = 0.2;     ///< ... its sqrt(var x + var y) below this (m)
  double global_confirm_heading_deg = 5.0;  ///< ... its heading standard deviation below (deg)
  int global_min_particles = 1000;          ///< KLD lower bound while localizing globally
  int hypothesis_min_particles = 50;        ///< after a global search: particles per hypothesis
  double hypothesis_min_weight = 1e-4;      ///< ... a cluster with this weight share or more is one
  double hypothesis_floor_share = 0.5;      ///< ... their floors take at most this of max_particles
};

/// Rooms (issue #3): decomposition, viewpoint nodes, coverage, route ordering.
struct RoomsConfig {
  double node_merge_distance_m = 1.25;  ///< nodes closer than this merge (seed: 25 px at 5 cm)
  double coverage_range_m = 8.0;        ///< the camera's useful detection range for coverage
  double clearance_margin_m = 0.05;     ///< extra clearance beyond robot.radius_m for nodes/paths
  double sliver_width_m = 0.3;          ///< cells narrower than this merge into a neighbour
  int speck_max_cells = 4;              ///< wall / free specks up to this many cells are cleaned
  double geodesic_cell_m = 0.2;         ///< cell of the grid the route's shortest paths run on
  int tsp_restarts = 64;                ///< multi-start count of the tsp route
  bool prune_redundant_nodes = true;    ///< drop nodes whose view adds nothing to the others'
};

/// Paths between nodes (issue #3): OMPL RRT-Connect, simplified and smoothed.
struct PlanningConfig {
  /// grid (A* on the clearance lattice, pulled taut; the default, by measurement:
  /// docs/planning.md), rrt_connect or lazy_prm_star (OMPL, bounded by max_iterations).
  std::string algorithm = "grid";
  double grid_cell_m = 0.1;    ///< grid: lattice spacing, rounded to whole map cells (m)
  int max_iterations = 20000;  ///< rrt_connect / lazy_prm_star: planner iterations per query
  bool simplify = true;        ///< rrt_connect / lazy_prm_star: OMPL's shortcutting
};

/// Open-loop timed commands and the path follower (issue #4).
struct ControlConfig {
  double settle_s = 1.0;            ///< open loop: time after a command's end it may still coast
  double lookahead_min_m = 0.3;     ///< path follower: shortest pure-pursuit look-ahead
  double lookahead_time_s = 0.5;    ///< look-ahead grows by speed * this (s)
  double max_speed_m_s = 1.0;       ///< path follower's cruise speed
  double lateral_accel_m_s2 = 0.6;  ///< speed limit in curves: v^2 * curvature <= this
  double decel_m_s2 = 0.6;          ///< speed limit before corners and the goal
  double corner_speed_m_s = 0.15;   ///< speed at a sharp corner (>= 90 deg turn)
  double goal_tolerance_m = 0.1;    ///< arrived when this close to the last point
  double turn_in_place_rad = 0.5;   ///< heading error above which it turns on the spot
  double heading_gain = 2.5;        ///< turn rate per rad of heading error when turning in place
  /// A turn of at least this much (deg; summed over the vertices within the look-ahead at
  /// cruise speed) is driven to its first vertex before the robot turns: pure pursuit would
  /// cut inside it by a good part of the look-ahead, and paths run at the least clearance there.
  double sharp_turn_deg = 15.0;
  /// A corner that turns more than turn_in_place_rad is approached at corner_speed_m_s: the
  /// robot turns there on the spot, and a stop from the speed the linear rule allows (0.7 m/s at
  /// 33 deg) carries it 0.1-0.2 m past the vertex, into the jamb of the door it was turning
  /// into (issue #19). false: the corner speed falls linearly with the turn up to 90 deg.
  bool slow_for_spot_turns = false;
  /// Pure pursuit's arc is computed to a look-ahead point at least this far away (m; 0: as near
  /// as it is). The look-ahead point held at a corner vertex comes within centimetres of the
  /// robot, where a few degrees of heading error ask for the largest turn rate: the robot
  /// swerves and, with its motors' lag, leaves the path by 0.1 m (issue #19).
  double min_pursuit_chord_m = 0.0;
  /// > 0: at a vertex where the path has less than this room beside the robot (its clearance
  /// beyond the robot's radius, given with the path; m), the robot turns on the spot from
  /// narrow_turn_in_place_rad of heading error: pure pursuit rounds a held corner outside the
  /// path by a share of its look-ahead, and with the motors' lag a 22 degree corner 0.25 m
  /// before a 0.75 m door swung 0.11 m out, into the jamb 0.125 m off (issue #19). 0: off.
  double narrow_room_m = 0.0;
  double narrow_turn_in_place_rad = 0.2;  ///< the turn_in_place_rad of narrow vertices
  /// The turn at the vertex the look-ahead point is held at is measured from the direction the
  /// robot comes to it in, not from the path's leg before it: a robot pushed off its path
  /// arrives there at a slant and has more to turn than the path does (issue #19).
  bool held_turn_from_heading = false;
  /// The turn over the turn window (sharp_turn_deg, the corner speeds) is the largest heading
  /// change from the vertex within it, not the net one: a path that jogs sideways into a door
  /// (two opposite turns 0.4 m apart) otherwise nets out to a straight, and the robot took it at
  /// cruise speed into the jamb (office_2 seed 3 of issue #19).
  bool turn_window_peak = false;
};

/// Fuzzy obstacle avoidance (issue #4): rules in an FLL file, plus the escape state.
struct AvoidanceConfig {
  std::string rules_file = "config/avoidance.fll";  ///< relative paths: against the data dir
  double centre_fraction = 0.2;         ///< share of the lidar's field of view in the centre
  double escape_enter_m = 0.55;         ///< centre range that starts turning in place
  double escape_exit_m = 1.1;           ///< centre range that ends it
  double escape_turn_rate_rad_s = 1.5;  ///< turn rate while escaping
};

/// The mission (issue #8): how the robot stack strings the modules together. Units: m, s, rad
/// unless named otherwise.
struct MissionConfig {
  double look_turn_deg = 320.0;  ///< turn on the spot at each node (360 - camera FOV + overlap)
  double look_turn_rate_rad_s = 0.8;    ///< turn rate while looking around
  double frame_rate_turning_hz = 4.0;   ///< camera frames while looking around a node
  double frame_rate_approach_hz = 2.0;  ///< while driving to a marble
  double frame_rate_driving_hz = 1.0;   ///< while driving between nodes
  int fetch_min_observations = 2;       ///< a mapped marble seen this often is worth fetching
  double fetch_radius_m = 15.0;         ///< after a look-around, fetch mapped marbles this close
  double fetch_reach_m = 0.45;          ///< fetched when the estimate is this close to the marble
  /// The collector's report counts for the pending marble nearest the estimate whose centre is
  /// within robot radius + marble radius (touching) + this allowance for the estimate's error.
  double collector_reach_allowance_m = 0.3;
  int max_attempts = 3;                   ///< plans per goal (node or marble) before skipping it
  double wide_clearance_margin_m = 0.25;  ///< paths first try radius + this from walls
  /// The second try keeps radius + this share of wide_clearance_margin_m, and so does the
  /// look-out point of a node (a comfortable clearance; share, -).
  double comfortable_margin_share = 0.4;
  /// A leg that cannot keep a wider clearance still keeps off the walls where it can: with the
  /// grid planner, each metre at the bare clearance costs 1 + this, less the nearer it keeps
  /// to the wide clearance (0: off, the shortest path at the bare clearance; issue #19).
  double clearance_cost_weight = 0.0;
  /// A start, goal or look-out point inside its clearance moves to the nearest valid place
  /// within this distance (m).
  double valid_place_search_m = 0.75;
  /// A leg the grid planner finds no path for at the bare clearance is searched again on a
  /// lattice of this spacing (m; 0: not). The lattice's edges are checked against a bound that
  /// is up to half a cell diagonal pessimistic, so a passage 0.05 m wider than the clearance
  /// can fall between the nodes of the 0.1 m lattice: with a closed door marked, the way round
  /// through such a door was not found and a wing of office_7 was given up (issue #19).
  double fine_lattice_cell_m = 0.0;
  double avoidance_engage_m = 0.45;  ///< front range under which fuzzy avoidance takes over
  /// A return at least this much shorter than the map's ray along its beam is one the map does
  /// not explain (an obstacle worth avoiding; m).
  double avoidance_unexplained_m = 0.3;
  /// An unexplained return in the robot's own path engages avoidance too: ahead of the robot,
  /// within its radius plus this of its heading line and closer than its radius plus
  /// avoidance_engage_m (m; 0: only the centre sector counts). Unmapped boxes and people met at
  /// a slant stay out of the centre sector until the robot touches them (issue #19).
  double avoidance_corridor_margin_m = 0.0;
  /// > 0: the speed is held to what stops the robot (at control.decel_m_s2) this far short of
  /// touching the nearest return the map does not explain in its corridor ahead (its radius
  /// plus avoidance_corridor_margin_m of its heading line; m; 0: off). Avoidance takes over only
  /// avoidance_engage_m short of an obstacle, too late at cruise speed for a person walking
  /// head-on at 1 m/s (office_5 seed 3 of issue #19 drove into one).
  double slow_for_unexplained_m = 0.0;
  /// Any return, mapped or not, ahead of the robot closer than its radius plus
  /// kContactAheadM (0.15 m) and within its radius plus this of its heading line engages
  /// avoidance: the robot is about to touch it (m; 0: off). Paths keep a few centimetres more
  /// than the radius in tight places, and the follower's tracking error grazed desk edges there.
  double avoidance_contact_margin_m = 0.0;
  /// 2: an unexplained return engages avoidance only when a neighbouring beam's return backs it
  /// (unexplained too, within 0.1 m in range): a lone spurious return does not (issue #19). 1:
  /// any return (the default: 2 changes clean runs a little, at edges the map's ray misses).
  int avoidance_min_beams = 1;
  /// false: a turn on the spot is left as the path follower commands it (a round robot turning
  /// in place touches nothing new; the gate, sweeping with the heading, engaging on what stands
  /// beside the robot can hold it turning to and fro for good; issue #19). true: shaped too.
  bool avoidance_on_spot_turns = true;
  /// > 0: where the estimate is closer than the robot's radius + this to a wall of the planning
  /// map (a doorway, a corner the path passes at the planner's bare clearance), the follower's
  /// command is slowed to near_wall_speed_m_s, its curvature kept: at cruise speed its tracking
  /// error grazed such corners (issue #19). 0: off (the default: it changes clean runs).
  double near_wall_margin_m = 0.0;
  double near_wall_speed_m_s = 0.4;  ///< the speed there (m/s)
  /// Lidar returns the map does not explain across the path ahead, seen there for a while (a door
  /// closed in the world, a box, a standing person; not a marble) are marked blocked in the
  /// mission's planning map and the leg replanned; what only that passage led to is skipped with
  /// the reason (issue #19; src/mission/blocked_passages.h).
  bool blocked_passages = true;
  /// With blocked_passages: the map's doorways (map/doorways.h) within lidar range are judged on
  /// every scan from the beams through them; one whose beams end at it for 10 scans (a closed
  /// door) is marked blocked like a passage, whether or not the path leads through it
  /// (src/mission/doorway_watch.h; false: only what lies across the path ahead is found).
  bool watch_doorways = false;
  /// With blocked_passages: when the robot is stuck, the returns the planning map does not
  /// explain within 1 m of its hull (those of the marbles still to fetch left out) are marked
  /// blocked like a passage before it backs off, so the replanned leg keeps its clearance from
  /// what held it; taken back when seen through, like any blockage. A red cylinder beside the
  /// path, too narrow to be marked across it, held a robot slowed by slow_for_unexplained_m at
  /// avoidance's reach, the follower and avoidance turning it to and fro (issue #19: office_9
  /// seed 1, 77 back-offs in 5000 s). false: the same leg is replanned.
  bool mark_when_stuck = false;
  double blocked_corridor_margin_m = 0.1;  ///< the path's corridor: robot radius + this (m)
  double blocked_look_ahead_m = 3.0;       ///< how far along the path ahead it looks (m)
  double blocked_min_width_m = 0.1;        ///< the returns span at least this (m)
  /// Returns within this RMS of a circle of the marble's radius (vision.marble_radius_m, +-
  /// blocked_marble_radius_tolerance_m) are a marble not mapped yet, not a blockage (m).
  double blocked_marble_rms_m = 0.02;
  double blocked_marble_radius_tolerance_m = 0.15;
  int blocked_min_returns = 3;     ///< returns in the corridor, at least
  double blocked_persist_s = 1.0;  ///< seen on every scan this long: confirmed (s)
  /// Returns this close to a wall of the (planning) map are the map's (m).
  double blocked_min_map_distance_m = 0.1;
  /// A goal with no path once a new blockage is marked: the robot first stands this long, in
  /// case the blockage is someone who walks on (taken back when seen through), before the goal
  /// is left for later (s; 0: no wait).
  double blocked_wait_s = 10.0;
  /// A mapped marble still to fetch whose lidar returns (those within its radius + 0.3 m, the
  /// map's walls left out, at least 5, the scanner within 3 m) are not a circle of its radius
  /// (Kasa's fit, as for the blocked passages) on reject_unround_scans scans in a row is dropped
  /// from the robot's marble map: a red box or cylinder the detector took for a marble. Off by
  /// default: it changes clean runs (issue #19).
  bool reject_unround_marbles = false;
  int reject_unround_scans = 10;
  /// With reject_unround_marbles: avoidance masks from its scan only the marble being fetched
  /// and the pending marbles whose returns were round on some scan; one not judged yet (a red
  /// box or cylinder taken for a marble, mapped from afar) is avoided like any obstacle. Off:
  /// every pending marble is masked (the robot may touch one it passes, collecting it).
  bool mask_only_round_marbles = false;
  /// With mask_only_round_marbles: above 0, a marble counts as found round only when its
  /// returns' circle fitted them within this RMS (m) on at least two scans and on more scans
  /// than they were not round. A red box seen at a corner fits a circle of the marble's
  /// radius now and then, loosely (RMS 0.03-0.06 m; a marble's 0.004-0.02 m). 0: round once.
  double round_fit_max_rms_m = 0.0;
  /// With reject_unround_marbles: a scan on which the returns are round takes one off the count
  /// of scans in a row that were not, instead of starting it over (false: starts over).
  bool reject_unround_leak = false;
  /// With reject_unround_marbles: above 0, a scan also says "not round" when no marble could lie
  /// within this of its mapped position (m): every disc of its radius centred there (less
  /// 0.1 m at the edge, where a beam may be a mixed pixel) has beams through it that return
  /// well beyond it. A red cylinder or box smaller than a marble shows too short an arc for the
  /// circle check (issue #19: office_3 seed 4 fetched two such cylinders, 0.15 and 0.22 m in
  /// radius, mapped 0.35 and 0.68 m from their centres). 0: off.
  double see_through_search_m = 0.0;
  /// With mask_only_round_marbles: the marble being fetched is masked too, unless its returns
  /// were not round on at least two scans and on more scans than they were (closely) round: a
  /// red drum or box taken for a marble and fetched is then avoided like any obstacle, not
  /// driven into (false: the goal is always masked).
  bool unmask_doubted_goal = false;
  /// With mask_only_round_marbles: once the robot's centre is within this of the goal marble's
  /// mapped centre (m), the goal is masked only if its returns were judged round, like the other
  /// pending marbles: a red box fetched as a marble, never seen round, is avoided at contact
  /// range (0: off).
  double goal_round_proof_within_m = 0.0;
  /// With mask_only_round_marbles: the blocked-passage check spares only the marbles avoidance
  /// masks, not every pending one: a red box taken for a marble and not judged round can block
  /// the way (false: every pending marble is spared).
  bool blocked_spare_masked_only = false;
  double marble_mask_margin_m =
      0.2;                       ///< lidar returns this close to a mapped marble are not obstacles
  double stuck_window_s = 10.0;  ///< moved less than stuck_distance_m in this: stuck
  double stuck_distance_m = 0.2;
  double backoff_s = 3.0;  ///< when stuck, turn towards open space this long at most
  double backoff_heading_tolerance_rad = 0.15;  ///< the turn ends this close to the open bearing
  /// Open space: the beam whose range summed with this many neighbours each side is longest.
  int backoff_open_half_window_beams = 2;
  double lost_position_sd_m =
      0.35;  ///< estimate spread above which the robot stops and relocalizes
  /// Relocalized (settled) when the spread is at most this share of lost_position_sd_m (-).
  double settled_sd_share = 0.7;
  double relocalize_turn_rate_rad_s = 0.5;
  double relocalize_timeout_s = 60.0;   ///< give up relocalizing and carry on after this
  int qlearn_clusters = 16;             ///< --route qlearn: rooms grouped into at most this many
  int qlearn_episodes = 200000;         ///< --route qlearn: training episodes
  double video_frame_interval_s = 0.5;  ///< --video / --gui: sim seconds between frames
  /// Soak runs: when the route is done, start it again instead of completing (the mission then
  /// only ends at the time limit or on Ctrl-C).
  bool repeat_route = false;
  /// sim.duration_s 0: the mission's time limit is this x its route's nominal time (the
  /// route's geodesic length at half the follower's cruise speed, plus a look-around per
  /// node), at least kDefaultTimeLimitS.
  double time_limit_factor = 2.5;
  // Issue #18's strategy changes, each on its own so `eval mission` can show its gain. They are
  // off by default: on scan-like plans they cut the mission's time by more than half but, as
  // measured so far, cost marbles and collisions (README, "Efficiency"). eval mission's variant
  // issue-18 switches them all on, with look_turn_rate_rad_s 1.6, frame_rate_turning_hz 5 and
  // fetch_min_observations_at_end 1.
  /// At a node, turn only as far as the places in view that no camera frame has covered yet
  /// require (within rooms.coverage_range_m, the camera's field less view_fov_margin_deg),
  /// instead of look_turn_deg whatever was seen.
  bool view_turns = false;
  /// Pass over a route node whose view holds nothing unseen, instead of driving there.
  bool skip_seen_nodes = false;
  /// A mapped marble is fetched where it costs least in the rest of the route (at once when
  /// that is cheapest), instead of after each look-around when within fetch_radius_m.
  bool fetch_on_the_way = false;
  /// The robot is told how many marbles there are (marbles.count): the mission ends when the
  /// collector has reported that many (else when the route is done).
  bool marbles_known = false;
  /// When the route is done, pending marbles seen at least this often are fetched too (with
  /// view_turns fewer frames are taken at nodes; a marble seen once is worth the trip then).
  int fetch_min_observations_at_end = 2;
  /// skip_seen_nodes / fetch_on_the_way: a goal changed mid-leg, the robot stops this long
  /// before the new leg (s; a leg started at speed overshoots its first turn).
  double switch_settle_s = 1.0;
  double view_fov_margin_deg = 5.0;  ///< view_turns: the field's edges count this much less
  /// view_turns / skip_seen_nodes: a frame covers places up to this far (m; at least
  /// rooms.coverage_range_m, the range a node's view is asked within).
  double view_frame_range_m = 12.0;
  /// view_turns / skip_seen_nodes: unseen places of a 5-degree bearing bin worth turning or
  /// driving for (m^2); less is the rays' aliasing or slivers.
  double view_min_unseen_m2 = 0.25;
  /// view_turns / skip_seen_nodes: a frame covers a place only when a marble's whole width
  /// there is in the field and in line of sight (its two sides too, not only its centre).
  bool view_whole_marble = true;
};

/// The Python Env (issue #16; runner/agent_env.h): an external agent's action held for a
/// decision period, its reward and when an episode ends. Units: s unless named otherwise.
struct EnvConfig {
  double decision_period_s = 0.1;       ///< an action is held this long (rounded to whole ticks)
  double time_limit_s = 600.0;          ///< sim time at which an episode is truncated
  double marble_reward = 1.0;           ///< reward per marble collected
  double collision_penalty = 1.0;       ///< subtracted per new collision with a wall
  double time_penalty_per_s = 0.01;     ///< subtracted per sim second
  bool terminate_on_collision = false;  ///< a collision ends the episode (terminated)
  int max_detections = 8;               ///< rows of the detections observation (nearest first)
};

/// The simulated world against the map (issue #19). Profile "clean": the world is exactly the
/// map and the sensors have only their own noise (lidar.noise_stddev_m, camera.noise_stddev).
/// Profile "realistic": every value below applies (each 0 turns its effect off). The robot is
/// told none of it. Lengths in m, speeds in m/s, probabilities per beam or per frame.
struct WorldConfig {
  std::string profile = "clean";  ///< "clean" | "realistic"
  bool realistic() const { return profile == "realistic"; }
  // World vs map.
  int unmapped_boxes = 8;             ///< boxes and chairs not in the map, at random free places
  double unmapped_box_min_m = 0.3;    ///< smallest side of an unmapped box
  double unmapped_box_max_m = 0.8;    ///< largest side of an unmapped box
  double moved_obstacle_share = 0.5;  ///< share of the map's free-standing obstacles moved
  double moved_obstacle_max_m = 1.0;  ///< farthest such a move (each axis)
  double closed_door_share = 0.2;     ///< share of the map's doors closed in the world
  // People (src/sim/people.h): kinematic circles walking between random reachable free places
  // along their own paths, seen by the lidar and the camera; a contact one begins with the robot
  // is a collision only when the robot drove toward it (> 0.05 m/s), else a person contact.
  int people = 3;                 ///< walking people (moving obstacles)
  double person_radius_m = 0.25;  ///< a person as a circle
  double person_speed_m_s = 1.0;  ///< walking speed
  double person_pause_s = 2.0;    ///< a person stands this long at each place it walks to
  // Lidar.
  double lidar_dropout_probability = 0.02;       ///< a beam returns nothing (max range)
  double lidar_short_return_probability = 0.01;  ///< a spurious return short of the surface
  double lidar_mixed_pixel_probability = 0.5;    ///< a beam at a depth edge reads in between
  double lidar_depth_edge_m = 0.3;               ///< neighbouring ranges this far apart: an edge
  /// The map's glass (its YAML's glass_image) stops the robot but gives the lidar no echo and
  /// the camera no wall (both see through it); false, or the clean profile: an ordinary wall.
  bool glass_walls = true;
  // Camera.
  double camera_noise_stddev = 4.0;       ///< Gaussian pixel noise (grey levels)
  double camera_gain_stddev = 0.15;       ///< per-frame brightness gain, relative (1 +- this)
  double camera_offset_stddev = 8.0;      ///< per-frame exposure offset (grey levels)
  double camera_blur_px_per_rad_s = 4.0;  ///< horizontal motion blur length per turn rate
  int distractor_red_objects = 6;         ///< red boxes and cylinders that are not marbles
  int distractor_spheres = 4;             ///< spheres of another colour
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
  CameraConfig camera;
  VisionConfig vision;
  LocalizationConfig localization;
  RoomsConfig rooms;
  PlanningConfig planning;
  ControlConfig control;
  AvoidanceConfig avoidance;
  MissionConfig mission;
  EnvConfig env;
  WorldConfig world;
  // ---- module config members: each module adds its member above this line ----
};

/// Loads config: the built-in defaults, then `path` (if not empty), then each override
/// "section.key=value" in order. Unknown sections or keys, wrong types and values out of range
/// throw InputError naming the file (or override), the key, the value and the expectation.
Config loadConfig(const std::string& path, const std::vector<std::string>& overrides = {});

/// Checks every value of a config; throws InputError on the first out of range.
void validateConfig(const Config& config);

/// Checks every value of one section's struct against the ranges src/core/config_schema.h
/// declares for it (the one place they are declared), for structs filled in code rather than
/// read by loadConfig. Throws InputError on the first out of range, worded as loadConfig's:
/// "<source>: localization.<key> = <value> is out of range; expected <range>". Cross-field rules
/// are the caller's.
void validateConfigSection(const LocalizationConfig& localization, const std::string& source);

/// The config as YAML (every key, with the values in force), e.g. for the run's output folder.
std::string configToYaml(const Config& config);

}  // namespace marblebot
