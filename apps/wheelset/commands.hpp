#pragma once
// Subcommands of the wheelset tool, one file each. Each registers itself on the top-level app; its callback
// does the work and may throw wheelset::InputError / IoError, which main() turns into exit codes
// (docs/cli.md, "Exit codes").

#include <CLI/CLI.hpp>
#include <filesystem>

#include "wheelset/io/case_file.hpp"

namespace wheelset::cli {

/// Exit codes of the tool (documented in docs/cli.md).
enum ExitCode : int {
  kOk = 0,
  kInternalError = 1,  ///< a bug: an unexpected exception
  kBadInput = 2,       ///< bad command line, case file or profile: the message names the value
  kIoError = 3,        ///< a file could not be read or written
  kSimulationFailed = 4,  ///< the integration failed (results up to the failure are written)
  kInterrupted = 128,     ///< + the signal: SIGINT (130) or SIGTERM (143) stopped the runs (results written)
};

void register_hertz(CLI::App& app);
void register_creep(CLI::App& app);
void register_geometry(CLI::App& app);
/// Commands whose outcome sets the exit code write it to exit_code.
void register_run(CLI::App& app, int& exit_code);

void register_stability(CLI::App& app);
void register_steady(CLI::App& app);
void register_limit_cycle(CLI::App& app);
void register_bifurcation(CLI::App& app);
void register_sweep(CLI::App& app);
void register_cache(CLI::App& app);

/// Runs the Python module wheelset_py.<module> (scripts/wheelset_py, python3-matplotlib) on a directory to draw its
/// figures; prints a warning and continues when the module or matplotlib is unavailable.
void run_script(const std::string& module, const std::filesystem::path& dir);

}  // namespace wheelset::cli
