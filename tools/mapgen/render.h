// Rasterises a MapSpec into an 8-bit ROS map_server image (free 254, wall 0).
#pragma once

#include <opencv2/core.hpp>

#include "map_spec.h"

namespace marblebot::mapgen {

constexpr unsigned char kFreeValue = 254;  // map_server: p = (255 - v) / 255 = 0.004 -> free
constexpr unsigned char kWallValue = 0;    // p = 1.0 -> occupied

// Draws, in this order: free floor, closed outer wall at the image border, solids, room
// outlines, walls, doors (cut back to free), chamfers, blocks, round pillars.
cv::Mat renderMap(const MapSpec& spec);

}  // namespace marblebot::mapgen
