#include "wheelset/core/warning.hpp"

#include <cstdio>
#include <mutex>
#include <string>

namespace wheelset::core {
namespace {

std::mutex mutex;
WarningHandler handler;

}  // namespace

void warn(std::string_view message) {
  const std::lock_guard<std::mutex> lock(mutex);
  if (handler) {
    handler(message);
    return;
  }
  const std::string line = "wheelset: warning: " + std::string(message) + "\n";
  std::fputs(line.c_str(), stderr);
}

WarningHandler set_warning_handler(WarningHandler h) {
  const std::lock_guard<std::mutex> lock(mutex);
  WarningHandler previous = std::move(handler);
  handler = std::move(h);
  return previous;
}

}  // namespace wheelset::core
