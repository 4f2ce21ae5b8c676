#pragma once
// Pictures of the rooms module (OpenCV stays inside the module).
#include <string>
#include <vector>

#include "marblebot/map/occupancy_grid.h"
#include "marblebot/rooms/decomposition.h"
#include "marblebot/rooms/route.h"

namespace marblebot {

/// rooms.png, like the seed's figures 5 and 6: cells tinted with outlines and their diagonals,
/// uncovered free cells in red, nodes numbered in visiting order (0 = the start), the route
/// drawn along `legs` (one polyline per leg in world m: start -> first node, ...; straight
/// lines when empty), and a title line. Throws InputError when the file cannot be written.
void writeRoomsPng(const OccupancyGrid& grid, const RoomDecomposition& rooms, const Route& route,
                   Point2 start, const std::vector<std::vector<Point2>>& legs,
                   const std::string& title, int max_px, const std::string& path);

/// A simple line plot: one series per name, y against index (x = start number), with a
/// horizontal reference line at `reference_y` (e.g. 1.05). Throws InputError on write failure.
struct RatioPlotSeries {
  std::string name;
  std::vector<double> y;
};
void writeRatioPlot(const std::vector<RatioPlotSeries>& series, const std::string& title,
                    const std::string& x_label, const std::string& y_label, double reference_y,
                    const std::string& path);

}  // namespace marblebot
