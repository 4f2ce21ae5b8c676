// Camera renderer: see include/marblebot/sim/camera.h. Design for speed (>= 1000 frames/s at
// 320x240, benchmarks/sim_camera_bench): everything that depends only on the mounting is
// precomputed once per pixel (the ray in a yaw-free "mount" frame, its azimuth bin, its
// horizontal length and vertical component); a frame then costs one grid traversal per
// azimuth bin, a few multiplications per pixel, and exact ray-sphere tests only inside each
// marble's image bounding box.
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
constexpr float kBoardWhite = 235.f, kBoardBlack = 25.f;

// Per-pixel rays of one mounting, in the mount frame (robot frame axes, yaw removed).
struct RayTable {
  std::vector<float> dx, dy, dz;      // unit ray in the mount frame
  std::vector<float> inv_horizontal;  // 1 / sqrt(dx^2 + dy^2) (inf when vertical)
  std::vector<std::uint16_t> bin;     // azimuth bin of the ray
  std::vector<double> bin_azimuth;    // centre azimuth of each bin (rad, mount frame)
};

}  // namespace

struct CameraRenderer::Impl {
  const OccupancyGrid& grid;
  CameraConfig config;
  double marble_radius = 0.5;
  double fx = 0, fy = 0;
  camera_geometry::Distortion distortion;
  double monotone_radius = 0;
  // Camera-frame unit rays of each pixel centre (through the inverse distortion), row-major.
  std::vector<Vec3> camera_rays;
  RayTable mount_table;  // for the configured mounting (render from a robot pose)
  std::array<double, 9> mount_rotation{};

  Impl(const OccupancyGrid& g, const CameraConfig& c, double radius)
      : grid(g), config(c), marble_radius(radius) {}

  void precomputeCameraRays();
  RayTable buildTable(const std::array<double, 9>& camera_to_mount) const;
  void renderScene(const CameraPose& camera, double yaw, const RayTable& table,
                   const std::vector<Point2>& marbles,
                   const std::optional<CheckerboardTarget>& board, RandomStream* noise,
                   CameraImage& image) const;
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
    }
  }
}

RayTable CameraRenderer::Impl::buildTable(const std::array<double, 9>& camera_to_mount) const {
  RayTable t;
  const std::size_t n = camera_rays.size();
  t.dx.resize(n);
  t.dy.resize(n);
  t.dz.resize(n);
  t.inv_horizontal.resize(n);
  t.bin.resize(n);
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

void CameraRenderer::Impl::renderScene(const CameraPose& camera, double yaw, const RayTable& t,
                                       const std::vector<Point2>& marbles,
                                       const std::optional<CheckerboardTarget>& board,
                                       RandomStream* noise, CameraImage& image) const {
  const int w = config.width_px, h = config.height_px;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  image.width = w;
  image.height = h;
  image.bgr.resize(n * 3);
  // Scratch buffers kept across frames (per thread): every pixel is written below, so they
  // need no clearing, and a frame allocates and faults in no new pages.
  thread_local std::vector<float> colour, depth;
  colour.resize(n * 3);
  depth.resize(n);  // distance along the unit ray (m)

  // Walls: horizontal distance to the first non-free cell per azimuth bin, and the face hit.
  const Point2 origin{camera.position[0], camera.position[1]};
  const std::size_t bins = t.bin_azimuth.size();
  std::vector<float> wall_distance(bins);
  std::vector<std::uint8_t> wall_face(bins);
  const double res = grid.resolution();
  for (std::size_t b = 0; b < bins; ++b) {
    const double angle = yaw + t.bin_azimuth[b];
    const std::optional<double> d = castRayOnGrid(grid, origin, angle, config.max_range_m);
    wall_distance[b] = d ? static_cast<float>(*d) : std::numeric_limits<float>::infinity();
    if (d) {
      // The face crossed last is the one whose cell line the hit point lies on.
      const double hx = (origin.x + *d * std::cos(angle) - grid.origin().x) / res;
      const double hy = (origin.y + *d * std::sin(angle) - grid.origin().y) / res;
      const double ex = std::abs(hx - std::round(hx)), ey = std::abs(hy - std::round(hy));
      wall_face[b] = ex < ey ? 0 : 1;
    }
  }

  const float cam_z = static_cast<float>(camera.position[2]);
  const float wall_top = static_cast<float>(config.wall_height_m);
  for (std::size_t i = 0; i < n; ++i) {
    const float dz = t.dz[i];
    const float t_wall = wall_distance[t.bin[i]] * t.inv_horizontal[i];
    const float z_at_wall = cam_z + t_wall * dz;
    const std::array<float, 3>* c = &kSky;
    float hit = std::numeric_limits<float>::infinity();
    if (t_wall < hit && z_at_wall >= 0.f && z_at_wall <= wall_top) {
      hit = t_wall;
      c = wall_face[t.bin[i]] == 0 ? &kWallX : &kWallY;
    } else if (dz < 0.f) {
      hit = -cam_z / dz;
      c = &kFloor;
    }
    depth[i] = hit;
    colour[3 * i] = (*c)[0];
    colour[3 * i + 1] = (*c)[1];
    colour[3 * i + 2] = (*c)[2];
  }

  // World ray of pixel i (the table is in the yaw-free mount frame).
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  auto worldRay = [&](std::size_t i) -> Vec3 {
    return {cy * t.dx[i] - sy * t.dy[i], sy * t.dx[i] + cy * t.dy[i], t.dz[i]};
  };

  // Marbles: exact ray-sphere intersection inside each marble's image bounding box.
  const Vec3 light = [] {
    const double l = std::sqrt(0.3 * 0.3 + 0.2 * 0.2 + 1.0);
    return Vec3{0.3 / l, 0.2 / l, 1.0 / l};
  }();
  const double radius = marble_radius;
  for (const Point2& m : marbles) {
    if (!std::isfinite(m.x) || !std::isfinite(m.y)) continue;
    const Vec3 centre{m.x, m.y, radius};
    const Vec3 oc{centre[0] - camera.position[0], centre[1] - camera.position[1],
                  centre[2] - camera.position[2]};
    const double dist2 = dot(oc, oc);
    if (dist2 <= radius * radius * 1.0001) continue;  // camera inside the marble
    // Bounding box from 64 points of the limb circle, 2 px margin; the whole image if any limb
    // point does not project (behind the camera or beyond the distortion's monotone range).
    int u0 = 0, u1 = w - 1, v0 = 0, v1 = h - 1;
    {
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
      bool all = true;
      for (int k = 0; k < 64 && all; ++k) {
        const double phi = 2.0 * kPi * k / 64.0;
        const double cp = std::cos(phi) * limb_r, sp = std::sin(phi) * limb_r;
        const Vec3 p{centre[0] - a[0] * back + cp * e1[0] + sp * e2[0],
                     centre[1] - a[1] * back + cp * e1[1] + sp * e2[1],
                     centre[2] - a[2] * back + cp * e1[2] + sp * e2[2]};
        double u = 0, v = 0;
        if (!projectToPixel(camera, p, u, v)) {
          all = false;
          break;
        }
        umin = std::min(umin, u);
        umax = std::max(umax, u);
        vmin = std::min(vmin, v);
        vmax = std::max(vmax, v);
      }
      if (all) {
        if (umax < -2 || vmax < -2 || umin > w + 1 || vmin > h + 1) continue;
        u0 = std::max(0, static_cast<int>(std::floor(umin)) - 2);
        u1 = std::min(w - 1, static_cast<int>(std::ceil(umax)) + 2);
        v0 = std::max(0, static_cast<int>(std::floor(vmin)) - 2);
        v1 = std::min(h - 1, static_cast<int>(std::ceil(vmax)) + 2);
      }
    }
    const double c_term = dist2 - radius * radius;
    for (int v = v0; v <= v1; ++v) {
      for (int u = u0; u <= u1; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * w + u;
        const Vec3 d = worldRay(i);
        const double b = dot(d, oc);
        const double disc = b * b - c_term;
        if (disc < 0.0 || b <= 0.0) continue;
        const double hit = b - std::sqrt(disc);
        if (!(hit > 0.0) || hit >= depth[i]) continue;
        depth[i] = static_cast<float>(hit);
        const Vec3 normal{(d[0] * hit - oc[0]) / radius, (d[1] * hit - oc[1]) / radius,
                          (d[2] * hit - oc[2]) / radius};
        const double shade = 0.45 + 0.55 * std::max(0.0, dot(normal, light));
        colour[3 * i] = static_cast<float>(config.marble_b * shade);
        colour[3 * i + 1] = static_cast<float>(config.marble_g * shade);
        colour[3 * i + 2] = static_cast<float>(config.marble_r * shade);
      }
    }
  }

  // Checkerboard: ray-plane intersection, squares by the board coordinates of the hit point.
  if (board) {
    const Vec3& o = board->origin;
    const Vec3& ex = board->x_axis;
    const Vec3& ey = board->y_axis;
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
      if (!(hit > 0.0) || hit >= depth[i]) continue;
      const Vec3 rel{d[0] * hit - to_board[0], d[1] * hit - to_board[1], d[2] * hit - to_board[2]};
      const double bx = dot(rel, ex) / board->square_m, by = dot(rel, ey) / board->square_m;
      // Squares span [-1, inner_cols] x [-1, inner_rows] (inner corners at 0 .. inner_cols - 1),
      // plus a one-square white border.
      if (bx < -2.0 || by < -2.0 || bx > board->inner_cols + 1.0 || by > board->inner_rows + 1.0)
        continue;
      depth[i] = static_cast<float>(hit);
      bool white = true;
      if (bx >= -1.0 && by >= -1.0 && bx < board->inner_cols && by < board->inner_rows) {
        const int sx = static_cast<int>(std::floor(bx)), sy2 = static_cast<int>(std::floor(by));
        white = ((sx + sy2) & 1) != 0;
      }
      const float g = white ? kBoardWhite : kBoardBlack;
      colour[3 * i] = colour[3 * i + 1] = colour[3 * i + 2] = g;
    }
  }

  const bool add_noise = noise != nullptr && config.noise_stddev > 0.0;
  // Round to the nearest grey level and clamp to [0, 255] (value + 0.5 truncated).
  auto toByte = [](float value) {
    return static_cast<std::uint8_t>(std::clamp(value + 0.5f, 0.0f, 255.0f));
  };
  if (add_noise) {
    for (std::size_t k = 0; k < n * 3; ++k)
      image.bgr[k] =
          toByte(colour[k] + static_cast<float>(noise->gaussian(0.0, config.noise_stddev)));
  } else {
    for (std::size_t k = 0; k < n * 3; ++k) image.bgr[k] = toByte(colour[k]);
  }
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
  impl_->mount_table = impl_->buildTable(impl_->mount_rotation);
}

CameraRenderer::~CameraRenderer() = default;

const CameraConfig& CameraRenderer::config() const {
  return impl_->config;
}

CameraImage CameraRenderer::render(const Pose2& robot, const std::vector<Point2>& marbles,
                                   RandomStream* noise) const {
  if (!robot.isFinite()) throw InputError("camera: robot pose is not finite");
  CameraImage image;
  impl_->renderScene(cameraPoseOf(robot, impl_->config), robot.theta, impl_->mount_table, marbles,
                     std::nullopt, noise, image);
  return image;
}

CameraImage CameraRenderer::render(const Pose2& robot, const std::vector<Marble>& marbles,
                                   RandomStream* noise) const {
  std::vector<Point2> positions;
  positions.reserve(marbles.size());
  for (const Marble& m : marbles)
    if (!m.collected) positions.push_back(m.position);
  return render(robot, positions, noise);
}

CameraImage CameraRenderer::renderFrom(const CameraPose& camera, const std::vector<Point2>& marbles,
                                       const std::optional<CheckerboardTarget>& board,
                                       RandomStream* noise) const {
  for (double v : camera.position)
    if (!std::isfinite(v)) throw InputError("camera: camera position is not finite");
  for (double v : camera.rotation)
    if (!std::isfinite(v)) throw InputError("camera: camera rotation is not finite");
  // Split off the yaw of the optical axis so the azimuth bins stay centred on the view.
  const Vec3 axis{camera.rotation[2], camera.rotation[5], camera.rotation[8]};
  const double yaw = std::hypot(axis[0], axis[1]) > 1e-9 ? std::atan2(axis[1], axis[0]) : 0.0;
  const std::array<double, 9> camera_to_mount = multiply(yawRotation(-yaw), camera.rotation);
  const RayTable table = impl_->buildTable(camera_to_mount);
  CameraImage image;
  impl_->renderScene(camera, yaw, table, marbles, board, noise, image);
  return image;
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
