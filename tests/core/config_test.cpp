#include "marblebot/core/config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "marblebot/core/error.h"

namespace marblebot {
namespace {

namespace fs = std::filesystem;

std::string writeTemp(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "marblebot_config_test";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

// The message of the InputError thrown by f, or "" if none was thrown.
template <class F>
std::string inputErrorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultYamlEqualsBuiltInDefaults) {
  const Config from_file = loadConfig(std::string(MARBLEBOT_SOURCE_DIR) + "/config/default.yaml");
  EXPECT_EQ(configToYaml(from_file), configToYaml(Config{}));
}

TEST(Config, FileAndOverridesApplyInOrder) {
  const std::string path = writeTemp("ok.yaml", "lidar:\n  beams: 120\nsim:\n  dt_s: 0.005\n");
  const Config c = loadConfig(path, {"lidar.beams=60", "marbles.count=3"});
  EXPECT_EQ(c.lidar.beams, 60);
  EXPECT_DOUBLE_EQ(c.sim.dt_s, 0.005);
  EXPECT_EQ(c.marbles.count, 3);
  EXPECT_DOUBLE_EQ(c.robot.radius_m, Config{}.robot.radius_m);
}

TEST(Config, WrittenYamlReadsBackTheSame) {
  Config c;
  c.lidar.fov_deg = 123.25;
  c.sim.seed = 99;
  c.map.negate = true;
  const std::string path = writeTemp("roundtrip.yaml", configToYaml(c));
  EXPECT_EQ(configToYaml(loadConfig(path)), configToYaml(c));
}

TEST(Config, UnknownKeyIsNamed) {
  const std::string path = writeTemp("unknown.yaml", "lidar:\n  beamz: 3\n");
  const std::string message = inputErrorOf([&] { loadConfig(path); });
  EXPECT_NE(message.find("lidar.beamz"), std::string::npos) << message;
  EXPECT_NE(message.find("unknown.yaml"), std::string::npos) << message;
}

TEST(Config, UnknownSectionIsNamed) {
  const std::string path = writeTemp("section.yaml", "lidr:\n  beams: 3\n");
  EXPECT_NE(inputErrorOf([&] { loadConfig(path); }).find("lidr"), std::string::npos);
}

TEST(Config, WrongTypeNamesKeyValueAndType) {
  const std::string path = writeTemp("type.yaml", "lidar:\n  beams: many\n");
  const std::string message = inputErrorOf([&] { loadConfig(path); });
  EXPECT_NE(message.find("lidar.beams"), std::string::npos) << message;
  EXPECT_NE(message.find("many"), std::string::npos) << message;
  EXPECT_NE(message.find("integer"), std::string::npos) << message;
}

TEST(Config, OutOfRangeValuesAreRejected) {
  for (const std::string bad :
       {"lidar.beams=0", "sim.dt_s=0", "sim.dt_s=-0.01", "map.resolution_m=-0.05",
        "robot.radius_m=0", "sim.seed=-1", "lidar.rate_hz=nan"}) {
    const std::string message = inputErrorOf([&] { loadConfig("", {bad}); });
    EXPECT_FALSE(message.empty()) << bad;
    EXPECT_NE(message.find(bad.substr(0, bad.find('='))), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(Config, CrossFieldRules) {
  EXPECT_FALSE(inputErrorOf([] { loadConfig("", {"lidar.range_min_m=20"}); }).empty());
  EXPECT_FALSE(inputErrorOf([] { loadConfig("", {"map.free_thresh=0.9"}); }).empty());
}

TEST(Config, MalformedOverridesAndFiles) {
  EXPECT_FALSE(inputErrorOf([] { loadConfig("", {"beams=3"}); }).empty());
  EXPECT_FALSE(inputErrorOf([] { loadConfig("", {"lidar.=3"}); }).empty());
  EXPECT_FALSE(inputErrorOf([] { loadConfig("/no/such/config.yaml"); }).empty());
  const std::string path = writeTemp("syntax.yaml", "lidar: [beams: 3\n");
  EXPECT_NE(inputErrorOf([&] { loadConfig(path); }).find("syntax.yaml"), std::string::npos);
}

TEST(Config, ValidateCatchesValuesSetInCode) {
  Config c;
  c.lidar.beams = 0;
  EXPECT_THROW(validateConfig(c), InputError);
  EXPECT_NO_THROW(validateConfig(Config{}));
}

// Issue #17: keys that are lists or mappings were an internal error (exit 1).
TEST(Config, KeysThatAreNotNamesAreInputErrors) {
  const std::pair<const char*, const char*> cases[] = {
      {"[a]: 1\n", "line 1"}, {"{a: 1}: 2\n", "line 1"}, {"lidar:\n  [beams]: 3\n", "line 2"}};
  for (const auto& [text, line] : cases) {
    SCOPED_TRACE(text);
    const std::string path = writeTemp("non_scalar_key.yaml", text);
    const std::string message = inputErrorOf([&] { loadConfig(path); });
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(line), std::string::npos) << message;
  }
}

// Issue #17: every number has an upper bound (huge values would overflow or allocate).
TEST(Config, HugeValuesAreOutOfRange) {
  for (const char* key :
       {"motor.resistance_ohm", "motor.inertia_kg_m2", "motor.supply_voltage_v",
        "motor.viscous_friction_nm_s", "lidar.range_min_m", "marbles.min_spacing_m",
        "wander.cruise_speed_m_s", "wander.turn_rate_rad_s"}) {
    SCOPED_TRACE(key);
    const std::string message =
        inputErrorOf([&] { loadConfig("", {std::string(key) + "=1e300"}); });
    EXPECT_NE(message.find("out of range"), std::string::npos) << message;
  }
  for (const char* value : {".nan", ".inf", "-.inf"})
    EXPECT_NE(inputErrorOf([&] { loadConfig("", {std::string("sim.dt_s=") + value}); }), "");
}

}  // namespace
}  // namespace marblebot
