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

MetricSchema metric_schema(const std::vector<std::string>& recording_columns, RecordingForm form) {
  MetricSchema s;
  for (const WrenchColumns& w : internal_wrench_columns(recording_columns)) {
    for (const std::string& c : w.components) {
      s.components.push_back(w.name + "_" + c);
      s.wrench.push_back(s.wrench_count);
      s.force.push_back(c == "fx" || c == "fy" || c == "fz");
    }
    ++s.wrench_count;
  }
  s.paper_form = form == RecordingForm::kPaper;
  if (s.paper_form) return s;  // its columns as they have always been
  const auto has = [&](const std::string& c) {
    return std::find(recording_columns.begin(), recording_columns.end(), c) !=
           recording_columns.end();
  };
  const auto is_force = [](const std::string& c) { return c == "fx" || c == "fy" || c == "fz"; };
  // The same wrenches in the object frame (h_r_obj_fx, …), and the force magnitudes.
  const std::vector<WrenchColumns> wrenches = internal_wrench_columns(recording_columns);
  for (const WrenchColumns& w : wrenches) {
    if (!std::all_of(w.components.begin(), w.components.end(),
                     [&](const std::string& c) { return has(w.name + "_obj_" + c); })) {
      continue;
    }
    for (const std::string& c : w.components) {
      s.components.push_back(w.name + "_obj_" + c);
      s.wrench.push_back(s.wrench_count);
      s.force.push_back(is_force(c));
    }
    ++s.wrench_count;
  }
  for (const WrenchColumns& w : wrenches) {
    MetricSchema::Norm& n = s.norms.emplace_back();
    n.name = w.name + "_f";
    for (const std::string& c : w.components) {
      if (is_force(c)) n.columns.push_back(w.name + "_" + c);
    }
  }
  for (const std::string& c : recording_columns) {
    if (c.rfind("h_int_", 0) == 0 && c.ends_with("_fx")) {
      MetricSchema::Norm& n = s.norms.emplace_back();
      const std::string base = c.substr(0, c.size() - 3);
      n.name = base + "_f";
      for (const char* f : {"_fx", "_fy", "_fz"}) {
        if (has(base + f)) n.columns.push_back(base + f);
      }
    }
  }
  for (const std::string& c : recording_columns) {
    if (c.rfind("squeeze_", 0) == 0) s.squeeze.push_back(c);
  }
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
  if (schema.paper_form != (recording.form == RecordingForm::kPaper)) {
    throw std::invalid_argument(fmt::format(
        "this point records the {} form, the sweep's scenario the {} form",
        to_string(recording.form),
        to_string(schema.paper_form ? RecordingForm::kPaper : RecordingForm::kObjectSpace)));
  }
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
  const std::size_t n_n = schema.norms.size();
  std::vector<std::vector<std::size_t>> norm_col(n_n);
  for (std::size_t k = 0; k < n_n; ++k) {
    for (const std::string& c : schema.norms[k].columns) norm_col[k].push_back(column_of(c));
  }
  m.final.assign(n_c, 0.0);
  m.peak.assign(n_c, 0.0);
  m.rms_last.assign(n_c, 0.0);
  m.norm_final.assign(n_n, 0.0);
  m.norm_peak.assign(n_n, 0.0);
  m.norm_rms_last.assign(n_n, 0.0);
  const std::size_t rows = recording.rows();
  if (rows == 0) return m;
  const std::size_t t = recording.column("t");
  const auto norm_at = [&](std::size_t k, std::size_t r) {
    double sq = 0.0;
    for (const std::size_t c : norm_col[k]) sq += recording.at(r, c) * recording.at(r, c);
    return std::sqrt(sq);
  };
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
    if (last_window) {
      for (std::size_t c = 0; c < n_c; ++c) {
        const double h = recording.at(r, col[c]);
        m.rms_last[c] += h * h;
      }
      for (std::size_t k = 0; k < n_n; ++k) {
        const double f = norm_at(k, r);
        m.norm_rms_last[k] += f * f;
      }
    }
    n += last_window ? 1 : 0;
  }
  for (std::size_t c = 0; c < n_c; ++c) {
    m.final[c] = recording.at(rows - 1, col[c]);
    m.peak[c] = peak_after_start(rows, [&](std::size_t r) { return recording.at(r, col[c]); });
    // RMS_c = √(Σ h_c² / n) over t ≥ T − 1 s.
    m.rms_last[c] = std::sqrt(m.rms_last[c] / static_cast<double>(n));
  }
  for (std::size_t k = 0; k < n_n; ++k) {
    m.norm_final[k] = norm_at(k, rows - 1);
    m.norm_peak[k] = peak_after_start(rows, [&](std::size_t r) { return norm_at(k, r); });
    m.norm_rms_last[k] = std::sqrt(m.norm_rms_last[k] / static_cast<double>(n));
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
  m.norm_final.assign(schema.norms.size(), kNaN);
  m.norm_peak = m.norm_rms_last = m.norm_final;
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
  for (const char* suffix : {"_T", "_peak", "_rms_last"}) {
    for (const MetricSchema::Norm& n : schema.norms) columns.push_back(n.name + suffix);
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
  units.insert(units.end(), 3 * (schema.norms.size() + schema.squeeze.size()), "N");
  for (const char* u : {"m", "m", "s", "count", "count"}) units.emplace_back(u);
  return units;
}

std::vector<std::string> metric_fields(const SweepMetrics& m) {
  std::vector<std::string> out;
  for (const std::vector<double>* v :
       {&m.final, &m.peak, &m.rms_last, &m.norm_final, &m.norm_peak, &m.norm_rms_last,
        &m.squeeze_final, &m.squeeze_min, &m.squeeze_max}) {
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
