#pragma once
// The map's doorways watched with the lidar (issue #19, mission.watch_doorways; private to the
// mission library). The blocked-passage check (blocked_passages.h) only looks along the path
// the robot follows, so a closed door the route never leads through is never noticed, and one it
// does is found only when the robot drives up to it. Here every doorway of the map
// (map/doorways.h) within range is judged on every scan from the beams that pass through its
// opening: a beam that crosses the doorway's middle line at least end_margin_m inside both jambs
// either ends at the doorway (within hit_tolerance_m of the band the doorway's cells make across
// it: a leaf fills the gap), ends beyond it (seen through: open), or ends before it (something
// stands in front: no say). A scan with at least min_beams beams that say, closed_share of them
// ending at the doorway and those crossing at least min_hit_span_share of the opening, calls the
// doorway closed on that scan, unless their returns lie on a circle of the marble's radius (a
// marble or a ball just behind the doorway; the circle fit of blocked_passages.h); open_share of
// them seen through calls it open. A doorway called closed on min_closed_scans scans, with no scan
// calling it open between and none more than max_gap_s apart, is confirmed closed. A person who
// stands in a wide doorway leaves beams past them seen through; one in a narrow doorway may be
// taken for a leaf, and is seen through when they walk on (BlockedPassages::clearSeenThrough).
#include <cstddef>
#include <vector>

#include "marblebot/core/pose.h"
#include "marblebot/core/sensors.h"
#include "marblebot/map/doorways.h"
#include "marblebot/map/occupancy_grid.h"

namespace marblebot::mission_detail {

struct DoorwayWatchOptions {
  double max_range_m = 6.0;         ///< doorways whose middle is farther from the scanner: no say
  double end_margin_m = 0.1;        ///< beams this close to a jamb are not judged (m)
  double hit_tolerance_m = 0.1;     ///< a return this close to the doorway's band ends at it (m)
  double seen_beyond_m = 0.3;       ///< a return this far past the band is seen through (m)
  int min_beams = 4;                ///< beams that must say for a scan to call the doorway
  double closed_share = 0.8;        ///< of them ending at the doorway: closed on this scan
  double open_share = 0.3;          ///< of them seen through: open on this scan
  double min_hit_span_share = 0.6;  ///< the beams ending at it span this share of the opening
  int min_closed_scans = 10;        ///< closed on this many scans: confirmed
  double max_gap_s = 2.0;           ///< scans calling it closed further apart start over (sim s)
  double marble_radius_m = 0.5;     ///< returns this close (RMS) to a circle ...
  double marble_rms_m = 0.02;
  double marble_radius_tolerance_m = 0.15;  ///< ... of the marble's radius +- this: no say (m)
};

/// What one scan says of one doorway.
enum class DoorwayCall { kNoSay, kClosed, kOpen };

/// The box a doorway's cells cover across its wall (world m, axis-aligned like the cells).
struct DoorwayBand {
  Point2 lo;
  Point2 hi;
};
DoorwayBand doorwayBand(const OccupancyGrid& map, const Doorway& doorway);

/// The beams of `scan` (taken from `scanner`, world pose) through `doorway` (its band `band`),
/// judged as in the top of this file. `hits` / `judged`, when given, get the beams that ended at
/// the doorway and those that said at all.
DoorwayCall callDoorway(const Doorway& doorway, const DoorwayBand& band, const LaserScan& scan,
                        const Pose2& scanner, const DoorwayWatchOptions& options,
                        int* hits = nullptr, int* judged = nullptr);

class DoorwayWatch {
 public:
  DoorwayWatch(const OccupancyGrid& map, const DoorwayWatchOptions& options);

  /// One scan from a robot at `robot` (world pose estimate). Returns the doorways confirmed
  /// closed on this scan (indices into doorways()). Doorways already marked in `planning` (the
  /// mission's planning map: their middle cell not free) are not watched; one whose mark is
  /// taken back is watched again from nothing.
  std::vector<std::size_t> observe(double t_s, const LaserScan& scan, const Pose2& robot,
                                   const OccupancyGrid& planning);

  const std::vector<Doorway>& doorways() const { return doorways_; }

 private:
  struct State {
    int closed_scans = 0;
    double last_closed_s = 0.0;
  };

  std::vector<Doorway> doorways_;
  std::vector<DoorwayBand> bands_;
  std::vector<State> state_;
  DoorwayWatchOptions options_;
};

}  // namespace marblebot::mission_detail
