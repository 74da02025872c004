// SpatialSimulator (include/coop/sim/simulator.hpp) on a state with the rigid object's own
// coordinates (docs/model.md §3.2): energy under Radau; a box held at rest by two Pandas, whose
// contact wrenches carry its weight and equal the static solution's; the weight feed-forward
// (docs/model.md §6.2).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "coop/cooperative/object_variables.hpp"
#include "coop/io/scenario.hpp"
#include "coop/sim/simulator.hpp"
#include "support/compare.hpp"
#include "support/fixed_rate_loop.hpp"
#include "support/spatial_fixture.hpp"
#include "support/static_equilibrium.hpp"

namespace coop {
namespace {

using test::box_at_rest;
using test::holding_setup;

TEST(SpatialSimulator, PassiveArmsAndBoxConserveEnergyUnderRadau) {
  // Controller none, no joint friction, undamped grasps, gravity on: the box falls into the
  // grasp springs and the arms swing, for 2 s. Radau (tolerance 1e-8) keeps the energy to 1e-7
  // of its kinetic + elastic scale at every 10 ms, the bound of the issue.
  const test::PandasHoldingBox p = test::passive_pandas_holding_rigid_box(2e3, 60.0);
  SpatialControllerSetup setup = holding_setup(p);
  auto controller = make_configured_controller(setup, {ControllerType::kNone, {}, {}});
  SimulationOptions opt;
  opt.duration = 2.0;
  SpatialSimulator sim(p.model, *controller, opt);
  Eigen::VectorXd x0 = box_at_rest(p);
  x0.segment(p.model.nq(), 3) << 0.4, -0.3, 0.2;  // and some joint speed
  sim.reset(0.0, x0);
  SpatialSystemData d(p.model);
  const double E0 = plant_energy(p.model, d, x0, true);
  double drift = 0.0, scale = 0.0, lowest = x0[p.model.object_state_offset() + 2];
  for (int k = 1; k <= 200; ++k) {
    ASSERT_EQ(sim.advance_to(0.01 * k), StepStatus::kOk) << "t = " << 0.01 * k;
    drift = std::max(drift, std::abs(plant_energy(p.model, d, sim.state(), true) - E0));
    scale = std::max(scale, plant_energy(p.model, d, sim.state(), false));
    lowest = std::min(lowest, sim.state()[p.model.object_state_offset() + 2]);
  }
  RecordProperty("drift_relative", test::sci(drift / scale));
  EXPECT_LT(drift, 1e-7 * scale) << drift << " J of " << scale << " J";
  // the box did move under its weight: it sank into the grasps
  EXPECT_LT(lowest, x0[p.model.object_state_offset() + 2] - 1e-3);
  // the quaternion stayed a unit quaternion to the integrator's accuracy (measured 1.9e-10)
  RecordProperty(
      "quaternion_norm_drift",
      test::sci(std::abs(sim.state().segment<4>(p.model.object_state_offset() + 3).norm() - 1.0)));
  EXPECT_NEAR(sim.state().segment<4>(p.model.object_state_offset() + 3).norm(), 1.0, 1e-8);
}

// x(5 s) of the Pandas holding the box at X_o under a scheme, from rest at X_o (Radau).
Eigen::VectorXd held_for_5_s(const test::PandasHoldingBox& p, const ControllerParams& params) {
  auto controller = make_configured_controller(holding_setup(p), params);
  SimulationOptions opt;
  opt.duration = 5.0;
  SpatialSimulator sim(p.model, *controller, opt);
  sim.reset(0.0, box_at_rest(p));
  EXPECT_EQ(sim.advance_to(5.0), StepStatus::kOk) << to_string(params.type);
  return sim.state();
}

// Σ_i h_i moved to the box's centre of mass, plus its weight: zero when the box is at rest.
Spatial::Motion wrench_balance(const test::PandasHoldingBox& p, SpatialSystemData& d,
                               const Eigen::VectorXd& x) {
  plant_kinematics(p.model, d, x);
  const Inertia<Spatial>& I = p.model.rigid_object.inertia;
  const Spatial::Vector c_W = d.X_WO.act(I.com);
  Spatial::Motion sum;
  sum << I.mass * p.model.gravity, Spatial::Vector::Zero();
  for (int i = 0; i < 2; ++i) {
    const Spatial::Motion& h = d.hand_wrenches[static_cast<std::size_t>(i)];
    sum += shift_wrench<Spatial>(h, c_W - d.arms[static_cast<std::size_t>(i)].X_W_tip.p);
  }
  return sum;
}

TEST(SpatialSimulator, ABoxHeldAtRestByTwoArmsHangsOnTheirContactWrenches) {
  // Scheme 2 holds X_o (no weight feed-forward); the box settles lower, the arms give way
  // until their PD torques carry it (it sags 22 mm). After 5 s, the hands' wrenches moved to
  // the centre of mass balance the weight (29.4 N) to 1.8e-14 of it, the moments to 4.2e-13
  // N·m (bounds 1e-9 of the weight and of its moment over 0.1 m; the issue asks 1e-6). The
  // sum is the body's Newton–Euler residual about its centre of mass: a hand wrench moved to
  // the wrong point, or gravity acting at the object origin, leave a moment.
  const test::PandasHoldingBox p = test::passive_pandas_holding_rigid_box(2e3, 60.0, 50.0, 2.0);
  const Eigen::VectorXd x = held_for_5_s(p, test::spatial_joint_space_params());
  SpatialSystemData d(p.model);
  const Spatial::Motion balance = wrench_balance(p, d, x);
  const double weight = p.model.rigid_object.inertia.mass * 9.81;
  RecordProperty("force_residual_relative", test::sci(balance.head<3>().norm() / weight));
  RecordProperty("moment_residual", test::sci(balance.tail<3>().norm()));
  RecordProperty("sag_m", test::sci(p.X_o.p.z() - d.X_WO.p.z()));
  EXPECT_LT(balance.head<3>().norm(), 1e-9 * weight);
  EXPECT_LT(balance.tail<3>().norm(), 1e-9 * weight * 0.1);
  // the grasps carry it: each hand pushes up
  for (const Spatial::Motion& h : d.hand_wrenches) EXPECT_GT(h[2], 0.2 * weight);
}

// |x̄_a − x_a| at the stick tips (position [m], angle [rad]) after 5 s of holding the box at X_o,
// with or without the weight feed-forward.
std::pair<double, double> held_absolute_error(const test::PandasHoldingBox& p,
                                              ControllerParams params, bool feedforward) {
  params.weight_feedforward = feedforward;
  const Eigen::VectorXd x = held_for_5_s(p, params);
  SpatialSystemData d(p.model);
  compute_stick_kinematics(p.model, d, x.head(p.model.nq()));
  const Spatial::Motion e = pose_difference(absolute_pose<Spatial>(d.X_s), p.X_o);
  return {e.head<3>().norm(), e.tail<3>().norm()};
}

TEST(SpatialSimulator, WeightFeedForwardRemovesTheSagOfTheHeldBoxUnderScheme1) {
  // docs/model.md §6.2. Without it, scheme 1 carries the 29.4 N box through its absolute PD
  // error: the stick tips sag by weight / k_p,a = 29.4 / 3000 = 9.8 mm (measured 9.81 mm). With
  // it, and the mass modelled exactly, 0.18 µm is left (bound 1e-4 of the sag): a feed-forward of
  // the wrong sign doubles the sag, one that misses U's share halves it.
  const test::PandasHoldingBox p = test::passive_pandas_holding_rigid_box(2e3, 60.0, 50.0, 2.0);
  const auto [off_p, off_r] = held_absolute_error(p, test::spatial_object_space_params(), false);
  const auto [on_p, on_r] = held_absolute_error(p, test::spatial_object_space_params(), true);
  RecordProperty("position_error_without", test::sci(off_p));
  RecordProperty("position_error_with", test::sci(on_p));
  RecordProperty("angle_error_without", test::sci(off_r));
  RecordProperty("angle_error_with", test::sci(on_r));
  EXPECT_NEAR(off_p, 29.43 / 3000.0, 0.05 * 29.43 / 3000.0);
  EXPECT_LT(on_p, 1e-4 * off_p);
  EXPECT_LT(on_r, 1e-2 * off_r);
  // Schemes 2 and 3 close the loop on joint errors: the feed-forward's share (U's, no internal
  // wrench) differs from the share the grasp springs impose, and the arms' joint stiffness
  // meets the difference. Recorded, not bounded: 0.27 → 13.8 mm (scheme 2), 9.3 → 0.63 mm
  // (scheme 3) in this fixture.
  for (const ControllerParams& params :
       {test::spatial_joint_space_params(), test::spatial_task_spec_params()}) {
    const std::string name(to_string(params.type));
    RecordProperty(name + "_position_error_without",
                   test::sci(held_absolute_error(p, params, false).first));
    RecordProperty(name + "_position_error_with",
                   test::sci(held_absolute_error(p, params, true).first));
  }
}

TEST(SpatialSimulator, WeightFeedForwardIsTheWeightSharedByTheSticks) {
  // τ_on − τ_off = Σ_i J_isᵀ ½ (−m g, −(R_a c) × m g) for two arms whose stick tips coincide
  // (U shares h_a equally and there is no internal part), independently of the scheme.
  const test::PandasHoldingBox p = test::passive_pandas_holding_rigid_box(2e3, 60.0);
  SpatialSystemData d(p.model);
  compute_stick_kinematics(p.model, d, p.q_nominal);
  const Inertia<Spatial>& I = p.model.rigid_object.inertia;
  const Eigen::Vector3d w = I.mass * p.model.gravity;
  Spatial::Motion half;
  half << -0.5 * w, -0.5 * (d.X_s[0].R * I.com).cross(w);
  Eigen::VectorXd expected(14);
  for (int i = 0; i < 2; ++i) {
    expected.segment(7 * i, 7) = d.J_s[static_cast<std::size_t>(i)].transpose() * half;
  }
  const Eigen::VectorXd dq = Eigen::VectorXd::Zero(14);
  for (ControllerParams params :
       {test::spatial_object_space_params(), test::spatial_joint_space_params(),
        test::spatial_task_spec_params()}) {
    Eigen::VectorXd tau_off(14), tau_on(14);
    auto off = make_configured_controller(holding_setup(p), params);
    params.weight_feedforward = true;
    auto on = make_configured_controller(holding_setup(p), params);
    ASSERT_EQ(off->update(0.3, p.q_nominal, dq, tau_off), Status::kOk);
    ASSERT_EQ(on->update(0.3, p.q_nominal, dq, tau_on), Status::kOk);
    EXPECT_MATRIX_NEAR(tau_on - tau_off, expected, 1e-12 * expected.norm())
        << to_string(params.type);
  }
}

TEST(SpatialSimulator, WeightFeedForwardNeedsTheObjectsMass) {
  SpatialControllerSetup setup = test::two_pandas_setup();  // no object in the model
  ControllerParams params = test::spatial_object_space_params();
  params.weight_feedforward = true;
  try {
    make_configured_controller(setup, params);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("weight_feedforward needs the object's mass"),
              std::string::npos);
  }
}

// The static solution of the Pandas holding the box under a controller
// (support/static_equilibrium.hpp), from the nominal posture with the box at X_o.
Eigen::VectorXd static_solution(const test::PandasHoldingBox& p, const ControllerParams& params) {
  auto controller = make_configured_controller(holding_setup(p), params);
  return test::static_equilibrium(p.model, *controller, 5.0, test::box_at_rest(p));
}

TEST(SpatialSimulator, TheSettledHoldIsTheStaticSolution) {
  // Scheme 2 holding the box: the hands' wrenches after 5 s of simulation equal those of the
  // static solution to 5.8e-14 relative (bound 1e-9; the issue asks 1e-6). Both use the plant,
  // so this checks the simulator: one that settles elsewhere (the state layout mixed up, the
  // controller fed the object's state as joint rates) fails. The plant's own tests are in
  // tests/sim/test_plant.cpp.
  const test::PandasHoldingBox p = test::passive_pandas_holding_rigid_box(2e3, 60.0, 50.0, 2.0);
  const ControllerParams params = test::spatial_joint_space_params();
  const Eigen::VectorXd x_sim = held_for_5_s(p, params);
  const Eigen::VectorXd x_static = static_solution(p, params);
  SpatialSystemData ds(p.model), dn(p.model);
  plant_kinematics(p.model, ds, x_sim);
  plant_kinematics(p.model, dn, x_static);
  double worst = 0.0;
  for (int i = 0; i < 2; ++i) {
    const Spatial::Motion& a = ds.hand_wrenches[static_cast<std::size_t>(i)];
    const Spatial::Motion& b = dn.hand_wrenches[static_cast<std::size_t>(i)];
    worst = std::max(worst, (a - b).norm() / b.norm());
    EXPECT_MATRIX_NEAR(a, b, 1e-9 * b.norm()) << "hand " << i + 1;
  }
  RecordProperty("hand_wrench_relative_difference", test::sci(worst));
  RecordProperty("joint_difference", test::sci((x_sim.head(14) - x_static.head(14)).norm()));
}

}  // namespace
}  // namespace coop

namespace coop {
namespace {

// A fixed-rate loop around the simulator (issue 32): a 1 kHz zero-order hold driven by
// advance_to(t) with t built by repeated addition, t += 0.01 from 0.2, whose ends fall a few ulps
// past the samples (0.2 + 0.01 = 0.21000000000000002 > 21 · 1e-3). Every call succeeds and ends at
// the time asked, for every integrator. Catches an end a few ulps past a sample handed to the
// integrator as a step of 1e-17 s (Radau: "step below min_step", then kStepTooSmall forever).
TEST(SpatialSimulator, AFixedRateLoopWithEndsJustPastTheSamplesRunsToTheEnd) {
  const Scenario sc = load_scenario(std::string(COOP_SOURCE_DIR) + "/scenarios/dual_arm_box.yaml");
  const SpatialSimulationSetup setup = sc.spatial_simulation_setup();
  ASSERT_EQ(sc.runs[1].name, "joint_space");
  auto controller = make_configured_controller(setup.controller, sc.runs[1].controller);
  for (const IntegratorType integrator :
       {IntegratorType::kRadau, IntegratorType::kAdaptive, IntegratorType::kRk4}) {
    SimulationOptions opt = setup.options;
    opt.duration = 0.5;
    opt.control_period = 1e-3;
    opt.integrator = integrator;
    opt.step = 1e-4;
    SpatialSimulator sim(setup.plant, *controller, opt);
    sim.reset(0.0, initial_state(setup));
    ASSERT_EQ(sim.advance_to(0.2), StepStatus::kOk) << static_cast<int>(integrator);
    // the loop does hit the case: ends strictly past the sample they round to
    EXPECT_GE(test::run_fixed_rate_loop(sim, 0.2, 0.01, 30, 1e-3), 5)
        << "integrator " << static_cast<int>(integrator);
  }
}

}  // namespace
}  // namespace coop
