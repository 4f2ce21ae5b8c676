#include "drawing.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <vector>

#include "marblebot/core/error.h"

namespace marblebot::report_detail {

const cv::Scalar kTab10[10] = {{180, 119, 31},  {14, 127, 255}, {44, 160, 44},   {40, 39, 214},
                               {189, 103, 148}, {75, 86, 140},  {194, 119, 227}, {127, 127, 127},
                               {34, 189, 188},  {207, 190, 23}};

cv::Mat whitePage(int height_px, int width_px) {
  return cv::Mat(height_px, width_px, CV_8UC3, kWhite);
}

void drawText(cv::Mat& image, const std::string& text, cv::Point origin, double scale,
              const cv::Scalar& colour, int thickness) {
  cv::putText(image, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, colour, thickness, cv::LINE_AA);
}

void drawDashedLine(cv::Mat& image, int x_from, int x_to, int y, const cv::Scalar& colour,
                    int period_px, int dash_px) {
  for (int x = x_from; x < x_to; x += period_px)
    cv::line(image, {x, y}, {std::min(x + dash_px, x_to), y}, colour, 1);
}

std::string numberLabel(const char* pattern, double value) {
  char text[64];
  std::snprintf(text, sizeof text, pattern, value);
  return text;
}

std::string fixedLabel(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

void writePng(const cv::Mat& image, const std::string& path, PngCompression compression) {
  std::vector<int> parameters;
  if (compression == PngCompression::kLevel6) parameters = {cv::IMWRITE_PNG_COMPRESSION, 6};
  std::vector<uchar> bytes;
  bool encoded = false;
  try {
    encoded = cv::imencode(".png", image, bytes, parameters);
  } catch (const cv::Exception& e) {
    throw RunError("cannot write " + path + ": " + e.what());
  }
  if (!encoded) throw RunError("cannot write " + path + ": PNG encoding failed");
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  out.flush();
  if (!out) throw RunError("cannot write " + path);
}

}  // namespace marblebot::report_detail
