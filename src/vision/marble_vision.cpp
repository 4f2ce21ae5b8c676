#include "marblebot/vision/marble_vision.h"

#include <algorithm>
#include <cmath>

#include "marblebot/map/raster.h"

namespace marblebot {

MapDetectionFilter::MapDetectionFilter(const OccupancyGrid& grid, const DistanceField& field,
                                       const CameraConfig& camera, const VisionConfig& vision)
    : grid_(grid),
      field_(field),
      camera_mount_x_m_(camera.mount_x_m),
      marble_radius_m_(vision.marble_radius_m),
      min_centre_clearance_m_(vision.min_centre_clearance_fraction * vision.marble_radius_m) {}

bool MapDetectionFilter::plausible(const MarbleDetection& d, const Pose2& robot) const {
  const double r = marble_radius_m_;
  const Pose2 camera = robot.compose({camera_mount_x_m_, 0.0, 0.0});
  const Point2 centre = MarbleDetector::worldPosition(d, robot);
  if (!std::isfinite(centre.x) || field_.atWorld(centre) < min_centre_clearance_m_) return false;
  const double reach = distance(centre, Point2{camera.x, camera.y});
  // The centre must be in sight, and both limbs (the edges of the sphere seen) up to it.
  for (double side : {-1.0, 0.0, 1.0}) {
    const double bearing = camera.theta + d.bearing_rad + side * d.half_angle_rad;
    const std::optional<double> wall =
        castRayOnGrid(grid_, {camera.x, camera.y}, bearing, reach + r);
    if (wall && *wall < reach - (side == 0.0 ? r : 0.0)) return false;
  }
  return true;
}

int MapDetectionFilter::dropImplausible(std::vector<MarbleDetection>& detections,
                                        const Pose2& robot) const {
  const std::size_t before = detections.size();
  detections.erase(std::remove_if(detections.begin(), detections.end(),
                                  [&](const MarbleDetection& d) { return !plausible(d, robot); }),
                   detections.end());
  return static_cast<int>(before - detections.size());
}

MarbleVision::MarbleVision(const OccupancyGrid& grid, const DistanceField& field,
                           const CameraConfig& camera, const VisionConfig& vision)
    : detector_(camera, vision), filter_(grid, field, camera, vision), map_(camera, vision) {}

MarbleVision::~MarbleVision() = default;

const std::vector<MarbleDetection>& MarbleVision::process(const BgrImageView& frame,
                                                          const PoseBelief& belief) {
  DetectionResult result = detector_.detect(frame);
  dropped_ += filter_.dropImplausible(result.marbles, belief.pose);
  kept_ += static_cast<int>(result.marbles.size());
  last_ = std::move(result.marbles);
  if (!last_.empty())
    map_.addObservations(last_, belief.pose, {belief.position_sd_m, belief.heading_sd_rad});
  return last_;
}

void MarbleVision::skipFrame() {
  last_.clear();
}

}  // namespace marblebot
