// Footprint, corridors and rooms of a random office plan. The plan is laid out with its long
// axis along x: one or two corridor spines run along it (optionally ending in a hall zone at
// either end), cross corridors branch off them to other spines or to the outer wall (dead
// ends), and every block between corridors is cut into rooms by recursive subdivision. One
// corner block may be left out of the building (an L- or U-shaped footprint). A portrait size
// is laid out the same way and transposed.
#include <algorithm>
#include <utility>

#include "office_plan.h"

namespace marblebot::mapgen {
namespace {

struct Frame {
  int length_px = 0;  // along x while laying out
  int span_px = 0;    // along y
  bool transposed = false;
};

struct Strip {  // a y-range (spine or band), by wall centre lines
  int y0 = 0;
  int y1 = 0;
};

struct Cross {  // a cross corridor: x-range, and the bands it runs through
  int x0 = 0;
  int x1 = 0;
  int band_lo = 0;
  int band_hi = 0;
};

struct Skeleton {
  Frame frame;
  int spine_x0 = 0;  // the spines' x-range; beyond it, hall zones
  int spine_x1 = 0;
  int corridor_wall_px = 0;
  std::vector<Strip> spines;
  std::vector<Strip> bands;
  std::vector<Cross> crosses;
};

Frame chooseFrame(std::optional<std::pair<double, double>> size_m, Rng& rng) {
  Frame frame;
  if (size_m) {
    const int w = px(size_m->first);
    const int h = px(size_m->second);
    frame.transposed = w < h;
    frame.length_px = std::max(w, h);
    frame.span_px = std::min(w, h);
    return frame;
  }
  const double length_m = rng.steps(30.0, 80.0, 0.5);
  frame.length_px = px(length_m);
  frame.span_px = px(rng.steps(20.0, std::min(50.0, length_m), 0.5));
  return frame;
}

// A corridor's width between its walls' centre lines: free width 1.6-3.0 m plus one wall.
int corridorLinesPx(Rng& rng, int wall_px) {
  return px(rng.steps(1.6, 3.0, 0.1)) + wall_px;
}

// Hall zones at the spine's ends (8-15 m deep, across the whole building), or none.
void chooseEndZones(Skeleton& s, Rng& rng) {
  const int length = s.frame.length_px;
  int west = rng.chance(0.35) ? px(rng.steps(8.0, 15.0, 0.5)) : 0;
  int east = rng.chance(0.35) ? px(rng.steps(8.0, 15.0, 0.5)) : 0;
  if (length - west - east < px(15.0)) west = east = 0;
  s.spine_x0 = west;
  s.spine_x1 = length - east;
}

Strip spineAt(int centre_px, int width_px) {
  return {centre_px - width_px / 2, centre_px - width_px / 2 + width_px};
}

// One spine anywhere in the middle half, or two (deep buildings) in the outer fifths.
void chooseSpines(Skeleton& s, Rng& rng) {
  const int span = s.frame.span_px;
  const int w1 = corridorLinesPx(rng, s.corridor_wall_px);
  const int w2 = corridorLinesPx(rng, s.corridor_wall_px);
  if (span >= px(32.0) && rng.chance(0.5)) {
    const Strip a = spineAt(rng.uniformInt(span / 5 + w1, 2 * span / 5), w1);
    const Strip b = spineAt(rng.uniformInt(3 * span / 5, 4 * span / 5 - w2), w2);
    if (a.y0 >= kMinBandPx && b.y0 - a.y1 >= kMinBandPx && span - b.y1 >= kMinBandPx) {
      s.spines = {a, b};
      return;
    }
  }
  const int lo = std::max(kMinBandPx + w1 / 2 + 1, span / 4);
  const int hi = std::min(span - kMinBandPx - w1 + w1 / 2 - 1, 3 * span / 4);
  s.spines = {spineAt(rng.uniformInt(std::min(lo, hi), std::max(lo, hi)), w1)};
}

void deriveBands(Skeleton& s) {
  int y = 0;
  for (const Strip& spine : s.spines) {
    s.bands.push_back({y, spine.y0});
    y = spine.y1;
  }
  s.bands.push_back({y, s.frame.span_px});
}

bool clearOfCrosses(const Skeleton& s, int x0, int x1) {
  for (const Cross& c : s.crosses) {
    if (x0 < c.x1 + kMinBandPx && c.x0 < x1 + kMinBandPx) return false;
  }
  return true;
}

// Cross corridors: 0 to one per 18 m of spine, each through a run of bands next to a spine;
// with two spines the first one joins them. False when two spines stay unjoined.
bool chooseCrosses(Skeleton& s, Rng& rng) {
  const int last_band = static_cast<int>(s.bands.size()) - 1;
  const bool must_join = s.spines.size() == 2;
  const int lo = must_join ? 1 : 0;
  const int wanted = rng.uniformInt(lo, std::max(lo, (s.spine_x1 - s.spine_x0) / px(18.0)));
  for (int attempt = 0; attempt < 20 * wanted && static_cast<int>(s.crosses.size()) < wanted;
       ++attempt) {
    const int w = corridorLinesPx(rng, s.corridor_wall_px);
    const int lo_x = s.spine_x0 + kMinBandPx;
    const int hi_x = s.spine_x1 - kMinBandPx - w;
    if (hi_x < lo_x) break;
    const int x0 = rng.uniformInt(lo_x, hi_x);
    if (!clearOfCrosses(s, x0, x0 + w)) continue;
    Cross cross{x0, x0 + w, 0, 0};
    if (must_join && s.crosses.empty()) {
      cross.band_lo = rng.uniformInt(0, 1);
      cross.band_hi = rng.uniformInt(1, 2);
    } else {
      cross.band_lo = rng.uniformInt(0, last_band);
      cross.band_hi = rng.uniformInt(cross.band_lo, last_band);
    }
    s.crosses.push_back(cross);
  }
  return !must_join || !s.crosses.empty();
}

std::vector<PxBox> corridorBoxes(const Skeleton& s) {
  std::vector<PxBox> boxes;
  for (const Strip& spine : s.spines) boxes.push_back({s.spine_x0, spine.y0, s.spine_x1, spine.y1});
  for (const Cross& c : s.crosses) {
    boxes.push_back({c.x0, s.bands[c.band_lo].y0, c.x1, s.bands[c.band_hi].y1});
  }
  return boxes;
}

// The blocks between corridors, band by band, west to east.
std::vector<PxBox> bandBlocks(const Skeleton& s) {
  std::vector<PxBox> blocks;
  for (int b = 0; b < static_cast<int>(s.bands.size()); ++b) {
    std::vector<Cross> cuts;
    for (const Cross& c : s.crosses) {
      if (c.band_lo <= b && b <= c.band_hi) cuts.push_back(c);
    }
    std::sort(cuts.begin(), cuts.end(), [](const Cross& a, const Cross& c) { return a.x0 < c.x0; });
    int x = s.spine_x0;
    for (const Cross& c : cuts) {
      blocks.push_back({x, s.bands[b].y0, c.x0, s.bands[b].y1});
      x = c.x1;
    }
    blocks.push_back({x, s.bands[b].y0, s.spine_x1, s.bands[b].y1});
  }
  return blocks;
}

// Probability that a room of this area is not split further; hall_bias in [0, 1] favours
// large rooms.
double stopProbability(double area_m2, double hall_bias) {
  if (area_m2 <= 25.0) return 0.85;
  if (area_m2 <= 60.0) return 0.5 + 0.3 * hall_bias;
  if (area_m2 <= 150.0) return 0.12 + 0.4 * hall_bias;
  return 0.04 + 0.3 * hall_bias;
}

// Where to cut a side of `length_px`: an office module from either end, or anywhere.
int cutOffset(int length_px, Rng& rng) {
  const int max_piece = length_px - kMinRoomSidePx;
  int piece =
      rng.chance(0.6) ? px(rng.steps(3.2, 5.5, 0.1)) : rng.uniformInt(kMinRoomSidePx, max_piece);
  piece = std::clamp(piece, kMinRoomSidePx, max_piece);
  return rng.chance(0.5) ? piece : length_px - piece;
}

void subdivide(const PxBox& b, double hall_bias, Rng& rng, std::vector<PxBox>& rooms) {
  const int w = b.width();
  const int h = b.height();
  const bool can_x = w >= 2 * kMinRoomSidePx;
  const bool can_y = h >= 2 * kMinRoomSidePx;
  const bool too_big = std::max(w, h) > kMaxRoomLongPx || std::min(w, h) > kMaxRoomShortPx;
  if ((!can_x && !can_y) || (!too_big && rng.chance(stopProbability(b.areaM2(), hall_bias)))) {
    rooms.push_back(b);
    return;
  }
  bool cut_x = can_x && (!can_y || (w >= h) == rng.chance(0.8));
  if (cut_x) {
    const int x = b.x0 + cutOffset(w, rng);
    subdivide({b.x0, b.y0, x, b.y1}, hall_bias, rng, rooms);
    subdivide({x, b.y0, b.x1, b.y1}, hall_bias, rng, rooms);
  } else {
    const int y = b.y0 + cutOffset(h, rng);
    subdivide({b.x0, b.y0, b.x1, y}, hall_bias, rng, rooms);
    subdivide({b.x0, y, b.x1, b.y1}, hall_bias, rng, rooms);
  }
}

// A corner block no deeper than 60% of the span and no longer than 45% of the length, if any,
// becomes outside (with probability 0.35).
int chooseOutsideBlock(const Skeleton& s, const std::vector<PxBox>& blocks, Rng& rng) {
  if (!rng.chance(0.35)) return -1;
  std::vector<int> corners;
  for (int i = 0; i < static_cast<int>(blocks.size()); ++i) {
    const PxBox& b = blocks[i];
    const bool at_end = b.x0 == 0 || b.x1 == s.frame.length_px;
    const bool at_side = b.y0 == 0 || b.y1 == s.frame.span_px;
    if (at_end && at_side && b.width() * 20 <= s.frame.length_px * 9 &&
        b.height() * 5 <= s.frame.span_px * 3) {
      corners.push_back(i);
    }
  }
  if (corners.empty()) return -1;
  return corners[rng.uniformInt(0, static_cast<int>(corners.size()) - 1)];
}

void addRooms(OfficePlan& plan, const Skeleton& s, Rng& rng) {
  const double hall_bias = rng.uniform(0.0, 0.5);
  const std::vector<PxBox> blocks = bandBlocks(s);
  const int outside = chooseOutsideBlock(s, blocks, rng);
  for (int i = 0; i < static_cast<int>(blocks.size()); ++i) {
    if (i == outside) {
      plan.rooms.push_back({blocks[i], RoomKind::kOutside, {}, false});
      continue;
    }
    std::vector<PxBox> rooms;
    subdivide(blocks[i], hall_bias, rng, rooms);
    for (const PxBox& r : rooms) plan.rooms.push_back({r, RoomKind::kRoom, {}, false});
  }
  const int span = s.frame.span_px;
  const std::vector<PxBox> zones{{0, 0, s.spine_x0, span},
                                 {s.spine_x1, 0, s.frame.length_px, span}};
  for (const PxBox& zone : zones) {
    if (zone.width() <= 0) continue;
    std::vector<PxBox> rooms;
    subdivide(zone, 0.8, rng, rooms);
    for (const PxBox& r : rooms) plan.rooms.push_back({r, RoomKind::kRoom, {}, true});
  }
}

PxBox transposed(const PxBox& b) {
  return {b.y0, b.x0, b.y1, b.x1};
}

void transposePlan(OfficePlan& plan) {
  std::swap(plan.width_px, plan.height_px);
  for (PxBox& c : plan.corridors) c = transposed(c);
  for (OfficeRoom& r : plan.rooms) r.lines = transposed(r.lines);
}

bool touchesCorridor(const PxBox& room, Side side, const PxBox& c) {
  switch (side) {
    case Side::kSouth:
      return c.y1 == room.y0 && c.x0 < room.x1 && room.x0 < c.x1;
    case Side::kNorth:
      return c.y0 == room.y1 && c.x0 < room.x1 && room.x0 < c.x1;
    case Side::kWest:
      return c.x1 == room.x0 && c.y0 < room.y1 && room.y0 < c.y1;
    case Side::kEast:
      return c.x0 == room.x1 && c.y0 < room.y1 && room.y0 < c.y1;
  }
  return false;
}

// Corridor walls share one thickness (0.15-0.3 m); partitions 0.1-0.2 m, a tenth of the
// rooms (bearing walls) 0.25-0.3 m.
void assignWallThickness(OfficePlan& plan, Rng& rng) {
  for (OfficeRoom& room : plan.rooms) {
    const int partition =
        rng.chance(0.1) ? px(rng.steps(0.25, 0.3, 0.05)) : px(rng.steps(0.1, 0.2, 0.05));
    for (int side = 0; side < 4; ++side) {
      bool corridor = false;
      for (const PxBox& c : plan.corridors) {
        corridor = corridor || touchesCorridor(room.lines, static_cast<Side>(side), c);
      }
      room.wall_px[side] = corridor ? plan.corridor_wall_px : partition;
    }
  }
}

}  // namespace

std::optional<OfficePlan> layoutOffice(std::optional<std::pair<double, double>> size_m, Rng& rng) {
  Skeleton s;
  s.frame = chooseFrame(size_m, rng);
  s.corridor_wall_px = px(rng.steps(0.15, 0.3, 0.05));
  chooseEndZones(s, rng);
  chooseSpines(s, rng);
  deriveBands(s);
  if (!chooseCrosses(s, rng)) return std::nullopt;

  OfficePlan plan;
  plan.width_px = s.frame.length_px;
  plan.height_px = s.frame.span_px;
  plan.outer_wall_px = px(rng.steps(0.2, 0.3, 0.05));
  plan.corridor_wall_px = s.corridor_wall_px;
  plan.corridors = corridorBoxes(s);
  addRooms(plan, s, rng);
  if (s.frame.transposed) transposePlan(plan);
  assignWallThickness(plan, rng);
  return plan;
}

}  // namespace marblebot::mapgen
