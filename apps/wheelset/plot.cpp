// Figures are drawn by the Python package scripts/wheelset_py (matplotlib), run as
// `/usr/bin/python3 -m wheelset_py.<module> DIR` with the scripts folder on PYTHONPATH; the tool finds that folder
// next to its source tree or through WHEELSET_SCRIPTS. The interpreter is started with posix_spawn from an argument
// vector, without a shell, so that no character of a path is interpreted.
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "commands.hpp"

extern char** environ;

namespace wheelset::cli {

namespace {
constexpr const char* kPython = "/usr/bin/python3";
constexpr std::string_view kPackage = "wheelset_py";
constexpr std::string_view kPythonPath = "PYTHONPATH=";

std::filesystem::path scripts_dir() {
  if (const char* env = std::getenv("WHEELSET_SCRIPTS")) return env;
  return WHEELSET_SOURCE_DIR "/scripts";
}

/// This process's environment with PYTHONPATH set to `dir` (before any PYTHONPATH already set).
std::vector<std::string> child_environment(const std::filesystem::path& dir) {
  std::vector<std::string> env;
  std::string pythonpath = std::string(kPythonPath) + dir.string();
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    const std::string_view entry(*e);
    if (entry.starts_with(kPythonPath)) {
      if (entry.size() > kPythonPath.size()) pythonpath += ":" + std::string(entry.substr(kPythonPath.size()));
    } else {
      env.emplace_back(entry);
    }
  }
  env.push_back(std::move(pythonpath));
  return env;
}

std::vector<char*> pointers(std::vector<std::string>& strings) {
  std::vector<char*> out;
  out.reserve(strings.size() + 1);
  for (auto& s : strings) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}
}  // namespace

void run_script(const std::string& module, const std::filesystem::path& dir) {
  const auto scripts = scripts_dir();
  const auto source = scripts / std::string(kPackage) / (module + ".py");
  if (!std::filesystem::exists(source)) {
    fmt::print(stderr, "wheelset: warning: {} not found; no figures drawn\n", source.string());
    return;
  }
  std::vector<std::string> args{kPython, "-m", fmt::format("{}.{}", kPackage, module), dir.string()};
  const std::string shown = fmt::format("PYTHONPATH={} {} -m {}.{} {}", scripts.string(), kPython, kPackage, module,
                                        dir.string());
  auto env = child_environment(scripts);
  auto argv = pointers(args);
  auto envp = pointers(env);
  std::fflush(stdout);  // the child writes to the same stdout
  std::fflush(stderr);
  pid_t pid = 0;
  if (const int err = posix_spawn(&pid, kPython, nullptr, nullptr, argv.data(), envp.data()); err != 0) {
    fmt::print(stderr, "wheelset: warning: cannot start {} ({}); no figures drawn\n", kPython, std::strerror(err));
    return;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      fmt::print(stderr, "wheelset: warning: waiting for the figures failed ({}: {})\n", shown, std::strerror(errno));
      return;
    }
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    fmt::print(stderr, "wheelset: warning: drawing the figures failed ({})\n", shown);
}

}  // namespace wheelset::cli
