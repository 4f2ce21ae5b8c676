// loadMap / saveMap: ROS map_server YAML + image, or a bare image, to an OccupancyGrid.
//
// Every problem with the user's files is an InputError with one line that names the file and
// says what was expected. Images are read as bytes and decoded with cv::imdecode, after a
// structural check of PNGs (chunk lengths and CRCs up to IEND), because libpng happily returns
// a partial image for a truncated file and prints warnings on stderr. OpenCV's own logging is
// silenced around the decode for the same reason.
#include <yaml-cpp/yaml.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iostream>
#include <iterator>
#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <sstream>
#include <string_view>
#include <vector>

#include "marblebot/core/error.h"
#include "marblebot/map/occupancy_grid.h"

namespace marblebot {

namespace {

namespace fs = std::filesystem;

constexpr std::string_view kImageFormats = "PNG, PGM, BMP, TIFF or JPEG";
constexpr std::string_view kAllowedYamlKeys =
    "image, resolution, origin, negate, occupied_thresh, free_thresh, mode, start, glass_image";

// ---------------------------------------------------------------------------------------------
// Errors

/// Replaces line breaks so that a message from a library stays on one line.
std::string oneLine(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  std::replace(text.begin(), text.end(), '\r', ' ');
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

/// "<what> '<path>': <problem>" as an InputError.
[[noreturn]] void fail(std::string_view what, const std::string& path, const std::string& problem) {
  throw InputError(oneLine(std::string(what) + " '" + path + "': " + problem));
}

// Shortest text that reads back as `value`, without an exponent in the range people write by
// hand (100000 rather than 1e+05), so a message names the value as the user typed it.
std::string formatNumber(double value) {
  std::array<char, 400> buffer{};
  const double magnitude = std::abs(value);
  const bool plain = magnitude == 0.0 || (magnitude >= 1e-4 && magnitude < 1e15);
  const auto result = plain ? std::to_chars(buffer.data(), buffer.data() + buffer.size(), value,
                                            std::chars_format::fixed)
                            : std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

// The decoder's own words for a message of ours: libpng's "libpng error: " prefix dropped.
std::string decoderWords(std::string said) {
  for (const std::string prefix : {"libpng error: ", "libpng warning: "})
    for (std::size_t at = said.find(prefix); at != std::string::npos; at = said.find(prefix))
      said.erase(at, prefix.size());
  return said;
}

// ---------------------------------------------------------------------------------------------
// Thresholds (shared by YAML and bare images)

struct Thresholds {
  bool negate = false;
  double occupied = 0.65;  ///< p > occupied -> occupied
  double free = 0.196;     ///< p < free -> free
};

void checkThresholds(const Thresholds& t, std::string_view what, const std::string& path) {
  const auto in_unit_range = [](double v) { return std::isfinite(v) && v >= 0.0 && v <= 1.0; };
  if (!in_unit_range(t.occupied)) {
    fail(what, path, "occupied_thresh " + formatNumber(t.occupied) + " is not in [0, 1]");
  }
  if (!in_unit_range(t.free)) {
    fail(what, path, "free_thresh " + formatNumber(t.free) + " is not in [0, 1]");
  }
  if (!(t.free < t.occupied)) {
    fail(what, path,
         "free_thresh " + formatNumber(t.free) + " must be smaller than occupied_thresh " +
             formatNumber(t.occupied));
  }
}

void checkResolution(double resolution_m, std::string_view what, const std::string& path,
                     std::string_view source) {
  if (!std::isfinite(resolution_m) || resolution_m <= 0.0) {
    fail(what, path,
         "resolution " + formatNumber(resolution_m) + std::string(source) +
             " must be a finite number > 0 (m per pixel)");
  }
  if (resolution_m < MapLimits::kMinResolutionM || resolution_m > MapLimits::kMaxResolutionM) {
    fail(what, path,
         "resolution " + formatNumber(resolution_m) + std::string(source) + " is out of range [" +
             formatNumber(MapLimits::kMinResolutionM) + ", " +
             formatNumber(MapLimits::kMaxResolutionM) + "] m per pixel");
  }
}

void checkOrigin(double x, double y, std::string_view what, const std::string& path) {
  if (std::abs(x) > MapLimits::kMaxOriginM || std::abs(y) > MapLimits::kMaxOriginM) {
    fail(what, path,
         "origin [" + formatNumber(x) + ", " + formatNumber(y) + "] is out of range: |x| and |y| " +
             "must be at most " + formatNumber(MapLimits::kMaxOriginM) +
             " m (the simulator computes in float)");
  }
}

/// Size limits, checked on the image's header before it is decoded.
void checkImageSize(double cols, double rows, double resolution_m, std::string_view what,
                    const std::string& path) {
  const std::string size = formatNumber(cols) + " x " + formatNumber(rows) + " px";
  if (cols * rows > MapLimits::kMaxCells) {
    fail(what, path,
         "is " + size + ", more than the " + formatNumber(MapLimits::kMaxCells) +
             " pixels a map may have");
  }
  const double width_m = cols * resolution_m, height_m = rows * resolution_m;
  if (width_m > MapLimits::kMaxExtentM || height_m > MapLimits::kMaxExtentM) {
    fail(what, path,
         "is " + size + " at " + formatNumber(resolution_m) +
             " m per pixel = " + formatNumber(width_m) + " x " + formatNumber(height_m) +
             " m; a map may be at most " + formatNumber(MapLimits::kMaxExtentM) + " m a side");
  }
}

// ---------------------------------------------------------------------------------------------
// Reading and checking image bytes

std::vector<std::uint8_t> readBytes(const std::string& path, std::string_view what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(what, path, "cannot be opened for reading");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::uint32_t readBigEndian32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

/// CRC-32 (ISO 3309, as PNG uses it), bitwise; the chunk check runs once per load.
std::uint32_t crc32(const std::uint8_t* data, std::size_t size) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) {
    crc ^= data[i];
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xFFFFFFFFu;
}

constexpr std::array<std::uint8_t, 8> kPngSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};

bool hasPngSignature(const std::vector<std::uint8_t>& bytes) {
  return bytes.size() >= kPngSignature.size() &&
         std::equal(kPngSignature.begin(), kPngSignature.end(), bytes.begin());
}

/// Whether the file starts with the signature of one of the formats the loader documents
/// (kImageFormats): PNG, PGM/PPM/PBM (netpbm "P1".."P6", map_server's default), BMP, TIFF
/// (either byte order) or JPEG. cv::imdecode picks its decoder by signature and also hands
/// DICOM, OpenEXR, JPEG 2000 and others to their libraries, some of which abort on damaged
/// files (GDCM asserts on a garbage file with "DICM" at byte 128), so nothing else reaches it.
bool hasDocumentedImageSignature(const std::vector<std::uint8_t>& bytes) {
  const auto starts_with = [&bytes](std::initializer_list<std::uint8_t> prefix) {
    return bytes.size() >= prefix.size() && std::equal(prefix.begin(), prefix.end(), bytes.begin());
  };
  const bool netpbm = bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '6';
  return hasPngSignature(bytes) || netpbm || starts_with({'B', 'M'}) ||
         starts_with({'I', 'I', 0x2A, 0x00}) || starts_with({'M', 'M', 0x00, 0x2A}) ||
         starts_with({0xFF, 0xD8, 0xFF});
}

/// Walks the PNG's chunks (length, type, data, CRC) up to IEND; a file cut short or damaged
/// fails here with a clear message instead of decoding to a partial image.
void checkPngChunks(const std::vector<std::uint8_t>& bytes, std::string_view what,
                    const std::string& path) {
  std::size_t offset = kPngSignature.size();
  while (true) {
    if (bytes.size() - offset < 12) {
      fail(what, path, "is a truncated PNG (it ends before the IEND chunk)");
    }
    const std::uint32_t length = readBigEndian32(&bytes[offset]);
    if (length > bytes.size() - offset - 12) {
      fail(what, path, "is a truncated PNG (a chunk runs past the end of the file)");
    }
    const std::uint8_t* type_and_data = &bytes[offset + 4];
    const std::uint32_t stored_crc = readBigEndian32(type_and_data + 4 + length);
    if (crc32(type_and_data, 4 + std::size_t{length}) != stored_crc) {
      fail(what, path,
           "is a damaged PNG (chunk CRC mismatch at byte " + std::to_string(offset) + ")");
    }
    if (std::string_view(reinterpret_cast<const char*>(type_and_data), 4) == "IEND") return;
    offset += 12 + std::size_t{length};
  }
}

/// For its lifetime: OpenCV's log level is silent, std::cerr is captured and so is file
/// descriptor 2 (libpng, inside OpenCV, prints its warnings and errors there with fprintf).
/// OpenCV 4.6's imdecode prints "imdecode_(''): can't read data: ..." on std::cerr when a decoder
/// throws, e.g. on a truncated PGM; the capture keeps stderr to our one line, and what the
/// decoder said is folded into that line. Not thread-safe: maps load at startup.
class QuietOpenCv {
 public:
  QuietOpenCv()
      : previous_level_(cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT)),
        previous_cerr_(std::cerr.rdbuf(captured_.rdbuf())) {
    std::fflush(stderr);
    sink_ = std::tmpfile();
    saved_fd_ = sink_ ? ::dup(STDERR_FILENO) : -1;
    if (saved_fd_ >= 0) ::dup2(::fileno(sink_), STDERR_FILENO);
  }
  ~QuietOpenCv() {
    restoreStderr();
    if (sink_) std::fclose(sink_);
    std::cerr.rdbuf(previous_cerr_);
    cv::utils::logging::setLogLevel(previous_level_);
  }
  QuietOpenCv(const QuietOpenCv&) = delete;
  QuietOpenCv& operator=(const QuietOpenCv&) = delete;

  /// What the decoder printed (std::cerr and file descriptor 2), on one line.
  std::string printed() {
    restoreStderr();
    std::string text = captured_.str();
    if (sink_) {
      std::rewind(sink_);
      char buffer[512];
      const std::size_t n = std::fread(buffer, 1, sizeof buffer, sink_);
      text += std::string(buffer, n);
    }
    return oneLine(text);
  }

 private:
  void restoreStderr() {
    if (saved_fd_ < 0) return;
    std::fflush(stderr);
    ::dup2(saved_fd_, STDERR_FILENO);
    ::close(saved_fd_);
    saved_fd_ = -1;
  }
  std::ostringstream captured_;
  cv::utils::logging::LogLevel previous_level_;
  std::streambuf* previous_cerr_;
  std::FILE* sink_ = nullptr;
  int saved_fd_ = -1;
};

/// Width and height from a PNG's IHDR chunk (the first chunk), or nothing.
std::optional<std::pair<double, double>> pngSize(const std::vector<std::uint8_t>& bytes) {
  constexpr std::size_t kIhdrEnd = 8 + 8 + 8;  // signature, length + type, width + height
  if (bytes.size() < kIhdrEnd ||
      std::string_view(reinterpret_cast<const char*>(&bytes[12]), 4) != "IHDR")
    return std::nullopt;
  return std::make_pair(static_cast<double>(readBigEndian32(&bytes[16])),
                        static_cast<double>(readBigEndian32(&bytes[20])));
}

cv::Mat decodeImage(const std::string& path, std::string_view what, double resolution_m) {
  std::error_code unreadable;  // a name too long to look up fails below as unreadable
  if (fs::is_directory(path, unreadable))
    fail(what, path, "is a directory, expected an image file");
  const std::vector<std::uint8_t> bytes = readBytes(path, what);
  if (bytes.empty()) {
    fail(what, path, "is empty (expected a " + std::string(kImageFormats) + " image)");
  }
  if (!hasDocumentedImageSignature(bytes)) {
    fail(what, path,
         "is not a " + std::string(kImageFormats) +
             " image (its first bytes are none of these formats' signatures)");
  }
  if (hasPngSignature(bytes)) {
    checkPngChunks(bytes, what, path);
    if (const auto size = pngSize(bytes))
      checkImageSize(size->first, size->second, resolution_m, what, path);
  }

  cv::Mat image;
  std::string decoder_said;
  try {
    QuietOpenCv quiet;
    image = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
    decoder_said = quiet.printed();
  } catch (const cv::Exception& e) {
    fail(what, path, "could not be decoded as an image: " + e.msg);
  }
  // libpng also warns on images it decodes well (e.g. an odd colour profile): for a PNG,
  // whose chunks and CRCs were checked above, only a failed decode is an error.
  const bool png = hasPngSignature(bytes);
  if (png && image.empty()) {
    fail(what, path,
         "is a damaged PNG: its image data stream could not be decoded" +
             (decoder_said.empty() ? std::string() : " (" + decoderWords(decoder_said) + ")"));
  }
  if (!png && !decoder_said.empty()) {
    fail(what, path,
         "could not be decoded (a truncated or damaged image file: " + decoderWords(decoder_said) +
             ")");
  }
  if (image.empty()) {
    fail(what, path,
         "is not an image OpenCV can read (expected " + std::string(kImageFormats) + ")");
  }
  if (image.rows == 0 || image.cols == 0) fail(what, path, "has zero rows or columns");
  checkImageSize(image.cols, image.rows, resolution_m, what, path);
  return image;
}

// ---------------------------------------------------------------------------------------------
// Pixels -> cells

/// Brightness 0..255 of a pixel at `col` of an image row, and whether it is transparent.
struct Pixel {
  double value = 0.0;
  bool transparent = false;
};

template <typename Channel>
Pixel readPixel(const Channel* row, int col, int channels) {
  // 16-bit images are scaled to 0..255 by /257 (65535 / 257 = 255).
  constexpr double kScale = sizeof(Channel) == 2 ? 1.0 / 257.0 : 1.0;
  const Channel* p = row + static_cast<std::ptrdiff_t>(col) * channels;
  Pixel pixel;
  switch (channels) {
    case 1:
      pixel.value = p[0] * kScale;
      break;
    case 2:  // grey + alpha
      pixel.value = p[0] * kScale;
      pixel.transparent = p[1] == 0;
      break;
    default:  // BGR or BGRA: the mean of the colour channels, as map_server does
      pixel.value = (static_cast<double>(p[0]) + p[1] + p[2]) / 3.0 * kScale;
      pixel.transparent = channels == 4 && p[3] == 0;
      break;
  }
  return pixel;
}

CellState classify(const Pixel& pixel, const Thresholds& t) {
  if (pixel.transparent) return CellState::kUnknown;
  const double occupancy = t.negate ? pixel.value / 255.0 : (255.0 - pixel.value) / 255.0;
  if (occupancy > t.occupied) return CellState::kOccupied;
  if (occupancy < t.free) return CellState::kFree;
  return CellState::kUnknown;
}

template <typename Channel>
void fillCells(const cv::Mat& image, const Thresholds& t, OccupancyGrid& grid) {
  for (int row = 0; row < image.rows; ++row) {
    const Channel* pixels = image.ptr<Channel>(row);
    for (int col = 0; col < image.cols; ++col) {
      grid.set({col, row}, classify(readPixel(pixels, col, image.channels()), t));
    }
  }
}

OccupancyGrid gridFromImage(const cv::Mat& image, double resolution_m, Point2 origin,
                            const Thresholds& t, std::string_view what, const std::string& path) {
  const int channels = image.channels();
  if (channels < 1 || channels > 4) {
    fail(what, path, "has " + std::to_string(channels) + " channels (expected 1, 2, 3 or 4)");
  }
  OccupancyGrid grid(image.cols, image.rows, resolution_m, origin, CellState::kUnknown);
  switch (image.depth()) {
    case CV_8U:
      fillCells<std::uint8_t>(image, t, grid);
      break;
    case CV_16U:
      fillCells<std::uint16_t>(image, t, grid);
      break;
    default:
      fail(what, path, "has a pixel type other than 8- or 16-bit unsigned (expected 8- or 16-bit)");
  }
  return grid;
}

// ---------------------------------------------------------------------------------------------
// map_server YAML

constexpr std::string_view kYaml = "map YAML";

/// The value of a scalar node as text, for messages.
std::string describe(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return "nothing";
}

[[noreturn]] void failKey(const std::string& path, std::string_view key, const YAML::Node& node,
                          std::string_view expected) {
  fail(kYaml, path,
       "key '" + std::string(key) + "' has value " + describe(node) + " (expected " +
           std::string(expected) + ") at line " + std::to_string(node.Mark().line + 1));
}

double readNumber(const YAML::Node& node, const std::string& path, std::string_view key,
                  std::string_view expected = "a number") {
  if (!node.IsScalar()) failKey(path, key, node, expected);
  double value = 0.0;
  if (!YAML::convert<double>::decode(node, value) || !std::isfinite(value)) {
    failKey(path, key, node, expected);
  }
  return value;
}

/// A list of exactly three finite numbers, e.g. origin [x, y, yaw] or start [x, y, theta].
std::array<double, 3> readTriple(const YAML::Node& node, const std::string& path,
                                 std::string_view key, std::string_view expected) {
  if (!node.IsSequence() || node.size() != 3) failKey(path, key, node, expected);
  std::array<double, 3> values{};
  for (std::size_t i = 0; i < 3; ++i) {
    const YAML::Node element = node[i];
    if (!element.IsScalar() || !YAML::convert<double>::decode(element, values[i]) ||
        !std::isfinite(values[i])) {
      failKey(path, key, node, expected);
    }
  }
  return values;
}

/// negate: 0 or 1 (map_server) or a YAML boolean.
bool readNegate(const YAML::Node& node, const std::string& path) {
  constexpr std::string_view kExpected = "0, 1, true or false";
  if (!node.IsScalar()) failKey(path, "negate", node, kExpected);
  int number = 0;
  if (YAML::convert<int>::decode(node, number)) {
    if (number != 0 && number != 1) failKey(path, "negate", node, kExpected);
    return number == 1;
  }
  bool flag = false;
  if (!YAML::convert<bool>::decode(node, flag)) failKey(path, "negate", node, kExpected);
  return flag;
}

YAML::Node parseYamlFile(const std::string& path) {
  std::error_code unreadable;  // a name too long to look up fails below as unreadable
  if (fs::is_directory(path, unreadable))
    fail(kYaml, path, "is a directory, expected a map YAML file");
  std::ifstream in(path);
  if (!in) fail(kYaml, path, "cannot be opened for reading");
  try {
    return YAML::Load(in);
  } catch (const YAML::Exception& e) {
    fail(kYaml, path,
         "YAML syntax error at line " + std::to_string(e.mark.line + 1) + ", column " +
             std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
}

void checkKeys(const YAML::Node& root, const std::string& path) {
  for (const auto& entry : root) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : "";
    const bool known =
        !key.empty() && (key == "image" || key == "resolution" || key == "origin" ||
                         key == "negate" || key == "occupied_thresh" || key == "free_thresh" ||
                         key == "mode" || key == "start" || key == "glass_image");
    if (!known) {
      fail(kYaml, path,
           "unknown key " + (key.empty() ? describe(entry.first) : "'" + key + "'") + " at line " +
               std::to_string(entry.first.Mark().line + 1) +
               " (allowed: " + std::string(kAllowedYamlKeys) + ")");
    }
  }
}

YAML::Node requireKey(const YAML::Node& root, const std::string& path, std::string_view key,
                      std::string_view expected) {
  YAML::Node node = root[std::string(key)];
  if (!node) {
    fail(kYaml, path,
         "missing key '" + std::string(key) + "' (expected " + std::string(expected) + ")");
  }
  return node;
}

/// An image path from the YAML (key `image` or `glass_image`), relative to the YAML's folder
/// unless absolute; it must exist.
std::string resolveImageKey(const YAML::Node& node, const std::string& path, std::string_view key) {
  if (!node.IsScalar() || node.Scalar().empty()) failKey(path, key, node, "an image file name");
  const fs::path image(node.Scalar());
  const fs::path resolved = image.is_absolute() ? image : fs::path(path).parent_path() / image;
  std::error_code error;  // a name too long for the file system is an error, not a throw
  if (!fs::exists(resolved, error)) {
    fail(kYaml, path,
         std::string(key) + " '" + node.Scalar() + "' does not exist (looked for '" +
             resolved.string() + "'" + (error ? ": " + error.message() : std::string()) + ")");
  }
  return resolved.string();
}

/// The image path from the YAML, relative to the YAML's folder unless absolute.
std::string resolveImagePath(const YAML::Node& root, const std::string& path) {
  return resolveImageKey(requireKey(root, path, "image", "an image file name"), path, "image");
}

// Glass (issue #19): a pixel of the glass image darker than this grey level (0..255) is glass.
constexpr double kGlassBelowGrey = 128.0;

template <typename Channel>
void markGlass(const cv::Mat& image, LoadedMap& loaded) {
  for (int row = 0; row < image.rows; ++row) {
    const Channel* pixels = image.ptr<Channel>(row);
    for (int col = 0; col < image.cols; ++col) {
      const Pixel pixel = readPixel(pixels, col, image.channels());
      if (pixel.transparent || !(pixel.value < kGlassBelowGrey)) continue;
      loaded.glass.setGlass({col, row});
      // Glass is a wall the map knows of: a free cell becomes occupied; unknown, which counts
      // as a wall everywhere, stays unknown, so the grid is the image's wherever it is not free.
      if (loaded.grid.at({col, row}) == CellState::kFree)
        loaded.grid.set({col, row}, CellState::kOccupied);
    }
  }
}

/// Reads the YAML's glass_image into loaded.glass and makes its free glass cells occupied.
void loadGlassImage(const YAML::Node& node, const std::string& path, double resolution_m,
                    LoadedMap& loaded) {
  loaded.glass_image_path = resolveImageKey(node, path, "glass_image");
  const std::string what = std::string(kYaml) + " '" + path + "': glass_image";
  const cv::Mat image = decodeImage(loaded.glass_image_path, what, resolution_m);
  const int channels = image.channels();
  if (channels < 1 || channels > 4) {
    fail(what, loaded.glass_image_path,
         "has " + std::to_string(channels) + " channels (expected 1, 2, 3 or 4)");
  }
  if (image.cols != loaded.grid.cols() || image.rows != loaded.grid.rows()) {
    fail(what, loaded.glass_image_path,
         "is " + std::to_string(image.cols) + " x " + std::to_string(image.rows) +
             " px, the map image '" + loaded.image_path + "' is " +
             std::to_string(loaded.grid.cols()) + " x " + std::to_string(loaded.grid.rows()) +
             " px (expected the same size)");
  }
  loaded.glass = GlassMask(image.cols, image.rows);
  switch (image.depth()) {
    case CV_8U:
      markGlass<std::uint8_t>(image, loaded);
      break;
    case CV_16U:
      markGlass<std::uint16_t>(image, loaded);
      break;
    default:
      fail(what, loaded.glass_image_path,
           "has a pixel type other than 8- or 16-bit unsigned (expected 8- or 16-bit)");
  }
}

LoadedMap loadYamlMap(const std::string& path, const MapLoadOptions& options) {
  const YAML::Node root = parseYamlFile(path);
  if (!root.IsMap()) {
    fail(kYaml, path,
         root.IsNull()
             ? "is empty (expected map_server keys: " + std::string(kAllowedYamlKeys) + ")"
             : "is not a mapping of map_server keys (" + std::string(kAllowedYamlKeys) + ")");
  }
  checkKeys(root, path);

  constexpr std::string_view kResolution = "a number > 0, m per pixel";
  const double resolution_m = readNumber(requireKey(root, path, "resolution", kResolution), path,
                                         "resolution", kResolution);
  checkResolution(resolution_m, kYaml, path, "");

  constexpr std::string_view kOrigin = "a list [x, y, yaw] of numbers, m and rad";
  const auto origin =
      readTriple(requireKey(root, path, "origin", kOrigin), path, "origin", kOrigin);
  checkOrigin(origin[0], origin[1], kYaml, path);
  if (origin[2] != 0.0) {
    fail(kYaml, path,
         "origin yaw " + formatNumber(origin[2]) +
             " is not supported (expected 0: rotated maps are not supported)");
  }

  Thresholds thresholds{options.negate, options.occupied_thresh, options.free_thresh};
  if (root["negate"]) thresholds.negate = readNegate(root["negate"], path);
  if (root["occupied_thresh"]) {
    thresholds.occupied =
        readNumber(root["occupied_thresh"], path, "occupied_thresh", "a number in [0, 1]");
  }
  if (root["free_thresh"]) {
    thresholds.free = readNumber(root["free_thresh"], path, "free_thresh", "a number in [0, 1]");
  }
  checkThresholds(thresholds, kYaml, path);

  // 'scale' and 'raw' are accepted for compatibility but read as trinary (see the header).
  if (const YAML::Node mode = root["mode"]) {
    constexpr std::string_view kMode = "trinary, scale or raw";
    if (!mode.IsScalar()) failKey(path, "mode", mode, kMode);
    const std::string& m = mode.Scalar();
    if (m != "trinary" && m != "scale" && m != "raw") failKey(path, "mode", mode, kMode);
  }

  LoadedMap loaded;
  loaded.source_path = path;
  loaded.image_path = resolveImagePath(root, path);
  if (const YAML::Node start = root["start"]) {
    const auto s = readTriple(start, path, "start", "a list [x, y, theta] of numbers, m and rad");
    loaded.start_pose = Pose2{s[0], s[1], normalizeAngle(s[2])};
  }

  // Errors in the image name the YAML first, then the image.
  const std::string what = std::string(kYaml) + " '" + path + "': image";
  const cv::Mat image = decodeImage(loaded.image_path, what, resolution_m);
  loaded.grid = gridFromImage(image, resolution_m, {origin[0], origin[1]}, thresholds, what,
                              loaded.image_path);
  if (const YAML::Node glass = root["glass_image"])
    loadGlassImage(glass, path, resolution_m, loaded);
  return loaded;
}

LoadedMap loadImageMap(const std::string& path, const MapLoadOptions& options) {
  constexpr std::string_view kImage = "map image";
  checkResolution(options.resolution_m, kImage, path, " (from the map options)");
  const Thresholds thresholds{options.negate, options.occupied_thresh, options.free_thresh};
  checkThresholds(thresholds, kImage, path);
  const cv::Mat image = decodeImage(path, kImage, options.resolution_m);

  LoadedMap loaded;
  loaded.source_path = path;
  loaded.image_path = path;
  loaded.grid = gridFromImage(image, options.resolution_m, {0.0, 0.0}, thresholds, kImage, path);
  return loaded;
}

bool isYamlPath(const std::string& path) {
  std::string extension = fs::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension == ".yaml" || extension == ".yml";
}

// ---------------------------------------------------------------------------------------------
// Saving

constexpr std::uint8_t kSavedFree = 254;
constexpr std::uint8_t kSavedOccupied = 0;
constexpr std::uint8_t kSavedUnknown = 205;

cv::Mat imageFromGrid(const OccupancyGrid& grid) {
  cv::Mat image(grid.rows(), grid.cols(), CV_8UC1);
  for (int row = 0; row < grid.rows(); ++row) {
    auto* out = image.ptr<std::uint8_t>(row);
    for (int col = 0; col < grid.cols(); ++col) {
      switch (grid.at({col, row})) {
        case CellState::kFree:
          out[col] = kSavedFree;
          break;
        case CellState::kOccupied:
          out[col] = kSavedOccupied;
          break;
        case CellState::kUnknown:
          out[col] = kSavedUnknown;
          break;
      }
    }
  }
  return image;
}

/// The image path as the YAML should name it: relative to the YAML's folder when possible.
std::string imagePathForYaml(const std::string& png_path, const std::string& yaml_path) {
  const fs::path png = fs::absolute(png_path).lexically_normal();
  const fs::path yaml_dir = fs::absolute(yaml_path).lexically_normal().parent_path();
  const fs::path relative = png.lexically_relative(yaml_dir);
  return relative.empty() ? png.string() : relative.string();
}

std::string flowTriple(double a, double b, double c) {
  return "[" + formatNumber(a) + ", " + formatNumber(b) + ", " + formatNumber(c) + "]";
}

void writeYaml(const OccupancyGrid& grid, const std::string& png_path, const std::string& yaml_path,
               const std::optional<Pose2>& start_pose) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "image" << YAML::Value << imagePathForYaml(png_path, yaml_path);
  out << YAML::Key << "mode" << YAML::Value << "trinary";
  out << YAML::Key << "resolution" << YAML::Value << formatNumber(grid.resolution());
  out << YAML::Key << "origin" << YAML::Value
      << YAML::Load(flowTriple(grid.origin().x, grid.origin().y, 0.0));
  out << YAML::Key << "negate" << YAML::Value << 0;
  out << YAML::Key << "occupied_thresh" << YAML::Value << "0.65";
  out << YAML::Key << "free_thresh" << YAML::Value << "0.196";
  if (start_pose) {
    out << YAML::Key << "start" << YAML::Value
        << YAML::Load(flowTriple(start_pose->x, start_pose->y, start_pose->theta));
  }
  out << YAML::EndMap;

  std::ofstream file(yaml_path);
  file << out.c_str() << "\n";
  file.close();
  if (!file) fail(kYaml, yaml_path, "could not be written");
}

}  // namespace

LoadedMap loadMap(const std::string& path, const MapLoadOptions& options) {
  std::error_code ignored;
  if (!fs::exists(path, ignored)) {
    fail("map file", path, "does not exist (expected a map_server YAML or an image)");
  }
  return isYamlPath(path) ? loadYamlMap(path, options) : loadImageMap(path, options);
}

void saveMap(const OccupancyGrid& grid, const std::string& png_path, const std::string& yaml_path,
             const std::optional<Pose2>& start_pose) {
  MB_ASSERT(grid.cols() > 0 && grid.rows() > 0, "cannot save an empty grid");
  bool written = false;
  try {
    const QuietOpenCv quiet;
    written = cv::imwrite(png_path, imageFromGrid(grid), {cv::IMWRITE_PNG_COMPRESSION, 9});
  } catch (const cv::Exception& e) {
    fail("map image", png_path, "could not be written: " + e.msg);
  }
  if (!written) fail("map image", png_path, "could not be written (expected a writable .png path)");
  if (!yaml_path.empty()) writeYaml(grid, png_path, yaml_path, start_pose);
}

}  // namespace marblebot
