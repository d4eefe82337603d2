// Long runs (issue 16): SIGINT and SIGTERM stop the runs at their next step; what was computed is written as after
// any other end, with the termination "interrupted", and the tool exits 128 + the signal. A run's folder never holds
// one run's time series beside another run's summary. On a terminal, a run shows its progress.
#include <fcntl.h>
#include <stdlib.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "test_util.hpp"

extern char** environ;

namespace wheelset {
namespace {

const std::string kCase = std::string(WHEELSET_SOURCE_DIR) + "/cases/haque1996/cg_load.toml";

nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

/// Starts the tool with `args`, sends `sig` after `delay`, returns its exit code (-1: it did not exit normally).
int run_and_signal(std::vector<std::string> args, int sig, std::chrono::milliseconds delay,
                   const std::filesystem::path& log) {
  args.insert(args.begin(), WHEELSET_CLI);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&files, 2, (log.string() + ".err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, WHEELSET_CLI, &files, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&files);
  std::this_thread::sleep_for(delay);
  kill(pid, sig);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(CliInterrupt, SigintStopsARunWhoseSamplesAndSummaryAreWritten) {
  const auto dir = test::temp_dir("interrupt_run");
  // 10,000 s of motion: some 70 s of work, far more than the 1.5 s before the signal (table cached or not).
  const int code = run_and_signal({"run", kCase, "--out", (dir / "out").string(), "--npy", "--set",
                                   "simulation.end_time=10000.0", "--set", "simulation.output_interval=0.01"},
                                  SIGINT, std::chrono::milliseconds(1500), dir / "log");
  EXPECT_EQ(code, 130);
  const nlohmann::json s = read_json(dir / "out" / "summary.json");
  EXPECT_EQ(s["termination"], "interrupted");
  EXPECT_EQ(s["message"], "interrupted by SIGINT");
  const double t_end = s["termination_time"].get<double>();
  EXPECT_GT(t_end, 0.0);
  EXPECT_LT(t_end, 10000.0);
  // Every sample up to the stop: t = 0, 0.01, ... and the stop itself.
  const auto rows = test::read_rows(dir / "out" / "timeseries.csv");
  std::size_t data_rows = 0;
  for (const auto& r : rows) data_rows += (!r.empty() && r[0][0] != '#' && r[0][0] != 't') ? 1 : 0;
  EXPECT_NEAR(static_cast<double>(data_rows), std::floor(t_end / 0.01) + 2, 1.0);
  for (const auto& e : std::filesystem::directory_iterator(dir / "out"))  // no temporary left behind
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  std::ifstream err(dir.string() + "/log.err");
  const std::string msg((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  EXPECT_NE(msg.find("interrupted by SIGINT"), std::string::npos) << msg;
}

TEST(CliInterrupt, SigtermStopsASweepWhosePointsStayToRunOnResume) {
  const auto dir = test::temp_dir("interrupt_sweep");
  const std::string out = (dir / "sweep").string();
  // Six points of 40 s of motion each (some 0.3 s of work each, one at a time): the signal comes amid them.
  const std::vector<std::string> args = {"sweep", kCase, "--out", out, "--jobs", "1", "--vary",
                                         "simulation.speed=10:30:6", "--set", "simulation.end_time=40.0"};
  EXPECT_EQ(run_and_signal(args, SIGTERM, std::chrono::milliseconds(700), dir / "log"), 143);
  nlohmann::json s = read_json(dir / "sweep" / "summary.json");
  EXPECT_EQ(s["interrupted"], "interrupted by SIGTERM");
  const int present = s["present"].get<int>();
  EXPECT_LT(present, 6);
  EXPECT_EQ(s["missing"].size(), static_cast<std::size_t>(6 - present));
  // No point file holds an interrupted run: the points the signal cut short are missing, to run again ...
  if (std::filesystem::exists(dir / "sweep" / "points")) {  // (none when the signal came before the first point's end)
    for (const auto& e : std::filesystem::directory_iterator(dir / "sweep" / "points")) {
      EXPECT_NE(read_json(e.path())["outcome"], "interrupted") << e.path();
    }
  }
  // ... by the same command, which runs only those.
  std::string cmd;
  for (std::size_t i = 0; i < args.size(); ++i) cmd += (i ? " '" : "'") + args[i] + "'";
  const test::CliResult r = test::run_cli(cmd);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find(std::to_string(6 - present) + " points to run (" + std::to_string(present) + " already done"),
            std::string::npos) << r.err;
  s = read_json(dir / "sweep" / "summary.json");
  EXPECT_EQ(s["present"], 6);
  EXPECT_FALSE(s.contains("interrupted"));
}

TEST(CliInterrupt, SigintStopsALinearAnalysisOverManySpeeds) {
  const auto dir = test::temp_dir("interrupt_stability");
  // 10^6 speeds: minutes of eigenvalue problems; the signal after 1.5 s.
  EXPECT_EQ(run_and_signal({"stability", kCase, "--speeds", "0.2:40:1000000", "--out", (dir / "out").string()}, SIGINT,
                           std::chrono::milliseconds(1500), dir / "log"),
            130);
  const nlohmann::json j = read_json(dir / "out" / "stability.json");
  EXPECT_EQ(j["interrupted"], "interrupted by SIGINT");
  EXPECT_TRUE(j["critical_speed"].is_null());
  EXPECT_LT(j["hunting"].size(), 1000000u);
}

TEST(CliInterrupt, OnATerminalARunShowsItsProgress) {
  const auto dir = test::temp_dir("progress");
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(grantpt(master), 0);
  ASSERT_EQ(unlockpt(master), 0);
  const std::string terminal = ptsname(master);
  std::string out = (dir / "out").string(), c = kCase;
  std::string end = "simulation.end_time=20.0", set = "--set", run = "run", o = "--out";
  char* argv[] = {const_cast<char*>(WHEELSET_CLI), run.data(), c.data(), o.data(), out.data(), set.data(), end.data(),
                  nullptr};
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 2, terminal.c_str(), O_WRONLY, 0);  // standard error on the terminal
  posix_spawn_file_actions_addopen(&files, 1, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, WHEELSET_CLI, &files, nullptr, argv, environ), 0);
  posix_spawn_file_actions_destroy(&files);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  std::string shown;
  char buf[4096];
  fcntl(master, F_SETFL, O_NONBLOCK);
  for (ssize_t n; (n = read(master, buf, sizeof buf)) > 0;) shown.append(buf, static_cast<std::size_t>(n));
  close(master);
  EXPECT_NE(shown.find("run: t = 0.000 of 20 s (0 %)"), std::string::npos) << shown;
  EXPECT_NE(shown.find("\r\033[K"), std::string::npos) << shown;  // and it gives way to the result
}

TEST(CliInterrupt, APreviousRunsResultSetIsRemovedBeforeARunStarts) {
  const auto dir = test::temp_dir("stale_results");
  const std::string out = (dir / "out").string();
  ASSERT_EQ(test::run_cli("run '" + kCase + "' --out '" + out + "' --npy --set simulation.end_time=0.1").code, 0);
  ASSERT_TRUE(std::filesystem::exists(dir / "out" / "timeseries.npy"));
  // A case that cannot be read leaves the previous results alone ...
  EXPECT_EQ(test::run_cli("run '" + kCase + "' --out '" + out + "' --set simulation.speed=-1.0").code, 2);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "summary.json"));
  // ... a run that starts removes them: no .npy of the earlier run beside this run's CSV and summary.
  ASSERT_EQ(test::run_cli("run '" + kCase + "' --out '" + out + "' --set simulation.end_time=0.2").code, 0);
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "timeseries.npy"));
  EXPECT_DOUBLE_EQ(read_json(dir / "out" / "summary.json")["termination_time"].get<double>(), 0.2);
}

}  // namespace
}  // namespace wheelset
