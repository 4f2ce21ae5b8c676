// Learning-curve and heat-map PNGs, drawn with cv::line / cv::putText.
#include "marblebot/learning/plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "marblebot/core/error.h"

namespace marblebot::learning {
namespace {

std::string fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

void save(const std::string& path, const cv::Mat& image) {
  // The writer is chosen by the extension; temporary names end in .tmp, so force PNG.
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", image, bytes)) throw RunError(path + ": cannot encode PNG");
  FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) throw RunError(path + ": cannot write");
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size();
  std::fclose(file);
  if (!ok) throw RunError(path + ": cannot write");
}

const cv::Scalar kBlack(0, 0, 0), kGrey(200, 200, 200), kBlue(200, 90, 30), kRed(40, 40, 220),
    kGreen(60, 160, 60);

}  // namespace

void writeLearningCurvePng(const std::string& path, const std::vector<LearningCurvePoint>& curve,
                           double optimal_return, double learned_return) {
  const int width = 900, height = 540, left = 80, right = 30, top = 50, bottom = 60;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  double low = std::min(0.0, optimal_return), high = optimal_return;
  for (const auto& p : curve) {
    low = std::min({low, p.mean_return, p.greedy_return});
    high = std::max({high, p.mean_return, p.greedy_return});
  }
  high += 0.05 * (high - low + 1e-9);
  const int last = curve.empty() ? 1 : std::max(1, curve.back().episode);
  auto px = [&](double episode) { return left + (width - left - right) * episode / last; };
  auto py = [&](double value) {
    return height - bottom - (height - top - bottom) * (value - low) / (high - low);
  };
  for (int k = 0; k <= 5; ++k) {  // grid and axis labels
    const double v = low + (high - low) * k / 5;
    cv::line(image, {left, static_cast<int>(py(v))}, {width - right, static_cast<int>(py(v))},
             kGrey, 1);
    cv::putText(image, fixed(v, 1), {8, static_cast<int>(py(v)) + 5}, cv::FONT_HERSHEY_SIMPLEX,
                0.45, kBlack, 1, cv::LINE_AA);
    const double e = last * k / 5.0;
    cv::putText(image, fixed(e, 0),
                {static_cast<int>(px(e)) - (k == 5 ? 60 : 20), height - bottom + 22},
                cv::FONT_HERSHEY_SIMPLEX, 0.45, kBlack, 1, cv::LINE_AA);
  }
  cv::rectangle(image, {left, top}, {width - right, height - bottom}, kBlack, 1);
  cv::line(image, {left, static_cast<int>(py(optimal_return))},
           {width - right, static_cast<int>(py(optimal_return))}, kRed, 2, cv::LINE_AA);
  for (std::size_t i = 1; i < curve.size(); ++i)
    cv::line(image,
             {static_cast<int>(px(curve[i - 1].episode)),
              static_cast<int>(py(curve[i - 1].mean_return))},
             {static_cast<int>(px(curve[i].episode)), static_cast<int>(py(curve[i].mean_return))},
             kBlue, 2, cv::LINE_AA);
  for (std::size_t i = 1; i < curve.size(); ++i)
    cv::line(image,
             {static_cast<int>(px(curve[i - 1].episode)),
              static_cast<int>(py(curve[i - 1].greedy_return))},
             {static_cast<int>(px(curve[i].episode)), static_cast<int>(py(curve[i].greedy_return))},
             kGreen, 2, cv::LINE_AA);
  cv::putText(image,
              "Q-learning: training return per window (blue), greedy policy's expected return "
              "(green)",
              {left, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.55, kBlack, 1, cv::LINE_AA);
  cv::putText(image,
              "optimal expected " + fixed(optimal_return, 2) + " (red), final greedy policy " +
                  fixed(learned_return, 2),
              {left, 42}, cv::FONT_HERSHEY_SIMPLEX, 0.5, kBlack, 1, cv::LINE_AA);
  cv::putText(image, "episode", {width / 2 - 30, height - 15}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              kBlack, 1, cv::LINE_AA);
  save(path, image);
}

void writeHeatMapPng(const std::string& path, const std::string& title, const std::string& row_name,
                     const std::vector<std::string>& row_labels, const std::string& col_name,
                     const std::vector<std::string>& col_labels,
                     const std::vector<double>& values) {
  const int rows = static_cast<int>(row_labels.size()), cols = static_cast<int>(col_labels.size());
  MB_ASSERT(static_cast<int>(values.size()) == rows * cols, "heat map size mismatch");
  const int cell_w = 110, cell_h = 60, left = 160, top = 80;
  cv::Mat image(top + rows * cell_h + 50, left + cols * cell_w + 30, CV_8UC3,
                cv::Scalar(255, 255, 255));
  const auto [lo_it, hi_it] = std::minmax_element(values.begin(), values.end());
  const double lo = *lo_it, hi = *hi_it;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const double v = values[r * cols + c];
      const double t =
          hi > lo ? (v - lo) / (hi - lo) : 1.0;  // 0 worst (dark blue) .. 1 best (yellow)
      const cv::Scalar colour(static_cast<int>(120 * (1 - t)), static_cast<int>(40 + 200 * t),
                              static_cast<int>(60 + 195 * t));
      const cv::Point corner(left + c * cell_w, top + r * cell_h);
      cv::rectangle(image, corner, corner + cv::Point(cell_w, cell_h), colour, cv::FILLED);
      cv::rectangle(image, corner, corner + cv::Point(cell_w, cell_h), kBlack, 1);
      cv::putText(image, fixed(v, 3), corner + cv::Point(25, 37), cv::FONT_HERSHEY_SIMPLEX, 0.6,
                  t > 0.5 ? kBlack : cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    }
  for (int r = 0; r < rows; ++r)
    cv::putText(image, row_labels[r], {15, top + r * cell_h + 37}, cv::FONT_HERSHEY_SIMPLEX, 0.55,
                kBlack, 1, cv::LINE_AA);
  for (int c = 0; c < cols; ++c)
    cv::putText(image, col_labels[c], {left + c * cell_w + 35, top - 10}, cv::FONT_HERSHEY_SIMPLEX,
                0.55, kBlack, 1, cv::LINE_AA);
  cv::putText(image, title, {15, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.6, kBlack, 1, cv::LINE_AA);
  cv::putText(image, "rows: " + row_name + ", columns: " + col_name, {15, 50},
              cv::FONT_HERSHEY_SIMPLEX, 0.5, kBlack, 1, cv::LINE_AA);
  save(path, image);
}

}  // namespace marblebot::learning
