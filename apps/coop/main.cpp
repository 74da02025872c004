// coop: command-line front end over coop::load_scenario() and coop::simulate().
// Exit codes: 0 success, 2 bad input or usage, 3 simulation failure, 4 (coop run --strict) a
// health finding, 1 anything else.

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "coop/analysis/scenario_analysis.hpp"
#include "coop/arm/chain_algorithms.hpp"
#include "coop/arm/planar_chain.hpp"
#include "coop/arm/urdf.hpp"
#include "coop/io/results.hpp"
#include "coop/io/results_folder.hpp"
#include "coop/io/scenario.hpp"
#include "coop/io/scenario_completion.hpp"
#include "coop/planning/chain_ik_search.hpp"
#include "coop/sim/simulator.hpp"
#include "coop/sweep/sweep_runner.hpp"
#include "coop/sweep/sweep_spec.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitOther = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitSimulation = 3;
constexpr int kExitUnhealthy = 4;
constexpr int kExitInterrupted = 130;

// Set by SIGINT/SIGTERM; simulate() polls it at every output step.
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_signal(int) { g_stop.store(true); }

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::vector<const coop::RunSpec*> select_runs(const coop::Scenario& sc,
                                              const std::vector<std::string>& names) {
  std::vector<const coop::RunSpec*> out;
  if (names.empty()) {
    for (const coop::RunSpec& r : sc.runs) out.push_back(&r);
    return out;
  }
  for (const std::string& n : names) {
    // --run X --run X runs X once.
    if (std::any_of(out.begin(), out.end(), [&](const coop::RunSpec* r) { return r->name == n; })) {
      continue;
    }
    const coop::RunSpec* found = nullptr;
    for (const coop::RunSpec& r : sc.runs) {
      if (r.name == n) found = &r;
    }
    if (found == nullptr) {
      std::string known;
      for (const coop::RunSpec& r : sc.runs) known += (known.empty() ? "" : ", ") + r.name;
      throw BadInput(fmt::format("{}: --run: no run named '{}' (runs: {})", sc.source, n, known));
    }
    out.push_back(found);
  }
  return out;
}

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

// Runs `python3 -m coop.<module> DIR <options...>` (coop.plot: figures, animation, report.html;
// coop.view: the interactive view) and returns its exit code.
int python_command(const std::string& module, const std::string& dir,
                   const std::vector<std::string>& options) {
#ifdef COOP_PYTHON_EXECUTABLE
  if (!std::filesystem::is_directory(dir)) {
    throw BadInput(fmt::format("{}: no such results folder", dir));
  }
  std::string package_dir;
  if (const char* env = std::getenv("COOP_PYTHONPATH")) {
    package_dir = env;
  } else if (std::filesystem::exists(std::string(COOP_PYTHON_BUILD_DIR) + "/coop/__init__.py")) {
    package_dir = COOP_PYTHON_BUILD_DIR;
  } else {
    package_dir = COOP_PYTHON_INSTALL_DIR;
  }
  const char* old = std::getenv("PYTHONPATH");
  const std::string path = old != nullptr && *old != '\0' ? package_dir + ":" + old : package_dir;
  ::setenv("PYTHONPATH", path.c_str(), 1);
  ::setenv("MPLBACKEND", "Agg", 0);
  std::fflush(stdout);
  std::vector<std::string> args = {COOP_PYTHON_EXECUTABLE, "-m", "coop." + module, dir};
  args.insert(args.end(), options.begin(), options.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, COOP_PYTHON_EXECUTABLE, nullptr, nullptr, argv.data(), environ) != 0) {
    throw std::runtime_error(fmt::format("cannot start {}", COOP_PYTHON_EXECUTABLE));
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status)) {
    throw std::runtime_error(fmt::format("the coop.{} process did not finish", module));
  }
  return WEXITSTATUS(status);
#else
  (void)dir;
  (void)options;
  throw std::runtime_error(fmt::format(
      "this coop was built without Python (COOP_BUILD_PYTHON=OFF): no coop {}", module));
#endif
}

int plot_command(const std::string& dir, bool animation, const std::string& metrics = "") {
  std::vector<std::string> options;
  if (!animation) options.emplace_back("--no-animation");
  if (!metrics.empty()) options.insert(options.end(), {"--metrics", metrics});
  return python_command("plot", dir, options);
}

// --- coop analyze ----------------------------------------------------------------------------

// "0,1.5,4" -> {0, 1.5, 4}; `option` and `what` name the option and its numbers in the error.
std::vector<double> parse_numbers(const std::string& text, std::string_view option,
                                  std::string_view what) {
  std::vector<double> out;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    const std::string item = text.substr(begin, end - begin);
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(v)) {
      throw BadInput(fmt::format("{}: expected comma-separated {}, got '{}'", option, what, text));
    }
    out.push_back(v);
    begin = end + 1;
  }
  return out;
}

int analyze_command(const std::string& file, const std::vector<std::string>& run_names,
                    const std::string& at, double period, const std::string& out_dir,
                    const std::vector<std::string>& overrides) {
  const coop::Scenario sc = coop::load_scenario(file, overrides);
  try {
    coop::check_analysis_form(sc);
  } catch (const std::invalid_argument& e) {
    throw BadInput(e.what());
  }
  std::vector<coop::RunSpec> runs;
  for (const coop::RunSpec* r : select_runs(sc, run_names)) runs.push_back(*r);
  coop::AnalysisOptions options;
  if (!at.empty()) options.instants = parse_numbers(at, "--at", "times in seconds");
  options.period = period;
  try {
    coop::validate_analysis_options(sc, options);
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    throw BadInput(fmt::format("{}: {}: {}", sc.source,
                               what.rfind("period", 0) == 0 ? "--period" : "--at", what));
  }
  const std::filesystem::path dir(out_dir);
  std::error_code ec;
  if (std::filesystem::equivalent(file, dir / "analysis.json", ec)) {
    throw BadInput(
        fmt::format("{}: --out: writing analysis.json would overwrite the scenario "
                    "file being read; choose another output folder",
                    out_dir));
  }
  const coop::ScenarioAnalysis analysis = coop::analyze_scenario(sc, runs, options);
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw BadInput(fmt::format("{}: --out: cannot create output folder: {}", out_dir,
                               ec ? ec.message() : "not a directory"));
  }
  coop::write_file_atomically(dir / "analysis.json", coop::to_analysis_json(analysis));
  fmt::print("{}", coop::to_analysis_table(analysis));
  fmt::print("wrote analysis.json to {} ({:.3f} s)\n", dir.string(), analysis.wall_time_s);
  return kExitOk;
}

// --- coop inspect ----------------------------------------------------------------------------

std::string number(double x) { return std::isinf(x) ? "none" : fmt::format("{:g}", x); }

// "a, b, c", at most 10 names, then "... (N in all)".
std::string names_of(const std::vector<std::string>& names, const char* separator = ", ") {
  constexpr std::size_t kShown = 10;
  const auto n = static_cast<std::ptrdiff_t>(std::min(names.size(), kShown));
  const std::vector<std::string> shown(names.begin(), names.begin() + n);
  std::string out = fmt::format("{}", fmt::join(shown, separator));
  if (names.size() > kShown) out += fmt::format("{}... ({} in all)", separator, names.size());
  return out;
}

std::string vector3(const Eigen::Vector3d& v) {
  return fmt::format("({:g}, {:g}, {:g})", v.x(), v.y(), v.z());
}

const char* joint_type(coop::JointType type) {
  switch (type) {
    case coop::JointType::kRevolute: return "revolute";
    case coop::JointType::kContinuous: return "continuous";
    case coop::JointType::kPrismatic: return "prismatic";
  }
  return "?";
}

// Prints the chain that load_urdf() makes of the file: joints, bodies, total mass, reach.
int inspect_command(const std::string& file, const std::string& base, const std::string& tip,
                    const std::string& at) {
  coop::UrdfOptions options;
  options.base = base;
  options.tip = tip;
  coop::UrdfInfo info;
  const coop::ChainModel<coop::Spatial> model = coop::load_urdf(file, options, &info);
  fmt::print("{}: robot '{}', chain {} -> {}, {} moving joint{}\n", file, info.robot, info.base,
             info.tip, model.nq(), model.nq() == 1 ? "" : "s");
  std::size_t name_width = 4;
  for (const auto& j : model.joints) name_width = std::max(name_width, j.name.size());
  fmt::print(
      "joints (axis in the joint frame; position [rad] or [m], velocity [rad/s] or [m/s], "
      "effort [N m] or [N], damping [N m s/rad] or [N s/m], friction [N m] or [N]):\n");
  for (std::size_t k = 0; k < model.joints.size(); ++k) {
    const auto& j = model.joints[k];
    const std::string position =
        j.type == coop::JointType::kContinuous
            ? std::string("unlimited")
            : fmt::format("[{}, {}]", number(j.limits.lower), number(j.limits.upper));
    fmt::print(
        "  {:>2} {:<{}}  {:<10}  axis {}  position {}  velocity {}  effort {}  damping {:g}"
        "  friction {:g}\n",
        k + 1, j.name, name_width, joint_type(j.type), vector3(j.axis), position,
        number(j.limits.velocity), number(j.limits.effort), j.damping, j.friction);
  }
  fmt::print(
      "bodies (links merged into each; centre of mass in the body frame, the frame of its "
      "joint):\n");
  std::vector<std::string> names;
  std::size_t body_width = 4;
  for (const auto& links : info.body_links) {
    names.push_back(names_of(links, " + "));
    body_width = std::max(body_width, names.back().size());
  }
  for (std::size_t k = 0; k < model.bodies.size(); ++k) {
    const auto& b = model.bodies[k];
    fmt::print("  {:>2} {:<{}}  mass {:.9g} kg  com ({:.9g}, {:.9g}, {:.9g}) m\n", k + 1, names[k],
               body_width, b.mass, b.com.x(), b.com.y(), b.com.z());
  }
  fmt::print("total mass: {:.9g} kg (the moving bodies)\n", coop::total_mass(model));
  if (!info.fixed_to_base.empty()) {
    fmt::print("fixed to the base (do not move, not in the dynamics): {}\n",
               names_of(info.fixed_to_base));
  }
  if (!info.ignored.empty()) {
    fmt::print("not part of the chain (behind moving joints off the path): {}\n",
               names_of(info.ignored));
  }
  fmt::print(
      "reach: {:g} m (the sum of the distances between successive joint origins and from the "
      "last joint to the tip, plus each prismatic joint's travel: how far from joint 1 the tip "
      "can be)\n",
      coop::chain_reach(model));
  if (!at.empty()) {
    const std::vector<double> values = parse_numbers(at, "--at", "joint positions [rad or m]");
    if (static_cast<int>(values.size()) != model.nq()) {
      throw BadInput(
          fmt::format("{}: --at: expected {} joint positions (one per moving joint), "
                      "got {}",
                      file, model.nq(), values.size()));
    }
    const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(values.data(), model.nq());
    coop::ChainData<coop::Spatial> data(model);
    coop::forward_kinematics(model, data, q);
    const Eigen::Matrix3d& R = data.X_W_tip.R;
    const Eigen::Vector3d& p = data.X_W_tip.p;
    // URDF's rpy: R = R_z(y) R_y(p) R_x(r)
    const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
    const double roll = std::atan2(R(2, 1), R(2, 2));
    const double yaw = std::atan2(R(1, 0), R(0, 0));
    const Eigen::Quaterniond quat(R);
    fmt::print("tip at q = ({}), in the base link's frame:\n", fmt::join(values, ", "));
    fmt::print("  position ({:.9g}, {:.9g}, {:.9g}) m, {:.6g} m from joint 1\n", p.x(), p.y(),
               p.z(), (p - coop::chain_reach_origin(model)).norm());
    fmt::print(
        "  rpy ({:.9g}, {:.9g}, {:.9g}) rad; quaternion (w, x, y, z) ({:.9g}, {:.9g}, "
        "{:.9g}, {:.9g})\n",
        roll + 0.0, pitch + 0.0, yaw + 0.0, quat.w() + 0.0, quat.x() + 0.0, quat.y() + 0.0,
        quat.z() + 0.0);  // + 0.0: no "-0"
    const auto [joint, margin] = coop::nearest_joint_limit(model, q);
    if (joint < 0) {
      fmt::print("  no joint has position limits\n");
    } else {
      const auto& j = model.joints[static_cast<std::size_t>(joint)];
      fmt::print("  nearest limit: {} at {:g} {} from its {} limit{}\n", j.name, margin,
                 j.type == coop::JointType::kPrismatic ? "m" : "rad",
                 q[joint] - j.limits.lower <= j.limits.upper - q[joint] ? "lower" : "upper",
                 margin < 0.0 ? " (beyond it)" : "");
    }
  }
  return kExitOk;
}

// --- coop complete ----------------------------------------------------------------------------

// Finds the seeds a scenario leaves out, prints what the task asks of each arm, writes the file.
int complete_command(const std::string& file, std::string out, int restarts) {
  coop::ChainIkSearchOptions search;
  search.restarts = restarts;
  coop::ScenarioCompletion c = coop::complete_scenario(file, search);
  int found = 0;
  for (const coop::ArmCompletion& a : c.arms) {
    std::vector<std::string> seed;
    for (Eigen::Index k = 0; k < a.seed.size(); ++k)
      seed.push_back(fmt::format("{:.6g}", a.seed[k]));
    if (a.searched) {
      ++found;
      fmt::print(
          "arm '{}': seed [{}] (searched: {} of {} solves within the joint limits "
          "converged; the best-conditioned kept, manipulability {:.4g})\n",
          a.arm, fmt::join(seed, ", "), a.solutions, a.attempts, a.manipulability);
    } else {
      fmt::print("arm '{}': seed [{}] (the file's)\n", a.arm, fmt::join(seed, ", "));
    }
    fmt::print(
        "  along the task: reach margin {:.4g} m at t = {:.4g} s (reach {:.4g} m from "
        "joint 1)",
        a.reach_margin, a.reach_margin_time, a.reach);
    if (a.limit_joint.empty()) {
      fmt::print("; no joint has position limits\n");
    } else {
      fmt::print("; nearest limit {} at {:.4g} from it at t = {:.4g} s\n", a.limit_joint,
                 a.limit_margin, a.limit_time);
    }
  }
  const double period = c.scenario.simulation.control_period;
  fmt::print(
      "gains: coop analyze does not take the object-space form yet, so no gains are predicted "
      "for {}; start from a shipped scenario's for similar arms and check them with "
      "scripts/sampled_gains.py (docs/own-robot.md)\n",
      period > 0.0 ? fmt::format("control_period = {:g} s", period)
                   : std::string("continuous control"));
  if (out.empty()) {
    const std::filesystem::path in(file);
    out = (in.parent_path() / (in.stem().string() + ".complete.yaml")).string();
  }
  const std::filesystem::path target(out);
  std::filesystem::path folder = target.parent_path();
  if (folder.empty()) folder = ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) {
    throw BadInput(fmt::format("{}: --out: no such folder {}", out, folder.string()));
  }
  // relative urdf: paths rewritten only for another folder: the same folder keeps every byte
  std::filesystem::path from = std::filesystem::path(file).parent_path();
  if (from.empty()) from = ".";
  const bool same_folder =
      std::filesystem::weakly_canonical(from, ec) == std::filesystem::weakly_canonical(folder, ec);
  const std::string text = same_folder ? c.scenario.text : coop::relocated_text(c.scenario, folder);
  coop::parse_scenario(text, out);  // the completed file loads as it is
  coop::write_file_atomically(target, text);
  fmt::print("wrote {} ({} seed{} found)\n", out, found, found == 1 ? "" : "s");
  return kExitOk;
}

// --- coop sweep -------------------------------------------------------------------------------

struct SweepArgs {
  std::string file;
  std::string out;
  int jobs = 0;
  std::string shard;
  bool resume = false;
  bool keep_runs = false;
  bool progress = false;
};

// MPI_Init/MPI_Finalize around a sweep when an MPI launcher started coop.
struct MpiScope {
  MpiScope() { coop::mpi_initialize(nullptr, nullptr); }
  ~MpiScope() { coop::mpi_finalize(); }
  MpiScope(const MpiScope&) = delete;
  MpiScope& operator=(const MpiScope&) = delete;
};

// The launcher's world size when coop runs under mpirun/srun, else 1.
int launcher_world_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    if (const char* v = std::getenv(name)) return std::max(1, std::atoi(v));
  }
  return 1;
}

// "\rcoop sweep: 12/39 points (30.8 %), 3.10 points/s, ETA 9 s" on stderr, at most 5 per second.
class ProgressLine {
 public:
  void operator()(std::size_t done, std::size_t total, std::size_t resumed) {
    using Clock = std::chrono::steady_clock;
    const Clock::time_point now = Clock::now();
    if (done < total && now - last_ < std::chrono::milliseconds(200) && shown_) return;
    last_ = now;
    shown_ = true;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0.0 ? static_cast<double>(done - resumed) / elapsed : 0.0;
    const std::string eta =
        rate > 0.0 ? fmt::format("{:.0f} s", static_cast<double>(total - done) / rate) : "?";
    fmt::print(stderr, "\rcoop sweep: {}/{} points ({:.1f} %), {:.3g} points/s, ETA {}   ", done,
               total,
               total > 0 ? 100.0 * static_cast<double>(done) / static_cast<double>(total) : 100.0,
               rate, eta);
    std::fflush(stderr);
  }
  void finish() const {
    if (shown_) fmt::print(stderr, "\n");
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_{};
  bool shown_ = false;
};

// "coop sweep: rows: 10 ok (2 with health findings), 1 diverged, 0 invalid" on stderr when a
// row did not come out healthy, else on stdout.
void print_sweep_counts(const std::filesystem::path& dir) {
  const coop::SweepCounts c = coop::read_sweep_counts(dir);
  const bool clean = c.ok_with_findings == 0 && c.diverged == 0 && c.invalid == 0;
  fmt::print(clean ? stdout : stderr,
             "coop sweep: rows: {} ok ({} with health findings: sweep.csv's health column), {} "
             "diverged, {} invalid\n",
             c.ok, c.ok_with_findings, c.diverged, c.invalid);
}

int sweep_command(const SweepArgs& a) {
  const MpiScope mpi;
  const bool mpi_run = coop::mpi_launched();
  if (!mpi_run && launcher_world_size() > 1) {
    throw BadInput(
        "coop sweep: started by an MPI launcher, but this coop was built without MPI "
        "(COOP_WITH_MPI): every rank would run the whole sweep; rebuild with MPI or "
        "use --jobs / --shard");
  }
  const bool root = coop::mpi_rank() == 0;
  coop::SweepOptions options;
  if (!a.shard.empty()) {
    try {
      options.shard = coop::parse_shard(a.shard);
    } catch (const std::invalid_argument& e) {
      throw BadInput(e.what());
    }
  }
  const coop::SweepSpec spec = coop::load_sweep(a.file);
  const std::string out =
      a.out.empty() ? "results/" + std::filesystem::path(a.file).stem().string() : a.out;
  if (a.jobs < 0) throw BadInput(fmt::format("--jobs: expected an integer >= 0, got {}", a.jobs));
  options.jobs = a.jobs;
  options.resume = a.resume;
  options.keep_runs = a.keep_runs;
  options.stop = &g_stop;
  ProgressLine line;
  if (root && (a.progress || ::isatty(STDERR_FILENO) != 0)) {
    options.progress = [&line](std::size_t done, std::size_t total, std::size_t resumed) {
      line(done, total, resumed);
    };
  }
  install_signal_handlers();
  coop::SweepOutcome outcome;
  try {
    outcome =
        mpi_run ? coop::run_sweep_mpi(spec, out, options) : coop::run_sweep(spec, out, options);
  } catch (const coop::SweepFolderError& e) {
    line.finish();
    if (!root) return kExitBadInput;
    throw BadInput(e.what());
  } catch (const std::exception&) {
    line.finish();
    if (!root) return kExitOther;
    throw;
  }
  line.finish();
  if (!root) return outcome.interrupted ? kExitInterrupted : kExitOk;
  const std::size_t recorded = outcome.resumed + outcome.ran;
  if (outcome.interrupted) {
    fmt::print(stderr,
               "coop sweep: interrupted; {} of {} points recorded in {} (coop sweep {} --out {} "
               "--resume runs the rest)\n",
               recorded, outcome.total, out, a.file, out);
    return kExitInterrupted;
  }
  if (options.shard.count > 1) {
    fmt::print(
        "coop sweep: shard {}/{}: {} points recorded ({} resumed, {} run) in {:.3g} s; "
        "`coop sweep merge {}` once every shard is done\n",
        options.shard.index, options.shard.count, recorded, outcome.resumed, outcome.ran,
        outcome.wall_time_s, out);
    return kExitOk;
  }
  fmt::print(
      "coop sweep: {} points x {} runs recorded ({} resumed, {} run) in {:.3g} s; wrote "
      "{}\n",
      recorded, spec.runs.size(), outcome.resumed, outcome.ran, outcome.wall_time_s,
      (std::filesystem::path(out) / "sweep.csv").string());
  print_sweep_counts(out);
  return kExitOk;
}

int sweep_merge_command(const std::string& dir) {
  coop::SweepSpec spec;
  try {
    spec = coop::merge_sweep(dir);
  } catch (const coop::SweepFolderError& e) {
    throw BadInput(e.what());
  }
  fmt::print("coop sweep merge: {} points x {} runs; wrote {}\n", spec.point_count(),
             spec.runs.size(), (std::filesystem::path(dir) / "sweep.csv").string());
  print_sweep_counts(dir);
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"coop: simulation and control of cooperative multi-arm robot systems"};
  app.set_version_flag("--version", std::string("coop ") + COOP_VERSION);
  app.require_subcommand(1);

  std::string file;
  std::vector<std::string> run_names;
  std::vector<std::string> overrides;
  std::string out_dir;

  CLI::App* run = app.add_subcommand("run", "simulate the runs of a scenario, write CSV + summary");
  run->add_option("scenario", file, "scenario file (YAML)")->required();
  run->add_option("--run", run_names, "run to simulate (repeatable; default: all)");
  run->add_option("--out", out_dir, "output folder (default: results/<scenario name>)");
  run->add_option("--set", overrides, "override a value: key.path=value (repeatable)");
  bool plot = false;
  bool no_animation = false;
  run->add_flag("--plot", plot, "also write figures, animation and report.html (coop plot)");
  run->add_flag("--no-animation", no_animation, "with --plot: skip the GIF/MP4");
  bool strict = false;
  run->add_flag("--strict", strict,
                "exit 4 when a completed run has a health finding (docs/robustness.md)");

  CLI::App* plot_cmd =
      app.add_subcommand("plot", "figures, animation and report.html for existing results");
  std::string results_dir;
  plot_cmd->add_option("dir", results_dir, "results folder written by coop run")->required();
  plot_cmd->add_flag("--no-animation", no_animation, "skip the GIF/MP4");
  std::string plot_metrics;
  plot_cmd->add_option("--metrics", plot_metrics,
                       "a sweep folder: the metrics to draw, comma-separated shell-style "
                       "patterns, e.g. 'h_r_f*_T,tracking_max' (default: all)");

  CLI::App* view_cmd = app.add_subcommand(
      "view", "interactive 3D view of existing results: one HTML page that opens offline");
  std::string view_out;
  std::string view_runs;
  view_cmd->add_option("dir", results_dir, "results folder written by coop run")->required();
  view_cmd->add_option("--out", view_out, "output page (default: DIR/view.html)");
  view_cmd->add_option("--runs", view_runs, "comma-separated run names (default: all)");

  CLI::App* validate = app.add_subcommand("validate", "check a scenario file without running it");
  validate->add_option("scenario", file, "scenario file (YAML)")->required();
  validate->add_option("--set", overrides, "override a value: key.path=value (repeatable)");

  CLI::App* inspect = app.add_subcommand("inspect", "print the arm chain of a URDF file");
  std::string robot_file;
  std::string tip_link;
  std::string base_link;
  inspect->add_option("robot", robot_file, "robot file (URDF)")->required();
  inspect->add_option("--tip", tip_link, "tip link (default: the only leaf link)");
  inspect->add_option("--base", base_link, "base link (default: the URDF's root link)");
  std::string inspect_at;
  inspect->add_option("--at", inspect_at,
                      "comma-separated joint positions [rad or m]: print the tip pose there and "
                      "the joint nearest its limit");

  CLI::App* complete = app.add_subcommand(
      "complete",
      "find the seed postures a scenario leaves out and report the reach and joint-limit "
      "margins along its task (docs/own-robot.md)");
  std::string complete_file;
  std::string complete_out;
  int restarts = 32;
  complete->add_option("scenario", complete_file, "scenario file (YAML), object-space form")
      ->required();
  complete->add_option("--out", complete_out,
                       "the completed file (default: SCENARIO's folder, <stem>.complete.yaml)");
  complete
      ->add_option("--restarts", restarts,
                   "inverse kinematics restarts per arm, besides none (default 32)")
      ->check(CLI::Range(1, 100000));

  CLI::App* sweep =
      app.add_subcommand("sweep", "run a parameter sweep of a scenario (docs/sweep.md)");
  SweepArgs sweep_args;
  sweep->add_option("sweep", sweep_args.file, "sweep file (YAML)");
  sweep->add_option("--out", sweep_args.out, "output folder (default: results/<sweep name>)");
  sweep->add_option("--jobs", sweep_args.jobs, "threads (default: all cores; 1 per MPI rank)");
  sweep->add_option("--shard", sweep_args.shard,
                    "run the K-th of N slices, 0 <= K < N (Slurm job arrays)");
  sweep->add_flag("--resume", sweep_args.resume, "run only the points not yet recorded in --out");
  sweep->add_flag("--keep-runs", sweep_args.keep_runs,
                  "also write each point's run folder, DIR/runs/point_<index>");
  sweep->add_flag("--progress", sweep_args.progress,
                  "print the progress line even when stderr is not a terminal");
  CLI::App* merge = sweep->add_subcommand("merge", "combine the records of sweep shards");
  std::string merge_dir;
  merge->add_option("dir", merge_dir, "sweep folder (--out of the shards)")->required();

  CLI::App* analyze = app.add_subcommand(
      "analyze", "predict steady state, stability, stable steps and periods (docs/analysis.md)");
  std::string analyze_at;
  double analyze_period = 1e-3;
  bool analyze_plot = false;
  analyze->add_option("scenario", file, "scenario file (YAML)")->required();
  analyze->add_option("--run", run_names, "run to analyse (repeatable; default: all)");
  analyze->add_option("--at", analyze_at,
                      "linearization instants t1,t2,... [s] (default: 0, mid-motion, horizon)");
  analyze->add_option("--period", analyze_period,
                      "zero-order-hold period to find gains for [s] (default: 1e-3)");
  analyze->add_option("--out", out_dir, "output folder (default: results/<scenario name>)");
  analyze->add_option("--set", overrides, "override a value: key.path=value (repeatable)");
  analyze->add_flag("--plot", analyze_plot, "also draw the analysis figures (Python)");

  if (argc > 1 && argv[1][0] != '-') {
    std::vector<std::string> known;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
      known.push_back(sub->get_name());
    }
    if (std::find(known.begin(), known.end(), argv[1]) == known.end()) {
      fmt::print(stderr, "coop: unknown command '{}'; commands: {} (coop --help)\n", argv[1],
                 fmt::join(known, ", "));
      return kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }

  try {
    if (*inspect) return inspect_command(robot_file, base_link, tip_link, inspect_at);
    if (*complete) return complete_command(complete_file, complete_out, restarts);
    if (*validate) {
      const coop::Scenario sc = coop::load_scenario(file, overrides);
      fmt::print("{}: ok ({} arms, {} runs)\n", file, sc.n_arms(), sc.runs.size());
      return kExitOk;
    }
    if (*sweep) {
      if (*merge) return sweep_merge_command(merge_dir);
      if (sweep_args.file.empty()) {
        throw BadInput(
            "coop sweep: a sweep file is required (coop sweep SWEEP.yaml --out DIR, "
            "or coop sweep merge DIR)");
      }
      return sweep_command(sweep_args);
    }
    if (*analyze) {
      if (out_dir.empty()) out_dir = "results/" + std::filesystem::path(file).stem().string();
      const int code =
          analyze_command(file, run_names, analyze_at, analyze_period, out_dir, overrides);
      if (analyze_plot && code == kExitOk) {
        const int plot_code = python_command("analysis_figures", out_dir, {});
        if (plot_code != 0) return plot_code == 2 ? kExitBadInput : kExitOther;
      }
      return code;
    }
    if (*plot_cmd) {
      const int code = plot_command(results_dir, !no_animation, plot_metrics);
      return code == 0 ? kExitOk : (code == 2 ? kExitBadInput : kExitOther);
    }
    if (*view_cmd) {
      std::vector<std::string> options;
      if (!view_out.empty()) options.insert(options.end(), {"--out", view_out});
      if (!view_runs.empty()) options.insert(options.end(), {"--runs", view_runs});
      const int code = python_command("view", results_dir, options);
      return code == 0 ? kExitOk : (code == 2 ? kExitBadInput : kExitOther);
    }
    if (out_dir.empty()) out_dir = "results/" + std::filesystem::path(file).stem().string();
    const int code = run_command(file, run_names, out_dir, overrides, strict);
    if (plot) {
      const int plot_code = plot_command(out_dir, !no_animation);
      if (plot_code != 0 && (code == kExitOk || code == kExitUnhealthy)) {
        return plot_code == 2 ? kExitBadInput : kExitOther;
      }
    }
    return code;
  } catch (const coop::ScenarioError& e) {
    fmt::print(stderr, "coop: {}\n", e.what());
    return kExitBadInput;
  } catch (const coop::UrdfError& e) {
    fmt::print(stderr, "coop: {}\n", e.what());
    return kExitBadInput;
  } catch (const BadInput& e) {
    fmt::print(stderr, "coop: {}\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "coop: error: {}\n", e.what());
    return kExitOther;
  }
}
