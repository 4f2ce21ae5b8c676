#pragma once
// A small line chart written as PNG (drawn with OpenCV, which stays out of this header), for the
// vision evals: one x axis (e.g. distance bins), several series, each on its own panel so that
// quantities of different units do not share an axis.
#include <string>
#include <vector>

namespace marblebot {

struct LineSeries {
  std::string name;
  std::vector<double> y;  ///< one per x; NaN leaves a gap
};

struct LinePanel {
  std::string title;               ///< with its unit, e.g. "distance MAE (%)"
  std::vector<LineSeries> series;  ///< drawn in distinct colours, with a legend
  double reference = -1.0;         ///< dashed horizontal line (an acceptance bound) when >= 0
};

struct LineChart {
  std::string title;
  std::string x_label;
  std::vector<double> x;
  std::vector<LinePanel> panels;  ///< stacked in a grid, two per row
};

/// Draws the chart into png_path (the caller commits it). Throws RunError when the image
/// cannot be written.
void writeLineChartPng(const LineChart& chart, const std::string& png_path);

}  // namespace marblebot
