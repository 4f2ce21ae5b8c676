# marblebot default configuration: every key, its value and meaning (SI units).
# Built-in defaults equal this file (a test checks it). Override with --config FILE
# (any subset of these keys) or --set section.key=value.
sim:
  dt_s: 0.01  # fixed tick (s of sim time)
  duration_s: 0.0  # time limit of a run (sim s); 0: the mission's own (mission.time_limit_factor), 3600 s without a mission
  seed: 1  # run seed; every random stream derives from it
robot:
  radius_m: 0.25  # collision circle radius (m)
  wheel_radius_m: 0.08  # wheel radius (m)
  track_width_m: 0.42  # distance between the wheels (m)
  max_speed_m_s: 1.2  # speed limit (m/s)
  max_turn_rate_rad_s: 2.0  # turn rate limit (rad/s)
  mass_kg: 12.0  # body mass (kg)
motor:
  resistance_ohm: 1.0  # armature resistance R (ohm)
  inductance_h: 0.002  # armature inductance L (H)
  torque_constant_nm_per_a: 0.5  # torque constant Kt at the wheel (N m/A)
  back_emf_v_s_per_rad: 0.5  # back-EMF constant Ke at the wheel (V s/rad)
  inertia_kg_m2: 0.05  # inertia J at the wheel (kg m^2)
  viscous_friction_nm_s: 0.01  # viscous friction b (N m s)
  supply_voltage_v: 12.0  # driver voltage limit (V)
  relative_tolerance: 1e-04  # CVODE rtol
  absolute_tolerance: 1e-06  # CVODE atol
odometry:
  wheel_radius_error_stddev: 0.002  # relative wheel radius error, drawn once per run
  track_width_error_stddev: 0.005  # relative track width error, drawn once per run
  noise_per_sqrt_m: 0.01  # wheel travel noise (m per sqrt(m))
lidar:
  beams: 200  # number of beams
  fov_deg: 270.0  # field of view (deg)
  range_min_m: 0.08  # shortest valid range (m)
  range_max_m: 10.0  # longest valid range (m)
  noise_stddev_m: 0.01  # range noise (m)
  rate_hz: 10.0  # scans per sim second
  mount_x_m: 0.1  # forward offset of the scanner from the robot centre (m)
  box2d_ray_cast: true  # cast beams with Box2D (faster) instead of the equal grid traversal
  caster_by_cost: true  # with box2d_ray_cast: per map, the caster with the lower estimated cost per beam
marbles:
  count: 20  # marbles spawned
  radius_m: 0.5  # marble radius (m)
  wall_clearance_m: 0.3  # gap between a marble and the nearest wall (m)
  min_spacing_m: 1.0  # gap between two marbles' surfaces (m)
map:
  resolution_m: 0.05  # metres per pixel of a bare PNG
  negate: false  # bare PNG: true reads dark pixels as free (false: dark is wall)
  occupied_thresh: 0.65  # bare PNG: occupancy above this is a wall
  free_thresh: 0.196  # bare PNG: occupancy below this is free
wander:
  cruise_speed_m_s: 0.8  # forward speed (m/s)
  stop_distance_m: 0.9  # front range that stops forward motion (m)
  front_sector_deg: 60.0  # front sector width (deg)
  turn_rate_rad_s: 1.2  # turn rate when blocked (rad/s)
  explore_min_s: 1.0  # shortest drive before turning into a side opening (sim s)
  explore_max_s: 3.0  # longest drive before turning into a side opening (sim s; >= explore_min_s)
  gap_range_m: 2.0  # a beam at least this long is open (m)
  heading_change_s: 60.0  # mean time between changes of the preferred direction (sim s)
  explore_random_share: 0.1  # share of side openings chosen at random, not by the preferred direction
  min_beams: 1  # 2: a return counts only when a neighbouring beam's return backs it (within 0.1 m in range); 1: any return
output:
  trajectory_rate_hz: 10.0  # trajectory rows per sim second
  overview_max_px: 1600  # longest side of overview.png (px)
camera:
  width_px: 320  # image width (px)
  height_px: 240  # image height (px)
  hfov_rad: 1.047  # horizontal field of view (rad)
  cx_px: 160.0  # principal point x (px)
  cy_px: 120.0  # principal point y (px)
  k1: 0.25  # radial distortion k1 (OpenCV)
  k2: -0.12  # radial distortion k2
  p1: -0.00028  # tangential distortion p1
  p2: -5e-05  # tangential distortion p2
  k3: 0.0  # radial distortion k3
  mount_x_m: 0.1  # forward offset of the camera from the robot centre (m)
  mount_height_m: 0.4  # camera height above the floor (m), below the wall height
  pitch_rad: 0.0  # camera pitch, down positive (rad)
  rate_hz: 5.0  # frames per sim second
  wall_height_m: 2.5  # height the map's walls are extruded to (m)
  max_range_m: 40.0  # longest distance walls are drawn at (m)
  noise_stddev: 0.0  # Gaussian pixel noise (grey levels)
  marble_b: 40  # marble colour, blue
  marble_g: 40  # marble colour, green
  marble_r: 220  # marble colour, red
vision:
  hough_gradient_alt: false  # use HOUGH_GRADIENT_ALT instead of HOUGH_GRADIENT
  blur_sigma_px: 1.0  # blur before Hough (px)
  canny_threshold: 60.0  # Hough param1: upper Canny threshold
  accumulator_threshold: 12.0  # Hough param2 (gradient_alt: perfectness, below 1)
  min_radius_px: 3.0  # smallest circle (px)
  max_radius_px: 200.0  # largest circle (px)
  min_centre_distance_px: 6.0  # Hough minDist between centres (px)
  max_edge_pixels: 12000  # frames with more Canny edges give no detections (bounds the cost)
  max_circles: 20  # candidates examined per frame
  min_colour_fraction: 0.7  # fraction of a circle's pixels that must have the marble colour
  marble_b: 40  # expected marble colour, blue
  marble_g: 40  # expected marble colour, green
  marble_r: 220  # expected marble colour, red
  marble_radius_m: 0.5  # known marble radius (m)
  max_range_m: 12.0  # farthest detection (m)
  map_gate_m: 1.0  # association gate of the marble map (m)
  bearing_sigma_rad: 0.003  # bearing noise for the marble map (rad)
  range_sigma_rel: 0.01  # relative range noise for the marble map
  robust_loss_scale: 2.0  # Huber loss scale (sigmas)
  min_centre_clearance_fraction: 0.8  # a detection whose centre is closer to a wall than this share of the radius is dropped
  max_hue_difference_rad: 0.12  # largest angle between the chroma of a candidate's coloured pixels and the marble's (rad)
  min_saturation_fraction: 0.5  # smallest saturation of a candidate's coloured pixels, as a share of the marble colour's
  check_shape_and_ground: false  # also reject candidates by the two checks below (off: clean detections as before)
  max_limb_rms_fraction: 0.012  # largest RMS residual of the limb's circle (cone) fit, as a share of its half-angle
  limb_rms_floor_px: 0.1  # added to that bound as a length in the image (px): far marbles' limbs are no finer
  max_centre_height_error_fraction: 0.08  # largest error of the fitted centre's height above the floor, as a share of the marble radius
localization:
  min_particles: 500  # KLD-sampling lower bound on particles
  max_particles: 20000  # KLD-sampling upper bound on particles (and the size of a global start)
  global_candidates: 2000000  # uniform poses scored against the first scan for a global start
  global_sigma_hit_m: 0.3  # wide likelihood field that finds global and recovery candidates and starts their climb (m)
  global_coarse_stride: 4  # global search: every candidate is first scored on every this-many-th beam
  global_shortlist_factor: 4  # global search: the best (this x max_particles) candidates are scored again on all beams
  climb_step_m: 0.2  # coordinate ascent to the best fit nearby: first x-y step, halved at each level (m)
  climb_levels: 4  # coordinate ascent: number of step sizes (0 disables the climb)
  climb_fine_step_m: 0.05  # coordinate ascent: steps up to this climb on the narrow field, longer on the wide (m)
  climb_turn_rad_per_m: 0.35  # coordinate ascent: heading step per metre of x-y step (rad/m)
  climb_max_moves: 4  # coordinate ascent: moves at most per step size
  alpha1: 0.005  # odometry model: rotation noise from rotation
  alpha2: 0.01  # odometry model: rotation noise from translation (rad^2/m^2)
  alpha3: 0.002  # odometry model: translation noise from translation
  alpha4: 0.001  # odometry model: translation noise from rotation (m^2/rad^2)
  motion_min_translation_m: 0.01  # odometry model: a shorter move has no direction of its own (all rotation, rot1 = 0) (m)
  max_beams: 60  # beams used per update
  sigma_hit_m: 0.08  # likelihood field: Gaussian width (m)
  z_hit: 0.9  # likelihood field: hit weight
  z_rand: 0.1  # likelihood field: random-measurement weight (unmapped obstacles)
  beam_exponent: 0.3  # scale of each beam's log-likelihood (beams are not independent)
  global_beam_exponent: 0.03  # beam_exponent while localizing globally or recovering (keeps hypotheses alive)
  update_min_distance_m: 0.1  # travel that triggers a filter update (m)
  update_min_angle_deg: 6.0  # turn that triggers a filter update (deg)
  resample_ess_fraction: 0.5  # resample when the effective sample size falls below this fraction
  kld_epsilon: 0.05  # KLD-sampling error bound
  kld_z: 2.33  # KLD-sampling standard normal quantile
  kld_bin_m: 0.5  # KLD-sampling bin size, x and y (m)
  kld_bin_deg: 10.0  # KLD-sampling bin size, heading (deg)
  alpha_slow: 0.001  # augmented MCL: long-term likelihood average rate
  alpha_fast: 0.1  # augmented MCL: short-term likelihood average rate
  recovery_threshold: 0.2  # augmented MCL: inject random particles when w_fast / w_slow falls below this
  recovery_candidates: 20  # an injected particle is the best-fitting of this many random poses
  collapse_recovery_probability: 0.5  # augmented MCL: injection probability at least this after a weight collapse
  free_space_clearance_m: 0.25  # random poses keep this clearance from walls (m)
  initial_stddev_m: 0.1  # spread of a start from a known pose, x and y (m)
  initial_stddev_deg: 5.0  # spread of a start from a known pose, heading (deg)
  initial_particles: 1000  # particles of a start from a known pose (then kept within min_particles..max_particles)
  tracking_cluster_weight: 0.9  # status tracking: the dominant cluster holds more than this share of the weight
  tracking_spread_m: 0.5  # status tracking: ... its position spread sqrt(var x + var y) is below this (m)
  tracking_heading_spread_rad: 0.2  # status tracking: ... its heading standard deviation is below this (rad)
  relocalize_inlier_m: 0.15  # relocalization: a beam fits when its endpoint lies this near a wall (m)
  relocalize_fraction: 0.5  # relocalization: the fit is poor when fewer beams than this share fit (0 disables)
  relocalize_short_gate_m: 0.3  # relocalization: a beam that does not fit and ends this far short of the map's wall is an unmapped obstacle, not counted in that share (m; 0: every beam counts)
  relocalize_map_fraction: 0.0  # relocalization: ... and poor also among the other beams below this share (0: relocalize_fraction)
  relocalize_long_share: 0.2  # relocalization: every beam counts when more than this share ends beyond the map's wall by relocalize_short_gate_m (a wrong pose)
  relocalize_streak_leak: 0  # relocalization: an update that fits takes this many off the poor-fit streak (0: it ends the streak)
  relocalize_updates: 10  # relocalization: consecutive poor-fit updates that start a global search
  relocalize_known_start_updates: 0  # relocalization: ... while tracking from a given start pose, no global search since (0: relocalize_updates)
  relocalize_travel_m: 0.5  # relocalization: ... while driving this far (m; or 4x the updates turning on the spot)
  relocalize_turning_factor: 4  # relocalization: the 4x above: poor-fit updates, in relocalize_updates, that start a global search without the travel
  relocalize_candidate_share: 0.5  # relocalization: the global candidates' share of the weight (the current particles keep the rest)
  relocalize_local_candidates: 0  # relocalization: poses also scored near the current particles, among the uniform candidates (0: none)
  relocalize_local_radius_m: 1.5  # relocalization: ... within this of a current particle (m)
  relocalize_local_heading_deg: 30.0  # relocalization: ... and this of its heading (deg)
  global_confirm_updates: 30  # global localization ends after this many consecutive converged updates
  global_confirm_weight: 0.95  # converged update: the dominant cluster holds more than this share of the weight
  global_confirm_spread_m: 0.2  # converged update: ... its position spread sqrt(var x + var y) is below this (m)
  global_confirm_heading_deg: 5.0  # converged update: ... its heading standard deviation is below this (deg)
  global_min_particles: 1000  # KLD-sampling lower bound on particles while localizing globally or relocalizing
  hypothesis_min_particles: 50  # after a global search: particles each hypothesis (cluster) keeps at least
  hypothesis_min_weight: 1e-04  # after a global search: a cluster with this share of the weight or more is a hypothesis
  hypothesis_floor_share: 0.5  # after a global search: the hypotheses' particle floors take at most this share of max_particles
rooms:
  node_merge_distance_m: 1.25  # nodes closer than this merge (m)
  coverage_range_m: 8.0  # camera's useful detection range for coverage (m)
  clearance_margin_m: 0.05  # clearance beyond robot.radius_m for nodes and paths (m)
  sliver_width_m: 0.3  # cells narrower than this merge into a neighbour (m)
  speck_max_cells: 4  # wall and free specks up to this many cells are cleaned
  geodesic_cell_m: 0.2  # cell of the grid the route's shortest paths run on (m)
  tsp_restarts: 64  # multi-start count of tsp
  prune_redundant_nodes: true  # drop nodes whose view adds nothing to the other nodes'
planning:
  algorithm: grid  # grid (A* on the clearance lattice, pulled taut), rrt_connect or lazy_prm_star
  grid_cell_m: 0.1  # grid: lattice spacing, rounded to whole map cells (m)
  max_iterations: 20000  # rrt_connect / lazy_prm_star: planner iterations per query
  simplify: true  # rrt_connect / lazy_prm_star: OMPL's shortcutting
control:
  settle_s: 1.0  # open loop: coasting time measured after a command's end (s)
  lookahead_min_m: 0.3  # path follower: shortest look-ahead (m)
  lookahead_time_s: 0.5  # path follower: look-ahead added per m/s of speed (s)
  max_speed_m_s: 1.0  # path follower: cruise speed (m/s)
  lateral_accel_m_s2: 0.6  # path follower: lateral acceleration limit in curves (m/s^2)
  decel_m_s2: 0.6  # path follower: deceleration before corners and the goal (m/s^2)
  corner_speed_m_s: 0.15  # path follower: speed at a corner of 90 deg or more (m/s)
  goal_tolerance_m: 0.1  # path follower: arrival distance (m)
  turn_in_place_rad: 0.5  # path follower: heading error that turns on the spot (rad)
  sharp_turn_deg: 15.0  # path follower: a turn of at least this (within the look-ahead at cruise speed) is driven to its first vertex, not cut (deg)
  heading_gain: 2.5  # path follower: turn rate per rad of heading error on the spot (1/s)
  slow_for_spot_turns: false  # path follower: a corner turning more than turn_in_place_rad is approached at corner_speed_m_s, since the robot turns there on the spot (false: the speed falls linearly with the turn up to 90 deg)
  min_pursuit_chord_m: 0.0  # path follower: pure pursuit's arc aims at a look-ahead point at least this far (m; 0: as near as it is, a corner vertex held close ahead asks for a swerve)
  narrow_room_m: 0.0  # path follower: > 0, at a vertex with less room than this beside the robot (the path's clearance beyond its radius; m) it turns on the spot from narrow_turn_in_place_rad (0: off)
  narrow_turn_in_place_rad: 0.2  # path follower: the heading error that turns on the spot at a narrow vertex (rad)
  held_turn_from_heading: false  # path follower: the turn at the vertex the look-ahead point is held at is measured from the direction the robot comes to it in (false: from the path's leg before it)
  turn_window_peak: false  # path follower: a turn over the look-ahead window is its largest heading change, so an S-bend counts as its first turn (false: the net change, an S-bend nets out)
avoidance:
  rules_file: config/avoidance.fll  # fuzzylite FLL rule base (relative: against the data directory)
  centre_fraction: 0.2  # share of the lidar field of view in the centre sector
  escape_enter_m: 0.55  # centre range that starts turning in place (m)
  escape_exit_m: 1.1  # centre range that ends turning in place (m)
  escape_turn_rate_rad_s: 1.5  # turn rate while escaping (rad/s)
mission:
  look_turn_deg: 320.0  # turn on the spot at each node (deg)
  look_turn_rate_rad_s: 0.8  # turn rate while looking around (rad/s)
  frame_rate_turning_hz: 4.0  # camera frames per sim second while looking around a node
  frame_rate_approach_hz: 2.0  # camera frames per sim second while driving to a marble
  frame_rate_driving_hz: 1.0  # camera frames per sim second while driving between nodes
  fetch_min_observations: 2  # detections of a mapped marble before it is worth fetching
  fetch_radius_m: 15.0  # after a look-around, fetch mapped marbles this close (m); the rest at the end
  fetch_reach_m: 0.45  # a marble counts as fetched when the estimate is this close to it (m)
  collector_reach_allowance_m: 0.3  # the collector's report counts for a pending marble within touching distance + this (m)
  max_attempts: 3  # plans per goal (node or marble) before it is skipped
  wide_clearance_margin_m: 0.25  # paths first try to keep robot radius + this from walls (m)
  comfortable_margin_share: 0.4  # second try and look-out points keep robot radius + this share of the wide margin
  clearance_cost_weight: 0.0  # narrower legs keep toward the wide clearance: a metre at the bare one costs 1 + this (0: off)
  valid_place_search_m: 0.75  # a start, goal or look-out point inside its clearance moves up to this far (m)
  fine_lattice_cell_m: 0.0  # a leg the grid planner finds no path for at the bare clearance is searched again on a lattice this fine (m; 0: not): a passage a little wider than the clearance can fall between the 0.1 m lattice's nodes
  avoidance_engage_m: 0.45  # front lidar range under which fuzzy avoidance shapes the command (m)
  avoidance_unexplained_m: 0.3  # a return this much shorter than the map's ray is not explained by the map (m)
  avoidance_corridor_margin_m: 0.0  # an unexplained return within the robot's radius plus this of its heading line, ahead and closer than radius + avoidance_engage_m, engages avoidance too (m; 0: off)
  slow_for_unexplained_m: 0.0  # > 0: the speed is held to what stops the robot (at control.decel_m_s2) this far short of touching the nearest unexplained return in its corridor ahead (m; 0: off)
  avoidance_contact_margin_m: 0.0  # any return, mapped or not, within the robot's radius plus this of its heading line and closer ahead than radius + 0.15 m engages avoidance: about to touch (m; 0: off)
  avoidance_min_beams: 1  # 2: an unexplained return engages avoidance only when a neighbouring beam's return backs it (within 0.1 m in range); 1: any return
  avoidance_on_spot_turns: true  # false: a turn on the spot is left as the path follower commands it (turning in place touches nothing new); true: avoidance shapes it too
  near_wall_margin_m: 0.0  # > 0: closer than the robot's radius + this to a planning-map wall, the follower's command is slowed to near_wall_speed_m_s, its curvature kept (m); 0: off
  near_wall_speed_m_s: 0.4  # the speed there (m/s)
  blocked_passages: true  # unexplained lidar returns across the path ahead, seen there a while (a closed door, a box; not a marble), are marked blocked in the planning map and the leg replanned
  watch_doorways: false  # blocked passages: the map's doorways within lidar range whose beams end at them on 10 scans (a closed door) are marked blocked too, on the path or not
  mark_when_stuck: false  # blocked passages: when stuck, the unexplained returns within 1 m of the robot's hull are marked blocked before it backs off, so the new leg keeps clear of them
  blocked_corridor_margin_m: 0.1  # blocked passages: returns within the robot's radius plus this of the path count (m)
  blocked_look_ahead_m: 3.0  # blocked passages: how far along the path ahead returns count (m)
  blocked_min_width_m: 0.1  # blocked passages: the run of returns spans at least this (m)
  blocked_marble_rms_m: 0.02  # blocked passages: returns this close (RMS) to a circle of the marble's radius are a marble not mapped yet, not a blockage (m)
  blocked_marble_radius_tolerance_m: 0.15  # blocked passages: ... of the marble's radius +- this (m)
  blocked_min_returns: 3  # blocked passages: returns in the path's corridor, at least
  reject_unround_marbles: false  # a mapped marble whose lidar returns are not a circle of its radius is dropped from the marble map (a red box or cylinder the detector took for a marble)
  reject_unround_scans: 10  # reject_unround_marbles: on this many scans in a row
  mask_only_round_marbles: false  # reject_unround_marbles: avoidance masks only the goal marble and those whose returns were round once; the rest are avoided like any obstacle
  round_fit_max_rms_m: 0.0  # mask_only_round_marbles: above 0, round means a fit within this RMS (m) on two scans and on more scans than not round; 0: round once
  reject_unround_leak: false  # reject_unround_marbles: a round scan takes one off the count of unround scans in a row instead of starting it over
  see_through_search_m: 0.0  # reject_unround_marbles: above 0, a scan is not round too when every place of a marble within this of the mapped one (m) has lidar beams through it; 0: off
  unmask_doubted_goal: false  # mask_only_round_marbles: the goal marble is avoided like any obstacle while its returns were not round on two scans and on more scans than round
  goal_round_proof_within_m: 0.0  # mask_only_round_marbles: within this of the goal marble (m) it is masked only if its returns were judged round; 0: off
  blocked_spare_masked_only: false  # mask_only_round_marbles: the blocked-passage check spares only the marbles avoidance masks, not every pending one
  blocked_wait_s: 10.0  # blocked passages: with no path once a new one is marked, stand this long for it to clear (sim s; 0: no wait)
  blocked_persist_s: 1.0  # blocked passages: seen on every scan this long before it is marked (sim s)
  blocked_min_map_distance_m: 0.1  # blocked passages: returns this close to a wall of the planning map are the map's (m)
  marble_mask_margin_m: 0.2  # lidar returns this close to a mapped marble's surface are not obstacles (m)
  stuck_window_s: 10.0  # window of the stuck test (sim s)
  stuck_distance_m: 0.2  # moving less than this in the window while driving means stuck (m)
  backoff_s: 3.0  # when stuck, turn on the spot towards open space this long at most, then replan (s)
  backoff_heading_tolerance_rad: 0.15  # the back-off turn ends this close to the open bearing (rad)
  backoff_open_half_window_beams: 2  # open space: the beam whose range summed with this many neighbours each side is longest
  lost_position_sd_m: 0.35  # position spread of the estimate above which the robot stops to relocalize (m)
  settled_sd_share: 0.7  # relocalized when the spread is at most this share of lost_position_sd_m
  relocalize_turn_rate_rad_s: 0.5  # turn rate while relocalizing (rad/s)
  relocalize_timeout_s: 60.0  # give up relocalizing and carry on after this (sim s)
  qlearn_clusters: 16  # --route qlearn: rooms grouped into at most this many road-map nodes
  qlearn_episodes: 200000  # --route qlearn: Q-learning training episodes
  video_frame_interval_s: 0.5  # --video and --gui: sim seconds between frames
  repeat_route: false  # soak runs: start the route again when it is done (never mission_complete)
  time_limit_factor: 2.5  # sim.duration_s 0: the mission's time limit is this x its route's nominal time (geodesic length at half the cruise speed + a look-around per node), at least 3600 s
  view_turns: false  # at a node turn only as far as the places in view no frame has covered require, not look_turn_deg
  skip_seen_nodes: false  # pass over a route node whose view holds nothing unseen
  fetch_on_the_way: false  # fetch a mapped marble where it costs least in the rest of the route, not after look-arounds within fetch_radius_m
  marbles_known: false  # the robot is told marbles.count: the mission ends when that many are collected
  fetch_min_observations_at_end: 2  # when the route is done, pending marbles seen at least this often are fetched too
  switch_settle_s: 1.0  # skip_seen_nodes, fetch_on_the_way: a goal changed mid-leg, stop this long first (s)
  view_fov_margin_deg: 5.0  # view_turns: the camera field's edges count this much less (deg)
  view_frame_range_m: 12.0  # view_turns, skip_seen_nodes: a frame covers places up to this far (m; at least rooms.coverage_range_m)
  view_min_unseen_m2: 0.25  # view_turns, skip_seen_nodes: unseen area of a 5-degree bearing bin worth turning or driving for (m^2)
  view_whole_marble: true  # view_turns, skip_seen_nodes: a frame covers a place only when a marble's whole width there is in its field and in line of sight
env:
  decision_period_s: 0.1  # Python Env: an action is held this long (s, rounded to whole ticks, at least one)
  time_limit_s: 600.0  # Python Env: sim time at which an episode is truncated (s)
  marble_reward: 1.0  # Python Env: reward per marble collected
  collision_penalty: 1.0  # Python Env: subtracted per new collision with a wall
  time_penalty_per_s: 0.01  # Python Env: subtracted per sim second
  terminate_on_collision: false  # Python Env: a collision ends the episode (terminated)
  max_detections: 8  # Python Env: rows of the detections observation (nearest first)
world:
  profile: clean  # clean: the world is the map; realistic: the keys below apply (issue #19)
  unmapped_boxes: 8  # realistic: boxes and chairs not in the map, at random free places
  unmapped_box_min_m: 0.3  # realistic: smallest side of an unmapped box (m)
  unmapped_box_max_m: 0.8  # realistic: largest side of an unmapped box (m)
  moved_obstacle_share: 0.5  # realistic: share of the map's free-standing obstacles moved
  moved_obstacle_max_m: 1.0  # realistic: farthest move of such an obstacle, each axis (m)
  closed_door_share: 0.2  # realistic: share of the map's doors closed in the world though open in the map
  people: 3  # realistic: walking people
  person_radius_m: 0.25  # realistic: a person's radius (m)
  person_speed_m_s: 1.0  # realistic: walking speed (m/s)
  person_pause_s: 2.0  # realistic: a person stands this long at each place it walks to (s)
  lidar_dropout_probability: 0.02  # realistic: a beam returns nothing (reads beyond range_max)
  lidar_short_return_probability: 0.01  # realistic: a spurious return, uniform short of the surface
  lidar_mixed_pixel_probability: 0.5  # realistic: a beam at a depth edge reads between the two surfaces
  lidar_depth_edge_m: 0.3  # realistic: neighbouring true ranges this far apart make a depth edge (m)
  glass_walls: true  # realistic: the map's glass_image cells stop the robot but give the lidar no echo (off, or clean: glass is an ordinary wall)
  camera_noise_stddev: 4.0  # realistic: Gaussian pixel noise (grey levels)
  camera_gain_stddev: 0.15  # realistic: per-frame brightness gain, relative
  camera_offset_stddev: 8.0  # realistic: per-frame exposure offset (grey levels)
  camera_blur_px_per_rad_s: 4.0  # realistic: horizontal motion blur length per rad/s of turn rate (px)
  distractor_red_objects: 6  # realistic: red boxes and cylinders that are not marbles
  distractor_spheres: 4  # realistic: spheres of another colour than the marbles'
