// The steady state (include/coop/analysis/equilibrium.hpp) against long simulations: the
// joint-space scheme's internal-force bias on the paper's case study and on variations of the
// object error, the object's stiffness and the gains; the recovery of the object-space schemes.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "coop/analysis/equilibrium.hpp"
#include "coop/io/scenario.hpp"
#include "support/compare.hpp"

namespace coop {
namespace {

const std::string kPaper = std::string(COOP_SOURCE_DIR) + "/scenarios/paper.yaml";

const RunSpec& run_named(const Scenario& sc, const std::string& name) {
  for (const RunSpec& r : sc.runs) {
    if (r.name == name) return r;
  }
  throw std::out_of_range(name);
}

struct Prediction {
  Equilibrium eq;
  Vector3 h_r_sim;
  Eigen::VectorXd q_sim;
};

Prediction predict_and_simulate(const std::vector<std::string>& overrides, const std::string& run) {
  const Scenario sc = load_scenario(kPaper, overrides);
  const RunSpec& spec = run_named(sc, run);
  std::unique_ptr<Controller> controller =
      make_configured_controller(sc.controller_setup(), spec.controller);
  const double T = sc.simulation.duration;
  JointReferenceData ref(sc.model);
  EXPECT_EQ(compute_joint_reference(sc.model, sc.reference, ref, T), Status::kOk);
  Prediction p;
  p.eq = solve_equilibrium(sc.plant, *controller, T, ref.q_bar);
  SimulationSetup setup = sc.simulation_setup();
  setup.options.output_step = 0.01;
  const Recording rec = simulate(setup, spec.controller);
  const std::size_t last = rec.rows() - 1;
  const std::size_t c = rec.column("h_r_fx");
  p.h_r_sim = Vector3(rec.at(last, c), rec.at(last, c + 1), rec.at(last, c + 2));
  p.q_sim.resize(6);
  for (int k = 0; k < 6; ++k) p.q_sim[k] = rec.at(last, 1 + static_cast<std::size_t>(k));
  return p;
}

// The variations: the paper; a 2 mm object error; a softer object; stiffer joint gains; and all
// three at once with a 4 mm error shorter than the model (tension).
const std::vector<std::vector<std::string>> kVariations = {
    {},
    {"object.length=0.202"},
    {"object.stiffness=[2.0e4, 5.0e4, 3.0e4]"},
    {"runs.joint_space.kp=[50000, 50000, 40000, 50000, 50000, 40000]",
     "runs.joint_space.kd=[800, 800, 800, 800, 800, 800]"},
    {"object.length=0.196", "object.stiffness=[2.0e4, 5.0e4, 3.0e4]",
     "runs.joint_space.kp=[50000, 50000, 40000, 50000, 50000, 40000]"},
};

TEST(Equilibrium, JointSpaceBiasMatchesALongSimulation) {
  for (const std::vector<std::string>& overrides : kVariations) {
    const Prediction p = predict_and_simulate(overrides, "joint_space");
    const std::string what = overrides.empty() ? "paper" : overrides.front();
    ASSERT_TRUE(p.eq.converged) << what;
    // The Newton residual of (E1): measured ≤ 5.2e-11 N·m (round-off of K_P q ≈ 25000 × 2 rad),
    // in 3–4 iterations. Bound 3e-10 N·m.
    EXPECT_LT(p.eq.residual, 3e-10) << what;
    // A real bias in every variation: measured h_r_fx = −57.6 (paper), −115.2 (2 mm), −17.3
    // (soft), −71.1 (stiff gains), +73.4 N (−4 mm: tension).
    EXPECT_GT(std::abs(p.eq.wrenches.h_r.x()), 5.0) << what;
    // Issue 12: the simulated steady state (4 s, Radau at 1e-8) to 1e-6 relative. Measured
    // |Δh_r| / |h_r| ≤ 9.2e-13 over the variations, |Δq|∞ ≤ 4.4e-16 rad: the joint-space loop
    // has settled to round-off by t = 4 s (its slowest mode on the paper: −50.5 s⁻¹).
    const double rel = (p.h_r_sim - p.eq.wrenches.h_r).norm() / p.eq.wrenches.h_r.norm();
    EXPECT_LT(rel, 1e-6) << what << ": sim " << p.h_r_sim.transpose() << " vs predicted "
                         << p.eq.wrenches.h_r.transpose();
    EXPECT_LT((p.q_sim - p.eq.q).lpNorm<Eigen::Infinity>(), 1e-12) << what;
  }
}

TEST(Equilibrium, ObjectSpaceSchemesPredictTheRecovery) {
  for (const char* run : {"object_space", "object_space_task_spec"}) {
    const Prediction p = predict_and_simulate({}, run);
    ASSERT_TRUE(p.eq.converged) << run;
    // No proportional action on the relative variables: at rest the object is at its rest shape
    // (docs/model.md §9), h_r = 0 up to round-off (measured ≤ 4.7e-11 N).
    EXPECT_LT(p.eq.wrenches.h_r.norm(), 1e-9) << run;
    EXPECT_LT(p.eq.wrenches.h_a.norm(), 1e-9) << run;
    // The simulation approaches it: scheme 3 has settled (|h_r(4 s)| = 1.1e-11 N), scheme 1
    // still decays (4.5e-4 N at 4 s; its slowest mode, test_spectrum.cpp).
    EXPECT_LT(p.h_r_sim.norm(), std::string(run) == "object_space" ? 1e-3 : 5e-11) << run;
  }
}

TEST(Equilibrium, JointSpaceStaticsHold) {
  // K_P (q̄ − q) = J(q)ᵀ h(q) at the solution (docs/model.md §9), from the raw torques: the
  // equilibrium's τ minus gravity is what the object's reaction takes.
  const Scenario sc = load_scenario(kPaper);
  const RunSpec& spec = run_named(sc, "joint_space");
  auto controller = make_configured_controller(sc.controller_setup(), spec.controller);
  JointReferenceData ref(sc.model);
  ASSERT_EQ(compute_joint_reference(sc.model, sc.reference, ref, 4.0), Status::kOk);
  const Equilibrium eq = solve_equilibrium(sc.plant, *controller, 4.0, ref.q_bar);
  auto gravity = make_configured_controller(sc.controller_setup(),
                                            ControllerParams{ControllerType::kGravity, {}, {}});
  Eigen::VectorXd g(6);
  gravity->update(4.0, eq.q, Eigen::VectorXd::Zero(6), g);
  const Eigen::VectorXd expected = 25000.0 * (ref.q_bar - eq.q) + g;
  EXPECT_MATRIX_NEAR(eq.tau, expected, 1e-9);
  // Newton from the reference converges quadratically: measured 3 iterations.
  EXPECT_LE(eq.iterations, 8);
}

}  // namespace
}  // namespace coop
