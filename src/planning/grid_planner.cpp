#include "grid_planner.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <queue>

#include "marblebot/core/error.h"
#include "marblebot/map/raster.h"

namespace marblebot::planning_detail {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Lattice points within this many spacings of a query's end may join it.
constexpr int kEntryReach = 2;

}  // namespace

GridPlanner::GridPlanner(const OccupancyGrid& grid, const DistanceField& field, double clearance_m,
                         int stride, ClearancePreference preference)
    : grid_(grid),
      field_(field),
      clearance_m_(clearance_m),
      stride_(std::max(1, stride)),
      preference_(preference) {
  const int offset = stride_ / 2;
  cols_ = grid.cols() > offset ? (grid.cols() - offset + stride_ - 1) / stride_ : 0;
  rows_ = grid.rows() > offset ? (grid.rows() - offset + stride_ - 1) / stride_ : 0;
  spacing_m_ = stride_ * grid.resolution();
  // Every point of an edge is within half its length of an end.
  const double orthogonal = clearance_m_ + 0.5 * spacing_m_;
  const double diagonal = clearance_m_ + 0.5 * std::sqrt(2.0) * spacing_m_;
  level_.assign(static_cast<std::size_t>(cols_) * rows_, 0);
  for (int j = 0; j < rows_; ++j)
    for (int i = 0; i < cols_; ++i) {
      const double f = field.at({offset + i * stride_, offset + j * stride_});
      level_[static_cast<std::size_t>(j) * cols_ + i] = f >= diagonal ? 2 : f >= orthogonal ? 1 : 0;
    }
  labelComponents();
  if (preference_.weight > 0 && preference_.clearance_m > clearance_m_) {
    const double span = preference_.clearance_m - clearance_m_;
    shortfall_.resize(level_.size());
    for (int j = 0; j < rows_; ++j)
      for (int i = 0; i < cols_; ++i) {
        const double f = field.at({offset + i * stride_, offset + j * stride_});
        shortfall_[static_cast<std::size_t>(j) * cols_ + i] =
            static_cast<float>(std::clamp((preference_.clearance_m - f) / span, 0.0, 1.0));
      }
  }
  g_.assign(level_.size() + 1, 0.0);
  parent_.assign(level_.size() + 1, -1);
  seen_.assign(level_.size() + 1, 0);
  closed_.assign(level_.size() + 1, 0);
}

Point2 GridPlanner::position(int point) const {
  const int offset = stride_ / 2;
  return grid_.cellCentre({offset + (point % cols_) * stride_, offset + (point / cols_) * stride_});
}

bool GridPlanner::edgeValid(int u, int di, int dj) const {
  const int ni = u % cols_ + di, nj = u / cols_ + dj;
  if (ni < 0 || nj < 0 || ni >= cols_ || nj >= rows_) return false;
  const int needed = di != 0 && dj != 0 ? 2 : 1;
  return level_[u] >= needed && level_[nj * cols_ + ni] >= needed;
}

void GridPlanner::labelComponents() {
  component_.assign(level_.size(), -1);
  std::deque<int> queue;
  int label = 0;
  for (std::size_t start = 0; start < level_.size(); ++start) {
    if (level_[start] == 0 || component_[start] >= 0) continue;
    component_[start] = label;
    queue.push_back(static_cast<int>(start));
    while (!queue.empty()) {
      const int p = queue.front();
      queue.pop_front();
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          if ((di == 0 && dj == 0) || !edgeValid(p, di, dj)) continue;
          const int q = (p / cols_ + dj) * cols_ + p % cols_ + di;
          if (component_[q] >= 0) continue;
          component_[q] = label;
          queue.push_back(q);
        }
    }
    ++label;
  }
}

bool GridPlanner::segmentClear(Point2 a, Point2 b) const {
  return segmentKeeps(a, b, clearance_m_);
}

bool GridPlanner::segmentKeeps(Point2 a, Point2 b, double clearance_m) const {
  return segmentClearanceBound(grid_, field_, a, b, clearance_m) >= clearance_m;
}

double GridPlanner::shortcutClearance(double stretch_m) const {
  if (!prefersClearance()) return clearance_m_;
  return std::max(clearance_m_, std::min(preference_.clearance_m, stretch_m) - grid_.resolution());
}

bool GridPlanner::joinClear(Point2 end, Point2 lattice_point) const {
  const double step = grid_.resolution() / 8.0;
  const int samples = std::max(1, static_cast<int>(std::ceil(distance(end, lattice_point) / step)));
  for (int k = 0; k <= samples; ++k) {
    const double t = static_cast<double>(k) / samples;
    const Point2 p{end.x + t * (lattice_point.x - end.x), end.y + t * (lattice_point.y - end.y)};
    if (field_.atWorld(p) < clearance_m_) return false;
  }
  return true;
}

// The valid lattice points near p whose straight segment to p keeps the clearance.
std::vector<GridPlanner::Entry> GridPlanner::entries(Point2 p) const {
  std::vector<Entry> found;
  const int offset = stride_ / 2;
  const CellIndex cell = grid_.worldToCell(p);
  const int i0 = static_cast<int>(std::lround(double(cell.col - offset) / stride_));
  const int j0 = static_cast<int>(std::lround(double(cell.row - offset) / stride_));
  for (int j = j0 - kEntryReach; j <= j0 + kEntryReach; ++j)
    for (int i = i0 - kEntryReach; i <= i0 + kEntryReach; ++i) {
      if (i < 0 || j < 0 || i >= cols_ || j >= rows_) continue;
      const int q = j * cols_ + i;
      if (level_[q] > 0 && joinClear(p, position(q)))
        found.push_back({q, distance(p, position(q))});
    }
  return found;
}

// A* from the sources (each with its cost from the start) to any target (each with its cost
// to the goal); returns the lattice points in order. The workspace entries of this query carry
// its stamp, so nothing is cleared between queries.
std::optional<std::vector<int>> GridPlanner::search(const std::vector<Entry>& sources,
                                                    const std::vector<Entry>& targets, Point2 goal,
                                                    GridSearchStats* stats) const {
  const int goal_node = static_cast<int>(level_.size());  // virtual: reached from a target
  if (++query_ == 0) {                                    // the stamps wrapped around: start afresh
    std::fill(seen_.begin(), seen_.end(), 0);
    std::fill(closed_.begin(), closed_.end(), 0);
    query_ = 1;
  }
  auto cost = [&](int q) { return seen_[q] == query_ ? g_[q] : kInfinity; };
  using Item = std::pair<double, int>;  // (f, point): ties go to the lower index
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  auto push = [&](int q, double g, int from) {
    if (closed_[q] == query_ || g >= cost(q)) return;
    g_[q] = g;
    parent_[q] = from;
    seen_[q] = query_;
    open.push({g + (q == goal_node ? 0.0 : distance(position(q), goal)), q});
  };
  for (const Entry& s : sources) push(s.point, s.cost_m, -1);
  const double diagonal = std::sqrt(2.0) * spacing_m_;
  while (!open.empty()) {
    const int u = open.top().second;
    open.pop();
    if (closed_[u] == query_) continue;
    closed_[u] = query_;
    if (u == goal_node) break;
    if (stats) ++stats->expansions;
    for (const Entry& t : targets)
      if (t.point == u) push(goal_node, g_[u] + t.cost_m, u);
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        if ((di == 0 && dj == 0) || !edgeValid(u, di, dj)) continue;
        const int v = (u / cols_ + dj) * cols_ + u % cols_ + di;
        const double length = di && dj ? diagonal : spacing_m_;
        const double penalty =
            prefersClearance() ? preference_.weight * 0.5 * (shortfall_[u] + shortfall_[v]) : 0.0;
        push(v, g_[u] + length * (1.0 + penalty), u);
      }
  }
  if (closed_[goal_node] != query_) return std::nullopt;
  std::vector<int> points;
  for (int p = parent_[goal_node]; p >= 0; p = parent_[p]) points.push_back(p);
  std::reverse(points.begin(), points.end());
  return points;
}

namespace {

bool shareAComponent(const std::vector<std::int32_t>& component, const auto& sources,
                     const auto& targets) {
  for (const auto& s : sources)
    for (const auto& t : targets)
      if (component[s.point] == component[t.point]) return true;
  return false;
}

}  // namespace

bool GridPlanner::connected(Point2 from, Point2 to) const {
  return segmentClear(from, to) || shareAComponent(component_, entries(from), entries(to));
}

std::optional<std::vector<Point2>> GridPlanner::latticePath(Point2 from, Point2 to,
                                                            GridSearchStats* stats) const {
  const double ends = std::min(field_.atWorld(from), field_.atWorld(to));
  if (segmentKeeps(from, to, shortcutClearance(ends))) return std::vector<Point2>{from, to};
  const std::vector<Entry> sources = entries(from), targets = entries(to);
  // Feasibility first: the components the two ends join.
  // (With a preference, a straight segment at the bare clearance was not taken above; it is
  // still the path when the lattice has none.)
  const bool straight = prefersClearance() && segmentClear(from, to);
  if (!shareAComponent(component_, sources, targets)) {
    if (straight) return std::vector<Point2>{from, to};
    if (stats) stats->disconnected = true;
    return std::nullopt;
  }
  const std::optional<std::vector<int>> points = search(sources, targets, to, stats);
  if (!points) return straight ? std::optional(std::vector<Point2>{from, to}) : std::nullopt;
  std::vector<Point2> path{from};
  for (int p : *points) path.push_back(position(p));
  path.push_back(to);
  return path;
}

std::vector<Point2> GridPlanner::pullTaut(const std::vector<Point2>& path) const {
  if (path.size() <= 2) return path;
  std::vector<Point2> taut{path.front()};
  std::size_t i = 0;
  while (i + 1 < path.size()) {
    std::size_t j = i + 1;
    // The least clearance of the vertices path[i .. j + 1] (only with a preference).
    double stretch =
        prefersClearance() ? std::min(field_.atWorld(path[i]), field_.atWorld(path[j])) : kInfinity;
    while (j + 1 < path.size()) {
      if (prefersClearance()) stretch = std::min(stretch, field_.atWorld(path[j + 1]));
      if (!segmentKeeps(path[i], path[j + 1], shortcutClearance(stretch))) break;
      ++j;
    }
    taut.push_back(path[j]);
    i = j;
  }
  return taut;
}

std::optional<std::vector<Point2>> GridPlanner::plan(Point2 from, Point2 to,
                                                     GridSearchStats* stats) const {
  const std::optional<std::vector<Point2>> path = latticePath(from, to, stats);
  if (!path) return std::nullopt;
  return pullTaut(*path);
}

}  // namespace marblebot::planning_detail
