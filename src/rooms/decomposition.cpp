// Trapezoidal (vertical sweep-line) decomposition on the raster, viewpoint nodes and their
// coverage. See include/marblebot/rooms/decomposition.h for the sources.
#include "marblebot/rooms/decomposition.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "marblebot/core/error.h"
#include "marblebot/map/raster.h"
#include "marblebot/rooms/visibility.h"

namespace marblebot {
namespace {

// ---------------------------------------------------------------------------------------------
// Cleaning: specks and one-cell gaps (the map is a raster, possibly scanned).

/// Free mask (255 free, 0 not) of the grid, cleaned: wall specks (8-connected, up to
/// speck_max_cells) become free, one- and two-cell cracks through walls are closed, and free
/// specks (4-connected) become walls.
cv::Mat cleanedFreeMask(const OccupancyGrid& grid, int speck_max_cells) {
  cv::Mat free(grid.rows(), grid.cols(), CV_8U);
  for (int r = 0; r < grid.rows(); ++r)
    for (int c = 0; c < grid.cols(); ++c) free.at<uchar>(r, c) = grid.isFree({c, r}) ? 255 : 0;
  if (speck_max_cells <= 0) return free;
  cv::Mat walls = 255 - free;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(walls, labels, stats, centroids, 8, CV_32S);
  for (int r = 0; r < walls.rows; ++r)
    for (int c = 0; c < walls.cols; ++c) {
      const int l = labels.at<int>(r, c);
      if (l > 0 && l < n && stats.at<int>(l, cv::CC_STAT_AREA) <= speck_max_cells)
        walls.at<uchar>(r, c) = 0;
    }
  cv::morphologyEx(walls, walls, cv::MORPH_CLOSE,
                   cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)), cv::Point(-1, -1), 1,
                   cv::BORDER_CONSTANT, cv::Scalar(255));
  free = 255 - walls;
  const int m = cv::connectedComponentsWithStats(free, labels, stats, centroids, 4, CV_32S);
  for (int r = 0; r < free.rows; ++r)
    for (int c = 0; c < free.cols; ++c) {
      const int l = labels.at<int>(r, c);
      if (l > 0 && l < m && stats.at<int>(l, cv::CC_STAT_AREA) <= speck_max_cells)
        free.at<uchar>(r, c) = 0;
    }
  return free;
}

// ---------------------------------------------------------------------------------------------
// The sweep.

struct Run {
  int top = 0;     ///< first row (inclusive)
  int bottom = 0;  ///< last row (inclusive)
};

/// A cell under construction: one run per column from first_col on.
struct SweepCell {
  int first_col = 0;
  std::vector<Run> runs;
  bool merged_away = false;
  int lastCol() const { return first_col + static_cast<int>(runs.size()) - 1; }
  int width() const { return static_cast<int>(runs.size()); }
};

bool overlaps(const Run& a, const Run& b) {
  return a.top <= b.bottom && b.top <= a.bottom;
}
int overlapLength(const Run& a, const Run& b) {
  return std::max(0, std::min(a.bottom, b.bottom) - std::max(a.top, b.top) + 1);
}

std::vector<Run> runsInColumn(const cv::Mat& region, int col) {
  std::vector<Run> runs;
  int r = 0;
  while (r < region.rows) {
    if (!region.at<uchar>(r, col)) {
      ++r;
      continue;
    }
    Run run{r, r};
    while (r + 1 < region.rows && region.at<uchar>(r + 1, col)) ++r;
    run.bottom = r;
    runs.push_back(run);
    ++r;
  }
  return runs;
}

/// Vertical sweep from left to right. A run continues the cell of the previous column's run
/// only when the two overlap one-to-one and neither boundary jumps by more than max_step.
std::vector<SweepCell> sweep(const cv::Mat& region, int max_step) {
  std::vector<SweepCell> cells;
  std::vector<Run> previous;
  std::vector<int> previous_cell;
  for (int col = 0; col < region.cols; ++col) {
    const std::vector<Run> current = runsInColumn(region, col);
    std::vector<int> current_cell(current.size(), -1);
    std::vector<int> prev_overlaps(previous.size(), 0), cur_overlaps(current.size(), 0);
    std::vector<int> only_prev(current.size(), -1);
    for (std::size_t i = 0; i < current.size(); ++i)
      for (std::size_t p = 0; p < previous.size(); ++p)
        if (overlaps(current[i], previous[p])) {
          ++cur_overlaps[i];
          ++prev_overlaps[p];
          only_prev[i] = static_cast<int>(p);
        }
    for (std::size_t i = 0; i < current.size(); ++i) {
      const int p = only_prev[i];
      const bool continues = cur_overlaps[i] == 1 && prev_overlaps[p] == 1 &&
                             std::abs(current[i].top - previous[p].top) <= max_step &&
                             std::abs(current[i].bottom - previous[p].bottom) <= max_step;
      if (continues) {
        current_cell[i] = previous_cell[p];
        cells[current_cell[i]].runs.push_back(current[i]);
      } else {
        current_cell[i] = static_cast<int>(cells.size());
        cells.push_back({col, {current[i]}, false});
      }
    }
    previous = current;
    previous_cell = current_cell;
  }
  return cells;
}

/// Overlap (rows) between the last column of `left` and the first column of `right` when they
/// are side by side; 0 otherwise.
int sideBySideOverlap(const SweepCell& left, const SweepCell& right) {
  if (left.lastCol() + 1 != right.first_col) return 0;
  return overlapLength(left.runs.back(), right.runs.front());
}

/// Merges cells narrower than min_width columns into the side neighbour they share the
/// longest boundary with; the union stays one run per column. Repeats until nothing changes.
void mergeSlivers(std::vector<SweepCell>& cells, int min_width) {
  bool changed = true;
  while (changed) {
    changed = false;
    for (std::size_t s = 0; s < cells.size(); ++s) {
      SweepCell& sliver = cells[s];
      if (sliver.merged_away || sliver.width() >= min_width) continue;
      int best = -1, best_overlap = 0;
      bool best_is_left = false;
      for (std::size_t o = 0; o < cells.size(); ++o) {
        if (o == s || cells[o].merged_away) continue;
        const int left = sideBySideOverlap(cells[o], sliver);
        const int right = sideBySideOverlap(sliver, cells[o]);
        if (left > best_overlap)
          best = static_cast<int>(o), best_overlap = left, best_is_left = true;
        if (right > best_overlap)
          best = static_cast<int>(o), best_overlap = right, best_is_left = false;
      }
      if (best < 0) continue;
      SweepCell& other = cells[best];
      if (best_is_left) {
        other.runs.insert(other.runs.end(), sliver.runs.begin(), sliver.runs.end());
      } else {
        sliver.runs.insert(sliver.runs.end(), other.runs.begin(), other.runs.end());
        other.runs = std::move(sliver.runs);
        other.first_col = sliver.first_col;
      }
      sliver.merged_away = true;
      sliver.runs.clear();
      changed = true;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Cells in world terms.

struct GridGeometry {
  const OccupancyGrid* grid;
  /// Continuous cell coordinates (col, row at the top edge) -> world metres.
  Point2 corner(double col, double row) const {
    return {grid->origin().x + col * grid->resolution(),
            grid->origin().y + (grid->rows() - row) * grid->resolution()};
  }
};

RoomCell toRoomCell(const SweepCell& s, int id, const GridGeometry& g) {
  RoomCell cell;
  cell.id = id;
  std::vector<cv::Point> outline;
  double sum_col = 0, sum_row = 0, count = 0;
  for (int i = 0; i < s.width(); ++i) {
    const int col = s.first_col + i;
    outline.emplace_back(col, s.runs[i].top);
    outline.emplace_back(col + 1, s.runs[i].top);
    const double n = s.runs[i].bottom - s.runs[i].top + 1;
    sum_col += n * (col + 0.5);
    sum_row += n * (s.runs[i].top + s.runs[i].bottom + 1) / 2.0;
    count += n;
  }
  for (int i = s.width() - 1; i >= 0; --i) {
    const int col = s.first_col + i;
    outline.emplace_back(col + 1, s.runs[i].bottom + 1);
    outline.emplace_back(col, s.runs[i].bottom + 1);
  }
  std::vector<cv::Point> simplified;
  cv::approxPolyDP(outline, simplified, 1.0, true);
  for (const cv::Point& p : simplified) cell.polygon.push_back(g.corner(p.x, p.y));
  cell.centroid = g.corner(sum_col / count, sum_row / count);
  const double res = g.grid->resolution();
  cell.area_m2 = count * res * res;
  cell.diagonal_from = g.corner(s.first_col, s.runs.front().top);
  cell.diagonal_to = g.corner(s.lastCol() + 1, s.runs.back().bottom + 1);
  return cell;
}

// ---------------------------------------------------------------------------------------------
// Nodes.

struct NodeCandidate {
  CellIndex at;
  int cell = -1;
  int weight = 0;  ///< grid cells of the part it stands for
  /// The cells it sees (VisibilityMap::visibleFrom), once it is a viewpoint: kept so that the
  /// pruning does not cast its rays again.
  std::vector<std::uint32_t> view;
};

/// Nodes of one cell: the cell's bounding box is cut into the fewest parts small enough that a
/// node at a part's centre has all of it within range (half the part's diagonal <= range);
/// each part's node is its reachable grid cell nearest to the part's centroid.
void cellNodes(const SweepCell& s, int id, const std::vector<std::uint8_t>& reachable, int cols,
               double range_cells, std::vector<NodeCandidate>& out) {
  int top = std::numeric_limits<int>::max(), bottom = -1;
  for (const Run& r : s.runs) top = std::min(top, r.top), bottom = std::max(bottom, r.bottom);
  const int width = s.width(), height = bottom - top + 1;
  // Fewest parts whose half-diagonal is within range (then the squarest split).
  int kx = 1, ky = 1;
  for (int total = 1; total < 10000; ++total) {
    bool found = false;
    for (int x = 1; x <= total && !found; ++x) {
      if (total % x) continue;
      const int y = total / x;
      if (std::hypot(static_cast<double>(width) / x, static_cast<double>(height) / y) / 2 <=
          range_cells)
        kx = x, ky = y, found = true;
    }
    if (found) break;
  }
  for (int ix = 0; ix < kx; ++ix)
    for (int iy = 0; iy < ky; ++iy) {
      const int c0 = s.first_col + ix * width / kx, c1 = s.first_col + (ix + 1) * width / kx;
      const int r0 = top + iy * height / ky, r1 = top + (iy + 1) * height / ky;
      double sum_c = 0, sum_r = 0;
      int n = 0;
      for (int c = c0; c < c1; ++c) {
        const Run& run = s.runs[c - s.first_col];
        for (int r = std::max(r0, run.top); r <= std::min(r1 - 1, run.bottom); ++r)
          sum_c += c, sum_r += r, ++n;
      }
      if (n == 0) continue;
      const double mc = sum_c / n, mr = sum_r / n;
      double best = std::numeric_limits<double>::infinity();
      CellIndex best_cell{-1, -1};
      for (int c = c0; c < c1; ++c) {
        const Run& run = s.runs[c - s.first_col];
        for (int r = std::max(r0, run.top); r <= std::min(r1 - 1, run.bottom); ++r) {
          if (!reachable[static_cast<std::size_t>(r) * cols + c]) continue;
          const double d = (c - mc) * (c - mc) + (r - mr) * (r - mr);
          if (d < best) best = d, best_cell = {c, r};
        }
      }
      if (best_cell.col >= 0) out.push_back({best_cell, id, n, {}});
    }
}

/// Keeps the heaviest nodes first; drops any node closer than merge_cells to a kept one.
std::vector<NodeCandidate> mergeNodes(std::vector<NodeCandidate> nodes, double merge_cells) {
  std::stable_sort(nodes.begin(), nodes.end(), [](const NodeCandidate& a, const NodeCandidate& b) {
    return a.weight > b.weight;
  });
  std::vector<NodeCandidate> kept;
  for (const NodeCandidate& n : nodes) {
    const bool near = std::any_of(kept.begin(), kept.end(), [&](const NodeCandidate& k) {
      return std::hypot(k.at.col - n.at.col, k.at.row - n.at.row) < merge_cells;
    });
    if (!near) kept.push_back(n);
  }
  // Reading order (top to bottom, left to right) so that ids do not depend on weights' ties.
  std::stable_sort(kept.begin(), kept.end(), [](const NodeCandidate& a, const NodeCandidate& b) {
    return a.at.row != b.at.row ? a.at.row < b.at.row : a.at.col < b.at.col;
  });
  return kept;
}

/// Adds viewpoints for uncovered target cells: for each 8-connected cluster of uncovered cells
/// (largest first), the reachable cell nearest to the cluster's most central cell that sees it.
/// Clusters no reachable place within range sees are counted as unobservable.
void addViewpoints(const OccupancyGrid& grid, const std::vector<std::uint8_t>& reachable,
                   const std::vector<std::uint8_t>& target, VisibilityMap& seen, double range_m,
                   int label_of_cell(const std::vector<int>&, int, CellIndex),
                   const std::vector<int>& labels, std::vector<NodeCandidate>& nodes,
                   int& unobservable) {
  const int cols = grid.cols(), rows = grid.rows();
  const double res = grid.resolution();
  const int range_cells = static_cast<int>(range_m / res);
  std::vector<std::uint8_t> unobservable_mask(target.size(), 0);
  for (int pass = 0; pass < 4; ++pass) {
    cv::Mat uncovered(rows, cols, CV_8U, cv::Scalar(0));
    int count = 0;
    for (std::size_t i = 0; i < target.size(); ++i)
      if (target[i] && !seen.seen(i) && !unobservable_mask[i]) uncovered.data[i] = 255, ++count;
    if (count == 0) break;
    cv::Mat labels_cc, stats, centroids;
    const int n =
        cv::connectedComponentsWithStats(uncovered, labels_cc, stats, centroids, 8, CV_32S);
    std::vector<int> order(n - 1);
    std::iota(order.begin(), order.end(), 1);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return stats.at<int>(a, cv::CC_STAT_AREA) > stats.at<int>(b, cv::CC_STAT_AREA);
    });
    for (int l : order) {
      // The component's cell nearest its centroid, still uncovered.
      const double cx = centroids.at<double>(l, 0), cy = centroids.at<double>(l, 1);
      const int x0 = stats.at<int>(l, cv::CC_STAT_LEFT), y0 = stats.at<int>(l, cv::CC_STAT_TOP);
      const int w = stats.at<int>(l, cv::CC_STAT_WIDTH), h = stats.at<int>(l, cv::CC_STAT_HEIGHT);
      CellIndex aim{-1, -1};
      double best = std::numeric_limits<double>::infinity();
      int still_uncovered = 0;
      for (int r = y0; r < y0 + h; ++r)
        for (int c = x0; c < x0 + w; ++c) {
          const std::size_t i = static_cast<std::size_t>(r) * cols + c;
          if (labels_cc.at<int>(r, c) != l || seen.seen(i)) continue;
          ++still_uncovered;
          const double d = (c - cx) * (c - cx) + (r - cy) * (r - cy);
          if (d < best) best = d, aim = {c, r};
        }
      if (still_uncovered == 0) continue;
      // Reachable candidates around the aim, nearest first, every other cell.
      std::vector<std::pair<int, CellIndex>> candidates;
      for (int r = std::max(0, aim.row - range_cells);
           r <= std::min(rows - 1, aim.row + range_cells); r += 2)
        for (int c = std::max(0, aim.col - range_cells);
             c <= std::min(cols - 1, aim.col + range_cells); c += 2) {
          if (!reachable[static_cast<std::size_t>(r) * cols + c]) continue;
          const int d2 = (c - aim.col) * (c - aim.col) + (r - aim.row) * (r - aim.row);
          if (d2 <= range_cells * range_cells) candidates.push_back({d2, {c, r}});
        }
      std::stable_sort(candidates.begin(), candidates.end(),
                       [](const auto& a, const auto& b) { return a.first < b.first; });
      const Point2 aim_world = grid.cellCentre(aim);
      bool placed = false;
      for (const auto& [d2, cell] : candidates) {
        const Point2 p = grid.cellCentre(cell);
        const double dist = std::hypot(aim_world.x - p.x, aim_world.y - p.y);
        const auto hit =
            castRayOnGrid(grid, p, std::atan2(aim_world.y - p.y, aim_world.x - p.x), dist);
        if (hit && *hit < dist) continue;
        NodeCandidate viewpoint{cell, label_of_cell(labels, cols, cell), 0, seen.visibleFrom(p)};
        seen.add(viewpoint.view);
        nodes.push_back(std::move(viewpoint));
        placed = true;
        break;
      }
      if (!placed) {
        for (int r = y0; r < y0 + h; ++r)
          for (int c = x0; c < x0 + w; ++c)
            if (labels_cc.at<int>(r, c) == l)
              unobservable_mask[static_cast<std::size_t>(r) * cols + c] = 1;
      }
    }
  }
  unobservable = 0;
  for (std::size_t i = 0; i < target.size(); ++i)
    if (target[i] && !seen.seen(i) && unobservable_mask[i]) ++unobservable;
}

/// Drops nodes that see nothing of the target another node does not also see, lightest first
/// (a greedy set-cover clean-up: thin cells in door columns are usually seen from the rooms).
void pruneRedundant(const std::vector<std::uint8_t>& target,
                    const std::vector<NodeCandidate>& nodes, VisibilityMap& seen,
                    std::vector<std::uint8_t>& keep) {
  std::vector<std::size_t> order(nodes.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return nodes[a].weight < nodes[b].weight; });
  for (std::size_t i : order) {
    if (std::count(keep.begin(), keep.end(), 1) <= 1) return;
    const std::vector<std::uint32_t>& cells = nodes[i].view;
    const bool redundant = std::all_of(cells.begin(), cells.end(), [&](std::uint32_t c) {
      return !target[c] || seen.viewers(c) >= 2;
    });
    if (redundant) {
      seen.remove(cells);
      keep[i] = 0;
    }
  }
}

int labelAt(const std::vector<int>& labels, int cols, CellIndex c) {
  return labels[static_cast<std::size_t>(c.row) * cols + c.col];
}

// ---------------------------------------------------------------------------------------------
// The room graph.

void buildEdges(const std::vector<SweepCell>& cells, const std::vector<int>& cell_index,
                const std::vector<RoomNode>& nodes, const DistanceField& field, double clearance,
                double step_m, std::vector<RoomEdge>& edges) {
  const std::size_t n = nodes.size();
  std::vector<std::vector<std::uint8_t>> linked(n, std::vector<std::uint8_t>(n, 0));
  auto add = [&](int a, int b, EdgeKind kind) {
    if (a == b || linked[a][b]) return;
    linked[a][b] = linked[b][a] = 1;
    const Point2 pa = nodes[a].position, pb = nodes[b].position;
    RoomEdge e{std::min(a, b), std::max(a, b), kind, std::hypot(pa.x - pb.x, pa.y - pb.y), false};
    e.straight_clear = segmentKeepsClearance(field, pa, pb, step_m, clearance);
    edges.push_back(e);
  };
  // Touching cells: the closest pair of their nodes; nodes of one cell: all pairs.
  std::vector<std::vector<int>> nodes_of(cells.size());
  for (const RoomNode& node : nodes)
    if (node.cell >= 0) nodes_of[node.cell].push_back(node.id);
  for (std::size_t a = 0; a < cells.size(); ++a) {
    if (cells[a].merged_away) continue;
    const std::vector<int>& na = nodes_of[cell_index[a]];
    for (std::size_t i = 0; i < na.size(); ++i)
      for (std::size_t j = i + 1; j < na.size(); ++j) add(na[i], na[j], EdgeKind::kAdjacentCells);
    for (std::size_t b = 0; b < cells.size(); ++b) {
      if (b == a || cells[b].merged_away || sideBySideOverlap(cells[a], cells[b]) == 0) continue;
      const std::vector<int>& nb = nodes_of[cell_index[b]];
      int best_a = -1, best_b = -1;
      double best = std::numeric_limits<double>::infinity();
      for (int x : na)
        for (int y : nb) {
          const double d = std::hypot(nodes[x].position.x - nodes[y].position.x,
                                      nodes[x].position.y - nodes[y].position.y);
          if (d < best) best = d, best_a = x, best_b = y;
        }
      if (best_a >= 0) add(best_a, best_b, EdgeKind::kAdjacentCells);
    }
  }
  // Mutual line of sight with clearance, up to 20 m apart (longer hops are never needed).
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) {
      if (linked[a][b]) continue;
      const Point2 pa = nodes[a].position, pb = nodes[b].position;
      if (std::hypot(pa.x - pb.x, pa.y - pb.y) > 20.0) continue;
      if (!segmentKeepsClearance(field, pa, pb, step_m, clearance)) continue;
      add(static_cast<int>(a), static_cast<int>(b), EdgeKind::kLineOfSight);
    }
  std::sort(edges.begin(), edges.end(), [](const RoomEdge& x, const RoomEdge& y) {
    return x.a != y.a ? x.a < y.a : x.b < y.b;
  });
}

std::string describe(double x, double y) {
  std::ostringstream s;
  s << "(" << x << ", " << y << ")";
  return s.str();
}

}  // namespace

void RoomsOptions::validate() const {
  auto fail = [](const std::string& key, double value, const std::string& expected) {
    std::ostringstream s;
    s << "rooms." << key << " = " << value << ": expected " << expected;
    throw InputError(s.str());
  };
  if (!(robot_radius_m > 0 && robot_radius_m <= 5))
    fail("robot_radius_m", robot_radius_m, "(0, 5]");
  if (!(clearance_margin_m >= 0 && clearance_margin_m <= 5))
    fail("clearance_margin_m", clearance_margin_m, "[0, 5]");
  if (!(node_merge_distance_m >= 0 && node_merge_distance_m <= 100))
    fail("node_merge_distance_m", node_merge_distance_m, "[0, 100]");
  if (!(coverage_range_m > 0 && coverage_range_m <= 100))
    fail("coverage_range_m", coverage_range_m, "(0, 100]");
  if (!(sliver_width_m >= 0 && sliver_width_m <= 10))
    fail("sliver_width_m", sliver_width_m, "[0, 10]");
  if (speck_max_cells < 0 || speck_max_cells > 10000)
    fail("speck_max_cells", speck_max_cells, "[0, 10000]");
  if (max_boundary_step_cells < 0 || max_boundary_step_cells > 1000)
    fail("max_boundary_step_cells", max_boundary_step_cells, "[0, 1000]");
}

RoomsOptions roomsOptionsFromConfig(const RobotConfig& robot, const RoomsConfig& rooms) {
  RoomsOptions o;
  o.robot_radius_m = robot.radius_m;
  o.clearance_margin_m = rooms.clearance_margin_m;
  o.node_merge_distance_m = rooms.node_merge_distance_m;
  o.coverage_range_m = rooms.coverage_range_m;
  o.sliver_width_m = rooms.sliver_width_m;
  o.speck_max_cells = rooms.speck_max_cells;
  o.prune_redundant_nodes = rooms.prune_redundant_nodes;
  return o;
}

RoomsOptions roomsOptionsFromConfig(const Config& config) {
  return roomsOptionsFromConfig(config.robot, config.rooms);
}

double segmentClearance(const DistanceField& field, Point2 a, Point2 b, double step_m) {
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  const int steps = std::max(1, static_cast<int>(std::ceil(length / step_m)));
  double minimum = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    minimum = std::min(minimum, field.atWorld({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)}));
    if (minimum <= 0) return 0.0;
  }
  return minimum;
}

bool segmentKeepsClearance(const DistanceField& field, Point2 a, Point2 b, double step_m,
                           double clearance_m) {
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  const int steps = std::max(1, static_cast<int>(std::ceil(length / step_m)));
  auto fails = [&](int i) {
    const double t = static_cast<double>(i) / steps;
    return field.atWorld({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)}) < clearance_m;
  };
  // The same samples in two passes: every kCoarseStride-th first, then the others. A segment
  // through a wall fails on the first pass after a few samples instead of after every sample up
  // to the wall (most of the route's all-pairs checks fail); the answer is the same.
  constexpr int kCoarseStride = 16;
  for (int i = 0; i <= steps; i += kCoarseStride)
    if (fails(i)) return false;
  for (int i = 0; i <= steps; ++i)
    if (i % kCoarseStride != 0 && fails(i)) return false;
  return true;
}

namespace {

// Throws InputError when the map has no place where the robot fits.
void requireRoomForTheRobot(const OccupancyGrid& grid, const DistanceField& field,
                            double clearance) {
  if (grid.freeCellCount() == 0)
    throw InputError("rooms: the map has no free space (every cell is a wall or unknown)");
  if (field.maxDistance() < clearance) {
    std::ostringstream s;
    s << "rooms: no free place where the robot fits (largest clearance " << field.maxDistance()
      << " m; robot radius + margin is " << clearance << " m)";
    throw InputError(s.str());
  }
}

// The robot's reachable region: where its centre may be, connected to the start (or the
// largest such region); sets result.region_seed.
std::vector<std::uint8_t> reachableRegion(const OccupancyGrid& grid, const DistanceField& field,
                                          double clearance, std::optional<Point2> start,
                                          RoomDecomposition& result) {
  const int cols = grid.cols();
  const std::size_t size = static_cast<std::size_t>(cols) * grid.rows();
  const FreeRegions regions = findFreeRegions(grid, field, clearance);
  int region = regions.largest;
  if (start) {
    const CellIndex c = grid.worldToCell(*start);
    if (!grid.contains(c))
      throw InputError("rooms: start " + describe(start->x, start->y) + " is outside the map");
    region = regions.label[static_cast<std::size_t>(c.row) * cols + c.col];
    if (region < 0) {
      std::ostringstream s;
      s << "rooms: start " << describe(start->x, start->y)
        << " is not a place the robot fits (clearance " << field.atWorld(*start)
        << " m; expected >= " << clearance << " m)";
      throw InputError(s.str());
    }
    result.region_seed = *start;
  }
  std::vector<std::uint8_t> reachable(size, 0);
  for (std::size_t i = 0; i < size; ++i) reachable[i] = regions.label[i] == region;
  if (!start)
    for (std::size_t i = 0; i < size; ++i)
      if (reachable[i]) {
        result.region_seed =
            grid.cellCentre({static_cast<int>(i % cols), static_cast<int>(i / cols)});
        break;
      }
  return reachable;
}

// The cleaned free components the reachable region lies in (255 inside): what is swept.
cv::Mat sweptRegion(const OccupancyGrid& grid, const std::vector<std::uint8_t>& reachable,
                    int speck_max_cells) {
  const std::size_t size = reachable.size();
  const cv::Mat clean = cleanedFreeMask(grid, speck_max_cells);
  cv::Mat components;
  const int component_count = cv::connectedComponents(clean, components, 4, CV_32S);
  std::vector<std::uint8_t> component_used(component_count, 0);
  for (std::size_t i = 0; i < size; ++i)
    if (reachable[i]) component_used[reinterpret_cast<const int*>(components.data)[i]] = 1;
  component_used[0] = 0;
  cv::Mat region_mask(grid.rows(), grid.cols(), CV_8U, cv::Scalar(0));
  for (std::size_t i = 0; i < size; ++i)
    if (component_used[reinterpret_cast<const int*>(components.data)[i]]) region_mask.data[i] = 255;
  return region_mask;
}

// Raw free cells to cover: those in (or touching) the used components; the rest are islands
// the robot cannot reach (counted in result.coverage).
std::vector<std::uint8_t> targetCells(const OccupancyGrid& grid,
                                      const std::vector<std::uint8_t>& reachable,
                                      const cv::Mat& region_mask, RoomDecomposition& result) {
  const std::size_t size = reachable.size();
  cv::Mat raw_free(grid.rows(), grid.cols(), CV_8U);
  for (std::size_t i = 0; i < size; ++i)
    raw_free.data[i] = grid.cells()[i] == CellState::kFree ? 255 : 0;
  cv::Mat raw_components;
  const int raw_count = cv::connectedComponents(raw_free, raw_components, 4, CV_32S);
  std::vector<std::uint8_t> raw_used(raw_count, 0);
  for (std::size_t i = 0; i < size; ++i)
    if (reachable[i] || region_mask.data[i])
      raw_used[reinterpret_cast<const int*>(raw_components.data)[i]] = 1;
  raw_used[0] = 0;
  std::vector<std::uint8_t> target(size, 0);
  std::vector<std::uint8_t> island_seen(raw_count, 0);
  for (std::size_t i = 0; i < size; ++i) {
    const int l = reinterpret_cast<const int*>(raw_components.data)[i];
    if (l == 0) continue;
    if (raw_used[l]) {
      target[i] = 1;
    } else {
      ++result.coverage.unreachable_free_cells;
      if (!island_seen[l]) island_seen[l] = 1, ++result.coverage.islands;
    }
  }
  return target;
}

// The sweep's cells that were not merged away become the room cells (result.cells,
// result.cell_label); returns each sweep cell's room index (-1 when merged away).
std::vector<int> roomCells(const OccupancyGrid& grid, const std::vector<SweepCell>& sweep_cells,
                           RoomDecomposition& result) {
  const int cols = grid.cols();
  std::vector<int> cell_index(sweep_cells.size(), -1);
  const GridGeometry geometry{&grid};
  result.cell_label.assign(static_cast<std::size_t>(cols) * grid.rows(), -1);
  for (std::size_t s = 0; s < sweep_cells.size(); ++s) {
    if (sweep_cells[s].merged_away) continue;
    cell_index[s] = static_cast<int>(result.cells.size());
    result.cells.push_back(toRoomCell(sweep_cells[s], cell_index[s], geometry));
    const SweepCell& sc = sweep_cells[s];
    for (int i = 0; i < sc.width(); ++i)
      for (int r = sc.runs[i].top; r <= sc.runs[i].bottom; ++r)
        result.cell_label[static_cast<std::size_t>(r) * cols + sc.first_col + i] = cell_index[s];
  }
  return cell_index;
}

// Nodes: parts of cells, merged, then viewpoints until everything visible is covered, then
// (optionally) the redundant ones pruned. Fills result.nodes; `seen` gets every view.
void placeNodes(const OccupancyGrid& grid, const RoomsOptions& options,
                const std::vector<SweepCell>& sweep_cells, const std::vector<int>& cell_index,
                const std::vector<std::uint8_t>& reachable, const std::vector<std::uint8_t>& target,
                VisibilityMap& seen, RoomDecomposition& result) {
  const int cols = grid.cols();
  const double range_cells = options.coverage_range_m / grid.resolution() - 1.0;
  std::vector<NodeCandidate> candidates;
  for (std::size_t s = 0; s < sweep_cells.size(); ++s)
    if (!sweep_cells[s].merged_away)
      cellNodes(sweep_cells[s], cell_index[s], reachable, cols, range_cells, candidates);
  std::vector<NodeCandidate> nodes =
      mergeNodes(candidates, options.node_merge_distance_m / grid.resolution());
  if (nodes.empty()) {
    // Every cell's reachable part was empty (e.g. a region thinner than any cell): one node.
    for (std::size_t i = 0; i < reachable.size(); ++i)
      if (reachable[i]) {
        const CellIndex c{static_cast<int>(i % cols), static_cast<int>(i / cols)};
        nodes.push_back({c, labelAt(result.cell_label, cols, c), 1, {}});
        break;
      }
  }
  for (NodeCandidate& n : nodes) {
    n.view = seen.visibleFrom(grid.cellCentre(n.at));
    seen.add(n.view);
  }
  const std::size_t centre_nodes = nodes.size();
  addViewpoints(grid, reachable, target, seen, options.coverage_range_m, labelAt, result.cell_label,
                nodes, result.coverage.unobservable_cells);
  std::vector<std::uint8_t> keep(nodes.size(), 1);
  if (options.prune_redundant_nodes) pruneRedundant(target, nodes, seen, keep);
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (keep[i])
      result.nodes.push_back({static_cast<int>(result.nodes.size()), grid.cellCentre(nodes[i].at),
                              nodes[i].cell,
                              i < centre_nodes ? NodeKind::kCellCentre : NodeKind::kViewpoint});
}

// Coverage report: target cells seen by some node (mask 1) or not (2).
void reportCoverage(const std::vector<std::uint8_t>& target, const VisibilityMap& seen,
                    double range_m, RoomDecomposition& result) {
  result.coverage.range_m = range_m;
  result.coverage_mask.assign(target.size(), 0);
  for (std::size_t i = 0; i < target.size(); ++i) {
    if (!target[i]) continue;
    ++result.coverage.target_cells;
    if (seen.seen(i)) {
      ++result.coverage.covered_cells;
      result.coverage_mask[i] = 1;
    } else {
      result.coverage_mask[i] = 2;
    }
  }
  result.coverage.uncovered_cells = result.coverage.target_cells - result.coverage.covered_cells;
}

// What the decomposition could not cover, as one line (status kPartial when anything).
void describeGaps(RoomDecomposition& result) {
  std::ostringstream why;
  if (result.coverage.islands > 0)
    why << result.coverage.islands << " free island(s) (" << result.coverage.unreachable_free_cells
        << " cells) the robot cannot reach; ";
  if (result.coverage.unobservable_cells > 0)
    why << result.coverage.unobservable_cells
        << " free cells no reachable place sees within range; ";
  result.message = why.str();
  if (!result.message.empty()) {
    result.message.resize(result.message.size() - 2);
    result.status = RoomsStatus::kPartial;
  }
}

}  // namespace

RoomDecomposition decomposeRooms(const OccupancyGrid& grid, const DistanceField& field,
                                 const RoomsOptions& options, std::optional<Point2> start) {
  options.validate();
  const double clearance = options.clearance();
  requireRoomForTheRobot(grid, field, clearance);
  RoomDecomposition result;
  const std::vector<std::uint8_t> reachable =
      reachableRegion(grid, field, clearance, start, result);
  const cv::Mat region_mask = sweptRegion(grid, reachable, options.speck_max_cells);
  const std::vector<std::uint8_t> target = targetCells(grid, reachable, region_mask, result);
  // Sweep, slivers, cells.
  std::vector<SweepCell> sweep_cells = sweep(region_mask, options.max_boundary_step_cells);
  mergeSlivers(
      sweep_cells,
      std::max(1, static_cast<int>(std::lround(options.sliver_width_m / grid.resolution()))));
  const std::vector<int> cell_index = roomCells(grid, sweep_cells, result);
  VisibilityMap seen(grid, options.coverage_range_m);
  placeNodes(grid, options, sweep_cells, cell_index, reachable, target, seen, result);
  reportCoverage(target, seen, options.coverage_range_m, result);
  buildEdges(sweep_cells, cell_index, result.nodes, field, clearance, grid.resolution() / 4,
             result.edges);
  describeGaps(result);
  return result;
}

}  // namespace marblebot
