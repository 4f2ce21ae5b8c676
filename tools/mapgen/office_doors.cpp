// Doors of a random office plan: most rooms open onto a corridor; the others are joined to a
// joined neighbour, so the doors form a tree over rooms and corridors; then some extra doors
// make loops, and some small leaf rooms become solid service cores.
#include <algorithm>

#include "office_plan.h"

namespace marblebot::mapgen {
namespace {

constexpr int kCorridor = -1;
constexpr int kDoorCutHalfPx = kMaxWallPx / 2 + 1;  // across the line: more than any wall
constexpr int kKeepOutDepthPx = px(1.2);            // free of furniture in front of a door
constexpr int kKeepOutSidePx = px(0.3);             // and beside it
constexpr int kMinDoorPx = px(0.9);
constexpr int kMaxDoorPx = px(1.8);

// Where room a meets room (or corridor) b: a stretch of one wall line.
struct Adjacency {
  int a = 0;
  int b = kCorridor;
  bool line_along_x = false;  // the shared line runs along x (a south or north side)
  int line = 0;               // its coordinate, px
  int lo = 0;                 // the shared stretch along it, px
  int hi = 0;
  bool has_door = false;
};

bool usable(const Adjacency& adj) {
  return adj.hi - adj.lo >= kMinDoorPx + 2 * kDoorEndMarginPx;
}

// The stretch where a's side meets b's opposite side, if long enough for a door.
void addShared(std::vector<Adjacency>& out, int a, const PxBox& ra, int b, const PxBox& rb) {
  const int x_lo = std::max(ra.x0, rb.x0);
  const int x_hi = std::min(ra.x1, rb.x1);
  const int y_lo = std::max(ra.y0, rb.y0);
  const int y_hi = std::min(ra.y1, rb.y1);
  Adjacency adj{a, b, false, 0, 0, 0, false};
  if (ra.y0 == rb.y1 || ra.y1 == rb.y0) {
    adj.line_along_x = true;
    adj.line = ra.y0 == rb.y1 ? ra.y0 : ra.y1;
    adj.lo = x_lo;
    adj.hi = x_hi;
  } else if (ra.x0 == rb.x1 || ra.x1 == rb.x0) {
    adj.line = ra.x0 == rb.x1 ? ra.x0 : ra.x1;
    adj.lo = y_lo;
    adj.hi = y_hi;
  } else {
    return;
  }
  if (usable(adj)) out.push_back(adj);
}

bool isRoom(const OfficePlan& plan, int i) {
  return plan.rooms[i].kind == RoomKind::kRoom;
}

std::vector<Adjacency> findAdjacencies(const OfficePlan& plan) {
  std::vector<Adjacency> out;
  const int n = static_cast<int>(plan.rooms.size());
  for (int i = 0; i < n; ++i) {
    if (!isRoom(plan, i)) continue;
    for (const PxBox& c : plan.corridors) addShared(out, i, plan.rooms[i].lines, kCorridor, c);
    for (int j = i + 1; j < n; ++j) {
      if (isRoom(plan, j)) addShared(out, i, plan.rooms[i].lines, j, plan.rooms[j].lines);
    }
  }
  return out;
}

int doorWidthPx(const OfficePlan& plan, const Adjacency& adj, Rng& rng) {
  double area_m2 = plan.rooms[adj.a].lines.areaM2();
  if (adj.b != kCorridor) area_m2 = std::max(area_m2, plan.rooms[adj.b].lines.areaM2());
  const int wanted =
      area_m2 >= 80.0 ? px(rng.steps(1.2, 1.8, 0.05)) : px(rng.steps(0.9, 1.2, 0.05));
  return std::clamp(wanted, kMinDoorPx,
                    std::min(kMaxDoorPx, adj.hi - adj.lo - 2 * kDoorEndMarginPx));
}

OfficeDoor makeDoor(const OfficePlan& plan, const Adjacency& adj, Rng& rng) {
  const int width = doorWidthPx(plan, adj, rng);
  const int room_px = adj.hi - adj.lo - 2 * kDoorEndMarginPx - width;
  const int start = adj.lo + kDoorEndMarginPx + rng.uniformInt(0, room_px);
  const int end = start + width;
  OfficeDoor door;
  door.room_a = adj.a;
  door.room_b = adj.b;
  if (adj.line_along_x) {
    door.cut = {start, adj.line - kDoorCutHalfPx, end, adj.line + kDoorCutHalfPx};
    door.keep_out = {start - kKeepOutSidePx, adj.line - kKeepOutDepthPx, end + kKeepOutSidePx,
                     adj.line + kKeepOutDepthPx};
  } else {
    door.cut = {adj.line - kDoorCutHalfPx, start, adj.line + kDoorCutHalfPx, end};
    door.keep_out = {adj.line - kKeepOutDepthPx, start - kKeepOutSidePx, adj.line + kKeepOutDepthPx,
                     end + kKeepOutSidePx};
  }
  return door;
}

// Adds a door on `adj` unless it would crowd a door already there.
bool addDoor(OfficePlan& plan, Adjacency& adj, Rng& rng) {
  const OfficeDoor door = makeDoor(plan, adj, rng);
  for (const OfficeDoor& other : plan.doors) {
    if (overlaps(door.keep_out, other.cut)) return false;
  }
  plan.doors.push_back(door);
  adj.has_door = true;
  return true;
}

int pick(const std::vector<int>& indices, Rng& rng) {
  return indices[rng.uniformInt(0, static_cast<int>(indices.size()) - 1)];
}

// Nine rooms in ten that face a corridor get a door onto it.
void openOntoCorridors(OfficePlan& plan, std::vector<Adjacency>& adjs, std::vector<bool>& joined,
                       Rng& rng) {
  for (int room = 0; room < static_cast<int>(plan.rooms.size()); ++room) {
    std::vector<int> options;
    for (int k = 0; k < static_cast<int>(adjs.size()); ++k) {
      if (adjs[k].a == room && adjs[k].b == kCorridor) options.push_back(k);
    }
    if (options.empty() || !rng.chance(0.9)) continue;
    if (addDoor(plan, adjs[pick(options, rng)], rng)) joined[room] = true;
  }
}

bool isJoined(const std::vector<bool>& joined, int node) {
  return node == kCorridor || joined[node];
}

// Joins the remaining rooms one at a time to a joined neighbour. False if some cannot be.
bool joinTheRest(OfficePlan& plan, std::vector<Adjacency>& adjs, std::vector<bool>& joined,
                 Rng& rng) {
  for (;;) {
    std::vector<int> frontier;
    bool missing = false;
    for (int room = 0; room < static_cast<int>(plan.rooms.size()); ++room) {
      missing = missing || (isRoom(plan, room) && !joined[room]);
    }
    if (!missing) return true;
    for (int k = 0; k < static_cast<int>(adjs.size()); ++k) {
      const bool a_in = isJoined(joined, adjs[k].a);
      const bool b_in = isJoined(joined, adjs[k].b);
      if (a_in != b_in && !adjs[k].has_door) frontier.push_back(k);
    }
    if (frontier.empty()) return false;
    Adjacency& adj = adjs[pick(frontier, rng)];
    if (!addDoor(plan, adj, rng)) {
      adj.has_door = true;  // crowded: never try this stretch again
      continue;
    }
    joined[adj.a] = true;
    if (adj.b != kCorridor) joined[adj.b] = true;
  }
}

// Loops: an eighth of the remaining room-room stretches get a door, and halls a second one
// onto the corridor.
void addLoops(OfficePlan& plan, std::vector<Adjacency>& adjs, Rng& rng) {
  for (Adjacency& adj : adjs) {
    if (adj.has_door) continue;
    const bool hall = plan.rooms[adj.a].lines.areaM2() >= 80.0;
    const double p = adj.b == kCorridor ? (hall ? 0.5 : 0.05) : 0.12;
    if (rng.chance(p)) addDoor(plan, adj, rng);
  }
}

int doorCount(const OfficePlan& plan, int room) {
  int n = 0;
  for (const OfficeDoor& d : plan.doors) n += (d.room_a == room || d.room_b == room) ? 1 : 0;
  return n;
}

// Up to two small rooms with a single door (leaves of the door tree) become service cores.
void makeCores(OfficePlan& plan, Rng& rng) {
  const int wanted = rng.uniformInt(0, 2);
  for (int made = 0; made < wanted; ++made) {
    std::vector<int> leaves;
    for (int room = 0; room < static_cast<int>(plan.rooms.size()); ++room) {
      const OfficeRoom& r = plan.rooms[room];
      const double area = r.lines.areaM2();
      if (isRoom(plan, room) && !r.end_zone && area >= 8.0 && area <= 30.0 &&
          doorCount(plan, room) == 1) {
        leaves.push_back(room);
      }
    }
    if (leaves.empty()) return;
    const int core = pick(leaves, rng);
    plan.rooms[core].kind = RoomKind::kCore;
    std::erase_if(plan.doors,
                  [core](const OfficeDoor& d) { return d.room_a == core || d.room_b == core; });
  }
}

}  // namespace

bool placeDoors(OfficePlan& plan, Rng& rng) {
  std::vector<Adjacency> adjs = findAdjacencies(plan);
  std::vector<bool> joined(plan.rooms.size(), false);
  openOntoCorridors(plan, adjs, joined, rng);
  if (!joinTheRest(plan, adjs, joined, rng)) return false;
  addLoops(plan, adjs, rng);
  makeCores(plan, rng);
  return true;
}

}  // namespace marblebot::mapgen
