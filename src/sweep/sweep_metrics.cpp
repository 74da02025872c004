#include "coop/sweep/sweep_metrics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "coop/io/results.hpp"

namespace coop {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// Seconds before T over which the RMS is taken.
constexpr double kLastWindow = 1.0;
/// Band of the settling time about the final internal force, relative to its peak.
constexpr double kSettlingBand = 0.01;

std::string text(double x) { return std::isnan(x) ? "nan" : fmt::format("{}", x); }

}  // namespace

MetricSchema metric_schema(const std::vector<std::string>& recording_columns) {
  MetricSchema s;
  for (const WrenchColumns& w : internal_wrench_columns(recording_columns)) {
    for (const std::string& c : w.components) {
      s.components.push_back(w.name + "_" + c);
      s.wrench.push_back(s.wrench_count);
      s.force.push_back(c == "fx" || c == "fy" || c == "fz");
    }
    ++s.wrench_count;
  }
  for (const std::string& c : recording_columns) {
    if (c.rfind("squeeze_", 0) == 0) s.squeeze.push_back(c);
  }
  s.paper_form = std::find(recording_columns.begin(), recording_columns.end(), "p_a_ref_x") !=
                 recording_columns.end();
  return s;
}

SweepMetrics sweep_metrics(const Recording& recording, const SimulationStats& stats,
                           const MetricSchema& schema) {
  SweepMetrics m;
  const auto column_of = [&](const std::string& name) {
    const auto it = std::find(recording.columns.begin(), recording.columns.end(), name);
    if (it == recording.columns.end()) {
      throw std::invalid_argument(fmt::format(
          "this point records no column {} (the sweep's scenario does): its system differs in "
          "its internal wrenches",
          name));
    }
    return static_cast<std::size_t>(it - recording.columns.begin());
  };
  const std::size_t n_c = schema.components.size();
  std::vector<std::size_t> col(n_c);
  for (std::size_t c = 0; c < n_c; ++c) col[c] = column_of(schema.components[c]);
  for (const std::string& q : schema.squeeze) column_of(q);
  const RunSummary s = summarize("", "", recording, stats);
  // The squeeze's figures are the run summary's (one definition of min, max and final).
  for (const std::string& name : schema.squeeze) {
    const auto it =
        std::find_if(s.squeeze.begin(), s.squeeze.end(),
                     [&](const RunSummary::Squeeze& q) { return "squeeze_" + q.arm == name; });
    m.squeeze_final.push_back(it == s.squeeze.end() ? kNaN : it->final);
    m.squeeze_min.push_back(it == s.squeeze.end() ? kNaN : it->min);
    m.squeeze_max.push_back(it == s.squeeze.end() ? kNaN : it->max);
  }
  m.tracking_rms = s.tracking_rms;
  m.tracking_max = s.tracking_max;
  m.steps = stats.steps;
  m.rhs_evaluations = stats.rhs_evaluations;
  m.final.assign(n_c, 0.0);
  m.peak.assign(n_c, 0.0);
  m.rms_last.assign(n_c, 0.0);
  const std::size_t rows = recording.rows();
  if (rows == 0) return m;
  const std::size_t t = recording.column("t");
  // The largest internal force magnitude squared at row r: max over the wrenches of |f|².
  std::vector<double> force_sq(static_cast<std::size_t>(schema.wrench_count));
  const auto largest_force_sq = [&](std::size_t r) {
    std::fill(force_sq.begin(), force_sq.end(), 0.0);
    for (std::size_t c = 0; c < n_c; ++c) {
      if (!schema.force[c]) continue;
      const double h = recording.at(r, col[c]);
      force_sq[static_cast<std::size_t>(schema.wrench[c])] += h * h;
    }
    double largest = 0.0;
    for (const double f : force_sq) largest = std::max(largest, f);
    return largest;
  };
  const double t_from = recording.at(rows - 1, t) - kLastWindow;
  std::size_t n = 0;
  double peak_sq = 0.0;
  for (std::size_t r = 0; r < rows; ++r) {
    peak_sq = std::max(peak_sq, largest_force_sq(r));
    const bool last_window = recording.at(r, t) >= t_from;
    for (std::size_t c = 0; c < n_c; ++c) {
      const double h = recording.at(r, col[c]);
      m.peak[c] = std::max(m.peak[c], std::abs(h));
      if (last_window) m.rms_last[c] += h * h;
    }
    n += last_window ? 1 : 0;
  }
  for (std::size_t c = 0; c < n_c; ++c) {
    m.final[c] = recording.at(rows - 1, col[c]);
    // RMS_c = √(Σ h_c² / n) over t ≥ T − 1 s.
    m.rms_last[c] = std::sqrt(m.rms_last[c] / static_cast<double>(n));
  }
  // F = the largest internal force magnitude; t_s = min{t_k : |F(t_j) − F(T)| ≤ 0.01 max F for
  // all j ≥ k}: settled to its final value, a held force as a vanishing one. Not settled (NaN)
  // when t_s falls in the last window, where the final value is no evidence of rest.
  m.settling_time = peak_sq == 0.0 ? 0.0 : kNaN;
  const double band = kSettlingBand * std::sqrt(peak_sq);
  const double F_T = std::sqrt(largest_force_sq(rows - 1));
  double settled = kNaN;
  for (std::size_t r = rows; peak_sq > 0.0 && r-- > 0;) {
    if (std::abs(std::sqrt(largest_force_sq(r)) - F_T) > band) break;
    settled = recording.at(r, t);
  }
  if (peak_sq > 0.0 && settled < t_from) m.settling_time = settled;
  return m;
}

SweepMetrics unmeasured_metrics(const MetricSchema& schema, const SimulationStats& stats) {
  SweepMetrics m;
  m.final.assign(schema.components.size(), kNaN);
  m.peak = m.rms_last = m.final;
  m.squeeze_final.assign(schema.squeeze.size(), kNaN);
  m.squeeze_min = m.squeeze_max = m.squeeze_final;
  m.tracking_rms = m.tracking_max = m.settling_time = kNaN;
  m.steps = stats.steps;
  m.rhs_evaluations = stats.rhs_evaluations;
  return m;
}

std::vector<std::string> metric_columns(const MetricSchema& schema) {
  std::vector<std::string> columns;
  for (const char* suffix : {"_T", "_peak", "_rms_last"}) {
    for (const std::string& c : schema.components) columns.push_back(c + suffix);
  }
  for (const char* suffix : {"_T", "_min", "_max"}) {
    for (const std::string& q : schema.squeeze) columns.push_back(q + suffix);
  }
  for (const char* c :
       {"tracking_rms", "tracking_max", "settling_time", "steps", "rhs_evaluations"}) {
    columns.emplace_back(c);
  }
  return columns;
}

std::vector<std::string> metric_units(const MetricSchema& schema) {
  std::vector<std::string> units;
  for (int k = 0; k < 3; ++k) {  // _T, _peak, _rms_last
    for (const bool force : schema.force) units.emplace_back(force ? "N" : "N m");
  }
  units.insert(units.end(), 3 * schema.squeeze.size(), "N");
  for (const char* u : {"m", "m", "s", "count", "count"}) units.emplace_back(u);
  return units;
}

std::vector<std::string> metric_fields(const SweepMetrics& m) {
  std::vector<std::string> out;
  for (const std::vector<double>* v :
       {&m.final, &m.peak, &m.rms_last, &m.squeeze_final, &m.squeeze_min, &m.squeeze_max}) {
    for (const double x : *v) out.push_back(text(x));
  }
  out.push_back(text(m.tracking_rms));
  out.push_back(text(m.tracking_max));
  out.push_back(text(m.settling_time));
  out.push_back(fmt::format("{}", m.steps));
  out.push_back(fmt::format("{}", m.rhs_evaluations));
  return out;
}

}  // namespace coop
