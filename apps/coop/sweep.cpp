// coop sweep: a parameter sweep of a scenario, on threads, shards or MPI ranks; coop sweep merge.

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "cli.hpp"
#include "coop/sweep/sweep_runner.hpp"
#include "coop/sweep/sweep_spec.hpp"

namespace coop::cli {

namespace {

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

Command add_sweep(CLI::App& app) {
  struct Args {
    SweepArgs sweep;
    std::string merge_dir;
    CLI::App* merge = nullptr;
  };
  auto a = std::make_shared<Args>();
  CLI::App* sweep =
      app.add_subcommand("sweep", "run a parameter sweep of a scenario (docs/sweep.md)");
  SweepArgs& s = a->sweep;
  sweep->add_option("sweep", s.file, "sweep file (YAML)");
  sweep->add_option("--out", s.out, "output folder (default: results/<sweep name>)");
  sweep->add_option("--jobs", s.jobs, "threads (default: all cores; 1 per MPI rank)");
  sweep->add_option("--shard", s.shard, "run the K-th of N slices, 0 <= K < N (Slurm job arrays)");
  sweep->add_flag("--resume", s.resume, "run only the points not yet recorded in --out");
  sweep->add_flag("--keep-runs", s.keep_runs,
                  "also write each point's run folder, DIR/runs/point_<index>");
  sweep->add_flag("--progress", s.progress,
                  "print the progress line even when stderr is not a terminal");
  a->merge = sweep->add_subcommand("merge", "combine the records of sweep shards");
  a->merge->add_option("dir", a->merge_dir, "sweep folder (--out of the shards)")->required();
  return {sweep, [a] {
            if (*a->merge) return sweep_merge_command(a->merge_dir);
            if (a->sweep.file.empty()) {
              throw BadInput(
                  "coop sweep: a sweep file is required (coop sweep SWEEP.yaml --out DIR, "
                  "or coop sweep merge DIR)");
            }
            return sweep_command(a->sweep);
          }};
}

}  // namespace coop::cli
