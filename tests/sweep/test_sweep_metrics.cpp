// The metrics of one run, on a synthetic recording with closed-form values.

#include "coop/sweep/sweep_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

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
  const SweepMetrics m = sweep_metrics(rec, stats);
  EXPECT_NEAR(m.h_r_final.x(), -100.0 * std::exp(-30.0), 1e-15);
  EXPECT_DOUBLE_EQ(m.h_r_peak.x(), 100.0);
  EXPECT_DOUBLE_EQ(m.h_r_peak.z(), 2.0);
  // Settling to 1 % of the 100 N peak: e^{−t/τ} = 0.01 at t = τ ln 100, on the 1 ms grid.
  EXPECT_NEAR(m.settling_time, kTau * std::log(100.0), 1e-3);
  EXPECT_GE(m.settling_time, kTau * std::log(100.0));
  // RMS over t ∈ [2, 3]: the constant moment 2 exactly; the force ~ 100 e^{−20}.
  EXPECT_DOUBLE_EQ(m.h_r_rms_last.z(), 2.0);
  EXPECT_LT(m.h_r_rms_last.x(), 100.0 * std::exp(-20.0));
  EXPECT_GT(m.h_r_rms_last.x(), 100.0 * std::exp(-30.0));
  EXPECT_NEAR(m.tracking_rms, 5e-3, 1e-12);
  EXPECT_NEAR(m.tracking_max, 5e-3, 1e-12);
  EXPECT_EQ(m.steps, 12);
  EXPECT_EQ(m.rhs_evaluations, 345);
  const std::vector<std::string> f = metric_fields(m);
  ASSERT_EQ(f.size(), metric_columns().size());
  EXPECT_EQ(f[4 - 1 + 1], "0");  // h_r_fy_peak
  EXPECT_EQ(f[5], "2");          // h_r_m_peak
  EXPECT_EQ(f.back(), "345");
}

TEST(SweepMetrics, ABiasThatNeverSettlesHasNoSettlingTime) {
  Recording rec = decay(0.1, 2.0, 1e-2);
  // A constant −57 N bias on top: |h_r_f| ends at 57 % of its peak.
  for (std::size_t r = 0; r < rec.rows(); ++r) rec.values[r * rec.columns.size() + 5] -= 57.0;
  const SweepMetrics m = sweep_metrics(rec, SimulationStats{});
  EXPECT_TRUE(std::isnan(m.settling_time));
  EXPECT_EQ(metric_fields(m)[11], "nan");
}

}  // namespace
}  // namespace coop
