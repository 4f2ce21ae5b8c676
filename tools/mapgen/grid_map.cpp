#include "grid_map.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <opencv2/imgcodecs.hpp>

namespace marblebot::mapgen {
namespace fs = std::filesystem;

std::string formatNumber(double value) {
  if (std::abs(value) < 5e-6) value = 0.0;  // no "-0.0"
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.5f", value);
  std::string text = buffer;
  while (text.back() == '0' && text[text.size() - 2] != '.') text.pop_back();
  return text;
}

std::string gridMapYaml(const GridMap& map, const std::string& image_name,
                        const std::string& glass_name) {
  std::string text = "image: " + image_name + "\n" +
                     "resolution: " + formatNumber(map.resolution_m) + "\n" + "origin: [" +
                     formatNumber(map.origin.x) + ", " + formatNumber(map.origin.y) +
                     ", 0.0]\n"
                     "negate: 0\n"
                     "occupied_thresh: 0.65\n"
                     "free_thresh: 0.196\n";
  if (map.start) {
    text += "start: [" + formatNumber(map.start->x) + ", " + formatNumber(map.start->y) + ", " +
            formatNumber(map.start->theta) + "]\n";
  }
  if (!glass_name.empty()) text += "glass_image: " + glass_name + "\n";
  return text;
}

std::string writeGridMap(const GridMap& map, const fs::path& dir, const std::string& name) {
  const fs::path base = dir / name;
  std::error_code ec;
  fs::create_directories(base.parent_path(), ec);
  if (ec) return "cannot create " + base.parent_path().string() + ": " + ec.message();
  const std::vector<int> png_params{cv::IMWRITE_PNG_COMPRESSION, 9};
  const fs::path png = fs::path(base).replace_extension(".png");
  if (!cv::imwrite(png.string(), map.image, png_params)) return "cannot write " + png.string();
  std::string glass_name;
  if (!map.glass.empty()) {
    const fs::path glass_png = fs::path(base.string() + "_glass.png");
    const cv::Mat glass_image = map.glass == 0;  // glass 0 (dark), the rest 255
    if (!cv::imwrite(glass_png.string(), glass_image, png_params))
      return "cannot write " + glass_png.string();
    glass_name = glass_png.filename().string();
  }
  const fs::path yaml = fs::path(base).replace_extension(".yaml");
  std::ofstream file(yaml, std::ios::binary);
  file << gridMapYaml(map, png.filename().string(), glass_name);
  if (!file) return "cannot write " + yaml.string();
  return {};
}

namespace {

[[noreturn]] void fail(const fs::path& path, const std::string& what) {
  throw std::runtime_error(path.string() + ": " + what);
}

struct PlanHeader {
  fs::path image;
  double resolution_m = 0.05;
  Point origin;
  bool negate = false;
  double occupied_thresh = kOccupiedThresh;
  double free_thresh = kFreeThresh;
  std::optional<Pose> start;
};

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  const auto last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}

double parseNumber(const fs::path& path, const std::string& key, const std::string& text) {
  std::istringstream in(text);
  double value = 0.0;
  std::string rest;
  if (!(in >> value) || (in >> rest) || !std::isfinite(value)) {
    fail(path, "key '" + key + "' has value '" + text + "' (expected a number)");
  }
  return value;
}

std::vector<double> parseList(const fs::path& path, const std::string& key, const std::string& text,
                              std::size_t size) {
  if (text.size() < 2 || text.front() != '[' || text.back() != ']') {
    fail(path, "key '" + key + "' has value '" + text + "' (expected [a, b, c])");
  }
  std::vector<double> values;
  std::stringstream items(text.substr(1, text.size() - 2));
  for (std::string item; std::getline(items, item, ',');) {
    values.push_back(parseNumber(path, key, trim(item)));
  }
  if (values.size() != size) {
    fail(path, "key '" + key + "' has " + std::to_string(values.size()) + " numbers (expected " +
                   std::to_string(size) + ")");
  }
  return values;
}

void applyKey(PlanHeader& header, const fs::path& path, const std::string& key,
              const std::string& value) {
  if (key == "image") {
    header.image = value;
  } else if (key == "resolution") {
    header.resolution_m = parseNumber(path, key, value);
  } else if (key == "origin") {
    const std::vector<double> o = parseList(path, key, value, 3);
    header.origin = {o[0], o[1]};
  } else if (key == "negate") {
    header.negate = value == "1" || value == "true";
  } else if (key == "occupied_thresh") {
    header.occupied_thresh = parseNumber(path, key, value);
  } else if (key == "free_thresh") {
    header.free_thresh = parseNumber(path, key, value);
  } else if (key == "start") {
    const std::vector<double> s = parseList(path, key, value, 3);
    header.start = Pose{s[0], s[1], s[2]};
  } else if (key != "mode") {
    fail(path, "unknown key '" + key + "'");
  }
}

// The subset of map_server YAML that map files use: one `key: value` per line.
PlanHeader readHeader(const fs::path& path) {
  std::ifstream file(path);
  if (!file) fail(path, "cannot read");
  PlanHeader header;
  for (std::string line; std::getline(file, line);) {
    line = trim(line.substr(0, line.find('#')));
    if (line.empty()) continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) fail(path, "line '" + line + "' is not 'key: value'");
    applyKey(header, path, trim(line.substr(0, colon)), trim(line.substr(colon + 1)));
  }
  if (header.image.empty()) fail(path, "missing key 'image'");
  if (!(header.resolution_m > 0.0)) fail(path, "resolution must be > 0");
  if (header.image.is_relative()) header.image = path.parent_path() / header.image;
  return header;
}

// Grey value 0..255 of every pixel (mean colour for BGR/BGRA, 16-bit scaled by 1/257) and a
// mask of transparent pixels (alpha 0), as map_server reads them.
void greyAndAlpha(const cv::Mat& raw, cv::Mat& grey, cv::Mat& transparent) {
  cv::Mat scaled;
  raw.convertTo(scaled, CV_32F, raw.depth() == CV_16U ? 1.0 / 257.0 : 1.0);
  std::vector<cv::Mat> channels;
  cv::split(scaled, channels);
  transparent = cv::Mat::zeros(raw.size(), CV_8UC1);
  if (channels.size() == 2 || channels.size() == 4) {
    transparent = channels.back() == 0;
    channels.pop_back();
  }
  grey = channels[0].clone();
  for (std::size_t i = 1; i < channels.size(); ++i) grey += channels[i];
  grey /= static_cast<double>(channels.size());
}

cv::Mat classifyPixels(const cv::Mat& raw, const PlanHeader& header) {
  cv::Mat grey;
  cv::Mat transparent;
  greyAndAlpha(raw, grey, transparent);
  cv::Mat classes(raw.size(), CV_8UC1, cv::Scalar(kUnknownPixel));
  for (int row = 0; row < raw.rows; ++row) {
    for (int col = 0; col < raw.cols; ++col) {
      if (transparent.at<unsigned char>(row, col)) continue;
      const double v = grey.at<float>(row, col);
      const double p = header.negate ? v / 255.0 : (255.0 - v) / 255.0;
      if (p > header.occupied_thresh) classes.at<unsigned char>(row, col) = kWallPixel;
      if (p < header.free_thresh) classes.at<unsigned char>(row, col) = kFreePixel;
    }
  }
  return classes;
}

}  // namespace

GridMap readPlan(const fs::path& path) {
  const std::string ext = path.extension().string();
  const bool yaml = ext == ".yaml" || ext == ".yml" || ext == ".YAML" || ext == ".YML";
  PlanHeader header;
  if (yaml) {
    header = readHeader(path);
  } else {
    header.image = path;
  }
  const cv::Mat raw = cv::imread(header.image.string(), cv::IMREAD_UNCHANGED);
  if (raw.empty()) fail(header.image, "cannot read the image");
  if (raw.depth() != CV_8U && raw.depth() != CV_16U) fail(header.image, "not 8- or 16-bit");
  GridMap map;
  map.image = classifyPixels(raw, header);
  map.resolution_m = header.resolution_m;
  map.origin = header.origin;
  map.start = header.start;
  return map;
}

Point pixelCentre(const GridMap& map, int col, int row) {
  const double res = map.resolution_m;
  return {map.origin.x + (col + 0.5) * res, map.origin.y + (map.image.rows - row - 0.5) * res};
}

cv::Point pixelAt(const GridMap& map, const Point& world) {
  const double res = map.resolution_m;
  const int col = static_cast<int>(std::floor((world.x - map.origin.x) / res));
  const int row_from_bottom = static_cast<int>(std::floor((world.y - map.origin.y) / res));
  return {col, map.image.rows - 1 - row_from_bottom};
}

}  // namespace marblebot::mapgen
