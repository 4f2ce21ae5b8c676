// Passages closed in the world though open in the map. See blocked_passages.h.
#include "blocked_passages.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace marblebot::mission_detail {

namespace {

// A blockage whose corridor returns lie on a straight line (within kLineRmsM, root mean square)
// is marked along that line, over the returns within kOnLineM of it and up to kLineBeyondM past
// the corridor's part: the rest of a closed door's leaf or of a box's face (m).
constexpr double kLineRmsM = 0.03;
constexpr double kOnLineM = 0.06;
constexpr double kLineBeyondM = 1.0;
// Neighbouring marked returns (in beam order) closer than this are joined by a marked line (m):
// narrower than the robot, so the planner could not use the gap, but the beams spread apart
// with range.
constexpr double kJoinGapM = 0.3;
// A blockage whose returns' centre moved more than this since the last scan is another (m).
constexpr double kSameBlockageM = 1.0;
// A blockage whose returns' centre drifted more than this over the persistence is moving (a
// person walking across: its trail would close the way): it starts over from where it is (m).
constexpr double kMaxDriftM = 0.3;
// A beam that ends this far beyond a marked cell saw through it (m): more than the lidar's noise
// and a cell's depth at a slant.
constexpr double kSeenBeyondM = 0.3;
// Beams passing this close to a blockage's centre judge whether it is still there (m).
constexpr double kBeamNearCentreM = 0.05;
// Beams more nearly along a blockage's line than this say nothing of it (rad).
constexpr double kMinCrossingAngleRad = 0.5;
// Beams that must judge a blockage before a scan may take it back.
constexpr int kMinBeamsJudged = 2;
// A cell is marked when unexplained returns hit it on at least this share of the candidate's
// scans (and on 2 at least).
constexpr double kMinHitShare = 0.3;

double distanceToNearest(Point2 p, const std::vector<Point2>& points) {
  double best = std::numeric_limits<double>::infinity();
  for (const Point2& q : points) best = std::min(best, distance(p, q));
  return best;
}

Point2 centroid(const std::vector<Point2>& points) {
  Point2 c{0.0, 0.0};
  for (const Point2& p : points) c.x += p.x, c.y += p.y;
  return {c.x / points.size(), c.y / points.size()};
}

double determinant3(const std::array<std::array<double, 3>, 3>& m) {
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
         m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

}  // namespace

std::vector<Point2> pathSamplesAhead(const std::vector<Point2>& path, double from_m,
                                     double length_m, double step_m) {
  std::vector<Point2> samples;
  double arc = 0.0;  // at path[i]
  double next = from_m;
  const double end = from_m + length_m;
  for (std::size_t i = 0; i + 1 < path.size() && next <= end; ++i) {
    const double segment = distance(path[i], path[i + 1]);
    while (next <= arc + segment && next <= end) {
      const double u = segment > 0.0 ? (next - arc) / segment : 0.0;
      samples.push_back({path[i].x + u * (path[i + 1].x - path[i].x),
                         path[i].y + u * (path[i + 1].y - path[i].y)});
      next += step_m;
    }
    arc += segment;
  }
  if (!path.empty() && arc <= end && arc >= from_m) samples.push_back(path.back());
  return samples;
}

std::optional<CircleFit> fitCircle(const std::vector<Point2>& points) {
  if (points.size() < 3) return std::nullopt;
  const Point2 c = centroid(points);  // fitted about the centroid: well conditioned
  // Normal equations of min sum (u^2 + v^2 + D u + E v + F)^2 over (D, E, F).
  std::array<std::array<double, 3>, 3> m{};
  std::array<double, 3> rhs{};
  for (const Point2& p : points) {
    const double u = p.x - c.x, v = p.y - c.y, w = u * u + v * v;
    const std::array<double, 3> row{u, v, 1.0};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) m[i][j] += row[i] * row[j];
      rhs[i] -= row[i] * w;
    }
  }
  const double det = determinant3(m);
  // Points on a line leave the system singular (relative to its scale).
  const double scale = m[0][0] + m[1][1];
  if (!(std::abs(det) > 1e-12 * scale * scale * m[2][2])) return std::nullopt;
  std::array<double, 3> solution{};
  for (int k = 0; k < 3; ++k) {  // Cramer's rule
    std::array<std::array<double, 3>, 3> mk = m;
    for (int i = 0; i < 3; ++i) mk[i][k] = rhs[i];
    solution[k] = determinant3(mk) / det;
  }
  const double d = solution[0], e = solution[1], f = solution[2];
  const double radius_sq = 0.25 * (d * d + e * e) - f;
  if (!(radius_sq > 0.0)) return std::nullopt;
  CircleFit fit;
  fit.centre = {c.x - 0.5 * d, c.y - 0.5 * e};
  fit.radius_m = std::sqrt(radius_sq);
  double sum_sq = 0.0;
  for (const Point2& p : points) {
    const double r = distance(p, fit.centre) - fit.radius_m;
    sum_sq += r * r;
  }
  fit.rms_m = std::sqrt(sum_sq / points.size());
  return fit;
}

std::pair<Point2, Point2> farthestPair(const std::vector<Point2>& points) {
  std::pair<Point2, Point2> best{points.front(), points.front()};
  double best_d = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t j = i + 1; j < points.size(); ++j)
      if (const double d = distance(points[i], points[j]); d > best_d)
        best_d = d, best = {points[i], points[j]};
  return best;
}

BlockedPassages::BlockedPassages(const OccupancyGrid& map, const DistanceField& map_field,
                                 const BlockedPassageOptions& options)
    : grid_(map), field_(map_field), options_(options) {}

std::vector<BlockedPassages::Return> BlockedPassages::unexplainedReturns(
    const LaserScan& scan, const Pose2& robot, const std::vector<Point2>& path_ahead,
    const std::vector<Point2>& pending) const {
  std::vector<Return> returns;
  const Pose2 scanner = robot.compose(scan.mount);
  // Nothing farther than this from the scanner is in the corridor ahead or marked with it.
  const double reach = options_.look_ahead_m + options_.corridor_half_width_m + kLineBeyondM;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!std::isfinite(r) || r >= scan.range_max_m || r > reach) continue;
    const double angle = scanner.theta + scan.beamAngle(i);
    const Point2 hit{scanner.x + r * std::cos(angle), scanner.y + r * std::sin(angle)};
    if (field_.atWorld(hit) < options_.min_map_distance_m) continue;  // a wall the map has
    if (distanceToNearest(hit, pending) < options_.mask_radius_m) continue;
    returns.push_back({hit, distanceToNearest(hit, path_ahead) < options_.corridor_half_width_m});
  }
  return returns;
}

bool BlockedPassages::blocksTheWay(const std::vector<Point2>& ahead) const {
  if (static_cast<int>(ahead.size()) < options_.min_returns) return false;
  const auto [a, b] = farthestPair(ahead);
  if (distance(a, b) < options_.min_width_m) return false;
  // Near something the mission found is not a marble, a marble-sized round shape is that thing.
  if (distanceToNearest(centroid(ahead), not_marbles_) <= options_.marble_radius_m + kSameBlockageM)
    return true;
  const std::optional<CircleFit> circle = fitCircle(ahead);
  const bool marble =
      circle &&
      std::abs(circle->radius_m - options_.marble_radius_m) <= options_.marble_radius_tolerance_m &&
      circle->rms_m <= options_.marble_rms_m;
  return !marble;
}

std::optional<BlockedPassage> BlockedPassages::observe(double t_s, const LaserScan& scan,
                                                       const Pose2& robot,
                                                       const std::vector<Point2>& path_ahead,
                                                       const std::vector<Point2>& pending) {
  if (path_ahead.empty()) {
    candidate_.reset();
    return std::nullopt;
  }
  const std::vector<Return> returns = unexplainedReturns(scan, robot, path_ahead, pending);
  std::vector<Point2> ahead;
  for (const Return& r : returns)
    if (r.ahead) ahead.push_back(r.at);
  if (!blocksTheWay(ahead)) {
    candidate_.reset();
    return std::nullopt;
  }
  const Point2 centre = centroid(ahead);
  if (distanceToNearest(centre, rejected_) <= kSameBlockageM) return std::nullopt;
  if (!candidate_ || distance(candidate_->centre, centre) > kSameBlockageM)
    candidate_ = Candidate{t_s, centre, centre, 0, {}};
  candidate_->centre = centre;
  countHits(returns);
  if (t_s - candidate_->since_s < options_.persist_s) return std::nullopt;
  if (distance(centre, candidate_->first_centre) > kMaxDriftM) {
    candidate_ = Candidate{t_s, centre, centre, 0, {}};
    countHits(returns);
    return std::nullopt;
  }
  BlockedPassage passage;
  passage.t_s = t_s;
  std::tie(passage.a, passage.b) = farthestPair(ahead);
  passage.returns = static_cast<int>(ahead.size());
  passage.cells_marked = markAround(returns, ahead);
  candidate_.reset();
  if (passage.cells_marked == 0) {  // all of it marked already: nothing new
    marked_.pop_back();
    return std::nullopt;
  }
  return recordMarked(passage);
}

std::optional<BlockedPassage> BlockedPassages::markCells(double t_s,
                                                         const std::vector<CellIndex>& cells,
                                                         Point2 a, Point2 b) {
  BlockedPassage passage{t_s, a, b, 0, 0};
  if (distanceToNearest(passage.middle(), rejected_) <= kSameBlockageM) return std::nullopt;
  std::vector<CellIndex> marked;
  for (const CellIndex& c : cells) {
    if (!grid_.isFree(c)) continue;
    grid_.set(c, CellState::kOccupied);
    marked.push_back(c);
  }
  if (marked.empty()) return std::nullopt;
  passage.cells_marked = static_cast<int>(marked.size());
  marked_.push_back(std::move(marked));
  return recordMarked(passage);
}

BlockedPassage BlockedPassages::recordMarked(const BlockedPassage& passage) {
  field_ = DistanceField(grid_);
  passages_.push_back(passage);
  history_.push_back(passage);
  return passage;
}

// Whether the scan sees through the blockage: the beams passing within kBeamNearCentreM of the
// centroid of its marked cells (at least kMinBeamsJudged of them, none grazing its line, none
// blocked before it) all end more than kSeenBeyondM beyond it. The centroid of a surface's cells
// lies on or inside a solid thing seen from outside (a door's line, a box's or a bin's inside),
// so a beam through it meets the thing while it is there, from wherever it is seen; beams
// through the marked cells themselves would pass them at a slant. Beams without a return say
// nothing.
bool BlockedPassages::seenThrough(std::size_t passage, const LaserScan& scan,
                                  const Pose2& scanner) const {
  const std::vector<CellIndex>& cells = marked_[passage];
  if (cells.empty() || scan.ranges.empty() || !(scan.angle_increment_rad > 0.0)) return false;
  std::vector<Point2> centres;
  for (const CellIndex& c : cells) centres.push_back(grid_.cellCentre(c));
  const Point2 centre = centroid(centres);
  const BlockedPassage& blockage = passages_[passage];
  const bool has_line = blockage.width() > kBeamNearCentreM;
  const double line_angle = std::atan2(blockage.b.y - blockage.a.y, blockage.b.x - blockage.a.x);
  const double d = distance(centre, Point2{scanner.x, scanner.y});
  if (d < kBeamNearCentreM || d >= scan.range_max_m) return false;
  const double bearing = std::atan2(centre.y - scanner.y, centre.x - scanner.x);
  if (has_line && std::abs(std::sin(bearing - line_angle)) < std::sin(kMinCrossingAngleRad))
    return false;
  const double middle_beam =
      (normalizeAngle(bearing - scanner.theta) - scan.angle_min_rad) / scan.angle_increment_rad;
  const int spread = static_cast<int>(std::ceil(kBeamNearCentreM / (d * scan.angle_increment_rad)));
  int judged = 0;
  for (int k = static_cast<int>(std::round(middle_beam)) - spread;
       k <= static_cast<int>(std::round(middle_beam)) + spread; ++k) {
    if (k < 0 || k >= static_cast<int>(scan.ranges.size())) continue;
    const double offset_rad = std::abs(angleDifference(bearing, scanner.theta + scan.beamAngle(k)));
    if (d * std::sin(offset_rad) > kBeamNearCentreM) continue;
    const double r = scan.ranges[static_cast<std::size_t>(k)];
    if (!std::isfinite(r) || r >= scan.range_max_m) continue;
    if (r <= d + kSeenBeyondM) return false;  // met there (or before it): not seen through
    ++judged;
  }
  return judged >= kMinBeamsJudged;
}

std::vector<BlockedPassage> BlockedPassages::clearSeenThrough(const LaserScan& scan,
                                                              const Pose2& robot) {
  std::vector<BlockedPassage> cleared;
  const Pose2 scanner = robot.compose(scan.mount);
  for (std::size_t i = passages_.size(); i-- > 0;)
    if (seenThrough(i, scan, scanner)) {
      cleared.push_back(passages_[i]);
      unmark(i);
    }
  if (!cleared.empty()) field_ = DistanceField(grid_);
  return cleared;
}

void BlockedPassages::unmark(std::size_t passage) {
  for (const CellIndex& c : marked_[passage]) grid_.set(c, CellState::kFree);
  marked_.erase(marked_.begin() + static_cast<std::ptrdiff_t>(passage));
  passages_.erase(passages_.begin() + static_cast<std::ptrdiff_t>(passage));
}

void BlockedPassages::countHits(const std::vector<Return>& returns) {
  ++candidate_->scans;
  std::vector<std::size_t> cells;
  for (const Return& r : returns)
    if (const CellIndex c = grid_.worldToCell(r.at); grid_.contains(c))
      cells.push_back(cellIndex(c));
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  auto& hits = candidate_->hits;  // sorted by cell
  std::vector<std::pair<std::size_t, int>> merged;
  std::size_t k = 0;
  for (const std::size_t cell : cells) {
    while (k < hits.size() && hits[k].first < cell) merged.push_back(hits[k++]);
    const bool known = k < hits.size() && hits[k].first == cell;
    merged.push_back({cell, known ? hits[k++].second + 1 : 1});
  }
  while (k < hits.size()) merged.push_back(hits[k++]);
  hits = std::move(merged);
}

bool BlockedPassages::hitOften(Point2 p) const {
  const CellIndex c = grid_.worldToCell(p);
  if (!grid_.contains(c)) return false;
  const auto& hits = candidate_->hits;
  const auto it = std::lower_bound(hits.begin(), hits.end(), std::make_pair(cellIndex(c), 0));
  if (it == hits.end() || it->first != cellIndex(c)) return false;
  return it->second >= std::max(2.0, kMinHitShare * candidate_->scans);
}

void BlockedPassages::forgetAll() {
  if (passages_.empty()) return;
  while (!passages_.empty()) unmark(passages_.size() - 1);
  field_ = DistanceField(grid_);
}

int BlockedPassages::forgetAllButLast() {
  const int forgotten = static_cast<int>(passages_.size()) - 1;
  if (forgotten <= 0) return 0;
  while (passages_.size() > 1) unmark(0);
  field_ = DistanceField(grid_);
  return forgotten;
}

void BlockedPassages::undoLast() {
  if (passages_.empty()) return;
  rejected_.push_back(passages_.back().middle());
  unmark(passages_.size() - 1);
  history_.pop_back();
  field_ = DistanceField(grid_);
}

namespace {

// The principal axis of `points` (their mean, its unit direction) and the root mean square of
// their distances to it.
struct Axis {
  Point2 mean;
  Point2 direction;
  double rms_m = 0.0;
};
Axis principalAxis(const std::vector<Point2>& points) {
  Axis axis;
  axis.mean = centroid(points);
  double sxx = 0.0, syy = 0.0, sxy = 0.0;
  for (const Point2& p : points) {
    const double dx = p.x - axis.mean.x, dy = p.y - axis.mean.y;
    sxx += dx * dx, syy += dy * dy, sxy += dx * dy;
  }
  const double angle = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  axis.direction = {std::cos(angle), std::sin(angle)};
  double sum_sq = 0.0;
  for (const Point2& p : points) {
    const double across =
        -(p.x - axis.mean.x) * axis.direction.y + (p.y - axis.mean.y) * axis.direction.x;
    sum_sq += across * across;
  }
  axis.rms_m = std::sqrt(sum_sq / points.size());
  return axis;
}

// The returns that make up the blockage: those in the corridor, and when they lie on a line,
// those on it up to kLineBeyondM beyond.
std::vector<bool> blockageReturns(const std::vector<BlockedPassages::Return>& returns,
                                  const std::vector<Point2>& ahead) {
  std::vector<bool> part(returns.size(), false);
  for (std::size_t i = 0; i < returns.size(); ++i) part[i] = returns[i].ahead;
  const Axis axis = principalAxis(ahead);
  if (axis.rms_m > kLineRmsM) return part;
  double lo = INFINITY, hi = -INFINITY;
  auto along = [&](Point2 p) {
    return (p.x - axis.mean.x) * axis.direction.x + (p.y - axis.mean.y) * axis.direction.y;
  };
  auto across = [&](Point2 p) {
    return -(p.x - axis.mean.x) * axis.direction.y + (p.y - axis.mean.y) * axis.direction.x;
  };
  for (const Point2& p : ahead) lo = std::min(lo, along(p)), hi = std::max(hi, along(p));
  for (std::size_t i = 0; i < returns.size(); ++i) {
    const Point2 p = returns[i].at;
    const double s = along(p);
    if (std::abs(across(p)) <= kOnLineM && s >= lo - kLineBeyondM && s <= hi + kLineBeyondM)
      part[i] = true;
  }
  return part;
}

}  // namespace

int BlockedPassages::markAround(const std::vector<Return>& returns,
                                const std::vector<Point2>& ahead) {
  const std::vector<bool> part = blockageReturns(returns, ahead);
  std::vector<CellIndex>& cells = marked_.emplace_back();
  auto mark = [&](Point2 p) {
    const CellIndex c = grid_.worldToCell(p);
    if (!grid_.isFree(c)) return;
    grid_.set(c, CellState::kOccupied);
    cells.push_back(c);
  };
  const double step = 0.5 * grid_.resolution();
  std::optional<Point2> previous;  // the last marked return, in beam order
  for (std::size_t i = 0; i < returns.size(); ++i) {
    const Return& r = returns[i];
    if (!part[i] || !hitOften(r.at)) continue;
    mark(r.at);
    if (previous) {
      const double gap = distance(*previous, r.at);
      if (gap <= kJoinGapM)
        for (double u = step; u < gap; u += step)
          mark({previous->x + (r.at.x - previous->x) * u / gap,
                previous->y + (r.at.y - previous->y) * u / gap});
    }
    previous = r.at;
  }
  return static_cast<int>(cells.size());
}

}  // namespace marblebot::mission_detail
