// decomposeRooms: hand-built grids with a known number of cells, coverage on every committed
// map checked by an independent line-of-sight test (castRayOnGrid from each node to each free
// cell's centre, targets found by the test's own flood fill), reachability of every node by
// the test's own flood fill of the clearance space, and bad input.
#include "marblebot/rooms/decomposition.h"

#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <string>
#include <vector>

#include "marblebot/core/error.h"
#include "marblebot/map/raster.h"

namespace marblebot {
namespace {

std::string mapPath(const std::string& name) {
  return std::string(MARBLEBOT_SOURCE_DIR) + "/maps/" + name;
}

/// 4-connected flood fill from `seeds` over cells where `pass` holds.
template <class Pass>
std::vector<std::uint8_t> floodFill(const OccupancyGrid& g, const std::vector<CellIndex>& seeds,
                                    Pass pass) {
  std::vector<std::uint8_t> in(static_cast<std::size_t>(g.cols()) * g.rows(), 0);
  std::deque<CellIndex> queue;
  for (CellIndex s : seeds)
    if (g.contains(s) && pass(s) && !in[s.row * g.cols() + s.col])
      in[s.row * g.cols() + s.col] = 1, queue.push_back(s);
  while (!queue.empty()) {
    const CellIndex c = queue.front();
    queue.pop_front();
    const CellIndex next[] = {
        {c.col + 1, c.row}, {c.col - 1, c.row}, {c.col, c.row + 1}, {c.col, c.row - 1}};
    for (CellIndex n : next)
      if (g.contains(n) && !in[n.row * g.cols() + n.col] && pass(n))
        in[n.row * g.cols() + n.col] = 1, queue.push_back(n);
  }
  return in;
}

struct CoverageCheck {
  int targets = 0;
  int covered = 0;
  double fraction() const { return targets ? static_cast<double>(covered) / targets : 0.0; }
};

/// Free cells connected (4-neighbours, raw grid) to a node; covered when some node within
/// range has a clear ray to the cell's centre. `stride` samples every stride-th cell.
CoverageCheck independentCoverage(const OccupancyGrid& g, const RoomDecomposition& rooms,
                                  double range_m, int stride) {
  std::vector<CellIndex> seeds;
  for (const RoomNode& n : rooms.nodes) seeds.push_back(g.worldToCell(n.position));
  const auto target = floodFill(g, seeds, [&](CellIndex c) { return g.isFree(c); });
  CoverageCheck check;
  for (int r = 0; r < g.rows(); r += stride)
    for (int c = 0; c < g.cols(); c += stride) {
      if (!target[r * g.cols() + c]) continue;
      ++check.targets;
      const Point2 p = g.cellCentre({c, r});
      for (const RoomNode& n : rooms.nodes) {
        const double d = std::hypot(p.x - n.position.x, p.y - n.position.y);
        if (d > range_m) continue;
        const auto hit =
            castRayOnGrid(g, n.position, std::atan2(p.y - n.position.y, p.x - n.position.x), d);
        if (!hit || *hit >= d) {
          ++check.covered;
          break;
        }
      }
    }
  return check;
}

struct MapCase {
  std::string file;
  int stride;
};

class CoverageOnMaps : public ::testing::TestWithParam<MapCase> {};

TEST_P(CoverageOnMaps, CoversReachableFreeSpaceAndNodesAreReachable) {
  const LoadedMap map = loadMap(mapPath(GetParam().file));
  const DistanceField field(map.grid);
  RoomsOptions options;
  ASSERT_TRUE(map.start_pose);
  const Point2 start{map.start_pose->x, map.start_pose->y};
  const RoomDecomposition rooms = decomposeRooms(map.grid, field, options, start);
  ASSERT_FALSE(rooms.nodes.empty());

  const CoverageCheck check =
      independentCoverage(map.grid, rooms, options.coverage_range_m, GetParam().stride);
  RecordProperty("coverage", std::to_string(check.fraction()));
  std::cout << GetParam().file << ": " << rooms.cells.size() << " cells, " << rooms.nodes.size()
            << " nodes, independent coverage " << check.covered << "/" << check.targets << " = "
            << check.fraction() << " (module says " << rooms.coverage.fraction() << ")\n";
  EXPECT_GE(check.fraction(), 0.995);

  // Every node keeps the clearance and lies in the start's component of the clearance space.
  const auto reach = floodFill(map.grid, {map.grid.worldToCell(start)},
                               [&](CellIndex c) { return field.at(c) >= options.clearance(); });
  for (const RoomNode& n : rooms.nodes) {
    EXPECT_GE(field.atWorld(n.position), options.clearance()) << "node " << n.id;
    const CellIndex c = map.grid.worldToCell(n.position);
    EXPECT_TRUE(reach[c.row * map.grid.cols() + c.col]) << "node " << n.id << " unreachable";
  }
  // No two nodes of cell centres closer than the merge distance.
  for (const RoomNode& a : rooms.nodes)
    for (const RoomNode& b : rooms.nodes) {
      if (a.id >= b.id || a.kind != NodeKind::kCellCentre || b.kind != NodeKind::kCellCentre)
        continue;
      EXPECT_GE(std::hypot(a.position.x - b.position.x, a.position.y - b.position.y),
                options.node_merge_distance_m);
    }
}

INSTANTIATE_TEST_SUITE_P(
    Maps, CoverageOnMaps,
    ::testing::Values(MapCase{"bigworld.yaml", 2}, MapCase{"smallworld.yaml", 1},
                      MapCase{"fixtures/empty_box.yaml", 1}, MapCase{"fixtures/corridor.yaml", 1},
                      MapCase{"fixtures/l_room.yaml", 1}, MapCase{"fixtures/maze.yaml", 1},
                      MapCase{"fixtures/dead_end.yaml", 1}),
    [](const auto& info) {
      std::string name = info.param.file.substr(info.param.file.find_last_of('/') + 1);
      return name.substr(0, name.find('.'));
    });

/// A 10 x 6 m box (0.1 m cells) with a 2 x 2 m pillar in the middle.
OccupancyGrid boxWithPillar() {
  OccupancyGrid g(100, 60, 0.1, {0, 0});
  for (int r = 0; r < 60; ++r)
    for (int c = 0; c < 100; ++c) {
      const bool border = r == 0 || c == 0 || r == 59 || c == 99;
      const bool pillar = c >= 40 && c < 60 && r >= 20 && r < 40;
      if (border || pillar) g.set({c, r}, CellState::kOccupied);
    }
  return g;
}

TEST(Decomposition, BoxWithPillarGivesFourCellsCoveringEveryFreeCellOnce) {
  const OccupancyGrid g = boxWithPillar();
  const DistanceField field(g);
  const RoomDecomposition rooms = decomposeRooms(g, field, {});
  // Sweep by hand: left of the pillar, above it, below it, right of it.
  ASSERT_EQ(rooms.cells.size(), 4u);
  double area = 0;
  for (const RoomCell& c : rooms.cells) area += c.area_m2;
  EXPECT_NEAR(area, g.freeCellCount() * 0.01, 1e-9);
  for (int r = 0; r < g.rows(); ++r)
    for (int c = 0; c < g.cols(); ++c)
      EXPECT_EQ(rooms.cell_label[r * g.cols() + c] >= 0, g.isFree({c, r}));
  EXPECT_EQ(rooms.status, RoomsStatus::kOk);
  // The four cells touch in a ring: left-above, left-below, above-right, below-right.
  int adjacent = 0;
  for (const RoomEdge& e : rooms.edges) adjacent += e.kind == EdgeKind::kAdjacentCells;
  EXPECT_GE(adjacent, 4);
}

TEST(Decomposition, DiagonalWallDoesNotShredTheRoom) {
  // A 8 x 8 m room cut by a 45-degree wall from corner to corner: two triangles, each one cell.
  OccupancyGrid g(80, 80, 0.1, {0, 0});
  for (int r = 0; r < 80; ++r)
    for (int c = 0; c < 80; ++c)
      if (r == 0 || c == 0 || r == 79 || c == 79 || std::abs(r - c) <= 1)
        g.set({c, r}, CellState::kOccupied);
  const DistanceField field(g);
  const RoomDecomposition rooms = decomposeRooms(g, field, {});
  EXPECT_LE(rooms.cells.size(), 2u);
  EXPECT_EQ(rooms.coverage.islands, 1);  // the other triangle
}

TEST(Decomposition, SpecksAreCleaned) {
  OccupancyGrid g = boxWithPillar();
  g.set({20, 10}, CellState::kOccupied);  // a one-cell speck of dirt in the free space
  const DistanceField field(g);
  EXPECT_EQ(decomposeRooms(g, field, {}).cells.size(), 4u);
}

TEST(Decomposition, IslandsAreReportedAsPartial) {
  OccupancyGrid g = boxWithPillar();
  for (int r = 0; r < 60; ++r) g.set({70, r}, CellState::kOccupied);  // a wall cutting off x > 7
  const DistanceField field(g);
  const RoomDecomposition rooms = decomposeRooms(g, field, {}, Point2{1.0, 3.0});
  EXPECT_EQ(rooms.status, RoomsStatus::kPartial);
  EXPECT_EQ(rooms.coverage.islands, 1);
  EXPECT_EQ(rooms.coverage.unreachable_free_cells, 58 * 28);
  EXPECT_NE(rooms.message.find("island"), std::string::npos);
  for (const RoomNode& n : rooms.nodes) EXPECT_LT(n.position.x, 7.0);
}

TEST(Decomposition, BadInputIsAClearError) {
  const OccupancyGrid walls(40, 40, 0.1, {0, 0}, CellState::kOccupied);
  const DistanceField walls_field(walls);
  EXPECT_THROW(decomposeRooms(walls, walls_field, {}), InputError);
  OccupancyGrid narrow(40, 40, 0.1, {0, 0}, CellState::kOccupied);
  for (int c = 1; c < 39; ++c) narrow.set({c, 20}, CellState::kFree);  // 0.1 m wide slot
  const DistanceField narrow_field(narrow);
  EXPECT_THROW(decomposeRooms(narrow, narrow_field, {}), InputError);
  const OccupancyGrid g = boxWithPillar();
  const DistanceField field(g);
  EXPECT_THROW(decomposeRooms(g, field, {}, Point2{5.0, 3.0}), InputError);   // in the pillar
  EXPECT_THROW(decomposeRooms(g, field, {}, Point2{50.0, 3.0}), InputError);  // off the map
  RoomsOptions bad;
  bad.coverage_range_m = -1;
  EXPECT_THROW(decomposeRooms(g, field, bad), InputError);
}

}  // namespace
}  // namespace marblebot
