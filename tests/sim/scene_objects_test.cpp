// Scene objects of the camera renderer (issue #19) against OpenCV: the silhouette of a box, a
// cylinder and a sphere must match the filled convex hull of points of the object projected with
// cv::projectPoints (no distortion here: then the silhouette of a convex solid is exactly the
// hull of its projected outline), a flat face's colour the hand-computed Lambert shade, and
// occlusion must follow the true depths. The camera extrinsics are written out by hand.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/random.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/sim/camera.h"

namespace marblebot {
namespace {

constexpr std::array<std::uint8_t, 3> kGreen{40, 200, 40};
constexpr std::array<std::uint8_t, 3> kBlue{220, 60, 30};

CameraConfig pinholeCamera() {
  CameraConfig c;
  c.k1 = c.k2 = c.p1 = c.p2 = c.k3 = 0.0;
  return c;
}

// World -> camera of a robot at `robot` (pitch 0): rows are the camera axes in the world.
void worldToCamera(const CameraConfig& c, const Pose2& robot, cv::Vec3d& rvec, cv::Vec3d& t) {
  const double cy = std::cos(robot.theta), sy = std::sin(robot.theta);
  const cv::Vec3d forward(cy, sy, 0.0), right(sy, -cy, 0.0), down(0.0, 0.0, -1.0);
  const cv::Matx33d r_wc(right[0], right[1], right[2], down[0], down[1], down[2], forward[0],
                         forward[1], forward[2]);
  const cv::Vec3d centre(robot.x + c.mount_x_m * cy, robot.y + c.mount_x_m * sy, c.mount_height_m);
  t = -(r_wc * centre);
  cv::Rodrigues(r_wc, rvec);
}

std::vector<cv::Point2f> project(const CameraConfig& c, const Pose2& robot,
                                 const std::vector<cv::Point3d>& points) {
  cv::Vec3d rvec, t;
  worldToCamera(c, robot, rvec, t);
  const double f = focalLengthPx(c);
  const cv::Matx33d k(f, 0, c.cx_px, 0, f, c.cy_px, 0, 0, 1);
  std::vector<cv::Point2d> image;
  cv::projectPoints(points, rvec, t, k, std::vector<double>(5, 0.0), image);
  std::vector<cv::Point2f> out;
  for (const auto& p : image) out.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
  return out;
}

// Pixels whose colour is the object's hue (green: g well above b and r; blue: b above both).
cv::Mat maskOf(const CameraImage& image, int channel) {
  cv::Mat mask(image.height, image.width, CV_8UC1, cv::Scalar(0));
  for (int i = 0; i < image.width * image.height; ++i) {
    const int v[3] = {image.bgr[3 * i], image.bgr[3 * i + 1], image.bgr[3 * i + 2]};
    const int others = std::max(v[(channel + 1) % 3], v[(channel + 2) % 3]);
    if (v[channel] - others > 40) mask.data[i] = 255;
  }
  return mask;
}

// Filled convex hull of the projected points, sampled at pixel centres.
cv::Mat hullMask(const std::vector<cv::Point2f>& points, int width, int height) {
  std::vector<cv::Point2f> hull;
  cv::convexHull(points, hull);
  cv::Mat mask(height, width, CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u)
      if (cv::pointPolygonTest(hull, cv::Point2f(u, v), false) > 0)
        mask.at<std::uint8_t>(v, u) = 255;
  return mask;
}

double iou(const cv::Mat& a, const cv::Mat& b) {
  const double uni = cv::countNonZero(a | b);
  return uni > 0 ? cv::countNonZero(a & b) / uni : 0.0;
}

std::vector<cv::Point3d> boxCorners(const SceneObject& o) {
  std::vector<cv::Point3d> corners;
  const double c = std::cos(o.yaw_rad), s = std::sin(o.yaw_rad);
  for (int k = 0; k < 8; ++k) {
    const double x = (k & 1 ? 0.5 : -0.5) * o.width_m, y = (k & 2 ? 0.5 : -0.5) * o.depth_m;
    corners.emplace_back(o.position.x + c * x - s * y, o.position.y + s * x + c * y,
                         k & 4 ? o.height_m : 0.0);
  }
  return corners;
}

std::vector<cv::Point3d> cylinderRims(const SceneObject& o) {
  std::vector<cv::Point3d> rims;
  for (int k = 0; k < 720; ++k) {
    const double phi = 2.0 * CV_PI * k / 720;
    for (const double z : {0.0, o.height_m})
      rims.emplace_back(o.position.x + o.radius_m * std::cos(phi),
                        o.position.y + o.radius_m * std::sin(phi), z);
  }
  return rims;
}

// The limb circle of a sphere seen from the optical centre `eye`.
std::vector<cv::Point3d> sphereLimb(const SceneObject& o, const cv::Vec3d& eye) {
  const cv::Vec3d c(o.position.x, o.position.y, o.radius_m);
  const double d = cv::norm(c - eye), r = o.radius_m;
  const cv::Vec3d a = (c - eye) / d;
  cv::Vec3d e1 = a.cross(cv::Vec3d(0, 0, 1));
  e1 /= cv::norm(e1);
  const cv::Vec3d e2 = a.cross(e1);
  const cv::Vec3d centre = c - a * (r * r / d);
  const double limb = r * std::sqrt(1.0 - r * r / (d * d));
  std::vector<cv::Point3d> points;
  for (int k = 0; k < 720; ++k) {
    const double phi = 2.0 * CV_PI * k / 720;
    points.emplace_back(centre + limb * (std::cos(phi) * e1 + std::sin(phi) * e2));
  }
  return points;
}

const OccupancyGrid& openFloor() {
  static const OccupancyGrid grid(800, 800, 0.05, {-20.0, -20.0});
  return grid;
}

TEST(SceneObjects, NoObjectsGiveTheSameFrameBitForBit) {
  const CameraConfig camera;  // with distortion, as the robot's
  CameraConfig noisy = camera;
  noisy.noise_stddev = 4.0;
  const CameraRenderer renderer(openFloor(), noisy);
  const Pose2 robot{0.3, -0.2, 0.4};
  const std::vector<Point2> marbles{{3.0, 1.5}, {6.0, 2.0}};
  RandomStream a(5), b(5);
  EXPECT_EQ(renderer.render(robot, marbles, &a).bgr,
            renderer.render(robot, marbles, std::vector<SceneObject>{}, &b).bgr);
  const CameraPose pose = cameraPoseOf(robot, camera);
  EXPECT_EQ(renderer.renderFrom(pose, marbles, std::nullopt).bgr,
            renderer.renderFrom(pose, marbles, std::nullopt, std::vector<SceneObject>{}).bgr);
}

TEST(SceneObjects, SilhouettesMatchOpenCvProjections) {
  const CameraConfig camera = pinholeCamera();
  const CameraRenderer renderer(openFloor(), camera);
  const Pose2 robot{0.0, 0.0, 0.2};
  const cv::Vec3d eye(camera.mount_x_m * std::cos(0.2), camera.mount_x_m * std::sin(0.2),
                      camera.mount_height_m);
  struct Case {
    SceneObject object;
    std::vector<cv::Point3d> outline;
  };
  std::vector<Case> cases;
  for (const double yaw : {0.0, 0.5, -1.1}) {
    const SceneObject box = SceneObject::box({3.0, 0.4}, 0.6, 0.4, 0.8, yaw, kGreen);
    cases.push_back({box, boxCorners(box)});
  }
  const SceneObject low_box = SceneObject::box({2.5, 1.0}, 0.7, 0.7, 0.25, 0.3, kGreen);
  cases.push_back({low_box, boxCorners(low_box)});  // its top face is in view
  const SceneObject tall = SceneObject::cylinder({4.0, -0.5}, 0.3, 1.2, kGreen);
  const SceneObject short_cylinder = SceneObject::cylinder({2.0, 0.6}, 0.25, 0.2, kGreen);
  cases.push_back({tall, cylinderRims(tall)});
  cases.push_back({short_cylinder, cylinderRims(short_cylinder)});
  for (const double radius : {0.25, 1.0}) {
    const SceneObject sphere = SceneObject::sphere({5.0, 1.2}, radius, kGreen);
    cases.push_back({sphere, sphereLimb(sphere, eye)});
  }
  for (const Case& c : cases) {
    const CameraImage image = renderer.render(robot, std::vector<Point2>{}, {c.object});
    const cv::Mat rendered = maskOf(image, 1);
    const cv::Mat truth = hullMask(project(camera, robot, c.outline), image.width, image.height);
    ASSERT_GT(cv::countNonZero(truth), 100);
    EXPECT_GE(iou(rendered, truth), 0.95) << "kind " << static_cast<int>(c.object.kind);
    const cv::Moments mt = cv::moments(truth, true), mr = cv::moments(rendered, true);
    EXPECT_LE(std::hypot(mt.m10 / mt.m00 - mr.m10 / mr.m00, mt.m01 / mt.m00 - mr.m01 / mr.m00),
              0.5);
  }
}

// The top face of a low box: normal +z, so shade = 0.45 + 0.55 * light_z with the renderer's
// light (0.3, 0.2, 1) / |.|; the pixel at the projection of the face's centre has that colour.
TEST(SceneObjects, FlatFaceHasTheLambertShadeOfItsNormal) {
  const CameraConfig camera = pinholeCamera();
  const CameraRenderer renderer(openFloor(), camera);
  const Pose2 robot{0.0, 0.0, 0.0};
  const SceneObject box = SceneObject::box({2.0, 0.0}, 1.0, 1.0, 0.2, 0.0, kGreen);
  const CameraImage image = renderer.render(robot, std::vector<Point2>{}, {box});
  const cv::Point2f top = project(camera, robot, {cv::Point3d(2.0, 0.0, 0.2)})[0];
  const int u = static_cast<int>(std::lround(top.x)), v = static_cast<int>(std::lround(top.y));
  const double shade = 0.45 + 0.55 * 1.0 / std::sqrt(0.09 + 0.04 + 1.0);
  const int i = 3 * (v * image.width + u);
  for (int c = 0; c < 3; ++c)
    EXPECT_EQ(image.bgr[i + c], static_cast<int>(std::floor(kGreen[c] * shade + 0.5))) << c;
}

// Along one line of sight: whichever of a marble (red), a green box and a blue sphere is nearest
// colours the centre pixel; a wall in front hides them all.
TEST(SceneObjects, OcclusionFollowsTheTrueDepths) {
  const CameraConfig camera = pinholeCamera();
  const CameraRenderer renderer(openFloor(), camera, 0.5);
  const Pose2 robot{-camera.mount_x_m, 0.0, 0.0};  // optical centre at the origin
  const cv::Point2f centre = project(camera, robot, {cv::Point3d(6.0, 0.0, 0.3)})[0];
  const int u = static_cast<int>(std::lround(centre.x)),
            v = static_cast<int>(std::lround(centre.y));
  auto colourAt = [&](const std::vector<Point2>& marbles, const std::vector<SceneObject>& objects,
                      const OccupancyGrid& grid) {
    const CameraRenderer r(grid, camera, 0.5);
    const CameraImage image = r.render(robot, marbles, objects);
    const int i = 3 * (v * image.width + u);
    return std::array<int, 3>{image.bgr[i], image.bgr[i + 1], image.bgr[i + 2]};
  };
  auto hue = [](const std::array<int, 3>& p) {  // 0 blue, 1 green, 2 red, -1 none
    for (int c = 0; c < 3; ++c)
      if (p[c] - std::max(p[(c + 1) % 3], p[(c + 2) % 3]) > 40) return c;
    return -1;
  };
  for (const double marble_x : {3.0, 6.0, 9.0}) {
    for (const double box_x : {3.0, 6.0, 9.0}) {
      if (box_x == marble_x) continue;
      const double sphere_x = 18.0 - marble_x - box_x;  // the third of 3, 6, 9
      const std::vector<Point2> marbles{{marble_x, 0.0}};
      const std::vector<SceneObject> objects{
          SceneObject::box({box_x, 0.0}, 0.6, 0.6, 0.6, 0.4, kGreen),
          SceneObject::sphere({sphere_x, 0.0}, 0.45, kBlue)};
      const double nearest = std::min({marble_x, box_x, sphere_x});
      const int expected = nearest == marble_x ? 2 : nearest == box_x ? 1 : 0;
      EXPECT_EQ(hue(colourAt(marbles, objects, openFloor())), expected)
          << marble_x << " " << box_x << " " << sphere_x;
    }
  }
  OccupancyGrid walled(800, 800, 0.05, {-20.0, -20.0});
  for (int row = 0; row < 800; ++row)
    for (int col = 440; col < 444; ++col) walled.set({col, row}, CellState::kOccupied);  // x 2 m
  EXPECT_EQ(hue(colourAt({{6.0, 0.0}},
                         {SceneObject::box({3.0, 0.0}, 0.6, 0.6, 0.6, 0.0, kGreen),
                          SceneObject::sphere({9.0, 0.0}, 0.45, kBlue)},
                         walled)),
            -1);
}

TEST(SceneObjects, InvalidObjectsAreSkipped) {
  const CameraRenderer renderer(openFloor(), pinholeCamera());
  const Pose2 robot{0.0, 0.0, 0.0};
  const std::vector<SceneObject> invalid{
      SceneObject::box({std::nan(""), 0.0}, 1.0, 1.0, 1.0, 0.0, kGreen),
      SceneObject::cylinder({3.0, 0.0}, -1.0, 1.0, kGreen),
      SceneObject::sphere({3.0, 0.0}, 0.0, kGreen)};
  for (const SceneObject& o : invalid) EXPECT_FALSE(o.isValid());
  EXPECT_EQ(renderer.render(robot, std::vector<Point2>{}, invalid).bgr,
            renderer.render(robot, std::vector<Point2>{}).bgr);
}

}  // namespace
}  // namespace marblebot
