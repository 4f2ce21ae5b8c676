#include "marblebot/map/distance_field.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "grid_frame.h"
#include "marblebot/core/error.h"

namespace marblebot {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The grid with one ring of wall around it (the outside is wall), in padded coordinates
// (col + 1, row + 1); a wall square is identified by its padded index row * width + col.
struct PaddedGrid {
  int width = 0, height = 0;
  std::vector<std::uint8_t> wall;
  explicit PaddedGrid(const OccupancyGrid& grid) : width(grid.cols() + 2), height(grid.rows() + 2) {
    wall.assign(static_cast<std::size_t>(width) * height, 1);
    for (int row = 0; row < grid.rows(); ++row)
      for (int col = 0; col < grid.cols(); ++col)
        wall[static_cast<std::size_t>(row + 1) * width + col + 1] = !grid.isFree({col, row});
  }
};

// Per padded row: the squared horizontal gap (cells^2) from each cell centre to the nearest
// wall square of that row, max(0, |dx| - 1/2)^2, and that square's column (-1 if none).
void rowGaps(const PaddedGrid& g, std::vector<double>& gap2, std::vector<std::int32_t>& col) {
  gap2.assign(g.wall.size(), kInfinity);
  col.assign(g.wall.size(), -1);
  for (int y = 0; y < g.height; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * g.width;
    int last = -1;
    for (int x = 0; x < g.width; ++x) {
      if (g.wall[row + x]) last = x;
      if (last >= 0) col[row + x] = last;
    }
    last = -1;
    for (int x = g.width - 1; x >= 0; --x) {
      if (g.wall[row + x]) last = x;
      if (last >= 0 && (col[row + x] < 0 || last - x < x - col[row + x])) col[row + x] = last;
    }
    for (int x = 0; x < g.width; ++x) {
      if (col[row + x] < 0) continue;
      const int dx = std::abs(x - col[row + x]);
      const double gap = dx == 0 ? 0.0 : dx - 0.5;
      gap2[row + x] = gap * gap;
    }
  }
}

// Lower envelope of the parabolas (y - (r + shift))^2 + value[r] over the rows r with a
// finite value, evaluated at every integer y (Felzenszwalb & Huttenlocher's 1D transform):
// out[y] and the row of the parabola that gives it.
void lowerEnvelope(const std::vector<double>& value, double shift, std::vector<double>& out,
                   std::vector<int>& arg, std::vector<int>& v, std::vector<double>& z) {
  const int n = static_cast<int>(value.size());
  // Where the parabolas of rows p and q cross.
  auto crossing = [&](int p, int q) {
    const double pp = p + shift, pq = q + shift;
    return ((value[q] + pq * pq) - (value[p] + pp * pp)) / (2.0 * (pq - pp));
  };
  v.clear();
  z.clear();
  for (int q = 0; q < n; ++q) {
    if (!std::isfinite(value[q])) continue;
    double s = -kInfinity;
    while (!v.empty()) {
      s = crossing(v.back(), q);
      if (s > z.back()) break;
      v.pop_back();
      z.pop_back();
      s = -kInfinity;
    }
    v.push_back(q);
    z.push_back(s);
  }
  out.assign(n, kInfinity);
  arg.assign(n, -1);
  std::size_t k = 0;
  for (int y = 0; y < n && !v.empty(); ++y) {
    while (k + 1 < v.size() && z[k + 1] < y) ++k;
    const double d = y - (v[k] + shift);
    out[y] = d * d + value[v[k]];
    arg[y] = v[k];
  }
}

// Per column: the exact squared distance (cells^2) from each centre to the union of wall
// squares, min(own row's gap, the envelopes of the rows' parabolas shifted half a cell up and
// down), and the nearest square (padded index).
void columnPass(const PaddedGrid& g, const std::vector<double>& gap2,
                const std::vector<std::int32_t>& row_col, std::vector<double>& dist2,
                std::vector<std::int32_t>& feature) {
  dist2.assign(g.wall.size(), kInfinity);
  feature.assign(g.wall.size(), -1);
  std::vector<double> column(g.height), below, above;
  std::vector<int> arg_below, arg_above, v;
  std::vector<double> z;
  for (int x = 0; x < g.width; ++x) {
    for (int y = 0; y < g.height; ++y) column[y] = gap2[static_cast<std::size_t>(y) * g.width + x];
    lowerEnvelope(column, 0.5, below, arg_below, v, z);   // walls in rows above (smaller y)
    lowerEnvelope(column, -0.5, above, arg_above, v, z);  // walls in rows below (larger y)
    for (int y = 0; y < g.height; ++y) {
      double best = column[y];
      int row = y;
      if (below[y] < best) best = below[y], row = arg_below[y];
      if (above[y] < best) best = above[y], row = arg_above[y];
      const std::size_t i = static_cast<std::size_t>(y) * g.width + x;
      dist2[i] = best;
      if (std::isfinite(best))
        feature[i] = static_cast<std::int32_t>(
            row * g.width + row_col[static_cast<std::size_t>(row) * g.width + x]);
    }
  }
}

}  // namespace

DistanceField::DistanceField(const OccupancyGrid& grid) {
  auto data = std::make_shared<Data>();
  data->cols = grid.cols();
  data->rows = grid.rows();
  data->resolution_m = grid.resolution();
  data->origin = grid.origin();
  const std::size_t cells = static_cast<std::size_t>(data->cols) * data->rows;
  data->distance_m.assign(cells, 0.0F);
  data->feature.assign(cells, -1);
  if (cells > 0) {
    const PaddedGrid padded(grid);
    std::vector<double> gap2, dist2;
    std::vector<std::int32_t> row_col, feature;
    rowGaps(padded, gap2, row_col);
    columnPass(padded, gap2, row_col, dist2, feature);
    float max_distance = 0.0F;
    for (int row = 0; row < data->rows; ++row)
      for (int col = 0; col < data->cols; ++col) {
        const std::size_t in = static_cast<std::size_t>(row + 1) * padded.width + col + 1;
        const std::size_t out = static_cast<std::size_t>(row) * data->cols + col;
        MB_ASSERT(std::isfinite(dist2[in]), "distance field: no wall found (the ring is one)");
        data->distance_m[out] = static_cast<float>(std::sqrt(dist2[in]) * data->resolution_m);
        data->feature[out] = feature[in];
        max_distance = std::max(max_distance, data->distance_m[out]);
      }
    data->max_distance_m = max_distance;
  }
  data_ = std::move(data);
}

double DistanceField::at(CellIndex c) const {
  if (!data_ || c.col < 0 || c.row < 0 || c.col >= data_->cols || c.row >= data_->rows) return 0.0;
  return data_->distance_m[static_cast<std::size_t>(c.row) * data_->cols + c.col];
}

double DistanceField::atWorld(Point2 p) const {
  if (!data_) return 0.0;
  const Data& d = *data_;
  const map_detail::GridFrame frame{d.resolution_m, d.origin, d.rows};
  const CellIndex cell = frame.toCell(p);
  if (at(cell) <= 0.0) return 0.0;  // inside a wall, or outside the grid
  double col = 0.0, row = 0.0;
  frame.toContinuous(p, col, row);  // in cells; the padded square (c, r) spans [c-1, c] x [r-1, r]
  const int width = d.cols + 2;
  double best2 = kInfinity;
  auto consider = [&](int padded_col, int padded_row) {
    const double dx = std::max(0.0, std::abs(col - (padded_col - 0.5)) - 0.5);
    const double dy = std::max(0.0, std::abs(row - (padded_row - 0.5)) - 0.5);
    best2 = std::min(best2, dx * dx + dy * dy);
  };
  // The centres around p: the 6 x 6 block whose middle 2 x 2 surround it.
  const int c0 = static_cast<int>(std::floor(col - 0.5)),
            r0 = static_cast<int>(std::floor(row - 0.5));
  for (int r = r0 - 2; r <= r0 + 3; ++r)
    for (int c = c0 - 2; c <= c0 + 3; ++c) {
      if (c < 0 || r < 0 || c >= d.cols || r >= d.rows) continue;
      const std::int32_t f = d.feature[static_cast<std::size_t>(r) * d.cols + c];
      consider(f % width, f / width);
    }
  // Wall squares next to p's cell (and the grid's outside, as the ring).
  for (int r = cell.row - 1; r <= cell.row + 1; ++r)
    for (int c = cell.col - 1; c <= cell.col + 1; ++c)
      if (c < 0 || r < 0 || c >= d.cols || r >= d.rows || at({c, r}) <= 0.0) consider(c + 1, r + 1);
  return std::sqrt(best2) * d.resolution_m;
}

}  // namespace marblebot
