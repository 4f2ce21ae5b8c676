#pragma once
// Marble map (robot stack): detections of the same marble associated over frames, each marble's
// floor position refined by robust least squares over all its bearing and range observations.
//
// Association: a detection's world position (MarbleDetector::worldPosition) with its 2x2
// covariance (range and bearing noise, inflated by the pose's uncertainty, rotated into the
// world) is gated against each mapped marble by the Mahalanobis distance of the difference
// under the sum of both covariances (chi-square 2 dof, 99.9%: 13.8), or by vision.map_gate_m in
// metres when the covariances are too tight; each marble takes at most one detection per frame
// (greedy, nearest first). An unassociated detection starts a new marble.
//
// Refinement (Ceres 2.1, two parameters per marble): residuals per observation are the bearing
// error (rad, the measured direction rotated onto the predicted one, so no angle wrapping) and
// the range error (m, optical centre to sphere centre with the sphere resting on the floor),
// each divided by its sigma, under a Huber loss of scale vision.robust_loss_scale sigmas
// (Triggs et al., "Bundle adjustment, a modern synthesis", 2000, sec. 3.3 on robust costs).
// Uncertainty: the inverse of the Gauss-Newton normal matrix J^T J of the whitened residuals at
// the solution (Huber's weights included), in m^2.
#include <array>
#include <optional>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"
#include "marblebot/vision/marble_detector.h"

namespace marblebot {

/// How uncertain the pose given with a frame is (standard deviations; 0 = exact).
struct PoseUncertainty {
  double position_m = 0.0;
  double heading_rad = 0.0;
};

struct MappedMarble {
  int id = 0;                          ///< stable, in order of creation
  Point2 position;                     ///< floor point below the sphere centre (world m)
  std::array<double, 4> covariance{};  ///< 2x2 row-major (m^2), world frame
  int observations = 0;                ///< detections associated with it
  bool converged = false;              ///< last refinement's solver status
};

struct MapUpdate {
  int associated = 0;  ///< detections added to existing marbles
  int created = 0;     ///< new marbles
  int rejected = 0;    ///< detections dropped (non-finite, or a second one for a marble)
};

class MarbleMap {
 public:
  /// Validates the vision.map_* keys and sigmas (InputError naming the key).
  MarbleMap(const CameraConfig& camera, const VisionConfig& vision);

  /// Adds one frame's detections seen from `robot_pose` (world; the camera mounting comes from
  /// the camera config). A non-finite pose or uncertainty adds nothing (all rejected).
  MapUpdate addObservations(const std::vector<MarbleDetection>& detections, const Pose2& robot_pose,
                            const PoseUncertainty& uncertainty = {});

  const std::vector<MappedMarble>& marbles() const { return marbles_; }

 private:
  struct Observation {
    Pose2 robot;
    double bearing_rad = 0, range_m = 0, bearing_sigma_rad = 0, range_sigma_m = 0;
  };
  struct Candidate;
  struct Pair;
  std::optional<Candidate> candidateOf(const MarbleDetection& d, const Pose2& robot,
                                       const PoseUncertainty& uncertainty) const;
  std::vector<Pair> gatedPairs(const std::vector<Candidate>& candidates) const;
  void refine(std::size_t index);

  CameraConfig camera_;
  VisionConfig vision_;
  std::vector<MappedMarble> marbles_;
  std::vector<std::vector<Observation>> observations_;  // per marble
};

}  // namespace marblebot
