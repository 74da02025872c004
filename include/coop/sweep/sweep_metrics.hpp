#pragma once
/// @file
/// The figures of merit a sweep records for one run, computed from its Recording
/// (docs/sweep.md, "sweep.csv").

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "coop/sim/simulator.hpp"

namespace coop {

/// Which internal-wrench components a sweep measures: the recording's internal wrenches
/// (internal_wrench_columns()), each component by name. The paper's two-arm form has one, h_r
/// with fx, fy, m; an object-space system has N − 1 (h_r, or h_r1, h_r2, …), each with the
/// components of its space, then the same in the object frame (h_r_obj, h_r1_obj, …).
struct MetricSchema {
  std::vector<std::string> components;  ///< recording column names, e.g. h_r_fx, h_r1_mz
  /// Per component, the index of its internal wrench; force components are those whose name
  /// after the wrench's is fx, fy or fz.
  std::vector<int> wrench;
  std::vector<bool> force;
  int wrench_count = 0;
  /// The object-space form: the force magnitudes measured, each a name (`h_r_f`, `h_r1_f`, an
  /// arm's `h_int_<arm>_f`) and the recording's force columns whose norm it is; empty for the
  /// paper's form.
  struct Norm {
    std::string name;
    std::vector<std::string> columns;
    bool operator==(const Norm&) const = default;
  };
  std::vector<Norm> norms;
  /// The object-space form: each arm's squeeze column (squeeze_<arm>, docs/model.md §8), in
  /// recording order; empty for the paper's form.
  std::vector<std::string> squeeze;
  /// The paper's two-arm form: tracking is |p̄_a − p_a|; else the object's e_p_o.
  bool paper_form = true;

  bool operator==(const MetricSchema&) const = default;
};

/// The schema of a recording with these columns (Recording::columns, or recording_columns()) in
/// that form (Recording::form).
MetricSchema metric_schema(const std::vector<std::string>& recording_columns, RecordingForm form);

/// Metrics of one run. Internal wrenches tension positive (docs/output.md).
struct SweepMetrics {
  std::vector<double> final;  ///< per schema component: its value at T
  /// max |h| after the start transient: over the samples from the first one at which |h| stops
  /// decreasing from its value at t = 0 (peak_after_start())
  std::vector<double> peak;
  std::vector<double> rms_last;  ///< RMS over the samples with t ≥ T − 1 s
  /// Per norm of the schema [N]: at T, its peak after the start transient, its RMS over the
  /// last second.
  std::vector<double> norm_final, norm_peak, norm_rms_last;
  /// Per squeeze column of the schema, tension positive [N]: its value at T, and its least
  /// (most compressive) and greatest value over the samples.
  std::vector<double> squeeze_final, squeeze_min, squeeze_max;
  double tracking_rms = 0.0;  ///< RMS of the position tracking error [m]
  double tracking_max = 0.0;  ///< its max [m]
  /// First sample time after which the largest internal force magnitude F, max over the
  /// internal wrenches of |f|, stays within 1 % of its peak of its final value F(T) [s]: a
  /// force that vanishes and one that is held settle alike; NaN if that time falls in the last
  /// second (not settled before the end), 0 if the peak is 0.
  double settling_time = 0.0;
  long steps = 0;            ///< accepted integrator steps
  long rhs_evaluations = 0;  ///< right-hand-side evaluations
};

/// max_{k ≥ k₀} |x_k|, k₀ the first sample at which |x| stops decreasing (|x_{k₀+1}| > |x_{k₀}|;
/// the last sample if it never does): the largest magnitude after the start transient, the decay
/// from the force the model error gives at t = 0. A series that rises at once gives max_k |x_k|.
/// `x(k)` is sample k of `n` > 0.
template <class Sample>
double peak_after_start(std::size_t n, Sample x) {
  std::size_t k0 = 0;
  while (k0 + 1 < n && std::abs(x(k0 + 1)) <= std::abs(x(k0))) ++k0;
  double peak = 0.0;
  for (std::size_t k = k0; k < n; ++k) peak = std::max(peak, std::abs(x(k)));
  return peak;
}

/// The metrics of a complete recording, for the components of `schema`.
/// @throws std::invalid_argument if the recording lacks one of the schema's columns.
SweepMetrics sweep_metrics(const Recording& recording, const SimulationStats& stats,
                           const MetricSchema& schema);

/// Metrics of a run that was not measured (diverged, invalid): NaN but the counters.
SweepMetrics unmeasured_metrics(const MetricSchema& schema, const SimulationStats& stats);

/// sweep.csv's metric columns, in the order of metric_fields(): <c>_T for each component, then
/// <c>_peak, <c>_rms_last, then <n>_T, <n>_peak, <n>_rms_last for each norm, then squeeze_<arm>_T,
/// squeeze_<arm>_min, squeeze_<arm>_max for each squeeze column, then tracking_rms, tracking_max,
/// settling_time, steps, rhs_evaluations.
std::vector<std::string> metric_columns(const MetricSchema& schema);

/// The unit of each metric column, in the order of metric_columns(): "N" for a force component
/// and a squeeze, "N m" for a moment, "m" for tracking, "s" for the settling time, "count" for
/// the counters (sweep.json's "metric_units").
std::vector<std::string> metric_units(const MetricSchema& schema);

/// The metrics as sweep.csv prints them (shortest round-trip form; NaN as `nan`).
std::vector<std::string> metric_fields(const SweepMetrics& metrics);

}  // namespace coop
