// The live view: map view and camera view side by side, to MP4 and/or a window.
#include <cstdlib>
#include <filesystem>
#include <opencv2/highgui.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "canvas.h"
#include "marblebot/core/error.h"
#include "marblebot/report/run_video.h"

namespace marblebot {
namespace {

constexpr int kViewHeight = 480;        // px, both halves
constexpr double kPixelsPerCell = 2.0;  // map view scale
const char* kWindowName = "marblebot";

const cv::Scalar kParticle(0, 170, 255);
const cv::Scalar kLidar(0, 0, 255);
const cv::Scalar kPath(200, 120, 0);
const cv::Scalar kTrue(200, 90, 20);
const cv::Scalar kEstimate(0, 140, 255);
const cv::Scalar kMarble(60, 170, 40);
const cv::Scalar kMapped(200, 40, 200);
const cv::Scalar kText(30, 30, 30);

}  // namespace

struct LiveView::Impl {
  // The map is drawn once at kPixelsPerCell; each frame shows the kViewHeight * 4 / 3 by
  // kViewHeight window of it centred on the robot (16 x 12 m at 0.05 m cells).
  Impl(const OccupancyGrid& grid, double marble_r, double robot_r)
      : canvas(grid, kPixelsPerCell * std::max(grid.cols(), grid.rows()), kPixelsPerCell),
        marble_radius_m(marble_r),
        robot_radius_m(robot_r) {}

  cv::Point px(Point2 p) const { return canvas.toPixel(p) - offset; }

  cv::Mat drawMap(const LiveViewContent& c) {
    const cv::Size size(kViewHeight * 4 / 3, kViewHeight);
    offset = canvas.toPixel({c.truth.x, c.truth.y}) - cv::Point(size.width / 2, size.height / 2);
    cv::Mat image(size, CV_8UC3, cv::Scalar(170, 170, 170));
    const cv::Rect window(offset, size);
    const cv::Rect inside = window & cv::Rect(0, 0, canvas.image().cols, canvas.image().rows);
    if (inside.area() > 0) canvas.image()(inside).copyTo(image(inside - offset));
    if (c.path && c.path->size() >= 2) {
      std::vector<cv::Point> points;
      for (const Point2& p : *c.path) points.push_back(px(p));
      cv::polylines(image, points, false, kPath, 2, cv::LINE_AA);
    }
    const int marble_px = canvas.metresToPixels(marble_radius_m);
    if (c.true_marbles)
      for (const Point2& p : *c.true_marbles)
        cv::circle(image, px(p), marble_px, kMarble, 2, cv::LINE_AA);
    if (c.mapped_marbles)
      for (const Point2& p : *c.mapped_marbles)
        cv::drawMarker(image, px(p), kMapped, cv::MARKER_CROSS, 2 * marble_px + 4, 2);
    if (c.particles)
      for (const Pose2& p : *c.particles) {
        const cv::Point q = px({p.x, p.y});
        if (q.x >= 0 && q.y >= 0 && q.x < image.cols && q.y < image.rows)
          image.at<cv::Vec3b>(q) = {static_cast<uchar>(kParticle[0]),
                                    static_cast<uchar>(kParticle[1]),
                                    static_cast<uchar>(kParticle[2])};
      }
    if (c.lidar_points)
      for (const Point2& p : *c.lidar_points) cv::circle(image, px(p), 2, kLidar, cv::FILLED);
    drawRobot(image, c.truth, kTrue);
    drawRobot(image, c.estimate, kEstimate);
    return image;
  }
  void drawRobot(cv::Mat& image, const Pose2& pose, const cv::Scalar& colour) const {
    const cv::Point centre = px({pose.x, pose.y});
    const int radius = canvas.metresToPixels(robot_radius_m);
    cv::circle(image, centre, radius, colour, 2, cv::LINE_AA);
    const cv::Point nose = px({pose.x + 2 * robot_radius_m * std::cos(pose.theta),
                               pose.y + 2 * robot_radius_m * std::sin(pose.theta)});
    cv::line(image, centre, nose, colour, 2, cv::LINE_AA);
  }
  cv::Mat compose(const LiveViewContent& c) {
    const cv::Mat map_view = drawMap(c);
    const int camera_width = kViewHeight * 4 / 3;
    cv::Mat camera_view(kViewHeight, camera_width, CV_8UC3, cv::Scalar(60, 60, 60));
    if (c.camera_bgr && c.camera_width > 0 && c.camera_height > 0) {
      const cv::Mat frame(c.camera_height, c.camera_width, CV_8UC3,
                          const_cast<std::uint8_t*>(c.camera_bgr));
      cv::resize(frame, camera_view, camera_view.size(), 0, 0, cv::INTER_LINEAR);
      const double k = static_cast<double>(camera_width) / c.camera_width;
      if (c.detections)
        for (const auto& d : *c.detections)
          cv::circle(
              camera_view,
              {static_cast<int>(std::lround(d[0] * k)), static_cast<int>(std::lround(d[1] * k))},
              std::max(2, static_cast<int>(std::lround(d[2] * k))), {0, 255, 0}, 2, cv::LINE_AA);
    }
    cv::Mat out;
    cv::hconcat(map_view, camera_view, out);
    cv::line(out, {map_view.cols, 0}, {map_view.cols, out.rows}, {255, 255, 255}, 2);
    cv::rectangle(out, {0, 0}, {out.cols, 22}, {255, 255, 255}, cv::FILLED);
    cv::putText(out, c.caption, {6, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.5, kText, 1, cv::LINE_AA);
    return out;
  }

  report_detail::Canvas canvas;
  cv::Point offset;
  double marble_radius_m, robot_radius_m;
  cv::VideoWriter writer;
  std::string video_path;
  bool window = false;
  double fps = 10.0;
  int frames = 0;
};

LiveView::LiveView(const OccupancyGrid& grid, double marble_radius_m, double robot_radius_m,
                   const std::string& video_path, bool window, double fps)
    : impl_(std::make_unique<Impl>(grid, marble_radius_m, robot_radius_m)) {
  impl_->video_path = video_path;
  impl_->window = window;
  impl_->fps = fps;
}

LiveView::~LiveView() {
  if (impl_->window) cv::destroyAllWindows();
}

void LiveView::add(const LiveViewContent& content) {
  const cv::Mat frame = impl_->compose(content);
  if (!impl_->video_path.empty()) {
    if (!impl_->writer.isOpened()) {
      impl_->writer.open(impl_->video_path, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), impl_->fps,
                         frame.size());
      if (!impl_->writer.isOpened())
        throw RunError(impl_->video_path + ": cannot open an MP4 video writer");
    }
    impl_->writer.write(frame);
  }
  if (impl_->window) {
    cv::imshow(kWindowName, frame);
    cv::waitKey(1);
  }
  ++impl_->frames;
}

void LiveView::close() {
  if (impl_->writer.isOpened()) impl_->writer.release();
  if (!impl_->video_path.empty() && impl_->frames > 0 &&
      !std::filesystem::exists(impl_->video_path))
    throw RunError(impl_->video_path + ": the video was not written");
}

int LiveView::frames() const {
  return impl_->frames;
}

bool displayAvailable(std::string& why_not) {
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if (wayland && *wayland) return true;
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display) {
    why_not = "no display (DISPLAY is not set)";
    return false;
  }
  // A local display ":N" or ":N.S" is served on /tmp/.X11-unix/XN; remote ones are trusted.
  const std::string name(display);
  if (name.front() == ':') {
    const std::string number = name.substr(1, name.find('.') - 1);
    if (!std::filesystem::exists("/tmp/.X11-unix/X" + number)) {
      why_not =
          "no display (DISPLAY=" + name + " but no X server socket /tmp/.X11-unix/X" + number + ")";
      return false;
    }
  }
  return true;
}

}  // namespace marblebot
