// wheelset: railway wheelset dynamics and derailment prediction. Command-line entry point.
#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <string>

#include "commands.hpp"
#include "heap.hpp"
#include "wheelset/core/error.hpp"
#include "wheelset/core/interrupt.hpp"

int main(int argc, char** argv) {
  using namespace wheelset::cli;
  prepare_heap();
  CLI::App app{"wheelset " WHEELSET_VERSION ": non-linear railway wheelset dynamics and derailment prediction",
               "wheelset"};
  app.set_version_flag("--version", "wheelset " WHEELSET_VERSION);
  app.require_subcommand(1);
  register_hertz(app);
  register_creep(app);
  register_geometry(app);
  int exit_code = kOk;
  register_run(app, exit_code);
  register_stability(app);
  register_steady(app);
  register_limit_cycle(app);
  register_bifurcation(app);
  register_sweep(app);
  register_cache(app);
  wheelset::core::install_stop_handlers();

  try {
    if (argc > 1 && argv[1][0] != '-') {
      try {
        app.get_subcommand(argv[1]);
      } catch (const CLI::OptionNotFound&) {
        std::string known;
        for (const CLI::App* sub : app.get_subcommands({})) known += (known.empty() ? "" : ", ") + sub->get_name();
        throw wheelset::InputError(fmt::format("unknown command '{}' (known: {})", argv[1], known));
      }
    }
    app.parse(argc, argv);
    if (const int sig = wheelset::core::stop_signal()) {  // what was computed is written: say so, exit 128 + sig
      fmt::print(stderr, "wheelset: {}: the runs stopped at their next step; their results up to there are written "
                         "(termination \"interrupted\")\n", wheelset::core::stop_message());
      return kInterrupted + sig;
    }
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with exit code 0 in CLI11.
    if (e.get_exit_code() == 0) return app.exit(e);
    fmt::print(stderr, "wheelset: error: {}\n", e.what());
    fmt::print(stderr, "Run with --help for usage.\n");
    return kBadInput;
  } catch (const wheelset::InputError& e) {
    fmt::print(stderr, "wheelset: error: {}\n", e.what());
    return kBadInput;
  } catch (const wheelset::IoError& e) {
    fmt::print(stderr, "wheelset: I/O error: {}\n", e.what());
    return kIoError;
  } catch (const std::exception& e) {
    fmt::print(stderr, "wheelset: internal error: {}\n", e.what());
    return kInternalError;
  }
  return exit_code;
}
