#include "marblebot/core/config.h"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <type_traits>

#include "config_schema.h"
#include "marblebot/core/error.h"

namespace marblebot {
namespace {

using config_schema::Range;

std::string formatNumber(double value) {
  char buffer[64];
  auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  std::string text(buffer, result.ptr);
  // Keep YAML reading it back as a float, not an integer.
  if (std::isfinite(value) && text.find_first_of(".e") == std::string::npos) text += ".0";
  return text;
}

// Shortest form for messages: "1" rather than "1.0".
std::string formatForMessage(double value) {
  char buffer[64];
  auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string describeRange(const Range& r) {
  const auto formatNumber = formatForMessage;
  const bool has_min = std::isfinite(r.min), has_max = std::isfinite(r.max);
  if (has_min && has_max)
    return std::string(r.min_open ? "(" : "[") + formatNumber(r.min) + ", " + formatNumber(r.max) +
           (r.max_open ? ")" : "]");
  if (has_min) return std::string(r.min_open ? "> " : ">= ") + formatNumber(r.min);
  if (has_max) return std::string(r.max_open ? "< " : "<= ") + formatNumber(r.max);
  return "any value";
}

bool inRange(double value, const Range& r) {
  if (!std::isfinite(value)) return false;
  if (r.min_open ? !(value > r.min) : !(value >= r.min)) return false;
  if (r.max_open ? !(value < r.max) : !(value <= r.max)) return false;
  return true;
}

template <class T>
const char* typeName() {
  if constexpr (std::is_same_v<T, bool>)
    return "true or false";
  else if constexpr (std::is_integral_v<T>)
    return "an integer";
  else
    return "a number";
}

// Checks every field against its range; `source` names where the values came from.
class RangeChecker {
 public:
  explicit RangeChecker(std::string source) : source_(std::move(source)) {}
  void section(const char* name) { section_ = name; }
  template <class T>
  void field(const char* key, const T& value, const Range& range, const char*) {
    if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::string>) {
      return;
    } else {
      if (!inRange(static_cast<double>(value), range)) {
        std::ostringstream message;
        message << source_ << ": " << section_ << "." << key << " = " << value
                << " is out of range; expected " << describeRange(range);
        throw InputError(message.str());
      }
    }
  }

 private:
  std::string source_;
  std::string section_;
};

// A RangeChecker for the fields of one section only.
class SectionRangeChecker {
 public:
  SectionRangeChecker(std::string source, std::string section)
      : checker_(std::move(source)), wanted_(std::move(section)) {}
  void section(const char* name) {
    active_ = wanted_ == name;
    if (active_) {
      checker_.section(name);
      found_ = true;
    }
  }
  template <class T>
  void field(const char* key, const T& value, const Range& range, const char* description) {
    if (active_) checker_.field(key, value, range, description);
  }
  bool found() const { return found_; }

 private:
  RangeChecker checker_;
  std::string wanted_;
  bool active_ = false;
  bool found_ = false;
};

// Checks the section `name` of the schema, holding `values`, against its ranges.
template <class Section>
void validateSectionOf(Section Config::*member, const char* name, const Section& values,
                       const std::string& source) {
  Config config;
  config.*member = values;
  SectionRangeChecker checker(source, name);
  config_schema::visitConfig(static_cast<const Config&>(config), checker);
  MB_ASSERT(checker.found(), std::string("config schema has no section ") + name);
}

// Reads values from a YAML tree into the config, rejecting unknown keys and wrong types.
class YamlReader {
 public:
  YamlReader(const YAML::Node& root, std::string source)
      : root_(root), source_(std::move(source)) {}

  void section(const char* name) {
    section_name_ = name;
    known_sections_.insert(name);
    // Read through a const node so that looking up a missing section does not create it, and
    // rebind with reset(): Node::operator= would write into the node held before.
    const YAML::Node& root = root_;
    const YAML::Node found = root.IsMap() ? root[name] : YAML::Node();
    has_section_ = found.IsDefined() && !found.IsNull();
    if (has_section_ && !found.IsMap())
      throw InputError(source_ + ": section '" + name + "' must be a mapping of key: value");
    if (has_section_) section_node_.reset(found);
  }

  template <class T>
  void field(const char* key, T& value, const Range& range, const char*) {
    known_keys_[section_name_].insert(key);
    if (!has_section_) return;
    const YAML::Node& section = section_node_;
    const YAML::Node node = section[key];
    if (!node) return;
    value = parse<T>(node, key);
    RangeChecker checker(source_);
    checker.section(section_name_.c_str());
    checker.field(key, value, range, "");
  }

  /// After the visit: anything in the YAML that the schema does not know is an error.
  void rejectUnknownKeys() const {
    if (!root_ || root_.IsNull()) return;
    if (!root_.IsMap()) throw InputError(source_ + ": expected a mapping of sections at the top");
    for (const auto& entry : root_) {
      const std::string section = scalarKey(entry.first, "section");
      if (!known_sections_.count(section))
        throw InputError(source_ + ": unknown section '" + section + "'; expected one of " +
                         joined(known_sections_));
      if (!entry.second.IsMap()) continue;
      for (const auto& item : entry.second) {
        const std::string key = scalarKey(item.first, "key in section '" + section + "'");
        const auto& keys = known_keys_.at(section);
        if (!keys.count(key))
          throw InputError(source_ + ": unknown key '" + section + "." + key +
                           "'; expected one of " + joined(keys));
      }
    }
  }

 private:
  template <class T>
  T parse(const YAML::Node& node, const char* key) const {
    const std::string text = node.IsScalar() ? node.Scalar() : std::string("(not a scalar)");
    try {
      if (!node.IsScalar()) throw YAML::BadConversion(node.Mark());
      if constexpr (std::is_same_v<T, std::string>) {
        return node.Scalar();
      } else if constexpr (std::is_same_v<T, bool>) {
        return node.as<bool>();
      } else if constexpr (std::is_integral_v<T>) {
        // yaml-cpp would wrap "-1" into a huge unsigned value; reject signs for unsigned.
        if (std::is_unsigned_v<T> && !text.empty() && text[0] == '-')
          throw YAML::BadConversion(node.Mark());
        return node.as<T>();
      } else {
        const T parsed = node.as<T>();
        if (!std::isfinite(parsed)) throw YAML::BadConversion(node.Mark());
        return parsed;
      }
    } catch (const YAML::Exception&) {
      throw InputError(source_ + ": " + section_name_ + "." + key + " = '" + text +
                       "' has the wrong type; expected " + typeName<T>() +
                       (std::is_unsigned_v<T> && !std::is_same_v<T, bool> ? " >= 0" : ""));
    }
  }

  // A key must be a plain name: `[a]: 1` or `{a: 1}: 2` is refused, naming its line.
  std::string scalarKey(const YAML::Node& key, const std::string& what) const {
    if (key.IsScalar()) return key.Scalar();
    throw InputError(source_ + ": line " + std::to_string(key.Mark().line + 1) + ": a " + what +
                     " is a " + (key.IsSequence() ? "list" : "mapping") +
                     "; expected a plain name");
  }

  static std::string joined(const std::set<std::string>& names) {
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
  }

  YAML::Node root_;
  std::string source_;
  std::string section_name_;
  YAML::Node section_node_;
  bool has_section_ = false;
  std::set<std::string> known_sections_;
  std::map<std::string, std::set<std::string>> known_keys_;
};

// Writes "section:\n  key: value  # description" lines.
class YamlWriter {
 public:
  void section(const char* name) { out_ << name << ":\n"; }
  template <class T>
  void field(const char* key, const T& value, const Range&, const char* description) {
    out_ << "  " << key << ": ";
    if constexpr (std::is_same_v<T, std::string>)
      out_ << YAML::Node(value);  // quoted when YAML needs it
    else if constexpr (std::is_same_v<T, bool>)
      out_ << (value ? "true" : "false");
    else if constexpr (std::is_integral_v<T>)
      out_ << value;
    else
      out_ << formatNumber(value);
    out_ << "  # " << description << "\n";
  }
  std::string text() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

void applyYaml(Config& config, const YAML::Node& root, const std::string& source) {
  YamlReader reader(root, source);
  config_schema::visitConfig(config, reader);
  reader.rejectUnknownKeys();
}

YAML::Node parseOverride(const std::string& text) {
  const auto equals = text.find('=');
  const auto dot = text.find('.');
  if (equals == std::string::npos || dot == std::string::npos || dot > equals || dot == 0 ||
      dot + 1 == equals)
    throw InputError("--set " + text + ": expected section.key=value, e.g. lidar.beams=100");
  const std::string section = text.substr(0, dot);
  const std::string key = text.substr(dot + 1, equals - dot - 1);
  const std::string value = text.substr(equals + 1);
  YAML::Node root;
  try {
    root[section][key] = YAML::Load(value.empty() ? "''" : value);
  } catch (const YAML::Exception& e) {
    throw InputError("--set " + text + ": value is not valid YAML (" + e.msg + ")");
  }
  return root;
}

void checkCrossFieldRules(const Config& c, const std::string& source) {
  if (c.lidar.range_min_m >= c.lidar.range_max_m)
    throw InputError(source + ": lidar.range_min_m must be below lidar.range_max_m");
  if (c.map.free_thresh >= c.map.occupied_thresh)
    throw InputError(source + ": map.free_thresh must be below map.occupied_thresh");
  if (c.world.profile != "clean" && c.world.profile != "realistic")
    throw InputError(source + ": world.profile = " + c.world.profile +
                     " is not a world profile; expected clean or realistic");
  if (c.world.unmapped_box_min_m > c.world.unmapped_box_max_m)
    throw InputError(source + ": world.unmapped_box_min_m must not exceed unmapped_box_max_m");
  if (c.sim.duration_s != 0.0 && c.sim.duration_s < c.sim.dt_s)
    throw InputError(source +
                     ": sim.duration_s must be 0 (the mission's own limit) or at least one tick "
                     "(sim.dt_s)");
}

}  // namespace

Config loadConfig(const std::string& path, const std::vector<std::string>& overrides) {
  Config config;
  if (!path.empty()) {
    if (!std::filesystem::is_regular_file(path)) throw InputError(path + ": config file not found");
    YAML::Node root;
    try {
      root = YAML::LoadFile(path);
    } catch (const YAML::Exception& e) {
      throw InputError(path + ": not valid YAML at line " + std::to_string(e.mark.line + 1) + ": " +
                       e.msg);
    }
    applyYaml(config, root, path);
    checkCrossFieldRules(config, path);
  }
  for (const auto& text : overrides) {
    applyYaml(config, parseOverride(text), "--set " + text);
    checkCrossFieldRules(config, "--set " + text);
  }
  return config;
}

void validateConfig(const Config& config) {
  RangeChecker checker("config");
  config_schema::visitConfig(config, checker);
  checkCrossFieldRules(config, "config");
}

void validateConfigSection(const LocalizationConfig& localization, const std::string& source) {
  validateSectionOf(&Config::localization, "localization", localization, source);
}

std::string configToYaml(const Config& config) {
  YamlWriter writer;
  config_schema::visitConfig(config, writer);
  return writer.text();
}

}  // namespace marblebot
