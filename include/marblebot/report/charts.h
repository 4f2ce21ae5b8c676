#pragma once
// The charts of the experiments, written as PNG (drawn with OpenCV, which stays out of this
// header): grouped bars (eval control, fuzzy, mission), line panels over distance (eval hough,
// distance), error over sim time (eval localization), ratio per start (eval strategy), the
// Q-learning curve (qlearn) and a heat map (eval qlearning). The robot-stack modules draw
// nothing; the pictures of their results live here (rooms.png: report/rooms_image.h).
//
// Each writer draws the whole chart and writes it to `png_path` (any path: the caller commits
// it; the PNG encoding does not depend on the extension). Each throws RunError when the file
// cannot be written.
#include <string>
#include <utility>
#include <vector>

#include "marblebot/learning/q_learning.h"

namespace marblebot {

// --- Grouped bars: one group per category, one bar per series ------------------------------

struct ChartSeries {
  std::string name;
  std::vector<double> values;  ///< one per category; NaN leaves a gap
};

/// Error bars of one series (e.g. a confidence interval): one (low, high) per category; NaN
/// leaves that bar without one.
using ErrorBars = std::vector<std::pair<double, double>>;

struct BarChart {
  std::string title;
  std::string y_label;
  std::vector<std::string> categories;
  std::vector<ChartSeries> series;
  double reference_line = -1.0;       ///< a dashed horizontal line at this value when >= 0
  bool log_scale = false;             ///< log10 y axis (values <= 0 drawn at the bottom)
  std::vector<ErrorBars> error_bars;  ///< optional: one per series, or empty for none
};

/// 70 px per category (at least 4), 560 px high; category labels rotated under the bars.
void writeBarChartPng(const BarChart& chart, const std::string& png_path);

// --- Line panels: one x axis (e.g. distance bins), one panel per quantity ------------------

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
  std::vector<LinePanel> panels;  ///< stacked in a grid, two per row, so units never share an axis
};

/// 460 x 300 px per panel under a 34 px title.
void writeLineChartPng(const LineChart& chart, const std::string& png_path);

// --- Error over sim time ------------------------------------------------------------------

struct PlotSeries {
  std::vector<double> t_s;    ///< sim seconds
  std::vector<double> value;  ///< same length; non-finite values are gaps
  int colour = 0;             ///< index into a fixed palette (10 colours)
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

/// 1000 x 560 px, x from 0 to the last sample time, y from 0 to y_max.
void writeErrorPlotPng(const ErrorPlot& plot, const std::string& png_path);

// --- Ratio per index ----------------------------------------------------------------------

struct RatioPlotSeries {
  std::string name;
  std::vector<double> y;
};

/// Dots: one series per name, y against index (x = start number), with a horizontal reference
/// line at `reference_y` (e.g. 1.05); the y axis always includes 1. 900 x 500 px.
void writeRatioPlot(const std::vector<RatioPlotSeries>& series, const std::string& title,
                    const std::string& x_label, const std::string& y_label, double reference_y,
                    const std::string& path);

// --- Q-learning ---------------------------------------------------------------------------

/// Learning curve: mean discounted training return per window against episodes (blue), the
/// greedy policy's expected return (green), the optimal expected return as a line (red).
/// 900 x 540 px.
void writeLearningCurvePng(const std::string& path,
                           const std::vector<learning::LearningCurvePoint>& curve,
                           double optimal_return, double learned_return);

/// Heat map of values[row * cols + col] with labels and each cell's value printed; colours
/// from dark blue (lowest) to yellow (highest). values.size() must be rows x cols.
void writeHeatMapPng(const std::string& path, const std::string& title, const std::string& row_name,
                     const std::vector<std::string>& row_labels, const std::string& col_name,
                     const std::vector<std::string>& col_labels, const std::vector<double>& values);

}  // namespace marblebot
