// Renders any plan like a lidar SLAM scan of it (marblebot-mapgen scan, office --scan).
#pragma once

#include <cstdint>

#include "grid_map.h"

namespace marblebot::mapgen {

// The plan (classified free / wall / unknown) as a scan would map it, at the plan's resolution:
//  - a margin of unknown (1-3 m per side) and a SLAM-like origin: the start pose sits near the
//    world origin, so the map's origin is negative;
//  - wall faces ragged by a pixel or two (bumps out of the face, recesses into thick walls);
//  - small gaps (1-3 px long) through thin walls that have free space on both sides;
//  - wall interiors more than 1-3 px behind a face unknown (what the scan did not see), so
//    everything outside the outer walls is unknown; free pockets the start cannot see too;
//  - clutter specks (1-3 px) near walls and in open floor;
//  - grey levels in walls (still occupied) and a grey halo in the unknown behind them.
// Navigability is kept: bumps and specks only go where the plan's free width is >= 1 m
// (specks: 1.2 m near walls, 2 m in the open), so no passage narrower than that (doors,
// furniture gaps) is touched and wider ones lose at most 0.2 m; then a flood fill on the
// robot's clearance checks that every place the robot reached in the plan is still reached,
// and removes artifacts around any region that was cut off.
GridMap renderScan(const GridMap& plan, std::uint64_t seed);

}  // namespace marblebot::mapgen
