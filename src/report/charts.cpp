// The charts of report/charts.h. Each kind keeps its own layout constants; the page, text,
// dashes, palette and PNG writer are drawing.h's.
#include "marblebot/report/charts.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "drawing.h"
#include "marblebot/core/error.h"

namespace marblebot {
namespace {

using report_detail::drawDashedLine;
using report_detail::drawText;
using report_detail::fixedLabel;
using report_detail::kBlack;
using report_detail::kTab10;
using report_detail::kWhite;
using report_detail::numberLabel;
using report_detail::PngCompression;
using report_detail::whitePage;
using report_detail::writePng;

const cv::Scalar kGridGrey(225, 225, 225);
const cv::Scalar kBoundRed(0, 0, 200);  // dashed acceptance bounds

// --- Bar chart ------------------------------------------------------------------------------

constexpr int kBarCategoryPx = 70;
constexpr int kBarLeft = 80, kBarRight = 20, kBarTop = 50, kBarBottom = 150, kBarPlotPx = 360;
constexpr int kBarColours = 6;  // the first six of tab10, cycled

std::string barLabel(double v) {
  return numberLabel(std::abs(v) >= 100 ? "%.0f" : "%.3g", v);
}

// The bar chart's y axis: values -> rows, linear from 0 (5% headroom) or log10 over whole
// decades.
class BarAxis {
 public:
  explicit BarAxis(const BarChart& chart) : log_(chart.log_scale) {
    lo_ = log_ ? INFINITY : 0.0, hi_ = log_ ? -INFINITY : 0.0;
    for (const ChartSeries& s : chart.series)
      for (double v : s.values) include(v);
    for (const ErrorBars& bars : chart.error_bars)
      for (const auto& [low, high] : bars) include(low), include(high);
    if (chart.reference_line >= 0) hi_ = std::max(hi_, transform(chart.reference_line));
    if (!std::isfinite(lo_) || !std::isfinite(hi_)) lo_ = 0, hi_ = 1;
    if (log_) lo_ = std::floor(lo_), hi_ = std::ceil(hi_);
    if (hi_ <= lo_) hi_ = lo_ + 1;
    hi_ += log_ ? 0.0 : 0.05 * (hi_ - lo_);
  }
  int row(double v) const {
    const double t = (std::clamp(transform(v), lo_, hi_) - lo_) / (hi_ - lo_);
    return kBarTop + kBarPlotPx - static_cast<int>(std::lround(t * kBarPlotPx));
  }
  /// The value of tick i of 0..5, evenly spaced in the transformed scale.
  double tick(int i) const {
    const double tv = lo_ + (hi_ - lo_) * i / 5;
    return log_ ? std::pow(10.0, tv) : tv;
  }
  /// Where bars start: 0, or the bottom decade on a log axis.
  double base() const { return log_ ? std::pow(10.0, lo_) : 0.0; }

 private:
  double transform(double v) const { return log_ ? std::log10(std::max(v, 1e-12)) : v; }
  void include(double v) {
    if (!std::isfinite(v) || (log_ && v <= 0)) return;
    lo_ = std::min(lo_, transform(v));
    hi_ = std::max(hi_, transform(v));
  }
  bool log_;
  double lo_, hi_;
};

void drawBarAxes(cv::Mat& image, const BarChart& chart, const BarAxis& axis) {
  const int width = image.cols;
  const cv::Scalar grey(200, 200, 200);
  cv::line(image, {kBarLeft, kBarTop}, {kBarLeft, kBarTop + kBarPlotPx}, kBlack, 1);
  cv::line(image, {kBarLeft, kBarTop + kBarPlotPx}, {width - kBarRight, kBarTop + kBarPlotPx},
           kBlack, 1);
  for (int i = 0; i <= 5; ++i) {
    const double v = axis.tick(i);
    const int y = axis.row(v);
    cv::line(image, {kBarLeft - 4, y}, {width - kBarRight, y}, i == 0 ? kBlack : grey, 1);
    drawText(image, barLabel(v), {4, y + 4}, 0.4);
  }
  drawText(image, chart.title, {kBarLeft, 25}, 0.55);
  drawText(image, chart.y_label, {4, kBarTop - 10}, 0.4);
}

// A category's label, rotated by writing it into a small image, under its group of bars.
void drawCategoryLabel(cv::Mat& image, const std::string& text, int x0) {
  int base = 0;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.38, 1, &base);
  cv::Mat label = whitePage(size.height + base + 2, size.width + 2);
  drawText(label, text, {1, size.height + 1}, 0.38);
  cv::Mat rotated;
  cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int lx = x0 + kBarCategoryPx / 2 - rotated.cols / 2 - 7;
  const int ly = kBarTop + kBarPlotPx + 6;
  const int h = std::min(rotated.rows, image.rows - ly - 1);
  const int w = std::min(rotated.cols, image.cols - lx - 1);
  if (h > 0 && w > 0 && lx >= 0)
    rotated(cv::Rect(0, rotated.rows - h, w, h)).copyTo(image(cv::Rect(lx, ly, w, h)));
}

// An error bar (whisker with caps) over the bar from x0 to x1, when series s has one here.
void drawErrorBar(cv::Mat& image, const BarChart& chart, int s, int c, int x0, int x1,
                  const BarAxis& axis) {
  if (s >= static_cast<int>(chart.error_bars.size()) ||
      c >= static_cast<int>(chart.error_bars[s].size()))
    return;
  const double low = chart.error_bars[s][c].first, high = chart.error_bars[s][c].second;
  if (!std::isfinite(low) || !std::isfinite(high)) return;
  const int x = (x0 + x1) / 2, cap = std::max(1, (x1 - x0) / 4);
  cv::line(image, {x, axis.row(low)}, {x, axis.row(high)}, kBlack, 1);
  for (double v : {low, high})
    cv::line(image, {x - cap, axis.row(v)}, {x + cap, axis.row(v)}, kBlack, 1);
}

void drawBars(cv::Mat& image, const BarChart& chart, const BarAxis& axis) {
  const int series_count = static_cast<int>(chart.series.size());
  const int bar = std::max(3, (kBarCategoryPx - 14) / std::max(1, series_count));
  for (int c = 0; c < static_cast<int>(chart.categories.size()); ++c) {
    const int x0 = kBarLeft + c * kBarCategoryPx + 7;
    for (int s = 0; s < series_count; ++s) {
      const auto& values = chart.series[s].values;
      if (c >= static_cast<int>(values.size()) || !std::isfinite(values[c])) continue;
      cv::rectangle(image, cv::Point(x0 + s * bar, axis.row(values[c])),
                    cv::Point(x0 + (s + 1) * bar - 1, axis.row(axis.base())),
                    kTab10[s % kBarColours], cv::FILLED);
      drawErrorBar(image, chart, s, c, x0 + s * bar, x0 + (s + 1) * bar - 1, axis);
    }
    drawCategoryLabel(image, chart.categories[c], x0);
  }
}

void drawBarLegend(cv::Mat& image, const BarChart& chart) {
  for (int s = 0; s < static_cast<int>(chart.series.size()); ++s) {
    const int x = image.cols - kBarRight - 180, y = kBarTop + 10 + 18 * s;
    cv::rectangle(image, cv::Point(x, y - 9), cv::Point(x + 12, y + 1), kTab10[s % kBarColours],
                  cv::FILLED);
    drawText(image, chart.series[s].name, {x + 18, y}, 0.4);
  }
}

// --- Line chart -----------------------------------------------------------------------------

constexpr int kPanelW = 460, kPanelH = 300, kPanelLeft = 60, kPanelRight = 15, kPanelTop = 30,
              kPanelBottom = 40, kLineTitleH = 34;
const cv::Scalar kLineColours[] = {{200, 80, 20},  {30, 30, 210}, {40, 160, 40},
                                   {160, 40, 160}, {0, 140, 220}, {90, 90, 90}};

// A panel's plot area and its data -> pixel mapping: x over the chart's x range, y from
// min(0, data) to the data's (or 1.2 x the reference's) maximum plus 5%.
struct PanelFrame {
  PanelFrame(const cv::Rect& area, const LineChart& chart, const LinePanel& p)
      : plot(area.x + kPanelLeft, area.y + kPanelTop, area.width - kPanelLeft - kPanelRight,
             area.height - kPanelTop - kPanelBottom) {
    x0 = chart.x.empty() ? 0.0 : *std::min_element(chart.x.begin(), chart.x.end());
    x1 = chart.x.empty() ? 1.0 : *std::max_element(chart.x.begin(), chart.x.end());
    if (!(x1 > x0)) x1 = x0 + 1.0;
    y0 = 0.0, y1 = p.reference > 0 ? p.reference * 1.2 : 0.0;
    for (const LineSeries& s : p.series)
      for (double v : s.y)
        if (std::isfinite(v)) y1 = std::max(y1, v), y0 = std::min(y0, v);
    if (!(y1 > y0)) y1 = y0 + 1.0;
    y1 += 0.05 * (y1 - y0);
  }
  cv::Point px(double x, double y) const {
    return cv::Point(
        plot.x + static_cast<int>(std::lround((x - x0) / (x1 - x0) * plot.width)),
        plot.y + plot.height - static_cast<int>(std::lround((y - y0) / (y1 - y0) * plot.height)));
  }
  cv::Rect plot;
  double x0, x1, y0, y1;
};

void drawPanelAxes(cv::Mat& img, const cv::Rect& area, const PanelFrame& f, const LineChart& chart,
                   const LinePanel& p) {
  cv::rectangle(img, f.plot, kBlack, 1);
  drawText(img, p.title, {area.x + kPanelLeft, area.y + 20}, 0.5);
  for (int k = 0; k <= 4; ++k) {
    const double y = f.y0 + (f.y1 - f.y0) * k / 4.0;
    const cv::Point a = f.px(f.x0, y);
    cv::line(img, a, {f.plot.x + f.plot.width, a.y}, kGridGrey, 1);
    drawText(img, numberLabel("%.3g", y), {area.x + 5, a.y + 4}, 0.38);
  }
  for (double x : chart.x) {
    const cv::Point a = f.px(x, f.y0);
    cv::line(img, a, {a.x, a.y + 4}, kBlack, 1);
    drawText(img, numberLabel("%.3g", x), {a.x - 8, a.y + 18}, 0.38);
  }
  int baseline = 0;
  const int label_w =
      cv::getTextSize(chart.x_label, cv::FONT_HERSHEY_SIMPLEX, 0.42, 1, &baseline).width;
  drawText(
      img, chart.x_label,
      {std::max(area.x + 2, f.plot.x + (f.plot.width - label_w) / 2), area.y + area.height - 6},
      0.42);
  if (p.reference >= 0 && p.reference <= f.y1)
    drawDashedLine(img, f.plot.x, f.plot.x + f.plot.width, f.px(f.x0, p.reference).y, kBlack, 10,
                   5);
}

void drawPanelSeries(cv::Mat& img, const PanelFrame& f, const LineChart& chart,
                     const LinePanel& p) {
  for (std::size_t s = 0; s < p.series.size(); ++s) {
    const cv::Scalar colour = kLineColours[s % std::size(kLineColours)];
    const LineSeries& series = p.series[s];
    for (std::size_t i = 0; i < series.y.size() && i < chart.x.size(); ++i) {
      if (!std::isfinite(series.y[i])) continue;
      const cv::Point a = f.px(chart.x[i], series.y[i]);
      cv::circle(img, a, 3, colour, cv::FILLED, cv::LINE_AA);
      if (i + 1 < series.y.size() && i + 1 < chart.x.size() && std::isfinite(series.y[i + 1]))
        cv::line(img, a, f.px(chart.x[i + 1], series.y[i + 1]), colour, 2, cv::LINE_AA);
    }
    const cv::Point legend(f.plot.x + 8, f.plot.y + 16 + 16 * static_cast<int>(s));
    cv::line(img, legend, {legend.x + 18, legend.y}, colour, 2, cv::LINE_AA);
    drawText(img, series.name, {legend.x + 24, legend.y + 4}, 0.4, colour);
  }
}

// --- Error over time ------------------------------------------------------------------------

// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `count` ticks over `span`.
double tickStep(double span, int count) {
  const double raw = span / count;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0})
    if (raw <= m * power) return m * power;
  return 10.0 * power;
}

constexpr int kErrorW = 1000, kErrorH = 560, kErrorLeft = 80, kErrorRight = 20, kErrorTop = 40,
              kErrorBottom = 50;
constexpr int kErrorPlotW = kErrorW - kErrorLeft - kErrorRight;
constexpr int kErrorPlotH = kErrorH - kErrorTop - kErrorBottom;

// Sim seconds and values -> pixels: x from 0 to t_max, y from 0 to y_max (clipped).
struct TimeFrame {
  double t_max, y_max;
  cv::Point px(double t, double v) const {
    const double y = std::clamp(v, 0.0, y_max);
    return cv::Point(
        kErrorLeft + static_cast<int>(std::lround(t / t_max * kErrorPlotW)),
        kErrorTop + kErrorPlotH - static_cast<int>(std::lround(y / y_max * kErrorPlotH)));
  }
};

void drawTimeGrid(cv::Mat& image, const TimeFrame& f) {
  const double x_step = tickStep(f.t_max, 10), y_step = tickStep(f.y_max, 8);
  for (double t = 0.0; t <= f.t_max + 1e-9; t += x_step) {
    cv::line(image, f.px(t, 0), f.px(t, f.y_max), kGridGrey, 1);
    drawText(image, numberLabel("%g", t), f.px(t, 0) + cv::Point(-12, 20), 0.45);
  }
  for (double v = 0.0; v <= f.y_max + 1e-12; v += y_step) {
    cv::line(image, f.px(0, v), f.px(f.t_max, v), kGridGrey, 1);
    drawText(image, numberLabel("%g", v), f.px(0, v) + cv::Point(-55, 5), 0.45);
  }
}

void drawTimeSeries(cv::Mat& image, const TimeFrame& f, const PlotSeries& s) {
  const cv::Scalar colour = kTab10[static_cast<std::size_t>(std::abs(s.colour)) % 10];
  const cv::Scalar faint((colour[0] + 2 * 255) / 3, (colour[1] + 2 * 255) / 3,
                         (colour[2] + 2 * 255) / 3);
  const cv::Scalar drawn = s.faint ? faint : colour;
  const std::size_t n = std::min(s.t_s.size(), s.value.size());
  for (std::size_t i = 1; i < n; ++i) {
    if (!std::isfinite(s.value[i - 1]) || !std::isfinite(s.value[i])) continue;
    cv::line(image, f.px(s.t_s[i - 1], s.value[i - 1]), f.px(s.t_s[i], s.value[i]), drawn, 1,
             cv::LINE_AA);
  }
}

// --- Ratio plot -----------------------------------------------------------------------------

const cv::Scalar kDarkText(20, 20, 20);

// Index and value -> pixels: the index spread over the width, y over the values, 1 and the
// reference, with 5% padding.
struct RatioFrame {
  static constexpr int kW = 900, kH = 500, kLeft = 70, kRight = 20, kTop = 40, kBottom = 50;
  RatioFrame(const std::vector<RatioPlotSeries>& series, double reference_y)
      : y_min(reference_y), y_max(reference_y) {
    for (const RatioPlotSeries& s : series) {
      count = std::max(count, s.y.size());
      for (double y : s.y)
        if (std::isfinite(y)) y_min = std::min(y_min, y), y_max = std::max(y_max, y);
    }
    y_min = std::min(y_min, 1.0);
    if (y_max - y_min < 1e-6) y_max = y_min + 0.1;
    const double pad = 0.05 * (y_max - y_min);
    y_min -= pad, y_max += pad;
  }
  cv::Point px(double i, double y) const {
    const double fx = count > 1 ? i / (count - 1) : 0.5;
    return cv::Point(
        kLeft + static_cast<int>(fx * (kW - kLeft - kRight)),
        kTop + static_cast<int>((y_max - y) / (y_max - y_min) * (kH - kTop - kBottom)));
  }
  std::size_t count = 1;
  double y_min, y_max;
};

// --- Q-learning -----------------------------------------------------------------------------

const cv::Scalar kCurveGrey(200, 200, 200), kCurveBlue(200, 90, 30), kCurveRed(40, 40, 220),
    kCurveGreen(60, 160, 60);

// Episodes and returns -> pixels (fractional; the caller truncates, as the curve always has).
struct CurveFrame {
  static constexpr int kW = 900, kH = 540, kLeft = 80, kRight = 30, kTop = 50, kBottom = 60;
  CurveFrame(const std::vector<learning::LearningCurvePoint>& curve, double optimal_return)
      : low(std::min(0.0, optimal_return)), high(optimal_return) {
    for (const auto& p : curve) {
      low = std::min({low, p.mean_return, p.greedy_return});
      high = std::max({high, p.mean_return, p.greedy_return});
    }
    high += 0.05 * (high - low + 1e-9);
    last = curve.empty() ? 1 : std::max(1, curve.back().episode);
  }
  double px(double episode) const { return kLeft + (kW - kLeft - kRight) * episode / last; }
  double py(double value) const {
    return kH - kBottom - (kH - kTop - kBottom) * (value - low) / (high - low);
  }
  cv::Point at(double episode, double value) const {
    return {static_cast<int>(px(episode)), static_cast<int>(py(value))};
  }
  double low, high;
  int last;
};

void drawCurveGrid(cv::Mat& image, const CurveFrame& f) {
  for (int k = 0; k <= 5; ++k) {
    const double v = f.low + (f.high - f.low) * k / 5;
    const int y = static_cast<int>(f.py(v));
    cv::line(image, {CurveFrame::kLeft, y}, {CurveFrame::kW - CurveFrame::kRight, y}, kCurveGrey,
             1);
    drawText(image, fixedLabel(v, 1), {8, y + 5}, 0.45);
    const double e = f.last * k / 5.0;
    drawText(
        image, fixedLabel(e, 0),
        {static_cast<int>(f.px(e)) - (k == 5 ? 60 : 20), CurveFrame::kH - CurveFrame::kBottom + 22},
        0.45);
  }
  cv::rectangle(image, {CurveFrame::kLeft, CurveFrame::kTop},
                {CurveFrame::kW - CurveFrame::kRight, CurveFrame::kH - CurveFrame::kBottom}, kBlack,
                1);
}

}  // namespace

void writeBarChartPng(const BarChart& chart, const std::string& png_path) {
  const int width = kBarLeft + kBarRight +
                    std::max(4, static_cast<int>(chart.categories.size())) * kBarCategoryPx;
  cv::Mat image = whitePage(kBarTop + kBarPlotPx + kBarBottom, width);
  const BarAxis axis(chart);
  drawBarAxes(image, chart, axis);
  drawBars(image, chart, axis);
  if (chart.reference_line >= 0)
    drawDashedLine(image, kBarLeft, width - kBarRight, axis.row(chart.reference_line), kBoundRed,
                   12, 6);
  drawBarLegend(image, chart);
  writePng(image, png_path, PngCompression::kLevel6);
}

void writeLineChartPng(const LineChart& chart, const std::string& png_path) {
  const int columns = chart.panels.size() > 1 ? 2 : 1;
  const int rows = static_cast<int>((chart.panels.size() + columns - 1) / columns);
  cv::Mat img = whitePage(kLineTitleH + std::max(rows, 1) * kPanelH, columns * kPanelW);
  drawText(img, chart.title, {10, 24}, 0.65);
  for (std::size_t i = 0; i < chart.panels.size(); ++i) {
    const cv::Rect area(static_cast<int>(i % columns) * kPanelW,
                        kLineTitleH + static_cast<int>(i / columns) * kPanelH, kPanelW, kPanelH);
    const PanelFrame frame(area, chart, chart.panels[i]);
    drawPanelAxes(img, area, frame, chart, chart.panels[i]);
    drawPanelSeries(img, frame, chart, chart.panels[i]);
  }
  writePng(img, png_path, PngCompression::kLevel6);
}

void writeErrorPlotPng(const ErrorPlot& plot, const std::string& png_path) {
  cv::Mat image = whitePage(kErrorH, kErrorW);
  double t_max = 1e-9;
  for (const PlotSeries& s : plot.series)
    for (double t : s.t_s)
      if (std::isfinite(t)) t_max = std::max(t_max, t);
  const TimeFrame f{t_max, plot.y_max > 0.0 ? plot.y_max : 1.0};
  drawTimeGrid(image, f);
  for (const double th : plot.threshold_lines)
    if (th > 0.0 && th < f.y_max)
      drawDashedLine(image, kErrorLeft, kErrorLeft + kErrorPlotW, f.px(0, th).y, kBoundRed, 12, 6);
  for (const PlotSeries& s : plot.series) drawTimeSeries(image, f, s);
  cv::rectangle(image, f.px(0, f.y_max), f.px(f.t_max, 0), kBlack, 1);
  drawText(image, plot.title, {kErrorLeft, 25}, 0.6);
  drawText(image, "sim time (s)", {kErrorLeft + kErrorPlotW / 2 - 40, kErrorH - 12}, 0.5);
  drawText(image, plot.y_label, {5, kErrorTop - 8}, 0.45);
  int y = kErrorTop + 18;
  for (const std::string& line : plot.legend) {
    drawText(image, line, {kErrorLeft + kErrorPlotW - 420, y}, 0.45);
    y += 18;
  }
  writePng(image, png_path, PngCompression::kOpenCvDefault);
}

void writeRatioPlot(const std::vector<RatioPlotSeries>& series, const std::string& title,
                    const std::string& x_label, const std::string& y_label, double reference_y,
                    const std::string& path) {
  using F = RatioFrame;
  cv::Mat image = whitePage(F::kH, F::kW);
  const F f(series, reference_y);
  cv::rectangle(image, {F::kLeft, F::kTop}, {F::kW - F::kRight, F::kH - F::kBottom}, kBlack, 1);
  for (int t = 0; t <= 4; ++t) {
    const double y = f.y_min + (f.y_max - f.y_min) * t / 4;
    const cv::Point p = f.px(0, y);
    cv::line(image, {F::kLeft - 4, p.y}, {F::kLeft, p.y}, kBlack);
    drawText(image, numberLabel("%.3f", y), {4, p.y + 4}, 0.4, kDarkText);
  }
  const cv::Point r0 = f.px(0, reference_y),
                  r1 = f.px(static_cast<double>(f.count - 1), reference_y);
  cv::line(image, {F::kLeft, r0.y}, {F::kW - F::kRight, r1.y}, cv::Scalar(150, 150, 150), 1,
           cv::LINE_AA);
  const cv::Scalar colours[] = {cv::Scalar(200, 90, 20), cv::Scalar(0, 140, 255),
                                cv::Scalar(60, 170, 40), cv::Scalar(200, 40, 200)};
  for (std::size_t k = 0; k < series.size(); ++k) {
    const cv::Scalar colour = colours[k % 4];
    for (std::size_t i = 0; i < series[k].y.size(); ++i)
      if (std::isfinite(series[k].y[i]))
        cv::circle(image, f.px(static_cast<double>(i), series[k].y[i]), 3, colour, cv::FILLED,
                   cv::LINE_AA);
    drawText(image, series[k].name, {F::kLeft + 10 + 120 * static_cast<int>(k), F::kTop - 8}, 0.5,
             colour, 2);
  }
  drawText(image, title, {F::kLeft + 260, F::kTop - 8}, 0.5, kDarkText);
  drawText(image, x_label, {F::kW / 2 - 60, F::kH - 15}, 0.5, kDarkText);
  drawText(image, y_label, {4, F::kTop - 20}, 0.45, kDarkText);
  writePng(image, path, PngCompression::kOpenCvDefault);
}

void writeLearningCurvePng(const std::string& path,
                           const std::vector<learning::LearningCurvePoint>& curve,
                           double optimal_return, double learned_return) {
  using F = CurveFrame;
  cv::Mat image = whitePage(F::kH, F::kW);
  const F f(curve, optimal_return);
  drawCurveGrid(image, f);
  const int optimal_y = static_cast<int>(f.py(optimal_return));
  cv::line(image, {F::kLeft, optimal_y}, {F::kW - F::kRight, optimal_y}, kCurveRed, 2, cv::LINE_AA);
  for (std::size_t i = 1; i < curve.size(); ++i)
    cv::line(image, f.at(curve[i - 1].episode, curve[i - 1].mean_return),
             f.at(curve[i].episode, curve[i].mean_return), kCurveBlue, 2, cv::LINE_AA);
  for (std::size_t i = 1; i < curve.size(); ++i)
    cv::line(image, f.at(curve[i - 1].episode, curve[i - 1].greedy_return),
             f.at(curve[i].episode, curve[i].greedy_return), kCurveGreen, 2, cv::LINE_AA);
  drawText(image,
           "Q-learning: training return per window (blue), greedy policy's expected return "
           "(green)",
           {F::kLeft, 22}, 0.55);
  drawText(image,
           "optimal expected " + fixedLabel(optimal_return, 2) + " (red), final greedy policy " +
               fixedLabel(learned_return, 2),
           {F::kLeft, 42}, 0.5);
  drawText(image, "episode", {F::kW / 2 - 30, F::kH - 15}, 0.5);
  writePng(image, path, PngCompression::kOpenCvDefault);
}

void writeHeatMapPng(const std::string& path, const std::string& title, const std::string& row_name,
                     const std::vector<std::string>& row_labels, const std::string& col_name,
                     const std::vector<std::string>& col_labels,
                     const std::vector<double>& values) {
  const int rows = static_cast<int>(row_labels.size()), cols = static_cast<int>(col_labels.size());
  MB_ASSERT(static_cast<int>(values.size()) == rows * cols && !values.empty(),
            "heat map size mismatch");
  const int cell_w = 110, cell_h = 60, left = 160, top = 80;
  cv::Mat image = whitePage(top + rows * cell_h + 50, left + cols * cell_w + 30);
  const auto [lo_it, hi_it] = std::minmax_element(values.begin(), values.end());
  const double lo = *lo_it, hi = *hi_it;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const double v = values[r * cols + c];
      const double t = hi > lo ? (v - lo) / (hi - lo) : 1.0;  // 0 worst (dark blue) .. 1 best
      const cv::Scalar colour(static_cast<int>(120 * (1 - t)), static_cast<int>(40 + 200 * t),
                              static_cast<int>(60 + 195 * t));
      const cv::Point corner(left + c * cell_w, top + r * cell_h);
      cv::rectangle(image, corner, corner + cv::Point(cell_w, cell_h), colour, cv::FILLED);
      cv::rectangle(image, corner, corner + cv::Point(cell_w, cell_h), kBlack, 1);
      drawText(image, fixedLabel(v, 3), corner + cv::Point(25, 37), 0.6, t > 0.5 ? kBlack : kWhite);
    }
  for (int r = 0; r < rows; ++r) drawText(image, row_labels[r], {15, top + r * cell_h + 37}, 0.55);
  for (int c = 0; c < cols; ++c)
    drawText(image, col_labels[c], {left + c * cell_w + 35, top - 10}, 0.55);
  drawText(image, title, {15, 25}, 0.6);
  drawText(image, "rows: " + row_name + ", columns: " + col_name, {15, 50}, 0.5);
  writePng(image, path, PngCompression::kOpenCvDefault);
}

}  // namespace marblebot
