// Modes and explicit-step bounds (include/coop/analysis/spectrum.hpp): the stability polynomials
// on known rays, a matrix of known spectrum, and the predicted RK4 step against simulations of
// the paper's three schemes at 0.9× and 1.2× the bound.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "coop/analysis/scenario_analysis.hpp"
#include "coop/analysis/spectrum.hpp"
#include "coop/io/scenario.hpp"

namespace coop {
namespace {

using C = std::complex<double>;

TEST(StableStep, EulerAndRk4OnTheAxes) {
  const double lambda = -1e4;
  // Euler: |1 + hλ| ≤ 1 ⇔ h ≤ 2/|λ| on the negative real axis.
  EXPECT_DOUBLE_EQ(largest_stable_step(ExplicitMethod::kEuler, C(lambda, 0.0)), 2e-4);
  // RK4 on the negative real axis: the real root of 1 + z + z²/2 + z³/6 + z⁴/24 = −1,
  // z = −2.785293563405282 [Hairer & Wanner 1996, Fig. IV.2.1].
  EXPECT_NEAR(largest_stable_step(ExplicitMethod::kRk4, C(lambda, 0.0)) * 1e4, 2.785293563405282,
              1e-9);
  // RK4 on the imaginary axis: |R(iy)|² = 1 − y⁶/72 + y⁸/576 ≤ 1 ⇔ |y| ≤ 2√2.
  EXPECT_NEAR(largest_stable_step(ExplicitMethod::kRk4, C(0.0, 100.0)) * 100.0, 2.0 * std::sqrt(2.0),
              1e-9);
  // Euler never on the imaginary axis; nothing for a growing mode; no bound for λ = 0.
  EXPECT_EQ(largest_stable_step(ExplicitMethod::kEuler, C(0.0, 100.0)), 0.0);
  EXPECT_EQ(largest_stable_step(ExplicitMethod::kRk4, C(1.0, 0.0)), 0.0);
  EXPECT_TRUE(std::isinf(largest_stable_step(ExplicitMethod::kRk4, C(0.0, 0.0))));
  // Euler, complex: h = −2 Re λ / |λ|²; for λ = −3 ± 4i, 6/25.
  EXPECT_DOUBLE_EQ(largest_stable_step(ExplicitMethod::kEuler, C(-3.0, 4.0)), 6.0 / 25.0);
  // At the bound, |R(hλ)| = 1 on the boundary of the region (RK4, a complex ray).
  const std::complex<double> l(-3.0, 4.0);
  const double h = largest_stable_step(ExplicitMethod::kRk4, l);
  EXPECT_NEAR(std::abs(stability_polynomial(ExplicitMethod::kRk4, h * l)), 1.0, 1e-10);
  EXPECT_GT(std::abs(stability_polynomial(ExplicitMethod::kRk4, 1.001 * h * l)), 1.0);
}

TEST(Spectrum, ModesOfAKnownMatrix) {
  // Block diagonal: −1, −1000 and the pair −3 ± 4i (ζ = 0.6, ω_n = 5).
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4);
  A(0, 0) = -1.0;
  A(1, 1) = -1000.0;
  A.block<2, 2>(2, 2) << -3.0, 4.0, -4.0, -3.0;
  const Spectrum s = compute_spectrum(A);
  ASSERT_EQ(s.eigenvalues.size(), 4u);
  EXPECT_NEAR(s.slowest.eigenvalue.real(), -1.0, 1e-12);
  EXPECT_NEAR(s.slowest.time_constant, 1.0, 1e-12);
  EXPECT_NEAR(s.fastest.eigenvalue.real(), -1000.0, 1e-9);
  EXPECT_NEAR(s.stiffness_ratio, 1000.0, 1e-9);
  EXPECT_TRUE(s.stable);
  EXPECT_NEAR(make_mode({-3.0, 4.0}).damping_ratio, 0.6, 1e-15);
  EXPECT_NEAR(make_mode({-3.0, 4.0}).natural_frequency, 5.0, 1e-15);
  A(0, 0) = 0.5;
  EXPECT_FALSE(compute_spectrum(A).stable);
}

const std::string kPaper = std::string(COOP_SOURCE_DIR) + "/scenarios/paper.yaml";

// Simulates run `run` of the paper with fixed-step RK4 at step h over n_out output steps of
// 50 h each (so that the simulator takes exactly h, not a shortened step). true if it finished.
bool rk4_survives(const Scenario& sc, const RunSpec& run, double h, int n_out) {
  SimulationSetup setup = sc.simulation_setup();
  setup.options.integrator = IntegratorType::kRk4;
  setup.options.step = h;
  setup.options.output_step = 50.0 * h;
  setup.options.duration = n_out * setup.options.output_step;
  try {
    simulate(setup, run.controller);
    return true;
  } catch (const SimulationError&) {
    return false;
  }
}

TEST(StableStep, PredictedRk4StepHoldsInSimulation) {
  const Scenario sc = load_scenario(kPaper);
  AnalysisOptions options;
  options.instants = {0.0};
  const ScenarioAnalysis a = analyze_scenario(sc, sc.runs, options);
  for (const RunAnalysis& r : a.runs) {
    // The bound of the linearization at t = 0, for a simulation of the first 0.1 s (the
    // reference has moved by 0.2 mm by then). Measured: object_space 4.24e-5 s,
    // joint_space 1.73e-4 s, object_space_task_spec 9.00e-5 s (the fastest modes are real,
    // −6.6e4, −1.6e4, −3.1e4 s⁻¹).
    const double h = r.instants[0].rk4_step;
    ASSERT_TRUE(std::isfinite(h) && h > 0.0) << r.name;
    // The overall bound is the minimum over the instants and the steady state.
    EXPECT_LE(r.rk4_step, h) << r.name;
    const RunSpec* spec = nullptr;
    for (const RunSpec& s : sc.runs) {
      if (s.name == r.name) spec = &s;
    }
    // At 1.2× the fastest mode grows by |R(1.2 · −2.785)| = 2.2 per step: the run stops within
    // a few dozen steps; at 0.9× it decays by |R(0.9 · −2.785)| = 0.52.
    const int n_out = static_cast<int>(std::ceil(0.1 / (50.0 * h)));
    EXPECT_TRUE(rk4_survives(sc, *spec, 0.9 * h, n_out)) << r.name << " at 0.9 × " << h;
    EXPECT_FALSE(rk4_survives(sc, *spec, 1.2 * h, n_out)) << r.name << " at 1.2 × " << h;
  }
}

}  // namespace
}  // namespace coop
