// Line chart: see include/marblebot/vision/line_chart.h.
#include "marblebot/vision/line_chart.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "marblebot/core/error.h"

namespace marblebot {
namespace {

constexpr int kPanelW = 460, kPanelH = 300, kMarginL = 60, kMarginR = 15, kMarginT = 30,
              kMarginB = 40, kTitleH = 34;
const cv::Scalar kColours[] = {{200, 80, 20},  {30, 30, 210}, {40, 160, 40},
                               {160, 40, 160}, {0, 140, 220}, {90, 90, 90}};

std::string label(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}

void drawPanel(cv::Mat& img, const cv::Rect& area, const LineChart& chart, const LinePanel& p) {
  const cv::Rect plot(area.x + kMarginL, area.y + kMarginT, area.width - kMarginL - kMarginR,
                      area.height - kMarginT - kMarginB);
  double x0 = chart.x.empty() ? 0.0 : *std::min_element(chart.x.begin(), chart.x.end());
  double x1 = chart.x.empty() ? 1.0 : *std::max_element(chart.x.begin(), chart.x.end());
  if (!(x1 > x0)) x1 = x0 + 1.0;
  double y0 = 0.0, y1 = p.reference > 0 ? p.reference * 1.2 : 0.0;
  for (const LineSeries& s : p.series)
    for (double v : s.y)
      if (std::isfinite(v)) y1 = std::max(y1, v), y0 = std::min(y0, v);
  if (!(y1 > y0)) y1 = y0 + 1.0;
  y1 += 0.05 * (y1 - y0);
  auto px = [&](double x, double y) {
    return cv::Point(
        plot.x + static_cast<int>(std::lround((x - x0) / (x1 - x0) * plot.width)),
        plot.y + plot.height - static_cast<int>(std::lround((y - y0) / (y1 - y0) * plot.height)));
  };
  cv::rectangle(img, plot, cv::Scalar(0, 0, 0), 1);
  cv::putText(img, p.title, {area.x + kMarginL, area.y + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  for (int k = 0; k <= 4; ++k) {
    const double y = y0 + (y1 - y0) * k / 4.0;
    const cv::Point a = px(x0, y);
    cv::line(img, a, {plot.x + plot.width, a.y}, cv::Scalar(225, 225, 225), 1);
    cv::putText(img, label(y), {area.x + 5, a.y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.38,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  for (double x : chart.x) {
    const cv::Point a = px(x, y0);
    cv::line(img, a, {a.x, a.y + 4}, cv::Scalar(0, 0, 0), 1);
    cv::putText(img, label(x), {a.x - 8, a.y + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.38,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  int baseline = 0;
  const int label_w =
      cv::getTextSize(chart.x_label, cv::FONT_HERSHEY_SIMPLEX, 0.42, 1, &baseline).width;
  cv::putText(img, chart.x_label,
              {std::max(area.x + 2, plot.x + (plot.width - label_w) / 2), area.y + area.height - 6},
              cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  if (p.reference >= 0 && p.reference <= y1) {
    const int y = px(x0, p.reference).y;
    for (int x = plot.x; x < plot.x + plot.width; x += 10)
      cv::line(img, {x, y}, {std::min(x + 5, plot.x + plot.width), y}, cv::Scalar(0, 0, 0), 1);
  }
  for (std::size_t s = 0; s < p.series.size(); ++s) {
    const cv::Scalar colour = kColours[s % std::size(kColours)];
    const LineSeries& series = p.series[s];
    for (std::size_t i = 0; i < series.y.size() && i < chart.x.size(); ++i) {
      if (!std::isfinite(series.y[i])) continue;
      const cv::Point a = px(chart.x[i], series.y[i]);
      cv::circle(img, a, 3, colour, cv::FILLED, cv::LINE_AA);
      if (i + 1 < series.y.size() && i + 1 < chart.x.size() && std::isfinite(series.y[i + 1]))
        cv::line(img, a, px(chart.x[i + 1], series.y[i + 1]), colour, 2, cv::LINE_AA);
    }
    const cv::Point legend(plot.x + 8, plot.y + 16 + 16 * static_cast<int>(s));
    cv::line(img, legend, {legend.x + 18, legend.y}, colour, 2, cv::LINE_AA);
    cv::putText(img, series.name, {legend.x + 24, legend.y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                colour, 1, cv::LINE_AA);
  }
}

}  // namespace

void writeLineChartPng(const LineChart& chart, const std::string& png_path) {
  const int columns = chart.panels.size() > 1 ? 2 : 1;
  const int rows = static_cast<int>((chart.panels.size() + columns - 1) / columns);
  cv::Mat img(kTitleH + std::max(rows, 1) * kPanelH, columns * kPanelW, CV_8UC3,
              cv::Scalar(255, 255, 255));
  cv::putText(img, chart.title, {10, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.65, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  for (std::size_t i = 0; i < chart.panels.size(); ++i) {
    const cv::Rect area(static_cast<int>(i % columns) * kPanelW,
                        kTitleH + static_cast<int>(i / columns) * kPanelH, kPanelW, kPanelH);
    drawPanel(img, area, chart, chart.panels[i]);
  }
  bool ok = false;
  try {
    ok = cv::imwrite(png_path, img, {cv::IMWRITE_PNG_COMPRESSION, 6});
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw RunError("cannot write the chart " + png_path);
}

}  // namespace marblebot
