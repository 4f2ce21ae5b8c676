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
};

// The plain plan (free 254, wall 0, 0.05 m/px, origin 0) with a start pose of >= 0.6 m
// clearance. Every room is reachable by the robot (clearance kRobotClearance_m), checked by a
// flood fill; a draw that fails is repaired (furniture removed) or drawn again. Nullopt, with
// `error` set, only when no draw succeeds.
std::optional<GridMap> generateOffice(const OfficeOptions& options, std::string& error);

}  // namespace marblebot::mapgen
