#include "marblebot/control/chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "marblebot/core/error.h"

namespace marblebot {
namespace {

const cv::Scalar kColours[] = {{180, 119, 31}, {14, 127, 255},  {44, 160, 44},
                               {40, 39, 214},  {189, 103, 148}, {75, 86, 140}};
constexpr int kWidthPerCategory = 70;
constexpr int kLeft = 80, kRight = 20, kTop = 50, kBottom = 150, kPlotHeight = 360;

std::string label(double v) {
  char text[32];
  std::snprintf(text, sizeof text, std::abs(v) >= 100 ? "%.0f" : "%.3g", v);
  return text;
}

}  // namespace

void writeBarChartPng(const BarChart& chart, const std::string& png_path) {
  const int n = static_cast<int>(chart.categories.size());
  const int width = kLeft + kRight + std::max(4, n) * kWidthPerCategory;
  const int height = kTop + kPlotHeight + kBottom;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  auto transform = [&](double v) { return chart.log_scale ? std::log10(std::max(v, 1e-12)) : v; };
  double lo = chart.log_scale ? INFINITY : 0.0, hi = chart.log_scale ? -INFINITY : 0.0;
  for (const ChartSeries& s : chart.series)
    for (double v : s.values)
      if (std::isfinite(v) && (!chart.log_scale || v > 0)) {
        lo = std::min(lo, transform(v));
        hi = std::max(hi, transform(v));
      }
  if (chart.reference_line >= 0) hi = std::max(hi, transform(chart.reference_line));
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0, hi = 1;
  if (chart.log_scale) lo = std::floor(lo), hi = std::ceil(hi);
  if (hi <= lo) hi = lo + 1;
  const double margin = chart.log_scale ? 0.0 : 0.05 * (hi - lo);
  hi += margin;
  auto y_of = [&](double v) {
    const double t = (std::clamp(transform(v), lo, hi) - lo) / (hi - lo);
    return kTop + kPlotHeight - static_cast<int>(std::lround(t * kPlotHeight));
  };
  const cv::Scalar black(0, 0, 0), grey(200, 200, 200);
  // Axes and ticks.
  cv::line(image, {kLeft, kTop}, {kLeft, kTop + kPlotHeight}, black, 1);
  cv::line(image, {kLeft, kTop + kPlotHeight}, {width - kRight, kTop + kPlotHeight}, black, 1);
  for (int i = 0; i <= 5; ++i) {
    const double tv = lo + (hi - lo) * i / 5;
    const double v = chart.log_scale ? std::pow(10.0, tv) : tv;
    const int y = y_of(v);
    cv::line(image, {kLeft - 4, y}, {width - kRight, y}, i == 0 ? black : grey, 1);
    cv::putText(image, label(v), {4, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, black, 1, cv::LINE_AA);
  }
  cv::putText(image, chart.title, {kLeft, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.55, black, 1,
              cv::LINE_AA);
  cv::putText(image, chart.y_label, {4, kTop - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.4, black, 1,
              cv::LINE_AA);
  // Bars.
  const int m = std::max<int>(1, static_cast<int>(chart.series.size()));
  const int bar = std::max(3, (kWidthPerCategory - 14) / m);
  for (int c = 0; c < n; ++c) {
    const int x0 = kLeft + c * kWidthPerCategory + 7;
    for (int s = 0; s < static_cast<int>(chart.series.size()); ++s) {
      const auto& values = chart.series[s].values;
      if (c >= static_cast<int>(values.size()) || !std::isfinite(values[c])) continue;
      const int y = y_of(values[c]);
      cv::rectangle(
          image, cv::Point(x0 + s * bar, y),
          cv::Point(x0 + (s + 1) * bar - 1, y_of(chart.log_scale ? std::pow(10.0, lo) : 0.0)),
          kColours[s % 6], cv::FILLED);
    }
    // Category label, rotated by writing it into a small image.
    const std::string& text = chart.categories[c];
    int base = 0;
    const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.38, 1, &base);
    cv::Mat label_img(size.height + base + 2, size.width + 2, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(label_img, text, {1, size.height + 1}, cv::FONT_HERSHEY_SIMPLEX, 0.38, black, 1,
                cv::LINE_AA);
    cv::Mat rotated;
    cv::rotate(label_img, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int lx = x0 + kWidthPerCategory / 2 - rotated.cols / 2 - 7;
    const int ly = kTop + kPlotHeight + 6;
    const int h = std::min(rotated.rows, height - ly - 1);
    const int w = std::min(rotated.cols, width - lx - 1);
    if (h > 0 && w > 0 && lx >= 0)
      rotated(cv::Rect(0, rotated.rows - h, w, h)).copyTo(image(cv::Rect(lx, ly, w, h)));
  }
  if (chart.reference_line >= 0) {
    const int y = y_of(chart.reference_line);
    for (int x = kLeft; x < width - kRight; x += 12)
      cv::line(image, {x, y}, {std::min(x + 6, width - kRight), y}, {0, 0, 200}, 1);
  }
  // Legend.
  for (int s = 0; s < static_cast<int>(chart.series.size()); ++s) {
    const int x = width - kRight - 180, y = kTop + 10 + 18 * s;
    cv::rectangle(image, cv::Point(x, y - 9), cv::Point(x + 12, y + 1), kColours[s % 6],
                  cv::FILLED);
    cv::putText(image, chart.series[s].name, {x + 18, y}, cv::FONT_HERSHEY_SIMPLEX, 0.4, black, 1,
                cv::LINE_AA);
  }
  bool ok = false;
  try {
    ok = cv::imwrite(png_path, image, {cv::IMWRITE_PNG_COMPRESSION, 6});
  } catch (const cv::Exception& e) {
    throw RunError("cannot write " + png_path + ": " + e.what());
  }
  if (!ok) throw RunError("cannot write " + png_path);
}

}  // namespace marblebot
