// Zero-order-hold stability (include/coop/analysis/sampled_data.hpp): discretizations known in
// closed form, the stability boundary of a sampled PD on a double integrator (Jury), the gain
// decomposition (S2), and the predicted period and gain scale against simulations of the paper.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "coop/analysis/equilibrium.hpp"
#include "coop/analysis/sampled_data.hpp"
#include "coop/analysis/scenario_analysis.hpp"
#include "coop/io/scenario.hpp"
#include "support/compare.hpp"

namespace coop {
namespace {

TEST(ZeroOrderHold, ScalarAndDoubleIntegratorInClosedForm) {
  // ẋ = a x + b τ: Φ = e^{aT}, Γ = (e^{aT} − 1) b / a.
  const double a = -2.0, b = 3.0, T = 0.1;
  const ZeroOrderHold s = discretize_zero_order_hold(Eigen::MatrixXd::Constant(1, 1, a),
                                                     Eigen::MatrixXd::Constant(1, 1, b), T);
  EXPECT_NEAR(s.Phi(0, 0), std::exp(a * T), 1e-15);
  EXPECT_NEAR(s.Gamma(0, 0), (std::exp(a * T) - 1.0) * b / a, 1e-15);
  // Double integrator: Φ = [1 T; 0 1], Γ = (T²/2, T).
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const ZeroOrderHold d = discretize_zero_order_hold(A, B, T);
  EXPECT_MATRIX_NEAR(d.Phi, (Eigen::MatrixXd(2, 2) << 1, T, 0, 1).finished(), 1e-15);
  EXPECT_MATRIX_NEAR(d.Gamma, (Eigen::MatrixXd(2, 1) << T * T / 2, T).finished(), 1e-15);
  EXPECT_THROW(discretize_zero_order_hold(A, B, 0.0), std::invalid_argument);
}

TEST(ZeroOrderHold, SampledPdOnADoubleIntegratorHasTheJuryBound) {
  // τ_k = −k_p x_k − k_d v_k on ẍ = τ, held: z² + (k_p T²/2 + k_d T − 2) z + (k_p T²/2 − k_d T + 1).
  // Jury: stable iff T < 2/k_d, T < 2 k_d/k_p and k_p T²/2 − k_d T + 2 > 0. With k_p = 100,
  // k_d = 1 the binding one is T < 2 k_d / k_p = 0.02 s.
  Linearization lin;
  lin.A_p = (Eigen::MatrixXd(2, 2) << 0, 1, 0, 0).finished();
  lin.B = (Eigen::MatrixXd(2, 1) << 0, 1).finished();
  lin.K = (Eigen::MatrixXd(1, 2) << -100.0, -1.0).finished();
  const double T = largest_stable_period({&lin}, {lin.K});
  EXPECT_NEAR(T, 0.02, 1e-6 * 0.02);
  EXPECT_LT(spectral_radius(discretize_zero_order_hold(lin.A_p, lin.B, 0.99 * T), lin.K), 1.0);
  EXPECT_GT(spectral_radius(discretize_zero_order_hold(lin.A_p, lin.B, 1.01 * T), lin.K), 1.0);
  // Gain scale for T = 0.04 (K_g = 0, no gravity): the boundary is s k_p T/2 < k_d s... both
  // gains scale, so 2 k_d / k_p is unchanged: no s ≤ 1 helps through that condition; but it is
  // T < 2 s k_d / (s k_p) = 0.02 whatever s, hence max_scale = 0.
  const GainScaleForPeriod g =
      gain_scale_for_period({&lin}, {Eigen::MatrixXd::Zero(1, 2)}, 0.04);
  EXPECT_GT(g.spectral_radius, 1.0);
  EXPECT_EQ(g.max_scale, 0.0);
}

TEST(ZeroOrderHold, GainScaleForAPeriodOnAFirstOrderLoop) {
  // ẋ = τ, τ = −k x: x_{k+1} = (1 − s k T) x_k; stable iff s < 2/(k T). The suggestion,
  // half the bound, is here s = 1/(k T), the deadbeat gain (ρ = 0).
  Linearization lin;
  lin.A_p = Eigen::MatrixXd::Zero(1, 1);
  lin.B = Eigen::MatrixXd::Constant(1, 1, 1.0);
  lin.K = Eigen::MatrixXd::Constant(1, 1, -1000.0);
  const GainScaleForPeriod g = gain_scale_for_period({&lin}, {Eigen::MatrixXd::Zero(1, 1)}, 0.01);
  EXPECT_NEAR(g.spectral_radius, 9.0, 1e-12);
  EXPECT_NEAR(g.max_scale, 0.2, 1e-8);
  EXPECT_NEAR(g.scale, 0.1, 1e-9);
  EXPECT_LT(g.spectral_radius_at_scale, 1e-7);
  // Stable at scale 1: kept.
  const GainScaleForPeriod kept =
      gain_scale_for_period({&lin}, {Eigen::MatrixXd::Zero(1, 1)}, 1e-3);
  EXPECT_EQ(kept.max_scale, 1.0);
  EXPECT_EQ(kept.scale, 1.0);
  EXPECT_NEAR(kept.spectral_radius, 0.0, 1e-12);
}

const std::string kPaper = std::string(COOP_SOURCE_DIR) + "/scenarios/paper.yaml";

const RunSpec& run_named(const Scenario& sc, const std::string& name) {
  for (const RunSpec& r : sc.runs) {
    if (r.name == name) return r;
  }
  throw std::out_of_range(name);
}

TEST(ZeroOrderHold, GainScalingIsLinearAboutGravity) {
  // (S2) against a controller configured with the scaled gains, for each scheme.
  const Scenario sc = load_scenario(kPaper);
  JointReferenceData ref(sc.model);
  ASSERT_EQ(compute_joint_reference(sc.model, sc.reference, ref, 1.0), Status::kOk);
  Eigen::VectorXd x(12);
  x << ref.q_bar.array() + 1e-3, ref.dq_bar.array() + 0.1;
  auto gravity = make_configured_controller(sc.controller_setup(),
                                            ControllerParams{ControllerType::kGravity, {}, {}});
  const Eigen::MatrixXd K_g = controller_jacobian(*gravity, 6, 1.0, x);
  for (const RunSpec& run : sc.runs) {
    auto c = make_configured_controller(sc.controller_setup(), run.controller);
    ControllerParams scaled = run.controller;
    scaled.kp *= 0.3;
    scaled.kd *= 0.3;
    auto c_s = make_configured_controller(sc.controller_setup(), scaled);
    const Eigen::MatrixXd K = controller_jacobian(*c, 6, 1.0, x);
    const Eigen::MatrixXd K_s = controller_jacobian(*c_s, 6, 1.0, x);
    // Measured ≤ 1.8e-11 of max |K| (the differences' round-off); bound 2e-10. A K(s) = s K
    // (gravity scaled too) is off by 0.7 max |K_g| ≈ 59 N·m/rad, ~1e-3 of max |K|.
    EXPECT_LT((scaled_controller_jacobian(K, K_g, 0.3) - K_s).cwiseAbs().maxCoeff(),
              2e-10 * K.cwiseAbs().maxCoeff())
        << run.name;
  }
}

// The paper's run with a zero-order hold of period T from t = 0 over `duration`; RK4 takes one
// step per sample, Radau restarts at every sample. Empty if it diverged, else the last row's
// state (q; q̇) and h_r.
struct ZohEnd {
  bool finished = false;
  Eigen::VectorXd x;
  Vector3 h_r = Vector3::Zero();
};

ZohEnd zoh_run(const Scenario& sc, const ControllerParams& params, double T, double duration,
               IntegratorType integrator = IntegratorType::kRk4) {
  SimulationSetup setup = sc.simulation_setup();
  setup.options.integrator = integrator;
  setup.options.control_period = T;
  if (integrator == IntegratorType::kRk4) setup.options.step = T;
  setup.options.output_step = std::round(0.01 / T) * T;
  setup.options.duration = std::round(duration / setup.options.output_step) * setup.options.output_step;
  ZohEnd out;
  try {
    const Recording rec = simulate(setup, params);
    const std::size_t last = rec.rows() - 1;
    out.x.resize(12);
    for (int k = 0; k < 12; ++k) out.x[k] = rec.at(last, 1 + static_cast<std::size_t>(k));
    const std::size_t c = rec.column("h_r_fx");
    out.h_r = Vector3(rec.at(last, c), rec.at(last, c + 1), rec.at(last, c + 2));
    out.finished = true;
  } catch (const SimulationError&) {
  }
  return out;
}

TEST(ZeroOrderHold, PredictedPeriodHoldsInSimulation) {
  const Scenario sc = load_scenario(kPaper);
  AnalysisOptions options;
  options.instants = {0.0};
  const ScenarioAnalysis a = analyze_scenario(sc, sc.runs, options);
  for (const RunAnalysis& r : a.runs) {
    // The bound of the linearization at t = 0, for the first 0.1 s of the run. Measured:
    // object_space 3.04e-5 s, joint_space 1.23e-4 s, object_space_task_spec 6.43e-5 s.
    const double T = r.instants[0].max_period;
    ASSERT_TRUE(std::isfinite(T) && T > 0.0) << r.name;
    EXPECT_LE(r.max_period, T) << r.name;
    const ControllerParams& params = run_named(sc, r.name).controller;
    const ZohEnd stable = zoh_run(sc, params, 0.9 * T, 0.1);
    ASSERT_TRUE(stable.finished) << r.name << " at 0.9 × " << T;
    // It settles as the continuous loop does: after 0.1 s h_r_fx has relaxed from −100 N to
    // −13.3, −48.4, −1.41 N (schemes 1–3), within 0.017 N of continuous control (measured).
    SimulationSetup continuous = sc.simulation_setup();
    continuous.options.duration = 0.1;
    const Recording rec = simulate(continuous, params);
    const double h_continuous = rec.at(rec.rows() - 1, rec.column("h_r_fx"));
    EXPECT_NEAR(stable.h_r.x(), h_continuous, 0.1) << r.name;
    EXPECT_FALSE(zoh_run(sc, params, 1.2 * T, 0.1).finished) << r.name << " at 1.2 × " << T;
  }
}

TEST(ZeroOrderHold, SuggestedGainScaleSettlesAtOneMillisecond) {
  // 8 s: 2 s of motion and 6 s for the slowest mode of the scaled gains (scheme 1: −0.65 s⁻¹).
  const Scenario sc = load_scenario(kPaper, {"simulation.duration=8.0"});
  AnalysisOptions options;
  options.instants = {0.0};
  options.period = 1e-3;
  const ScenarioAnalysis a = analyze_scenario(sc, sc.runs, options);
  for (const RunAnalysis& r : a.runs) {
    // Measured: ρ = 29.7, 15.8, 14.4 with the paper's gains; max_scale 0.0168, 0.0671, 0.0355;
    // suggested scale 0.0084, 0.0335, 0.0177 (schemes 1–3).
    // The paper's gains diverge at 1 kHz (docs/scenario.md, "Sampled control").
    EXPECT_GT(r.gains.spectral_radius, 1.0) << r.name;
    ASSERT_GT(r.gains.scale, 0.0) << r.name;
    EXPECT_LT(r.gains.spectral_radius_at_scale, 1.0) << r.name;
    ControllerParams params = run_named(sc, r.name).controller;
    params.kp = r.kp;
    params.kd = r.kd;
    const ZohEnd end = zoh_run(sc, params, 1e-3, 8.0, IntegratorType::kRadau);
    ASSERT_TRUE(end.finished) << r.name;
    // Settled on the steady state predicted for these gains. Measured at 8 s: |Δh_r| 4.6e-3 N,
    // |q̇| 1.2e-3 rad/s (scheme 1, still decaying at −0.65 s⁻¹), 1.7e-4 N and 6.8e-7 rad/s
    // (scheme 3), 1e-12 (scheme 2, whose bias −4.52 N is that of the scaled K_P). Bounds:
    // 0.01 N (1e-4 of the initial 100 N) and 5e-3 rad/s.
    auto c = make_configured_controller(sc.controller_setup(), params);
    JointReferenceData ref(sc.model);
    ASSERT_EQ(compute_joint_reference(sc.model, sc.reference, ref, 8.0), Status::kOk);
    const Equilibrium eq = solve_equilibrium(sc.plant, *c, 8.0, ref.q_bar);
    EXPECT_LT((end.h_r - eq.wrenches.h_r).norm(), 0.01) << r.name;
    EXPECT_LT(end.x.tail(6).norm(), 5e-3) << r.name;
  }
}

}  // namespace
}  // namespace coop
