// Random office floor plans from a seed (marblebot-mapgen office).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "grid_map.h"

namespace marblebot::mapgen {

struct OfficeOptions {
  std::uint64_t seed = 1;
  std::optional<std::pair<double, double>> size_m;  // (width, height); random 30-80 x 20-50
  // Share (0-1) of the rooms' interior wall sides made of glass (issue #19); 0: no glass, the
  // plan and its files exactly as without the option.
  double glass_share = 0.0;
};

// What a plan holds, for the summary line.
struct OfficeStats {
  double width_m = 0.0;
  double height_m = 0.0;
  int corridors = 0;
  int rooms = 0;         // reachable, furnished rooms
  int cores = 0;         // solid service cores
  bool notched = false;  // a corner left out of the footprint
  int doors = 0;
  int pillars = 0;    // free-standing, in halls
  int pilasters = 0;  // on corridor walls
  int furniture = 0;
  int draws = 0;        // layouts drawn until one passed the reachability check
  int glass_walls = 0;  // room wall sides made of glass
  int glass_px = 0;     // their pixels
};

// The plain plan (free 254, wall 0, 0.05 m/px, origin 0) with a start pose of >= 0.6 m
// clearance. Every room is reachable by the robot (clearance kRobotClearance_m), checked by a
// flood fill; a draw that fails is repaired (furniture removed) or drawn again. Nullopt, with
// `error` set, only when no draw succeeds.
std::optional<GridMap> generateOffice(const OfficeOptions& options, std::string& error,
                                      OfficeStats* stats = nullptr);

}  // namespace marblebot::mapgen
