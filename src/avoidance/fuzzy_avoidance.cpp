#include "marblebot/avoidance/fuzzy_avoidance.h"

#include <fl/Headers.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "marblebot/core/error.h"

namespace marblebot {
namespace {

constexpr const char* kInputNames[] = {"obstacleLeft", "obstacleCenter", "obstacleRight"};
constexpr const char* kGoalInput = "goalDirection";
constexpr const char* kOutputNames[] = {"mSpeed", "mSteer"};
// The engines' input universe ends here; beyond it a range means "nothing near".
constexpr double kMaxSectorRangeM = 10.0;

// fuzzylite appends "{at file::function() [line:N]}" and a stack trace: keep the first line.
std::string firstLine(const std::string& text) {
  const std::string line = text.substr(0, text.find('\n'));
  const std::size_t at = line.find(" {at ");
  return at == std::string::npos ? line : line.substr(0, at);
}

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw InputError("avoidance rules " + path + ": " + what);
}

std::string readFile(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) fail(path, "no such file");
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) fail(path, "cannot be read");
  return text.str();
}

void checkVariables(const fl::Engine& engine, const std::string& path) {
  for (const char* name : kInputNames)
    if (!engine.hasInputVariable(name))
      fail(path, std::string("missing input variable '") + name +
                     "' (expected obstacleLeft, obstacleCenter, obstacleRight [, goalDirection])");
  for (const char* name : kOutputNames)
    if (!engine.hasOutputVariable(name))
      fail(path, std::string("missing output variable '") + name + "' (expected mSpeed, mSteer)");
  for (std::size_t i = 0; i < engine.numberOfInputVariables(); ++i) {
    const std::string name = engine.getInputVariable(i)->getName();
    const bool known =
        name == kGoalInput ||
        std::find(std::begin(kInputNames), std::end(kInputNames), name) != std::end(kInputNames);
    if (!known) fail(path, "unknown input variable '" + name + "'");
  }
  for (std::size_t i = 0; i < engine.numberOfOutputVariables(); ++i) {
    const std::string name = engine.getOutputVariable(i)->getName();
    if (name != kOutputNames[0] && name != kOutputNames[1])
      fail(path, "unknown output variable '" + name + "'");
  }
  if (engine.numberOfRuleBlocks() == 0) fail(path, "no rule block");
  for (std::size_t i = 0; i < engine.numberOfRuleBlocks(); ++i) {
    const fl::RuleBlock* block = engine.getRuleBlock(i);
    // fuzzylite 6 throws from process() without one, even if no rule uses "and".
    if (!block->getConjunction())
      fail(path,
           "rule block '" + block->getName() + "' has no conjunction (add 'conjunction: Minimum')");
    if (block->numberOfRules() == 0)
      fail(path, "rule block '" + block->getName() + "' has no rules");
    for (std::size_t r = 0; r < block->numberOfRules(); ++r)
      if (!block->getRule(r)->isLoaded())
        fail(path, "rule '" + block->getRule(r)->getText() + "' did not load");
  }
  std::string status;
  if (!engine.isReady(&status)) fail(path, "engine not ready: " + firstLine(status));
}

}  // namespace

struct FuzzyRuleBase::Impl {
  std::string path;
  std::unique_ptr<fl::Engine> engine;
  fl::InputVariable* left = nullptr;
  fl::InputVariable* centre = nullptr;
  fl::InputVariable* right = nullptr;
  fl::InputVariable* goal = nullptr;
  fl::OutputVariable* speed = nullptr;
  fl::OutputVariable* steer = nullptr;
};

FuzzyRuleBase::FuzzyRuleBase(const std::string& fll_path) : impl_(std::make_unique<Impl>()) {
  impl_->path = fll_path;
  const std::string text = readFile(fll_path);
  try {
    impl_->engine.reset(fl::FllImporter().fromString(text));
  } catch (const fl::Exception& e) {
    fail(fll_path, firstLine(e.getWhat()));
  } catch (const std::exception& e) {
    fail(fll_path, firstLine(e.what()));
  }
  if (!impl_->engine) fail(fll_path, "fuzzylite returned no engine");
  fl::Engine& engine = *impl_->engine;
  checkVariables(engine, fll_path);
  impl_->left = engine.getInputVariable(kInputNames[0]);
  impl_->centre = engine.getInputVariable(kInputNames[1]);
  impl_->right = engine.getInputVariable(kInputNames[2]);
  if (engine.hasInputVariable(kGoalInput)) impl_->goal = engine.getInputVariable(kGoalInput);
  impl_->speed = engine.getOutputVariable(kOutputNames[0]);
  impl_->steer = engine.getOutputVariable(kOutputNames[1]);
  // One trial run, so that an engine that loads but cannot process fails here, as bad input.
  try {
    evaluate({1.0, 1.0, 1.0}, 0.0);
  } catch (const fl::Exception& e) {
    fail(fll_path, firstLine(e.getWhat()));
  }
}

FuzzyRuleBase::~FuzzyRuleBase() = default;

FuzzyOutputs FuzzyRuleBase::evaluate(const SectorRanges& sectors, double goal_direction_rad) {
  Impl& m = *impl_;
  m.left->setValue(sectors.left_m);
  m.centre->setValue(sectors.centre_m);
  m.right->setValue(sectors.right_m);
  if (m.goal) m.goal->setValue(std::isfinite(goal_direction_rad) ? goal_direction_rad : 0.0);
  m.engine->process();
  FuzzyOutputs out;
  out.speed_fraction = m.speed->getValue();
  out.steer = m.steer->getValue();
  // No rule fired: fuzzylite gives the output's default, NaN unless the file sets one.
  if (!std::isfinite(out.speed_fraction)) out.speed_fraction = 0.0, out.defaulted = true;
  if (!std::isfinite(out.steer)) out.steer = 0.5, out.defaulted = true;
  return out;
}

bool FuzzyRuleBase::hasGoalInput() const {
  return impl_->goal != nullptr;
}
const std::string& FuzzyRuleBase::path() const {
  return impl_->path;
}

FuzzyAvoidance::FuzzyAvoidance(const AvoidanceConfig& config, const RobotConfig& robot)
    : config_(config), robot_(robot) {
  if (config.escape_exit_m <= config.escape_enter_m)
    throw InputError("avoidance.escape_exit_m " + std::to_string(config.escape_exit_m) +
                     ": expected more than avoidance.escape_enter_m (" +
                     std::to_string(config.escape_enter_m) + ")");
  if (config.rules_file.empty()) throw InputError("avoidance.rules_file '': expected an FLL file");
  rules_ = std::make_shared<FuzzyRuleBase>(config.rules_file);
}

VelocityCommand FuzzyAvoidance::decide(const LaserScan& scan,
                                       std::optional<double> goal_direction_rad) {
  const SectorRanges s = extractSectors(scan, config_.centre_fraction, kMaxSectorRangeM);
  status_.sectors = s;
  status_.outputs = rules_->evaluate(s, goal_direction_rad.value_or(0.0));
  // Escape state: commit to one side so symmetric walls cannot make the rules dither.
  if (escape_direction_ == 0 && s.centre_m < config_.escape_enter_m) {
    if (goal_direction_rad && std::abs(s.left_m - s.right_m) < 0.2)
      escape_direction_ = *goal_direction_rad < 0 ? -1 : 1;
    else
      escape_direction_ = s.left_m >= s.right_m ? 1 : -1;
  } else if (escape_direction_ != 0 && s.centre_m > config_.escape_exit_m) {
    escape_direction_ = 0;
  }
  status_.escaping = escape_direction_ != 0;
  if (status_.escaping) return {0.0, escape_direction_ * config_.escape_turn_rate_rad_s};
  const double speed = std::clamp(status_.outputs.speed_fraction, -1.0, 1.0) * robot_.max_speed_m_s;
  const double turn =
      std::clamp((0.5 - status_.outputs.steer) * 2.0, -1.0, 1.0) * robot_.max_turn_rate_rad_s;
  return {speed, turn};
}

}  // namespace marblebot
