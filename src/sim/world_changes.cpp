// The realistic world's changes to the map (see world_changes.h).
#include "marblebot/sim/world_changes.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <vector>

#include "marblebot/core/random.h"
#include "marblebot/map/doorways.h"

namespace marblebot {
namespace {

// A closed door must leave the start connected to this share of the places it reached before,
// where a place is a free cell the robot's centre can be on with kDoorPassageMarginM to spare
// beyond its radius (a planner keeps a margin: a squeeze it cannot plan through is no way).
constexpr double kDoorMinReachableShare = 0.6;
constexpr double kDoorPassageMarginM = 0.1;
// Free-standing obstacles: at most this across, at least this many cells (specks of a scan are
// not furniture).
constexpr double kObstacleMaxSizeM = 2.0;
constexpr int kObstacleMinCells = 8;
// Every change keeps this far from the robot's start (m).
constexpr double kStartKeepOutM = 2.0;
constexpr int kAttemptsPerChange = 30;

int cellsFor(double metres, double resolution) {
  return std::max(1, static_cast<int>(std::lround(metres / resolution)));
}

void fillDoor(OccupancyGrid& grid, const Doorway& door) {
  for (const CellIndex& c : door.cells) grid.set(c, CellState::kOccupied);
}

// Per cell (row-major): whether the robot's centre fits there with `clearance_m` to the walls.
std::vector<std::uint8_t> robotPlaces(const OccupancyGrid& grid, const DistanceField& field,
                                      double clearance_m) {
  std::vector<std::uint8_t> places(static_cast<std::size_t>(grid.cols()) * grid.rows(), 0);
  for (int row = 0; row < grid.rows(); ++row)
    for (int col = 0; col < grid.cols(); ++col)
      places[static_cast<std::size_t>(row) * grid.cols() + col] =
          field.at({col, row}) >= clearance_m;
  return places;
}

// Takes away the places within clearance_m of a door's cells (the door closed: exact for the
// squares' centres, as the distance field's wall squares).
void closeDoorPlaces(std::vector<std::uint8_t>& places, const OccupancyGrid& grid,
                     const Doorway& door, double clearance_m) {
  const int reach = static_cast<int>(std::ceil(clearance_m / grid.resolution())) + 1;
  for (const CellIndex& d : door.cells)
    for (int dr = -reach; dr <= reach; ++dr)
      for (int dc = -reach; dc <= reach; ++dc) {
        const CellIndex c{d.col + dc, d.row + dr};
        if (!grid.contains(c)) continue;
        // The gap from c's centre to the door square: |offset| - half a cell on each axis.
        const double gx = std::max(0.0, std::abs(dc) - 0.5) * grid.resolution();
        const double gy = std::max(0.0, std::abs(dr) - 0.5) * grid.resolution();
        if (std::hypot(gx, gy) < clearance_m)
          places[static_cast<std::size_t>(c.row) * grid.cols() + c.col] = 0;
      }
}

// The places 4-connected to `start` (none when it is not one), and how many they are.
std::vector<std::uint8_t> connectedPlaces(const std::vector<std::uint8_t>& places,
                                          const OccupancyGrid& grid, CellIndex start, int& count) {
  const int cols = grid.cols();
  auto at = [&](CellIndex c) { return static_cast<std::size_t>(c.row) * cols + c.col; };
  std::vector<std::uint8_t> seen(places.size(), 0);
  count = 0;
  if (!grid.contains(start) || !places[at(start)]) return seen;
  std::vector<CellIndex> stack{start};
  seen[at(start)] = 1;
  while (!stack.empty()) {
    const CellIndex c = stack.back();
    stack.pop_back();
    ++count;
    const CellIndex next[4] = {
        {c.col + 1, c.row}, {c.col - 1, c.row}, {c.col, c.row + 1}, {c.col, c.row - 1}};
    for (const CellIndex& n : next) {
      if (!grid.contains(n) || !places[at(n)] || seen[at(n)]) continue;
      seen[at(n)] = 1;
      stack.push_back(n);
    }
  }
  return seen;
}

int reachablePlaces(const std::vector<std::uint8_t>& places, const OccupancyGrid& grid,
                    CellIndex start) {
  int count = 0;
  connectedPlaces(places, grid, start, count);
  return count;
}

bool nearStart(Point2 p, const Pose2& start) {
  return distance(p, Point2{start.x, start.y}) < kStartKeepOutM;
}

void closeDoors(const OccupancyGrid& map, const DistanceField& field, const WorldConfig& w,
                double robot_radius_m, const Pose2& start, RandomStream& random,
                WorldChanges& out) {
  std::vector<Doorway> doors = findDoorways(map);
  out.doors_found = static_cast<int>(doors.size());
  const int wanted = static_cast<int>(std::lround(w.closed_door_share * doors.size()));
  if (wanted == 0) return;
  // A seeded shuffle (Fisher-Yates) decides which doors are tried first.
  for (std::size_t i = doors.size(); i > 1; --i)
    std::swap(doors[i - 1], doors[random.uniformIndex(i)]);
  const CellIndex start_cell = map.worldToCell({start.x, start.y});
  const double clearance = robot_radius_m + kDoorPassageMarginM;
  std::vector<std::uint8_t> places = robotPlaces(map, field, clearance);
  const int reachable_before = reachablePlaces(places, map, start_cell);
  int closed = 0;
  for (const Doorway& door : doors) {
    if (closed >= wanted) break;
    const ClosedDoor ends{door.a, door.b};
    if (nearStart(ends.middle(), start)) continue;
    std::vector<std::uint8_t> trial = places;
    closeDoorPlaces(trial, map, door, clearance);
    if (reachablePlaces(trial, map, start_cell) < kDoorMinReachableShare * reachable_before)
      continue;
    places = std::move(trial);
    fillDoor(out.grid, door);
    out.closed_doors.push_back(ends);
    ++closed;
  }
}

// 8-connected groups of occupied cells.
std::vector<std::vector<CellIndex>> occupiedComponents(const OccupancyGrid& map) {
  const int cols = map.cols(), rows = map.rows();
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(cols) * rows, 0);
  std::vector<std::vector<CellIndex>> components;
  for (int row = 0; row < rows; ++row)
    for (int col = 0; col < cols; ++col) {
      const std::size_t i = static_cast<std::size_t>(row) * cols + col;
      if (seen[i] || map.at({col, row}) != CellState::kOccupied) continue;
      std::vector<CellIndex> cells;
      std::vector<CellIndex> stack{{col, row}};
      seen[i] = 1;
      while (!stack.empty()) {
        const CellIndex c = stack.back();
        stack.pop_back();
        cells.push_back(c);
        for (int dr = -1; dr <= 1; ++dr)
          for (int dc = -1; dc <= 1; ++dc) {
            const CellIndex n{c.col + dc, c.row + dr};
            if (!map.contains(n) || map.at(n) != CellState::kOccupied) continue;
            std::uint8_t& s = seen[static_cast<std::size_t>(n.row) * cols + n.col];
            if (s) continue;
            s = 1;
            stack.push_back(n);
          }
      }
      components.push_back(std::move(cells));
    }
  return components;
}

bool freeStanding(const OccupancyGrid& map, const std::vector<CellIndex>& cells) {
  if (static_cast<int>(cells.size()) < kObstacleMinCells) return false;
  int c0 = map.cols(), c1 = -1, r0 = map.rows(), r1 = -1;
  for (const CellIndex& c : cells) {
    c0 = std::min(c0, c.col), c1 = std::max(c1, c.col);
    r0 = std::min(r0, c.row), r1 = std::max(r1, c.row);
  }
  if (c0 == 0 || r0 == 0 || c1 == map.cols() - 1 || r1 == map.rows() - 1) return false;
  const int max_cells = cellsFor(kObstacleMaxSizeM, map.resolution());
  return c1 - c0 + 1 <= max_cells && r1 - r0 + 1 <= max_cells;
}

Point2 centroid(const OccupancyGrid& grid, const std::vector<CellIndex>& cells) {
  Point2 sum{0.0, 0.0};
  for (const CellIndex& c : cells) {
    const Point2 p = grid.cellCentre(c);
    sum.x += p.x, sum.y += p.y;
  }
  return {sum.x / cells.size(), sum.y / cells.size()};
}

// Whether the obstacle's cells shifted by (dc, dr) land where the world (the obstacle itself
// taken out) is free over the obstacle's bounding box widened by the robot's passage on every
// side, so the robot can still pass between it and anything else.
bool canMoveTo(const OccupancyGrid& world, const std::vector<CellIndex>& cells, int dc, int dr,
               double passage_m) {
  int c0 = world.cols(), c1 = -1, r0 = world.rows(), r1 = -1;
  for (const CellIndex& c : cells) {
    c0 = std::min(c0, c.col), c1 = std::max(c1, c.col);
    r0 = std::min(r0, c.row), r1 = std::max(r1, c.row);
  }
  const int margin = static_cast<int>(std::ceil(passage_m / world.resolution()));
  for (int r = r0 + dr - margin; r <= r1 + dr + margin; ++r)
    for (int c = c0 + dc - margin; c <= c1 + dc + margin; ++c)
      if (!world.isFree({c, r})) return false;
  return true;
}

void moveObstacles(const OccupancyGrid& map, const WorldConfig& w, double robot_radius_m,
                   const Pose2& start, RandomStream& random, WorldChanges& out) {
  std::vector<std::vector<CellIndex>> obstacles;
  for (std::vector<CellIndex>& c : occupiedComponents(map))
    if (freeStanding(map, c)) obstacles.push_back(std::move(c));
  const int wanted = static_cast<int>(std::lround(w.moved_obstacle_share * obstacles.size()));
  const int max_shift = static_cast<int>(std::floor(w.moved_obstacle_max_m / map.resolution()));
  if (wanted == 0 || max_shift == 0) return;
  for (std::size_t i = obstacles.size(); i > 1; --i)
    std::swap(obstacles[i - 1], obstacles[random.uniformIndex(i)]);
  // The ring left free round a moved obstacle is one the planner can use (the robot's centre
  // kDoorPassageMarginM beyond its radius from both sides, a cell more for the grid's rounding):
  // a ring it cannot plan through would cut the corridor the obstacle stands in.
  const double passage = 2.0 * (robot_radius_m + kDoorPassageMarginM) + map.resolution();
  int moved = 0;
  for (const std::vector<CellIndex>& cells : obstacles) {
    if (moved >= wanted) break;
    const Point2 from = centroid(map, cells);
    if (nearStart(from, start)) continue;
    for (const CellIndex& c : cells) out.grid.set(c, CellState::kFree);
    bool placed = false;
    for (int attempt = 0; attempt < kAttemptsPerChange && !placed; ++attempt) {
      const int dc = static_cast<int>(random.uniformIndex(2 * max_shift + 1)) - max_shift;
      const int dr = static_cast<int>(random.uniformIndex(2 * max_shift + 1)) - max_shift;
      if (dc == 0 && dr == 0) continue;
      const Point2 to{from.x + dc * map.resolution(), from.y - dr * map.resolution()};
      if (nearStart(to, start) || !canMoveTo(out.grid, cells, dc, dr, passage)) continue;
      for (const CellIndex& c : cells) out.grid.set({c.col + dc, c.row + dr}, CellState::kOccupied);
      out.moved_obstacles.push_back({from, to, static_cast<int>(cells.size())});
      placed = true;
    }
    if (!placed)
      for (const CellIndex& c : cells) out.grid.set(c, CellState::kOccupied);  // stays put
    moved += placed;
  }
}

// Cells whose centre lies inside the box (expanded by `margin_m` on every side).
std::vector<CellIndex> boxCells(const OccupancyGrid& grid, const WorldBox& box, double margin_m) {
  const double hl = box.half_length_m + margin_m, hw = box.half_width_m + margin_m;
  const double reach = std::hypot(hl, hw);
  const CellIndex lo = grid.worldToCell({box.centre.x - reach, box.centre.y + reach});
  const CellIndex hi = grid.worldToCell({box.centre.x + reach, box.centre.y - reach});
  const double c = std::cos(box.yaw_rad), s = std::sin(box.yaw_rad);
  std::vector<CellIndex> cells;
  for (int row = lo.row; row <= hi.row; ++row)
    for (int col = lo.col; col <= hi.col; ++col) {
      const Point2 p = grid.cellCentre({col, row});
      const double dx = p.x - box.centre.x, dy = p.y - box.centre.y;
      if (std::abs(c * dx + s * dy) <= hl && std::abs(-s * dx + c * dy) <= hw)
        cells.push_back({col, row});
    }
  return cells;
}

// What a placed box or distractor leaves the robot all round it (m): its diameter plus 0.3 m.
double placementPassage(double robot_radius_m) {
  return 2.0 * robot_radius_m + 0.3;
}

// Free cells of the map at least clearance_m from its walls, row-major.
std::vector<CellIndex> cellsWithClearance(const OccupancyGrid& map, const DistanceField& field,
                                          double clearance_m) {
  std::vector<CellIndex> cells;
  for (int row = 0; row < map.rows(); ++row)
    for (int col = 0; col < map.cols(); ++col)
      if (map.isFree({col, row}) && field.at({col, row}) >= clearance_m)
        cells.push_back({col, row});
  return cells;
}

// Whether every cell of `box` widened by margin_m is free in `grid`.
bool freeAround(const OccupancyGrid& grid, const WorldBox& box, double margin_m) {
  const std::vector<CellIndex> around = boxCells(grid, box, margin_m);
  return std::all_of(around.begin(), around.end(),
                     [&](const CellIndex& c) { return grid.isFree(c); });
}

void placeBoxes(const OccupancyGrid& map, const DistanceField& field, const WorldConfig& w,
                double robot_radius_m, const Pose2& start, RandomStream& random,
                WorldChanges& out) {
  if (w.unmapped_boxes == 0) return;
  const double passage = placementPassage(robot_radius_m);
  const std::vector<CellIndex> free_cells = cellsWithClearance(map, field, passage);
  if (free_cells.empty()) return;
  for (int b = 0; b < w.unmapped_boxes; ++b) {
    for (int attempt = 0; attempt < kAttemptsPerChange; ++attempt) {
      WorldBox box;
      box.centre = map.cellCentre(free_cells[random.uniformIndex(free_cells.size())]);
      box.half_length_m = 0.5 * random.uniform(w.unmapped_box_min_m, w.unmapped_box_max_m);
      box.half_width_m = 0.5 * random.uniform(w.unmapped_box_min_m, w.unmapped_box_max_m);
      box.yaw_rad = random.uniform(-kPi / 2, kPi / 2);
      const double half_diagonal = std::hypot(box.half_length_m, box.half_width_m);
      if (nearStart(box.centre, start) || field.atWorld(box.centre) < half_diagonal + passage)
        continue;
      // Clear of what the world already has (other boxes, moved obstacles, closed doors).
      if (!freeAround(out.grid, box, passage)) continue;
      for (const CellIndex& c : boxCells(out.grid, box, 0.0)) out.grid.set(c, CellState::kOccupied);
      out.unmapped_boxes.push_back(box);
      break;
    }
  }
}

// A footprint on the floor as a box for the placement rules: a box its own, a round one the
// square around it.
WorldBox footprintOf(const Distractor& d) {
  return {d.at, 0.5 * d.length_m, 0.5 * d.width_m, d.yaw_rad};
}

std::vector<CellIndex> footprintCells(const OccupancyGrid& grid, const Distractor& d) {
  if (d.shape == Distractor::Shape::kBox) return boxCells(grid, footprintOf(d), 0.0);
  std::vector<CellIndex> cells;
  const double radius = 0.5 * d.length_m;
  for (const CellIndex& c : boxCells(grid, {d.at, radius, radius, 0.0}, 0.0))
    if (distance(grid.cellCentre(c), d.at) <= radius) cells.push_back(c);
  return cells;
}

Distractor drawDistractor(bool red, RandomStream& random) {
  Distractor d;
  if (red) {
    const bool box = random.uniform01() < 0.5;
    d.shape = box ? Distractor::Shape::kBox : Distractor::Shape::kCylinder;
    d.length_m = box ? random.uniform(0.3, 0.7) : 2.0 * random.uniform(0.1, 0.35);
    d.width_m = box ? random.uniform(0.3, 0.7) : d.length_m;
    d.height_m = random.uniform(0.3, 1.2);
    d.yaw_rad = box ? random.uniform(-kPi / 2, kPi / 2) : 0.0;
    d.b = static_cast<std::uint8_t>(random.uniform(25, 65));
    d.g = static_cast<std::uint8_t>(random.uniform(25, 65));
    d.r = static_cast<std::uint8_t>(random.uniform(180, 240));
    return d;
  }
  // Spheres of the marbles' size (0.5 m radius) in green, blue or yellow (BGR).
  static constexpr std::uint8_t kColours[3][3] = {{40, 200, 40}, {220, 90, 40}, {40, 210, 230}};
  const auto& c = kColours[random.uniformIndex(3)];
  d.shape = Distractor::Shape::kSphere;
  d.length_m = d.width_m = d.height_m = 1.0;
  d.b = c[0], d.g = c[1], d.r = c[2];
  return d;
}

void placeDistractors(const OccupancyGrid& map, const DistanceField& field, const WorldConfig& w,
                      double robot_radius_m, const Pose2& start, RandomStream& random,
                      WorldChanges& out) {
  out.body_grid = out.grid;
  const int total = w.distractor_red_objects + w.distractor_spheres;
  if (total == 0) return;
  const double passage = placementPassage(robot_radius_m);
  const std::vector<CellIndex> free_cells = cellsWithClearance(map, field, passage);
  if (free_cells.empty()) return;
  for (int k = 0; k < total; ++k) {
    Distractor d = drawDistractor(k < w.distractor_red_objects, random);
    for (int attempt = 0; attempt < kAttemptsPerChange; ++attempt) {
      d.at = map.cellCentre(free_cells[random.uniformIndex(free_cells.size())]);
      const double half_diagonal = std::hypot(0.5 * d.length_m, 0.5 * d.width_m);
      if (nearStart(d.at, start) || field.atWorld(d.at) < half_diagonal + passage) continue;
      if (!freeAround(out.body_grid, footprintOf(d), passage)) continue;
      for (const CellIndex& c : footprintCells(out.body_grid, d))
        out.body_grid.set(c, CellState::kOccupied);
      out.distractors.push_back(d);
      break;
    }
  }
}

// The places of `world` a robot of robot_radius_m can reach from `start` (see closeDoors).
std::vector<std::uint8_t> placesFromStart(const OccupancyGrid& world, double robot_radius_m,
                                          const Pose2& start) {
  const DistanceField field(world);
  const std::vector<std::uint8_t> places =
      robotPlaces(world, field, robot_radius_m + kDoorPassageMarginM);
  int count = 0;
  return connectedPlaces(places, world, world.worldToCell({start.x, start.y}), count);
}

// Whether one of `places` lies within within_m of p.
bool placeWithin(const std::vector<std::uint8_t>& places, const OccupancyGrid& world, Point2 p,
                 double within_m) {
  const CellIndex centre = world.worldToCell(p);
  const int reach = static_cast<int>(std::ceil(within_m / world.resolution()));
  for (int dr = -reach; dr <= reach; ++dr)
    for (int dc = -reach; dc <= reach; ++dc) {
      const CellIndex c{centre.col + dc, centre.row + dr};
      if (world.contains(c) && places[static_cast<std::size_t>(c.row) * world.cols() + c.col] &&
          distance(world.cellCentre(c), p) <= within_m)
        return true;
    }
  return false;
}

}  // namespace

std::vector<ClosedDoor> findDoors(const OccupancyGrid& map) {
  std::vector<ClosedDoor> ends;
  for (const Doorway& d : findDoorways(map)) ends.push_back({d.a, d.b});
  return ends;
}

int reachableMarbles(const OccupancyGrid& world, double robot_radius_m, const Pose2& start,
                     const std::vector<Point2>& marbles, double marble_radius_m) {
  const std::vector<std::uint8_t> places = placesFromStart(world, robot_radius_m, start);
  const double touch = robot_radius_m + marble_radius_m + kDoorPassageMarginM;
  return static_cast<int>(std::count_if(marbles.begin(), marbles.end(), [&](const Point2& m) {
    return placeWithin(places, world, m, touch);
  }));
}

std::vector<bool> reachableDoors(const OccupancyGrid& world, double robot_radius_m,
                                 const Pose2& start, const std::vector<ClosedDoor>& doors,
                                 double within_m) {
  const std::vector<std::uint8_t> places = placesFromStart(world, robot_radius_m, start);
  std::vector<bool> reachable;
  for (const ClosedDoor& door : doors)
    reachable.push_back(placeWithin(places, world, door.middle(), within_m));
  return reachable;
}

WorldChanges makeRealisticWorld(const OccupancyGrid& map, const DistanceField& field,
                                const WorldConfig& world, double robot_radius_m, const Pose2& start,
                                std::uint64_t seed) {
  WorldChanges out;
  out.grid = map;
  RandomStream random(seed, "world");
  closeDoors(map, field, world, robot_radius_m, start, random, out);
  moveObstacles(map, world, robot_radius_m, start, random, out);
  placeBoxes(map, field, world, robot_radius_m, start, random, out);
  placeDistractors(map, field, world, robot_radius_m, start, random, out);
  return out;
}

}  // namespace marblebot
