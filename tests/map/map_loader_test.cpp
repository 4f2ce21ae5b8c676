// loadMap / saveMap: pixel formats and thresholds against hand-computed cell states, a save/load
// round trip, and every kind of bad input (one-line InputError naming the file, nothing else on
// stderr).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <string>
#include <vector>

#include "marblebot/core/error.h"
#include "marblebot/map/occupancy_grid.h"

namespace marblebot {
namespace {

namespace fs = std::filesystem;

constexpr CellState kF = CellState::kFree;
constexpr CellState kO = CellState::kOccupied;
constexpr CellState kU = CellState::kUnknown;

class MapLoaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string test_name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = fs::temp_directory_path() /
           ("marblebot_map_loader_" + std::to_string(::getpid()) + "_" + test_name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path path(const std::string& name) const { return dir_ / name; }

  fs::path writeImage(const std::string& name, const cv::Mat& image) const {
    const fs::path p = path(name);
    EXPECT_TRUE(cv::imwrite(p.string(), image)) << p;
    return p;
  }
  fs::path writeText(const std::string& name, const std::string& text) const {
    const fs::path p = path(name);
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  std::vector<char> readBytes(const fs::path& p) const {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  fs::path writeBytes(const std::string& name, const std::vector<char>& bytes) const {
    const fs::path p = path(name);
    std::ofstream(p, std::ios::binary)
        .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return p;
  }

  /// A 3 x 2 grey PNG whose cells under the default thresholds are, by hand:
  /// row 0: 0 -> occupied, 254 -> free, 205 -> unknown; row 1: 255 -> free, 100 -> unknown
  /// (p = 0.608), 80 -> occupied (p = 0.686).
  fs::path writeSmallPng(const std::string& name = "map.png") const {
    const cv::Mat image = (cv::Mat_<std::uint8_t>(2, 3) << 0, 254, 205, 255, 100, 80);
    return writeImage(name, image);
  }

  /// A valid map_server YAML next to writeSmallPng(), with `extra` appended.
  fs::path writeYaml(const std::string& name, const std::string& body) const {
    return writeText(name, body);
  }

  /// Runs loadMap expecting InputError; checks the message is one line naming `file`,
  /// contains `fragment`, and that nothing was printed on stderr. Returns the message.
  std::string expectInputError(const fs::path& input, const std::string& file,
                               const std::string& fragment, const MapLoadOptions& options = {}) {
    std::string message;
    ::testing::internal::CaptureStderr();
    try {
      loadMap(input.string(), options);
      ADD_FAILURE() << "no InputError for " << input;
    } catch (const InputError& e) {
      message = e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "wrong exception type for " << input << ": " << e.what();
    }
    const std::string printed = ::testing::internal::GetCapturedStderr();
    EXPECT_EQ(printed, "") << "stderr noise for " << input;
    EXPECT_NE(message.find(file), std::string::npos) << message;
    EXPECT_NE(message.find(fragment), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    return message;
  }

  fs::path dir_;
};

std::vector<CellState> cellsOf(const OccupancyGrid& grid) {
  return grid.cells();
}

// ------------------------------------------------------------------------------------------
// Pixel formats and thresholds

TEST_F(MapLoaderTest, GreyPngWithDefaultThresholds) {
  const fs::path png = writeSmallPng();
  MapLoadOptions options;
  options.resolution_m = 0.25;
  const LoadedMap map = loadMap(png.string(), options);
  EXPECT_EQ(cellsOf(map.grid), (std::vector<CellState>{kO, kF, kU, kF, kU, kO}));
  EXPECT_EQ(map.grid.cols(), 3);
  EXPECT_EQ(map.grid.rows(), 2);
  EXPECT_DOUBLE_EQ(map.grid.resolution(), 0.25);
  EXPECT_DOUBLE_EQ(map.grid.origin().x, 0.0);
  EXPECT_DOUBLE_EQ(map.grid.origin().y, 0.0);
  EXPECT_EQ(map.source_path, png.string());
  EXPECT_EQ(map.image_path, png.string());
  EXPECT_FALSE(map.start_pose.has_value());
}

TEST_F(MapLoaderTest, DefaultThresholdBoundaries) {
  // free_thresh 0.196: 205 -> p = 0.19608 (unknown), 206 -> p = 0.19216 (free).
  // occupied_thresh 0.65: 89 -> p = 0.65098 (occupied), 90 -> p = 0.64706 (unknown).
  const cv::Mat image = (cv::Mat_<std::uint8_t>(1, 4) << 205, 206, 89, 90);
  const LoadedMap map = loadMap(writeImage("edges.png", image).string());
  EXPECT_EQ(cellsOf(map.grid), (std::vector<CellState>{kU, kF, kO, kU}));
}

TEST_F(MapLoaderTest, SixteenBitGrey) {
  // 205 * 257 is grey 205 (unknown), 206 * 257 is 206 (free).
  const cv::Mat image = (cv::Mat_<std::uint16_t>(1, 4) << 0, 65535, 205 * 257, 206 * 257);
  const fs::path png = writeImage("deep.png", image);
  ASSERT_EQ(cv::imread(png.string(), cv::IMREAD_UNCHANGED).depth(), CV_16U);
  const LoadedMap map = loadMap(png.string());
  EXPECT_EQ(cellsOf(map.grid), (std::vector<CellState>{kO, kF, kU, kF}));
}

TEST_F(MapLoaderTest, ColourIsTheMeanOfTheThreeChannels) {
  // BGR pixels. (255,255,0): mean 170, p = 0.333 -> unknown (blue alone would say free,
  // red alone occupied). (255,0,0) and (0,0,255): mean 85, p = 0.667 -> occupied.
  // (255,255,99): mean 203 -> unknown; (255,255,147): mean 219, p = 0.141 -> free.
  cv::Mat image(1, 6, CV_8UC3);
  image.at<cv::Vec3b>(0, 0) = {255, 255, 0};
  image.at<cv::Vec3b>(0, 1) = {255, 0, 0};
  image.at<cv::Vec3b>(0, 2) = {0, 0, 255};
  image.at<cv::Vec3b>(0, 3) = {255, 255, 99};
  image.at<cv::Vec3b>(0, 4) = {255, 255, 147};
  image.at<cv::Vec3b>(0, 5) = {254, 254, 254};
  const LoadedMap map = loadMap(writeImage("colour.png", image).string());
  EXPECT_EQ(cellsOf(map.grid), (std::vector<CellState>{kU, kO, kO, kU, kF, kF}));
}

TEST_F(MapLoaderTest, AlphaZeroIsUnknown) {
  cv::Mat image(1, 4, CV_8UC4);
  image.at<cv::Vec4b>(0, 0) = {255, 255, 255, 0};    // white but transparent
  image.at<cv::Vec4b>(0, 1) = {255, 255, 255, 255};  // white, opaque -> free
  image.at<cv::Vec4b>(0, 2) = {0, 0, 0, 128};        // black, half transparent -> occupied
  image.at<cv::Vec4b>(0, 3) = {0, 0, 0, 0};          // black but transparent
  const fs::path png = writeImage("alpha.png", image);
  ASSERT_EQ(cv::imread(png.string(), cv::IMREAD_UNCHANGED).channels(), 4);
  const LoadedMap map = loadMap(png.string());
  EXPECT_EQ(cellsOf(map.grid), (std::vector<CellState>{kU, kF, kO, kU}));
}

TEST_F(MapLoaderTest, NegateSwapsDarkAndLight) {
  // With negate p = v / 255: 0 -> free, 255 -> occupied, 205 -> p 0.804 occupied,
  // 50 -> p 0.19608 unknown.
  const cv::Mat image = (cv::Mat_<std::uint8_t>(1, 4) << 0, 255, 205, 50);
  const fs::path png = writeImage("negated.png", image);
  MapLoadOptions options;
  options.negate = true;
  EXPECT_EQ(cellsOf(loadMap(png.string(), options).grid), (std::vector<CellState>{kF, kO, kO, kU}));
  // The same through YAML, as 1 and as a boolean.
  const std::vector<CellState> expected{kF, kO, kO, kU};
  for (const std::string negate : {"1", "true"}) {
    const fs::path yaml = writeYaml("negated.yaml",
                                    "image: negated.png\nresolution: 0.1\n"
                                    "origin: [0, 0, 0]\nnegate: " +
                                        negate +
                                        "\noccupied_thresh: 0.65\n"
                                        "free_thresh: 0.196\n");
    EXPECT_EQ(cellsOf(loadMap(yaml.string()).grid), expected) << negate;
  }
}

TEST_F(MapLoaderTest, GreyPgmLoads) {
  const cv::Mat image = (cv::Mat_<std::uint8_t>(2, 3) << 0, 254, 205, 255, 100, 80);
  const LoadedMap map = loadMap(writeImage("map.pgm", image).string());
  EXPECT_EQ(cellsOf(map.grid), (std::vector<CellState>{kO, kF, kU, kF, kU, kO}));
}

TEST_F(MapLoaderTest, YamlThresholdsAreUsed) {
  // occupied 0.5, free 0.4: 128 -> p 0.498 unknown, 127 -> p 0.502 occupied,
  // 154 -> p 0.396 free.
  writeImage("t.png", (cv::Mat_<std::uint8_t>(1, 3) << 128, 127, 154));
  const fs::path yaml = writeYaml("t.yaml",
                                  "image: t.png\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                                  "occupied_thresh: 0.5\nfree_thresh: 0.4\n");
  EXPECT_EQ(cellsOf(loadMap(yaml.string()).grid), (std::vector<CellState>{kU, kO, kF}));
}

TEST_F(MapLoaderTest, YamlGeometryModeAndStart) {
  writeSmallPng();
  const fs::path yaml = writeYaml("map.yaml",
                                  "image: map.png\nmode: scale\nresolution: 0.5\n"
                                  "origin: [-2.0, 3.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
                                  "free_thresh: 0.196\nstart: [1.5, -2.5, 0.75]\n");
  const LoadedMap map = loadMap(yaml.string());
  EXPECT_EQ(cellsOf(map.grid), (std::vector<CellState>{kO, kF, kU, kF, kU, kO}));
  EXPECT_DOUBLE_EQ(map.grid.resolution(), 0.5);
  EXPECT_DOUBLE_EQ(map.grid.origin().x, -2.0);
  EXPECT_DOUBLE_EQ(map.grid.origin().y, 3.0);
  ASSERT_TRUE(map.start_pose.has_value());
  EXPECT_DOUBLE_EQ(map.start_pose->x, 1.5);
  EXPECT_DOUBLE_EQ(map.start_pose->y, -2.5);
  EXPECT_DOUBLE_EQ(map.start_pose->theta, 0.75);
  EXPECT_EQ(map.source_path, yaml.string());
  EXPECT_TRUE(fs::equivalent(map.image_path, path("map.png")));
  // 'raw' and 'trinary' read the same (documented: all modes are read as trinary).
  for (const std::string mode : {"raw", "trinary"}) {
    const fs::path other = writeYaml(
        "m.yaml", "image: map.png\nmode: " + mode + "\nresolution: 0.5\norigin: [0, 0, 0]\n");
    EXPECT_EQ(cellsOf(loadMap(other.string()).grid), cellsOf(map.grid)) << mode;
  }
}

TEST_F(MapLoaderTest, YamlImageIsRelativeToTheYamlFolder) {
  fs::create_directories(path("sub/images"));
  writeSmallPng("sub/images/room.png");
  const fs::path yaml =
      writeYaml("sub/room.yaml", "image: images/room.png\nresolution: 0.1\norigin: [0, 0, 0]\n");
  const LoadedMap map = loadMap(yaml.string());
  EXPECT_TRUE(fs::equivalent(map.image_path, path("sub/images/room.png")));
  // An absolute image path is used as is.
  const fs::path absolute_yaml =
      writeYaml("abs.yaml", "image: " + path("sub/images/room.png").string() +
                                "\nresolution: 0.1\norigin: [0, 0, 0]\n");
  EXPECT_EQ(loadMap(absolute_yaml.string()).grid.cols(), 3);
}

TEST_F(MapLoaderTest, AllOccupiedMapStillLoads) {
  const cv::Mat black(4, 5, CV_8UC1, cv::Scalar(0));
  const LoadedMap map = loadMap(writeImage("black.png", black).string());
  EXPECT_EQ(map.grid.freeCellCount(), 0);
  EXPECT_EQ(map.grid.cols(), 5);
  EXPECT_EQ(map.grid.rows(), 4);
}

// ------------------------------------------------------------------------------------------
// saveMap

OccupancyGrid randomGrid(int cols, int rows, unsigned seed) {
  OccupancyGrid grid(cols, rows, 0.1, {-1.5, 2.25});
  std::mt19937 rng(seed);
  const CellState states[] = {kF, kO, kU};
  for (int row = 0; row < rows; ++row) {
    for (int col = 0; col < cols; ++col) grid.set({col, row}, states[rng() % 3]);
  }
  return grid;
}

TEST_F(MapLoaderTest, SaveWritesTheDocumentedGreyValues) {
  OccupancyGrid grid(3, 1, 0.1, {});
  grid.set({0, 0}, kF);
  grid.set({1, 0}, kO);
  grid.set({2, 0}, kU);
  saveMap(grid, path("saved.png").string(), "");
  EXPECT_FALSE(fs::exists(path("saved.yaml")));
  const cv::Mat image = cv::imread(path("saved.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(image.type(), CV_8UC1);
  EXPECT_EQ(image.at<std::uint8_t>(0, 0), 254);
  EXPECT_EQ(image.at<std::uint8_t>(0, 1), 0);
  EXPECT_EQ(image.at<std::uint8_t>(0, 2), 205);
}

TEST_F(MapLoaderTest, YamlAndPngRoundTrip) {
  const OccupancyGrid grid = randomGrid(9, 7, 7);
  const Pose2 start{1.0, 2.0, 0.5};
  saveMap(grid, path("rt.png").string(), path("rt.yaml").string(), start);
  const LoadedMap map = loadMap(path("rt.yaml").string());
  EXPECT_EQ(map.grid.cols(), 9);
  EXPECT_EQ(map.grid.rows(), 7);
  EXPECT_EQ(map.grid.cells(), grid.cells());
  EXPECT_DOUBLE_EQ(map.grid.resolution(), 0.1);
  EXPECT_DOUBLE_EQ(map.grid.origin().x, -1.5);
  EXPECT_DOUBLE_EQ(map.grid.origin().y, 2.25);
  ASSERT_TRUE(map.start_pose.has_value());
  EXPECT_DOUBLE_EQ(map.start_pose->x, 1.0);
  EXPECT_DOUBLE_EQ(map.start_pose->y, 2.0);
  EXPECT_DOUBLE_EQ(map.start_pose->theta, 0.5);

  // Without a start pose, and with the image in another folder than the YAML.
  fs::create_directories(path("yaml_dir"));
  saveMap(grid, path("png_dir_rt.png").string(), path("yaml_dir/rt.yaml").string());
  const LoadedMap again = loadMap(path("yaml_dir/rt.yaml").string());
  EXPECT_EQ(again.grid.cells(), grid.cells());
  EXPECT_FALSE(again.start_pose.has_value());
}

TEST_F(MapLoaderTest, SaveToAnUnwritablePlaceThrowsInputError) {
  const OccupancyGrid grid = randomGrid(3, 3, 1);
  const std::string target = path("no_such_dir/out.png").string();
  try {
    saveMap(grid, target, "");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("out.png"), std::string::npos) << e.what();
  }
}

// ------------------------------------------------------------------------------------------
// Bad images

TEST_F(MapLoaderTest, MissingFile) {
  expectInputError(path("nope.png"), "nope.png", "does not exist");
  expectInputError(path("nope.yaml"), "nope.yaml", "does not exist");
}

TEST_F(MapLoaderTest, DirectoryIsNotAMap) {
  fs::create_directories(path("folder.png"));
  expectInputError(path("folder.png"), "folder.png", "directory");
}

TEST_F(MapLoaderTest, FileThatIsNotAnImage) {
  expectInputError(writeText("notes.png", "hello, not a picture\n"), "notes.png",
                   "none of these formats' signatures");
  expectInputError(writeText("notes.txt", "hello, not a picture\n"), "notes.txt",
                   "none of these formats' signatures");
  // A documented signature with nothing decodable after it.
  expectInputError(writeText("short.bmp", "BM not really\n"), "short.bmp", "could not be decoded");
}

// The fuzzer's finding (tests/fuzz/map_loader/dicom_signature): garbage with "DICM" at byte
// 128 is a DICOM file to cv::imdecode, whose GDCM reader asserts and aborts on it.
TEST_F(MapLoaderTest, AFileWithADicomSignatureIsRefusedBeforeAnyDecoderSeesIt) {
  std::vector<char> bytes(128, 'p');
  for (const char c : std::string("DICMB`\x82")) bytes.push_back(c);
  expectInputError(writeBytes("scan.png", bytes), "scan.png", "none of these formats' signatures");
}

// A map in each documented format still loads when its pixel data happens to hold "DICM" at
// byte 128 (a decoder picked by signature must be the file's own).
TEST_F(MapLoaderTest, DocumentedFormatsWithDicomBytesInTheirPixelsStillLoad) {
  for (const std::string name : {"dicm.pgm", "dicm.bmp"}) {
    cv::Mat image(20, 20, name == "dicm.pgm" ? CV_8UC1 : CV_8UC3, cv::Scalar::all(254));
    const std::vector<char> clean = readBytes(writeImage(name, image));
    std::vector<char> bytes = clean;
    ASSERT_GT(bytes.size(), 140u) << name;
    const std::size_t header = bytes.size() - image.total() * image.elemSize();
    ASSERT_LT(header, 128u) << name;  // byte 128 is a pixel byte, so this only changes pixels
    std::copy_n("DICM", 4, bytes.begin() + 128);
    const LoadedMap map = loadMap(writeBytes(name, bytes).string(), {});
    EXPECT_EQ(map.grid.cols(), 20) << name;
    EXPECT_EQ(map.grid.rows(), 20) << name;
  }
}

TEST_F(MapLoaderTest, EmptyImage) {
  expectInputError(writeText("empty.png", ""), "empty.png", "empty");
}

TEST_F(MapLoaderTest, TruncatedPng) {
  const cv::Mat image(40, 50, CV_8UC1, cv::Scalar(254));
  const std::vector<char> bytes = readBytes(writeImage("whole.png", image));
  ASSERT_GT(bytes.size(), 60u);
  const std::vector<char> half(bytes.begin(), bytes.begin() + bytes.size() / 2);
  expectInputError(writeBytes("half.png", half), "half.png", "truncated");
  // Everything but the IEND chunk (12 bytes): libpng would decode the whole image silently.
  const std::vector<char> no_end(bytes.begin(), bytes.end() - 12);
  expectInputError(writeBytes("no_end.png", no_end), "no_end.png", "truncated");
  // Only the signature.
  const std::vector<char> signature(bytes.begin(), bytes.begin() + 8);
  expectInputError(writeBytes("signature.png", signature), "signature.png", "truncated");
}

TEST_F(MapLoaderTest, DamagedPng) {
  cv::Mat image(40, 50, CV_8UC1);
  cv::randu(image, 0, 256);
  std::vector<char> bytes = readBytes(writeImage("whole.png", image));
  const std::string text(bytes.begin(), bytes.end());
  const std::size_t idat = text.find("IDAT");
  ASSERT_NE(idat, std::string::npos);
  bytes[idat + 10] = static_cast<char>(bytes[idat + 10] ^ 0x5A);
  expectInputError(writeBytes("damaged.png", bytes), "damaged.png", "damaged");
}

TEST_F(MapLoaderTest, TruncatedAndEmptyPgm) {
  expectInputError(writeText("cut.pgm", "P5\n4 4\n255\n\x01\x02\x03"), "cut.pgm",
                   "truncated or damaged");
  expectInputError(writeText("zero.pgm", "P5\n0 0\n255\n"), "zero.pgm", "zero.pgm");
}

TEST_F(MapLoaderTest, BadOptionsForABareImage) {
  const fs::path png = writeSmallPng();
  MapLoadOptions options;
  options.resolution_m = 0.0;
  expectInputError(png, "map.png", "resolution", options);
  options = {};
  options.free_thresh = 0.7;
  expectInputError(png, "map.png", "free_thresh", options);
}

// ------------------------------------------------------------------------------------------
// Bad YAML

constexpr const char* kGoodYamlTail = "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

TEST_F(MapLoaderTest, GoodYamlLoads) {
  // The baseline the bad variants below change one thing of.
  writeSmallPng();
  const fs::path yaml =
      writeYaml("good.yaml", std::string("image: map.png\nresolution: 0.1\norigin: [0, 0, 0]\n") +
                                 kGoodYamlTail);
  EXPECT_EQ(loadMap(yaml.string()).grid.cols(), 3);
}

TEST_F(MapLoaderTest, YamlSyntaxErrorNamesTheLine) {
  writeSmallPng();
  const std::string message =
      expectInputError(writeYaml("syntax.yaml", "image: [map.png\nresolution: 0.1\n"),
                       "syntax.yaml", "syntax error at line");
  EXPECT_NE(message.find("line 2"), std::string::npos) << message;
}

TEST_F(MapLoaderTest, EmptyOrNonMappingYaml) {
  expectInputError(writeYaml("empty.yaml", ""), "empty.yaml", "empty");
  expectInputError(writeYaml("list.yaml", "- a\n- b\n"), "list.yaml", "mapping");
}

TEST_F(MapLoaderTest, MissingKeys) {
  writeSmallPng();
  expectInputError(writeYaml("a.yaml", "resolution: 0.1\norigin: [0, 0, 0]\n"), "a.yaml",
                   "missing key 'image'");
  expectInputError(writeYaml("b.yaml", "image: map.png\norigin: [0, 0, 0]\n"), "b.yaml",
                   "missing key 'resolution'");
  expectInputError(writeYaml("c.yaml", "image: map.png\nresolution: 0.1\n"), "c.yaml",
                   "missing key 'origin'");
}

TEST_F(MapLoaderTest, WrongTypedKeysNameKeyValueAndType) {
  writeSmallPng();
  const std::string head = "image: map.png\n";
  std::string m =
      expectInputError(writeYaml("r.yaml", head + "resolution: abc\norigin: [0, 0, 0]\n"), "r.yaml",
                       "'resolution' has value 'abc'");
  EXPECT_NE(m.find("expected a number"), std::string::npos) << m;
  m = expectInputError(writeYaml("o.yaml", head + "resolution: 0.1\norigin: [1, 2]\n"), "o.yaml",
                       "'origin'");
  EXPECT_NE(m.find("[x, y, yaw]"), std::string::npos) << m;
  expectInputError(writeYaml("o2.yaml", head + "resolution: 0.1\norigin: [a, 0, 0]\n"), "o2.yaml",
                   "'origin'");
  expectInputError(writeYaml("o3.yaml", head + "resolution: 0.1\norigin: 5\n"), "o3.yaml",
                   "'origin' has value '5'");
  const std::string geometry = head + "resolution: 0.1\norigin: [0, 0, 0]\n";
  expectInputError(writeYaml("n.yaml", geometry + "negate: 2\n"), "n.yaml",
                   "'negate' has value '2'");
  expectInputError(writeYaml("n2.yaml", geometry + "negate: maybe\n"), "n2.yaml",
                   "'negate' has value 'maybe'");
  expectInputError(writeYaml("t.yaml", geometry + "occupied_thresh: high\n"), "t.yaml",
                   "'occupied_thresh' has value 'high'");
  expectInputError(writeYaml("mo.yaml", geometry + "mode: bogus\n"), "mo.yaml",
                   "'mode' has value 'bogus'");
  expectInputError(writeYaml("s.yaml", geometry + "start: [1, 2]\n"), "s.yaml", "'start'");
  expectInputError(writeYaml("s2.yaml", geometry + "start: [1, 2, x]\n"), "s2.yaml", "'start'");
  expectInputError(writeYaml("i.yaml", "image: [a, b]\nresolution: 0.1\norigin: [0, 0, 0]\n"),
                   "i.yaml", "'image'");
}

TEST_F(MapLoaderTest, UnknownKeyIsNamed) {
  writeSmallPng();
  const std::string m = expectInputError(
      writeYaml("u.yaml", "image: map.png\nresolution: 0.1\norigin: [0, 0, 0]\ncolour: red\n"),
      "u.yaml", "unknown key 'colour'");
  EXPECT_NE(m.find("allowed"), std::string::npos) << m;
}

TEST_F(MapLoaderTest, OutOfRangeValues) {
  writeSmallPng();
  const std::string head = "image: map.png\n";
  for (const std::string resolution : {"0", "-0.1", ".inf", ".nan"}) {
    expectInputError(
        writeYaml("res.yaml", head + "resolution: " + resolution + "\norigin: [0, 0, 0]\n"),
        "res.yaml", "resolution");
  }
  const std::string geometry = head + "resolution: 0.1\norigin: [0, 0, 0]\n";
  expectInputError(writeYaml("occ.yaml", geometry + "occupied_thresh: 1.5\n"), "occ.yaml",
                   "occupied_thresh 1.5 is not in [0, 1]");
  expectInputError(writeYaml("free.yaml", geometry + "free_thresh: -0.1\n"), "free.yaml",
                   "free_thresh -0.1 is not in [0, 1]");
  expectInputError(writeYaml("order.yaml", geometry + "occupied_thresh: 0.6\nfree_thresh: 0.7\n"),
                   "order.yaml", "must be smaller than occupied_thresh");
}

TEST_F(MapLoaderTest, RotatedOriginIsRejectedClearly) {
  writeSmallPng();
  expectInputError(writeYaml("yaw.yaml", "image: map.png\nresolution: 0.1\norigin: [0, 0, 0.1]\n"),
                   "yaw.yaml", "origin yaw 0.1 is not supported");
}

TEST_F(MapLoaderTest, MissingOrBadImageNamesYamlAndImage) {
  const std::string tail = "\nresolution: 0.1\norigin: [0, 0, 0]\n";
  std::string m =
      expectInputError(writeYaml("gone.yaml", "image: gone.png" + tail), "gone.yaml", "gone.png");
  EXPECT_NE(m.find("does not exist"), std::string::npos) << m;
  writeText("notes.txt", "not a picture");
  m = expectInputError(writeYaml("txt.yaml", "image: notes.txt" + tail), "txt.yaml", "notes.txt");
  EXPECT_NE(m.find("none of these formats' signatures"), std::string::npos) << m;
  const cv::Mat image(10, 10, CV_8UC1, cv::Scalar(254));
  const std::vector<char> bytes = readBytes(writeImage("whole.png", image));
  writeBytes("cut.png", std::vector<char>(bytes.begin(), bytes.end() - 20));
  m = expectInputError(writeYaml("cut.yaml", "image: cut.png" + tail), "cut.yaml", "cut.png");
  EXPECT_NE(m.find("truncated"), std::string::npos) << m;
}

// Issue #17: map geometry is bounded, with the limit in the message (Box2D asserted on
// resolution 1e9 or an origin of 1e300; 100 m per pixel ran out of memory).
TEST_F(MapLoaderTest, ResolutionOriginAndSizeAreBounded) {
  writeSmallPng();
  const struct {
    const char* body;
    const char* fragment;
  } cases[] = {
      {"image: map.png\nresolution: 1e9\norigin: [0, 0, 0]\n", "[0.005, 1]"},
      {"image: map.png\nresolution: 100\norigin: [0, 0, 0]\n", "[0.005, 1]"},
      {"image: map.png\nresolution: 0.001\norigin: [0, 0, 0]\n", "[0.005, 1]"},
      {"image: map.png\nresolution: 0.05\norigin: [1e300, 0, 0]\n", "at most 10000 m"},
      {"image: map.png\nresolution: 0.05\norigin: [0, -1e8, 0]\n", "at most 10000 m"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.body);
    expectInputError(writeYaml("bounded.yaml", c.body), "bounded.yaml", c.fragment);
  }
  MapLoadOptions coarse;
  coarse.resolution_m = 50.0;
  expectInputError(dir_ / "map.png", "map.png", "[0.005, 1]", coarse);
}

TEST_F(MapLoaderTest, ExtentIsBoundedAtTwoKilometres) {
  writeImage("wide.png", cv::Mat(10, 2001, CV_8UC1, cv::Scalar(254)));
  MapLoadOptions options;
  options.resolution_m = 1.0;
  expectInputError(dir_ / "wide.png", "wide.png", "at most 2000 m a side", options);
  options.resolution_m = 0.5;
  EXPECT_EQ(loadMap((dir_ / "wide.png").string(), options).grid.cols(), 2001);
}

// Issue #17: a PNG with good chunks but a corrupt data stream says so, with libpng's words
// folded into the one line and nothing printed.
TEST_F(MapLoaderTest, PngWithCorruptImageDataIsNamedDamaged) {
  const fs::path good = writeSmallPng("good.png");
  std::string bytes;
  {
    std::ifstream in(good, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  // Overwrite the IDAT data with bytes no inflater accepts, then fix the chunk's CRC.
  const std::size_t idat = bytes.find("IDAT");
  ASSERT_NE(idat, std::string::npos);
  const auto length = static_cast<std::uint32_t>(
      (std::uint8_t(bytes[idat - 4]) << 24) | (std::uint8_t(bytes[idat - 3]) << 16) |
      (std::uint8_t(bytes[idat - 2]) << 8) | std::uint8_t(bytes[idat - 1]));
  for (std::size_t i = 2; i < length; ++i) bytes[idat + 4 + i] = static_cast<char>(0xFF);
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < 4 + length; ++i) {
    crc ^= std::uint8_t(bytes[idat + i]);
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  crc ^= 0xFFFFFFFFu;
  for (int k = 0; k < 4; ++k) bytes[idat + 4 + length + k] = static_cast<char>(crc >> (24 - 8 * k));
  const fs::path bad = writeText("corrupt.png", bytes);
  expectInputError(bad, "corrupt.png", "damaged PNG: its image data stream could not be decoded");
}

// ------------------------------------------------------------------------------------------
// Glass (issue #19): a second image marks glass walls

// A 4 x 3 map, free but for wall pixels at (col 0, row 2) and (3, 2) and an unknown one (205)
// at (3, 0), and a glass image drawn by hand: glass is a grey value below 128, so 0 at (0, 0),
// 127 at (2, 1), 40 at (3, 2) (on a wall) and 10 at (3, 0) (on unknown) are glass; 128 at
// (1, 0), 200 at (1, 1) and 255 elsewhere are not. (0, 0) and (2, 1) are free in the map image
// and become walls; the unknown cell stays unknown.
TEST_F(MapLoaderTest, GlassImageMarksExactlyTheDarkPixels) {
  writeImage("map.png", (cv::Mat_<std::uint8_t>(3, 4) << 254, 254, 254, 205, 254, 254, 254, 254, 0,
                         254, 254, 0));
  writeImage("map_glass.png", (cv::Mat_<std::uint8_t>(3, 4) << 0, 128, 255, 10, 255, 200, 127, 255,
                               255, 255, 255, 40));
  const fs::path yaml =
      writeYaml("glass.yaml",
                "image: map.png\nglass_image: map_glass.png\nresolution: 0.1\norigin: [0, 0, 0]\n");
  const LoadedMap map = loadMap(yaml.string());
  const std::vector<CellIndex> glass = {{0, 0}, {2, 1}, {3, 2}, {3, 0}};
  EXPECT_EQ(map.glass.glassCellCount(), 4);
  EXPECT_EQ(map.glass_image_path, path("map_glass.png").string());
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 4; ++col) {
      const bool expected =
          std::find(glass.begin(), glass.end(), CellIndex{col, row}) != glass.end();
      EXPECT_EQ(map.glass.isGlass({col, row}), expected) << col << "," << row;
      const CellState state = col == 3 && row == 0                               ? kU
                              : expected || (row == 2 && (col == 0 || col == 3)) ? kO
                                                                                 : kF;
      EXPECT_EQ(map.grid.at({col, row}), state) << col << "," << row;
    }
  // What a lidar sees through the glass: every glass cell free, the opaque wall (0, 2) kept.
  const OccupancyGrid seen = withoutGlass(map.grid, map.glass);
  EXPECT_EQ(seen.freeCellCount(), 11);
  EXPECT_EQ(seen.at({3, 0}), kF);
  EXPECT_EQ(seen.at({0, 2}), kO);
  EXPECT_EQ(seen.at({3, 2}), kF);
}

TEST_F(MapLoaderTest, GlassColourAlphaAndSixteenBitFollowTheMapPixelRules) {
  writeImage("map.png", cv::Mat(1, 4, CV_8UC1, cv::Scalar(254)));
  // BGRA: (30, 30, 30, 255) dark -> glass; (30, 30, 30, 0) transparent -> not glass;
  // (0, 0, 255, 255) mean 85 -> glass; (255, 255, 0, 255) mean 170 -> not.
  cv::Mat colour(1, 4, CV_8UC4);
  colour.at<cv::Vec4b>(0, 0) = {30, 30, 30, 255};
  colour.at<cv::Vec4b>(0, 1) = {30, 30, 30, 0};
  colour.at<cv::Vec4b>(0, 2) = {0, 0, 255, 255};
  colour.at<cv::Vec4b>(0, 3) = {255, 255, 0, 255};
  writeImage("colour.png", colour);
  const std::string head = "image: map.png\nresolution: 0.1\norigin: [0, 0, 0]\n";
  LoadedMap map = loadMap(writeYaml("c.yaml", head + "glass_image: colour.png\n").string());
  EXPECT_TRUE(map.glass.isGlass({0, 0}));
  EXPECT_FALSE(map.glass.isGlass({1, 0}));
  EXPECT_TRUE(map.glass.isGlass({2, 0}));
  EXPECT_FALSE(map.glass.isGlass({3, 0}));
  // 16-bit: 32767 / 257 = 127.5 -> glass; 33000 / 257 = 128.4 -> not.
  writeImage("deep.png", (cv::Mat_<std::uint16_t>(1, 4) << 32767, 33000, 0, 65535));
  map = loadMap(writeYaml("d.yaml", head + "glass_image: deep.png\n").string());
  EXPECT_TRUE(map.glass.isGlass({0, 0}));
  EXPECT_FALSE(map.glass.isGlass({1, 0}));
  EXPECT_TRUE(map.glass.isGlass({2, 0}));
  EXPECT_FALSE(map.glass.isGlass({3, 0}));
  EXPECT_EQ(map.glass.glassCellCount(), 2);
}

TEST_F(MapLoaderTest, NoGlassImageNoGlass) {
  writeSmallPng();
  const LoadedMap map = loadMap(
      writeYaml("plain.yaml", "image: map.png\nresolution: 0.1\norigin: [0, 0, 0]\n").string());
  EXPECT_TRUE(map.glass.empty());
  EXPECT_TRUE(map.glass_image_path.empty());
  EXPECT_EQ(cellsOf(withoutGlass(map.grid, map.glass)), cellsOf(map.grid));
}

TEST_F(MapLoaderTest, GlassImageIsRelativeToTheYamlFolder) {
  fs::create_directories(path("sub"));
  writeImage("sub/map.png", cv::Mat(2, 2, CV_8UC1, cv::Scalar(254)));
  writeImage("sub/g.png", (cv::Mat_<std::uint8_t>(2, 2) << 255, 0, 255, 255));
  const fs::path yaml = writeYaml(
      "sub/m.yaml", "image: map.png\nglass_image: g.png\nresolution: 0.1\norigin: [0, 0, 0]\n");
  const LoadedMap map = loadMap(yaml.string());
  EXPECT_TRUE(map.glass.isGlass({1, 0}));
  EXPECT_EQ(map.glass.glassCellCount(), 1);
}

TEST_F(MapLoaderTest, BadGlassImagesNameTheFile) {
  writeSmallPng();  // 3 x 2
  const std::string head = "image: map.png\nresolution: 0.1\norigin: [0, 0, 0]\n";
  std::string m = expectInputError(writeYaml("gone.yaml", head + "glass_image: nothere.png\n"),
                                   "gone.yaml", "nothere.png");
  EXPECT_NE(m.find("glass_image"), std::string::npos) << m;
  EXPECT_NE(m.find("does not exist"), std::string::npos) << m;
  // A name longer than the file system allows (found by fuzz_map_loader: it threw).
  const std::string too_long(300, 'g');
  m = expectInputError(writeYaml("long.yaml", head + "glass_image: " + too_long + ".png\n"),
                       "long.yaml", "glass_image");
  EXPECT_NE(m.find("does not exist"), std::string::npos) << m;
  m = expectInputError(
      writeYaml("long_image.yaml",
                "image: " + too_long + ".png\nresolution: 0.1\norigin: [0, 0, 0]\n"),
      "long_image.yaml", "image");

  writeImage("big.png", cv::Mat(3, 3, CV_8UC1, cv::Scalar(0)));
  m = expectInputError(writeYaml("size.yaml", head + "glass_image: big.png\n"), "size.yaml",
                       "big.png");
  EXPECT_NE(m.find("3 x 3 px"), std::string::npos) << m;
  EXPECT_NE(m.find("3 x 2 px"), std::string::npos) << m;
  EXPECT_NE(m.find("same size"), std::string::npos) << m;

  writeText("notes.txt", "not a picture");
  m = expectInputError(writeYaml("txt.yaml", head + "glass_image: notes.txt\n"), "txt.yaml",
                       "notes.txt");
  EXPECT_NE(m.find("glass_image"), std::string::npos) << m;

  const std::vector<char> bytes =
      readBytes(writeImage("whole.png", cv::Mat(2, 3, CV_8UC1, cv::Scalar(0))));
  writeBytes("cut.png", std::vector<char>(bytes.begin(), bytes.end() - 20));
  m = expectInputError(writeYaml("cut.yaml", head + "glass_image: cut.png\n"), "cut.yaml",
                       "cut.png");
  EXPECT_NE(m.find("truncated"), std::string::npos) << m;

  expectInputError(writeYaml("list.yaml", head + "glass_image: [a, b]\n"), "list.yaml",
                   "'glass_image'");
  expectInputError(writeYaml("blank.yaml", head + "glass_image: ''\n"), "blank.yaml",
                   "'glass_image'");
}

}  // namespace
}  // namespace marblebot
