#include "marblebot/core/error.h"

namespace marblebot {

void throwInternalError(const char* condition, const char* file, int line,
                        const std::string& message) {
  throw InternalError(std::string("internal error: ") + message + " (" + condition + " failed at " +
                      file + ":" + std::to_string(line) + ")");
}

}  // namespace marblebot
