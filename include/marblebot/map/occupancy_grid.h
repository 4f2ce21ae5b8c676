#pragma once
// Occupancy grid on the ROS map_server conventions: the image's row 0 is the top of the map
// (largest y); `origin` is the world pose of the lower-left corner of the lower-left pixel;
// each cell is `resolution` metres square. Cells are indexed (col, row) with row 0 at the top,
// exactly as in the image, so a grid prints like its PNG.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "marblebot/core/pose.h"

namespace marblebot {

enum class CellState : std::uint8_t { kFree = 0, kOccupied = 1, kUnknown = 2 };

struct CellIndex {
  int col = 0;
  int row = 0;
  bool operator==(const CellIndex&) const = default;
};

class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  /// A grid of `cols` x `rows` cells, all `fill`. resolution in m per cell, origin in world m.
  OccupancyGrid(int cols, int rows, double resolution_m, Point2 origin,
                CellState fill = CellState::kFree);

  int cols() const { return cols_; }
  int rows() const { return rows_; }
  double resolution() const { return resolution_; }
  Point2 origin() const { return origin_; }
  double widthMetres() const { return cols_ * resolution_; }
  double heightMetres() const { return rows_ * resolution_; }

  bool contains(CellIndex c) const { return c.col >= 0 && c.row >= 0 && c.col < cols_ && c.row < rows_; }
  CellState at(CellIndex c) const { return cells_[index(c)]; }
  void set(CellIndex c, CellState s) { cells_[index(c)] = s; }
  /// Free means known free; unknown counts as not free everywhere in marblebot.
  bool isFree(CellIndex c) const { return contains(c) && at(c) == CellState::kFree; }

  /// World point (m) -> the cell containing it (may be outside the grid: check contains()).
  CellIndex worldToCell(Point2 p) const;
  /// Centre of a cell in world metres.
  Point2 cellCentre(CellIndex c) const;
  /// World point -> continuous cell coordinates: (col + 0.5, row + 0.5) is a cell's centre.
  void worldToContinuous(Point2 p, double& col, double& row) const;

  int freeCellCount() const;
  const std::vector<CellState>& cells() const { return cells_; }

 private:
  std::size_t index(CellIndex c) const { return static_cast<std::size_t>(c.row) * cols_ + c.col; }
  int cols_ = 0;
  int rows_ = 0;
  double resolution_ = 0.05;
  Point2 origin_{};
  std::vector<CellState> cells_;
};

/// A map as loaded: the grid plus what its YAML said.
struct LoadedMap {
  OccupancyGrid grid;
  std::string source_path;          ///< the YAML or PNG given
  std::string image_path;           ///< the image actually read
  std::optional<Pose2> start_pose;  ///< YAML `start: [x, y, theta]`, if present
};

struct MapLoadOptions {
  double resolution_m = 0.05;  ///< for a bare PNG
  bool negate = false;         ///< for a bare PNG
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
};

/// Loads a ROS map_server YAML (image, resolution, origin, negate, occupied_thresh, free_thresh,
/// optional mode and start) or a bare image (PNG, PGM, ...). Grayscale, RGB, RGBA (alpha 0 is
/// unknown) and 16-bit images load. Occupancy p = (255 - v) / 255 (v / 255 with negate);
/// p > occupied_thresh is occupied, p < free_thresh is free, anything between is unknown.
/// Throws InputError naming the file and what is wrong.
LoadedMap loadMap(const std::string& path, const MapLoadOptions& options = {});

/// Writes the grid as an 8-bit PNG (free 254, occupied 0, unknown 205) and, if yaml_path is
/// not empty, a map_server YAML beside it.
void saveMap(const OccupancyGrid& grid, const std::string& png_path, const std::string& yaml_path,
             const std::optional<Pose2>& start_pose = std::nullopt);

}  // namespace marblebot
