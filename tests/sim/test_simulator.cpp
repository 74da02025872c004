// Simulator: energy invariants, integrator order, zero-order hold, and failure reporting.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "coop/sim/simulator.hpp"
#include "planar_arm/dynamics.hpp"
#include "support/compare.hpp"
#include "support/fixed_rate_loop.hpp"
#include "support/paper_fixture.hpp"

namespace coop {
namespace {

// The paper's arms and elastic object (compressed 1 mm at q̄(0)) with chosen friction/gravity.
SimulationSetup free_plant(double damping, Vector2 gravity) {
  SimulationSetup s = test::paper_setup();
  for (ChainModel<Planar>& arm : s.plant.arms) {
    for (ChainJoint<Planar>& j : arm.joints) j.damping = damping;
  }
  s.plant.gravity = gravity;
  s.controller.model.gravity = gravity;
  s.options.integrator = IntegratorType::kAdaptive;
  s.options.tolerance = 1e-11;
  s.options.duration = 0.5;
  s.options.output_step = 1e-3;
  // Start with some speed so that the whole chain moves.
  s.q0 = test::paper_q0();
  s.dq0 = test::vec({0.3, -0.2, 0.5, -0.1, 0.4, -0.3});
  return s;
}

const ControllerParams kNone{ControllerType::kNone, {}, {}};

TEST(Simulator, EnergyIsConservedWithoutFrictionGravityOrControl) {
  const SimulationSetup s = free_plant(0.0, Vector2::Zero());
  const Recording rec = simulate(s, kNone);
  const std::vector<double> E = rec.column_values("energy");
  const std::vector<double> fx = rec.column_values("h_r_fx");
  // The object exchanges energy with the arms: its force swings, the total does not.
  EXPECT_GT(*std::max_element(fx.begin(), fx.end()) - *std::min_element(fx.begin(), fx.end()),
            10.0);
  double drift = 0.0;
  for (double e : E) drift = std::max(drift, std::abs(e - E.front()));
  // Tolerance 1e-11 per step over ~1e4 steps; E(0) ≈ 0.5 J.
  EXPECT_LT(drift, 1e-7 * std::abs(E.front()));
}

TEST(Simulator, FrictionDissipatesExactlyTheFrictionPower) {
  const SimulationSetup s = free_plant(1.5, Vector2::Zero());
  const Recording rec = simulate(s, kNone);
  const std::vector<double> E = rec.column_values("energy");
  // dE/dt = −q̇ᵀ D q̇ ≤ 0: non-increasing at every sample.
  for (std::size_t r = 1; r < E.size(); ++r) ASSERT_LE(E[r], E[r - 1] + 1e-12) << r;
  // E(T) − E(0) = −∫ q̇ᵀ D q̇ dt (trapezoid on the 1 ms samples).
  const std::size_t dq0 = rec.column("dq_arm1_1");
  double dissipated = 0.0;
  auto power = [&](std::size_t r) {
    double p = 0.0;
    for (std::size_t j = 0; j < 6; ++j) p += 1.5 * rec.at(r, dq0 + j) * rec.at(r, dq0 + j);
    return p;
  };
  for (std::size_t r = 1; r < rec.rows(); ++r) {
    dissipated += 0.5 * (power(r) + power(r - 1)) * (rec.at(r, 0) - rec.at(r - 1, 0));
  }
  EXPECT_GT(E.front() - E.back(), 0.05 * E.front());
  // The trapezoid rule on 1 ms samples of a signal oscillating at ~100 Hz is good to ~1e-3.
  EXPECT_NEAR(E.front() - E.back(), dissipated, 2e-3 * dissipated);
}

// One free 3R arm swinging under gravity: smooth, non-stiff, no object.
SimulationSetup pendulum(IntegratorType integrator, double step, double tol) {
  SimulationSetup s;
  ArmModel arm = test::paper_arm(0);
  for (Link& l : arm.links) l.damping = 0.0;
  s.plant.arms = {arm};
  s.plant.object.type = ObjectType::kNone;
  s.plant.finalize();
  s.controller.model.arms = {arm};
  s.controller.model.sticks = {Pose<Planar>::identity()};
  s.controller.model.finalize();
  s.options.integrator = integrator;
  s.options.step = step;
  s.options.tolerance = tol;
  s.options.duration = 0.4;
  s.options.output_step = 0.4;
  s.q0 = test::vec({0.3, 0.6, -0.4});
  s.dq0 = test::vec({0.0, 1.0, 0.0});
  return s;
}

Eigen::VectorXd final_state(const Recording& rec) {
  Eigen::VectorXd x(6);
  for (int j = 0; j < 6; ++j) x[j] = rec.at(rec.rows() - 1, static_cast<std::size_t>(1 + j));
  return x;
}

TEST(Simulator, Rk4ConvergesWithFourthOrder) {
  const Eigen::VectorXd ref =
      final_state(simulate(pendulum(IntegratorType::kAdaptive, 1e-4, 1e-13), kNone));
  double previous = 0.0;
  for (double h : {4e-3, 2e-3, 1e-3}) {
    const double err =
        (final_state(simulate(pendulum(IntegratorType::kRk4, h, 0), kNone)) - ref).norm();
    if (previous > 0.0) {
      // Halving h divides the global error by 2⁴ = 16.
      EXPECT_GT(previous / err, 13.0) << "h = " << h;
      EXPECT_LT(previous / err, 19.0) << "h = " << h;
    }
    previous = err;
  }
}

TEST(Simulator, AdaptiveErrorFollowsTheTolerance) {
  const Eigen::VectorXd ref =
      final_state(simulate(pendulum(IntegratorType::kAdaptive, 1e-4, 1e-13), kNone));
  SimulationStats loose_stats, tight_stats;
  const double loose =
      (final_state(simulate(pendulum(IntegratorType::kAdaptive, 1e-4, 1e-6), kNone, &loose_stats)) -
       ref)
          .norm();
  const double tight =
      (final_state(simulate(pendulum(IntegratorType::kAdaptive, 1e-4, 1e-9), kNone, &tight_stats)) -
       ref)
          .norm();
  EXPECT_LT(tight, loose / 30.0);
  EXPECT_LT(loose, 1e-4);
  EXPECT_GT(tight_stats.rhs_evaluations, loose_stats.rhs_evaluations);
  // Dormand–Prince: 6 new evaluations per step (FSAL), plus the first.
  EXPECT_NEAR(static_cast<double>(tight_stats.rhs_evaluations),
              6.0 * static_cast<double>(tight_stats.steps + tight_stats.rejected_steps), 10.0);
}

TEST(Simulator, ZeroOrderHoldHoldsTorqueBetweenSamples) {
  SimulationSetup s = test::paper_setup();
  s.options.duration = 0.05;
  s.options.output_step = 5e-6;
  s.options.control_period = 2e-5;
  const ControllerParams p = test::paper_params(ControllerType::kJointSpace);
  const Recording held = simulate(s, p);
  const std::size_t tau = held.column("tau_arm1_1");
  // Rows 4k … 4k+3 lie in the same sample interval [k T, (k+1) T).
  for (std::size_t r = 0; r + 4 < held.rows(); r += 4) {
    for (std::size_t j = 1; j < 4; ++j) ASSERT_EQ(held.at(r + j, tau), held.at(r, tau)) << r;
  }
  EXPECT_NE(held.at(4, tau), held.at(0, tau));
  // Its convergence to continuous control: ZeroOrderHoldConvergesAtFirstOrderForEveryScheme.
}

// The zero-order hold converges to continuous control at first order in T for every scheme,
// not only scheme 2: schemes 1 and 3 through their stick kinematics and U, on the paper's
// case (halving T from 2e-5 to 1e-5 s halves the largest deviation of h_r_fx over 0.05 s).
// Catches a sampled path that holds something other than τ (a stale Jacobian, the previous
// sample's reference) for the object-space schemes.
TEST(Simulator, ZeroOrderHoldConvergesAtFirstOrderForEveryScheme) {
  for (const ControllerType type : {ControllerType::kObjectSpace, ControllerType::kJointSpace,
                                    ControllerType::kObjectSpaceTaskSpec}) {
    SimulationSetup s = test::paper_setup();
    s.options.duration = 0.05;
    const ControllerParams p = test::paper_params(type);
    const std::vector<double> cont = simulate(s, p).column_values("h_r_fx");
    auto deviation = [&](double period) {
      SimulationSetup c = s;
      c.options.control_period = period;
      const std::vector<double> zoh = simulate(c, p).column_values("h_r_fx");
      double d = 0.0;
      for (std::size_t r = 0; r < cont.size(); ++r) d = std::max(d, std::abs(cont[r] - zoh[r]));
      return d;
    };
    const double d1 = deviation(2e-5);
    const double d2 = deviation(1e-5);
    EXPECT_GT(d1, 1e-6) << to_string(type);  // the hold is seen
    EXPECT_GT(d1 / d2, 1.6) << to_string(type);
    EXPECT_LT(d1 / d2, 2.5) << to_string(type);
    RecordProperty(std::string(to_string(type)) + "_ratio", test::sci(d1 / d2));
  }
}

TEST(Simulator, DivergenceStopsWithTimeSignalAndPartialRecording) {
  SimulationSetup s = test::paper_setup();
  s.options.integrator = IntegratorType::kRk4;
  s.options.step = 1e-3;  // far above the stability limit of the stiff closed loop
  try {
    simulate(s, test::paper_params(ControllerType::kJointSpace));
    FAIL() << "expected a SimulationError";
  } catch (const SimulationError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("diverged at t = "), std::string::npos) << what;
    EXPECT_NE(what.find("dq_arm"), std::string::npos) << what;
    EXPECT_GT(e.time(), 0.0);
    EXPECT_LT(e.time(), 1.0);
    ASSERT_GT(e.partial().rows(), 0u);
    EXPECT_LT(e.partial().rows(), 4001u);
    // Every recorded sample is finite: the CSV ends at the last good sample.
    for (double v : e.partial().values) ASSERT_TRUE(std::isfinite(v));
  }
}

// RecordingContent::kMetrics records the columns the metrics read, with the full recording's
// values bit for bit (the same arithmetic at the same states), and fails with the same message.
// Continuous control, and a zero-order hold: the metrics read the simulator's kinematics at the
// output instant, which a sample's controller update and Radau restart must leave as they are.
TEST(Simulator, MetricsRecordingIsTheFullRecordingsSubset) {
  SimulationSetup s = test::paper_setup();
  s.options.duration = 0.5;
  SimulationSetup sampled = s;
  sampled.options.duration = 0.05;
  sampled.options.control_period = 2e-5;
  for (const auto& [setup, type] :
       {std::pair{s, ControllerType::kObjectSpace}, std::pair{s, ControllerType::kJointSpace},
        std::pair{s, ControllerType::kObjectSpaceTaskSpec},
        std::pair{sampled, ControllerType::kJointSpace}}) {
    const Recording full = simulate(setup, test::paper_params(type));
    SimulationSetup m = setup;
    m.options.recording = RecordingContent::kMetrics;
    const Recording metrics = simulate(m, test::paper_params(type));
    ASSERT_EQ(metrics.columns, recording_columns(s.plant, RecordingContent::kMetrics));
    ASSERT_EQ(metrics.rows(), full.rows());
    for (std::size_t c = 0; c < metrics.columns.size(); ++c) {
      const std::size_t f = full.column(metrics.columns[c]);
      for (std::size_t r = 0; r < full.rows(); ++r) {
        ASSERT_EQ(metrics.at(r, c), full.at(r, f)) << metrics.columns[c] << " row " << r;
      }
    }
    EXPECT_LT(metrics.values.size() * 3, full.values.size() * 2);
  }
  SimulationSetup diverging = s;
  diverging.options.integrator = IntegratorType::kRk4;
  diverging.options.step = 1e-3;
  std::string messages[2];
  for (int k = 0; k < 2; ++k) {
    diverging.options.recording = k == 0 ? RecordingContent::kFull : RecordingContent::kMetrics;
    try {
      simulate(diverging, test::paper_params(ControllerType::kJointSpace));
    } catch (const SimulationError& e) {
      messages[k] = e.what();
    }
  }
  EXPECT_NE(messages[0].find("dq_arm"), std::string::npos) << messages[0];
  EXPECT_EQ(messages[1], messages[0]);
}

TEST(Simulator, AfterAFailureAdvanceReturnsItWithoutIntegratingUntilReset) {
  // Zero-order hold at 1 ms is far beyond the paper's stable period (≈ 3e-5 s): the loop
  // diverges. Asking for more time must not integrate the failed state (Radau would step a NaN
  // state forever) but return the failure at once; reset() starts afresh.
  SimulationSetup setup = test::paper_setup();
  SimulationOptions opt = setup.options;
  opt.control_period = 1e-3;
  auto c = make_configured_controller(setup.controller,
                                      test::paper_params(ControllerType::kObjectSpace));
  Simulator sim(setup.plant, *c, opt);
  const Eigen::VectorXd x0 = initial_state(setup);
  sim.reset(0.0, x0);
  const StepStatus first = sim.advance_to(1.0);
  ASSERT_NE(first, StepStatus::kOk);
  const double t_fail = sim.time();
  const long steps = sim.stats().steps;
  EXPECT_EQ(sim.advance_to(2.0), first);
  EXPECT_EQ(sim.time(), t_fail);
  EXPECT_EQ(sim.stats().steps, steps);
  sim.reset(0.0, x0);
  EXPECT_EQ(sim.advance_to(1e-3), StepStatus::kOk);
}

// The object-space form of the recording (docs/output.md) against the paper's form, on the same
// states: the paper's system under the gravity controller (which ignores the task, so both runs
// integrate the same ODE), once with the task of Eqs. (10)-(14) and once with the same task
// given in object space (object_task_from()). The two recorders compute h_r by different
// formulas (½(h_2s − h_1s) of shifted contact wrenches, and U⁻¹ h_s), and the reference from
// the object trajectory against Eq. (10). (p_o, the mean of the stick tips, is not the paper's
// p_a, the midpoint of the tips: they differ by the object's deformation.)
TEST(Simulator, ObjectSpaceRecordingEqualsThePapersFormOnThePapersRun) {
  SimulationSetup paper = test::paper_setup();
  paper.options.duration = 0.5;
  SimulationSetup object = paper;
  object.controller.task =
      object_task_from(paper.controller.reference.task, paper.controller.model);
  const Eigen::VectorXd x0 = initial_state(paper);  // q̄(0) of the closed form
  object.q0 = x0.head(6);
  object.controller.inversion.seeds = {x0.head(3), x0.segment(3, 3)};
  ASSERT_TRUE(records_task_variables(paper));
  ASSERT_FALSE(records_task_variables(object));
  ControllerParams params;
  params.type = ControllerType::kGravity;
  const Recording a = simulate(paper, params);
  const Recording b = simulate(object, params);
  ASSERT_EQ(a.rows(), b.rows());
  EXPECT_EQ(b.columns, recording_columns(object));
  const std::vector<std::pair<std::string, std::string>> same = {
      {"p_a_ref_x", "p_o_ref_x"}, {"p_a_ref_y", "p_o_ref_y"},   {"h_r_fx", "h_r_fx"},
      {"h_r_fy", "h_r_fy"},       {"h_r_m", "h_r_m"},           {"h_a_fx", "h_a_fx"},
      {"h_a_m", "h_a_m"},         {"h_r_obj_fx", "h_r_obj_fx"}, {"energy", "energy"}};
  double worst = 0.0;
  for (const auto& [ca, cb] : same) {
    const std::size_t ia = a.column(ca);
    const std::size_t ib = b.column(cb);
    double scale = 1.0;
    for (std::size_t r = 0; r < a.rows(); ++r) scale = std::max(scale, std::abs(a.at(r, ia)));
    for (std::size_t r = 0; r < a.rows(); ++r) {
      const double d = std::abs(a.at(r, ia) - b.at(r, ib)) / scale;
      worst = std::max(worst, d);
      ASSERT_LT(d, 1e-13) << ca << " vs " << cb << " at row " << r;
    }
  }
  RecordProperty("worst_relative_difference", test::sci(worst));
  // The tracking error is |p̄ − p_o|; the hands' wrenches sum to h_a (forces; moments move).
  for (std::size_t r = 0; r < b.rows(); r += 50) {
    EXPECT_NEAR(b.at(r, b.column("e_p_o")),
                std::hypot(b.at(r, b.column("p_o_ref_x")) - b.at(r, b.column("p_o_x")),
                           b.at(r, b.column("p_o_ref_y")) - b.at(r, b.column("p_o_y"))),
                1e-15);
    EXPECT_NEAR(b.at(r, b.column("h_arm1_fx")) + b.at(r, b.column("h_arm2_fx")),
                b.at(r, b.column("h_a_fx")), 1e-9);
  }
}

// A rigid plate held by the paper's arms: the object's state is recorded (pose and twist), and
// the recorded wrenches obey the plate's balance: Σ hand forces = m v̇ − m g in the world, so at
// rest (settled) h_a = −m g.
TEST(Simulator, SimulateRecordsARigidObjectsStateAndItsBalance) {
  SimulationSetup setup = test::paper_setup();
  RigidObjectModel& body = setup.plant.rigid_object;
  setup.plant.object.type = ObjectType::kRigid;
  body.inertia.mass = 2.0;
  body.inertia.I_c(0, 0) = 0.01;
  body.grasps = {planar_pose(-0.1, 0.0, 0.0), planar_pose(0.1, 0.0, kPi)};
  body.grasp_stiffness << 1e5, 1e5, 1e3;
  body.grasp_damping << 200.0, 200.0, 2.0;
  setup.plant.sticks.clear();
  setup.plant.finalize();
  setup.options.duration = 3.0;
  const Recording rec = simulate(setup, test::paper_params(ControllerType::kJointSpace));
  const int nq = setup.plant.nq();
  // scheme 2 appends its joint reference q̄(t)
  std::vector<std::string> expected = recording_columns(setup);
  for (const ChainModel<Planar>& arm : setup.plant.arms) {
    for (int k = 1; k <= arm.nq(); ++k) {
      expected.push_back("qbar_" + arm.name + "_" + std::to_string(k));
    }
  }
  ASSERT_EQ(rec.columns, expected);
  EXPECT_EQ(rec.columns[static_cast<std::size_t>(1 + 3 * nq)], "p_o_x");
  EXPECT_EQ(rec.columns[static_cast<std::size_t>(1 + 3 * nq + 3)], "v_o_x");
  // At t = 0 the body sits where the hands hold it, at rest: the grasp springs are relaxed.
  EXPECT_LT(std::abs(rec.at(0, rec.column("h_arm1_fx"))), 1e-9);
  EXPECT_EQ(rec.at(0, rec.column("v_o_x")), 0.0);
  const std::size_t last = rec.rows() - 1;
  const double weight = body.inertia.mass * 9.81;
  EXPECT_NEAR(rec.at(last, rec.column("h_a_fx")), 0.0,
              1e-10 * weight);  // measured 5e-13 (the issue asks 1e-6)
  EXPECT_NEAR(rec.at(last, rec.column("h_a_fy")), weight,
              1e-10 * weight);  // measured 5e-13 (the issue asks 1e-6)
  EXPECT_NEAR(rec.at(last, rec.column("h_arm1_fy")) + rec.at(last, rec.column("h_arm2_fy")), weight,
              1e-10 * weight);  // measured 5e-13 (the issue asks 1e-6)
  RecordProperty("settled_balance_error",
                 test::sci(std::abs(rec.at(last, rec.column("h_a_fy")) - weight) / weight));
}

// A controller that clamps another's torques at ±limit: the independent form of the plant's
// torque saturation (SimulationOptions::torque_limits).
class ClampedController final : public Controller {
 public:
  ClampedController(std::unique_ptr<Controller> inner, double limit)
      : inner_(std::move(inner)), limit_(limit) {}
  void configure(const ControllerSetup& setup, const ControllerParams& params) override {
    inner_->configure(setup, params);
  }
  Status update(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                const Eigen::Ref<const Eigen::VectorXd>& dq,
                Eigen::Ref<Eigen::VectorXd> tau) noexcept override {
    const Status s = inner_->update(t, q, dq, tau);
    tau = tau.cwiseMax(-limit_).cwiseMin(limit_);
    return s;
  }
  ControllerType type() const override { return inner_->type(); }

 private:
  std::unique_ptr<Controller> inner_;
  double limit_;
};

// Torque saturation at the joints' effort limits equals clamping inside the controller, for
// continuous and sampled control, and the saturated instants are counted.
TEST(Simulator, TorqueLimitsClampTheAppliedTorqueAsAClampingControllerWould) {
  constexpr double kLimit = 30.0;  // N m: scheme 2 demands up to 49 N m in the first 0.2 s
  for (const double period : {0.0, 1e-5}) {
    SimulationSetup setup = test::paper_setup();
    for (ChainModel<Planar>& arm : setup.plant.arms) {
      for (ChainJoint<Planar>& j : arm.joints) j.limits.effort = kLimit;
    }
    SimulationOptions limited = setup.options;
    limited.control_period = period;
    limited.torque_limits = true;
    SimulationOptions free = limited;
    free.torque_limits = false;
    const ControllerParams params = test::paper_params(ControllerType::kJointSpace);
    auto c = make_configured_controller(setup.controller, params);
    ClampedController clamped(make_configured_controller(setup.controller, params), kLimit);
    Simulator a(setup.plant, *c, limited);
    Simulator b(setup.plant, clamped, free);
    const Eigen::VectorXd x0 = initial_state(setup);
    a.reset(0.0, x0);
    b.reset(0.0, x0);
    for (int k = 1; k <= 20; ++k) {
      ASSERT_EQ(a.advance_to(0.01 * k), StepStatus::kOk);
      ASSERT_EQ(b.advance_to(0.01 * k), StepStatus::kOk);
      ASSERT_EQ(a.state(), b.state()) << "period " << period << " t " << a.time();
      EXPECT_LE(a.torque().cwiseAbs().maxCoeff(), kLimit);
    }
    int saturated = 0;
    for (const TorqueSaturation& z : a.torque_saturation()) {
      if (z.instants == 0) continue;
      ++saturated;
      EXPECT_GT(z.peak_ratio, 1.0);
      EXPECT_GE(z.first_time, 0.0);
    }
    EXPECT_GT(saturated, 0) << "period " << period;
    // Without the limit the same run demands more: the clamp changed the motion.
    Simulator unclamped(setup.plant, *c, free);
    unclamped.reset(0.0, x0);
    ASSERT_EQ(unclamped.advance_to(0.2), StepStatus::kOk);
    EXPECT_GT((unclamped.state() - a.state()).norm(), 1e-6);
  }
}

// With continuous control the demand is counted at every accepted step, not at the output
// instants: RK4 at 1e-4 s with a 0.1 s output step sees scheme 2's saturation of the first
// 0.2 s (an output-instant count gives at most 2 instants, at 0.1 and 0.2 s, and no first time
// before 0.1 s). Catches counting at the output instants only.
TEST(Simulator, ContinuousControlCountsSaturationAtEveryAcceptedStep) {
  constexpr double kLimit = 30.0;
  SimulationSetup setup = test::paper_setup();
  for (ChainModel<Planar>& arm : setup.plant.arms) {
    for (ChainJoint<Planar>& j : arm.joints) j.limits.effort = kLimit;
  }
  setup.options.torque_limits = true;
  setup.options.integrator = IntegratorType::kRk4;
  setup.options.step = 1e-4;
  setup.options.output_step = 0.1;
  setup.options.duration = 0.3;
  SimulationStats stats;
  simulate(setup, test::paper_params(ControllerType::kJointSpace), &stats);
  long most = 0;
  double first = 1.0;
  for (const TorqueSaturation& z : stats.torque_saturation) {
    most = std::max(most, z.instants);
    if (z.instants > 0) first = std::min(first, z.first_time);
  }
  EXPECT_GT(most, 10);
  EXPECT_LT(first, 0.05);
}

// Divergence is caught at the accepted step where it happens, not at the next output instant:
// RK4 at 1e-3 s (unstable) with a 1 s output step stops within the first output interval with
// a finite |q̇| beyond max_joint_speed, never with a NaN found at t = 1 s. Catches a check at
// the output instants only.
TEST(Simulator, DivergenceIsCaughtAtTheStepNotAtTheOutput) {
  SimulationSetup s = test::paper_setup();
  s.options.integrator = IntegratorType::kRk4;
  s.options.step = 1e-3;
  s.options.output_step = 1.0;
  try {
    simulate(s, test::paper_params(ControllerType::kJointSpace));
    FAIL() << "expected a SimulationError";
  } catch (const SimulationError& e) {
    const std::string what = e.what();
    EXPECT_LT(e.time(), 1.0) << what;
    EXPECT_NE(what.find("exceeds max_joint_speed"), std::string::npos) << what;
    EXPECT_EQ(what.find("nan"), std::string::npos) << what;
  }
}

TEST(Simulator, ContactForceBeyondTheBoundIsDivergence) {
  SimulationSetup s = test::paper_setup();
  s.options.max_force = 150.0;
  s.plant.object.length = 0.2025;  // 2.5 mm of compression: 250 N at the start
  try {
    simulate(s, test::paper_params(ControllerType::kObjectSpace));
    FAIL() << "expected a SimulationError";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("contact force |f| = "), std::string::npos) << e.what();
    // Checked at every accepted step (rk4, adaptive) or output instant (radau): by the first 1 ms.
    EXPECT_LE(e.time(), 1e-3);
    EXPECT_EQ(e.partial().rows(), 1u);  // only t = 0 was recorded
  }
}

TEST(Simulator, RecordsHowCloseTheArmsCameToASingularity) {
  SimulationSetup s = test::paper_setup();
  s.options.duration = 0.1;
  const Recording rec = simulate(s, test::paper_params(ControllerType::kJointSpace));
  // σ_min of the 6 × 6 task Jacobian along the paper's path: well away from singular.
  EXPECT_GT(rec.min_task_singular_value, 0.01);
  EXPECT_LT(rec.min_task_singular_value, 1.0);
}

TEST(Simulator, SingularStartIsDampedAndReported) {
  // p_a(0) = (0.3, 0.7): both wrists at |w| = ℓ₁ + ℓ₂, both arms stretched (σ_min = 0).
  SimulationSetup s = test::paper_setup();
  s.controller.reference.task.absolute_position.start = Vector2(0.3, 0.7);
  s.controller.reference.task.absolute_position.goal = Vector2(0.3, 0.6);
  s.options.duration = 1.0;
  const Recording rec = simulate(s, test::paper_params(ControllerType::kJointSpace));
  EXPECT_LT(rec.min_task_singular_value, 1e-6);
  for (double v : rec.values) ASSERT_TRUE(std::isfinite(v));
  // Damped least squares keeps q̄̇ bounded: joint speeds stay physical. Largest |q̇| over all six
  // joints and all samples (an undamped J⁻¹ would be infinite at the stretched start).
  double worst = 0.0;
  std::string worst_column;
  for (const ArmModel& arm : to_arm_models(s.plant.arms)) {
    for (int k = 1; k <= arm.nq(); ++k) {
      const std::string c = "dq_" + arm.name + "_" + std::to_string(k);
      for (double v : rec.column_values(c)) {
        if (std::abs(v) > worst) {
          worst = std::abs(v);
          worst_column = c;
        }
      }
    }
  }
  // Measured 0.89 rad/s (dq_arm1_2): 2 rad/s leaves a margin of ~2 for other platforms' round-off
  // and still fails for an undamped inversion, whose q̄̇ grows without bound at the start.
  EXPECT_LT(worst, 2.0) << worst_column;
  EXPECT_GT(worst, 0.1);  // the arms do move: the bound is not met by a run that stands still
}

// Radau at an unreachable tolerance: its error control shrinks the step below min_step. The
// initial step (1e-3 s) lies above min_step, so the underflow comes from rejected steps, not from
// a first step that is already too small.
TEST(Simulator, RadauStepUnderflowIsReportedNotLooped) {
  SimulationSetup s = test::paper_setup();
  ASSERT_EQ(s.options.integrator, IntegratorType::kRadau);
  s.options.tolerance = 1e-14;
  s.options.step = 1e-3;
  s.options.min_step = 1e-4;
  SimulationStats stats;
  try {
    simulate(s, test::paper_params(ControllerType::kObjectSpace), &stats);
    FAIL() << "expected a SimulationError";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot meet tolerance"), std::string::npos) << e.what();
    EXPECT_LT(e.time(), s.options.duration);
  }
  EXPECT_GT(stats.jacobians, 0);  // it was Radau that gave up
  EXPECT_GT(stats.rejected_steps, 0);
}

// Dormand–Prince (IntegratorType::kAdaptive) on the stiff closed loop with min_step = 5e-5 s, just
// above its stability limit (step ≈ 4e-5 s on the paper's case, docs/scenario.md). From a 1 µs
// initial step the error control lengthens the step until it reaches the limit; there a step fails
// the error test, the proposed shorter step lies below min_step, and the run must stop with
// StepStatus::kStepTooSmall, not loop or diverge. Measured: 18 accepted steps, then the underflow
// at t = 3.1e-4 s. The same run with the default min_step (1e-12) integrates.
TEST(Simulator, AdaptiveStepUnderflowIsReportedNotLooped) {
  const SimulationSetup setup = test::paper_setup();
  SimulationOptions opt = setup.options;
  opt.integrator = IntegratorType::kAdaptive;
  opt.step = 1e-6;
  opt.min_step = 5e-5;
  auto c = make_configured_controller(setup.controller,
                                      test::paper_params(ControllerType::kObjectSpace));
  Simulator sim(setup.plant, *c, opt);
  sim.reset(0.0, initial_state(setup));
  StepStatus status = StepStatus::kOk;
  for (int k = 1; k <= 100 && status == StepStatus::kOk; ++k) status = sim.advance_to(1e-3 * k);
  EXPECT_EQ(status, StepStatus::kStepTooSmall);
  // It integrated before it gave up, inside the first output interval.
  EXPECT_GT(sim.time(), 0.0);
  EXPECT_LT(sim.time(), 1e-3);
  EXPECT_GT(sim.stats().steps, 0);
  EXPECT_GT(sim.stats().rejected_steps, 0);
  EXPECT_EQ(sim.stats().jacobians, 0);  // Dormand–Prince, not Radau
  for (Eigen::Index i = 0; i < sim.state().size(); ++i) ASSERT_TRUE(std::isfinite(sim.state()[i]));

  // Through simulate(): the documented message, with the time of the underflow.
  SimulationSetup s = setup;
  s.options = opt;
  try {
    simulate(s, test::paper_params(ControllerType::kObjectSpace));
    FAIL() << "expected a SimulationError";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot meet tolerance"), std::string::npos) << e.what();
    EXPECT_DOUBLE_EQ(e.time(), sim.time());
    EXPECT_EQ(e.partial().rows(), 1u);  // only t = 0 was recorded
  }
  // Control: the same run with the default min_step integrates the whole 0.1 s (so the failure
  // above is the underflow path, not some other fault of the setup).
  opt.min_step = 1e-12;
  Simulator ok_sim(setup.plant, *c, opt);
  ok_sim.reset(0.0, initial_state(setup));
  EXPECT_EQ(ok_sim.advance_to(0.1), StepStatus::kOk);
}

// A controller that records the instants at which it is sampled (zero-order hold).
class SampleTimeRecorder final : public Controller {
 public:
  void configure(const ControllerSetup&, const ControllerParams&) override {}
  Status update(double t, const Eigen::Ref<const Eigen::VectorXd>&,
                const Eigen::Ref<const Eigen::VectorXd>&,
                Eigen::Ref<Eigen::VectorXd> tau) noexcept override {
    if (count < static_cast<int>(times.size())) times[static_cast<std::size_t>(count)] = t;
    ++count;
    tau.setZero();
    return Status::kOk;
  }
  ControllerType type() const override { return ControllerType::kNone; }
  std::array<double, 64> times{};
  int count = 0;
};

// Sampled control started at t0 ≠ 0: samples at t_k = t0 + kT (Simulator::reset() samples at t0,
// advance_to() holds each sample for one period), whatever the integrator and however the caller
// slices advance_to(). Before the fix, samples after the second fell on the grid kT from 0.
TEST(Simulator, SampledControlAfterResetAtNonzeroTimeSamplesAtStartPlusMultiplesOfPeriod) {
  const SimulationSetup setup = test::paper_setup();
  const double t0 = 0.3e-3, T = 1e-3;
  for (IntegratorType integrator :
       {IntegratorType::kRadau, IntegratorType::kRk4, IntegratorType::kAdaptive}) {
    SimulationOptions opt = setup.options;
    opt.integrator = integrator;
    opt.control_period = T;
    SampleTimeRecorder c;
    Simulator sim(setup.plant, c, opt);
    sim.reset(t0, initial_state(setup));
    // Output instants on a 1 ms grid from 0, not aligned with the samples.
    for (int k = 1; k <= 6; ++k) ASSERT_EQ(sim.advance_to(1e-3 * k), StepStatus::kOk);
    // Samples at t0, t0 + T, …, t0 + 5T = 5.3 ms ≤ 6 ms.
    ASSERT_EQ(c.count, 6) << static_cast<int>(integrator);
    for (int k = 0; k < 6; ++k) {
      // The sample instant is computed as t0 + kT; 1e-15 s is a few ulps of 6e-3 s.
      EXPECT_NEAR(c.times[static_cast<std::size_t>(k)], t0 + k * T, 1e-15)
          << "sample " << k << ", integrator " << static_cast<int>(integrator);
    }
  }
}

}  // namespace
}  // namespace coop

namespace coop {
namespace {

// The planar simulator under the same fixed-rate loop: the paper's system at a 2e-5 s zero-order
// hold (below its stable period, ≈ 3e-5 s), advance_to(t) with t += 1e-4 by repeated addition.
// Every call succeeds and ends at the time asked, for every integrator (the spatial counterpart
// in test_simulator_spatial.cpp).
TEST(Simulator, AFixedRateLoopWithEndsJustPastTheSamplesRunsToTheEnd) {
  const SimulationSetup setup = test::paper_setup();
  auto c =
      make_configured_controller(setup.controller, test::paper_params(ControllerType::kJointSpace));
  for (const IntegratorType integrator :
       {IntegratorType::kRadau, IntegratorType::kAdaptive, IntegratorType::kRk4}) {
    SimulationOptions opt = setup.options;
    opt.duration = 0.05;
    opt.control_period = 2e-5;
    opt.integrator = integrator;
    opt.step = 1e-5;
    Simulator sim(setup.plant, *c, opt);
    sim.reset(0.0, initial_state(setup));
    EXPECT_GE(test::run_fixed_rate_loop(sim, 0.0, 1e-4, 200, 2e-5), 5)
        << "integrator " << static_cast<int>(integrator);
  }
}

}  // namespace
}  // namespace coop
