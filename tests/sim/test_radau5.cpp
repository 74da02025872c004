// Radau IIA (order 5) on problems with exact solutions, and against the explicit integrator on
// the paper's stiff closed loop.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "coop/sim/radau5.hpp"
#include "coop/sim/simulator.hpp"
#include "support/paper_fixture.hpp"

namespace coop {
namespace {

// ẋ = A x with A = R diag(−1, −λ) Rᵀ: one slow and one very fast mode.
class StiffLinear final : public OdeSystem {
 public:
  explicit StiffLinear(double lambda) : lambda_(lambda) {}
  void rhs(double, const Eigen::Ref<const Eigen::VectorXd>& x,
           Eigen::Ref<Eigen::VectorXd> dx) noexcept override {
    dx = A() * x;
  }
  Eigen::Matrix2d R() const { return Eigen::Rotation2Dd(0.5).toRotationMatrix(); }
  Eigen::Matrix2d A() const {
    return R() * Eigen::Vector2d(-1.0, -lambda_).asDiagonal() * R().transpose();
  }
  Eigen::Vector2d exact(double t, const Eigen::Vector2d& x0) const {
    return R() * Eigen::Vector2d(std::exp(-t), std::exp(-lambda_ * t)).asDiagonal() *
           R().transpose() * x0;
  }

 private:
  double lambda_;
};

TEST(Radau5, StiffLinearProblemIsAccurateWithFewSteps) {
  StiffLinear sys(1e5);
  const Eigen::Vector2d x0(1.0, 2.0);
  Radau5 radau(2, {1e-8, 1e-8, 1e-6, 1e-14, 1.0});
  radau.reset(0.0, x0);
  double worst = 0.0;
  while (radau.time() < 3.0) {
    ASSERT_EQ(radau.step(sys, 3.0), Radau5Status::kOk);
    worst = std::max(worst, (radau.state() - sys.exact(radau.time(), x0)).norm());
    // Continuous output in the middle of the step.
    const double tm = 0.5 * (radau.t_previous() + radau.time());
    Eigen::VectorXd xm(2);
    radau.interpolate(tm, xm);
    if (radau.t_previous() > 1e-3) {  // past the fast transient
      EXPECT_LT((xm - sys.exact(tm, x0)).norm(), 1e-6) << tm;
    }
  }
  EXPECT_DOUBLE_EQ(radau.time(), 3.0);
  EXPECT_LT(worst, 1e-6);
  // An explicit method needs h < 2.8/λ ≈ 3e-5 s: ~10⁵ steps. Radau needs a few dozen.
  EXPECT_LT(radau.stats().steps, 200);
  EXPECT_GT(radau.stats().steps, 5);
}

// Harmonic oscillator: the error falls with the tolerance (order 5 method).
class Oscillator final : public OdeSystem {
 public:
  void rhs(double, const Eigen::Ref<const Eigen::VectorXd>& x,
           Eigen::Ref<Eigen::VectorXd> dx) noexcept override {
    dx[0] = x[1];
    dx[1] = -x[0];
  }
};

double oscillator_error(double tol, long* steps) {
  Oscillator sys;
  Radau5 radau(2, {tol, tol, 1e-3, 1e-14, 1.0});
  radau.reset(0.0, Eigen::Vector2d(1.0, 0.0));
  while (radau.time() < 10.0) EXPECT_EQ(radau.step(sys, 10.0), Radau5Status::kOk);
  *steps = radau.stats().steps;
  return (radau.state() - Eigen::Vector2d(std::cos(10.0), -std::sin(10.0))).norm();
}

// ẋ = J x with J = Q diag([−1 20; −20 −1], −50, −3000) Qᵀ: an oscillatory pair and two real
// modes, one of them stiff.
class LinearFourModes final : public OdeSystem {
 public:
  LinearFourModes() {
    Eigen::Matrix4d D = Eigen::Matrix4d::Zero();
    D.block<2, 2>(0, 0) << -1.0, 20.0, -20.0, -1.0;
    D(2, 2) = -50.0;
    D(3, 3) = -3000.0;
    Eigen::Matrix4d M;
    M << 1.0, 0.3, -0.2, 0.1, 0.4, -1.0, 0.5, 0.2, -0.3, 0.2, 1.0, 0.6, 0.1, 0.7, -0.4, 1.0;
    const Eigen::Matrix4d R = M.householderQr().householderQ();  // orthogonal
    J = R * D * R.transpose();
  }
  void rhs(double, const Eigen::Ref<const Eigen::VectorXd>& x,
           Eigen::Ref<Eigen::VectorXd> dx) noexcept override {
    dx = J * x;
  }
  Eigen::Matrix4d J;
};

// A Radau IIA step on ẋ = J x is x₁ = R(hJ) x₀ with R(z) = (1 + 2z/5 + z²/20) /
// (1 − 3z/5 + 3z²/20 − z³/60), the (2,3) Padé approximant of eᶻ [Hairer & Wanner 1996,
// Table IV.5.13]: an independent check of the stage solve in the eigenbasis of A⁻¹ (T, Λ, the
// residual's T⁻¹ A⁻¹), whatever the step sizes the controller picks.
TEST(Radau5, EachStepOnALinearSystemIsThePadeApproximant) {
  LinearFourModes sys;
  const Eigen::Vector4d x0(1.0, -0.5, 2.0, 0.3);
  Radau5 radau(4, {1e-8, 1e-8, 1e-5, 1e-14, 1.0});
  radau.reset(0.0, x0);
  double worst = 0.0;
  Eigen::Vector4d x = x0;
  while (radau.time() < 2.0) {
    ASSERT_EQ(radau.step(sys, 2.0), Radau5Status::kOk);
    const double h = radau.time() - radau.t_previous();
    const Eigen::Matrix4d Z = h * sys.J, I = Eigen::Matrix4d::Identity();
    const Eigen::Matrix4d P = I + 0.4 * Z + Z * Z / 20.0;
    const Eigen::Matrix4d Q = I - 0.6 * Z + 0.15 * Z * Z - Z * Z * Z / 60.0;
    const Eigen::Vector4d expected = Q.partialPivLu().solve(P * x);
    worst = std::max(worst, (radau.state() - expected).norm() / x0.norm());
    x = radau.state();
  }
  // Measured 1.2e-13 |x₀|: the Newton iterations stop at a fraction of the tolerance, and the
  // reference's own solve (κ(Q) ≈ 10² at h|λ| ≈ 25) errs by ~1e-14.
  EXPECT_LT(worst, 1e-12);
  // The iteration matrix is exact up to the finite-difference Jacobian, so Newton converges in one
  // or two iterations: measured 4.78 evaluations per step (f₀ and 3 per iteration). A wrong
  // matrix in the eigenbasis (e.g. 1 % off in β) would need two or more at every step (≥ 7).
  const Radau5Stats& st = radau.stats();
  EXPECT_EQ(st.rejected, 0);
  EXPECT_LE(static_cast<double>(st.evaluations - 4 * st.jacobians),
            5.5 * static_cast<double>(st.steps));
}

// ẋ = J x with x = (q, v, y): q̇ = v, v̇ = −K q − D v + c y, ẏ = −300 y + dᵀ v, two damped
// oscillators (|λ| up to ≈ 230 s⁻¹) coupled to a stiff real mode.
class LinearSecondOrder final : public OdeSystem {
 public:
  LinearSecondOrder() {
    J.setZero();
    J.block<2, 2>(0, 2).setIdentity();
    J.block<2, 2>(2, 0) << -4e4, 1e4, 1e4, -2e4;
    J.block<2, 2>(2, 2) << -50.0, 10.0, 10.0, -30.0;
    J.block<2, 1>(2, 4) << 100.0, -50.0;
    J.block<1, 2>(4, 2) << 1.0, 2.0;
    J(4, 4) = -3000.0;
  }
  void rhs(double, const Eigen::Ref<const Eigen::VectorXd>& x,
           Eigen::Ref<Eigen::VectorXd> dx) noexcept override {
    dx = J * x;
  }
  Eigen::Matrix<double, 5, 5> J;
};

// Declaring q̇ = v (second_order = 2) changes only how each stage system is solved: 3 of the 5
// unknowns per block instead of 5, with those rows of J exact instead of forward differences
// (relative errors ~1e-8). Every step must then be the Padé approximant R(hJ) x₀, as above, and
// the run the same as without the declaration: the same steps, evaluations and factorizations
// (the Newton matrix decides how many iterations), and step sizes equal up to the effect of the
// finite differences on the error estimate. A wrong reduced matrix or back-substitution costs
// Newton iterations; a wrong error-estimate solve changes the step sizes.
TEST(Radau5, SecondOrderStructureSolvesTheSameStepsWithSmallerSystems) {
  LinearSecondOrder sys;
  Eigen::VectorXd x0(5);
  x0 << 0.01, -0.02, 0.5, 0.3, 1.0;
  std::vector<double> steps[2];
  Radau5Stats stats[2];
  for (int m : {0, 2}) {
    Radau5 radau(5, {1e-8, 1e-8, 1e-5, 1e-14, 1.0, m});
    radau.reset(0.0, x0);
    double worst = 0.0;
    while (radau.time() < 0.5) {
      const Eigen::VectorXd x = radau.state();
      ASSERT_EQ(radau.step(sys, 0.5), Radau5Status::kOk);
      const double h = radau.time() - radau.t_previous();
      const Eigen::Matrix<double, 5, 5> Z = h * sys.J;
      const Eigen::Matrix<double, 5, 5> I = Eigen::Matrix<double, 5, 5>::Identity();
      const Eigen::Matrix<double, 5, 5> P = I + 0.4 * Z + Z * Z / 20.0;
      const Eigen::Matrix<double, 5, 5> Q = I - 0.6 * Z + 0.15 * Z * Z - Z * Z * Z / 60.0;
      const Eigen::VectorXd expected = Q.partialPivLu().solve(P * x);
      worst = std::max(worst, (radau.state() - expected).norm() / x0.norm());
      steps[m / 2].push_back(h);
    }
    stats[m / 2] = radau.stats();
    std::printf("second_order = %d: largest step error against R(hJ) x0: %.2g |x0|\n", m, worst);
    // Measured 1.4e-13 |x0| for both, as in the test above.
    EXPECT_LT(worst, 1e-12) << "second_order = " << m;
  }
  ASSERT_EQ(stats[0].steps, stats[1].steps);
  EXPECT_EQ(stats[0].rejected, stats[1].rejected);
  EXPECT_EQ(stats[0].evaluations, stats[1].evaluations);
  EXPECT_EQ(stats[0].decompositions, stats[1].decompositions);
  double worst = 0.0;
  for (std::size_t k = 0; k + 1 < steps[0].size(); ++k) {  // the last step ends at t = 0.5
    worst = std::max(worst, std::abs(steps[1][k] / steps[0][k] - 1.0));
  }
  std::printf("steps %ld, evaluations %ld, largest relative step difference %.2g\n", stats[1].steps,
              stats[1].evaluations, worst);
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(stats[0].steps, 20);
}

TEST(Radau5, SecondOrderStructureMustFitTheState) {
  EXPECT_THROW(Radau5(5, {1e-8, 1e-8, 1e-5, 1e-14, 1.0, 3}), std::invalid_argument);
  EXPECT_THROW(Radau5(5, {1e-8, 1e-8, 1e-5, 1e-14, 1.0, -1}), std::invalid_argument);
  EXPECT_NO_THROW(Radau5(4, {1e-8, 1e-8, 1e-5, 1e-14, 1.0, 2}));
}

TEST(Radau5, ErrorFollowsTheTolerance) {
  long s1 = 0, s2 = 0;
  const double e1 = oscillator_error(1e-5, &s1);
  const double e2 = oscillator_error(1e-9, &s2);
  EXPECT_LT(e2, e1 / 100.0);
  EXPECT_LT(e1, 1e-3);
  EXPECT_GT(s2, s1);
}

TEST(Radau5, NotFiniteRightHandSideIsReported) {
  class Blowup final : public OdeSystem {
   public:
    void rhs(double, const Eigen::Ref<const Eigen::VectorXd>&,
             Eigen::Ref<Eigen::VectorXd> dx) noexcept override {
      dx.setConstant(std::nan(""));
    }
  } sys;
  Radau5 radau(1, {});
  radau.reset(0.0, Eigen::VectorXd::Zero(1));
  EXPECT_EQ(radau.step(sys, 1.0), Radau5Status::kNotFinite);
}

// ẋ = A x + b_k on [t_k, t_{k+1}), t_k = k T: the stiff system above under a zero-order hold,
// whose exact samples are x_{k+1} = e^{AT} x_k + A⁻¹ (e^{AT} − I) b_k.
class HeldInput final : public OdeSystem {
 public:
  void rhs(double, const Eigen::Ref<const Eigen::VectorXd>& x,
           Eigen::Ref<Eigen::VectorXd> dx) noexcept override {
    dx = plant.A() * x + b;
  }
  Eigen::Vector2d next_sample(const Eigen::Vector2d& x, double T) const {
    const Eigen::Matrix2d R = plant.R();
    const Eigen::Vector2d lambda(-1.0, -1e4);
    const Eigen::Vector2d e(std::exp(lambda[0] * T), std::exp(lambda[1] * T));
    const Eigen::Vector2d phi((e[0] - 1.0) / lambda[0], (e[1] - 1.0) / lambda[1]);
    return R * (e.asDiagonal() * (R.transpose() * x) + phi.asDiagonal() * (R.transpose() * b));
  }
  StiffLinear plant{1e4};
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
};

// A sampled-data run restarts the integrator at every sample (docs/model.md §6, zero-order hold).
// The samples are k T, so the step lengths T − (t_k − t) differ in their last bits: they must not
// cost a new factorization each, and the Newton iterations start from the last collocation
// polynomial (the state is continuous across the sample) rather than from zero, corrected by
// the linear response to the jump of ẋ.
TEST(Radau5, ZeroOrderHoldRestartsKeepTheNewtonMatrixAndStayExact) {
  HeldInput sys;
  const double T = 1e-3;
  const int samples = 2000;
  Radau5 radau(2, {1e-8, 1e-8, 1e-4, 1e-14, 0.1});
  Eigen::Vector2d x(1.0, 2.0), exact = x;
  radau.reset(0.0, x);
  double worst = 0.0, x_max = 0.0;
  for (int k = 0; k < samples; ++k) {
    // Along the slow mode, so that one step per sample suffices once the fast transient of
    // x(0) has decayed, as in a sampled closed loop whose torque varies little per sample.
    sys.b = sys.plant.R() * Eigen::Vector2d(5.0 * std::cos(0.003 * k), 0.0);
    if (k > 0) radau.restart(radau.time(), radau.state());
    const double t_next = static_cast<double>(k + 1) * T;
    while (radau.time() < t_next) ASSERT_EQ(radau.step(sys, t_next), Radau5Status::kOk);
    exact = sys.next_sample(exact, T);
    worst = std::max(worst, (radau.state() - exact).norm());
    x_max = std::max(x_max, exact.norm());
  }
  // Measured 2.9e-9 x_max at tolerance 1e-8; a sample applied one step late errs by ~|Δb| T.
  EXPECT_LT(worst, 1e-8 * x_max);
  // Measured: 18 factorizations (the transient of x(0)) and 4.10 evaluations per sample; 4.9
  // without the starting values' correction for the jump of ẋ, and with a factorization per
  // round-off change of the step and Newton from zero at every sample, 1,063 and 7.4.
  const Radau5Stats& st = radau.stats();
  EXPECT_LE(st.decompositions, 50);
  EXPECT_LE(static_cast<double>(st.evaluations), 4.3 * samples);
}

// The same under the zero-order hold, with q̇ = v declared: the held input acts on v̇ (a torque),
// and the starting values' correction for the jump of ẋ (solve_jump(), which takes the jump of
// q̇ as zero) must keep Newton as short as without the declaration. Exact samples from the
// augmented exponential, exp([J b; 0 0] T) (x; 1).
TEST(Radau5, ZeroOrderHoldWithSecondOrderStructureStaysExact) {
  class Held final : public OdeSystem {
   public:
    void rhs(double, const Eigen::Ref<const Eigen::VectorXd>& x,
             Eigen::Ref<Eigen::VectorXd> dx) noexcept override {
      dx = plant.J * x + b;
    }
    LinearSecondOrder plant;
    Eigen::Matrix<double, 5, 1> b = Eigen::Matrix<double, 5, 1>::Zero();
  } sys;
  const double T = 1e-3;
  const int samples = 1000;
  long evaluations[2] = {0, 0};
  for (int m : {0, 2}) {
    Radau5 radau(5, {1e-8, 1e-8, 1e-4, 1e-14, 0.1, m});
    Eigen::VectorXd x(5);
    x << 0.01, -0.02, 0.5, 0.3, 1.0;
    Eigen::VectorXd exact = x;
    radau.reset(0.0, x);
    double worst = 0.0, x_max = 0.0;
    for (int k = 0; k < samples; ++k) {
      const double u = 50.0 * std::cos(0.003 * k);
      sys.b << 0.0, 0.0, u, -0.5 * u, 0.0;
      if (k > 0) radau.restart(radau.time(), radau.state());
      const double t_next = static_cast<double>(k + 1) * T;
      while (radau.time() < t_next) ASSERT_EQ(radau.step(sys, t_next), Radau5Status::kOk);
      Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();
      M.topLeftCorner<5, 5>() = sys.plant.J * T;
      M.block<5, 1>(0, 5) = sys.b * T;
      Eigen::Matrix<double, 6, 1> xa;
      xa << exact, 1.0;
      exact = (M.exp() * xa).head<5>();
      worst = std::max(worst, (radau.state() - exact).norm());
      x_max = std::max(x_max, exact.norm());
    }
    evaluations[m / 2] = radau.stats().evaluations;
    std::printf("second_order = %d: error %.2g x_max, %.3f evaluations per sample, %ld steps\n", m,
                worst / x_max, static_cast<double>(evaluations[m / 2]) / samples,
                radau.stats().steps);
    // Measured 1.7e-8 x_max for both: the global error of 1,165 steps (two per sample in the
    // first transient) at the local tolerance 1e-8.
    EXPECT_LT(worst, 5e-8 * x_max) << m;
    // Measured 5.42 evaluations per sample for both; 5.79 without the correction, 5.78 with the
    // sign of its imaginary part flipped.
    EXPECT_LE(static_cast<double>(evaluations[m / 2]), 5.55 * samples) << m;
  }
  // Dropping the back-substitution of the rows of q costs 2 % (5.53 per sample).
  EXPECT_LE(evaluations[1], evaluations[0] + samples / 100);
}

// The paper's closed loop: radau at its default tolerance against Dormand–Prince 1000× tighter,
// on every recorded sample of h_r (issue #5's accuracy criterion, 1e-3 N).
TEST(Radau5, PaperCaseStudyMatchesATightExplicitReference) {
  for (ControllerType type : {ControllerType::kObjectSpace, ControllerType::kJointSpace,
                              ControllerType::kObjectSpaceTaskSpec}) {
    SimulationSetup s = test::paper_setup();
    s.options.integrator = IntegratorType::kRadau;
    s.options.tolerance = 1e-8;
    SimulationStats stats;
    const Recording fast = simulate(s, test::paper_params(type), &stats);
    s.options.integrator = IntegratorType::kAdaptive;
    s.options.tolerance = 1e-11;
    const Recording ref = simulate(s, test::paper_params(type));
    const std::size_t c = fast.column("h_r_fx");
    double worst = 0.0;
    for (std::size_t r = 0; r < fast.rows(); ++r) {
      for (std::size_t j = 0; j < 3; ++j) {
        worst = std::max(worst, std::abs(fast.at(r, c + j) - ref.at(r, c + j)));
      }
    }
    EXPECT_LT(worst, 1e-3) << to_string(type);
    // Thousands of evaluations, not hundreds of thousands (Jacobians included).
    EXPECT_LT(stats.rhs_evaluations, 5000) << to_string(type);
  }
}

}  // namespace
}  // namespace coop
