// The metrics of one run, on a synthetic recording with closed-form values.

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "coop/sweep/sweep_metrics.hpp"

namespace coop {
namespace {

// h_r_fx(t) = −100 e^{−t/τ}, h_r_fy = 0, h_r_m(t) = 2 (constant); p_a − p̄_a = (3 mm, 4 mm).
Recording decay(double tau, double duration, double dt) {
  Recording rec;
  rec.columns = {"t", "p_a_x", "p_a_y", "p_a_ref_x", "p_a_ref_y", "h_r_fx", "h_r_fy", "h_r_m"};
  const int n = static_cast<int>(std::lround(duration / dt));
  for (int k = 0; k <= n; ++k) {
    const double t = k * dt;
    for (double v : {t, 0.303, 0.504, 0.3, 0.5, -100.0 * std::exp(-t / tau), 0.0, 2.0}) {
      rec.values.push_back(v);
    }
  }
  return rec;
}

TEST(SweepMetrics, ClosedFormDecay) {
  constexpr double kTau = 0.1;
  const Recording rec = decay(kTau, 3.0, 1e-3);
  SimulationStats stats;
  stats.steps = 12;
  stats.rhs_evaluations = 345;
  const MetricSchema schema = metric_schema(rec.columns, rec.form);
  // The paper's form: sweep.csv's metric columns as they have always been.
  EXPECT_EQ(metric_columns(schema),
            (std::vector<std::string>{
                "h_r_fx_T", "h_r_fy_T", "h_r_m_T", "h_r_fx_peak", "h_r_fy_peak", "h_r_m_peak",
                "h_r_fx_rms_last", "h_r_fy_rms_last", "h_r_m_rms_last", "tracking_rms",
                "tracking_max", "settling_time", "steps", "rhs_evaluations"}));
  // one unit per column: forces N, the planar moment N m
  EXPECT_EQ(metric_units(schema),
            (std::vector<std::string>{"N", "N", "N m", "N", "N", "N m", "N", "N", "N m", "m", "m",
                                      "s", "count", "count"}));
  const SweepMetrics m = sweep_metrics(rec, stats, schema);
  EXPECT_NEAR(m.final[0], -100.0 * std::exp(-30.0), 1e-15);
  // A decay from the model error's 100 N that never rises: its peak after the start is |h(T)|.
  EXPECT_DOUBLE_EQ(m.peak[0], -m.final[0]);
  EXPECT_DOUBLE_EQ(m.peak[2], 2.0);
  // Settling to 1 % of the 100 N peak: e^{−t/τ} = 0.01 at t = τ ln 100, on the 1 ms grid.
  EXPECT_NEAR(m.settling_time, kTau * std::log(100.0), 1e-3);
  EXPECT_GE(m.settling_time, kTau * std::log(100.0));
  // RMS over t ∈ [2, 3]: the constant moment 2 exactly; the force ~ 100 e^{−20}.
  EXPECT_DOUBLE_EQ(m.rms_last[2], 2.0);
  EXPECT_LT(m.rms_last[0], 100.0 * std::exp(-20.0));
  EXPECT_GT(m.rms_last[0], 100.0 * std::exp(-30.0));
  EXPECT_NEAR(m.tracking_rms, 5e-3, 1e-12);
  EXPECT_NEAR(m.tracking_max, 5e-3, 1e-12);
  EXPECT_EQ(m.steps, 12);
  EXPECT_EQ(m.rhs_evaluations, 345);
  const std::vector<std::string> f = metric_fields(m);
  ASSERT_EQ(f.size(), metric_columns(schema).size());
  EXPECT_EQ(f[4 - 1 + 1], "0");  // h_r_fy_peak
  EXPECT_EQ(f[5], "2");          // h_r_m_peak
  EXPECT_EQ(f.back(), "345");
}

// A held force settles to its final value as a vanishing one does. A constant −57 N bias on
// top of the decay: F = 57 + 100 e^{−t/τ}, peak 157 N, band 1.57 N about F(T) ≈ 57 N, reached
// when 100 e^{−t/τ} = 1.57: t = τ ln(100/1.57). Mutation caught: the band about 0 (never settles,
// the old definition's NaN for every held force).
TEST(SweepMetrics, AHeldForceSettlesToItsFinalValue) {
  Recording rec = decay(0.1, 2.0, 1e-3);
  for (std::size_t r = 0; r < rec.rows(); ++r) rec.values[r * rec.columns.size() + 5] -= 57.0;
  const SweepMetrics m =
      sweep_metrics(rec, SimulationStats{}, metric_schema(rec.columns, rec.form));
  const double band = 0.01 * 157.0;
  EXPECT_NEAR(m.settling_time, 0.1 * std::log(100.0 / (band + 100.0 * std::exp(-20.0))), 1e-3);
  EXPECT_NEAR(m.settling_time, 0.1 * std::log(100.0 / band), 1e-3);
}

// The peak after the start transient: |x| = 10 e^{−t/0.05} + 3 sin²(πt) on t ∈ [0, 1] stops
// decreasing near t = 0.1 and peaks at about 3 near t = 0.5; a series rising from 0 keeps its
// whole maximum; a constant keeps its value. Mutation caught: the peak over every sample (10,
// the start's value, the old definition), and k₀ past the first rise (a later, smaller peak).
TEST(SweepMetrics, ThePeakIsTakenAfterTheStartTransient) {
  const std::size_t n = 1001;
  const auto x = [](std::size_t k) {
    const double t = 1e-3 * static_cast<double>(k);
    return -(10.0 * std::exp(-t / 0.05) + 3.0 * std::pow(std::sin(kPi * t), 2));
  };
  double expected = 0.0;
  for (std::size_t k = 300; k < n; ++k) expected = std::max(expected, std::abs(x(k)));
  EXPECT_DOUBLE_EQ(peak_after_start(n, x), expected);
  EXPECT_NEAR(expected, 3.0, 1e-3);
  const auto rising = [&](std::size_t k) { return std::abs(x(n - 1 - k)) - std::abs(x(n - 1)); };
  double whole = 0.0;
  for (std::size_t k = 0; k < n; ++k) whole = std::max(whole, std::abs(rising(k)));
  EXPECT_GT(whole, 9.0);
  EXPECT_DOUBLE_EQ(peak_after_start(n, rising), whole);
  EXPECT_DOUBLE_EQ(peak_after_start(n, [](std::size_t) { return -2.5; }), 2.5);
  EXPECT_DOUBLE_EQ(peak_after_start(1, [](std::size_t) { return 4.0; }), 4.0);
}

// A force still moving at the end has no settling time: the band is met only in the last
// second (the RMS window), where the final value says nothing about rest. Mutation caught: a
// settling time at the last sample for every run.
TEST(SweepMetrics, AForceStillMovingAtTheEndHasNoSettlingTime) {
  Recording rec = decay(0.1, 2.0, 1e-3);
  for (std::size_t r = 0; r < rec.rows(); ++r) {
    const double t = rec.values[r * rec.columns.size()];
    rec.values[r * rec.columns.size() + 5] -= 50.0 * std::sin(2.0 * kPi * 3.0 * t);  // 3 Hz
  }
  const SweepMetrics m =
      sweep_metrics(rec, SimulationStats{}, metric_schema(rec.columns, rec.form));
  EXPECT_TRUE(std::isnan(m.settling_time));
  EXPECT_EQ(metric_fields(m)[11], "nan");
}

// Three arms in space: h_r1 decays from 100 N along x with τ = 0.1 s, h_r2 from 30 N along z
// with τ = 0.3 s, each with a constant 1 N·m moment; the object-frame copies (h_r1_obj_…) are
// measured after the world-frame ones, and each wrench's force magnitude (h_r1_f, h_r2_f); the
// tracking error is e_p_o = 2 mm. Arm a's squeeze
// is 10 sin(2πt) − 3 (least −13 at t = 0.75, greatest 7 at t = 0.25, −3 at T = 3), arm b's 4 − t
// (least 1 at T, greatest 4 at 0), arm c's a constant 2.5 N.
TEST(SweepMetrics, ObjectSpaceMeasuresEveryInternalWrenchAndSettlesOnTheLargestForce) {
  Recording rec;
  rec.form = RecordingForm::kObjectSpace;
  const std::vector<std::string> parts = {"fx", "fy", "fz", "mx", "my", "mz"};
  rec.columns = {"t"};
  for (const char* w : {"h_r1", "h_r2", "h_r1_obj", "h_r2_obj"}) {
    for (const std::string& c : parts) rec.columns.push_back(std::string(w) + "_" + c);
  }
  rec.columns.push_back("e_p_o");
  rec.columns.push_back("e_R_o");
  for (const char* arm : {"a", "b", "c"}) rec.columns.push_back(std::string("squeeze_") + arm);
  for (int k = 0; k <= 3000; ++k) {
    const double t = k * 1e-3;
    const double f1 = 100.0 * std::exp(-t / 0.1);
    const double f2 = 30.0 * std::exp(-t / 0.3);
    rec.values.push_back(t);
    for (int copy = 0; copy < 2; ++copy) {
      for (double v : {f1, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, f2, 0.0, 0.0, 1.0}) {
        rec.values.push_back(v);
      }
    }
    rec.values.push_back(2e-3);
    rec.values.push_back(0.0);
    rec.values.push_back(10.0 * std::sin(2.0 * M_PI * t) - 3.0);
    rec.values.push_back(4.0 - t);
    rec.values.push_back(2.5);
  }
  const MetricSchema schema = metric_schema(rec.columns, rec.form);
  EXPECT_EQ(schema.squeeze, (std::vector<std::string>{"squeeze_a", "squeeze_b", "squeeze_c"}));
  EXPECT_FALSE(schema.paper_form);
  EXPECT_EQ(schema.wrench_count, 4);
  ASSERT_EQ(schema.components.size(), 24u);
  EXPECT_EQ(schema.components[6], "h_r2_fx");
  EXPECT_EQ(schema.components[12 + 8], "h_r2_obj_fz");
  ASSERT_EQ(schema.norms.size(), 2u);
  EXPECT_EQ(schema.norms[1].name, "h_r2_f");
  EXPECT_EQ(schema.norms[1].columns, (std::vector<std::string>{"h_r2_fx", "h_r2_fy", "h_r2_fz"}));
  const std::vector<std::string> columns = metric_columns(schema);
  EXPECT_EQ(columns.front(), "h_r1_fx_T");
  EXPECT_EQ(columns[24 + 11], "h_r2_mz_peak");
  EXPECT_EQ(columns[72], "h_r1_f_T");
  EXPECT_EQ(columns[72 + 3], "h_r2_f_peak");
  EXPECT_EQ(columns.size(), 3u * 24u + 3u * 2u + 3u * 3u + 5u);
  const std::vector<std::string> units = metric_units(schema);
  ASSERT_EQ(units.size(), columns.size());
  for (std::size_t k = 0; k < columns.size(); ++k) {
    // by the column's own name: h_r<k>[_obj]_f… N, h_r<k>[_obj]_m… N m, squeeze N
    std::string c = columns[k];
    if (const std::size_t at = c.find("_obj"); at != std::string::npos) c.erase(at, 4);
    const std::string expected = c.starts_with("squeeze_")   ? "N"
                                 : c.find("_f") == 4         ? "N"
                                 : c.find("_m") == 4         ? "N m"
                                 : c.starts_with("tracking") ? "m"
                                 : c == "settling_time"      ? "s"
                                                             : "count";
    EXPECT_EQ(units[k], expected) << c;
  }
  // After the wrenches' figures, each arm's squeeze at T, then the least, then the greatest.
  constexpr std::size_t kSq = 78;
  EXPECT_EQ(columns[kSq], "squeeze_a_T");
  EXPECT_EQ(columns[kSq + 3 + 1], "squeeze_b_min");
  EXPECT_EQ(columns[kSq + 6 + 2], "squeeze_c_max");
  EXPECT_EQ(columns[kSq + 9], "tracking_rms");
  const SweepMetrics m = sweep_metrics(rec, SimulationStats{}, schema);
  // decays that never rise: the peak after the start is the final value
  EXPECT_DOUBLE_EQ(m.peak[0], 100.0 * std::exp(-3.0 / 0.1));
  EXPECT_DOUBLE_EQ(m.peak[8], 30.0 * std::exp(-3.0 / 0.3));  // h_r2_fz
  EXPECT_DOUBLE_EQ(m.peak[12 + 8], m.peak[8]);               // h_r2_obj_fz
  EXPECT_DOUBLE_EQ(m.final[5], 1.0);                         // h_r1_mz
  EXPECT_DOUBLE_EQ(m.rms_last[11], 1.0);
  EXPECT_DOUBLE_EQ(m.norm_final[0], m.final[0]);
  EXPECT_DOUBLE_EQ(m.norm_peak[1], m.peak[8]);
  // RMS of 30 e^{−t/0.3} over t ∈ [2, 3] on the 1 ms grid, by the samples
  double sq = 0.0;
  for (int k = 2000; k <= 3000; ++k) sq += std::pow(30.0 * std::exp(-k * 1e-3 / 0.3), 2);
  EXPECT_NEAR(m.norm_rms_last[1], std::sqrt(sq / 1001.0), 1e-12);
  // sin(2π · 3) and sin(2π · 0.75) + 1 are within 1e-15 of 0 in double.
  ASSERT_EQ(m.squeeze_final.size(), 3u);
  EXPECT_NEAR(m.squeeze_final[0], -3.0, 1e-13);
  EXPECT_NEAR(m.squeeze_min[0], -13.0, 1e-13);
  EXPECT_NEAR(m.squeeze_max[0], 7.0, 1e-13);
  EXPECT_DOUBLE_EQ(m.squeeze_final[1], 1.0);
  EXPECT_DOUBLE_EQ(m.squeeze_min[1], 1.0);
  EXPECT_DOUBLE_EQ(m.squeeze_max[1], 4.0);
  EXPECT_DOUBLE_EQ(m.squeeze_min[2], 2.5);
  const std::vector<std::string> fields = metric_fields(m);
  ASSERT_EQ(fields.size(), columns.size());
  EXPECT_EQ(fields[kSq + 3 + 1], "1");    // squeeze_b_min
  EXPECT_EQ(fields[kSq + 6 + 1], "4");    // squeeze_b_max
  EXPECT_EQ(fields[kSq + 6 + 2], "2.5");  // squeeze_c_max
  // An unmeasured run has no squeeze.
  const SweepMetrics none = unmeasured_metrics(schema, SimulationStats{});
  EXPECT_EQ(metric_fields(none).size(), columns.size());
  EXPECT_TRUE(std::isnan(none.squeeze_max[2]));
  EXPECT_NEAR(m.tracking_rms, 2e-3, 1e-15);
  EXPECT_NEAR(m.tracking_max, 2e-3, 1e-15);
  // The largest force is h_r1's until 100 e^{−t/0.1} = 30 e^{−t/0.3}, then h_r2's; it comes
  // within 1 % of its 100 N peak of its final value F(T) = 30 e^{−10} when 30 e^{−t/0.3} =
  // 1 + F(T): t = 0.3 ln(30 / (1 + F(T))) (h_r1 alone would give 0.1 ln 100, and the moments,
  // which are not forces, would never settle).
  const double settles = 0.3 * std::log(30.0 / (1.0 + 30.0 * std::exp(-10.0)));
  EXPECT_NEAR(m.settling_time, settles, 1e-3);
  EXPECT_GE(m.settling_time, settles);
  // A recording without one of the schema's columns is not measured by it.
  Recording other = rec;
  other.columns[1] = "h_r3_fx";
  EXPECT_THROW(sweep_metrics(other, SimulationStats{}, schema), std::invalid_argument);
}

}  // namespace
}  // namespace coop
