// A raster map as marblebot-mapgen reads and writes it outside the committed maps: an 8-bit
// grey image on the ROS map_server conventions (row 0 is the top, origin is the world pose of
// the lower-left pixel corner) plus a start pose. Reading and writing the PNG + YAML pair.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "map_spec.h"

namespace marblebot::mapgen {

// Pixel classes as written (map_server with the default thresholds: free p < 0.196, wall
// p > 0.65, unknown between).
constexpr unsigned char kFreePixel = 254;
constexpr unsigned char kWallPixel = 0;
constexpr unsigned char kUnknownPixel = 205;
constexpr double kOccupiedThresh = 0.65;
constexpr double kFreeThresh = 0.196;

struct GridMap {
  cv::Mat image;               // CV_8UC1 grey values
  double resolution_m = 0.05;  // m per pixel
  Point origin;                // m, world position of the lower-left pixel corner
  std::optional<Pose> start;   // world pose
  // Glass walls (issue #19): CV_8UC1 of the image's size, 255 where a wall pixel is glass, else
  // 0; empty: the map has none (no glass image is written).
  cv::Mat glass;
};

// Shortest fixed-point text with at most 5 decimals and at least one ("0.05", "27.5", "0.0"),
// so the YAML text never depends on locale or printf's %g choices.
std::string formatNumber(double value);

// The map_server YAML text for `map` whose image file is `image_name`, with
// `glass_image: glass_name` when glass_name is not empty.
std::string gridMapYaml(const GridMap& map, const std::string& image_name,
                        const std::string& glass_name = {});

// Writes DIR/NAME.png (maximum zlib compression, deterministic) and DIR/NAME.yaml, and with
// glass DIR/NAME_glass.png (glass 0, everything else 255: marblebot's loader reads a grey value
// below 128 as glass) named by the YAML's glass_image. Returns an error message, empty on
// success.
std::string writeGridMap(const GridMap& map, const std::filesystem::path& dir,
                         const std::string& name);

// Reads a map_server YAML (image, resolution, origin, negate, occupied_thresh, free_thresh,
// mode, start) or a bare image (0.05 m/px, origin 0, default thresholds) and classifies every
// pixel into kFreePixel / kWallPixel / kUnknownPixel. Throws std::runtime_error with one line
// naming the file and the problem.
GridMap readPlan(const std::filesystem::path& path);

// World pose of a pixel's centre, and the pixel containing a world point (may be outside).
Point pixelCentre(const GridMap& map, int col, int row);
cv::Point pixelAt(const GridMap& map, const Point& world);

}  // namespace marblebot::mapgen
