#include "marblebot/sim/simulator.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "marble_spawner.h"
#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/raster.h"
#include "people.h"
#include "wall_builder.h"

namespace marblebot {
namespace {

// What a fixture is, stored in its user data. Glass (issue #19) is a wall the lidar sees
// through.
enum class FixtureKind : std::uintptr_t {
  kWall = 1,
  kRobot = 2,
  kGlass = 3,
  kPersonBase = 100,  // + person index (world.people <= 100)
  kMarbleBase = 1000  // + marble id
};

bool isWall(std::uintptr_t tag) {
  return tag == static_cast<std::uintptr_t>(FixtureKind::kWall) ||
         tag == static_cast<std::uintptr_t>(FixtureKind::kGlass);
}

std::uintptr_t marbleTag(int id) {
  return static_cast<std::uintptr_t>(FixtureKind::kMarbleBase) + static_cast<std::uintptr_t>(id);
}
bool isMarble(std::uintptr_t tag) {
  return tag >= static_cast<std::uintptr_t>(FixtureKind::kMarbleBase);
}
int marbleId(std::uintptr_t tag) {
  return static_cast<int>(tag - static_cast<std::uintptr_t>(FixtureKind::kMarbleBase));
}
bool isPerson(std::uintptr_t tag) {
  return tag >= static_cast<std::uintptr_t>(FixtureKind::kPersonBase) && !isMarble(tag);
}
int personIndex(std::uintptr_t tag) {
  return static_cast<int>(tag - static_cast<std::uintptr_t>(FixtureKind::kPersonBase));
}

// A contact a person begins with the robot is the robot's collision when the robot's own
// velocity toward the person exceeds this (m/s); else the person walked into it.
constexpr double kDroveIntoPersonM_s = 0.05;

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Pose change of a differential-drive robot that rolls ds (m) while turning dtheta (rad), in
// the robot frame at the start of the motion: an exact circular arc.
Pose2 arcMotion(double ds, double dtheta) {
  if (std::abs(dtheta) < 1e-9) return {ds, 0.0, dtheta};
  const double radius = ds / dtheta;
  return {radius * std::sin(dtheta), radius * (1.0 - std::cos(dtheta)), dtheta};
}

// Counts robot-wall contacts (a collision is a new touching episode), marbles touched and the
// people whose contact with the robot began (one touching episode each).
class ContactMonitor : public b2ContactListener {
 public:
  void BeginContact(b2Contact* contact) override {
    std::uintptr_t other = 0;
    if (!robotPair(contact, other)) return;
    if (isMarble(other)) {
      touched_marbles_.push_back(marbleId(other));
    } else if (isWall(other)) {
      if (wall_contacts_ == 0) ++new_collisions_;
      ++wall_contacts_;
      touched_obstacle_this_step_ = true;
    } else if (isPerson(other)) {
      const auto index = static_cast<std::size_t>(personIndex(other));
      if (index >= person_contacts_.size()) person_contacts_.resize(index + 1, 0);
      if (person_contacts_[index]++ == 0) people_touched_.push_back(personIndex(other));
      touched_obstacle_this_step_ = true;
    }
  }
  void EndContact(b2Contact* contact) override {
    std::uintptr_t other = 0;
    if (!robotPair(contact, other)) return;
    if (isWall(other) && wall_contacts_ > 0) --wall_contacts_;
    if (isPerson(other) && static_cast<std::size_t>(personIndex(other)) < person_contacts_.size() &&
        person_contacts_[personIndex(other)] > 0)
      --person_contacts_[personIndex(other)];
  }

  void beginStep() {
    new_collisions_ = 0;
    touched_marbles_.clear();
    people_touched_.clear();
    touched_obstacle_this_step_ = false;
  }
  int newCollisions() const { return new_collisions_; }
  /// A wall or a person: Box2D's pose of the robot is the truth.
  bool touchingObstacle() const {
    return wall_contacts_ > 0 || touched_obstacle_this_step_ ||
           std::any_of(person_contacts_.begin(), person_contacts_.end(),
                       [](int n) { return n > 0; });
  }
  const std::vector<int>& touchedMarbles() const { return touched_marbles_; }
  /// People whose contact with the robot began this step.
  const std::vector<int>& peopleTouched() const { return people_touched_; }

 private:
  static bool robotPair(b2Contact* contact, std::uintptr_t& other) {
    const std::uintptr_t a = contact->GetFixtureA()->GetUserData().pointer;
    const std::uintptr_t b = contact->GetFixtureB()->GetUserData().pointer;
    const auto robot = static_cast<std::uintptr_t>(FixtureKind::kRobot);
    if (a == robot) {
      other = b;
      return true;
    }
    if (b == robot) {
      other = a;
      return true;
    }
    return false;
  }

  int wall_contacts_ = 0;
  int new_collisions_ = 0;
  bool touched_obstacle_this_step_ = false;
  std::vector<int> touched_marbles_;
  std::vector<int> person_contacts_;  ///< per person: its fixtures touching the robot
  std::vector<int> people_touched_;
};

// Closest hit of a ray, ignoring the robot itself, the people (cast exactly, Impl::scan) and
// glass (there is glass only when the lidar sees through it).
class ClosestHit : public b2RayCastCallback {
 public:
  float ReportFixture(b2Fixture* fixture, const b2Vec2&, const b2Vec2&, float fraction) override {
    const std::uintptr_t tag = fixture->GetUserData().pointer;
    if (tag == static_cast<std::uintptr_t>(FixtureKind::kRobot) || isPerson(tag) ||
        tag == static_cast<std::uintptr_t>(FixtureKind::kGlass))
      return -1.0f;  // ignore and continue
    fraction_ = std::min(fraction_, fraction);
    return fraction;  // clip the ray to this hit
  }
  float fraction() const { return fraction_; }

 private:
  float fraction_ = 2.0f;
};

}  // namespace

struct Simulator::Impl {
  Impl(const OccupancyGrid& grid, const DistanceField& field, const Config& config,
       const Pose2& start, const GlassMask& glass_mask)
      : config(config),
        glass(transparentGlass(grid, glass_mask, config.world)),
        grid(withoutGlass(grid, glass)),
        world(b2Vec2(0.0f, 0.0f)),
        motors(config.motor),
        build_random(config.sim.seed, "robot-build"),
        odometry_random(config.sim.seed, "odometry"),
        lidar_random(config.sim.seed, "lidar"),
        lidar_fault_random(config.sim.seed, "lidar-faults"),
        realistic_lidar(config.world.realistic()),
        pose(start) {
    world.SetContactListener(&contacts);
    drawRobotErrors();
    buildWalls(this->grid, FixtureKind::kWall);
    if (!glass.empty()) buildWalls(glassWalls(grid), FixtureKind::kGlass);
    info.glass_cells = glass.glassCellCount();
    closeBorder();
    estimateCastCosts();
    use_box2d_ray_cast =
        config.lidar.box2d_ray_cast &&
        (!config.lidar.caster_by_cost || info.box2d_cast_cost_us <= info.grid_cast_cost_us);
    info.box2d_caster = use_box2d_ray_cast;
    buildRobot(start);
    RandomStream marble_random(config.sim.seed, "marbles");
    const auto positions =
        sim::spawnMarbles(grid, field, config.marbles, config.robot.radius_m, start, marble_random);
    for (std::size_t i = 0; i < positions.size(); ++i) addMarble(static_cast<int>(i), positions[i]);
    info.marbles_placed = static_cast<int>(positions.size());
    if (config.world.realistic() && config.world.people > 0) addPeople(field, positions, start);
    next_scan_time_s = 0.0;
  }

  // The realistic profile's people (people.h), each a kinematic circle in Box2D.
  void addPeople(const DistanceField& field, const std::vector<Point2>& marble_positions,
                 const Pose2& start) {
    crowd = std::make_unique<sim::Crowd>(grid, field, config.world, marble_positions,
                                         config.marbles.radius_m, start,
                                         RandomStream(config.sim.seed, "people"));
    for (std::size_t i = 0; i < crowd->people().size(); ++i) {
      const Person& p = crowd->people()[i];
      b2BodyDef body_def;
      body_def.type = b2_kinematicBody;
      body_def.position.Set(static_cast<float>(p.position.x), static_cast<float>(p.position.y));
      b2Body* body = world.CreateBody(&body_def);
      b2CircleShape circle;
      circle.m_radius = static_cast<float>(p.radius_m);
      b2FixtureDef fixture;
      fixture.shape = &circle;
      fixture.friction = 0.3f;
      fixture.userData.pointer =
          static_cast<std::uintptr_t>(FixtureKind::kPersonBase) + static_cast<std::uintptr_t>(i);
      body->CreateFixture(&fixture);
      person_bodies.push_back(body);
    }
  }

  // People walk over the tick (yielding to the robot where it is at the tick's start); their
  // bodies get the velocity that carries them there in the Box2D step.
  void movePeople(double dt) {
    if (!crowd) return;
    crowd->advance((tick_count + 1) * dt, dt, {pose.x, pose.y}, config.robot.radius_m);
    for (std::size_t i = 0; i < person_bodies.size(); ++i) {
      const Person& p = crowd->people()[i];
      person_bodies[i]->SetLinearVelocity(
          b2Vec2(static_cast<float>(p.velocity.x), static_cast<float>(p.velocity.y)));
    }
  }

  // After the step: each body exactly where its person is; and each contact a person began
  // with the robot attributed (the header's rule), `drive`: the robot's velocity this tick.
  void settlePeople(Point2 drive) {
    if (!crowd) return;
    for (std::size_t i = 0; i < person_bodies.size(); ++i) {
      const Person& p = crowd->people()[i];
      person_bodies[i]->SetTransform(
          b2Vec2(static_cast<float>(p.position.x), static_cast<float>(p.position.y)), 0.0f);
      person_bodies[i]->SetLinearVelocity(b2Vec2(0.0f, 0.0f));
    }
    for (int index : contacts.peopleTouched()) {
      const Point2 at = crowd->people()[index].position;
      const double dx = at.x - pose.x, dy = at.y - pose.y, d = std::hypot(dx, dy);
      const double toward = d > 0.0 ? (drive.x * dx + drive.y * dy) / d : 0.0;  // m/s
      if (toward > kDroveIntoPersonM_s) {
        ++person_collisions_this_step;
        ++person_collision_count;
        collision_points.push_back({pose.x, pose.y});
        ++collision_count;
      } else {
        ++person_contact_count;
      }
    }
  }

  // The true robot differs from its nominal geometry by a per-run error; odometry, which uses
  // the nominal values, therefore drifts systematically.
  void drawRobotErrors() {
    const auto& o = config.odometry;
    true_wheel_radius_left = config.robot.wheel_radius_m *
                             (1.0 + build_random.gaussian(0.0, o.wheel_radius_error_stddev));
    true_wheel_radius_right = config.robot.wheel_radius_m *
                              (1.0 + build_random.gaussian(0.0, o.wheel_radius_error_stddev));
    true_track_width =
        config.robot.track_width_m * (1.0 + build_random.gaussian(0.0, o.track_width_error_stddev));
  }

  // One static wall box (world m, axis-aligned) of the given kind.
  void addWallBox(double x0, double y0, double x1, double y1, FixtureKind kind) {
    if (!walls) {
      b2BodyDef body_def;
      body_def.type = b2_staticBody;
      walls = world.CreateBody(&body_def);
    }
    b2PolygonShape box;
    box.SetAsBox(static_cast<float>((x1 - x0) / 2), static_cast<float>((y1 - y0) / 2),
                 b2Vec2(static_cast<float>((x0 + x1) / 2), static_cast<float>((y0 + y1) / 2)),
                 0.0f);
    b2FixtureDef fixture;
    fixture.shape = &box;
    fixture.friction = 0.3f;
    fixture.userData.pointer = static_cast<std::uintptr_t>(kind);
    walls->CreateFixture(&fixture);
    ++info.wall_boxes;
  }

  // The non-free cells of `cells` as merged wall boxes of one kind.
  void buildWalls(const OccupancyGrid& cells, FixtureKind kind) {
    const double res = cells.resolution();
    const Point2 origin = cells.origin();
    for (const sim::CellRect& r : sim::mergeBlockedCells(cells)) {
      // Row 0 is the top of the map: row_end is the lower edge.
      const double x0 = origin.x + r.col_begin * res, x1 = origin.x + r.col_end * res;
      const double y0 = origin.y + (cells.rows() - r.row_end) * res;
      const double y1 = origin.y + (cells.rows() - r.row_begin) * res;
      addWallBox(x0, y0, x1, y1, kind);
    }
  }

  // The glass cells alone as walls (the rest free), for their own fixtures.
  OccupancyGrid glassWalls(const OccupancyGrid& walls_grid) const {
    OccupancyGrid only(walls_grid.cols(), walls_grid.rows(), walls_grid.resolution(),
                       walls_grid.origin(), CellState::kFree);
    for (int row = 0; row < only.rows(); ++row)
      for (int col = 0; col < only.cols(); ++col)
        if (glass.isGlass({col, row})) only.set({col, row}, CellState::kOccupied);
    return only;
  }

  // Closes the map at its border: one thick box on each side, outside the grid.
  void closeBorder() {
    const Point2 origin = grid.origin();
    const double w = grid.widthMetres(), h = grid.heightMetres(), t = 1.0;
    const FixtureKind k = FixtureKind::kWall;
    addWallBox(origin.x - t, origin.y - t, origin.x + w + t, origin.y, k);
    addWallBox(origin.x - t, origin.y + h, origin.x + w + t, origin.y + h + t, k);
    addWallBox(origin.x - t, origin.y, origin.x, origin.y + h, k);
    addWallBox(origin.x + w, origin.y, origin.x + w + t, origin.y + h, k);
  }

  // The lidar casters' cost model (issue #14), from the map alone, so the choice is the same on
  // every machine. Sample beams: from every free cell on a lattice of about 24 x 24 points, in
  // 8 directions, cast on the grid to their first wall (or the range limit).
  //  - Grid traversal: its work is the cells it crosses, (|cos| + |sin|) * length / resolution,
  //    plus a fixed part (noise, marbles): kGridUsFixed + kGridUsPerCell * cells.
  //  - Box2D: its tree visits the wall boxes whose (fattened, b2_aabbMargin 0.1 m) bounds the
  //    beam's clipped segment overlaps, each at a depth of about log2(boxes): counted as the
  //    distinct boxes within 0.1 m of the cells the beam crosses, kBox2dUsPerBoxLevel * near *
  //    log2(boxes).
  // Constants fitted to the mission's profile (sim_lidar / beams cast) of both casters, seed 1,
  // 300 sim s: bigworld (255 boxes, 147 cells and 0.85 near boxes per beam; grid 0.85 us, Box2D
  // 0.24 us per beam), generated office_1_scan (8493 boxes, 60 cells, 4.1 near; grid 0.41,
  // Box2D 3.4) and office_5_scan (4920, 61, 3.9; grid 0.58, Box2D 3.4). The fit is rough
  // (within a factor 2 on bigworld's Box2D), but the two casters differ by 3-8x on those maps.
  static constexpr double kGridUsFixed = 0.10;
  static constexpr double kGridUsPerCell = 0.0051;
  static constexpr double kBox2dUsPerBoxLevel = 0.07;
  void estimateCastCosts() {
    const int cols = grid.cols(), rows = grid.rows();
    if (cols == 0 || rows == 0) return;
    std::vector<std::int32_t> box_of(static_cast<std::size_t>(cols) * rows, -1);
    {
      int id = 0;
      for (const sim::CellRect& r : sim::mergeBlockedCells(grid)) {
        for (int row = r.row_begin; row < r.row_end; ++row)
          for (int col = r.col_begin; col < r.col_end; ++col)
            box_of[static_cast<std::size_t>(row) * cols + col] = id;
        ++id;
      }
    }
    std::vector<std::uint32_t> seen(static_cast<std::size_t>(info.wall_boxes) + 1, 0);
    std::uint32_t stamp = 0;
    const double res = grid.resolution();
    const int margin = static_cast<int>(std::ceil(0.1 / res));
    const int step_col = std::max(1, cols / 24), step_row = std::max(1, rows / 24);
    double cells = 0.0, boxes = 0.0;
    int beams = 0;
    for (int row = step_row / 2; row < rows; row += step_row)
      for (int col = step_col / 2; col < cols; col += step_col) {
        if (!grid.isFree({col, row})) continue;
        const Point2 from = grid.cellCentre({col, row});
        for (int k = 0; k < 8; ++k) {
          const double angle = k * kPi / 4 + 0.1;
          const double length = castRayOnGrid(grid, from, angle, config.lidar.range_max_m)
                                    .value_or(config.lidar.range_max_m);
          cells += (std::abs(std::cos(angle)) + std::abs(std::sin(angle))) * length / res;
          ++stamp;
          int near = 0;
          const int samples = static_cast<int>(length / res) + 1;
          for (int s = 0; s <= samples; ++s) {
            const double t = std::min(length, s * res);
            const CellIndex c =
                grid.worldToCell({from.x + t * std::cos(angle), from.y + t * std::sin(angle)});
            for (int dr = -margin; dr <= margin; ++dr)
              for (int dc = -margin; dc <= margin; ++dc) {
                const int cc = c.col + dc, rr = c.row + dr;
                if (cc < 0 || rr < 0 || cc >= cols || rr >= rows) continue;
                const std::int32_t b = box_of[static_cast<std::size_t>(rr) * cols + cc];
                if (b >= 0 && seen[b] != stamp) seen[b] = stamp, ++near;
              }
          }
          boxes += near;
          ++beams;
        }
      }
    if (beams == 0) return;
    info.grid_cast_cost_us = kGridUsFixed + kGridUsPerCell * cells / beams;
    info.box2d_cast_cost_us =
        kBox2dUsPerBoxLevel * boxes / beams * std::log2(std::max(2, info.wall_boxes));
  }

  void buildRobot(const Pose2& start) {
    b2BodyDef body_def;
    body_def.type = b2_dynamicBody;
    body_def.position.Set(static_cast<float>(start.x), static_cast<float>(start.y));
    body_def.angle = static_cast<float>(start.theta);
    body_def.bullet = true;  // continuous collision against walls at any speed
    body_def.fixedRotation = false;
    robot = world.CreateBody(&body_def);
    b2CircleShape circle;
    circle.m_radius = static_cast<float>(config.robot.radius_m);
    b2FixtureDef fixture;
    fixture.shape = &circle;
    const double area = kPi * config.robot.radius_m * config.robot.radius_m;
    fixture.density = static_cast<float>(config.robot.mass_kg / area);
    fixture.friction = 0.3f;
    fixture.userData.pointer = static_cast<std::uintptr_t>(FixtureKind::kRobot);
    robot->CreateFixture(&fixture);
  }

  void addMarble(int id, Point2 p) {
    b2BodyDef body_def;
    body_def.type = b2_staticBody;
    body_def.position.Set(static_cast<float>(p.x), static_cast<float>(p.y));
    b2Body* body = world.CreateBody(&body_def);
    b2CircleShape circle;
    circle.m_radius = static_cast<float>(config.marbles.radius_m);
    b2FixtureDef fixture;
    fixture.shape = &circle;
    fixture.isSensor = true;  // touching collects it: not a collision
    fixture.userData.pointer = marbleTag(id);
    body->CreateFixture(&fixture);
    marbles.push_back({id, p, false, -1.0});
    marble_bodies.push_back(body);
  }

  // Nominal inverse kinematics, as the robot's motor controller computes it.
  void driveMotors(const VelocityCommand& command) {
    const double v =
        std::clamp(command.speed_m_s, -config.robot.max_speed_m_s, config.robot.max_speed_m_s);
    const double w = std::clamp(command.turn_rate_rad_s, -config.robot.max_turn_rate_rad_s,
                                config.robot.max_turn_rate_rad_s);
    const double r = config.robot.wheel_radius_m, half_track = config.robot.track_width_m / 2;
    const double omega_left = (v - w * half_track) / r;
    const double omega_right = (v + w * half_track) / r;
    motors.setVoltages(driverVoltages(config.motor, omega_left, omega_right));
  }

  void stepPhysics(double ds, double dtheta, double dt) {
    const Pose2 target = pose.compose(arcMotion(ds, dtheta));
    const b2Vec2 position = robot->GetPosition();
    robot->SetLinearVelocity(b2Vec2(static_cast<float>((target.x - position.x) / dt),
                                    static_cast<float>((target.y - position.y) / dt)));
    robot->SetAngularVelocity(static_cast<float>(dtheta / dt));
    const Point2 drive{(target.x - position.x) / dt, (target.y - position.y) / dt};  // m/s
    movePeople(dt);
    contacts.beginStep();
    world.Step(static_cast<float>(dt), 8, 3);
    if (contacts.touchingObstacle()) {
      // Box2D resolved a contact: its (float) pose is the truth now.
      const b2Vec2 p = robot->GetPosition();
      const Pose2 resolved{p.x, p.y, normalizeAngle(robot->GetAngle())};
      last_true_speed = distance(resolved, pose) / dt;
      pose = resolved;
    } else {
      // Free motion: keep the exact arc in double precision and put Box2D there.
      last_true_speed = ds / dt;
      pose = target;
      robot->SetTransform(b2Vec2(static_cast<float>(pose.x), static_cast<float>(pose.y)),
                          static_cast<float>(pose.theta));
    }
    last_true_turn_rate = dtheta / dt;
    robot->SetLinearVelocity(b2Vec2(0.0f, 0.0f));
    robot->SetAngularVelocity(0.0f);
    if (contacts.newCollisions() > 0) collision_points.push_back({pose.x, pose.y});
    collision_count += contacts.newCollisions();
    person_collisions_this_step = 0;
    settlePeople(drive);
  }

  void collectTouchedMarbles(StepResult& result) {
    for (int id : contacts.touchedMarbles()) {
      Marble& m = marbles[id];
      if (m.collected) continue;
      m.collected = true;
      m.collected_at_s = time_s;
      world.DestroyBody(marble_bodies[id]);  // leaves the world and the sensors
      marble_bodies[id] = nullptr;
      result.collected_marbles.push_back(id);
    }
  }

  void updateOdometry(double dphi_left, double dphi_right, double dt, OdometryReading& out) {
    const auto& o = config.odometry;
    const double r = config.robot.wheel_radius_m;
    auto measured = [&](double dphi) {
      const double travel = dphi * r;
      return travel +
             odometry_random.gaussian(0.0, o.noise_per_sqrt_m * std::sqrt(std::abs(travel)));
    };
    const double left = measured(dphi_left), right = measured(dphi_right);
    const double ds = (left + right) / 2, dtheta = (right - left) / config.robot.track_width_m;
    odom_pose = odom_pose.compose(arcMotion(ds, dtheta));
    out.stamp_s = time_s;
    out.pose = odom_pose;
    out.left_wheel_m = left;
    out.right_wheel_m = right;
    out.speed_m_s = ds / dt;
    out.turn_rate_rad_s = dtheta / dt;
  }

  LaserScan scan() {
    const auto& l = config.lidar;
    LaserScan s;
    s.stamp_s = time_s;
    s.range_min_m = l.range_min_m;
    s.range_max_m = l.range_max_m;
    s.mount = {l.mount_x_m, 0.0, 0.0};
    const double fov = degToRad(l.fov_deg);
    // Beams spread over the field of view, centred on the heading; a full circle does not
    // repeat its first beam.
    s.angle_increment_rad =
        l.beams > 1 ? (l.fov_deg >= 360.0 ? fov / l.beams : fov / (l.beams - 1)) : 0.0;
    s.angle_min_rad = l.beams > 1 ? -fov / 2 : 0.0;
    s.ranges.resize(l.beams);
    const Pose2 scanner = pose.compose(s.mount);
    const std::vector<const Marble*> nearby = marblesWithin(scanner, l.range_max_m);
    true_ranges.resize(l.beams);
    for (int i = 0; i < l.beams; ++i) {
      const double angle = scanner.theta + s.beamAngle(i);
      true_ranges[i] =
          use_box2d_ray_cast ? box2dRange(scanner, angle) : gridRange(scanner, angle, nearby);
      if (crowd) true_ranges[i] = std::min(true_ranges[i], personRange(scanner, angle));
    }
    for (int i = 0; i < l.beams; ++i) {
      const double hit = realistic_lidar ? faultyRange(i) : true_ranges[i];
      double range = std::numeric_limits<double>::infinity();
      if (std::isfinite(hit)) {
        range = hit + lidar_random.gaussian(0.0, l.noise_stddev_m);
        if (range < l.range_min_m || range > l.range_max_m)
          range = std::numeric_limits<double>::infinity();
      }
      s.ranges[i] = range;
    }
    return s;
  }

  // The realistic profile's lidar faults on beam i's true range (+inf: no echo), from their
  // own stream (so the range noise draws stay those of the clean profile): a dropout reads
  // nothing; a spurious return lands uniformly short of the surface (dust, a fleeting
  // reflection); at a depth edge (a neighbour's true range differs by lidar_depth_edge_m or
  // more) the beam's footprint straddles both surfaces and reads between them (a mixed pixel).
  double faultyRange(int i) {
    const WorldConfig& w = config.world;
    const double hit = true_ranges[i];
    const double u = lidar_fault_random.uniform01();
    if (u < w.lidar_dropout_probability) return std::numeric_limits<double>::infinity();
    if (u < w.lidar_dropout_probability + w.lidar_short_return_probability) {
      const double far = std::isfinite(hit) ? hit : config.lidar.range_max_m;
      return lidar_fault_random.uniform(config.lidar.range_min_m, far);
    }
    if (!std::isfinite(hit) || w.lidar_mixed_pixel_probability <= 0.0) return hit;
    const int beams = static_cast<int>(true_ranges.size());
    for (int j : {i - 1, i + 1}) {
      if (j < 0 || j >= beams || !std::isfinite(true_ranges[j])) continue;
      if (std::abs(true_ranges[j] - hit) < w.lidar_depth_edge_m) continue;
      if (lidar_fault_random.uniform01() >= w.lidar_mixed_pixel_probability) return hit;
      return hit + lidar_fault_random.uniform01() * (true_ranges[j] - hit);
    }
    return hit;
  }

  // Marbles still in the world whose sphere may be within `range` of the scanner.
  std::vector<const Marble*> marblesWithin(const Pose2& scanner, double range) const {
    std::vector<const Marble*> nearby;
    for (const Marble& m : marbles)
      if (!m.collected &&
          distance(m.position, Point2{scanner.x, scanner.y}) < range + config.marbles.radius_m)
        nearby.push_back(&m);
    return nearby;
  }

  // Distance to the first wall cell (exact grid traversal) or marble (exact ray-circle
  // intersection: the lidar plane cuts each sphere in its largest circle), +inf if none.
  double gridRange(const Pose2& scanner, double angle,
                   const std::vector<const Marble*>& nearby) const {
    const double max_range = config.lidar.range_max_m;
    const std::optional<double> wall =
        castRayOnGrid(grid, {scanner.x, scanner.y}, angle, max_range);
    double best = wall ? *wall : std::numeric_limits<double>::infinity();
    const double dx = std::cos(angle), dy = std::sin(angle);
    const double r2 = config.marbles.radius_m * config.marbles.radius_m;
    for (const Marble* m : nearby) {
      const double ox = m->position.x - scanner.x, oy = m->position.y - scanner.y;
      const double along = ox * dx + oy * dy;                  // closest approach along the beam
      const double miss2 = ox * ox + oy * oy - along * along;  // squared distance from the beam
      if (miss2 > r2) continue;
      const double entry = along - std::sqrt(r2 - miss2);
      if (entry >= 0.0 && entry < best) best = entry;
    }
    return best <= max_range ? best : std::numeric_limits<double>::infinity();
  }

  // Distance to the nearest person along the beam (exact ray-circle intersection; a person is
  // a vertical cylinder the lidar plane cuts in its circle), +inf if none within range.
  double personRange(const Pose2& scanner, double angle) const {
    double best = std::numeric_limits<double>::infinity();
    const double dx = std::cos(angle), dy = std::sin(angle);
    for (const Person& p : crowd->people()) {
      const double ox = p.position.x - scanner.x, oy = p.position.y - scanner.y;
      const double along = ox * dx + oy * dy;
      const double miss2 = ox * ox + oy * oy - along * along;
      const double r2 = p.radius_m * p.radius_m;
      if (miss2 > r2) continue;
      const double entry = along - std::sqrt(r2 - miss2);
      if (entry >= 0.0 && entry < best) best = entry;
    }
    return best <= config.lidar.range_max_m ? best : std::numeric_limits<double>::infinity();
  }

  // The same with Box2D's world ray cast (float precision), kept for comparison.
  double box2dRange(const Pose2& scanner, double angle) {
    const double max_range = config.lidar.range_max_m;
    const b2Vec2 from(static_cast<float>(scanner.x), static_cast<float>(scanner.y));
    const b2Vec2 to(static_cast<float>(scanner.x + max_range * std::cos(angle)),
                    static_cast<float>(scanner.y + max_range * std::sin(angle)));
    ClosestHit hit;
    world.RayCast(&hit, from, to);
    return hit.fraction() <= 1.0f ? hit.fraction() * max_range
                                  : std::numeric_limits<double>::infinity();
  }

  // Wheel rotation (rad) of each wheel during one tick.
  struct WheelTurn {
    double left_rad = 0.0;
    double right_rad = 0.0;
  };

  // Phase 1: the motor driver and the motor ODE over the tick.
  WheelTurn stepMotors(const VelocityCommand& command, double dt) {
    driveMotors(command);
    const WheelMotorState before = motors.state();
    const WheelMotorState& after = motors.advance(dt);
    return {after.angle_left_rad - before.angle_left_rad,
            after.angle_right_rad - before.angle_right_rad};
  }

  // Phase 2: the body moves as its true wheels roll; Box2D resolves contacts; marbles touched
  // are collected.
  void stepBody(const WheelTurn& turn, double dt, StepResult& result) {
    const double left = turn.left_rad * true_wheel_radius_left;
    const double right = turn.right_rad * true_wheel_radius_right;
    stepPhysics((left + right) / 2, (right - left) / true_track_width, dt);
    ++tick_count;
    time_s = tick_count * dt;  // integer ticks: no accumulated rounding
    result.new_collisions = contacts.newCollisions() + person_collisions_this_step;
    collectTouchedMarbles(result);
  }

  // Phase 4: the lidar, when it is due on sim time.
  void scanIfDue(StepResult& result) {
    if (time_s + 1e-9 < next_scan_time_s) return;
    result.scan = scan();
    next_scan_time_s += 1.0 / config.lidar.rate_hz;
    ++profile.scans;
  }

  // One tick as a pipeline of named, timed phases.
  StepResult step(const VelocityCommand& command) {
    const double dt = config.sim.dt_s;
    StepResult result;
    auto timed = [](double& total, auto&& phase) {
      const auto t0 = Clock::now();
      phase();
      total += secondsSince(t0);
    };
    WheelTurn turn;
    timed(profile.motor_s, [&] { turn = stepMotors(command, dt); });
    timed(profile.physics_s, [&] { stepBody(turn, dt, result); });
    timed(profile.odometry_s,
          [&] { updateOdometry(turn.left_rad, turn.right_rad, dt, result.odometry); });
    timed(profile.lidar_s, [&] { scanIfDue(result); });
    result.time_s = time_s;
    ++profile.ticks;
    return result;
  }

  Config config;
  GlassMask glass;     // glass the lidar sees through (transparentGlass); empty: none
  OccupancyGrid grid;  // the walls the lidar sees (glass left out), for the grid ray caster
  b2World world;
  ContactMonitor contacts;
  MotorIntegrator motors;
  RandomStream build_random, odometry_random, lidar_random;
  RandomStream lidar_fault_random;  ///< the realistic profile's lidar faults
  bool realistic_lidar = false;     ///< world.profile realistic: faultyRange on every beam
  std::vector<double> true_ranges;  ///< a scan's ranges before noise and faults (m, +inf: none)
  b2Body* walls = nullptr;
  b2Body* robot = nullptr;
  std::vector<Marble> marbles;
  std::vector<b2Body*> marble_bodies;
  std::unique_ptr<sim::Crowd> crowd;  ///< realistic profile with people only
  std::vector<b2Body*> person_bodies;
  int person_contact_count = 0;         ///< contacts people began, not the robot's collisions
  int person_collisions_this_step = 0;  ///< contacts begun this tick that the robot drove into
  int person_collision_count = 0;       ///< all such contacts: collisions with people
  double true_wheel_radius_left = 0, true_wheel_radius_right = 0, true_track_width = 0;
  Pose2 pose;       // true pose (double precision)
  Pose2 odom_pose;  // odometry frame, starts at zero
  double last_true_speed = 0, last_true_turn_rate = 0;
  double time_s = 0.0;
  std::uint64_t tick_count = 0;
  double next_scan_time_s = 0.0;
  int collision_count = 0;
  std::vector<Point2> collision_points;
  WorldInfo info;
  bool use_box2d_ray_cast = true;  // lidar.box2d_ray_cast, unless the walls are too many boxes
  SimulatorProfile profile;
};

Simulator::Simulator(const OccupancyGrid& grid, const Config& config, const Pose2& start)
    : Simulator(grid, DistanceField(grid), config, start) {}
Simulator::Simulator(const OccupancyGrid& grid, const DistanceField& field, const Config& config,
                     const Pose2& start, const GlassMask& glass)
    : impl_(std::make_unique<Impl>(grid, field, config, start, glass)) {}
Simulator::~Simulator() = default;

StepResult Simulator::step(const VelocityCommand& command) {
  return impl_->step(command);
}
double Simulator::time() const {
  return impl_->time_s;
}
std::uint64_t Simulator::ticks() const {
  return impl_->tick_count;
}
const WorldInfo& Simulator::info() const {
  return impl_->info;
}
const SimulatorProfile& Simulator::profile() const {
  return impl_->profile;
}
const MotorIntegratorStats& Simulator::motorStats() const {
  return impl_->motors.stats();
}
Pose2 Simulator::truePose() const {
  return impl_->pose;
}
VelocityCommand Simulator::trueVelocity() const {
  return {impl_->last_true_speed, impl_->last_true_turn_rate};
}
int Simulator::collisionCount() const {
  return impl_->collision_count;
}
const std::vector<Point2>& Simulator::collisionPoints() const {
  return impl_->collision_points;
}
const std::vector<Marble>& Simulator::marbles() const {
  return impl_->marbles;
}
const std::vector<Person>& Simulator::people() const {
  static const std::vector<Person> kNobody;
  return impl_->crowd ? impl_->crowd->people() : kNobody;
}
int Simulator::personContactCount() const {
  return impl_->person_contact_count;
}
int Simulator::personCollisionCount() const {
  return impl_->person_collision_count;
}
void Simulator::routePerson(int index, const std::vector<Point2>& waypoints, bool yields) {
  MB_ASSERT(impl_->crowd != nullptr, "routePerson without people (clean profile)");
  impl_->crowd->route(index, waypoints, yields);
  const Person& p = impl_->crowd->people()[index];
  impl_->person_bodies[index]->SetTransform(
      b2Vec2(static_cast<float>(p.position.x), static_cast<float>(p.position.y)), 0.0f);
}
const GlassMask& Simulator::glassSeenThrough() const {
  return impl_->glass;
}

void Simulator::teleport(const Pose2& pose) {
  impl_->pose = pose;
  impl_->robot->SetTransform(b2Vec2(static_cast<float>(pose.x), static_cast<float>(pose.y)),
                             static_cast<float>(pose.theta));
}

GlassMask transparentGlass(const OccupancyGrid& world, const GlassMask& glass,
                           const WorldConfig& config) {
  if (!config.realistic() || !config.glass_walls || glass.empty()) return {};
  MB_ASSERT(glass.cols() == world.cols() && glass.rows() == world.rows(),
            "glass mask and world differ in size");
  GlassMask seen_through(world.cols(), world.rows());
  for (int row = 0; row < world.rows(); ++row)
    for (int col = 0; col < world.cols(); ++col)
      if (glass.isGlass({col, row}) && !world.isFree({col, row})) seen_through.setGlass({col, row});
  return seen_through;
}

}  // namespace marblebot
