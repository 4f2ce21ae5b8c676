// Camera renderer: see include/marblebot/sim/camera.h. Design for speed (issue #7 acceptance 2,
// >= 1000 frames/s at 320x240 on one core, benchmarks/vision_bench BM_RenderFrame): everything
// that depends only on the mounting is precomputed once per pixel (the ray in a yaw-free "mount"
// frame, its azimuth bin, the horizontal distances over which it is inside the wall band, its
// floor distance); a frame then costs one branch-free grid traversal per azimuth bin, one table
// select per pixel for the background (bytes written directly, no float frame), exact
// ray-sphere tests only inside the bounding boxes of marbles that can be in view, and pixel
// noise from a Gaussian quantile table (addNoise).
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "camera_geometry.h"
#include "marblebot/core/error.h"
#include "marblebot/map/raster.h"
#include "marblebot/sim/camera.h"
#include "marblebot/sim/simulator.h"

namespace marblebot {
namespace {

using Vec3 = std::array<double, 3>;

Vec3 multiply(const std::array<double, 9>& m, const Vec3& v) {
  return {m[0] * v[0] + m[1] * v[1] + m[2] * v[2], m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
          m[6] * v[0] + m[7] * v[1] + m[8] * v[2]};
}
double dot(const Vec3& a, const Vec3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// Camera -> robot rotation for a camera pitched down by `pitch` (columns: camera x = right =
// -y_robot, camera y = down, camera z = optical axis, in robot coordinates).
std::array<double, 9> mountRotation(double pitch) {
  const double c = std::cos(pitch), s = std::sin(pitch);
  // columns x_c = (0,-1,0), y_c = (-s,0,-c), z_c = (c,0,-s)
  return {0.0, -s, c, -1.0, 0.0, 0.0, 0.0, -c, -s};
}

std::array<double, 9> yawRotation(double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0};
}

std::array<double, 9> multiply(const std::array<double, 9>& a, const std::array<double, 9>& b) {
  std::array<double, 9> m{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      m[r * 3 + c] = a[r * 3] * b[c] + a[r * 3 + 1] * b[3 + c] + a[r * 3 + 2] * b[6 + c];
  return m;
}

// Plain colours (BGR): low-chroma floor and walls, a blue sky, so that a marble's colour stands
// out and Hough's cost stays bounded on every frame (DEPENDENCIES.md).
constexpr std::array<float, 3> kSky{230.f, 200.f, 160.f};
constexpr std::array<float, 3> kFloor{118.f, 122.f, 125.f};
constexpr std::array<float, 3> kWallX{175.f, 178.f, 180.f};  // faces normal to world x
constexpr std::array<float, 3> kWallY{145.f, 148.f, 150.f};  // faces normal to world y
constexpr std::uint8_t kBoardWhite = 235, kBoardBlack = 25;

// Per-pixel rays of one camera orientation, in the mount frame (world axes, yaw removed), and
// what a frame's background pass needs per pixel.
struct RayTable {
  std::vector<float> dx, dy, dz;      // unit ray in the mount frame
  std::vector<float> inv_horizontal;  // 1 / sqrt(dx^2 + dy^2) (inf when vertical)
  std::vector<std::uint16_t> bin;     // azimuth bin of the ray
  std::vector<double> bin_azimuth;    // centre azimuth of each bin (rad, mount frame)
  // The ray is inside the wall band z in [0, wall height] for horizontal distances (m) in
  // [band_near, band_far]: a wall at horizontal distance d along its bin is seen iff d lies in
  // that interval (the same test as 0 <= z(d) <= wall height, without a division per pixel).
  std::vector<float> band_near, band_far;
  std::vector<std::uint8_t> ground;  // background when no wall is seen: kFloorIndex / kSkyIndex
  std::vector<float> ground_depth;   // distance along the ray to the floor (m; +inf for sky)
  double camera_z = 0;               // optical centre height the bands were computed for (m)
};

// Palette indices of the background pass.
constexpr std::uint8_t kWallXIndex = 0, kWallYIndex = 1, kFloorIndex = 2, kSkyIndex = 3;

// First non-free cell along a horizontal ray: the Amanatides & Woo traversal of
// castRayOnGrid (src/map/raster.cpp), inlined with raw cell access and one multiplication per
// cell line (crossing lengths are recomputed from the start, not accumulated). Returns the ray
// length (m) where it enters that cell, or +inf beyond max_range_m; `face` is the cell line
// crossed last (kWallXIndex: a line of constant column, i.e. a face normal to world x).
float traceWall(const OccupancyGrid& grid, double col0, double row0, CellIndex start, double angle,
                double max_range_m, std::uint8_t& face) {
  const int cols = grid.cols(), rows = grid.rows();
  const CellState* cells = grid.cells().data();
  if (!grid.isFree(start)) {  // starting in a wall, unknown, or outside the grid
    // The face whose cell line is nearer to the start (as for a hit point).
    face = std::abs(col0 - std::round(col0)) < std::abs(row0 - std::round(row0)) ? kWallXIndex
                                                                                 : kWallYIndex;
    return 0.f;
  }
  face = kWallXIndex;
  const double rate_col = std::cos(angle) / grid.resolution();   // columns per metre
  const double rate_row = -std::sin(angle) / grid.resolution();  // rows per metre (y up)
  const double inf = std::numeric_limits<double>::infinity();
  const double inv_col = rate_col != 0.0 ? 1.0 / rate_col : inf;
  const double inv_row = rate_row != 0.0 ? 1.0 / rate_row : inf;
  const int step_col = rate_col > 0.0 ? 1 : -1, step_row = rate_row > 0.0 ? 1 : -1;
  int col = start.col, row = start.row;
  // Next cell line on each axis and the ray length there.
  int line_col = rate_col > 0.0 ? col + 1 : col, line_row = rate_row > 0.0 ? row + 1 : row;
  double t_col = rate_col != 0.0 ? (line_col - col0) * inv_col : inf;
  double t_row = rate_row != 0.0 ? (line_row - row0) * inv_row : inf;
  // Branch-free steps (selects, not jumps: the axis crossed next alternates unpredictably).
  while (true) {
    const bool across_col = t_col <= t_row;
    const double entry = across_col ? t_col : t_row;
    col += across_col ? step_col : 0;
    row += across_col ? 0 : step_row;
    line_col += across_col ? step_col : 0;
    line_row += across_col ? 0 : step_row;
    const double next_col = (line_col - col0) * inv_col, next_row = (line_row - row0) * inv_row;
    t_col = across_col ? next_col : t_col;
    t_row = across_col ? t_row : next_row;
    if (entry > max_range_m) return std::numeric_limits<float>::infinity();
    if (col < 0 || row < 0 || col >= cols || row >= rows ||
        cells[static_cast<std::size_t>(row) * cols + col] != CellState::kFree) {
      face = across_col ? kWallXIndex : kWallYIndex;
      return static_cast<float>(std::max(entry, 0.0));
    }
  }
}

// Gaussian pixel noise (issue #7, acceptance 2: the per-channel N(0, sigma) draw was the
// renderer's main cost). Inverse-transform sampling from a table: entry k holds
// round(sigma * Phi^-1((k + 0.5) / kNoiseLevels)), so a uniform 14-bit index gives a Gaussian
// quantised to 16384 equiprobable levels (exact quantiles, tails cut at +-3.84 sigma, where a
// true Gaussian has 1.2e-4 of its mass), already rounded to whole grey levels. Four indices come
// from each 64-bit draw of a xoshiro256** stream (Blackman & Vigna 2018) seeded from the
// caller's RandomStream, so frames stay deterministic for a given stream. Background colours
// are whole grey levels, so round(colour + sigma z) = colour + round(sigma z) exactly there;
// shaded marble pixels are rounded once before the noise is added (at most 1 grey level off).
constexpr int kNoiseBits = 14;
constexpr std::uint32_t kNoiseLevels = 1u << kNoiseBits;

// Standard normal quantile: Newton's method on Phi(x) = erfc(-x / sqrt 2) / 2 from x = 0 (Phi is
// concave for x > 0, so the iterates increase monotonically to the root), for p in [0.5, 1).
double normalQuantileUpper(double p) {
  double x = 0.0;
  for (int i = 0; i < 200; ++i) {
    const double cdf = 0.5 * std::erfc(-x / std::sqrt(2.0));
    const double pdf = std::exp(-0.5 * x * x) / std::sqrt(2.0 * kPi);
    const double step = (cdf - p) / pdf;
    x -= step;
    if (std::abs(step) < 1e-12) break;
  }
  return x;
}

std::vector<std::int16_t> noiseTable(double stddev) {
  std::vector<std::int16_t> table(kNoiseLevels);
  for (std::uint32_t k = kNoiseLevels / 2; k < kNoiseLevels; ++k) {
    const double z = normalQuantileUpper((k + 0.5) / kNoiseLevels);
    const auto level = static_cast<std::int16_t>(std::lround(stddev * z));
    table[k] = level;                      // upper half
    table[kNoiseLevels - 1 - k] = -level;  // mirrored: the table's mean is exactly zero
  }
  return table;
}

// xoshiro256** (Blackman & Vigna 2018), inlined for the noise pass.
class FastStream {
 public:
  explicit FastStream(RandomStream& seed) {
    for (auto& word : s_) word = seed.nextU64();
    if ((s_[0] | s_[1] | s_[2] | s_[3]) == 0) s_[0] = 1;  // the all-zero state is a fixed point
  }
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

// Adds one table draw to every byte of the frame: levels are looked up 64 at a time into a
// small buffer, then added with a clamp to [0, 255] in a loop the compiler vectorises.
void addNoise(const std::vector<std::int16_t>& table, RandomStream& seed, std::uint8_t* bytes,
              std::size_t count) {
  FastStream stream(seed);
  const std::int16_t* level = table.data();
  constexpr std::uint64_t mask = kNoiseLevels - 1;
  constexpr std::size_t kBlock = 64;
  alignas(64) std::int16_t draw[kBlock];
  for (std::size_t start = 0; start < count; start += kBlock) {
    for (std::size_t j = 0; j < kBlock; j += 4) {
      const std::uint64_t r = stream.next();
      draw[j] = level[r & mask];
      draw[j + 1] = level[(r >> 16) & mask];
      draw[j + 2] = level[(r >> 32) & mask];
      draw[j + 3] = level[(r >> 48) & mask];
    }
    std::uint8_t* block = bytes + start;
    const std::size_t m = std::min(kBlock, count - start);
    if (m == kBlock) {
      for (std::size_t j = 0; j < kBlock; ++j)
        block[j] = static_cast<std::uint8_t>(std::clamp(block[j] + draw[j], 0, 255));
    } else {
      for (std::size_t j = 0; j < m; ++j)
        block[j] = static_cast<std::uint8_t>(std::clamp(block[j] + draw[j], 0, 255));
    }
  }
}

// Marbles are drawn inside their image bounding box only (empty when u1 < u0: not drawn).
struct PixelBox {
  int u0 = 0, u1 = -1, v0 = 0, v1 = -1;
};

}  // namespace

struct CameraRenderer::Impl {
  const OccupancyGrid& grid;
  CameraConfig config;
  double marble_radius = 0.5;
  double fx = 0, fy = 0;
  camera_geometry::Distortion distortion;
  double monotone_radius = 0;
  double max_off_axis = 0;  // largest angle between a pixel's ray and the optical axis (rad)
  // Camera-frame unit rays of each pixel centre (through the inverse distortion), row-major.
  std::vector<Vec3> camera_rays;
  RayTable mount_table;  // for the configured mounting (render from a robot pose)
  std::array<double, 9> mount_rotation{};
  std::vector<std::int16_t> noise_table;  // pixel noise levels (empty when noise_stddev = 0)

  Impl(const OccupancyGrid& g, const CameraConfig& c, double radius)
      : grid(g), config(c), marble_radius(radius) {}

  void precomputeCameraRays();
  RayTable buildTable(const std::array<double, 9>& camera_to_mount, double camera_z) const;
  void renderScene(const CameraPose& camera, double yaw, const RayTable& table,
                   const std::vector<Point2>& marbles,
                   const std::optional<CheckerboardTarget>& board,
                   const std::vector<SceneObject>& objects, RandomStream* noise,
                   CameraImage& image) const;
  // The steps of renderScene.
  /// Distance along the unit ray of pixel i to the background surface drawn there (m).
  static double backgroundDepth(const RayTable& t, const std::vector<float>& wall_distance,
                                std::size_t i) {
    const float d = wall_distance[t.bin[i]];
    if (d >= t.band_near[i] && d <= t.band_far[i]) return d * t.inv_horizontal[i];
    return t.ground_depth[i];
  }
  void drawBackground(const RayTable& t, const std::vector<float>& wall_distance,
                      const std::vector<std::uint8_t>& wall_face, std::uint8_t* out) const;
  std::optional<PixelBox> marbleBox(const CameraPose& camera, const Point2& m) const;
  std::optional<PixelBox> sphereBox(const CameraPose& camera, const Vec3& centre,
                                    double radius) const;
  std::optional<PixelBox> objectBox(const CameraPose& camera, const SceneObject& object) const;
  void drawObjects(const CameraPose& camera, double yaw, const RayTable& t,
                   const std::vector<SceneObject>& objects, const std::vector<float>& wall_distance,
                   std::vector<float>& depth, std::uint8_t* out) const;
  void shadeMarbles(const CameraPose& camera, double yaw, const RayTable& t,
                    const std::vector<Point2>& marbles, const std::vector<PixelBox>& boxes,
                    const std::vector<float>& wall_distance, std::vector<float>& depth,
                    std::uint8_t* out) const;
  void drawCheckerboard(const CameraPose& camera, double yaw, const RayTable& t,
                        const CheckerboardTarget& board, const std::vector<float>& wall_distance,
                        std::vector<float>& depth, std::uint8_t* out) const;
  void traceWalls(const CameraPose& camera, double yaw, const RayTable& t,
                  std::vector<float>& distance, std::vector<std::uint8_t>& face) const;
  bool projectToPixel(const CameraPose& camera, const Vec3& world, double& u, double& v) const;
};

double focalLengthPx(const CameraConfig& c) {
  return c.width_px / (2.0 * std::tan(c.hfov_rad / 2.0));
}

CameraPose cameraPoseOf(const Pose2& robot, const CameraConfig& c) {
  CameraPose pose;
  const Point2 p = robot.transform({c.mount_x_m, 0.0});
  pose.position = {p.x, p.y, c.mount_height_m};
  pose.rotation = multiply(yawRotation(robot.theta), mountRotation(c.pitch_rad));
  return pose;
}

void CameraRenderer::Impl::precomputeCameraRays() {
  const int w = config.width_px, h = config.height_px;
  camera_rays.resize(static_cast<std::size_t>(w) * h);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const double xd = (u - config.cx_px) / fx, yd = (v - config.cy_px) / fy;
      double x = xd, y = yd;
      if (!camera_geometry::undistort(distortion, xd, yd, x, y) ||
          std::hypot(x, y) > monotone_radius) {
        throw InputError("camera: distortion (k1 " + std::to_string(config.k1) + ", k2 " +
                         std::to_string(config.k2) + ") is not invertible over the image: pixel (" +
                         std::to_string(u) + ", " + std::to_string(v) + ") has no ray");
      }
      const double n = std::sqrt(x * x + y * y + 1.0);
      camera_rays[static_cast<std::size_t>(v) * w + u] = {x / n, y / n, 1.0 / n};
      max_off_axis = std::max(max_off_axis, std::acos(1.0 / n));
    }
  }
}

RayTable CameraRenderer::Impl::buildTable(const std::array<double, 9>& camera_to_mount,
                                          double camera_z) const {
  RayTable t;
  t.camera_z = camera_z;
  const std::size_t n = camera_rays.size();
  t.dx.resize(n);
  t.dy.resize(n);
  t.dz.resize(n);
  t.inv_horizontal.resize(n);
  t.bin.resize(n);
  t.band_near.resize(n);
  t.band_far.resize(n);
  t.ground.resize(n);
  t.ground_depth.resize(n);
  const double wall_top = config.wall_height_m;
  std::vector<double> azimuth(n);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 r = multiply(camera_to_mount, camera_rays[i]);
    t.dx[i] = static_cast<float>(r[0]);
    t.dy[i] = static_cast<float>(r[1]);
    t.dz[i] = static_cast<float>(r[2]);
    const double horizontal = std::hypot(r[0], r[1]);
    t.inv_horizontal[i] = horizontal > 1e-9 ? static_cast<float>(1.0 / horizontal)
                                            : std::numeric_limits<float>::infinity();
    azimuth[i] = std::atan2(r[1], r[0]);
    // z(d) = camera_z + d * slope at horizontal distance d; the band 0 <= z <= wall_top.
    const double inf = std::numeric_limits<double>::infinity();
    double near = 0.0, far = inf;
    if (horizontal <= 1e-9) {
      far = -1.0;  // vertical ray: never meets a wall face
    } else {
      const double slope = r[2] / horizontal;
      if (slope < 0.0) {
        near = std::max(0.0, (camera_z - wall_top) / -slope);
        far = camera_z / -slope;
      } else if (slope > 0.0) {
        far = (wall_top - camera_z) / slope;
      }
      if (camera_z < 0.0 || camera_z > wall_top) {
        if (slope == 0.0) far = -1.0;
        if (slope > 0.0) near = camera_z < 0.0 ? -camera_z / slope : inf;
        if (slope < 0.0 && camera_z < 0.0) far = -1.0;
      }
    }
    t.band_near[i] = static_cast<float>(near);
    // Finite, so that "no wall along this bin" (+inf) never counts as seen.
    t.band_far[i] = static_cast<float>(std::min<double>(far, std::numeric_limits<float>::max()));
    t.ground[i] = r[2] < 0.0 ? kFloorIndex : kSkyIndex;
    t.ground_depth[i] =
        r[2] < 0.0 ? static_cast<float>(-camera_z / r[2]) : std::numeric_limits<float>::infinity();
    lo = std::min(lo, azimuth[i]);
    hi = std::max(hi, azimuth[i]);
  }
  // One bin per image column over the azimuths the image spans (a camera looking almost
  // straight up or down spans more: cap the count so a frame's traversals stay bounded).
  const double columns_per_rad = config.width_px / std::max(config.hfov_rad, 1e-3);
  const int bins =
      std::clamp(static_cast<int>(std::ceil((hi - lo) * columns_per_rad)), 1, 8 * config.width_px);
  t.bin_azimuth.resize(bins);
  const double step = (hi - lo) / bins;
  for (int b = 0; b < bins; ++b) t.bin_azimuth[b] = lo + (b + 0.5) * step;
  for (std::size_t i = 0; i < n; ++i) {
    const int b = step > 0 ? static_cast<int>((azimuth[i] - lo) / step) : 0;
    t.bin[i] = static_cast<std::uint16_t>(std::clamp(b, 0, bins - 1));
  }
  return t;
}

bool CameraRenderer::Impl::projectToPixel(const CameraPose& camera, const Vec3& world, double& u,
                                          double& v) const {
  const Vec3 rel{world[0] - camera.position[0], world[1] - camera.position[1],
                 world[2] - camera.position[2]};
  // camera coordinates = R^T rel
  const auto& m = camera.rotation;
  const double xc = m[0] * rel[0] + m[3] * rel[1] + m[6] * rel[2];
  const double yc = m[1] * rel[0] + m[4] * rel[1] + m[7] * rel[2];
  const double zc = m[2] * rel[0] + m[5] * rel[1] + m[8] * rel[2];
  if (zc <= 1e-9) return false;
  const double x = xc / zc, y = yc / zc;
  if (std::hypot(x, y) > monotone_radius) return false;
  double xd = 0, yd = 0;
  camera_geometry::distort(distortion, x, y, xd, yd);
  u = config.cx_px + fx * xd;
  v = config.cy_px + fy * yd;
  return true;
}

void CameraRenderer::Impl::traceWalls(const CameraPose& camera, double yaw, const RayTable& t,
                                      std::vector<float>& distance,
                                      std::vector<std::uint8_t>& face) const {
  const Point2 origin{camera.position[0], camera.position[1]};
  double col0 = 0, row0 = 0;
  grid.worldToContinuous(origin, col0, row0);
  const CellIndex start = grid.worldToCell(origin);
  const std::size_t bins = t.bin_azimuth.size();
  distance.resize(bins);
  face.resize(bins);
  for (std::size_t b = 0; b < bins; ++b)
    distance[b] =
        traceWall(grid, col0, row0, start, yaw + t.bin_azimuth[b], config.max_range_m, face[b]);
}

namespace {

std::array<std::array<std::uint8_t, 3>, 4> backgroundPalette() {
  std::array<std::array<std::uint8_t, 3>, 4> palette{};
  for (int c = 0; c < 3; ++c) {
    palette[kWallXIndex][c] = static_cast<std::uint8_t>(kWallX[c]);
    palette[kWallYIndex][c] = static_cast<std::uint8_t>(kWallY[c]);
    palette[kFloorIndex][c] = static_cast<std::uint8_t>(kFloor[c]);
    palette[kSkyIndex][c] = static_cast<std::uint8_t>(kSky[c]);
  }
  return palette;
}

// Nearest grey level, clamped to [0, 255].
std::uint8_t toByte(double value) {
  return static_cast<std::uint8_t>(std::clamp(value + 0.5, 0.0, 255.0));
}

}  // namespace

// Background: one palette colour per pixel, no division and no branch but the select.
void CameraRenderer::Impl::drawBackground(const RayTable& t,
                                          const std::vector<float>& wall_distance,
                                          const std::vector<std::uint8_t>& wall_face,
                                          std::uint8_t* out) const {
  const std::size_t n = static_cast<std::size_t>(config.width_px) * config.height_px;
  const std::array<std::array<std::uint8_t, 3>, 4> palette = backgroundPalette();
  const std::uint16_t* bin = t.bin.data();
  const float* near = t.band_near.data();
  const float* far = t.band_far.data();
  const std::uint8_t* ground = t.ground.data();
  const float* distance = wall_distance.data();
  const std::uint8_t* face = wall_face.data();
  for (std::size_t i = 0; i < n; ++i) {
    const float d = distance[bin[i]];
    const bool wall = d >= near[i] && d <= far[i];
    const std::array<std::uint8_t, 3>& c = palette[wall ? face[bin[i]] : ground[i]];
    out[3 * i] = c[0];
    out[3 * i + 1] = c[1];
    out[3 * i + 2] = c[2];
  }
}

// The image box of a marble centred above `m`: from 64 points of its limb circle with a 2 px
// margin; the whole image if any limb point does not project (behind the camera or beyond the
// distortion's monotone range); nullopt when it cannot be seen. A sphere whose cone of rays
// (half-angle asin(R / d) about its centre direction) misses the cone of all pixel rays cannot
// be seen (it would otherwise cost a whole-image box whenever part of its limb is behind the
// camera). 0.01 rad of margin.
std::optional<PixelBox> CameraRenderer::Impl::marbleBox(const CameraPose& camera,
                                                        const Point2& m) const {
  if (!std::isfinite(m.x) || !std::isfinite(m.y)) return std::nullopt;
  return sphereBox(camera, {m.x, m.y, marble_radius}, marble_radius);
}

// The image box of any sphere (marbles and spherical scene objects): as marbleBox.
std::optional<PixelBox> CameraRenderer::Impl::sphereBox(const CameraPose& camera,
                                                        const Vec3& centre, double radius) const {
  const int w = config.width_px, h = config.height_px;
  const Vec3 oc{centre[0] - camera.position[0], centre[1] - camera.position[1],
                centre[2] - camera.position[2]};
  const double dist2 = dot(oc, oc);
  if (dist2 <= radius * radius * 1.0001) return std::nullopt;  // camera inside the marble
  const Vec3 axis{camera.rotation[2], camera.rotation[5], camera.rotation[8]};
  const double off_axis = std::acos(std::clamp(dot(oc, axis) / std::sqrt(dist2), -1.0, 1.0));
  if (off_axis - std::asin(radius / std::sqrt(dist2)) > max_off_axis + 0.01) return std::nullopt;
  PixelBox box{0, w - 1, 0, h - 1};
  const double dist = std::sqrt(dist2);
  const Vec3 a{oc[0] / dist, oc[1] / dist, oc[2] / dist};
  Vec3 e1 = std::abs(a[2]) < 0.9 ? Vec3{-a[1], a[0], 0.0} : Vec3{1.0, 0.0, 0.0};
  const double ne1 = std::sqrt(dot(e1, e1));
  e1 = {e1[0] / ne1, e1[1] / ne1, e1[2] / ne1};
  const Vec3 e2{a[1] * e1[2] - a[2] * e1[1], a[2] * e1[0] - a[0] * e1[2],
                a[0] * e1[1] - a[1] * e1[0]};
  // Limb circle: centre at c - a R^2/d, radius R sqrt(1 - R^2/d^2).
  const double back = radius * radius / dist;
  const double limb_r = radius * std::sqrt(1.0 - radius * radius / dist2);
  double umin = 1e30, umax = -1e30, vmin = 1e30, vmax = -1e30;
  for (int j = 0; j < 64; ++j) {
    const double phi = 2.0 * kPi * j / 64.0;
    const double cp = std::cos(phi) * limb_r, sp = std::sin(phi) * limb_r;
    const Vec3 p{centre[0] - a[0] * back + cp * e1[0] + sp * e2[0],
                 centre[1] - a[1] * back + cp * e1[1] + sp * e2[1],
                 centre[2] - a[2] * back + cp * e1[2] + sp * e2[2]};
    double u = 0, v = 0;
    if (!projectToPixel(camera, p, u, v)) return box;
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    vmin = std::min(vmin, v);
    vmax = std::max(vmax, v);
  }
  if (umax < -2 || vmax < -2 || umin > w + 1 || vmin > h + 1) return std::nullopt;
  box.u0 = std::max(0, static_cast<int>(std::floor(umin)) - 2);
  box.u1 = std::min(w - 1, static_cast<int>(std::ceil(umax)) + 2);
  box.v0 = std::max(0, static_cast<int>(std::floor(vmin)) - 2);
  box.v1 = std::min(h - 1, static_cast<int>(std::ceil(vmax)) + 2);
  return box;
}

// Lambert-shaded spheres, exact ray-sphere intersection inside each marble's box. Everything
// is in the yaw-free mount frame (the table's rays as they are; marble offsets and the light
// rotated by -yaw once), so a pixel costs one dot product when its ray misses and one square
// root when it hits.
void CameraRenderer::Impl::shadeMarbles(const CameraPose& camera, double yaw, const RayTable& t,
                                        const std::vector<Point2>& marbles,
                                        const std::vector<PixelBox>& boxes,
                                        const std::vector<float>& wall_distance,
                                        std::vector<float>& depth, std::uint8_t* out) const {
  const int w = config.width_px;
  const double radius = marble_radius;
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  const Vec3 light = [] {
    const double l = std::sqrt(0.3 * 0.3 + 0.2 * 0.2 + 1.0);
    return Vec3{0.3 / l, 0.2 / l, 1.0 / l};
  }();
  auto toMount = [&](const Vec3& v) -> Vec3 {
    return {cy * v[0] + sy * v[1], -sy * v[0] + cy * v[1], v[2]};
  };
  const Vec3 light_m = toMount(light);
  const double inv_radius = 1.0 / radius;
  const float* rdx = t.dx.data();
  const float* rdy = t.dy.data();
  const float* rdz = t.dz.data();
  for (std::size_t k = 0; k < marbles.size(); ++k) {
    const PixelBox& box = boxes[k];
    if (box.u1 < box.u0) continue;
    const Vec3 oc = toMount({marbles[k].x - camera.position[0], marbles[k].y - camera.position[1],
                             radius - camera.position[2]});
    const double c_sphere = dot(oc, oc) - radius * radius;
    const double oc_light = dot(oc, light_m);
    for (int v = box.v0; v <= box.v1; ++v) {
      for (int u = box.u0; u <= box.u1; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * w + u;
        const double dx = rdx[i], dy = rdy[i], dz = rdz[i];
        const double b = dx * oc[0] + dy * oc[1] + dz * oc[2];
        const double disc = b * b - c_sphere;
        if (disc < 0.0 || b <= 0.0) continue;
        const double hit = b - std::sqrt(disc);
        if (!(hit > 0.0) || hit >= depth[i] || hit >= backgroundDepth(t, wall_distance, i))
          continue;
        depth[i] = static_cast<float>(hit);
        // normal = (d hit - oc) / R, so normal . light = (hit d . light - oc . light) / R.
        const double lambert =
            (hit * (dx * light_m[0] + dy * light_m[1] + dz * light_m[2]) - oc_light) * inv_radius;
        const double shade = 0.45 + 0.55 * std::max(0.0, lambert);
        out[3 * i] = toByte(config.marble_b * shade);
        out[3 * i + 1] = toByte(config.marble_g * shade);
        out[3 * i + 2] = toByte(config.marble_r * shade);
      }
    }
  }
}

// The image box of a box or cylinder: its bounding sphere's cone first (nothing when outside
// every pixel's ray, as sphereBox), then 9 points along each of the 12 edges of its upright
// bounding box (so that the distortion's bending of the edges between corners stays inside),
// with a 2 px margin; the whole image when a point does not project (behind the camera).
std::optional<PixelBox> CameraRenderer::Impl::objectBox(const CameraPose& camera,
                                                        const SceneObject& object) const {
  if (object.kind == SceneObject::Kind::kSphere)
    return sphereBox(camera, {object.position.x, object.position.y, object.radius_m},
                     object.radius_m);
  const bool box = object.kind == SceneObject::Kind::kBox;
  const double half_x = box ? 0.5 * object.width_m : object.radius_m;
  const double half_y = box ? 0.5 * object.depth_m : object.radius_m;
  const double height = object.height_m;
  const double bound = std::sqrt(half_x * half_x + half_y * half_y + 0.25 * height * height);
  const Vec3 centre{object.position.x, object.position.y, 0.5 * height};
  const Vec3 oc{centre[0] - camera.position[0], centre[1] - camera.position[1],
                centre[2] - camera.position[2]};
  const double dist = std::sqrt(dot(oc, oc));
  const int w = config.width_px, h = config.height_px;
  const PixelBox whole{0, w - 1, 0, h - 1};
  if (dist <= bound * 1.0001) return whole;  // the camera may be near or inside it
  const Vec3 axis{camera.rotation[2], camera.rotation[5], camera.rotation[8]};
  const double off_axis = std::acos(std::clamp(dot(oc, axis) / dist, -1.0, 1.0));
  if (off_axis - std::asin(bound / dist) > max_off_axis + 0.01) return std::nullopt;
  const double yaw = box ? object.yaw_rad : 0.0;
  const double c = std::cos(yaw), s = std::sin(yaw);
  auto corner = [&](int k) -> Vec3 {  // k's bits: +x, +y, top
    const double x = (k & 1) ? half_x : -half_x, y = (k & 2) ? half_y : -half_y;
    return {object.position.x + c * x - s * y, object.position.y + s * x + c * y,
            (k & 4) ? height : 0.0};
  };
  double umin = 1e30, umax = -1e30, vmin = 1e30, vmax = -1e30;
  for (int a = 0; a < 8; ++a) {
    for (int bit = 1; bit <= 4; bit <<= 1) {
      if (a & bit) continue;  // each edge once: from the corner without the bit
      const Vec3 p0 = corner(a), p1 = corner(a | bit);
      for (int j = 0; j <= 8; ++j) {
        const double f = j / 8.0;
        const Vec3 p{p0[0] + f * (p1[0] - p0[0]), p0[1] + f * (p1[1] - p0[1]),
                     p0[2] + f * (p1[2] - p0[2])};
        double u = 0, v = 0;
        if (!projectToPixel(camera, p, u, v)) return whole;
        umin = std::min(umin, u);
        umax = std::max(umax, u);
        vmin = std::min(vmin, v);
        vmax = std::max(vmax, v);
      }
    }
  }
  if (umax < -2 || vmax < -2 || umin > w + 1 || vmin > h + 1) return std::nullopt;
  return PixelBox{std::max(0, static_cast<int>(std::floor(umin)) - 2),
                  std::min(w - 1, static_cast<int>(std::ceil(umax)) + 2),
                  std::max(0, static_cast<int>(std::floor(vmin)) - 2),
                  std::min(h - 1, static_cast<int>(std::ceil(vmax)) + 2)};
}

namespace {

// Nearest intersection of the ray origin + hit * dir (hit > 0) with a scene object, in the
// object's own frame: origin at the floor point below its centre, z up, x along its yaw.
// Returns false when the ray misses; `normal` is the outward unit normal there.
struct ObjectHit {
  double hit = 0;
  Vec3 normal{};
};

// Slab method (Kay & Kajiya 1986) on [-hx, hx] x [-hy, hy] x [0, height].
bool intersectBox(const Vec3& o, const Vec3& d, double hx, double hy, double height,
                  ObjectHit& out) {
  const double lo[3] = {-hx, -hy, 0.0}, hi[3] = {hx, hy, height};
  double near = -std::numeric_limits<double>::infinity();
  double far = std::numeric_limits<double>::infinity();
  int near_axis = -1;
  double near_sign = 0;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < lo[a] || o[a] > hi[a]) return false;
      continue;
    }
    double t0 = (lo[a] - o[a]) / d[a], t1 = (hi[a] - o[a]) / d[a];
    double sign = -1.0;  // entering through the low face
    if (t0 > t1) {
      std::swap(t0, t1);
      sign = 1.0;
    }
    if (t0 > near) {
      near = t0;
      near_axis = a;
      near_sign = sign;
    }
    far = std::min(far, t1);
  }
  if (near_axis < 0 || !(near > 0.0) || near > far) return false;  // missed, or inside
  out.hit = near;
  out.normal = {0.0, 0.0, 0.0};
  out.normal[near_axis] = near_sign;
  return true;
}

// Vertical cylinder x^2 + y^2 <= r^2, z in [0, height]: its side or its top cap.
bool intersectCylinder(const Vec3& o, const Vec3& d, double r, double height, ObjectHit& out) {
  bool found = false;
  const double a = d[0] * d[0] + d[1] * d[1];
  const double b = o[0] * d[0] + o[1] * d[1];
  const double c = o[0] * o[0] + o[1] * o[1] - r * r;
  if (c <= 0.0) return false;  // the optical centre is inside its footprint
  if (a > 0.0) {
    const double disc = b * b - a * c;
    if (disc >= 0.0) {
      const double hit = (-b - std::sqrt(disc)) / a;
      const double z = o[2] + hit * d[2];
      if (hit > 0.0 && z >= 0.0 && z <= height) {
        out.hit = hit;
        out.normal = {(o[0] + hit * d[0]) / r, (o[1] + hit * d[1]) / r, 0.0};
        found = true;
      }
    }
  }
  if (o[2] > height && d[2] < 0.0) {
    const double hit = (height - o[2]) / d[2];
    const double x = o[0] + hit * d[0], y = o[1] + hit * d[1];
    if (x * x + y * y <= r * r && (!found || hit < out.hit)) {
      out.hit = hit;
      out.normal = {0.0, 0.0, 1.0};
      found = true;
    }
  }
  return found;
}

// Sphere of radius r centred r above the origin.
bool intersectSphere(const Vec3& o, const Vec3& d, double r, ObjectHit& out) {
  const Vec3 oc{-o[0], -o[1], r - o[2]};
  const double b = dot(d, oc);
  const double disc = b * b - (dot(oc, oc) - r * r);
  if (disc < 0.0 || b <= 0.0) return false;
  const double hit = b - std::sqrt(disc);
  if (!(hit > 0.0)) return false;
  out.hit = hit;
  out.normal = {(d[0] * hit - oc[0]) / r, (d[1] * hit - oc[1]) / r, (d[2] * hit - oc[2]) / r};
  return true;
}

bool intersectObject(const SceneObject& object, const Vec3& o, const Vec3& d, ObjectHit& out) {
  switch (object.kind) {
    case SceneObject::Kind::kBox:
      return intersectBox(o, d, 0.5 * object.width_m, 0.5 * object.depth_m, object.height_m, out);
    case SceneObject::Kind::kCylinder:
      return intersectCylinder(o, d, object.radius_m, object.height_m, out);
    case SceneObject::Kind::kSphere:
      return intersectSphere(o, d, object.radius_m, out);
  }
  return false;
}

}  // namespace

// Scene objects, shaded as the marbles (the same light, 0.45 ambient + 0.55 Lambert). Each
// pixel's mount-frame ray is turned into the object's frame (a rotation about z by the
// object's yaw relative to the camera's, the origin at the object's base).
void CameraRenderer::Impl::drawObjects(const CameraPose& camera, double yaw, const RayTable& t,
                                       const std::vector<SceneObject>& objects,
                                       const std::vector<float>& wall_distance,
                                       std::vector<float>& depth, std::uint8_t* out) const {
  const int w = config.width_px;
  const double l = std::sqrt(0.3 * 0.3 + 0.2 * 0.2 + 1.0);
  const Vec3 light{0.3 / l, 0.2 / l, 1.0 / l};  // world frame, as shadeMarbles
  for (const SceneObject& object : objects) {
    if (!object.isValid()) continue;
    const std::optional<PixelBox> box = objectBox(camera, object);
    if (!box) continue;
    // World -> object frame: a rotation by -object_yaw about z, origin at the object's base.
    const double object_yaw = object.kind == SceneObject::Kind::kBox ? object.yaw_rad : 0.0;
    const double co = std::cos(object_yaw), so = std::sin(object_yaw);
    auto toObject = [&](const Vec3& v) -> Vec3 {
      return {co * v[0] + so * v[1], -so * v[0] + co * v[1], v[2]};
    };
    const Vec3 origin = toObject({camera.position[0] - object.position.x,
                                  camera.position[1] - object.position.y, camera.position[2]});
    const Vec3 light_o = toObject(light);
    // Mount -> world is a rotation by yaw; mount -> object by yaw - object_yaw.
    const double rel = yaw - object_yaw;
    const double cr = std::cos(rel), sr = std::sin(rel);
    const std::array<double, 3> albedo{static_cast<double>(object.bgr[0]),
                                       static_cast<double>(object.bgr[1]),
                                       static_cast<double>(object.bgr[2])};
    for (int v = box->v0; v <= box->v1; ++v) {
      for (int u = box->u0; u <= box->u1; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * w + u;
        const Vec3 d{cr * t.dx[i] - sr * t.dy[i], sr * t.dx[i] + cr * t.dy[i], t.dz[i]};
        ObjectHit hit;
        if (!intersectObject(object, origin, d, hit)) continue;
        if (hit.hit >= depth[i] || hit.hit >= backgroundDepth(t, wall_distance, i)) continue;
        depth[i] = static_cast<float>(hit.hit);
        const double shade = 0.45 + 0.55 * std::max(0.0, dot(hit.normal, light_o));
        for (int c = 0; c < 3; ++c) out[3 * i + c] = toByte(albedo[c] * shade);
      }
    }
  }
}

// Checkerboard: ray-plane intersection, squares by the board coordinates of the hit point.
void CameraRenderer::Impl::drawCheckerboard(const CameraPose& camera, double yaw, const RayTable& t,
                                            const CheckerboardTarget& board,
                                            const std::vector<float>& wall_distance,
                                            std::vector<float>& depth, std::uint8_t* out) const {
  const std::size_t n = static_cast<std::size_t>(config.width_px) * config.height_px;
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  auto worldRay = [&](std::size_t i) -> Vec3 {  // the table is in the yaw-free mount frame
    return {cy * t.dx[i] - sy * t.dy[i], sy * t.dx[i] + cy * t.dy[i], t.dz[i]};
  };
  const Vec3& o = board.origin;
  const Vec3& ex = board.x_axis;
  const Vec3& ey = board.y_axis;
  const Vec3 normal{ex[1] * ey[2] - ex[2] * ey[1], ex[2] * ey[0] - ex[0] * ey[2],
                    ex[0] * ey[1] - ex[1] * ey[0]};
  const Vec3 to_board{o[0] - camera.position[0], o[1] - camera.position[1],
                      o[2] - camera.position[2]};
  const double plane = dot(to_board, normal);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d = worldRay(i);
    const double denom = dot(d, normal);
    if (std::abs(denom) < 1e-12) continue;
    const double hit = plane / denom;
    if (!(hit > 0.0) || hit >= depth[i] || hit >= backgroundDepth(t, wall_distance, i)) continue;
    const Vec3 rel{d[0] * hit - to_board[0], d[1] * hit - to_board[1], d[2] * hit - to_board[2]};
    const double bx = dot(rel, ex) / board.square_m, by = dot(rel, ey) / board.square_m;
    // Squares span [-1, inner_cols] x [-1, inner_rows] (inner corners at 0 .. inner_cols - 1),
    // plus a one-square white border.
    if (bx < -2.0 || by < -2.0 || bx > board.inner_cols + 1.0 || by > board.inner_rows + 1.0)
      continue;
    depth[i] = static_cast<float>(hit);
    bool white = true;
    if (bx >= -1.0 && by >= -1.0 && bx < board.inner_cols && by < board.inner_rows) {
      const int sx = static_cast<int>(std::floor(bx)), sy2 = static_cast<int>(std::floor(by));
      white = ((sx + sy2) & 1) != 0;
    }
    const std::uint8_t g = white ? kBoardWhite : kBoardBlack;
    out[3 * i] = out[3 * i + 1] = out[3 * i + 2] = g;
  }
}

void CameraRenderer::Impl::renderScene(const CameraPose& camera, double yaw, const RayTable& t,
                                       const std::vector<Point2>& marbles,
                                       const std::optional<CheckerboardTarget>& board,
                                       const std::vector<SceneObject>& objects, RandomStream* noise,
                                       CameraImage& image) const {
  const int w = config.width_px, h = config.height_px;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  image.width = w;
  image.height = h;
  image.bgr.resize(n * 3);
  std::uint8_t* const out = image.bgr.data();

  // Walls: horizontal distance to the first non-free cell per azimuth bin, and the face hit.
  // Scratch buffers kept across frames (per thread), so a frame allocates nothing but its image.
  thread_local std::vector<float> wall_distance;
  thread_local std::vector<std::uint8_t> wall_face;
  thread_local std::vector<float> depth;  // marble / board hit distance along the unit ray (m)
  traceWalls(camera, yaw, t, wall_distance, wall_face);
  drawBackground(t, wall_distance, wall_face, out);

  // Marble depths start at +inf inside every box before any marble is drawn (overlaps); with a
  // board or scene objects, everywhere.
  std::vector<PixelBox> boxes(marbles.size());  // empty: not drawn
  depth.resize(n);
  const bool whole_depth = board.has_value() || !objects.empty();
  if (whole_depth) std::fill(depth.begin(), depth.end(), std::numeric_limits<float>::infinity());
  for (std::size_t k = 0; k < marbles.size(); ++k) {
    const std::optional<PixelBox> box = marbleBox(camera, marbles[k]);
    if (!box) continue;
    boxes[k] = *box;
    if (!whole_depth)
      for (int v = box->v0; v <= box->v1; ++v)
        std::fill(depth.begin() + static_cast<std::ptrdiff_t>(v) * w + box->u0,
                  depth.begin() + static_cast<std::ptrdiff_t>(v) * w + box->u1 + 1,
                  std::numeric_limits<float>::infinity());
  }
  shadeMarbles(camera, yaw, t, marbles, boxes, wall_distance, depth, out);
  if (board) drawCheckerboard(camera, yaw, t, *board, wall_distance, depth, out);
  if (!objects.empty()) drawObjects(camera, yaw, t, objects, wall_distance, depth, out);
  if (noise != nullptr && !noise_table.empty()) addNoise(noise_table, *noise, out, n * 3);
}

CameraRenderer::CameraRenderer(const OccupancyGrid& grid, const CameraConfig& config,
                               double marble_radius_m)
    : impl_(std::make_unique<Impl>(grid, config, marble_radius_m)) {
  if (config.width_px < 8 || config.height_px < 8 || config.width_px > 4096 ||
      config.height_px > 4096)
    throw InputError("camera: image size " + std::to_string(config.width_px) + "x" +
                     std::to_string(config.height_px) + " out of range [8, 4096]");
  if (!(config.hfov_rad > 0.0 && config.hfov_rad < 2.5))
    throw InputError("camera.hfov_rad " + std::to_string(config.hfov_rad) +
                     ": expected in (0, 2.5)");
  if (!(config.mount_height_m > 0.0 && config.mount_height_m < config.wall_height_m))
    throw InputError(
        "camera.mount_height_m " + std::to_string(config.mount_height_m) +
        ": expected in (0, camera.wall_height_m = " + std::to_string(config.wall_height_m) + ")");
  if (!(marble_radius_m > 0.0)) throw InputError("camera: marble radius must be > 0");
  impl_->fx = impl_->fy = focalLengthPx(config);
  impl_->distortion = camera_geometry::distortionOf(config);
  impl_->monotone_radius = camera_geometry::monotoneRadius(impl_->distortion);
  impl_->precomputeCameraRays();
  impl_->mount_rotation = mountRotation(config.pitch_rad);
  impl_->mount_table = impl_->buildTable(impl_->mount_rotation, config.mount_height_m);
  if (config.noise_stddev > 0.0) impl_->noise_table = noiseTable(config.noise_stddev);
}

CameraRenderer::~CameraRenderer() = default;

const CameraConfig& CameraRenderer::config() const {
  return impl_->config;
}

CameraImage CameraRenderer::render(const Pose2& robot, const std::vector<Point2>& marbles,
                                   RandomStream* noise) const {
  return render(robot, marbles, std::vector<SceneObject>{}, noise);
}

CameraImage CameraRenderer::render(const Pose2& robot, const std::vector<Marble>& marbles,
                                   RandomStream* noise) const {
  return render(robot, marbles, std::vector<SceneObject>{}, noise);
}

CameraImage CameraRenderer::renderFrom(const CameraPose& camera, const std::vector<Point2>& marbles,
                                       const std::optional<CheckerboardTarget>& board,
                                       RandomStream* noise) const {
  return renderFrom(camera, marbles, board, std::vector<SceneObject>{}, noise);
}

CameraImage CameraRenderer::render(const Pose2& robot, const std::vector<Point2>& marbles,
                                   const std::vector<SceneObject>& objects,
                                   RandomStream* noise) const {
  if (!robot.isFinite()) throw InputError("camera: robot pose is not finite");
  CameraImage image;
  impl_->renderScene(cameraPoseOf(robot, impl_->config), robot.theta, impl_->mount_table, marbles,
                     std::nullopt, objects, noise, image);
  return image;
}

CameraImage CameraRenderer::render(const Pose2& robot, const std::vector<Marble>& marbles,
                                   const std::vector<SceneObject>& objects,
                                   RandomStream* noise) const {
  std::vector<Point2> positions;
  positions.reserve(marbles.size());
  for (const Marble& m : marbles)
    if (!m.collected) positions.push_back(m.position);
  return render(robot, positions, objects, noise);
}

CameraImage CameraRenderer::renderFrom(const CameraPose& camera, const std::vector<Point2>& marbles,
                                       const std::optional<CheckerboardTarget>& board,
                                       const std::vector<SceneObject>& objects,
                                       RandomStream* noise) const {
  for (double v : camera.position)
    if (!std::isfinite(v)) throw InputError("camera: camera position is not finite");
  for (double v : camera.rotation)
    if (!std::isfinite(v)) throw InputError("camera: camera rotation is not finite");
  // Split off the yaw of the optical axis so the azimuth bins stay centred on the view.
  const Vec3 axis{camera.rotation[2], camera.rotation[5], camera.rotation[8]};
  const double yaw = std::hypot(axis[0], axis[1]) > 1e-9 ? std::atan2(axis[1], axis[0]) : 0.0;
  const std::array<double, 9> camera_to_mount = multiply(yawRotation(-yaw), camera.rotation);
  const RayTable table = impl_->buildTable(camera_to_mount, camera.position[2]);
  CameraImage image;
  impl_->renderScene(camera, yaw, table, marbles, board, objects, noise, image);
  return image;
}

SceneObject SceneObject::box(Point2 at, double width_m, double depth_m, double height_m,
                             double yaw_rad, std::array<std::uint8_t, 3> bgr) {
  SceneObject o;
  o.kind = Kind::kBox;
  o.position = at;
  o.width_m = width_m;
  o.depth_m = depth_m;
  o.height_m = height_m;
  o.yaw_rad = yaw_rad;
  o.bgr = bgr;
  return o;
}

SceneObject SceneObject::cylinder(Point2 at, double radius_m, double height_m,
                                  std::array<std::uint8_t, 3> bgr) {
  SceneObject o;
  o.kind = Kind::kCylinder;
  o.position = at;
  o.radius_m = radius_m;
  o.height_m = height_m;
  o.bgr = bgr;
  return o;
}

SceneObject SceneObject::sphere(Point2 at, double radius_m, std::array<std::uint8_t, 3> bgr) {
  SceneObject o;
  o.kind = Kind::kSphere;
  o.position = at;
  o.radius_m = radius_m;
  o.bgr = bgr;
  return o;
}

bool SceneObject::isValid() const {
  if (!std::isfinite(position.x) || !std::isfinite(position.y)) return false;
  switch (kind) {
    case Kind::kBox:
      return width_m > 0.0 && depth_m > 0.0 && height_m > 0.0 && std::isfinite(width_m) &&
             std::isfinite(depth_m) && std::isfinite(height_m) && std::isfinite(yaw_rad);
    case Kind::kCylinder:
      return radius_m > 0.0 && height_m > 0.0 && std::isfinite(radius_m) && std::isfinite(height_m);
    case Kind::kSphere:
      return radius_m > 0.0 && std::isfinite(radius_m);
  }
  return false;
}

void writeCameraImagePng(const CameraImage& image, const std::string& path) {
  if (image.width <= 0 || image.height <= 0 ||
      image.bgr.size() != static_cast<std::size_t>(image.width) * image.height * 3)
    throw InputError("camera image for " + path + " is empty or inconsistent");
  const cv::Mat mat(image.height, image.width, CV_8UC3,
                    const_cast<std::uint8_t*>(image.bgr.data()));
  bool ok = false;
  try {
    ok = cv::imwrite(path, mat);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw InputError("cannot write image " + path);
}

}  // namespace marblebot
