// coop run: simulate the runs of a scenario into a results folder; coop validate.

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "cli.hpp"
#include "coop/io/results.hpp"
#include "coop/io/results_folder.hpp"
#include "coop/io/scenario.hpp"
#include "coop/sim/simulator.hpp"

namespace coop::cli {

namespace {

void print_summary_line(const coop::RunSummary& s) {
  const auto excursions = [](const auto& hits, const char* unit) {
    std::string joints;
    for (const auto& [joint, z] : hits) {
      joints +=
          fmt::format("{}{} (from t = {:.3g} s, {} steps, peak {:.3g}{})",
                      joints.empty() ? "" : ", ", joint, z.first_time, z.instants, z.peak, unit);
    }
    return joints;
  };
  if (!s.position_limits_hit.empty()) {
    fmt::print(stderr, "coop: run '{}': joints beyond their position limits: {}\n", s.name,
               excursions(s.position_limits_hit, " rad (m if prismatic) past the limit"));
  }
  if (!s.velocity_limits_hit.empty()) {
    fmt::print(stderr, "coop: run '{}': joints above their velocity limits: {}\n", s.name,
               excursions(s.velocity_limits_hit, "× the limit"));
  }
  if (!s.torque_limits_hit.empty()) {
    std::string joints;
    for (const auto& [joint, z] : s.torque_limits_hit) {
      joints +=
          fmt::format("{}{} (from t = {:.3g} s, {} instants, peak {:.3g}× the limit)",
                      joints.empty() ? "" : ", ", joint, z.first_time, z.instants, z.peak_ratio);
    }
    fmt::print(stderr, "coop: run '{}': torques saturated at the effort limits of {}\n", s.name,
               joints);
  }
  if (s.object_space_form) {
    std::string wrenches;
    for (const coop::WrenchSummary& w : s.internal_wrenches) {
      wrenches += fmt::format("  {}(T) = ({:.4g})", w.name, fmt::join(w.final, ", "));
    }
    fmt::print("{:<24}{}  track max {:.2e} m, {:.2e} rad  {} steps, {} rhs, {:.3f} s\n", s.name,
               wrenches, s.tracking_max, s.orientation_error_max, s.stats.steps,
               s.stats.rhs_evaluations, s.stats.wall_time_s);
    return;
  }
  fmt::print(
      "{:<24} h_r(0) = ({:9.3f}, {:8.3f}, {:8.4f})  h_r(T) = ({:9.4f}, {:8.4f}, {:8.5f})"
      "  track rms {:.2e} m  {} steps, {} rhs, {:.3f} s\n",
      s.name, s.h_r_initial.x(), s.h_r_initial.y(), s.h_r_initial.z(), s.h_r_final.x(),
      s.h_r_final.y(), s.h_r_final.z(), s.tracking_rms, s.stats.steps, s.stats.rhs_evaluations,
      s.stats.wall_time_s);
  if (s.min_task_singular_value < 1e-3) {
    fmt::print(stderr,
               "coop: warning: run '{}' came within σ_min = {:.3g} of a singular configuration; "
               "the velocity inversion was damped there\n",
               s.name, s.min_task_singular_value);
  }
}

// Refuses an output folder whose files would replace the scenario file being read.
void check_output_paths(const std::string& file, const std::filesystem::path& dir,
                        const std::vector<const coop::RunSpec*>& runs) {
  std::vector<std::string> names = {"scenario.yaml", "summary.json"};
  for (const coop::RunSpec* run : runs) {
    names.push_back(run->name + ".csv");
    names.push_back(run->name + ".partial.csv");
  }
  std::error_code ec;
  for (const std::string& name : names) {
    if (std::filesystem::equivalent(file, dir / name, ec)) {
      throw BadInput(
          fmt::format("{}: --out: writing {} would overwrite the scenario file being "
                      "read; choose another output folder",
                      dir.string(), (dir / name).string()));
    }
  }
}

// Removes what an earlier invocation left of the runs about to be made (<run>.csv and
// <run>.partial.csv) and the report drawn from it (report.html, figures/), and says so: a folder
// never holds two invocations' results of one run (a stale <run>.csv beside the
// <run>.partial.csv of a run that now fails would read as its result). figures/ goes only when
// it holds nothing but coop plot's kinds of file.
void remove_stale_outputs(const std::filesystem::path& dir,
                          const std::vector<const coop::RunSpec*>& runs) {
  namespace fs = std::filesystem;
  std::vector<std::string> removed;
  std::error_code ec;
  auto remove_file = [&](const fs::path& p) {
    if (!fs::is_regular_file(fs::symlink_status(p, ec))) return;
    if (!fs::remove(p, ec) || ec) {
      throw BadInput(
          fmt::format("{}: --out: cannot remove the earlier result: {}", p.string(), ec.message()));
    }
    removed.push_back(p.filename().string());
  };
  for (const coop::RunSpec* run : runs) {
    remove_file(dir / (run->name + ".csv"));
    remove_file(dir / (run->name + ".partial.csv"));
  }
  remove_file(dir / "report.html");
  const fs::path figures = dir / "figures";
  if (fs::is_directory(fs::symlink_status(figures, ec))) {
    bool only_figures = true;
    for (const fs::directory_entry& e : fs::directory_iterator(figures, ec)) {
      const std::string ext = e.path().extension().string();
      only_figures = only_figures && e.is_regular_file() &&
                     (ext == ".png" || ext == ".svg" || ext == ".gif" || ext == ".mp4");
    }
    if (only_figures && !ec && fs::remove_all(figures, ec) > 0 && !ec) {
      removed.push_back("figures/");
    }
  }
  if (!removed.empty()) {
    fmt::print(stderr, "coop: removed {} of an earlier invocation from {}\n",
               fmt::join(removed, ", "), dir.string());
  }
}

// The CLIK reference's elbow branches, as the loader found them.
void print_branch_warnings(const coop::Scenario& sc) {
  for (const coop::ReferenceBranch& b : sc.branches) {
    if (sc.reference.task.inversion != coop::InversionMethod::kClik) break;
    if (!b.seeded && b.at_start != b.requested) {
      fmt::print(stderr,
                 "coop: warning: arm '{}': CLIK seeded with elbow {} converged to the {} elbow "
                 "branch at t = 0; give arms[].seed to choose the solution\n",
                 b.arm, coop::to_string(b.requested), coop::to_string(b.at_start));
    }
    if (!std::isnan(b.changes_at)) {
      fmt::print(stderr,
                 "coop: warning: arm '{}': the CLIK reference changes elbow branch ({} to {}) "
                 "by t = {:g} s\n",
                 b.arm, coop::to_string(b.at_start),
                 coop::to_string(b.at_start == coop::Elbow::kPositive ? coop::Elbow::kNegative
                                                                      : coop::Elbow::kPositive),
                 b.changes_at);
    }
  }
}

// The findings of a run's health verdict on stderr, one line each.
void print_findings(const coop::RunSummary& s) {
  if (!s.health) return;
  for (const coop::HealthFinding& f : s.health->findings) {
    fmt::print(stderr, "coop: run '{}': health: {}{}: {}\n", s.name, f.code,
               std::isnan(f.time) ? std::string() : fmt::format(" at t = {:.4g} s", f.time),
               f.what);
  }
}

// A long run's progress on stderr: after an interval of wall time (5 s, or the environment's
// COOP_PROGRESS_INTERVAL in seconds), and every interval since, "coop: run 'x': t = … s of … s
// (… %), … s elapsed"; nothing for a run that ends sooner.
class RunProgress {
 public:
  RunProgress(std::string run, double duration, const std::atomic<double>& reached)
      : run_(std::move(run)),
        duration_(duration),
        reached_(reached),
        interval_(interval()),
        start_(std::chrono::steady_clock::now()),
        thread_([this] { report(); }) {}
  ~RunProgress() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    wake_.notify_one();
    thread_.join();
  }
  RunProgress(const RunProgress&) = delete;
  RunProgress& operator=(const RunProgress&) = delete;

 private:
  static std::chrono::duration<double> interval() {
    const char* v = std::getenv("COOP_PROGRESS_INTERVAL");
    const double seconds = v != nullptr ? std::atof(v) : 0.0;
    return std::chrono::duration<double>(seconds > 0.0 && std::isfinite(seconds) ? seconds : 5.0);
  }
  void report() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!wake_.wait_for(lock, interval_, [this] { return done_; })) {
      const double t = reached_.load(std::memory_order_relaxed);
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      fmt::print(stderr, "coop: run '{}': t = {:.4g} s of {:.4g} s ({:.0f} %), {:.0f} s elapsed\n",
                 run_, t, duration_, 100.0 * t / duration_, elapsed);
    }
  }

  std::string run_;
  double duration_;
  const std::atomic<double>& reached_;
  std::chrono::duration<double> interval_;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  std::thread thread_;  ///< last: started once the rest is set
};

int run_command(const std::string& file, const std::vector<std::string>& run_names,
                std::string out_dir, const std::vector<std::string>& overrides, bool strict) {
  // First: a SIGINT/SIGTERM while the scenario loads stops before the first run, cleanly.
  install_signal_handlers();
  const coop::Scenario sc = coop::load_scenario(file, overrides);
  const std::vector<const coop::RunSpec*> runs = select_runs(sc, run_names);
  check_output_paths(file, out_dir, runs);
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec || !std::filesystem::is_directory(out_dir)) {
    throw BadInput(fmt::format("{}: --out: cannot create output folder: {}", out_dir,
                               ec ? ec.message() : "not a directory"));
  }
  const std::filesystem::path dir(out_dir);
  remove_stale_outputs(dir, runs);
  if (!sc.is_object_space()) print_branch_warnings(sc);
  for (const std::string& w : coop::scenario_warnings(sc)) {
    fmt::print(stderr, "coop: warning: {}\n", w);
  }
  for (const coop::RunSpec* run : runs) {
    for (const std::string& w : coop::run_warnings(sc, *run)) {
      fmt::print(stderr, "coop: warning: {}\n", w);
    }
  }
  coop::ResultsFolder folder(dir, &sc);
  int unhealthy = 0;  // runs with a health finding
  int code = kExitOk;
  std::string interrupted;
  for (const coop::RunSpec* run : runs) {
    coop::SimulationStats stats;
    if (g_stop.load()) {
      interrupted = run->name;
      break;
    }
    try {
      std::atomic<double> reached{0.0};
      coop::Recording rec;
      {
        const RunProgress progress(run->name, sc.simulation.duration, reached);
        rec = sc.is_spatial() ? coop::simulate(sc.spatial_simulation_setup(*run), run->controller,
                                               &stats, &g_stop, &reached)
                              : coop::simulate(sc.simulation_setup(*run), run->controller, &stats,
                                               &g_stop, &reached);
      }
      const coop::RunSummary& summary =
          folder.add(run->name, std::string(coop::to_string(run->controller.type)), rec, stats);
      print_summary_line(summary);
      print_findings(summary);
      if (!summary.health->ok()) ++unhealthy;
    } catch (const coop::SimulationInterrupted& e) {
      // The run in progress leaves no file.
      fmt::print(stderr, "coop: run '{}' {}; stopping\n", run->name, e.what());
      interrupted = run->name;
      break;
    } catch (const coop::SimulationError& e) {
      // Keep what was recorded under a name that says it is partial.
      const std::filesystem::path partial = folder.add_failure(run->name, e.what(), e.partial());
      const std::string msg = fmt::format("{}: run '{}': {}", sc.source, run->name, e.what());
      fmt::print(stderr, "coop: {} (recorded up to the last good sample in {})\n", msg,
                 partial.string());
      code = kExitSimulation;
    }
  }
  folder.finish(interrupted);
  if (!interrupted.empty() || g_stop.load()) return kExitInterrupted;
  fmt::print("wrote {} run(s) and summary.json to {}\n", folder.summaries().size(), dir.string());
  if (unhealthy > 0) {
    fmt::print(stderr,
               "coop: {} of {} run(s) completed with health findings (summary.json \"health\", "
               "docs/robustness.md){}\n",
               unhealthy, folder.summaries().size(), strict ? "; --strict: exit 4" : "");
    if (strict && code == kExitOk) return kExitUnhealthy;
  }
  return code;
}

}  // namespace

Command add_run(CLI::App& app) {
  struct Args {
    std::string file, out;
    std::vector<std::string> runs, overrides;
    bool plot = false, no_animation = false, strict = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* run = app.add_subcommand("run", "simulate the runs of a scenario, write CSV + summary");
  run->add_option("scenario", a->file, "scenario file (YAML)")->required();
  run->add_option("--run", a->runs, "run to simulate (repeatable; default: all)");
  run->add_option("--out", a->out, "output folder (default: results/<scenario name>)");
  run->add_option("--set", a->overrides, "override a value: key.path=value (repeatable)");
  run->add_flag("--plot", a->plot, "also write figures, animation and report.html (coop plot)");
  run->add_flag("--no-animation", a->no_animation, "with --plot: skip the GIF/MP4");
  run->add_flag("--strict", a->strict,
                "exit 4 when a completed run has a health finding (docs/robustness.md)");
  return {run, [a] {
            const std::string out =
                a->out.empty() ? "results/" + std::filesystem::path(a->file).stem().string()
                               : a->out;
            const int code = run_command(a->file, a->runs, out, a->overrides, a->strict);
            if (a->plot) {
              const int plot_code = plot_command(out, !a->no_animation);
              if (plot_code != 0 && (code == kExitOk || code == kExitUnhealthy)) {
                return python_exit(plot_code);
              }
            }
            return code;
          }};
}

Command add_validate(CLI::App& app) {
  struct Args {
    std::string file;
    std::vector<std::string> overrides;
  };
  auto a = std::make_shared<Args>();
  CLI::App* validate = app.add_subcommand("validate", "check a scenario file without running it");
  validate->add_option("scenario", a->file, "scenario file (YAML)")->required();
  validate->add_option("--set", a->overrides, "override a value: key.path=value (repeatable)");
  return {validate, [a] {
            const Scenario sc = load_scenario(a->file, a->overrides);
            fmt::print("{}: ok ({} arms, {} runs)\n", a->file, sc.n_arms(), sc.runs.size());
            return kExitOk;
          }};
}

}  // namespace coop::cli
