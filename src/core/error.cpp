#include "marblebot/core/error.h"

#include <sstream>

namespace marblebot {

void throwInternalError(const char* condition, const char* file, int line,
                        const std::string& message) {
  std::ostringstream text;
  text << "internal error: " << message << " (" << condition << " failed at " << file << ":" << line
       << ")";
  throw InternalError(text.str());
}

}  // namespace marblebot
