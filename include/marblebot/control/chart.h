#pragma once
// A small grouped bar chart written as PNG (drawn with OpenCV, which stays out of this header),
// for the eval subcommands of control and avoidance: one group per category, one bar per series.
#include <string>
#include <vector>

namespace marblebot {

struct ChartSeries {
  std::string name;
  std::vector<double> values;  ///< one per category; NaN leaves a gap
};

struct BarChart {
  std::string title;
  std::string y_label;
  std::vector<std::string> categories;
  std::vector<ChartSeries> series;
  double reference_line = -1.0;  ///< a dashed horizontal line at this value when >= 0
  bool log_scale = false;        ///< log10 y axis (values <= 0 drawn at the bottom)
};

/// Draws the chart and writes it to png_path (any path; the caller commits it). Throws
/// RunError when the image cannot be written.
void writeBarChartPng(const BarChart& chart, const std::string& png_path);

}  // namespace marblebot
