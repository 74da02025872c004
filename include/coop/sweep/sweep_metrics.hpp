#pragma once
/// @file
/// The figures of merit a sweep records for one run, computed from its Recording
/// (docs/sweep.md, "sweep.csv").

#include <string>
#include <vector>

#include "coop/core/types.hpp"
#include "coop/sim/simulator.hpp"

namespace coop {

/// Metrics of one run. h_r = (f_x, f_y, m), tension positive (docs/output.md).
struct SweepMetrics {
  Vector3 h_r_final = Vector3::Zero();     ///< h_r(T)
  Vector3 h_r_peak = Vector3::Zero();      ///< max_t |h_r| per component
  Vector3 h_r_rms_last = Vector3::Zero();  ///< RMS of h_r over the samples with t ≥ T − 1 s
  double tracking_rms = 0.0;               ///< RMS of |p̄_a − p_a| [m]
  double tracking_max = 0.0;               ///< max of |p̄_a − p_a| [m]
  /// First sample time after which |h_r_f| = |(f_x, f_y)| stays within 1 % of its peak over
  /// the run [s]; NaN if the last sample is still above (0 if the peak is 0).
  double settling_time = 0.0;
  long steps = 0;            ///< accepted integrator steps
  long rhs_evaluations = 0;  ///< right-hand-side evaluations
};

/// The metrics of a complete recording.
SweepMetrics sweep_metrics(const Recording& recording, const SimulationStats& stats);

/// sweep.csv's metric columns, in the order of metric_fields().
const std::vector<std::string>& metric_columns();

/// The metrics as sweep.csv prints them (shortest round-trip form; NaN as `nan`).
std::vector<std::string> metric_fields(const SweepMetrics& metrics);

}  // namespace coop
