# marblebot default configuration: every key, its value and meaning (SI units).
# Built-in defaults equal this file (a test checks it). Override with --config FILE
# (any subset of these keys) or --set section.key=value.
sim:
  dt_s: 0.01  # fixed tick (s of sim time)
  duration_s: 3600.0  # time limit of a run (sim s)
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
output:
  trajectory_rate_hz: 10.0  # trajectory rows per sim second
  overview_max_px: 1600  # longest side of overview.png (px)
