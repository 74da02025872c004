// The plant's joint stops (docs/model.md §2.1, include/coop/sim/plant.hpp): the Hunt–Crossley
// torque against hand values, energy conserved without damping and never gained with it, the
// static penetration under gravity, and the simulator's counters of position and velocity
// excursions (include/coop/sim/simulator.hpp).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/sim/plant.hpp"
#include "coop/sim/simulator.hpp"
#include "support/paper_fixture.hpp"

namespace coop {
namespace {

constexpr double kG = 9.81;

// One link of the paper's arm 1 (ℓ = 0.4 m, ℓ_c = 0.2 m, m = 15 kg, I = 0.228 kg·m²) as a
// pendulum about z, without friction, q = 0 horizontal along x, gravity −y; a stop at
// q = lower (below the horizontal) and none above.
SystemModel pendulum(double lower, double k, double c) {
  ArmModel arm;
  arm.name = "p";
  arm.links = {{0.4, 0.2, 15.0, 0.228, 0.0}};
  SystemModel m;
  m.arms = {to_chain(arm)};
  m.arms[0].joints[0].limits.lower = lower;
  m.arms[0].joints[0].limits.upper = std::numeric_limits<double>::infinity();
  m.arms[0].joints[0].limits.velocity = 1.5;
  m.object.type = ObjectType::kNone;
  m.gravity = Vector2(0.0, -kG);
  m.joint_stops = {true, k, c};
  m.finalize();
  return m;
}

// Classical RK4 on the plant with τ = 0: x(t + h).
Eigen::VectorXd rk4_step(const SystemModel& m, SystemData& d, const Eigen::VectorXd& x, double h) {
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(1);
  Eigen::VectorXd k1(2), k2(2), k3(2), k4(2);
  plant_derivative(m, d, x, tau, k1);
  plant_derivative(m, d, Eigen::VectorXd(x + 0.5 * h * k1), tau, k2);
  plant_derivative(m, d, Eigen::VectorXd(x + 0.5 * h * k2), tau, k3);
  plant_derivative(m, d, Eigen::VectorXd(x + h * k3), tau, k4);
  return x + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

// ½ I_O q̇² + m g ℓ_c sin q + ½ k δ², written out (I_O = I + m ℓ_c²), independent of
// plant_energy().
double pendulum_energy(double lower, double k, const Eigen::VectorXd& x) {
  const double I_O = 0.228 + 15.0 * 0.2 * 0.2;
  const double delta = std::max(0.0, lower - x[0]);
  return 0.5 * I_O * x[1] * x[1] + 15.0 * kG * 0.2 * std::sin(x[0]) + 0.5 * k * delta * delta;
}

// Hand values of τ_stop = ∓max(0, k δ (1 + c δ̇)) on a two-joint chain, one joint at each limit.
// Catches a sign of the push, the rate's sign in δ̇ (upper: δ̇ = q̇, lower: δ̇ = −q̇), a stop
// that pulls (no max) and a stop on when disabled.
TEST(JointStops, TorqueIsTheUnilateralHuntCrossleyLaw) {
  ArmModel arm;
  arm.links = {{0.3, 0.15, 2.0, 0.01, 0.0}, {0.2, 0.1, 1.0, 0.005, 0.0}};
  ChainModel<Planar> chain = to_chain(arm);
  chain.joints[0].limits.lower = -1.0;
  chain.joints[0].limits.upper = 1.0;
  chain.joints[1].limits.lower = -0.5;
  chain.joints[1].limits.upper = 2.0;
  const JointStops stops{true, 2000.0, 3.0};
  Eigen::VectorXd q(2), dq(2);
  q << 1.01, -0.52;  // δ = 0.01 beyond the upper limit of joint 1, 0.02 below joint 2's lower
  dq << 0.1, -0.2;   // both moving further in: δ̇ = 0.1 and 0.2
  JointVector tau = joint_stop_torque(chain, stops, q, dq);
  EXPECT_NEAR(tau[0], -2000.0 * 0.01 * (1.0 + 3.0 * 0.1), 1e-12);
  EXPECT_NEAR(tau[1], 2000.0 * 0.02 * (1.0 + 3.0 * 0.2), 1e-12);
  dq << -0.5, 0.1;  // leaving: joint 1 at δ̇ = −0.5 (1 + c δ̇ < 0: no pull), joint 2 at −0.1
  tau = joint_stop_torque(chain, stops, q, dq);
  EXPECT_EQ(tau[0], 0.0);
  EXPECT_NEAR(tau[1], 2000.0 * 0.02 * (1.0 - 3.0 * 0.1), 1e-12);
  q << 0.99, 1.9;  // inside
  EXPECT_EQ(joint_stop_torque(chain, stops, q, dq), JointVector::Zero(2));
  q << 1.01, -0.52;
  EXPECT_EQ(joint_stop_torque(chain, JointStops{false, 2000.0, 3.0}, q, dq), JointVector::Zero(2));
  EXPECT_NEAR(joint_stop_energy(chain, stops, q), 0.5 * 2000.0 * (0.01 * 0.01 + 0.02 * 0.02),
              1e-15);
}

// The pendulum falls from the horizontal onto a stop 0.3 rad below it (8.7 J of kinetic energy
// at impact, 4.6 rad/s) and bounces. Without damping (c = 0) the stop is a spring: the energy
// written out by hand stays at its initial value to RK4's accuracy at h = 1e-5 s. Measured:
// 3.2e-7 J (1.7e-7 J at h/2, 2.4e-8 J at h/4; the stop's force has a kink at contact, so the
// steps that cross it dominate); the bound is 1e-6 J. With c = 1 s/rad the energy never rises
// over a step (measured 5e-15 J) and the impact removes nearly all of it. Catches a stop energy
// missing from the balance (½ k δ² is 9.9 J at the deepest point, δ = 0.0446 rad), a damping
// term of the wrong sign (energy would rise) and a stop that pulls.
TEST(JointStops, StopWithoutDampingConservesEnergyAndWithDampingOnlyRemovesIt) {
  const double lower = -0.3, k = 1e4, h = 1e-5;
  for (const double c : {0.0, 1.0}) {
    const SystemModel m = pendulum(lower, k, c);
    SystemData d(m);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
    const double E0 = pendulum_energy(lower, k, x);
    double E_prev = E0, rise = 0.0, drift = 0.0, deepest = 0.0;
    for (int s = 0; s < 60000; ++s) {  // 0.6 s: the fall and at least one bounce
      x = rk4_step(m, d, x, h);
      const double E = pendulum_energy(lower, k, x);
      rise = std::max(rise, E - E_prev);
      drift = std::max(drift, std::abs(E - E0));
      deepest = std::max(deepest, lower - x[0]);
      E_prev = E;
    }
    // it hit the stop, and the stop held: measured 0.0446 (c = 0) and 0.0225 rad (c = 1)
    EXPECT_GT(deepest, 0.01) << "c = " << c;
    EXPECT_LT(deepest, 0.05) << "c = " << c;
    if (c == 0.0) {
      EXPECT_LT(drift, 1e-6) << "energy drift " << drift << " J";
    } else {
      EXPECT_LT(rise, 1e-9) << "energy rose by " << rise << " J over a step";
      EXPECT_LT(E_prev, E0 - 0.5) << "the damped stop removed energy";
    }
  }
}

// At rest on the stop the spring carries the weight's moment: k δ = m g ℓ_c cos(lower − δ),
// solved here by fixed-point iteration; the damped pendulum (joint damping 2 N·m·s/rad, c = 1)
// settles there. Catches a stiffness applied to the wrong side of the limit, or scaled.
TEST(JointStops, RestingOnTheStopThePenetrationCarriesTheWeight) {
  const double lower = -0.3, k = 1e4;
  SystemModel m = pendulum(lower, k, 1.0);
  m.arms[0].joints[0].damping = 2.0;
  SystemData d(m);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
  for (int s = 0; s < 300000; ++s) x = rk4_step(m, d, x, 1e-5);  // 3 s
  double delta = 0.0;
  for (int it = 0; it < 50; ++it) delta = 15.0 * kG * 0.2 * std::cos(lower - delta) / k;
  EXPECT_NEAR(lower - x[0], delta, 1e-9 * delta + 1e-12) << "δ = " << delta;
  EXPECT_LT(std::abs(x[1]), 1e-8);
}

// The simulator counts, at every accepted step, the steps that end beyond a position limit
// and above a velocity limit, with their first time and peak; with the stop the peak is the
// stop's penetration (the RK4 integration above gives 0.0225 rad at c = 1), without it (report)
// the pendulum swings on past the limit. Catches counting at output instants only (a 0.2 s
// output step sees none of the bounce's few ms), a peak that is the position instead of the
// excursion, and counters that ignore count_joint_limits.
TEST(JointStops, SimulatorCountsExcursionsAtEveryAcceptedStep) {
  const double lower = -0.3;
  for (const IntegratorType integrator : {IntegratorType::kRk4, IntegratorType::kRadau}) {
    for (const bool stop : {true, false}) {
      SystemModel m = pendulum(lower, 1e4, 1.0);
      m.joint_stops.enabled = stop;
      ControllerSetup cs;
      cs.model = m;
      ControllerParams none;
      none.type = ControllerType::kNone;
      auto c = make_configured_controller(cs, none);
      SimulationOptions o;
      o.integrator = integrator;
      o.step = 1e-4;
      o.tolerance = 1e-9;
      o.duration = 0.6;
      SimulatorTpl<Planar> sim(m, *c, o);
      sim.reset(0.0, Eigen::VectorXd::Zero(2));
      ASSERT_EQ(sim.advance_to(0.6), StepStatus::kOk);
      const LimitExcursion& p = sim.position_limits()[0];
      const LimitExcursion& v = sim.velocity_limits()[0];
      ASSERT_GT(p.instants, 0);
      // the fall reaches the stop at q = −0.3 after ≈ √(2 · 0.3 / 35.5) = 0.13 s (q̈ ≈ −m g ℓ_c /
      // I_O)
      EXPECT_GT(p.first_time, 0.1);
      EXPECT_LT(p.first_time, 0.2);
      if (stop) {
        EXPECT_GT(p.peak, 0.015);
        EXPECT_LT(p.peak, 0.035);
      } else {
        EXPECT_GT(p.peak, 0.5);  // no stop: on towards the bottom of the swing
      }
      // q̇ = 1.5 rad/s is passed on the way down, before the stop
      ASSERT_GT(v.instants, 0);
      EXPECT_LT(v.first_time, p.first_time);
      EXPECT_GT(v.peak, 1.0);
      o.count_joint_limits = false;
      SimulatorTpl<Planar> quiet(m, *c, o);
      quiet.reset(0.0, Eigen::VectorXd::Zero(2));
      ASSERT_EQ(quiet.advance_to(0.6), StepStatus::kOk);
      EXPECT_EQ(quiet.position_limits()[0].instants, 0);
      EXPECT_EQ(quiet.velocity_limits()[0].instants, 0);
    }
  }
}

}  // namespace
}  // namespace coop
