#include "people.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "marblebot/core/error.h"

namespace marblebot::sim {
namespace {

// The 8 graph directions (node columns, node rows) and their lengths in node steps.
constexpr int kDirCol[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDirRow[8] = {0, 1, 1, 1, 0, -1, -1, -1};
double stepLength(int d) {
  return d % 2 == 0 ? 1.0 : std::sqrt(2.0);
}

// Octile distance between nodes (node steps).
double octile(int dc, int dr) {
  const double a = std::abs(dc), b = std::abs(dr);
  return std::max(a, b) + (std::sqrt(2.0) - 1.0) * std::min(a, b);
}

// The minimum distance (m) between two people placed at t = 0, centre to centre, beyond their
// diameters.
constexpr double kInitialSpacingM = 0.3;
// A new place is at least this far from the person's current one when the map allows (m).
constexpr double kMinWalkM = 3.0;
// Shortcuts look at most this many graph nodes ahead (bounds the planning work).
constexpr std::size_t kShortcutLookahead = 60;
// Lateral slack of the yield test: the robot is "on the path" within the two radii plus this (m).
constexpr double kYieldLateralSlackM = 0.1;
// Places drawn for a new walk until one has a path (most are far enough and have one).
constexpr int kPlaceAttempts = 50;
// A polite person never steps nearer the robot than this beyond the two radii (m): whatever its
// path, it does not walk into the robot (nor shove it; its body is kinematic).
constexpr double kTouchGapM = 0.05;

}  // namespace

Crowd::Crowd(const OccupancyGrid& grid, const DistanceField& field, const WorldConfig& world,
             const std::vector<Point2>& marbles, double marble_radius_m, const Pose2& robot_start,
             RandomStream random)
    : grid_(grid),
      field_(field),
      world_(world),
      random_(random),
      needed_clearance_m_(world.person_radius_m + kWallMarginM) {
  // Map cells a person's centre may cross: wall clearance, and no marble near.
  const int cols = grid_.cols();
  clear_cell_.assign(static_cast<std::size_t>(cols) * grid_.rows(), 0);
  for (int row = 0; row < grid_.rows(); ++row)
    for (int col = 0; col < cols; ++col)
      if (field_.at({col, row}) >= needed_clearance_m_)
        clear_cell_[static_cast<std::size_t>(row) * cols + col] = 1;
  const double marble_keep_out = marble_radius_m + needed_clearance_m_;
  for (const Point2& m : marbles) {
    const CellIndex low = grid_.worldToCell({m.x - marble_keep_out, m.y + marble_keep_out});
    const CellIndex high = grid_.worldToCell({m.x + marble_keep_out, m.y - marble_keep_out});
    for (int row = std::max(0, low.row); row <= std::min(grid_.rows() - 1, high.row); ++row)
      for (int col = std::max(0, low.col); col <= std::min(cols - 1, high.col); ++col)
        if (distance(m, grid_.cellCentre({col, row})) < marble_keep_out)
          clear_cell_[static_cast<std::size_t>(row) * cols + col] = 0;
  }
  buildGraph();
  const int start_node = nearestWalkableNode({robot_start.x, robot_start.y});
  if (start_node < 0 || world_.people <= 0) return;
  markReachable(start_node);
  // Initial places: away from the robot's start and from each other.
  const Point2 start{robot_start.x, robot_start.y};
  const int attempts = 200 * world_.people + 100;
  for (int attempt = 0;
       attempt < attempts && !places_.empty() && static_cast<int>(people_.size()) < world_.people;
       ++attempt) {
    const Point2 p = nodeCentre(places_[random_.uniformIndex(places_.size())]);
    if (distance(p, start) < kStartKeepOutM) continue;
    const bool crowded = std::any_of(people_.begin(), people_.end(), [&](const Person& q) {
      return distance(p, q.position) < 2.0 * world_.person_radius_m + kInitialSpacingM;
    });
    if (crowded) continue;
    Person person;
    person.position = p;
    person.radius_m = world_.person_radius_m;
    people_.push_back(person);
    Walk w;
    w.path = {p};
    w.next = 1;
    w.stand_until_s = random_.uniform(0.0, world_.person_pause_s);  // not all at once
    walks_.push_back(w);
  }
}

bool Crowd::clearCell(CellIndex c) const {
  return grid_.contains(c) && clear_cell_[static_cast<std::size_t>(c.row) * grid_.cols() + c.col];
}

bool Crowd::walkable(Point2 p) const {
  return clearCell(grid_.worldToCell(p));
}

// Every map cell the segment crosses (sampled at half a cell) is clear.
bool Crowd::segmentClear(Point2 a, Point2 b) const {
  const double length = distance(a, b);
  const int samples = static_cast<int>(std::ceil(length / (0.5 * grid_.resolution()))) + 1;
  for (int s = 0; s <= samples; ++s) {
    const double t = static_cast<double>(s) / samples;
    if (!walkable({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)})) return false;
  }
  return true;
}

Point2 Crowd::nodeCentre(int node) const {
  const int i = node % node_cols_, j = node / node_cols_;
  return grid_.cellCentre({i * step_cells_ + step_cells_ / 2, j * step_cells_ + step_cells_ / 2});
}

void Crowd::buildGraph() {
  step_cells_ = std::max(1, static_cast<int>(std::lround(kWalkCellM / grid_.resolution())));
  node_cols_ = grid_.cols() / step_cells_;
  node_rows_ = grid_.rows() / step_cells_;
  edges_.assign(static_cast<std::size_t>(node_cols_) * node_rows_, 0);
  for (int j = 0; j < node_rows_; ++j)
    for (int i = 0; i < node_cols_; ++i) {
      const int node = j * node_cols_ + i;
      const Point2 a = nodeCentre(node);
      if (!walkable(a)) continue;
      for (int d = 0; d < 4; ++d) {  // each edge once, from its first end
        const int ni = i + kDirCol[d], nj = j + kDirRow[d];
        if (ni < 0 || nj < 0 || ni >= node_cols_ || nj >= node_rows_) continue;
        const int other = nj * node_cols_ + ni;
        if (!segmentClear(a, nodeCentre(other))) continue;
        edges_[node] |= static_cast<unsigned char>(1u << d);
        edges_[other] |= static_cast<unsigned char>(1u << (d + 4));
      }
    }
}

// The walkable node nearest to p within 1 m (-1: none).
int Crowd::nearestWalkableNode(Point2 p) const {
  if (node_cols_ == 0 || node_rows_ == 0) return -1;
  const CellIndex c = grid_.worldToCell(p);
  const int ci = std::clamp(c.col / step_cells_, 0, node_cols_ - 1);
  const int cj = std::clamp(c.row / step_cells_, 0, node_rows_ - 1);
  const int reach = static_cast<int>(std::ceil(1.0 / (step_cells_ * grid_.resolution())));
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int j = std::max(0, cj - reach); j <= std::min(node_rows_ - 1, cj + reach); ++j)
    for (int i = std::max(0, ci - reach); i <= std::min(node_cols_ - 1, ci + reach); ++i) {
      const int node = j * node_cols_ + i;
      const Point2 q = nodeCentre(node);
      if (edges_[node] == 0 || !segmentClear(p, q)) continue;
      const double d = distance(p, q);
      if (d < best_distance) best_distance = d, best = node;
    }
  return best;
}

// places_: the nodes connected to `from`, in breadth-first order.
void Crowd::markReachable(int from) {
  std::vector<unsigned char> seen(edges_.size(), 0);
  places_ = {from};
  seen[from] = 1;
  for (std::size_t k = 0; k < places_.size(); ++k) {
    const int node = places_[k];
    const int i = node % node_cols_, j = node / node_cols_;
    for (int d = 0; d < 8; ++d) {
      if (!(edges_[node] & (1u << d))) continue;
      const int other = (j + kDirRow[d]) * node_cols_ + (i + kDirCol[d]);
      if (!seen[other]) seen[other] = 1, places_.push_back(other);
    }
  }
}

// A* over the walk graph (node steps; ties broken by node index, so deterministic). Empty when
// `to` cannot be reached.
std::vector<int> Crowd::shortestPath(int from, int to, const KeepOut& keep_out) const {
  const std::size_t n = edges_.size();
  std::vector<double> cost(n, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const int ti = to % node_cols_, tj = to / node_cols_;
  auto heuristic = [&](int node) { return octile(node % node_cols_ - ti, node / node_cols_ - tj); };
  cost[from] = 0.0;
  open.push({heuristic(from), from});
  while (!open.empty()) {
    const auto [f, node] = open.top();
    open.pop();
    if (node == to) break;
    if (f > cost[node] + heuristic(node) + 1e-9) continue;  // stale entry
    const int i = node % node_cols_, j = node / node_cols_;
    for (int d = 0; d < 8; ++d) {
      if (!(edges_[node] & (1u << d))) continue;
      const int other = (j + kDirRow[d]) * node_cols_ + (i + kDirCol[d]);
      if (keep_out.entered(nodeCentre(node), nodeCentre(other))) continue;
      const double c = cost[node] + stepLength(d);
      if (c >= cost[other]) continue;
      cost[other] = c;
      parent[other] = node;
      open.push({c + heuristic(other), other});
    }
  }
  if (from != to && parent[to] < 0) return {};
  std::vector<int> path;
  for (int node = to; node != -1; node = parent[node]) path.push_back(node);
  std::reverse(path.begin(), path.end());
  return path;
}

// Waypoints (world m) from `from` to node `to_node`: the graph path shortcut by line of sight.
// Empty when there is none.
std::vector<Point2> Crowd::plan(Point2 from, int to_node, const KeepOut& keep_out) const {
  const int from_node = nearestWalkableNode(from);
  if (from_node < 0 || keep_out.contains(nodeCentre(to_node))) return {};
  const std::vector<int> nodes = shortestPath(from_node, to_node, keep_out);
  if (nodes.empty()) return {};
  std::vector<Point2> points{from};
  for (int node : nodes) points.push_back(nodeCentre(node));
  std::vector<Point2> path{from};
  std::size_t anchor = 0;
  while (anchor + 1 < points.size()) {
    std::size_t reach = anchor + 1;
    const std::size_t last = std::min(points.size() - 1, anchor + kShortcutLookahead);
    for (std::size_t k = last; k > anchor + 1; --k)
      if (segmentClear(points[anchor], points[k]) &&
          distanceToSegment(keep_out.centre, points[anchor], points[k]) >=
              std::min(keep_out.radius_m, distance(keep_out.centre, points[anchor]))) {
        reach = k;
        break;
      }
    path.push_back(points[reach]);
    anchor = reach;
  }
  return path;
}

void Crowd::chooseNextPlace(std::size_t index, double now_s, const KeepOut& keep_out) {
  Person& person = people_[index];
  Walk& w = walks_[index];
  std::vector<Point2> path;
  // Places far enough away (the last attempt takes any), until one has a path.
  for (int attempt = 0; attempt < kPlaceAttempts && path.size() < 2; ++attempt) {
    const int node = places_[random_.uniformIndex(places_.size())];
    if (distance(nodeCentre(node), person.position) >= kMinWalkM || attempt + 1 == kPlaceAttempts)
      path = plan(person.position, node, keep_out);
  }
  w.waited_s = 0.0;
  if (path.size() < 2) {  // nowhere to go from here: stand another pause
    w.path = {person.position};
    w.next = 1;
    w.stand_until_s = now_s + world_.person_pause_s;
    return;
  }
  w.path = std::move(path);
  w.next = 1;
}

// The robot is within kYieldGapM (surface to surface) ahead on the person's remaining path:
// its centre projects onto the next contact + kYieldGapM of path (beyond the person's centre)
// within the two radii plus kYieldLateralSlackM of it, or is that close to a corner of it.
bool Crowd::robotAhead(const Person& person, const Walk& w, Point2 robot,
                       double robot_radius_m) const {
  const double lateral = person.radius_m + robot_radius_m + kYieldLateralSlackM;
  double left = person.radius_m + robot_radius_m + kYieldGapM;  // path still to look along (m)
  Point2 a = person.position;
  for (std::size_t k = w.next; k < w.path.size() && left > 0.0; ++k) {
    const double length = distance(a, w.path[k]);
    if (length <= 0.0) continue;
    const double used = std::min(length, left);
    const double ux = (w.path[k].x - a.x) / length, uy = (w.path[k].y - a.y) / length;
    const double along = (robot.x - a.x) * ux + (robot.y - a.y) * uy;
    const double across = std::abs((robot.x - a.x) * uy - (robot.y - a.y) * ux);
    if (along > 0.0 && along <= used && across < lateral) return true;
    if (used == length && k + 1 < w.path.size() && distance(robot, w.path[k]) < lateral)
      return true;  // at a corner of the path
    left -= used;
    a = w.path[k];
  }
  return false;
}

// Along the path by speed * dt; on the last waypoint, a pause starts.
void Crowd::walk(Person& person, Walk& w, double now_s, double dt_s) {
  double left = world_.person_speed_m_s * dt_s;  // m still to walk this tick
  while (left > 0.0 && w.next < w.path.size()) {
    const Point2 target = w.path[w.next];
    const double d = distance(person.position, target);
    if (d <= left) {
      person.position = target;
      left -= d;
      ++w.next;
      continue;
    }
    person.position.x += (target.x - person.position.x) * left / d;
    person.position.y += (target.y - person.position.y) * left / d;
    left = 0.0;
  }
  if (w.next >= w.path.size()) w.stand_until_s = now_s + world_.person_pause_s;
}

void Crowd::advance(double now_s, double dt_s, Point2 robot, double robot_radius_m) {
  for (std::size_t index = 0; index < people_.size(); ++index) {
    Person& person = people_[index];
    Walk& w = walks_[index];
    const Point2 before = person.position;
    const KeepOut keep_out{
        robot, robot_radius_m + person.radius_m + kYieldLateralSlackM + 0.5 * kWalkCellM};
    const bool at_place = w.next >= w.path.size();
    if (at_place && now_s + 1e-9 >= w.stand_until_s) chooseNextPlace(index, now_s, keep_out);
    person.standing = true;
    if (w.next < w.path.size()) {
      // The step this tick; a polite person does not take one that would touch the robot.
      Person moved = person;
      Walk stepped = w;
      walk(moved, stepped, now_s, dt_s);
      const double touching = person.radius_m + robot_radius_m + kTouchGapM;
      const bool would_touch = distance(moved.position, robot) < touching &&
                               distance(moved.position, robot) < distance(person.position, robot);
      if (w.yields && (would_touch || robotAhead(person, w, robot, robot_radius_m))) {
        w.waited_s += dt_s;
        if (w.waited_s >= kPatienceS) chooseNextPlace(index, now_s, keep_out);
      } else {
        person = moved;
        w = std::move(stepped);
        w.waited_s = 0.0;
        person.standing = false;
      }
    }
    person.velocity = {(person.position.x - before.x) / dt_s,
                       (person.position.y - before.y) / dt_s};
  }
}

void Crowd::route(int index, const std::vector<Point2>& waypoints, bool yields) {
  MB_ASSERT(index >= 0 && index < static_cast<int>(people_.size()) && !waypoints.empty(),
            "route of a person that does not exist, or no waypoints");
  Person& person = people_[index];
  Walk& w = walks_[index];
  person.position = waypoints.front();
  person.velocity = {0.0, 0.0};
  w.path = waypoints;
  w.next = 1;
  w.waited_s = 0.0;
  w.yields = yields;
  w.stand_until_s = 0.0;
  if (w.next >= w.path.size()) w.stand_until_s = std::numeric_limits<double>::infinity();
}

}  // namespace marblebot::sim
