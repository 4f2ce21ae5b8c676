// The random office floor plan before it becomes pixels. Every coordinate is in whole pixels of
// kResolution (0.05 m), x east and y north from the lower-left corner of the building, so
// shared walls and adjacency tests are exact integer comparisons.
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "map_spec.h"
#include "rng.h"

namespace marblebot::mapgen {

// Metres -> whole pixels of kResolution.
constexpr int px(double metres) {
  return static_cast<int>(metres / kResolution + (metres >= 0 ? 0.5 : -0.5));
}
inline double metres(int pixels) {
  return pixels * kResolution;
}

// Half-open pixel box [x0, x1) x [y0, y1), y up.
struct PxBox {
  int x0 = 0;
  int y0 = 0;
  int x1 = 0;
  int y1 = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  double areaM2() const { return metres(width()) * metres(height()); }
  bool operator==(const PxBox&) const = default;
};

inline PxBox inset(const PxBox& b, int d) {
  return {b.x0 + d, b.y0 + d, b.x1 - d, b.y1 - d};
}
inline bool overlaps(const PxBox& a, const PxBox& b) {
  return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}
inline bool contains(const PxBox& outer, const PxBox& inner) {
  return inner.x0 >= outer.x0 && inner.y0 >= outer.y0 && inner.x1 <= outer.x1 &&
         inner.y1 <= outer.y1;
}

enum class Side { kSouth = 0, kEast = 1, kNorth = 2, kWest = 3 };

enum class RoomKind {
  kRoom,     // furnished, must be reachable
  kCore,     // service core (stairs, lifts, shafts): solid
  kOutside,  // a corner of the footprint left out of the building (an L- or U-shaped plan)
};

// A room given by the centre lines of its walls. Each side's wall is drawn centred on the line
// with that side's thickness, so neighbours share one wall (the thicker wins).
struct OfficeRoom {
  PxBox lines;
  RoomKind kind = RoomKind::kRoom;
  std::array<int, 4> wall_px{};  // thickness per Side
  bool end_zone = false;         // in a hall zone at an end of the spine
};

// A gap cut through the wall on one line, and the area in front of it (both sides) kept free
// of furniture and pillars.
struct OfficeDoor {
  PxBox cut;
  PxBox keep_out;
  int room_a = -1;  // room indices; -1 is the corridor
  int room_b = -1;
};

// An obstacle: furniture, a square or round pillar, or a pilaster on a corridor wall.
struct OfficeItem {
  PxBox box;
  int room = -1;        // the room it stands in (-1: a pilaster in a corridor)
  bool pillar = false;  // a free-standing pillar (else furniture)
  bool round = false;   // a round pillar inscribed in `box`
};

struct OfficePlan {
  int width_px = 0;  // the building's footprint, which is the plain plan's image
  int height_px = 0;
  int outer_wall_px = 0;
  int corridor_wall_px = 0;      // every wall facing a corridor
  std::vector<PxBox> corridors;  // by their walls' centre lines
  std::vector<OfficeRoom> rooms;
  std::vector<OfficeDoor> doors;
  std::vector<OfficeItem> items;
};

// Limits of the plan (metres; free sizes are the lines' sizes less a wall).
constexpr int kMinRoomSidePx = px(3.2);    // 3 x 4 m small offices
constexpr int kMaxRoomShortPx = px(15.0);  // 15 x 20 m halls
constexpr int kMaxRoomLongPx = px(20.0);
constexpr int kMinBandPx = px(4.0);         // rooms between a corridor and the next line
constexpr int kMaxWallPx = px(0.3);         // the thickest wall
constexpr int kPassagePx = px(0.9);         // every passage between obstacles (>= 0.8 m)
constexpr int kDoorEndMarginPx = px(0.35);  // door edge to the corner of its wall segment

// Layout: footprint, corridors and rooms (no doors yet). `size_m` is (width, height) or random.
// Nullopt when this draw cannot be laid out (the caller draws again).
std::optional<OfficePlan> layoutOffice(std::optional<std::pair<double, double>> size_m, Rng& rng);

// Doors: every room joined to the corridors through a tree of doors, plus some loops; some
// leaf rooms become service cores. False when some room cannot be joined.
bool placeDoors(OfficePlan& plan, Rng& rng);

// Pillars in halls, pilasters on corridor walls, furniture in rooms (passages >= kPassagePx).
void furnish(OfficePlan& plan, Rng& rng);

// The plain plan: free 254, wall 0; image row 0 is the top (largest y).
cv::Mat renderOffice(const OfficePlan& plan);

// Glass walls (issue #19): each wall side of a furnished room is glass with probability
// `share` (one draw per room and side, in order); its glass pixels are those of the side's
// wall that are wall in `image` (doors stay open), less the outer wall's band and every
// obstacle's box (furniture and pilasters against a glass wall stay opaque). Returns a
// CV_8UC1 mask of `image`'s size (255: glass) and counts the sides made glass in `sides`.
cv::Mat glassWalls(const OfficePlan& plan, const cv::Mat& image, double share, Rng& rng,
                   int& sides);

}  // namespace marblebot::mapgen
