#include "marblebot/localization/error_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "marblebot/core/error.h"

namespace marblebot {
namespace {

const cv::Scalar kPalette[] = {{180, 119, 31},  {14, 127, 255}, {44, 160, 44},   {40, 39, 214},
                               {189, 103, 148}, {75, 86, 140},  {194, 119, 227}, {127, 127, 127},
                               {34, 189, 188},  {207, 190, 23}};

std::string formatTick(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `count` ticks over `span`.
double tickStep(double span, int count) {
  const double raw = span / count;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0})
    if (raw <= m * power) return m * power;
  return 10.0 * power;
}

}  // namespace

void writeErrorPlotPng(const ErrorPlot& plot, const std::string& png_path) {
  const int width = 1000, height = 560, left = 80, right = 20, top = 40, bottom = 50;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  double t_max = 1e-9;
  for (const PlotSeries& s : plot.series)
    for (double t : s.t_s)
      if (std::isfinite(t)) t_max = std::max(t_max, t);
  const double y_max = plot.y_max > 0.0 ? plot.y_max : 1.0;
  const int plot_w = width - left - right, plot_h = height - top - bottom;
  auto px = [&](double t, double v) {
    const double cv_y = std::clamp(v, 0.0, y_max);
    return cv::Point(left + static_cast<int>(std::lround(t / t_max * plot_w)),
                     top + plot_h - static_cast<int>(std::lround(cv_y / y_max * plot_h)));
  };
  const cv::Scalar axis(0, 0, 0), grid(225, 225, 225);
  const double x_step = tickStep(t_max, 10), y_step = tickStep(y_max, 8);
  for (double t = 0.0; t <= t_max + 1e-9; t += x_step) {
    cv::line(image, px(t, 0), px(t, y_max), grid, 1);
    cv::putText(image, formatTick(t), px(t, 0) + cv::Point(-12, 20), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                axis, 1, cv::LINE_AA);
  }
  for (double v = 0.0; v <= y_max + 1e-12; v += y_step) {
    cv::line(image, px(0, v), px(t_max, v), grid, 1);
    cv::putText(image, formatTick(v), px(0, v) + cv::Point(-55, 5), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                axis, 1, cv::LINE_AA);
  }
  for (const double th : plot.threshold_lines) {
    if (!(th > 0.0 && th < y_max)) continue;
    for (int x = left; x < left + plot_w; x += 12)
      cv::line(image, {x, px(0, th).y}, {std::min(x + 6, left + plot_w), px(0, th).y},
               cv::Scalar(0, 0, 200), 1);
  }
  for (const PlotSeries& s : plot.series) {
    const cv::Scalar colour = kPalette[static_cast<std::size_t>(std::abs(s.colour)) % 10];
    const cv::Scalar faint((colour[0] + 2 * 255) / 3, (colour[1] + 2 * 255) / 3,
                           (colour[2] + 2 * 255) / 3);
    const cv::Scalar drawn = s.faint ? faint : colour;
    const std::size_t n = std::min(s.t_s.size(), s.value.size());
    for (std::size_t i = 1; i < n; ++i) {
      if (!std::isfinite(s.value[i - 1]) || !std::isfinite(s.value[i])) continue;
      cv::line(image, px(s.t_s[i - 1], s.value[i - 1]), px(s.t_s[i], s.value[i]), drawn, 1,
               cv::LINE_AA);
    }
  }
  cv::rectangle(image, px(0, y_max), px(t_max, 0), axis, 1);
  cv::putText(image, plot.title, {left, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.6, axis, 1, cv::LINE_AA);
  cv::putText(image, "sim time (s)", {left + plot_w / 2 - 40, height - 12},
              cv::FONT_HERSHEY_SIMPLEX, 0.5, axis, 1, cv::LINE_AA);
  cv::putText(image, plot.y_label, {5, top - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45, axis, 1,
              cv::LINE_AA);
  int y = top + 18;
  for (const std::string& line : plot.legend) {
    cv::putText(image, line, {left + plot_w - 420, y}, cv::FONT_HERSHEY_SIMPLEX, 0.45, axis, 1,
                cv::LINE_AA);
    y += 18;
  }
  bool written = false;
  try {
    written = cv::imwrite(png_path, image);
  } catch (const cv::Exception&) {
    written = false;
  }
  if (!written) throw RunError("cannot write plot " + png_path);
}

}  // namespace marblebot
