// marblebot-mapgen: writes the committed maps (PNG + ROS map_server YAML) deterministically,
// random office plans from a seed, and scan-like renderings of any plan.
//   marblebot-mapgen --out DIR [--only NAME]
//   marblebot-mapgen office --seed N --out DIR [--name NAME] [--size WxH] [--scan]
//                           [--glass-share S]
//   marblebot-mapgen scan --in PLAN.yaml --seed N --out DIR [--name NAME]
// NAME is a map's relative name ("bigworld", "fixtures/maze") or its last part ("maze").
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "grid_map.h"
#include "map_spec.h"
#include "maps.h"
#include "office.h"
#include "render.h"
#include "scan.h"

namespace fs = std::filesystem;
using marblebot::mapgen::formatNumber;
using marblebot::mapgen::MapSpec;

namespace {

constexpr int kExitOk = 0;
constexpr int kExitRuntime = 1;
constexpr int kExitUsage = 2;

struct Options {
  fs::path out;
  std::optional<std::string> only;
};

void printUsage(std::ostream& os) {
  os << "usage: marblebot-mapgen --out DIR [--only NAME]\n"
        "  writes every committed map (NAME.png + NAME.yaml) under DIR; maps:";
  for (const MapSpec& spec : marblebot::mapgen::allMaps()) os << ' ' << spec.name;
  os << "\n"
        "usage: marblebot-mapgen office --seed N --out DIR [--name NAME] [--size WxH] [--scan]\n"
        "                         [--glass-share S]\n"
        "  a random office floor plan from seed N (0.05 m/px; WxH in metres, each 15-200,\n"
        "  default random 30-80 x 20-50) as DIR/NAME.png + .yaml (NAME: office_N, or\n"
        "  office_N_scan with --scan, which renders the plan like a lidar SLAM scan);\n"
        "  --glass-share S (0-1, default 0): that share of the rooms' wall sides is glass,\n"
        "  written as DIR/NAME_glass.png and the YAML's glass_image\n"
        "usage: marblebot-mapgen scan --in PLAN.yaml --seed N --out DIR [--name NAME]\n"
        "  any plan (map_server YAML or image) rendered like a lidar SLAM scan, seed N\n"
        "  (NAME: the plan's name + _scan_N)\n";
}

// Returns nullopt after printing one line on stderr when the arguments are not usable.
std::optional<Options> parseArgs(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--out" && has_value) {
      options.out = argv[++i];
    } else if (arg == "--only" && has_value) {
      options.only = argv[++i];
    } else {
      std::cerr << "marblebot-mapgen: unexpected argument '" << arg
                << "' (expected --out DIR [--only NAME]; see --help)\n";
      return std::nullopt;
    }
  }
  if (options.out.empty()) {
    std::cerr << "marblebot-mapgen: missing --out DIR\n";
    return std::nullopt;
  }
  return options;
}

bool nameMatches(const MapSpec& spec, const std::string& wanted) {
  return spec.name == wanted || fs::path(spec.name).filename().string() == wanted;
}

std::string yamlText(const MapSpec& spec) {
  const std::string image = fs::path(spec.name).filename().string() + ".png";
  return "image: " + image + "\n" + "resolution: " + formatNumber(marblebot::mapgen::kResolution) +
         "\n" +
         "origin: [0.0, 0.0, 0.0]\n"
         "negate: 0\n"
         "occupied_thresh: 0.65\n"
         "free_thresh: 0.196\n"
         "start: [" +
         formatNumber(spec.start.x) + ", " + formatNumber(spec.start.y) + ", " +
         formatNumber(spec.start.theta) + "]\n";
}

bool writeMap(const MapSpec& spec, const fs::path& out_dir) {
  const fs::path base = out_dir / spec.name;
  std::error_code ec;
  fs::create_directories(base.parent_path(), ec);
  if (ec) {
    std::cerr << "marblebot-mapgen: cannot create " << base.parent_path() << ": " << ec.message()
              << '\n';
    return false;
  }
  const cv::Mat image = marblebot::mapgen::renderMap(spec);
  // Maximum zlib compression keeps the committed files small; output is still deterministic.
  const std::vector<int> png_params{cv::IMWRITE_PNG_COMPRESSION, 9};
  const fs::path png = fs::path(base).replace_extension(".png");
  if (!cv::imwrite(png.string(), image, png_params)) {
    std::cerr << "marblebot-mapgen: cannot write " << png << '\n';
    return false;
  }
  const fs::path yaml = fs::path(base).replace_extension(".yaml");
  std::ofstream file(yaml, std::ios::binary);
  file << yamlText(spec);
  if (!file) {
    std::cerr << "marblebot-mapgen: cannot write " << yaml << '\n';
    return false;
  }
  return true;
}

// --- office and scan ------------------------------------------------------------------------

struct GenOptions {
  std::string command;  // "office" or "scan"
  std::optional<std::uint64_t> seed;
  fs::path out;
  fs::path in;
  std::optional<std::string> name;
  std::optional<std::pair<double, double>> size_m;
  bool scan = false;
  double glass_share = 0.0;  // office: share of room wall sides made of glass
};

bool usageError(const std::string& command, const std::string& what) {
  std::cerr << "marblebot-mapgen " << command << ": " << what << " (see --help)\n";
  return false;
}

std::optional<std::uint64_t> parseSeed(const std::string& text) {
  if (text.empty() || text.size() > 19 || text.find_first_not_of("0123456789") != text.npos) {
    return std::nullopt;
  }
  return std::stoull(text);
}

// A share in [0, 1], written as a plain decimal number ("0.1", "1").
std::optional<double> parseShare(const std::string& text) {
  double share = 0.0;
  char rest = 0;
  if (std::sscanf(text.c_str(), "%lf%c", &share, &rest) != 1) return std::nullopt;
  if (!(share >= 0.0 && share <= 1.0)) return std::nullopt;
  return share;
}

// "60x40" -> (60, 40) metres, each in [15, 200].
std::optional<std::pair<double, double>> parseSize(const std::string& text) {
  double w = 0.0;
  double h = 0.0;
  char x = 0;
  char rest = 0;
  if (std::sscanf(text.c_str(), "%lf%c%lf%c", &w, &x, &h, &rest) != 3 || x != 'x') {
    return std::nullopt;
  }
  if (!(w >= 15.0 && w <= 200.0 && h >= 15.0 && h <= 200.0)) return std::nullopt;
  return std::make_pair(w, h);
}

bool parseGenFlag(GenOptions& o, const std::string& arg, const std::string& value) {
  if (arg == "--seed") {
    o.seed = parseSeed(value);
    return o.seed || usageError(o.command, "--seed '" + value + "' is not a whole number >= 0");
  }
  if (arg == "--out") {
    o.out = value;
  } else if (arg == "--name" && !value.empty()) {
    o.name = value;
  } else if (arg == "--in" && o.command == "scan") {
    o.in = value;
  } else if (arg == "--size" && o.command == "office") {
    o.size_m = parseSize(value);
    return o.size_m || usageError(o.command, "--size '" + value + "' is not WxH in metres, 15-200");
  } else if (arg == "--glass-share" && o.command == "office") {
    const std::optional<double> share = parseShare(value);
    o.glass_share = share.value_or(0.0);
    return share ||
           usageError(o.command, "--glass-share '" + value + "' is not a number in [0, 1]");
  } else {
    return usageError(o.command, "unexpected argument '" + arg + "'");
  }
  return true;
}

// The first required argument missing, or empty.
std::string missingArgument(const GenOptions& o) {
  if (!o.seed) return "--seed N";
  if (o.out.empty()) return "--out DIR";
  if (o.command == "scan" && o.in.empty()) return "--in PLAN.yaml";
  return {};
}

// Returns nullopt after printing one line on stderr when the arguments are not usable.
std::optional<GenOptions> parseGenArgs(int argc, char** argv) {
  GenOptions o;
  o.command = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--scan" && o.command == "office") {
      o.scan = true;
    } else if (i + 1 >= argc) {
      usageError(o.command, "'" + arg + "' needs a value or is unknown");
      return std::nullopt;
    } else if (!parseGenFlag(o, arg, argv[++i])) {
      return std::nullopt;
    }
  }
  const std::string missing = missingArgument(o);
  if (!missing.empty()) {
    usageError(o.command, "missing " + missing);
    return std::nullopt;
  }
  return o;
}

int writeOrFail(const marblebot::mapgen::GridMap& map, const GenOptions& o,
                const std::string& name) {
  const std::string error = marblebot::mapgen::writeGridMap(map, o.out, name);
  if (error.empty()) return kExitOk;
  std::cerr << "marblebot-mapgen " << o.command << ": " << error << '\n';
  return kExitRuntime;
}

// One line on stdout per map written, e.g. "office_3: 43 x 35 m, 2 corridors, ...".
void printOffice(const std::string& name, const marblebot::mapgen::OfficeStats& s) {
  std::cout << name << ": " << formatNumber(s.width_m) << " x " << formatNumber(s.height_m)
            << " m, " << s.corridors << " corridors, " << s.rooms << " rooms, " << s.cores
            << " cores" << (s.notched ? ", a corner left out" : "") << ", " << s.doors << " doors, "
            << s.pillars << " pillars, " << s.pilasters << " pilasters, " << s.furniture
            << " pieces of furniture";
  if (s.glass_walls > 0 || s.glass_px > 0)
    std::cout << ", " << s.glass_walls << " glass wall sides (" << s.glass_px << " px)";
  std::cout << " (draw " << s.draws << ")\n";
}

void printScan(const std::string& name, const marblebot::mapgen::ScanStats& s) {
  std::cout << name << ": scan-like, " << s.bump_px << " px of ragged bumps, " << s.gaps
            << " wall gaps, " << s.specks << " specks, " << s.reverted_px
            << " px removed again to keep every region reachable\n";
}

int runOffice(const GenOptions& o) {
  std::string error;
  marblebot::mapgen::OfficeStats stats;
  const std::optional<marblebot::mapgen::GridMap> plan =
      marblebot::mapgen::generateOffice({*o.seed, o.size_m, o.glass_share}, error, &stats);
  if (!plan) {
    std::cerr << "marblebot-mapgen office: " << error << '\n';
    return kExitRuntime;
  }
  const std::string seed = std::to_string(*o.seed);
  const std::string name = o.name.value_or("office_" + seed + (o.scan ? "_scan" : ""));
  printOffice(name, stats);
  if (!o.scan) return writeOrFail(*plan, o, name);
  marblebot::mapgen::ScanStats scan_stats;
  const marblebot::mapgen::GridMap scan =
      marblebot::mapgen::renderScan(*plan, *o.seed, &scan_stats);
  printScan(name, scan_stats);
  return writeOrFail(scan, o, name);
}

int runScan(const GenOptions& o) {
  marblebot::mapgen::GridMap plan;
  try {
    plan = marblebot::mapgen::readPlan(o.in);
  } catch (const std::exception& e) {
    std::cerr << "marblebot-mapgen scan: " << e.what() << '\n';
    return kExitUsage;
  }
  const std::string name =
      o.name.value_or(o.in.stem().string() + "_scan_" + std::to_string(*o.seed));
  marblebot::mapgen::ScanStats stats;
  const marblebot::mapgen::GridMap scan = marblebot::mapgen::renderScan(plan, *o.seed, &stats);
  printScan(name, stats);
  return writeOrFail(scan, o, name);
}

int runCommittedMaps(int argc, char** argv) {
  const std::optional<Options> options = parseArgs(argc, argv);
  if (!options) return kExitUsage;

  int written = 0;
  for (const MapSpec& spec : marblebot::mapgen::allMaps()) {
    if (options->only && !nameMatches(spec, *options->only)) continue;
    if (!writeMap(spec, options->out)) return kExitRuntime;
    ++written;
  }
  if (written == 0) {
    std::cerr << "marblebot-mapgen: no map named '" << *options->only << "' (see --help)\n";
    return kExitUsage;
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
      printUsage(std::cout);
      return kExitOk;
    }
  }
  const std::string command = argc > 1 ? argv[1] : "";
  if (command == "office" || command == "scan") {
    const std::optional<GenOptions> options = parseGenArgs(argc, argv);
    if (!options) return kExitUsage;
    return command == "office" ? runOffice(*options) : runScan(*options);
  }
  return runCommittedMaps(argc, argv);
}
