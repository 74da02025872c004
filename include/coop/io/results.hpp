#pragma once
/// @file
/// Writing results: per-run CSV files and the summary. Files appear under their final name only
/// when complete (written to a temporary file in the same folder, then renamed).

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "coop/io/health.hpp"
#include "coop/io/scenario.hpp"
#include "coop/sim/simulator.hpp"

namespace coop {

/// One internal wrench of a run recorded in the object-space form (h_r, or h_r1 … for N > 2),
/// world frame, at the object centre.
struct WrenchSummary {
  std::string name;                     ///< h_r, h_r1, …
  std::vector<std::string> components;  ///< fx, fy, (fz, mx, my,) mz or m
  std::vector<double> initial, final, peak_abs;
};

/// One internal wrench among a recording's columns.
struct WrenchColumns {
  std::string name;                     ///< h_r, h_r1, …
  std::vector<std::string> components;  ///< fx, fy, m (plane) or fx, fy, fz, mx, my, mz
  std::vector<std::size_t> columns;     ///< each component's column index
};

/// The internal wrenches among `columns`, in their order: each group h_r_… or h_rK_… (K digits)
/// of world-frame components, not the object-frame h_r…_obj_… columns (docs/output.md).
std::vector<WrenchColumns> internal_wrench_columns(const std::vector<std::string>& columns);

/// Figures of merit of one run, computed from its recording. The paper's two-arm form fills
/// h_r_* and the tracking of p_a; the object-space form fills internal_wrenches, the tracking
/// of the object's position and orientation_error_max.
struct RunSummary {
  std::string name;
  std::string controller;
  /// The run's own model (RunSpec::model_keys), empty for the file's; summary.json's "model".
  std::vector<std::string> model;
  Vector3 h_r_initial = Vector3::Zero();  ///< h_r(0) [N, N, N·m]
  Vector3 h_r_final = Vector3::Zero();    ///< h_r at the horizon
  Vector3 h_r_peak = Vector3::Zero();     ///< max_t |h_r| per component
  double tracking_rms = 0.0;              ///< RMS over the output samples of |p̄_a − p_a| [m]
  double tracking_max = 0.0;              ///< max of |p̄_a − p_a| [m]
  double min_task_singular_value = 0.0;   ///< Recording::min_task_singular_value
  bool object_space_form = false;         ///< recorded in the object-space form
  std::vector<WrenchSummary> internal_wrenches;  ///< object-space form
  double orientation_error_max = 0.0;            ///< object-space form: max of e_R_o [rad]
  /// Object-space form: each arm's squeeze (squeeze_<arm>, tension positive) [N].
  struct Squeeze {
    std::string arm;
    double initial = 0.0, final = 0.0, min = 0.0, max = 0.0;
  };
  std::vector<Squeeze> squeeze;
  /// With torque limits: every joint (named <arm>_<k>) whose demand exceeded its limit.
  std::vector<std::pair<std::string, TorqueSaturation>> torque_limits_hit;
  /// Every joint (named <arm>_<k>) that went beyond its position limits (by `peak` rad or m at
  /// most) or above its velocity limit (`peak` = max |q̇| / limit), counted at accepted steps.
  std::vector<std::pair<std::string, LimitExcursion>> position_limits_hit, velocity_limits_hit;
  /// With torque limits: the joint whose demand came closest to (or furthest beyond) its limit.
  std::string peak_torque_joint;
  double peak_torque_ratio = 0.0;  ///< its max |τ_demanded| / effort
  SimulationStats stats;
  std::size_t rows = 0;
  /// The run's health verdict (assess_health()), when it was assessed; summary.json's "health".
  std::optional<HealthVerdict> health;
};

RunSummary summarize(const std::string& name, const std::string& controller,
                     const Recording& recording, const SimulationStats& stats);

/// Writes `path` atomically: text goes to a temporary sibling that is renamed on success.
/// @throws std::runtime_error naming the file on any I/O failure (the temporary is removed).
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

/// The recording as CSV: a header of column names, then one row per output step, numbers in
/// shortest round-trip form.
std::string to_csv(const Recording& recording);

/// summary.json: {"coop_version", "scenario", "runs": {name: {...}}}.
/// `failures` maps the names of runs that stopped early to their error message; `interrupted`
/// names the run stopped by a signal (empty if none); `branches` (if any) become "reference":
/// the elbow branch of each arm's joint reference.
std::string to_summary_json(const std::string& scenario, const std::vector<RunSummary>& runs,
                            const std::vector<std::pair<std::string, std::string>>& failures = {},
                            const std::string& interrupted = "",
                            const std::vector<ReferenceBranch>& branches = {});

}  // namespace coop
