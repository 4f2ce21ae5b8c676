#pragma once
// Two error channels (STYLE.md, habit 4):
//  - InputError: the user's input is wrong (file, key, value, flag). The app turns it into one
//    line on stderr and exit code 2. The message names the thing and what was expected.
//  - MB_ASSERT: our own bug. Throws InternalError (never aborts), reported with exit code 1.
#include <stdexcept>
#include <string>

namespace marblebot {

/// Bad user input: a file, key, value or flag. Exit code 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

/// A run that failed at run time for a reason other than bad input. Exit code 1.
class RunError : public std::runtime_error {
 public:
  explicit RunError(const std::string& message) : std::runtime_error(message) {}
};

/// A broken internal invariant (a bug in marblebot). Exit code 1.
class InternalError : public std::logic_error {
 public:
  explicit InternalError(const std::string& message) : std::logic_error(message) {}
};

[[noreturn]] void throwInternalError(const char* condition, const char* file, int line,
                                     const std::string& message);

}  // namespace marblebot

/// Always-on check of an internal invariant (Drake's DRAKE_DEMAND); not for user input.
#define MB_ASSERT(condition, message)                                                             \
  do {                                                                                            \
    if (!(condition)) ::marblebot::throwInternalError(#condition, __FILE__, __LINE__, (message)); \
  } while (false)
