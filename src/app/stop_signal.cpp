#include "stop_signal.h"

#include <csignal>

namespace marblebot::app {
namespace {

std::atomic<bool> g_stop_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void requestStop(int) {
  g_stop_requested.store(true);
}

}  // namespace

const std::atomic<bool>* installStopHandlers() {
  std::signal(SIGINT, requestStop);
  std::signal(SIGTERM, requestStop);
  return &g_stop_requested;
}

bool stopRequested() {
  return g_stop_requested.load();
}

}  // namespace marblebot::app
