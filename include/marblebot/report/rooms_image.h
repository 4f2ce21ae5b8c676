#pragma once
// rooms.png: the rooms module's decomposition, nodes, coverage and route drawn on the map
// (the rooms module itself draws nothing; OpenCV stays out of this header).
#include <string>
#include <vector>

#include "marblebot/map/occupancy_grid.h"
#include "marblebot/rooms/decomposition.h"
#include "marblebot/rooms/route.h"

namespace marblebot {

/// rooms.png, like the seed's figures 5 and 6: cells tinted with outlines and their diagonals,
/// uncovered free cells in red, nodes numbered in visiting order (0 = the start), the route
/// drawn along `legs` (one polyline per leg in world m: start -> first node, ...; straight
/// lines when empty), and a title line. Throws RunError when the file cannot be written.
void writeRoomsPng(const OccupancyGrid& grid, const RoomDecomposition& rooms, const Route& route,
                   Point2 start, const std::vector<std::vector<Point2>>& legs,
                   const std::string& title, int max_px, const std::string& path);

}  // namespace marblebot
