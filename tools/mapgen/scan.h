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
// Navigability is kept: bumps only where the plan's passage is >= 0.8 m wide (so it keeps
// >= 0.6 m), specks only with a free lane of >= 0.7 m beside them, gaps only through walls
// with free space on both sides and too short (<= 0.15 m) for the robot; then a flood fill on
// the robot's clearance checks that every place the robot reached in the plan is still
// reached, and removes bumps and specks around any region that was cut off.
struct ScanStats {
  int bump_px = 0;      // pixels of ragged bumps
  int gaps = 0;         // gaps through thin walls
  int specks = 0;       // clutter specks
  int reverted_px = 0;  // bump and speck pixels removed again to keep a region reachable
};
GridMap renderScan(const GridMap& plan, std::uint64_t seed, ScanStats* stats = nullptr);

}  // namespace marblebot::mapgen
