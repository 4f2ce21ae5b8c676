#include "maps.h"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>

namespace marblebot::mapgen {
namespace {

// Just below pi, so a loader that checks theta in (-pi, pi] accepts the value as written.
constexpr double kFacingWest = 3.14159;

// Interior of a map whose only walls are the outer frame.
constexpr double kBorder = kWallThickness;

// ---------------------------------------------------------------------------------------------
// bigworld: an office floor. Wall centre lines on a metre grid. A main corridor runs west-east
// at y 26..29 into the entrance hall at the east end; a second corridor runs south from it at
// x 40..43; a dead-end stub leaves the main corridor northwards at x 40..43. Service cores and
// an inner courtyard are solid.

std::vector<Room> bigWorldRooms() {
  return {
      // South-west block.
      {"lecture_hall", {0, 0, 15, 12}},  // reachable only through the seminar room
      {"seminar", {15, 0, 28, 12}},
      {"lab", {15, 12, 28, 26}},
      {"library", {0, 12, 15, 26}},
      {"workshop", {28, 0, 40, 14}},
      {"office_a", {28, 21, 32, 26}},
      {"office_b", {32, 21, 36, 26}},
      // South-east block.
      {"cafeteria", {43, 0, 58, 12}},
      {"kitchen", {58, 0, 69, 12}},  // reachable only through the cafeteria
      {"gym", {43, 12, 58, 26}},
      {"meeting", {58, 12, 69, 26}},
      {"archive", {69, 0, 84, 20}},
      {"entrance_hall", {69, 20, 84, 35}},
      // North.
      {"conference", {0, 29, 14, 41}},
      {"reading_room", {0, 41, 14, 56}},  // reachable only through the conference room
      {"computer_lab", {14, 29, 27, 42}},
      {"studio", {27, 29, 40, 42}},
      {"open_plan", {43, 29, 69, 42}},
      {"gallery", {69, 35, 84, 56}},
  };
}

std::vector<Box> bigWorldSolids() {
  return {
      solidBetweenWalls(28, 14, 40, 21),  // stairs and lifts
      solidBetweenWalls(36, 21, 40, 26),  // toilets
      solidBetweenWalls(40, 36, 43, 42),  // closes the dead-end stub
      solidBetweenWalls(14, 42, 69, 56),  // courtyard (outside the building)
  };
}

std::vector<Door> bigWorldDoors() {
  constexpr double kCorridorOpening = 2.8;  // m: the corridor's full free width
  constexpr double kOfficeDoor = 1.6;       // m
  constexpr double kWideDoor = 2.0;         // m
  return {
      doorInVerticalWall(15, 6),                       // lecture hall - seminar
      doorInHorizontalWall(12, 21.5),                  // seminar - lab
      doorInVerticalWall(28, 6),                       // seminar - workshop
      doorInHorizontalWall(26, 21.5),                  // lab - corridor
      doorInHorizontalWall(26, 7.5),                   // library - corridor
      doorInVerticalWall(15, 19),                      // library - lab
      doorInHorizontalWall(26, 30, kOfficeDoor),       // office_a - corridor
      doorInHorizontalWall(26, 34, kOfficeDoor),       // office_b - corridor
      doorInVerticalWall(40, 7),                       // workshop - south corridor
      doorInVerticalWall(43, 6),                       // cafeteria - south corridor
      doorInVerticalWall(58, 4),                       // cafeteria - kitchen
      doorInVerticalWall(43, 19),                      // gym - south corridor
      doorInHorizontalWall(26, 50.5),                  // gym - corridor
      doorInHorizontalWall(26, 63.5),                  // meeting - corridor
      doorInHorizontalWall(20, 76.5, kWideDoor),       // archive - entrance hall
      doorInVerticalWall(69, 27.5, kCorridorOpening),  // corridor - entrance hall
      doorInHorizontalWall(35, 76.5, kWideDoor),       // entrance hall - gallery
      doorInVerticalWall(69, 32),                      // entrance hall - open plan
      doorInHorizontalWall(29, 7),                     // conference - corridor
      doorInHorizontalWall(41, 7),                     // conference - reading room
      doorInHorizontalWall(29, 20.5),                  // computer lab - corridor
      doorInHorizontalWall(29, 33.5),                  // studio - corridor
      doorInVerticalWall(27, 35.5),                    // computer lab - studio
      doorInHorizontalWall(29, 50),                    // open plan - corridor (west)
      doorInHorizontalWall(29, 62),                    // open plan - corridor (east)
  };
}

std::vector<Chamfer> bigWorldChamfers() {
  const double tan30 = std::tan(std::numbers::pi / 6);
  return {
      {{15, 12}, -4, -4},          // lecture hall north-east corner, 45 degrees
      {{58, 12}, -4, -4 * tan30},  // cafeteria north-east corner, 30 degrees
  };
}

std::vector<Box> bigWorldBlocks() {
  return {
      Box{6.5, 5.5, 8.5, 6.5},       // lecture hall: lectern table, 2 x 1 m
      Box{45.5, 2.5, 47.5, 3.5},     // cafeteria tables, 2 x 1 m
      Box{45.5, 8.5, 47.5, 9.5},     //
      squareBlock(5, 19, 0.6),       // library pillars
      squareBlock(10, 19, 0.6),      //
      squareBlock(50.5, 19, 1.0),    // gym: equipment block
      squareBlock(49.5, 35.5, 0.6),  // open plan pillars
      squareBlock(56, 35.5, 0.6),    //
      squareBlock(62.5, 35.5, 0.6),  //
  };
}

std::vector<RoundPillar> bigWorldRoundPillars() {
  return {
      {{50.5, 6}, 0.5},     // cafeteria
      {{79, 31}, 0.6},      // entrance hall
      {{76.5, 45.5}, 1.0},  // gallery: round plinth, 2 m across
  };
}

// ---------------------------------------------------------------------------------------------
// Maze: a perfect maze (one path between any two cells, so every cell is reachable and there
// are dead ends) carved by a depth-first walk with a fixed-seed local generator.

constexpr int kMazeCells = 6;         // per side
constexpr double kMazePassage = 2.0;  // m, free width of a passage
constexpr double kMazePitch = kMazePassage + kWallThickness;

// xorshift32: tiny, portable, and the same sequence on every platform.
class XorShift32 {
 public:
  explicit XorShift32(std::uint32_t seed) : state_(seed) {}
  std::uint32_t next() {
    state_ ^= state_ << 13;
    state_ ^= state_ >> 17;
    state_ ^= state_ << 5;
    return state_;
  }

 private:
  std::uint32_t state_;
};

struct MazeCell {
  bool visited = false;
  bool open_east = false;
  bool open_north = false;
};

using MazeGrid = std::vector<std::vector<MazeCell>>;  // [column][row], row 0 at the south

std::vector<std::pair<int, int>> unvisitedNeighbours(const MazeGrid& grid, int i, int j) {
  std::vector<std::pair<int, int>> out;
  const std::pair<int, int> steps[] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (const auto& [di, dj] : steps) {
    const int ni = i + di;
    const int nj = j + dj;
    if (ni >= 0 && nj >= 0 && ni < kMazeCells && nj < kMazeCells && !grid[ni][nj].visited) {
      out.emplace_back(ni, nj);
    }
  }
  return out;
}

void openBetween(MazeGrid& grid, int i, int j, int ni, int nj) {
  if (ni == i + 1) grid[i][j].open_east = true;
  if (ni == i - 1) grid[ni][nj].open_east = true;
  if (nj == j + 1) grid[i][j].open_north = true;
  if (nj == j - 1) grid[ni][nj].open_north = true;
}

MazeGrid carveMaze(std::uint32_t seed) {
  MazeGrid grid(kMazeCells, std::vector<MazeCell>(kMazeCells));
  XorShift32 rng(seed);
  std::vector<std::pair<int, int>> stack{{0, 0}};
  grid[0][0].visited = true;
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    const auto options = unvisitedNeighbours(grid, i, j);
    if (options.empty()) {
      stack.pop_back();
      continue;
    }
    const auto [ni, nj] = options[rng.next() % options.size()];
    openBetween(grid, i, j, ni, nj);
    grid[ni][nj].visited = true;
    stack.emplace_back(ni, nj);
  }
  return grid;
}

// Centre line of the k-th grid line of walls (k = 0 and k = kMazeCells are the outer wall).
double mazeLine(int k) {
  return kWallThickness / 2 + kMazePitch * k;
}

std::vector<Wall> mazeWalls(const MazeGrid& grid) {
  std::vector<Wall> walls;
  for (int i = 0; i < kMazeCells; ++i) {
    for (int j = 0; j < kMazeCells; ++j) {
      if (i + 1 < kMazeCells && !grid[i][j].open_east) {
        walls.push_back({{mazeLine(i + 1), mazeLine(j)}, {mazeLine(i + 1), mazeLine(j + 1)}});
      }
      if (j + 1 < kMazeCells && !grid[i][j].open_north) {
        walls.push_back({{mazeLine(i), mazeLine(j + 1)}, {mazeLine(i + 1), mazeLine(j + 1)}});
      }
    }
  }
  return walls;
}

}  // namespace

MapSpec bigWorld() {
  MapSpec spec;
  spec.name = "bigworld";
  spec.width = 84;
  spec.height = 56;
  spec.start = {75.0, 27.5, kFacingWest};  // entrance hall, facing the main corridor
  spec.solids = bigWorldSolids();
  spec.rooms = bigWorldRooms();
  spec.doors = bigWorldDoors();
  spec.chamfers = bigWorldChamfers();
  spec.blocks = bigWorldBlocks();
  spec.round_pillars = bigWorldRoundPillars();
  return spec;
}

MapSpec smallWorld() {
  MapSpec spec;
  spec.name = "smallworld";
  spec.width = 20;
  spec.height = 15;
  spec.start = {2.5, 7.5, 0.0};  // west end of the corridor, facing east
  // A corridor at y 6..9 (2.8 m free) between two rows of offices opens into a hall.
  spec.rooms = {
      {"office_sw", {0, 0, 7, 6}},   {"office_se", {7, 0, 13, 6}}, {"office_nw", {0, 9, 6, 15}},
      {"office_ne", {6, 9, 13, 15}}, {"hall", {13, 0, 20, 15}},
  };
  spec.doors = {
      doorInHorizontalWall(6, 3.5),      // office_sw - corridor
      doorInHorizontalWall(6, 10),       // office_se - corridor
      doorInHorizontalWall(9, 3),        // office_nw - corridor
      doorInHorizontalWall(9, 9.5),      // office_ne - corridor
      doorInVerticalWall(6, 12),         // office_nw - office_ne
      doorInVerticalWall(13, 7.5, 2.8),  // corridor - hall, the corridor's full width
      doorInVerticalWall(13, 3),         // office_se - hall
  };
  spec.blocks = {squareBlock(16.5, 11, 0.6)};  // hall pillar
  return spec;
}

MapSpec emptyBoxFixture() {
  MapSpec spec;
  spec.name = "fixtures/empty_box";
  spec.width = 10;
  spec.height = 8;
  spec.start = {5.0, 4.0, 0.0};
  return spec;
}

MapSpec corridorFixture() {
  // Corridor 20 x 2.5 m free, closed at the west end, open into a 5 x 5 m room at the east.
  constexpr double kLength = 20.0;
  constexpr double kWidth = 2.5;
  constexpr double kRoom = 5.0;
  MapSpec spec;
  spec.name = "fixtures/corridor";
  spec.width = kBorder + kLength + kRoom + kBorder;
  spec.height = kBorder + kRoom + kBorder;
  const double corridor_y0 = (spec.height - kWidth) / 2;
  const double corridor_y1 = corridor_y0 + kWidth;
  const double corridor_x1 = kBorder + kLength;
  spec.solids = {Box{0, 0, corridor_x1, corridor_y0},
                 Box{0, corridor_y1, corridor_x1, spec.height}};
  spec.start = {2.0, spec.height / 2, 0.0};  // near the dead end, facing the room
  return spec;
}

MapSpec lRoomFixture() {
  // Arms 12 x 4 m (along x, south) and 4 x 10 m (along y, west), free sizes.
  constexpr double kLong = 12.0;
  constexpr double kShortArm = 10.0;
  constexpr double kArmWidth = 4.0;
  MapSpec spec;
  spec.name = "fixtures/l_room";
  spec.width = kBorder + kLong + kBorder;
  spec.height = kBorder + kShortArm + kBorder;
  spec.solids = {Box{kBorder + kArmWidth, kBorder + kArmWidth, spec.width, spec.height}};
  spec.start = {kBorder + kArmWidth / 2, kBorder + kArmWidth / 2, 0.0};  // in the corner square
  return spec;
}

MapSpec mazeFixture() {
  constexpr std::uint32_t kSeed = 20240611u;
  MapSpec spec;
  spec.name = "fixtures/maze";
  spec.width = kMazeCells * kMazePitch + kWallThickness;
  spec.height = spec.width;
  spec.walls = mazeWalls(carveMaze(kSeed));
  const double first_cell_centre = kWallThickness + kMazePassage / 2;
  spec.start = {first_cell_centre, first_cell_centre, 0.0};
  return spec;
}

MapSpec deadEndFixture() {
  // A 12 x 10 m room; a free-standing U of walls, open to the west, makes a cul-de-sac 2 m wide
  // and 3 m deep (free sizes) facing the start.
  constexpr double kRoomX = 12.0;
  constexpr double kRoomY = 10.0;
  constexpr double kPocketWidth = 2.0;
  constexpr double kPocketDepth = 3.0;
  constexpr double kPocketMouthX = 6.2;  // m, x of the open end
  MapSpec spec;
  spec.name = "fixtures/dead_end";
  spec.width = kBorder + kRoomX + kBorder;
  spec.height = kBorder + kRoomY + kBorder;
  const double half_t = kWallThickness / 2;
  const double mid_y = spec.height / 2;
  const double south = mid_y - kPocketWidth / 2 - half_t;  // wall centre lines
  const double north = mid_y + kPocketWidth / 2 + half_t;
  const double mouth = kPocketMouthX + half_t;
  const double back = kPocketMouthX + kPocketDepth + half_t;
  spec.walls = {
      {{mouth, south}, {back, south}},
      {{mouth, north}, {back, north}},
      {{back, south}, {back, north}},
  };
  spec.start = {2.0, mid_y, 0.0};  // facing the mouth of the U
  return spec;
}

std::vector<MapSpec> allMaps() {
  return {bigWorld(),     smallWorld(),  emptyBoxFixture(), corridorFixture(),
          lRoomFixture(), mazeFixture(), deadEndFixture()};
}

}  // namespace marblebot::mapgen
