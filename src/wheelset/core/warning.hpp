#pragma once
// Warnings of the library: something went wrong that the library recovered from (a corrupt cache file rebuilt), which
// the user should still hear of. They go to a handler: by default standard error ("wheelset: warning: ..."); a
// program or a test may install its own.

#include <functional>
#include <string_view>

namespace wheelset::core {

using WarningHandler = std::function<void(std::string_view)>;

/// Passes the message to the current handler (thread-safe).
void warn(std::string_view message);
/// Installs a handler (an empty one restores the default) and returns the previous one.
WarningHandler set_warning_handler(WarningHandler handler);

}  // namespace wheelset::core
