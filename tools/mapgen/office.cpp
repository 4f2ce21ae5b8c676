// generateOffice: lay out, join, furnish, render, then check with a flood fill on the robot's
// clearance that every room is reachable; repair or draw again.
#include "office.h"

#include <algorithm>
#include <vector>

#include <opencv2/core.hpp>

#include "clearance.h"
#include "office_plan.h"

namespace marblebot::mapgen {
namespace {

constexpr int kMaxDraws = 16;
constexpr double kRoomReachedFraction = 0.9;  // of a room's robot-fit pixels in the main region
constexpr std::uint64_t kStartStream = 1000;  // stream ids of the seed: draws 0..kMaxDraws-1
constexpr std::uint64_t kGlassStream = 3000;  // glass walls (the scan uses 2000)

// A room's free interior as an image rectangle.
cv::Rect roomRect(const OfficeRoom& room, int image_rows) {
  const PxBox b = inset(room.lines, kMaxWallPx);
  return cv::Rect(b.x0, image_rows - b.y1, b.width(), b.height());
}

// The robot-fit region the flood fill reaches: the 4-connected component of the robot-fit
// mask holding the centre of the first corridor.
cv::Mat mainRegion(const OfficePlan& plan, const cv::Mat& fits) {
  const PxBox& c = plan.corridors.front();
  const cv::Point seed((c.x0 + c.x1) / 2, fits.rows - 1 - (c.y0 + c.y1) / 2);
  return componentOf(fits, seed);
}

// Rooms whose robot-fit pixels are not (mostly) in the main region.
std::vector<int> unreachedRooms(const OfficePlan& plan, const cv::Mat& image) {
  const cv::Mat fits = robotFits(clearancePx(image), kResolution);
  const cv::Mat reached = mainRegion(plan, fits);
  std::vector<int> unreached;
  for (int i = 0; i < static_cast<int>(plan.rooms.size()); ++i) {
    if (plan.rooms[i].kind != RoomKind::kRoom) continue;
    const cv::Rect rect = roomRect(plan.rooms[i], image.rows);
    const int fit = cv::countNonZero(fits(rect));
    const int in_main = cv::countNonZero(reached(rect));
    if (fit == 0 || in_main < kRoomReachedFraction * fit) unreached.push_back(i);
  }
  return unreached;
}

// Flood-fill check with one repair: the furniture of unreached rooms goes. False if rooms
// stay unreached (the draw is abandoned).
bool makeReachable(OfficePlan& plan, cv::Mat& image) {
  std::vector<int> unreached = unreachedRooms(plan, image);
  if (unreached.empty()) return true;
  std::erase_if(plan.items, [&unreached](const OfficeItem& item) {
    return std::find(unreached.begin(), unreached.end(), item.room) != unreached.end();
  });
  image = renderOffice(plan);
  return unreachedRooms(plan, image).empty();
}

// A random pixel of the main region with >= 0.75 m clearance (0.6 m required, plus room for
// a scan's ragged walls), heading random in (-pi, pi].
Pose chooseStart(const OfficePlan& plan, const cv::Mat& image, Rng& rng) {
  const cv::Mat clearance = clearancePx(image);
  const cv::Mat reached = mainRegion(plan, robotFits(clearance, kResolution));
  const double wanted_px = centreDistancePx(kStartClearance_m + 0.15, kResolution);
  std::vector<cv::Point> candidates;
  cv::findNonZero(reached & (clearance >= wanted_px), candidates);
  if (candidates.empty()) cv::findNonZero(reached, candidates);
  const cv::Point p = candidates[rng.uniformInt(0, static_cast<int>(candidates.size()) - 1)];
  const double theta = rng.uniform(-3.14159, 3.14159);
  return {(p.x + 0.5) * kResolution, (image.rows - p.y - 0.5) * kResolution, theta};
}

OfficeStats countParts(const OfficePlan& plan, int draw) {
  OfficeStats stats;
  stats.width_m = metres(plan.width_px);
  stats.height_m = metres(plan.height_px);
  stats.corridors = static_cast<int>(plan.corridors.size());
  for (const OfficeRoom& room : plan.rooms) {
    stats.rooms += room.kind == RoomKind::kRoom;
    stats.cores += room.kind == RoomKind::kCore;
    stats.notched = stats.notched || room.kind == RoomKind::kOutside;
  }
  stats.doors = static_cast<int>(plan.doors.size());
  for (const OfficeItem& item : plan.items) {
    if (item.room < 0) {
      ++stats.pilasters;
    } else if (item.pillar) {
      ++stats.pillars;
    } else {
      ++stats.furniture;
    }
  }
  stats.draws = draw + 1;
  return stats;
}

std::optional<GridMap> drawOnce(const OfficeOptions& options, int draw, OfficeStats* stats) {
  Rng rng(options.seed, static_cast<std::uint64_t>(draw));
  std::optional<OfficePlan> plan = layoutOffice(options.size_m, rng);
  if (!plan || !placeDoors(*plan, rng)) return std::nullopt;
  furnish(*plan, rng);
  cv::Mat image = renderOffice(*plan);
  if (!makeReachable(*plan, image)) return std::nullopt;
  Rng start_rng(options.seed, kStartStream);
  GridMap map;
  map.image = image;
  map.resolution_m = kResolution;
  map.start = chooseStart(*plan, image, start_rng);
  if (stats) *stats = countParts(*plan, draw);
  if (options.glass_share > 0.0) {
    Rng glass_rng(options.seed, kGlassStream);
    int sides = 0;
    map.glass = glassWalls(*plan, image, options.glass_share, glass_rng, sides);
    if (stats) {
      stats->glass_walls = sides;
      stats->glass_px = cv::countNonZero(map.glass);
    }
  }
  return map;
}

}  // namespace

std::optional<GridMap> generateOffice(const OfficeOptions& options, std::string& error,
                                      OfficeStats* stats) {
  for (int draw = 0; draw < kMaxDraws; ++draw) {
    std::optional<GridMap> map = drawOnce(options, draw, stats);
    if (map) return map;
  }
  error = "no reachable office plan in " + std::to_string(kMaxDraws) + " draws for seed " +
          std::to_string(options.seed) + " (try another seed or a larger --size)";
  return std::nullopt;
}

}  // namespace marblebot::mapgen
