// Plain data describing one generated map. All coordinates are world metres (x east, y north,
// origin at the lower-left corner of the image); the conversion to pixels happens in render.cpp
// only.
#pragma once

#include <string>
#include <vector>

namespace marblebot::mapgen {

constexpr double kResolution = 0.05;    // m per pixel, every map
constexpr double kWallThickness = 0.2;  // m (4 px)
constexpr double kDoorWidth = 1.8;      // m: robot diameter 0.5 m plus generous margin

struct Point {
  double x = 0.0;  // m
  double y = 0.0;  // m
};

// Axis-aligned rectangle in metres, x0 < x1 and y0 < y1.
struct Box {
  double x0 = 0.0;
  double y0 = 0.0;
  double x1 = 0.0;
  double y1 = 0.0;
};

struct Pose {
  double x = 0.0;      // m
  double y = 0.0;      // m
  double theta = 0.0;  // rad, counter-clockwise from +x
};

// A rectangular room given by the centre lines of its walls; its outline is drawn as walls of
// kWallThickness centred on those lines, so neighbouring rooms share one wall.
struct Room {
  std::string name;
  Box walls;
};

// A straight axis-aligned wall along its centre line, kWallThickness thick. The drawn wall
// extends half a thickness past both end points, so walls meeting at a corner close it.
struct Wall {
  Point from;
  Point to;
};

// A gap cut into a wall. `vertical_wall` tells which way the wall runs: a door in a wall that
// runs along y (a west/east wall) has vertical_wall = true.
struct Door {
  Point centre;  // on the wall's centre line
  bool vertical_wall = true;
  double width = kDoorWidth;  // m
};

// A room corner cut off by a diagonal wall: the triangle (corner, corner + (leg_x, 0),
// corner + (0, leg_y)) is filled solid. Legs are signed so they point into the room; the
// diagonal's angle to the x axis is atan(|leg_y| / |leg_x|).
struct Chamfer {
  Point corner;
  double leg_x = 0.0;  // m
  double leg_y = 0.0;  // m
};

struct RoundPillar {
  Point centre;
  double radius = 0.0;  // m
};

struct MapSpec {
  std::string name;         // relative path without extension, e.g. "fixtures/maze"
  double width = 0.0;       // m, image width
  double height = 0.0;      // m, image height
  Pose start;               // a free pose with >= 0.6 m clearance
  std::vector<Box> solids;  // filled areas with exact bounds (service cores, courtyards)
  std::vector<Room> rooms;
  std::vector<Wall> walls;
  std::vector<Door> doors;
  std::vector<Chamfer> chamfers;
  std::vector<Box> blocks;  // free-standing obstacles: square pillars, tables
  std::vector<RoundPillar> round_pillars;
};

// Door in a wall that runs along y at x = wall_x, centred at y = centre_y.
inline Door doorInVerticalWall(double wall_x, double centre_y, double width = kDoorWidth) {
  return Door{{wall_x, centre_y}, true, width};
}

// Door in a wall that runs along x at y = wall_y, centred at x = centre_x.
inline Door doorInHorizontalWall(double wall_y, double centre_x, double width = kDoorWidth) {
  return Door{{centre_x, wall_y}, false, width};
}

// Square pillar (or any square block) of side `side` m centred at (x, y).
inline Box squareBlock(double x, double y, double side) {
  return Box{x - side / 2, y - side / 2, x + side / 2, y + side / 2};
}

// A solid area bounded by wall centre lines: grown by half a wall so it is flush with the
// walls' faces, like a room whose inside is all wall.
inline Box solidBetweenWalls(double x0, double y0, double x1, double y1) {
  const double half = kWallThickness / 2;
  return Box{x0 - half, y0 - half, x1 + half, y1 + half};
}

}  // namespace marblebot::mapgen
