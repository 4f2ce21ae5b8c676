#pragma once
// The robot's marble vision, one frame at a time: detection (marble_detector.h), the map's
// veto on detections it rules out (below), and the marble map (marble_map.h). Robot stack: it
// sees the frame, the map it was given and the pose the robot believes.
#include <memory>
#include <vector>

#include "marblebot/core/belief.h"
#include "marblebot/core/config.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/vision/marble_detector.h"
#include "marblebot/vision/marble_map.h"

namespace marblebot {

/// A detection is kept only if the map allows it: its centre in free space at least
/// vision.min_centre_clearance_fraction of a radius from walls, and both limbs and the centre
/// in line of sight from the camera. A marble partly hidden behind a wall edge looks smaller,
/// so it ranges long: such detections are dropped rather than mapped (issue #8: false mapped
/// marbles 5-6 -> 0-1 per run on scan-like maps).
class MapDetectionFilter {
 public:
  /// Keeps references to `grid` and `field` (they must outlive the filter).
  MapDetectionFilter(const OccupancyGrid& grid, const DistanceField& field,
                     const CameraConfig& camera, const VisionConfig& vision);
  /// Whether the map allows `detection` seen from a robot at `robot` (world pose).
  bool plausible(const MarbleDetection& detection, const Pose2& robot) const;
  /// Removes the detections the map rules out; returns how many.
  int dropImplausible(std::vector<MarbleDetection>& detections, const Pose2& robot) const;

 private:
  const OccupancyGrid& grid_;
  const DistanceField& field_;
  double camera_mount_x_m_;
  double marble_radius_m_;
  double min_centre_clearance_m_;
};

class MarbleVision {
 public:
  /// Keeps references to `grid` and `field`. Throws InputError on bad camera / vision keys.
  MarbleVision(const OccupancyGrid& grid, const DistanceField& field, const CameraConfig& camera,
               const VisionConfig& vision);
  ~MarbleVision();
  MarbleVision(const MarbleVision&) = delete;
  MarbleVision& operator=(const MarbleVision&) = delete;

  /// One frame seen from `belief`: detect, drop what the map rules out, add the rest to the
  /// marble map (weighted by the belief's spread). Returns the detections kept.
  const std::vector<MarbleDetection>& process(const BgrImageView& frame, const PoseBelief& belief);
  /// A frame not used (taken from a doubtful pose): no detections this time.
  void skipFrame();

  const MarbleMap& map() const { return map_; }
  /// Detections kept from the last frame (empty if it was skipped).
  const std::vector<MarbleDetection>& lastDetections() const { return last_; }
  int detectionsKept() const { return kept_; }
  int detectionsDropped() const { return dropped_; }

 private:
  MarbleDetector detector_;
  MapDetectionFilter filter_;
  MarbleMap map_;
  std::vector<MarbleDetection> last_;
  int kept_ = 0, dropped_ = 0;
};

}  // namespace marblebot
