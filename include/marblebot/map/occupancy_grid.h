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

  bool contains(CellIndex c) const {
    return c.col >= 0 && c.row >= 0 && c.col < cols_ && c.row < rows_;
  }
  CellState at(CellIndex c) const { return cells_[index(c)]; }
  void set(CellIndex c, CellState s) { cells_[index(c)] = s; }
  /// Free means known free; unknown counts as not free everywhere in marblebot.
  bool isFree(CellIndex c) const { return contains(c) && at(c) == CellState::kFree; }

  /// World point (m) -> the cell containing it (may be outside the grid: check contains()).
  /// A cell covers [x0, x0 + resolution) x [y0, y0 + resolution) in world metres, so the origin
  /// is in the lower-left cell and a point on a cell line belongs to the cell right of / above it.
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

/// Glass (issue #19): the cells of a map that are glass walls, which stop a body but give a
/// lidar no echo. Indexed like the map's grid (col, row, row 0 at the top); a mask without
/// cells (the default) means no glass. Glass cells are not free in the map's grid, so the
/// robot knows the wall is there; only the simulator reads the mask (it is ground truth of the
/// world's material, not something the robot's map says).
class GlassMask {
 public:
  GlassMask() = default;
  /// A mask of `cols` x `rows` cells, none glass.
  GlassMask(int cols, int rows);

  int cols() const { return cols_; }
  int rows() const { return rows_; }
  /// True when no cell is glass (also for the default, empty mask).
  bool empty() const { return glass_cells_ == 0; }
  int glassCellCount() const { return glass_cells_; }
  /// False outside the mask.
  bool isGlass(CellIndex c) const {
    return c.col >= 0 && c.row >= 0 && c.col < cols_ && c.row < rows_ && cells_[index(c)] != 0;
  }
  void setGlass(CellIndex c);

 private:
  std::size_t index(CellIndex c) const { return static_cast<std::size_t>(c.row) * cols_ + c.col; }
  int cols_ = 0;
  int rows_ = 0;
  int glass_cells_ = 0;
  std::vector<std::uint8_t> cells_;
};

/// The grid as a lidar sees it through glass: every glass cell of `glass` set free (a mask of
/// another size than the grid is an assertion). An empty mask gives the grid unchanged.
OccupancyGrid withoutGlass(const OccupancyGrid& grid, const GlassMask& glass);

/// A map as loaded: the grid plus what its YAML said.
struct LoadedMap {
  OccupancyGrid grid;
  std::string source_path;          ///< the YAML or PNG given
  std::string image_path;           ///< the image actually read
  std::optional<Pose2> start_pose;  ///< YAML `start: [x, y, theta]`, if present
  /// YAML `glass_image` (issue #19): the glass cells, each not free in `grid`; empty without
  /// the key (and for a bare image).
  GlassMask glass;
  std::string glass_image_path;  ///< the glass image actually read; empty without one
};

/// The geometry a map may have (issue #17): wider than any real floor plan, small enough that
/// the world, its distance field and its likelihood fields fit in memory and that Box2D, which
/// computes in float, keeps millimetres: a float near 12 km has steps of 1 mm.
struct MapLimits {
  static constexpr double kMinResolutionM = 0.005;  ///< m per pixel
  static constexpr double kMaxResolutionM = 1.0;
  static constexpr double kMaxOriginM = 1e4;     ///< |origin x|, |origin y|
  static constexpr double kMaxExtentM = 2000.0;  ///< width and height of the map
  static constexpr double kMaxCells = 100e6;     ///< width x height in pixels
};

struct MapLoadOptions {
  double resolution_m = 0.05;  ///< for a bare PNG
  bool negate = false;         ///< for a bare PNG
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
};

/// Loads a ROS map_server YAML or a bare image (PNG, PGM, ...); a path ending in .yaml/.yml
/// (any case) is read as YAML, anything else as an image.
///
/// YAML keys: image (relative to the YAML's folder unless absolute), resolution (m per pixel,
/// in [0.005, 1]), origin [x, y, yaw] (m, rad; |x|, |y| <= 1e4; only yaw 0 is supported) are
/// required; the map may be at most 2 km a side and 100 million pixels (MapLimits);
/// negate (0/1 or a boolean), occupied_thresh and free_thresh (in [0, 1], free < occupied)
/// default to `options`; mode is trinary, scale or raw, all read as trinary (marblebot only
/// needs free / occupied / unknown); start [x, y, theta] (m, rad) and glass_image are
/// marblebot's own keys. Any other key is an error. A bare image uses the options' resolution,
/// negate and thresholds and origin (0, 0), and has no glass.
///
/// glass_image (issue #19, optional): a second image of exactly the map image's size, resolved
/// like `image`, that marks glass walls. A pixel is glass when it is dark: its grey value
/// (read as the map's pixels are: the mean of the colour channels, 16-bit scaled by /257) is
/// below 128 and it is not transparent (alpha 0). negate and the thresholds do not apply to it.
/// Glass is a wall of the map: a glass cell the map image shows free is occupied in the grid (so
/// a glass wall may be drawn in the glass image alone, as a scan that did not see it would leave
/// the map); unknown and occupied cells stay as they are (both count as walls).
/// saveMap does not write glass.
///
/// Pixels: 8-bit grey, 16-bit grey (scaled to 0..255 by /257), BGR (mean of the three
/// channels, like map_server), grey + alpha and BGRA (mean of the colour; alpha 0 is unknown).
/// Occupancy p = (255 - v) / 255 (v / 255 with negate); p > occupied_thresh is occupied,
/// p < free_thresh is free, anything between is unknown. So with the default thresholds
/// 254 is free, 0 is occupied and 205 unknown.
///
/// Throws InputError with one line naming the file and what is wrong (missing, unreadable,
/// truncated or damaged image, YAML syntax error with its line, missing / unknown / wrong-typed
/// key, out-of-range value, a glass image missing, damaged or of another size than the map's).
/// An all-occupied map loads: checking room for the robot is not the loader's job.
LoadedMap loadMap(const std::string& path, const MapLoadOptions& options = {});

/// Writes the grid as an 8-bit grey PNG (free 254, occupied 0, unknown 205) and, if yaml_path
/// is not empty, a map_server YAML (image named relative to the YAML's folder, trinary, the
/// default thresholds, and `start` if given), so loadMap reads back the same grid.
/// Throws InputError naming the file when it cannot be written.
void saveMap(const OccupancyGrid& grid, const std::string& png_path, const std::string& yaml_path,
             const std::optional<Pose2>& start_pose = std::nullopt);

}  // namespace marblebot
