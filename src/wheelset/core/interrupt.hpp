#pragma once
// A request to stop, from SIGINT or SIGTERM: the time integrations look at it after every accepted step and end
// with the termination "interrupted"; what was computed is then written as after any other end, and the tool exits
// with 128 + the signal (130, 143: docs/cli.md). A second signal ends the process at once (the default action).

#include <string>

namespace wheelset::core {

/// Installs the handlers for SIGINT and SIGTERM (the command-line tool does, at start).
void install_stop_handlers();
/// The signal that asked to stop, or 0. One relaxed atomic load: cheap enough for every step.
int stop_signal();
/// Asks to stop as signal `sig` would (0 clears the request); for the tests and for embedding programs.
void request_stop(int sig);
/// "interrupted by SIGINT" (or SIGTERM, or the signal's number).
std::string stop_message();

}  // namespace wheelset::core
