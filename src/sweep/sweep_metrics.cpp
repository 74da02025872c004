#include "coop/sweep/sweep_metrics.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "coop/io/results.hpp"

namespace coop {

namespace {

/// Seconds before T over which h_r's RMS is taken.
constexpr double kLastWindow = 1.0;
/// Band of the settling time, relative to the peak of |h_r_f|.
constexpr double kSettlingBand = 0.01;

std::string text(double x) { return std::isnan(x) ? "nan" : fmt::format("{}", x); }

}  // namespace

SweepMetrics sweep_metrics(const Recording& recording, const SimulationStats& stats) {
  SweepMetrics m;
  const RunSummary s = summarize("", "", recording, stats);
  m.h_r_final = s.h_r_final;
  m.h_r_peak = s.h_r_peak;
  m.tracking_rms = s.tracking_rms;
  m.tracking_max = s.tracking_max;
  m.steps = stats.steps;
  m.rhs_evaluations = stats.rhs_evaluations;
  const std::size_t rows = recording.rows();
  if (rows == 0) return m;
  const std::size_t t = recording.column("t");
  const std::size_t fx = recording.column("h_r_fx");  // h_r_fy, h_r_m follow
  // |h_r_f|² at row r; the peak and the band are compared squared.
  const auto force_sq = [&](std::size_t r) {
    const double x = recording.at(r, fx);
    const double y = recording.at(r, fx + 1);
    return x * x + y * y;
  };
  const double t_from = recording.at(rows - 1, t) - kLastWindow;
  Vector3 sum = Vector3::Zero();
  std::size_t n = 0;
  double peak_sq = 0.0;
  for (std::size_t r = 0; r < rows; ++r) {
    peak_sq = std::max(peak_sq, force_sq(r));
    if (recording.at(r, t) < t_from) continue;
    for (int c = 0; c < 3; ++c) {
      const double h = recording.at(r, fx + static_cast<std::size_t>(c));
      sum[c] += h * h;
    }
    ++n;
  }
  // RMS_c = √(Σ h_c² / n) over t ≥ T − 1 s.
  for (int c = 0; c < 3; ++c) m.h_r_rms_last[c] = std::sqrt(sum[c] / static_cast<double>(n));
  // t_s = min{t_k : |h_r_f(t_j)| ≤ 0.01 max|h_r_f| for all j ≥ k}.
  m.settling_time = peak_sq == 0.0 ? 0.0 : std::numeric_limits<double>::quiet_NaN();
  const double band_sq = kSettlingBand * kSettlingBand * peak_sq;
  for (std::size_t r = rows; peak_sq > 0.0 && r-- > 0;) {
    if (force_sq(r) > band_sq) break;
    m.settling_time = recording.at(r, t);
  }
  return m;
}

const std::vector<std::string>& metric_columns() {
  static const std::vector<std::string> columns = {
      "h_r_fx_T",     "h_r_fy_T",        "h_r_m_T",         "h_r_fx_peak",    "h_r_fy_peak",
      "h_r_m_peak",   "h_r_fx_rms_last", "h_r_fy_rms_last", "h_r_m_rms_last", "tracking_rms",
      "tracking_max", "settling_time",   "steps",           "rhs_evaluations"};
  return columns;
}

std::vector<std::string> metric_fields(const SweepMetrics& m) {
  std::vector<std::string> out;
  for (const Vector3* v : {&m.h_r_final, &m.h_r_peak, &m.h_r_rms_last}) {
    for (int c = 0; c < 3; ++c) out.push_back(text((*v)[c]));
  }
  out.push_back(text(m.tracking_rms));
  out.push_back(text(m.tracking_max));
  out.push_back(text(m.settling_time));
  out.push_back(fmt::format("{}", m.steps));
  out.push_back(fmt::format("{}", m.rhs_evaluations));
  return out;
}

}  // namespace coop
