#pragma once
// `marblebot eval hough` and `marblebot eval distance`: the seed's journals A4 (detection) and
// A5 (distance) redone over seeds and positions (issue #7). Each trial renders one frame with
// one marble at a random range (1 to 12 m from the optical centre) and bearing across the field
// of view, seen from the centre of a 50 x 50 m walled room with a few pillars behind, with the
// configured camera, with and without pixel noise; the detector sees pixels only. Ground truth
// (independent of the detector): the sphere centre's pinhole projection in the undistorted image,
// f tan(beta) for the radius (beta = asin(R / range)), range and bearing from the optical centre.
// "Fully in view": 72 points of the sphere's limb circle all project (cv::projectPoints, through
// projectWorldPoints) inside the frame with a 1 px margin. A detection is the marble when its
// centre is within max(3 px, r / 2) of the truth; any other detection is invented.
// Per distance bin: recall (fully in view), precision (all frames), centre error (px), radius
// error (%), distance MAE (%), distance bias (%), bearing error (deg); rows for 1-8 m and 8-12 m.
//
// World realistic (`--world realistic`, issue #19): one condition instead of the two noise
// levels. Each frame also holds the world's distractors (world.distractor_red_objects red boxes
// and cylinders, world.distractor_spheres spheres of other colours, or of the marble's colour
// at half or twice its radius), a third of them 1-2 m beside the marble, the others anywhere in
// the field of view 1.5-12 m out, none overlapping the marble's azimuth (so the marble stays
// fully in view when its limb is); then the world's camera effects (gain, offset, noise, motion
// blur at a turn rate uniform in +-max_turn_rate_rad_s). Every detection that is not the marble
// counts against precision, so precision measures the rejection of distractors.
// `eval hough` writes hough.csv and hough.png, `eval distance` distance.csv and distance.png; the
// CSV has every column in both.
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"
#include "marblebot/core/random.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/vision/marble_detector.h"

namespace marblebot {
struct SceneObject;  // marblebot/sim/camera.h (evaluation side)
}  // namespace marblebot

namespace marblebot::eval {

struct HoughExperimentOptions {
  int runs = 10;             ///< seeds
  int trials = 120;          ///< frames per run and noise level
  double noise = 4.0;        ///< pixel noise of the noisy condition (grey levels)
  double min_range_m = 1.0;  ///< nearest marble
  double max_range_m = 12.0;
  double bin_m = 1.0;  ///< distance bin width
  std::uint64_t seed = 1;
  std::string world = "clean";       ///< clean | realistic (distractors and camera effects)
  double max_turn_rate_rad_s = 0.8;  ///< realistic: turn rate during a frame (motion blur)
  bool realistic() const { return world == "realistic"; }
  /// Set by Ctrl-C: no further run starts (results.completed false; the bins hold the runs done).
  const std::atomic<bool>* stop_requested = nullptr;
  /// InputError naming the flag (--runs, --trials, ...) and the range expected.
  void validate() const;
  /// ceil((max - min) / bin): the last bin may be narrower.
  int bins() const;
};

/// Where the marble truly is in the image and relative to the camera.
struct MarbleTruth {
  double u = 0, v = 0;     ///< centre's pinhole projection, undistorted image (px)
  double radius_px = 0;    ///< f tan(beta)
  double range_m = 0;      ///< optical centre to sphere centre
  double bearing_rad = 0;  ///< robot frame, CCW from forward
  bool in_view = false;    ///< the whole limb inside the frame with a 1 px margin
};
MarbleTruth marbleTruth(const CameraConfig& camera, double radius_m, const Pose2& robot,
                        Point2 marble);

/// The counts and error sums of one distance bin (and noise level).
struct DetectionBin {
  int trials = 0, in_view = 0, found_in_view = 0, detections = 0, true_detections = 0;
  int measured = 0;  ///< matched detections (any visibility) whose errors are summed
  double centre_sum = 0, centre_max = 0;    ///< px
  double radius_sum = 0;                    ///< |radius error| in % of the true radius
  double range_abs_sum = 0, range_sum = 0;  ///< |range error| and range error, % of the range
  double bearing_sum = 0, bearing_max = 0;  ///< |bearing error| (deg)

  void add(const DetectionBin& other);
  /// Percentages and means; NaN when there is nothing to divide by.
  double recall() const;     ///< % of fully-in-view marbles found
  double precision() const;  ///< % of detections that are the marble
  double centre() const;     ///< mean centre error (px)
  double radius() const;     ///< mean radius error (%)
  double rangeMae() const;   ///< mean |range error| (%)
  double rangeBias() const;  ///< mean range error (%)
  double bearing() const;    ///< mean |bearing error| (deg)
};

/// Scores one frame's detections against the truth into `bin`: the first detection within
/// max(3 px, radius / 2) of the true centre is the marble, every other one invented.
void scoreTrial(const MarbleTruth& truth, const std::vector<MarbleDetection>& detections,
                DetectionBin& bin);

/// Realistic world: the distractors of one frame (see the header's essay), drawn from `random`:
/// red_objects boxes and cylinders, spheres others. Camera at `robot` with the config's mount;
/// the marble (radius_m) centred above `marble`.
std::vector<SceneObject> randomDistractors(int red_objects, int spheres, const CameraConfig& camera,
                                           double radius_m, const Pose2& robot, Point2 marble,
                                           RandomStream& random);

/// The 50 x 50 m room of the experiment (0.05 m cells), walls and six pillars 15-20 m out.
OccupancyGrid detectionRoom();

struct HoughResults {
  std::vector<double> noise_levels;             ///< 0 and options.noise
  std::vector<std::vector<DetectionBin>> bins;  ///< [noise level][distance bin]
  bool completed = true;                        ///< false: stopped early
};
/// Every noise level x run x trial; config's camera, vision and marble radius.
HoughResults runHoughExperiment(const Config& config, const HoughExperimentOptions& options);

/// A line of the report: one bin, or the aggregate of the bins up to 8 m or beyond.
struct HoughRow {
  double noise = 0, from_m = 0, to_m = 0;
  DetectionBin bin;
};
/// Per noise level: each bin, then the bins ending at or before 8 m, then the others (a row only
/// when max_range_m is beyond 8 m).
std::vector<HoughRow> houghRows(const HoughResults& results, const HoughExperimentOptions& options);
/// The table printed on stdout and the CSV (every column, both commands).
std::string houghTableText(const std::vector<HoughRow>& rows);
std::string houghCsv(const std::vector<HoughRow>& rows);

/// "hough" or "distance": the file stem and the chart's view.
std::vector<std::string> houghOutputFiles(const std::string& stem);
/// <stem>.csv and <stem>.png (detection panels for hough, range and bearing for distance).
void writeHoughOutputs(const HoughResults& results, const HoughExperimentOptions& options,
                       const std::string& stem, const OutputDirectory& out);

}  // namespace marblebot::eval
