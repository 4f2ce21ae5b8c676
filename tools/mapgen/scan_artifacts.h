// The steps of renderScan, each on an 8-bit class image (kFreePixel / kWallPixel /
// kUnknownPixel) in place. Lengths are given in metres and converted with `res` (m per px).
#pragma once

#include <opencv2/core.hpp>

#include "rng.h"

namespace marblebot::mapgen {

// Smooth noise in [0, 1): random values on a grid of `cell_px`, interpolated bilinearly.
cv::Mat smoothNoise(cv::Size size, int cell_px, Rng& rng);

// Free pixels not 8-connected to `start` become unknown: a scan from there never saw them.
void hideUnseenPockets(cv::Mat& classes, cv::Point start);

// Faces of walls at least 5 px thick recede by a pixel in places.
void recessThickFaces(cv::Mat& classes, Rng& rng);

// Wall faces grow 1-2 px bumps, only where the plan's passage across the bump is >= 0.8 m
// wide (`plan_clearance_px` is the plan's clearance), so it stays >= 0.6 m with bumps on both
// sides. Marks what it adds in `added`; returns the pixels added.
int addRaggedBumps(cv::Mat& classes, const cv::Mat& plan_clearance_px, cv::Mat& added, double res,
                   Rng& rng);

// Gaps 1-3 px long through walls at most 7 px thick with free space on both sides, >= 1 m
// apart: too small for the robot, and never in an outer wall (unknown behind it).
// Returns the number of gaps.
int cutThinWallGaps(cv::Mat& classes, double res, Rng& rng);

// Wall pixels more than 1-3 px (varying along the face) from free space become unknown.
void hideWallInteriors(cv::Mat& classes, Rng& rng);

// Specks of 1-3 px, >= 1 m apart and from `start`, near walls (0.15-0.5 m from them) and in
// open floor, each only where every obstacle within 0.85 m lies on one side of it: a free
// lane of >= 0.7 m stays beside it, so no speck closes a door or passage.
int addClutterSpecks(cv::Mat& classes, cv::Mat& added, cv::Point start, double res, Rng& rng);

// Removes added pixels (back to free) around any robot-reachable region of `plan` that
// `classes` cut off from `start`, until none is.
// Returns the pixels removed.
int keepPassagesOpen(cv::Mat& classes, const cv::Mat& plan, cv::Mat& added, cv::Point start,
                     double res);

// The final grey image: walls mostly 0 with greys up to 80 (still occupied), a grey halo
// (100-200, still unknown) in unknown pixels touching a wall, free 254, unknown 205.
cv::Mat shadeScan(const cv::Mat& classes, Rng& rng);

}  // namespace marblebot::mapgen
