#pragma once
// What the charts and pictures of the report library share (private to it): a white page,
// text in one font, dashed lines, the categorical palette, number labels and the PNG writer.
#include <opencv2/core.hpp>

#include <string>

namespace marblebot::report_detail {

const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kWhite(255, 255, 255);
/// Matplotlib's "tab10" colours in OpenCV's BGR order (blue, orange, green, red, purple, ...).
extern const cv::Scalar kTab10[10];

/// A white BGR image.
cv::Mat whitePage(int height_px, int width_px);
/// Text in the one font of every chart (Hershey simplex, anti-aliased); `origin` is the
/// bottom-left corner of the text, `scale` OpenCV's font scale.
void drawText(cv::Mat& image, const std::string& text, cv::Point origin, double scale,
              const cv::Scalar& colour = kBlack, int thickness = 1);
/// A dashed horizontal line at row y from x_from to x_to: a dash of `dash_px` every
/// `period_px`, 1 px thick.
void drawDashedLine(cv::Mat& image, int x_from, int x_to, int y, const cv::Scalar& colour,
                    int period_px, int dash_px);
/// printf-style formatting of one number for a label ("%.3g", "%.1f", ...).
std::string numberLabel(const char* pattern, double value);
/// As printf's "%.*f".
std::string fixedLabel(double value, int decimals);

/// How the PNG is compressed: OpenCV's default (zlib level 1, run-length strategy) or zlib
/// level 6. Charts keep the one they always had, so their files stay the same byte for byte.
enum class PngCompression { kOpenCvDefault, kLevel6 };
/// Encodes `image` as PNG whatever the path's extension and writes it to `path`. Throws
/// RunError naming the path when it cannot.
void writePng(const cv::Mat& image, const std::string& path, PngCompression compression);

}  // namespace marblebot::report_detail
