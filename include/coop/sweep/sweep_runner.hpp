#pragma once
/// @file
/// Running a sweep: each point's scenario loaded with its overrides, each selected run
/// simulated, one record line per (point, run) appended and fsync'd to a records file, and the
/// final DIR/sweep.csv (sorted by index), DIR/timing.csv and DIR/sweep.json assembled from the
/// records. docs/sweep.md describes the folder.

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "coop/sweep/sweep_metrics.hpp"
#include "coop/sweep/sweep_spec.hpp"

namespace coop {

class ScenarioDocument;

enum class PointStatus { kOk, kDiverged, kInvalid };
const char* to_string(PointStatus status);

/// The outcome of one run at one point.
struct PointResult {
  std::size_t index = 0;
  std::string run;
  PointStatus status = PointStatus::kOk;
  /// ok runs: "ok", or the codes of the run's health findings (docs/robustness.md), separated
  /// by spaces; empty for diverged and invalid runs
  std::string health;
  double failed_at = 0.0;  ///< diverged: the time the simulation stopped [s]; else NaN
  std::string reason;      ///< diverged or invalid: the message (time, signal; or file:line)
  SweepMetrics metrics;    ///< NaN where not measured (diverged, invalid)
  double wall_time_s = 0.0;
};

/// Loads the scenario of point `index` and simulates each selected run. A scenario the
/// overrides make invalid gives `invalid` rows, a failed simulation a `diverged` row; neither
/// throws. With a non-empty `keep_dir`, writes the point's run folder
/// keep_dir/point_<index> as `coop run` would.
/// @throws SimulationInterrupted when *stop becomes true during a run.
std::vector<PointResult> evaluate_point(const SweepSpec& spec, std::size_t index,
                                        const std::atomic<bool>* stop = nullptr,
                                        const std::filesystem::path& keep_dir = {});

/// As above, reading the point's scenario from `document` (ScenarioDocument(spec.scenario_text,
/// spec.scenario_path), one per thread) instead of parsing the scenario's text again.
std::vector<PointResult> evaluate_point(const SweepSpec& spec, const ScenarioDocument& document,
                                        std::size_t index, const std::atomic<bool>* stop = nullptr,
                                        const std::filesystem::path& keep_dir = {});

/// A sweep folder that cannot be used (records of another sweep, existing records without
/// --resume, an incomplete merge): the CLI exits 2.
class SweepFolderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SweepOptions {
  int jobs = 0;  ///< threads; 0 = all cores
  ShardSpec shard;
  bool resume = false;
  bool keep_runs = false;
  const std::atomic<bool>* stop = nullptr;  ///< set by SIGINT/SIGTERM
  /// Called after each finished point with (points done, points of this shard) and the points
  /// that were already recorded before this invocation.
  std::function<void(std::size_t done, std::size_t total, std::size_t resumed)> progress;
};

struct SweepOutcome {
  std::size_t total = 0;    ///< points of this shard
  std::size_t resumed = 0;  ///< already recorded before this invocation
  std::size_t ran = 0;      ///< evaluated now
  bool interrupted = false;
  bool assembled = false;  ///< sweep.csv written (the whole sweep is recorded)
  double wall_time_s = 0.0;
};

/// Runs the missing points of `spec` (of one shard) on a thread pool and records them in
/// `dir`; without --shard, assembles sweep.csv when every point is recorded.
/// @throws SweepFolderError if `dir` holds records and !resume, or records of another sweep.
SweepOutcome run_sweep(const SweepSpec& spec, const std::filesystem::path& dir,
                       const SweepOptions& options);

/// `coop sweep merge DIR`: reads the sweep kept in DIR/input and every records file, and
/// writes sweep.csv, timing.csv and sweep.json.
/// @throws SweepFolderError naming the missing points if the sweep is incomplete.
SweepSpec merge_sweep(const std::filesystem::path& dir);

/// The rows of an assembled sweep by outcome (sweep.json's "counts").
struct SweepCounts {
  std::size_t ok = 0;                ///< completed runs
  std::size_t ok_with_findings = 0;  ///< of those, runs with a health finding
  std::size_t diverged = 0;
  std::size_t invalid = 0;
};

/// The counts of the sweep assembled in `dir`.
/// @throws SweepFolderError if dir/sweep.json is missing or unreadable.
SweepCounts read_sweep_counts(const std::filesystem::path& dir);

/// Built with MPI (COOP_WITH_MPI) and started by an MPI launcher (mpirun, srun).
bool mpi_launched();

/// As run_sweep() over the ranks of MPI_COMM_WORLD: rank 0 hands out points one at a time
/// (dynamic assignment), evaluates points on a second thread too, and alone writes records
/// and the final files. Every rank returns the same outcome. Only when mpi_launched().
SweepOutcome run_sweep_mpi(const SweepSpec& spec, const std::filesystem::path& dir,
                           const SweepOptions& options);

/// MPI_Init / MPI_Finalize around the CLI's sweep (no-ops without MPI).
void mpi_initialize(int* argc, char*** argv);
void mpi_finalize();
int mpi_rank();

}  // namespace coop
