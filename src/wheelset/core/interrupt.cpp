#include "wheelset/core/interrupt.hpp"

#include <atomic>
#include <csignal>

namespace wheelset::core {
namespace {

std::atomic<int> requested{0};
static_assert(std::atomic<int>::is_always_lock_free, "the handler's store must be async-signal-safe");

extern "C" void on_stop_signal(int sig) { requested.store(sig, std::memory_order_relaxed); }

}  // namespace

void install_stop_handlers() {
  struct sigaction a {};
  a.sa_handler = on_stop_signal;
  sigemptyset(&a.sa_mask);
  a.sa_flags = SA_RESETHAND;  // the second signal takes the default action: the process ends at once
  sigaction(SIGINT, &a, nullptr);
  sigaction(SIGTERM, &a, nullptr);
}

int stop_signal() { return requested.load(std::memory_order_relaxed); }

void request_stop(int sig) { requested.store(sig, std::memory_order_relaxed); }

std::string stop_message() {
  const int s = stop_signal();
  if (s == SIGINT) return "interrupted by SIGINT";
  if (s == SIGTERM) return "interrupted by SIGTERM";
  return "interrupted by signal " + std::to_string(s);
}

}  // namespace wheelset::core
