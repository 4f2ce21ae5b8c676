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

// Per padded column: the row of the nearest wall square in that column, for every cell (-1 if
// the column has none). Row-major sweeps down and up, one "last wall row" per column.
std::vector<std::int32_t> nearestWallRows(const PaddedGrid& g) {
  const std::size_t w = g.width;
  std::vector<std::int32_t> row(g.wall.size(), -1), last(w, -1);
  for (int y = 0; y < g.height; ++y)
    for (std::size_t x = 0; x < w; ++x) {
      if (g.wall[y * w + x]) last[x] = y;
      row[y * w + x] = last[x];
    }
  std::fill(last.begin(), last.end(), -1);
  for (int y = g.height - 1; y >= 0; --y)
    for (std::size_t x = 0; x < w; ++x) {
      const std::size_t i = y * w + x;
      if (g.wall[i]) last[x] = y;
      if (last[x] >= 0 && (row[i] < 0 || last[x] - y < y - row[i])) row[i] = last[x];
    }
  return row;
}

// Squared gap (cells^2) between a centre and a square `cells` apart along one axis,
// max(0, |d| - 1/2)^2: 0 in the square itself.
double gapSquared(int cells) {
  if (cells == 0) return 0.0;
  const double gap = std::abs(cells) - 0.5;
  return gap * gap;
}

// Lower envelope of the parabolas (t - c)^2 + value[c] over the positions c with a finite
// value (Felzenszwalb & Huttenlocher's 1D transform), evaluated half a cell between the
// positions: at[j] = min over c of (j - 1/2 - c)^2 + value[c], j = 0 .. n, and the c giving it.
void envelopeAtHalves(const std::vector<double>& value, std::vector<double>& at,
                      std::vector<int>& arg, std::vector<int>& v, std::vector<double>& z) {
  const int n = static_cast<int>(value.size());
  auto crossing = [&](int p, int q) {  // where the parabolas of p and q cross
    return ((value[q] + double(q) * q) - (value[p] + double(p) * p)) / (2.0 * (q - p));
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
  at.assign(n + 1, kInfinity);
  arg.assign(n + 1, -1);
  std::size_t k = 0;
  for (int j = 0; j <= n && !v.empty(); ++j) {
    const double t = j - 0.5;
    while (k + 1 < v.size() && z[k + 1] < t) ++k;
    const double d = t - v[k];
    at[j] = d * d + value[v[k]];
    arg[j] = v[k];
  }
}

// Per row: the exact squared distance (cells^2) from each centre to the union of wall squares:
// min over the row's columns c of max(0, |x - c| - 1/2)^2 + (column c's vertical gap)^2, which
// is the column's own gap or the envelope half a cell to the left or right of x. Writes the
// distance (m) and the nearest square (padded index) of the grid's own cells.
void rowPass(const PaddedGrid& g, const std::vector<std::int32_t>& column_row, double resolution,
             std::vector<float>& distance_m, std::vector<std::int32_t>& feature) {
  const int cols = g.width - 2;
  std::vector<double> line(g.width), half;
  std::vector<int> arg, v;
  std::vector<double> z;
  for (int y = 1; y + 1 < g.height; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * g.width;
    for (int x = 0; x < g.width; ++x)
      line[x] = column_row[row + x] < 0 ? kInfinity : gapSquared(y - column_row[row + x]);
    envelopeAtHalves(line, half, arg, v, z);
    for (int x = 1; x + 1 < g.width; ++x) {
      double best = line[x];
      int col = x;
      if (half[x] < best) best = half[x], col = arg[x];              // x - 1/2: walls left
      if (half[x + 1] < best) best = half[x + 1], col = arg[x + 1];  // x + 1/2: walls right
      const std::size_t out = static_cast<std::size_t>(y - 1) * cols + (x - 1);
      distance_m[out] = static_cast<float>(std::sqrt(best) * resolution);
      feature[out] = static_cast<std::int32_t>(column_row[row + col] * g.width + col);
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
    // The ring of wall around the padded grid gives every row and column a wall square.
    const PaddedGrid padded(grid);
    rowPass(padded, nearestWallRows(padded), data->resolution_m, data->distance_m, data->feature);
    data->max_distance_m = *std::max_element(data->distance_m.begin(), data->distance_m.end());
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
