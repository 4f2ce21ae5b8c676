// The map's doorways watched with the lidar (see doorway_watch.h).
#include "doorway_watch.h"

#include "blocked_passages.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace marblebot::mission_detail {
namespace {

// The scanner this close to a doorway's middle is in it: its beams cannot judge it (m).
constexpr double kInTheDoorwayM = 0.5;

double cross(Point2 u, Point2 v) {
  return u.x * v.y - u.y * v.x;
}

// Where a ray from `from` along unit `dir` is inside the box lo-hi: [enter, exit] in m along
// the ray (slab method); nullopt when it misses the box.
std::optional<std::pair<double, double>> rayThroughBox(Point2 from, Point2 dir, Point2 lo,
                                                       Point2 hi) {
  double enter = 0.0, exit = std::numeric_limits<double>::infinity();
  const double o[2] = {from.x, from.y}, d[2] = {dir.x, dir.y}, l[2] = {lo.x, lo.y},
               h[2] = {hi.x, hi.y};
  for (int axis = 0; axis < 2; ++axis) {
    if (std::abs(d[axis]) < 1e-12) {
      if (o[axis] < l[axis] || o[axis] > h[axis]) return std::nullopt;
      continue;
    }
    double t0 = (l[axis] - o[axis]) / d[axis], t1 = (h[axis] - o[axis]) / d[axis];
    if (t0 > t1) std::swap(t0, t1);
    enter = std::max(enter, t0);
    exit = std::min(exit, t1);
  }
  if (enter > exit) return std::nullopt;
  return std::make_pair(enter, exit);
}

// Where the ray from `from` along unit `dir` crosses segment a-b at least margin_m inside both
// ends: how far along the segment from a (m); nullopt when it does not.
std::optional<double> crossingInside(Point2 from, Point2 dir, Point2 a, Point2 b, double margin_m) {
  const Point2 e{b.x - a.x, b.y - a.y};
  const double length = std::hypot(e.x, e.y), denom = cross(dir, e);
  if (length <= 2.0 * margin_m || std::abs(denom) < 1e-9) return std::nullopt;
  const Point2 w{a.x - from.x, a.y - from.y};
  const double range = cross(w, e) / denom, along = cross(w, dir) / denom * length;
  if (range <= 0.0 || along < margin_m || along > length - margin_m) return std::nullopt;
  return along;
}

bool onAMarble(const std::vector<Point2>& points, const DoorwayWatchOptions& o) {
  const std::optional<CircleFit> fit = fitCircle(points);
  return fit && std::abs(fit->radius_m - o.marble_radius_m) <= o.marble_radius_tolerance_m &&
         fit->rms_m <= o.marble_rms_m;
}

}  // namespace

DoorwayBand doorwayBand(const OccupancyGrid& map, const Doorway& doorway) {
  const double half = 0.5 * map.resolution();
  DoorwayBand band{
      {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()},
      {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}};
  for (const CellIndex& c : doorway.cells) {
    const Point2 p = map.cellCentre(c);
    band.lo = {std::min(band.lo.x, p.x - half), std::min(band.lo.y, p.y - half)};
    band.hi = {std::max(band.hi.x, p.x + half), std::max(band.hi.y, p.y + half)};
  }
  return band;
}

DoorwayCall callDoorway(const Doorway& doorway, const DoorwayBand& band, const LaserScan& scan,
                        const Pose2& scanner, const DoorwayWatchOptions& options, int* hits_out,
                        int* judged_out) {
  int hits = 0, through = 0;
  double hit_from = std::numeric_limits<double>::infinity(), hit_to = -hit_from;  // along a-b
  std::vector<Point2> hit_points;
  const Point2 from{scanner.x, scanner.y};
  if (!scan.ranges.empty() && scan.angle_increment_rad > 0.0 &&
      distance(from, doorway.middle()) >= kInTheDoorwayM) {
    // The beams between the bearings of the doorway's two ends (relative to the scanner).
    const double to_a =
        normalizeAngle(std::atan2(doorway.a.y - from.y, doorway.a.x - from.x) - scanner.theta);
    const double span = angleDifference(std::atan2(doorway.b.y - from.y, doorway.b.x - from.x),
                                        std::atan2(doorway.a.y - from.y, doorway.a.x - from.x));
    const double lo = std::min(to_a, to_a + span), hi = std::max(to_a, to_a + span);
    const int n = static_cast<int>(scan.ranges.size());
    const int first = std::max(
        0, static_cast<int>(std::ceil((lo - scan.angle_min_rad) / scan.angle_increment_rad)));
    const int last = std::min(
        n - 1, static_cast<int>(std::floor((hi - scan.angle_min_rad) / scan.angle_increment_rad)));
    for (int k = first; k <= last; ++k) {
      const double angle = scanner.theta + scan.beamAngle(static_cast<std::size_t>(k));
      const Point2 dir{std::cos(angle), std::sin(angle)};
      const std::optional<double> along =
          crossingInside(from, dir, doorway.a, doorway.b, options.end_margin_m);
      if (!along) continue;
      const auto inside = rayThroughBox(from, dir, band.lo, band.hi);
      if (!inside) continue;
      const auto [enter, exit] = *inside;
      const double r = scan.ranges[static_cast<std::size_t>(k)];
      const bool no_echo = !std::isfinite(r) || r >= scan.range_max_m;
      if (no_echo) {
        if (exit + options.seen_beyond_m < scan.range_max_m) ++through;
        continue;
      }
      if (r < scan.range_min_m || r < enter - options.hit_tolerance_m) continue;  // in front
      if (r <= exit + options.hit_tolerance_m) {
        ++hits;
        hit_from = std::min(hit_from, *along);
        hit_to = std::max(hit_to, *along);
        hit_points.push_back({from.x + r * dir.x, from.y + r * dir.y});
      } else if (r >= exit + options.seen_beyond_m)
        ++through;
    }
  }
  const int judged = hits + through;
  if (hits_out) *hits_out = hits;
  if (judged_out) *judged_out = judged;
  if (judged < options.min_beams) return DoorwayCall::kNoSay;
  const double opening = distance(doorway.a, doorway.b) - 2.0 * options.end_margin_m;
  if (hits >= options.closed_share * judged) {
    if (hit_to - hit_from < options.min_hit_span_share * opening || onAMarble(hit_points, options))
      return DoorwayCall::kNoSay;
    return DoorwayCall::kClosed;
  }
  if (through >= options.open_share * judged) return DoorwayCall::kOpen;
  return DoorwayCall::kNoSay;
}

DoorwayWatch::DoorwayWatch(const OccupancyGrid& map, const DoorwayWatchOptions& options)
    : doorways_(findDoorways(map)), options_(options) {
  for (const Doorway& d : doorways_) bands_.push_back(doorwayBand(map, d));
  state_.resize(doorways_.size());
}

std::vector<std::size_t> DoorwayWatch::observe(double t_s, const LaserScan& scan,
                                               const Pose2& robot, const OccupancyGrid& planning) {
  std::vector<std::size_t> confirmed;
  const Pose2 scanner = robot.compose(scan.mount);
  const Point2 from{scanner.x, scanner.y};
  for (std::size_t i = 0; i < doorways_.size(); ++i) {
    const Doorway& d = doorways_[i];
    State& s = state_[i];
    if (d.cells.empty() || distance(from, d.middle()) > options_.max_range_m) continue;
    if (!planning.isFree(d.cells[d.cells.size() / 2])) {  // marked already
      s = State{};
      continue;
    }
    switch (callDoorway(d, bands_[i], scan, scanner, options_)) {
      case DoorwayCall::kClosed:
        if (t_s - s.last_closed_s > options_.max_gap_s) s.closed_scans = 0;
        ++s.closed_scans;
        s.last_closed_s = t_s;
        if (s.closed_scans >= options_.min_closed_scans) {
          confirmed.push_back(i);
          s = State{};
        }
        break;
      case DoorwayCall::kOpen:
        s.closed_scans = 0;
        break;
      case DoorwayCall::kNoSay:
        break;
    }
  }
  return confirmed;
}

}  // namespace marblebot::mission_detail
