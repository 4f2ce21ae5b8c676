#pragma once
// Error-over-time plots for `marblebot eval localization`, drawn with OpenCV (kept in this
// module because the app does not see OpenCV's headers; no OpenCV types here).
#include <string>
#include <vector>

namespace marblebot {

struct PlotSeries {
  std::vector<double> t_s;    ///< sim seconds
  std::vector<double> value;  ///< same length; non-finite values are gaps
  int colour = 0;             ///< index into a fixed palette
  bool faint = false;         ///< drawn thin and grey-blended (e.g. odometry beside the filter)
};

struct ErrorPlot {
  std::string title;
  std::string y_label;                  ///< e.g. "position error (m)"
  double y_max = 1.0;                   ///< values above are clipped to the top edge
  std::vector<double> threshold_lines;  ///< horizontal dashed lines (e.g. acceptance bounds)
  std::vector<std::string> legend;      ///< free text lines drawn top right
  std::vector<PlotSeries> series;
};

/// Draws the plot (1000 x 560 px) and writes it as PNG to `png_path`. Throws RunError if the
/// file cannot be written.
void writeErrorPlotPng(const ErrorPlot& plot, const std::string& png_path);

}  // namespace marblebot
