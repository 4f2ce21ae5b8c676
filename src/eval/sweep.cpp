// Sweep files, their expansion into runs, the manifest and the status of each run.
#include "marblebot/eval/sweep.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "marblebot/core/error.h"
#include "marblebot/eval/mission_experiment.h"

namespace marblebot::eval {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

const std::set<std::string> kTopKeys = {"maps",   "seeds", "duration", "marbles",
                                        "config", "set",   "out",      "variants"};
const std::set<std::string> kVariantKeys = {"name",     "modules", "set",  "config",
                                            "duration", "marbles", "case", "kidnap_at"};
const std::set<std::string> kModules = {"localization", "route",  "planner",
                                        "avoidance",    "vision", "collect"};

std::string joined(const std::set<std::string>& names) {
  std::string text;
  for (const std::string& n : names) text += (text.empty() ? "" : ", ") + n;
  return text;
}

// Reads one sweep file: each message names the file and the key.
class SweepReader {
 public:
  explicit SweepReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw InputError(source_ + ": " + where + ": " + what);
  }
  void checkKeys(const YAML::Node& node, const std::set<std::string>& known,
                 const std::string& where) const {
    if (!node.IsMap()) fail(where, "expected a mapping of keys");
    for (const auto& item : node) {
      const std::string key = item.first.as<std::string>();
      if (!known.count(key)) fail(where + key, "unknown key; expected one of " + joined(known));
    }
  }
  std::string scalar(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(key, "expected a single value");
    return node.as<std::string>();
  }
  std::vector<std::string> scalars(const YAML::Node& node, const std::string& key) const {
    if (node.IsScalar()) return {node.as<std::string>()};
    if (!node.IsSequence()) fail(key, "expected a list");
    std::vector<std::string> values;
    for (const auto& item : node) values.push_back(scalar(item, key));
    return values;
  }
  double number(const YAML::Node& node, const std::string& key) const {
    try {
      return node.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "'" + scalar(node, key) + "' is not a number");
    }
  }
  std::uint64_t seed(const YAML::Node& node, const std::string& key) const {
    const std::string text = scalar(node, key);
    if (!std::regex_match(text, std::regex("[0-9]{1,19}")))
      fail(key, "'" + text + "' is not a seed (an integer >= 0)");
    return std::stoull(text);
  }
  std::vector<std::uint64_t> seeds(const YAML::Node& node) const {
    std::vector<std::uint64_t> values;
    if (node.IsMap()) {
      checkKeys(node, {"from", "to"}, "seeds.");
      if (!node["from"] || !node["to"]) fail("seeds", "expected {from: FIRST, to: LAST}");
      const std::uint64_t from = seed(node["from"], "seeds.from"),
                          to = seed(node["to"], "seeds.to");
      if (to < from || to - from >= 100000) fail("seeds", "expected from <= to, at most 100000");
      for (std::uint64_t s = from; s <= to; ++s) values.push_back(s);
    } else {
      if (!node.IsSequence() || node.size() == 0) fail("seeds", "expected a list or {from, to}");
      for (const auto& item : node) values.push_back(seed(item, "seeds"));
    }
    return values;
  }
  void commonArgs(const YAML::Node& node, const std::string& where,
                  std::vector<std::string>& args) const {
    if (node["config"])
      args.insert(args.end(), {"--config", scalar(node["config"], where + "config")});
    if (node["duration"]) {
      number(node["duration"], where + "duration");
      args.insert(args.end(), {"--duration", scalar(node["duration"], where + "duration")});
    }
    if (node["marbles"])
      args.insert(args.end(), {"--marbles", scalar(node["marbles"], where + "marbles")});
    if (node["set"])
      for (const std::string& s : scalars(node["set"], where + "set"))
        args.insert(args.end(), {"--set", s});
  }

 private:
  std::string source_;
};

std::vector<std::string> knownVariantArgs(const std::string& name, const SweepReader& reader,
                                          const std::string& where) {
  for (const MissionVariant& v : knownMissionVariants())
    if (v.name == name) return v.args;
  std::string known;
  for (const MissionVariant& v : knownMissionVariants())
    known += (known.empty() ? "" : ", ") + v.name;
  reader.fail(where, "'" + name + "' is not a variant of eval mission (" + known +
                         "); write {name: ..., modules: ...} for another");
}

void variantCase(const YAML::Node& node, const SweepReader& reader, const std::string& where,
                 std::vector<std::string>& args) {
  if (!node["case"]) {
    if (node["kidnap_at"]) reader.fail(where + "kidnap_at", "expected case: kidnapped beside it");
    return;
  }
  const std::string c = reader.scalar(node["case"], where + "case");
  if (c != "tracking" && c != "global" && c != "kidnapped" && c != "soak")
    reader.fail(where + "case", "'" + c + "': expected tracking, global, kidnapped or soak");
  args.insert(args.end(), {"--route", "none", "--localization", "pf", "--localization-case", c});
  if (node["kidnap_at"]) {
    reader.number(node["kidnap_at"], where + "kidnap_at");
    args.insert(args.end(), {"--kidnap-at", reader.scalar(node["kidnap_at"], where + "kidnap_at")});
  }
}

SweepVariant readVariant(const YAML::Node& node, std::size_t index, const SweepReader& reader,
                         const std::vector<std::string>& common) {
  const std::string where = "variants[" + std::to_string(index) + "].";
  SweepVariant v;
  if (node.IsScalar()) {
    v.name = node.as<std::string>();
    v.args = common;
    const std::vector<std::string> more = knownVariantArgs(v.name, reader, where + "name");
    v.args.insert(v.args.end(), more.begin(), more.end());
    return v;
  }
  reader.checkKeys(node, kVariantKeys, where);
  if (!node["name"]) reader.fail(where + "name", "missing: every variant needs a name");
  v.name = reader.scalar(node["name"], where + "name");
  if (!std::regex_match(v.name, std::regex("[A-Za-z0-9._-]+")))
    reader.fail(where + "name", "'" + v.name + "': expected letters, digits, '.', '_', '-'");
  // The variant's config replaces the sweep's; its duration and marbles come after the
  // sweep's (the last one given wins), its --set after the sweep's.
  for (std::size_t i = 0; i < common.size(); i += 2)
    if (!(common[i] == "--config" && node["config"]))
      v.args.insert(v.args.end(), {common[i], common[i + 1]});
  reader.commonArgs(node, where, v.args);
  if (node["modules"]) {
    reader.checkKeys(node["modules"], kModules, where + "modules.");
    for (const auto& item : node["modules"]) {
      const std::string module = item.first.as<std::string>();
      v.args.insert(v.args.end(),
                    {"--" + module, reader.scalar(item.second, where + "modules." + module)});
    }
  }
  variantCase(node, reader, where, v.args);
  return v;
}

std::vector<SweepVariant> readVariants(const YAML::Node& root, const SweepReader& reader,
                                       const std::vector<std::string>& common) {
  if (!root["variants"]) return {{"default", common}};
  const YAML::Node list = root["variants"];
  if (!list.IsSequence() || list.size() == 0) reader.fail("variants", "expected a list");
  std::vector<SweepVariant> variants;
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    variants.push_back(readVariant(list[i], i, reader, common));
    if (!names.insert(variants.back().name).second)
      reader.fail("variants", "'" + variants.back().name + "' is named twice");
  }
  return variants;
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

SweepSpec parseSweepYaml(const std::string& text, const std::string& source) {
  const SweepReader reader(source);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(source + ": line " + std::to_string(e.mark.line + 1) + ": not valid YAML (" +
                     e.msg + ")");
  }
  reader.checkKeys(root, kTopKeys, "");
  SweepSpec spec;
  spec.source = source;
  if (!root["maps"]) reader.fail("maps", "missing: expected a list of map files");
  spec.maps = reader.scalars(root["maps"], "maps");
  if (spec.maps.empty()) reader.fail("maps", "expected at least one map");
  if (!root["seeds"]) reader.fail("seeds", "missing: expected a list or {from, to}");
  spec.seeds = reader.seeds(root["seeds"]);
  std::vector<std::string> common;
  reader.commonArgs(root, "", common);
  spec.variants = readVariants(root, reader, common);
  if (root["out"]) spec.out_dir = reader.scalar(root["out"], "out");
  return spec;
}

SweepSpec readSweepFile(const std::string& path) {
  if (!fs::is_regular_file(path)) throw InputError(path + ": no such sweep file");
  return parseSweepYaml(readText(path), path);
}

SweepRun makeSweepRun(const std::string& map, const SweepVariant& v, std::uint64_t seed) {
  SweepRun r;
  r.map = fs::path(map).stem().string();
  r.variant = v.name;
  r.seed = seed;
  r.id = r.map + "_" + v.name + "_" + std::to_string(seed);
  r.args = {"--map", map};
  r.args.insert(r.args.end(), v.args.begin(), v.args.end());
  r.args.insert(r.args.end(), {"--seed", std::to_string(seed)});
  r.out = "runs/" + r.id;
  return r;
}

std::vector<SweepRun> expandSweep(const SweepSpec& spec) {
  std::map<std::string, std::string> stems;
  std::vector<SweepRun> runs;
  for (const std::string& map : spec.maps) {
    const std::string stem = fs::path(map).stem().string();
    if (stems.count(stem) && stems[stem] != map)
      throw InputError(spec.source + ": maps: " + stems[stem] + " and " + map +
                       " have the same name '" + stem + "' (run ids would clash)");
    stems[stem] = map;
    for (const SweepVariant& v : spec.variants)
      for (std::uint64_t seed : spec.seeds) runs.push_back(makeSweepRun(map, v, seed));
  }
  return runs;
}

std::string manifestJson(const std::vector<SweepRun>& runs) {
  Json list = Json::array();
  for (const SweepRun& r : runs)
    list.push_back({{"id", r.id},
                    {"map", r.map},
                    {"variant", r.variant},
                    {"seed", r.seed},
                    {"out", r.out},
                    {"command", r.command}});
  Json j;
  j["runs"] = list;
  return j.dump(2) + "\n";
}

std::string manifestCsv(const std::vector<SweepRun>& runs) {
  std::ostringstream out;
  out << "id,map,variant,seed,out,command\n";
  for (const SweepRun& r : runs) {
    std::string command;
    for (const std::string& a : r.command) command += (command.empty() ? "" : " ") + a;
    out << r.id << ',' << r.map << ',' << r.variant << ',' << r.seed << ',' << r.out << ",\""
        << std::regex_replace(command, std::regex("\""), "\"\"") << "\"\n";
  }
  return out.str();
}

std::vector<SweepRun> parseManifestJson(const std::string& text, const std::string& source) {
  try {
    std::vector<SweepRun> runs;
    const Json manifest = Json::parse(text);  // kept: the loop reads into it
    for (const Json& j : manifest.at("runs")) {
      SweepRun r;
      r.id = j.at("id").get<std::string>();
      r.map = j.at("map").get<std::string>();
      r.variant = j.at("variant").get<std::string>();
      r.seed = j.at("seed").get<std::uint64_t>();
      r.out = j.at("out").get<std::string>();
      r.command = j.at("command").get<std::vector<std::string>>();
      runs.push_back(std::move(r));
    }
    return runs;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source + ": not a sweep manifest (" + e.what() + ")");
  }
}

std::string runStatusJson(const RunStatus& s) {
  Json j;
  j["id"] = s.id;
  j["exit_code"] = s.exit_code;
  j["error"] = s.error;
  j["wall_time_s"] = s.wall_time_s;
  return j.dump(2) + "\n";
}

std::optional<RunStatus> readRunStatus(const std::string& path) {
  if (!fs::is_regular_file(path)) return std::nullopt;
  try {
    const Json j = Json::parse(readText(path));
    return RunStatus{j.at("id").get<std::string>(), j.at("exit_code").get<int>(),
                     j.at("error").get<std::string>(), j.at("wall_time_s").get<double>()};
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

bool runFinished(const std::string& dir, const std::vector<std::string>& command) {
  const fs::path summary = fs::path(dir) / "summary.json";
  if (!fs::is_regular_file(summary)) return false;
  try {
    const Json j = Json::parse(readText(summary.string()));
    return j.value("completed", false) && j.contains("command") &&
           j.at("command").get<std::vector<std::string>>() == command;
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

}  // namespace marblebot::eval
