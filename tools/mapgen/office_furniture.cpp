// Pillars, pilasters and furniture of a random office plan. The passage rule: any two
// obstacles in a room (walls included) either touch or leave at least kPassagePx between them,
// and nothing stands in front of a door. Obstacles touch walls only, never each other, so they
// cannot enclose a pocket, and every gap lets the robot (0.6 m with its margin) through.
#include <algorithm>

#include "office_plan.h"

namespace marblebot::mapgen {
namespace {

// Rooms' free space is at least this far inside their lines (the outer wall is the thickest).
constexpr int kInsetPx = kMaxWallPx;

struct Size {
  int along = 0;  // px, along the wall (or the long side)
  int depth = 0;  // px
};

PxBox grown(const PxBox& b, int d) {
  return inset(b, -d);
}

class RoomFurnisher {
 public:
  RoomFurnisher(OfficePlan& plan, int room) : plan_(plan), room_(room) {
    lines_ = plan.rooms[room].lines;
    inner_ = inset(lines_, kInsetPx);
    for (const OfficeDoor& d : plan.doors) {
      if (d.room_a == room || d.room_b == room) keep_out_.push_back(d.keep_out);
    }
  }

  const PxBox& inner() const { return inner_; }

  // Adds `box` if it keeps the passage rule; `pillar` and `round` mark pillars.
  bool tryAdd(const PxBox& box, bool pillar = false, bool round = false) {
    if (box.width() <= 0 || box.height() <= 0) return false;
    for (const PxBox& k : keep_out_) {
      if (overlaps(k, box)) return false;
    }
    for (const PxBox& p : placed_) {
      if (overlaps(grown(p, kPassagePx), box)) return false;
    }
    placed_.push_back(box);
    plan_.items.push_back({box, room_, pillar, round});
    return true;
  }

  // Free-standing: at least a passage from every wall face.
  bool tryFreeStanding(Size size, bool along_x, Rng& rng) {
    const int w = along_x ? size.along : size.depth;
    const int h = along_x ? size.depth : size.along;
    const PxBox area = inset(inner_, kPassagePx);
    if (area.width() < w || area.height() < h) return false;
    const int x0 = rng.uniformInt(area.x0, area.x1 - w);
    const int y0 = rng.uniformInt(area.y0, area.y1 - h);
    return tryAdd({x0, y0, x0 + w, y0 + h});
  }

  // Against a wall: the back reaches the wall's centre line (merging with it), the front
  // leaves a passage to the opposite wall; along the wall it sits in a corner or a passage
  // away from both ends.
  bool tryAgainstWall(Size size, Side side, Rng& rng) {
    const bool along_x = side == Side::kSouth || side == Side::kNorth;
    const int lo = along_x ? inner_.x0 : inner_.y0;
    const int hi = along_x ? inner_.x1 : inner_.y1;
    const int line_lo = along_x ? lines_.x0 : lines_.y0;
    const int line_hi = along_x ? lines_.x1 : lines_.y1;
    const int cross = along_x ? inner_.height() : inner_.width();
    if (size.depth + kPassagePx > cross || size.along + kPassagePx > hi - lo) return false;
    int a0 = 0;
    const double mode = rng.uniform01();  // a corner three times in ten
    if (mode < 0.15) {
      a0 = line_lo;
    } else if (mode < 0.3) {
      a0 = line_hi - size.along;
    } else {
      if (hi - lo < size.along + 2 * kPassagePx) return false;
      a0 = rng.uniformInt(lo + kPassagePx, hi - kPassagePx - size.along);
    }
    const int a1 = a0 + size.along;
    if (a1 > hi - kPassagePx && a1 != line_hi) return false;  // a corner piece too long
    if (a0 < lo + kPassagePx && a0 != line_lo) return false;
    return tryAdd(againstWallBox(side, a0, a1, size.depth));
  }

 private:
  PxBox againstWallBox(Side side, int a0, int a1, int depth) const {
    switch (side) {
      case Side::kSouth:
        return {a0, lines_.y0, a1, inner_.y0 + depth};
      case Side::kNorth:
        return {a0, inner_.y1 - depth, a1, lines_.y1};
      case Side::kWest:
        return {lines_.x0, a0, inner_.x0 + depth, a1};
      case Side::kEast:
        return {inner_.x1 - depth, a0, lines_.x1, a1};
    }
    return {};
  }

  OfficePlan& plan_;
  int room_;
  PxBox lines_;
  PxBox inner_;
  std::vector<PxBox> keep_out_;
  std::vector<PxBox> placed_;
};

Size drawSize(Rng& rng, double along_lo, double along_hi, double depth_lo, double depth_hi) {
  Size size;
  size.along = px(rng.steps(along_lo, along_hi, 0.05));  // two statements: a fixed draw order
  size.depth = px(rng.steps(depth_lo, depth_hi, 0.05));
  return size;
}

// In rooms of at least 6 x 6 m and 40 m^2: a grid of square or round pillars, 4.5-7 m apart
// and at least 2 m from the walls (one pillar in the middle of a small hall).
void placeHallPillars(RoomFurnisher& room, Rng& rng) {
  const PxBox& inner = room.inner();
  if (std::min(inner.width(), inner.height()) < px(6.0) || inner.areaM2() < 40.0) return;
  if (!rng.chance(0.6)) return;
  const int pitch = px(rng.steps(4.5, 7.0, 0.5));
  const int side = px(rng.steps(0.3, 0.6, 0.05));
  const bool round = rng.chance(0.5);
  const int nx = (inner.width() - 2 * px(2.0)) / pitch + 1;
  const int ny = (inner.height() - 2 * px(2.0)) / pitch + 1;
  const int x_first = inner.x0 + (inner.width() - (nx - 1) * pitch - side) / 2;
  const int y_first = inner.y0 + (inner.height() - (ny - 1) * pitch - side) / 2;
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const int x0 = x_first + i * pitch;
      const int y0 = y_first + j * pitch;
      room.tryAdd({x0, y0, x0 + side, y0 + side}, true, round);
    }
  }
}

// One piece of furniture, by room class: desks and cabinets against walls in offices, a
// meeting table in middle-sized rooms, rows of tables and shelves in halls.
void placeOnePiece(RoomFurnisher& room, double area_m2, Rng& rng) {
  const Side side = static_cast<Side>(rng.uniformInt(0, 3));
  const double pick = rng.uniform01();
  if (area_m2 < 30.0) {
    if (pick < 0.7) {
      room.tryAgainstWall(drawSize(rng, 1.2, 1.6, 0.6, 0.8), side, rng);  // desk
    } else {
      room.tryAgainstWall(drawSize(rng, 0.8, 1.2, 0.4, 0.5), side, rng);  // cabinet
    }
  } else if (area_m2 < 100.0) {
    if (pick < 0.3) {
      const Size table = drawSize(rng, 1.6, 3.6, 0.9, 1.4);
      room.tryFreeStanding(table, rng.chance(0.5), rng);
    } else if (pick < 0.7) {
      room.tryAgainstWall(drawSize(rng, 1.2, 1.6, 0.6, 0.8), side, rng);
    } else {
      room.tryAgainstWall(drawSize(rng, 0.8, 2.0, 0.4, 0.6), side, rng);
    }
  } else if (pick < 0.5) {
    const Size table = drawSize(rng, 1.2, 2.4, 0.7, 1.0);
    room.tryFreeStanding(table, rng.chance(0.5), rng);
  } else if (pick < 0.8) {
    room.tryAgainstWall(drawSize(rng, 1.2, 3.0, 0.4, 0.6), side, rng);  // shelves
  } else {
    room.tryAgainstWall(drawSize(rng, 1.2, 1.6, 0.6, 0.8), side, rng);
  }
}

void furnishRoom(OfficePlan& plan, int index, Rng& rng) {
  RoomFurnisher room(plan, index);
  const double area_m2 = plan.rooms[index].lines.areaM2();
  placeHallPillars(room, rng);
  const int wanted = std::min(20, static_cast<int>(area_m2 / 15.0) + 1);
  const std::size_t before = plan.items.size();
  for (int attempt = 0; attempt < 12 * wanted; ++attempt) {
    if (static_cast<int>(plan.items.size() - before) >= wanted) break;
    placeOnePiece(room, area_m2, rng);
  }
}

// A pilaster centred on `corner` (along the line), sticking `depth_px` out of the line.
PxBox pilasterBox(bool line_along_x, int line, int corner, int width_px, int depth_px,
                  bool towards_positive) {
  const int a0 = corner - width_px / 2;
  const int c0 = towards_positive ? line : line - depth_px;
  if (line_along_x) return {a0, c0, a0 + width_px, c0 + depth_px};
  return {c0, a0, c0 + depth_px, a0 + width_px};
}

bool clearOfDoors(const OfficePlan& plan, const PxBox& box) {
  for (const OfficeDoor& d : plan.doors) {
    if (overlaps(grown(d.cut, px(0.5)), box)) return false;
  }
  return true;
}

void addPilaster(OfficePlan& plan, const PxBox& box) {
  if (!clearOfDoors(plan, box)) return;
  for (const OfficeItem& item : plan.items) {
    if (item.box == box) return;
  }
  plan.items.push_back({box, -1, false, false});
}

// Pilasters (0.3-0.4 m wide, 0.1-0.25 m proud of the wall) where partitions meet a corridor
// wall, on the corridor side: in half the plans, and always in a plan without hall pillars.
void placePilasters(OfficePlan& plan, int corridor_wall_px, Rng& rng) {
  const bool has_pillars = std::any_of(plan.items.begin(), plan.items.end(),
                                       [](const OfficeItem& item) { return item.pillar; });
  if (!rng.chance(0.5) && has_pillars) return;
  const int width = px(rng.steps(0.3, 0.4, 0.05));
  const int depth = corridor_wall_px / 2 + px(rng.steps(0.1, 0.25, 0.05)) + 1;
  for (const PxBox& c : plan.corridors) {
    for (const OfficeRoom& room : plan.rooms) {
      const PxBox& r = room.lines;
      const bool along_x = c.y1 == r.y0 || c.y0 == r.y1;
      const bool along_y = c.x1 == r.x0 || c.x0 == r.x1;
      if (along_x && r.x0 < c.x1 && c.x0 < r.x1) {
        const int line = c.y1 == r.y0 ? r.y0 : r.y1;
        for (int corner : {r.x0, r.x1}) {
          if (corner > c.x0 && corner < c.x1) {
            addPilaster(plan, pilasterBox(true, line, corner, width, depth, line == c.y0));
          }
        }
      } else if (along_y && r.y0 < c.y1 && c.y0 < r.y1) {
        const int line = c.x1 == r.x0 ? r.x0 : r.x1;
        for (int corner : {r.y0, r.y1}) {
          if (corner > c.y0 && corner < c.y1) {
            addPilaster(plan, pilasterBox(false, line, corner, width, depth, line == c.x0));
          }
        }
      }
    }
  }
}

}  // namespace

void furnish(OfficePlan& plan, Rng& rng) {
  for (int room = 0; room < static_cast<int>(plan.rooms.size()); ++room) {
    if (plan.rooms[room].kind == RoomKind::kRoom) furnishRoom(plan, room, rng);
  }
  placePilasters(plan, plan.corridor_wall_px, rng);
}

}  // namespace marblebot::mapgen
