// wheelset sweep: runs of a case over the cartesian product of varied keys, in parallel (--jobs), resumable and
// shardable (docs/sweeps.md).
#include <fmt/format.h>

#include <atomic>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "parallel.hpp"
#include "progress.hpp"
#include "ranges.hpp"
#include "wheelset/core/atomic_file.hpp"
#include "wheelset/core/interrupt.hpp"
#include "wheelset/core/error.hpp"
#include "wheelset/core/parse.hpp"
#include "wheelset/io/sweep.hpp"

namespace wheelset::cli {
namespace {

struct SweepOptions {
  std::string case_file;
  std::string out;
  std::vector<std::string> vary, set;
  std::string shard = "1/1";
  int jobs = 0;
  bool merge = false;
  bool plot = false;
};

// "KEY=FROM:TO:N" (numbers) or "KEY=a,b,c" (numbers, true/false, "quoted" or bare strings, which are quoted).
io::SweepAxis parse_axis(const std::string& text) {
  const auto eq = text.find('=');
  const std::string flag = "--vary";
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw InputError(fmt::format("{} '{}': expected KEY=FROM:TO:N or KEY=a,b,c", flag, text));
  io::SweepAxis a;
  a.key = text.substr(0, eq);
  const std::string spec = text.substr(eq + 1), what = fmt::format("{} {}", flag, a.key);
  if (spec.find(':') != std::string::npos) {
    for (double v : parse_values(spec, what)) {
      a.literals.push_back(fmt::format("{:.17g}", v));
      a.values.emplace_back(v);
    }
    return a;
  }
  std::stringstream ss(spec);
  for (std::string item; std::getline(ss, item, ',');) {
    if (item.empty()) throw InputError(fmt::format("{} '{}': an empty value in the list", what, spec));
    if (const std::optional<double> v = core::parse_double(item)) {
      a.literals.push_back(item);
      a.values.emplace_back(*v);
    } else if (item == "true" || item == "false") {
      a.literals.push_back(item);
      a.values.emplace_back(item == "true");
    } else {
      const bool quoted = item.size() >= 2 && item.front() == '"' && item.back() == '"';
      const std::string bare = quoted ? item.substr(1, item.size() - 2) : item;
      a.literals.push_back("\"" + bare + "\"");
      a.values.emplace_back(bare);
    }
  }
  if (spec.back() == ',') throw InputError(fmt::format("{} '{}': an empty value in the list", what, spec));
  return a;
}

// "K/N" with 1 <= K <= N.
std::pair<int, int> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  const auto bad = [&] { return InputError(fmt::format("--shard '{}': expected K/N with 1 <= K <= N", text)); };
  if (slash == std::string::npos) throw bad();
  const double k = parse_number(text.substr(0, slash), "--shard"), n = parse_number(text.substr(slash + 1), "--shard");
  if (k != std::floor(k) || n != std::floor(n) || k < 1 || n < 1 || k > n || n > 1e6) throw bad();
  return {static_cast<int>(k), static_cast<int>(n)};
}

// The sweep a folder holds (its manifest): a rerun with another case, base or axes is refused.
void check_manifest(const std::filesystem::path& dir, const nlohmann::json& manifest) {
  const std::filesystem::path file = dir / "sweep.json";
  std::ifstream in(file);
  if (in) {
    std::stringstream ss;
    ss << in.rdbuf();
    const nlohmann::json old = nlohmann::json::parse(ss.str(), nullptr, false);
    if (!old.is_discarded() && old != manifest)
      throw InputError(fmt::format("{} holds another sweep ({}); give another --out or remove it", dir.string(),
                                   old.dump()));
    if (!old.is_discarded()) return;
  }
  core::write_file_atomic(file, manifest.dump(2) + "\n");
}

void run(const SweepOptions& o) {
  if (o.vary.empty()) throw InputError("sweep: give at least one --vary KEY=...");
  std::vector<io::SweepAxis> axes;
  double total = 1;
  for (const std::string& v : o.vary) {
    axes.push_back(parse_axis(v));
    for (std::size_t k = 0; k + 1 < axes.size(); ++k)
      if (axes[k].key == axes.back().key) throw InputError(fmt::format("--vary: '{}' is varied twice", axes[k].key));
    total *= static_cast<double>(axes.back().literals.size());
  }
  if (total > 1e6) throw InputError(fmt::format("--vary: {:g} points; a sweep holds at most 1000000", total));
  const auto [shard, shards] = parse_shard(o.shard);
  const std::vector<io::SweepPoint> points = io::sweep_points(axes);
  // The keys and literals are checked before anything runs: a sweep none of whose first 100 points reads (an
  // unknown key, a malformed value) is refused with the first point's message; a value invalid at some points
  // only is those points' error.
  {
    std::string first_error;
    bool readable = false;
    for (std::size_t i = 0; i < std::min<std::size_t>(points.size(), 100) && !readable; ++i) {
      std::vector<std::string> set = o.set;
      set.insert(set.end(), points[i].overrides.begin(), points[i].overrides.end());
      try {
        io::read_case_description(o.case_file, set);
        readable = true;
      } catch (const InputError& e) {
        if (first_error.empty()) first_error = e.what();
      }
    }
    if (!readable) throw InputError(first_error);
  }
  if (o.out.empty()) throw InputError("--out must name the sweep folder (it is empty)");
  const std::filesystem::path dir(o.out);
  nlohmann::json manifest = {{"case", std::filesystem::absolute(o.case_file).lexically_normal().string()},
                             {"set", o.set},
                             {"vary", o.vary},
                             {"points", points.size()}};
  check_manifest(dir, manifest);

  // Each point's row: read once if present, or computed here; other shards' rows are read at the end.
  std::vector<nlohmann::json> rows(points.size());
  std::vector<bool> looked(points.size(), false);
  std::vector<const io::SweepPoint*> pending;
  int skipped = 0;
  if (!o.merge)
    for (const io::SweepPoint& p : points) {
      if (p.index % shards != shard - 1) continue;
      const auto i = static_cast<std::size_t>(p.index);
      rows[i] = io::read_point(dir, p);
      looked[i] = true;
      if (!rows[i].is_null())
        ++skipped;
      else
        pending.push_back(&p);
    }
  const unsigned jobs = job_threads(o.jobs);
  std::atomic<int> done{0}, failed{0};
  if (!pending.empty()) {
    ProgressLine progress;
    fmt::print(stderr, "sweep: {} points to run ({} already done, shard {}/{}, {} jobs)\n", pending.size(), skipped,
               shard, shards, jobs);
    parallel_for(pending.size(), jobs, [&](std::size_t i) {
      if (core::stop_signal()) return;  // interrupted: the points not begun stay to run (a resume runs them)
      nlohmann::json& row = rows[static_cast<std::size_t>(pending[i]->index)];
      row = io::run_point(o.case_file, o.set, *pending[i]);
      if (row["outcome"] == "interrupted") {  // not a result of the point: it is run again on resume
        row = nullptr;
        return;
      }
      core::write_file_atomic(io::point_file(dir, pending[i]->index), row.dump(2) + "\n");
      if (row["outcome"] == "error") ++failed;
      const int d = ++done;
      progress.update([&] {
        const double elapsed = progress.elapsed();
        return fmt::format("sweep: {}/{} done, {} failed, {:.0f} s elapsed, about {:.0f} s left", d, pending.size(),
                           failed.load(), elapsed, elapsed / d * static_cast<double>(pending.size() - d));
      });
    });
  }
  // The table of every point present (this shard's and any other's that has finished).
  std::vector<nlohmann::json> present;
  std::map<std::string, int> outcomes;
  std::vector<int> missing;
  for (const io::SweepPoint& p : points) {
    const auto i = static_cast<std::size_t>(p.index);
    nlohmann::json& r = rows[i];
    if (!looked[i]) r = io::read_point(dir, p);
    if (r.is_null()) {
      missing.push_back(p.index);
      continue;
    }
    ++outcomes[r.value("outcome", std::string("?"))];
    present.push_back(std::move(r));
  }
  core::write_file_atomic(dir / "sweep.csv", io::sweep_csv(axes, present));
  core::write_file_atomic(dir / "times.csv", io::sweep_times_csv(present));
  nlohmann::json summary = manifest;
  summary["present"] = present.size();
  summary["outcomes"] = outcomes;
  summary["missing"] = nlohmann::json(std::vector<int>(missing.begin(), missing.begin() + std::min<std::size_t>(missing.size(), 100)));
  summary["axes"] = nlohmann::json::array();
  for (const io::SweepAxis& a : axes) summary["axes"].push_back({{"key", a.key}, {"values", a.values}});
  if (core::stop_signal()) summary["interrupted"] = core::stop_message();  // the missing points are to run
  core::write_file_atomic(dir / "summary.json", summary.dump(2) + "\n");
  std::string counts;
  for (const auto& [k, n] : outcomes) counts += fmt::format("{}{} {}", counts.empty() ? "" : ", ", n, k);
  fmt::print("sweep: {} of {} points present ({}){}; wrote {}/sweep.csv, times.csv and summary.json\n", present.size(),
             points.size(), counts.empty() ? "none" : counts,
             missing.empty() ? "" : "; the others belong to other shards or are still to run", o.out);
  if (o.plot && missing.empty()) run_script("plot_sweep", dir);
}

}  // namespace

void register_sweep(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* c = app.add_subcommand("sweep", "Runs of a case over the product of varied keys (criteria per point)");
  c->add_option("case", o->case_file, "case file (TOML)")->required()->check(CLI::ExistingFile);
  c->add_option("--vary", o->vary, "a varied key: KEY=FROM:TO:N or KEY=a,b,c (repeatable; the first varies slowest)");
  c->add_option("--out", o->out, "sweep folder (points/, sweep.csv, summary.json)")->required();
  c->add_option("--set", o->set, "override a case-file key for every point (repeatable)");
  c->add_option("--jobs", o->jobs, "parallel runs (default: the number of cores)")->check(CLI::Range(1, 1024));
  c->add_option("--shard", o->shard, "run only the points K, K+N, K+2N, ... (K/N, 1-based)");
  c->add_flag("--merge", o->merge, "run nothing: gather the points present into sweep.csv");
  c->add_flag("--plot", o->plot, "draw the maps (python3 -m wheelset_py.plot_sweep DIR) once every point is present");
  c->callback([o] { run(*o); });
}

}  // namespace wheelset::cli
