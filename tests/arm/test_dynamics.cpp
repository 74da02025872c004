// Rigid-body dynamics of a planar revolute arm (include/coop/arm/dynamics.hpp):
//   M(q) q̈ + c(q, q̇) + g(q) + D q̇ = τ − J(q)ᵀ h.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>
#include <vector>

#include "planar_arm/dynamics.hpp"
#include "planar_arm/kinematics.hpp"
#include "support/compare.hpp"
#include "support/finite_difference.hpp"
#include "support/paper_fixture.hpp"

namespace coop {
namespace {

using test::paper_arm;

const Vector2 kGravity(0.0, -9.81);
const Vector2 kNoGravity(0.0, 0.0);
constexpr double kFdStep = 1e-6;

ArmModel four_link_arm() {
  ArmModel arm;
  arm.name = "four";
  arm.base = Vector3(-0.4, 0.25, 0.6);  // off the origin and rotated: exercises the CRBA frame
  arm.links = {{0.3, 0.15, 3.0, 0.05, 0.4},
               {0.25, 0.1, 2.0, 0.03, 0.3},
               {0.2, 0.12, 1.5, 0.02, 0.2},
               {0.15, 0.05, 1.0, 0.01, 0.1}};
  return arm;
}

std::vector<ArmModel> test_arms() { return {paper_arm(0), paper_arm(1), four_link_arm()}; }

Eigen::VectorXd uniform_vec(std::mt19937& rng, int n, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  Eigen::VectorXd v(n);
  for (int k = 0; k < n; ++k) v[k] = u(rng);
  return v;
}

Eigen::MatrixXd mass_matrix(const ArmModel& arm, const Eigen::VectorXd& q) {
  ArmData d(arm);
  forward_kinematics(arm, d, q);
  return compute_mass_matrix(arm, d);
}

Eigen::MatrixXd jacobian(const ArmModel& arm, const Eigen::VectorXd& q) {
  ArmData d(arm);
  forward_kinematics(arm, d, q);
  return compute_jacobian(arm, d);
}

Eigen::VectorXd damping(const ArmModel& arm) {
  Eigen::VectorXd d(arm.nq());
  for (int k = 0; k < arm.nq(); ++k) d[k] = arm.links[static_cast<std::size_t>(k)].damping;
  return d;
}

Vector3 random_wrench(std::mt19937& rng) {
  std::uniform_real_distribution<double> f(-50.0, 50.0), m(-10.0, 10.0);
  return {f(rng), f(rng), m(rng)};
}

TEST(Dynamics, MassMatrixIsSymmetricPositiveDefinite) {
  std::mt19937 rng(1);
  for (const ArmModel& arm : test_arms()) {
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::MatrixXd M = mass_matrix(arm, uniform_vec(rng, arm.nq(), -kPi, kPi));
      EXPECT_MATRIX_NEAR(M, M.transpose(), 1e-12);
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M);
      EXPECT_GT(eig.eigenvalues().minCoeff(), 1e-6) << arm.name << "\n" << M;
    }
  }
}

TEST(Dynamics, MassMatrixColumnsMatchRneaWithUnitAcceleration) {
  std::mt19937 rng(2);
  for (const ArmModel& arm : test_arms()) {
    for (int trial = 0; trial < 20; ++trial) {
      const int n = arm.nq();
      const Eigen::VectorXd q = uniform_vec(rng, n, -kPi, kPi);
      const Eigen::MatrixXd M = mass_matrix(arm, q);
      ArmData d(arm);
      for (int j = 0; j < n; ++j) {
        const Eigen::VectorXd e_j = Eigen::VectorXd::Unit(n, j);
        const Eigen::VectorXd col = rnea(arm, d, q, Eigen::VectorXd::Zero(n), e_j, kNoGravity);
        // Two different algorithms (CRBA about the origin vs. Newton–Euler): only round-off
        // separates them, |M| ~ 10, so 1e-11.
        EXPECT_MATRIX_NEAR(col, M.col(j), 1e-11) << arm.name << " column " << j;
      }
    }
  }
}

TEST(Dynamics, RneaEqualsMassMatrixTimesAccelerationPlusBias) {
  std::mt19937 rng(3);
  for (const ArmModel& arm : test_arms()) {
    for (int trial = 0; trial < 20; ++trial) {
      const int n = arm.nq();
      const Eigen::VectorXd q = uniform_vec(rng, n, -kPi, kPi);
      const Eigen::VectorXd dq = uniform_vec(rng, n, -3.0, 3.0);
      const Eigen::VectorXd ddq = uniform_vec(rng, n, -5.0, 5.0);
      ArmData d(arm);
      const Eigen::VectorXd tau = rnea(arm, d, q, dq, ddq, kGravity);
      const Eigen::VectorXd b = compute_bias(arm, d, q, dq, kGravity);
      // |τ| ~ 1e2: round-off ~1e-13, tolerance 1e-10.
      EXPECT_MATRIX_NEAR(tau, mass_matrix(arm, q) * ddq + b, 1e-10) << arm.name;
    }
  }
}

TEST(Dynamics, ForwardDynamicsInvertsRneaWithFrictionAndTipWrench) {
  std::mt19937 rng(4);
  for (const ArmModel& arm : test_arms()) {
    for (int trial = 0; trial < 20; ++trial) {
      const int n = arm.nq();
      const Eigen::VectorXd q = uniform_vec(rng, n, -kPi, kPi);
      const Eigen::VectorXd dq = uniform_vec(rng, n, -3.0, 3.0);
      const Eigen::VectorXd ddq = uniform_vec(rng, n, -5.0, 5.0);
      const Vector3 h = random_wrench(rng);
      ArmData d(arm);
      // τ = M q̈ + c + g + D q̇ + Jᵀ h, with M, J built independently of rnea.
      const Eigen::VectorXd b = compute_bias(arm, d, q, dq, kGravity);
      const Eigen::VectorXd tau = mass_matrix(arm, q) * ddq + b +
                                  damping(arm).cwiseProduct(dq) +
                                  jacobian(arm, q).transpose() * h;
      ArmData d2(arm);
      const Eigen::VectorXd ddq_fd = forward_dynamics(arm, d2, q, dq, tau, kGravity, h);
      // cond(M) ≲ 1e3 for these arms: round-off of the solve ≲ 1e-12·1e3; 1e-9 is safe.
      EXPECT_MATRIX_NEAR(ddq_fd, ddq, 1e-9) << arm.name << " trial " << trial;
      // Documented side results.
      EXPECT_MATRIX_NEAR(d2.M, mass_matrix(arm, q), 1e-12);
      EXPECT_MATRIX_NEAR(d2.x_tip, forward_kinematics(arm, d, q), 1e-15);
      EXPECT_MATRIX_NEAR(d2.tau, b + jacobian(arm, q).transpose() * h, 1e-10);
    }
  }
}

TEST(Dynamics, ForwardDynamicsRoundTripsThroughRneaPlusFriction) {
  std::mt19937 rng(5);
  for (const ArmModel& arm : test_arms()) {
    const int n = arm.nq();
    const Eigen::VectorXd q = uniform_vec(rng, n, -kPi, kPi);
    const Eigen::VectorXd dq = uniform_vec(rng, n, -3.0, 3.0);
    const Eigen::VectorXd tau = uniform_vec(rng, n, -40.0, 40.0);
    const Vector3 h = random_wrench(rng);
    ArmData d(arm);
    const Eigen::VectorXd ddq = forward_dynamics(arm, d, q, dq, tau, kGravity, h);
    ArmData d2(arm);
    const Eigen::VectorXd tau_back =
        Eigen::VectorXd(rnea(arm, d2, q, dq, ddq, kGravity, h)) + damping(arm).cwiseProduct(dq);
    EXPECT_MATRIX_NEAR(tau_back, tau, 1e-9) << arm.name;
  }
}

TEST(Dynamics, RneaTipWrenchContributionIsJacobianTransposeTimesWrench) {
  std::mt19937 rng(6);
  for (const ArmModel& arm : test_arms()) {
    for (int trial = 0; trial < 20; ++trial) {
      const int n = arm.nq();
      const Eigen::VectorXd q = uniform_vec(rng, n, -kPi, kPi);
      const Eigen::VectorXd dq = uniform_vec(rng, n, -3.0, 3.0);
      const Eigen::VectorXd ddq = uniform_vec(rng, n, -5.0, 5.0);
      const Vector3 h = random_wrench(rng);
      ArmData d(arm);
      const Eigen::VectorXd with = rnea(arm, d, q, dq, ddq, kGravity, h);
      const Eigen::VectorXd without = rnea(arm, d, q, dq, ddq, kGravity);
      EXPECT_MATRIX_NEAR(with - without, jacobian(arm, q).transpose() * h, 1e-11) << arm.name;
    }
  }
}

TEST(Dynamics, GravityEqualsRneaAtRestAndGradientOfPotentialEnergy) {
  std::mt19937 rng(7);
  for (const ArmModel& arm : test_arms()) {
    for (int trial = 0; trial < 20; ++trial) {
      const int n = arm.nq();
      const Eigen::VectorXd q = uniform_vec(rng, n, -kPi, kPi);
      ArmData d(arm);
      const Eigen::VectorXd g = compute_gravity(arm, d, q, kGravity);
      const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
      EXPECT_MATRIX_NEAR(g, Eigen::VectorXd(rnea(arm, d, q, zero, zero, kGravity)), 1e-11);
      const Eigen::VectorXd grad = test::central_gradient(
          [&](const Eigen::VectorXd& x) {
            ArmData dx(arm);
            forward_kinematics(arm, dx, x);
            return potential_energy(arm, dx, kGravity);
          },
          q, kFdStep);
      // |V| ≲ 2e2 J: round-off eps·|V|/h ~ 4e-8, truncation h²|V'''| ~ 1e-10 → 1e-6.
      EXPECT_MATRIX_NEAR(g, grad, 1e-6) << arm.name;
      EXPECT_GT((g - grad).cwiseAbs().maxCoeff(), 0.0);
    }
  }
}

// --- Gravity with a horizontal component --------------------------------------------------------
// Every other dynamics test uses g = (0, −9.81), for which a swapped or sign-flipped gravity x
// component cannot show. Here g = (3, −9.81), checked against formulas written out below,
// independently of the recursions in dynamics.cpp.
const Vector2 kTiltedGravity(3.0, -9.81);
// Measured worst errors over the three test arms × 20 states: g vs the FD gradient 2.5e-8 (the
// central difference's own round-off eps·|V|/h ≈ 2e-16 · 2e2 J / 1e-6 ≈ 4e-8, truncation
// h²|V⁽³⁾| ~ 1e-10): bound 1e-7. rnea and g(q) vs the d'Alembert sums 2.8e-14 and 4.3e-14 N·m
// (round-off of |τ| ~ 1e2 N·m): bound 2e-13. forward_dynamics vs the imposed q̈ 2.3e-13 rad/s²
// (the Cholesky solve amplifies by cond(M)): bound 1e-12.
constexpr double kTiltedFdTol = 1e-7, kTiltedIdTol = 2e-13, kTiltedFwdTol = 1e-12;

// Planar chain written out directly (no recursion shared with the library): link angles
// θ_k = θ_b + Σ_{j≤k} q_j, joint origins o_{k+1} = o_k + ℓ_k u_k, centres c_k = o_k + ℓ_ck u_k,
// and their accelerations a_{o,k+1} = a_{o,k} + ℓ_k (α_k n_k − ω_k² u_k),
// a_{c,k} = a_{o,k} + ℓ_ck (α_k n_k − ω_k² u_k), with u = (cos θ, sin θ), n = (−sin θ, cos θ).
struct ExplicitChain {
  std::vector<Vector2> o, c, a_c;
  std::vector<double> alpha;
  Vector2 tip;
};

ExplicitChain explicit_chain(const ArmModel& arm, const Eigen::VectorXd& q,
                             const Eigen::VectorXd& dq, const Eigen::VectorXd& ddq) {
  ExplicitChain ch;
  Vector2 o(arm.base.x(), arm.base.y()), a_o = Vector2::Zero();
  double theta = arm.base.z(), omega = 0.0, alpha = 0.0;
  for (int k = 0; k < arm.nq(); ++k) {
    const Link& l = arm.links[static_cast<std::size_t>(k)];
    theta += q[k];
    omega += dq[k];
    alpha += ddq[k];
    const Vector2 u(std::cos(theta), std::sin(theta)), nrm(-std::sin(theta), std::cos(theta));
    const Vector2 acc_dir = alpha * nrm - omega * omega * u;
    ch.o.push_back(o);
    ch.c.push_back(o + l.com * u);
    ch.a_c.push_back(a_o + l.com * acc_dir);
    ch.alpha.push_back(alpha);
    o += l.length * u;
    a_o += l.length * acc_dir;
  }
  ch.tip = o;
  return ch;
}

// Gravitational potential V(q) = −Σ m_k gᵀ c_k from the explicit chain.
double explicit_potential(const ArmModel& arm, const Eigen::VectorXd& q, const Vector2& g) {
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(arm.nq());
  const ExplicitChain ch = explicit_chain(arm, q, z, z);
  double V = 0.0;
  for (int k = 0; k < arm.nq(); ++k) {
    V -= arm.links[static_cast<std::size_t>(k)].mass * g.dot(ch.c[static_cast<std::size_t>(k)]);
  }
  return V;
}

// Inverse dynamics by d'Alembert's principle: the torque at joint k balances the moments about o_k
// of the inertial and gravity forces of every link outboard of k, and of the tip wrench h:
//   τ_k = Σ_{j≥k} [ (c_j − o_k) × m_j (a_cj − g) + I_j α_j ] + (p − o_k) × f_h + m_h.
Eigen::VectorXd explicit_inverse_dynamics(const ArmModel& arm, const Eigen::VectorXd& q,
                                          const Eigen::VectorXd& dq, const Eigen::VectorXd& ddq,
                                          const Vector2& g, const Vector3& h) {
  const ExplicitChain ch = explicit_chain(arm, q, dq, ddq);
  const int n = arm.nq();
  Eigen::VectorXd tau(n);
  for (int k = 0; k < n; ++k) {
    const Vector2& o_k = ch.o[static_cast<std::size_t>(k)];
    double t = cross2(ch.tip - o_k, h.head<2>()) + h.z();
    for (int j = k; j < n; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      const Link& l = arm.links[ju];
      t += cross2(ch.c[ju] - o_k, l.mass * (ch.a_c[ju] - g)) + l.inertia * ch.alpha[ju];
    }
    tau[k] = t;
  }
  return tau;
}

TEST(Dynamics, TiltedGravityIsGradientOfExplicitPotential) {
  std::mt19937 rng(13);
  double worst = 0.0;
  for (const ArmModel& arm : test_arms()) {
    for (int trial = 0; trial < 20; ++trial) {
      const int n = arm.nq();
      const Eigen::VectorXd q = uniform_vec(rng, n, -kPi, kPi);
      ArmData d(arm);
      const Eigen::VectorXd g = compute_gravity(arm, d, q, kTiltedGravity);
      const Eigen::VectorXd grad = test::central_gradient(
          [&](const Eigen::VectorXd& x) { return explicit_potential(arm, x, kTiltedGravity); },
          q, kFdStep);
      worst = std::max(worst, (g - grad).cwiseAbs().maxCoeff());
      EXPECT_MATRIX_NEAR(g, grad, kTiltedFdTol) << arm.name;
      // The horizontal component matters: the torque differs from the one for (0, −9.81).
      const Eigen::VectorXd g_vertical = compute_gravity(arm, d, q, kGravity);
      EXPECT_GT((g - g_vertical).cwiseAbs().maxCoeff(), 100.0 * kTiltedFdTol);
    }
  }
  EXPECT_GT(worst, 0.0);  // the comparison is not vacuous (FD is never exact)
}

TEST(Dynamics, TiltedGravityFullDynamicsMatchDAlembertFormulation) {
  std::mt19937 rng(14);
  double worst_id = 0.0, worst_fd = 0.0, worst_g = 0.0;
  for (const ArmModel& arm : test_arms()) {
    for (int trial = 0; trial < 20; ++trial) {
      const int n = arm.nq();
      const Eigen::VectorXd q = uniform_vec(rng, n, -kPi, kPi);
      const Eigen::VectorXd dq = uniform_vec(rng, n, -3.0, 3.0);
      const Eigen::VectorXd ddq = uniform_vec(rng, n, -5.0, 5.0);
      const Vector3 h = random_wrench(rng);
      const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
      const Eigen::VectorXd tau_ref = explicit_inverse_dynamics(arm, q, dq, ddq, kTiltedGravity, h);
      ArmData d(arm);
      const Eigen::VectorXd tau = rnea(arm, d, q, dq, ddq, kTiltedGravity, h);
      const double e_id = (tau - tau_ref).cwiseAbs().maxCoeff();
      worst_id = std::max(worst_id, e_id);
      EXPECT_LE(e_id, kTiltedIdTol) << arm.name << " trial " << trial;
      // g(q) alone: zero velocity, acceleration and wrench.
      const Eigen::VectorXd g_ref =
          explicit_inverse_dynamics(arm, q, zero, zero, kTiltedGravity, Vector3::Zero());
      const double e_g = (Eigen::VectorXd(compute_gravity(arm, d, q, kTiltedGravity)) - g_ref)
                             .cwiseAbs()
                             .maxCoeff();
      worst_g = std::max(worst_g, e_g);
      EXPECT_LE(e_g, kTiltedIdTol) << arm.name;
      // Forward dynamics with friction: τ_applied = τ_ref + D q̇ must give back q̈.
      const Eigen::VectorXd tau_applied = tau_ref + damping(arm).cwiseProduct(dq);
      const Eigen::VectorXd ddq_fd =
          forward_dynamics(arm, d, q, dq, tau_applied, kTiltedGravity, h);
      const double e_fd = (ddq_fd - ddq).cwiseAbs().maxCoeff();
      worst_fd = std::max(worst_fd, e_fd);
      EXPECT_LE(e_fd, kTiltedFwdTol) << arm.name << " trial " << trial;
    }
  }
  EXPECT_GT(worst_id + worst_g + worst_fd, 0.0);  // two formulations, not one
}

TEST(Dynamics, GravityScalesLinearlyAndFollowsItsDirection) {
  const ArmModel arm = paper_arm(0);
  const Eigen::VectorXd q = test::paper_q0().head(3);
  ArmData d(arm);
  const Eigen::VectorXd g1 = compute_gravity(arm, d, q, kGravity);
  const Eigen::VectorXd g2 = compute_gravity(arm, d, q, 2.0 * kGravity);
  EXPECT_MATRIX_NEAR(g2, 2.0 * g1, 1e-12);
  EXPECT_MATRIX_NEAR(Eigen::VectorXd(compute_gravity(arm, d, q, kNoGravity)),
                     Eigen::VectorXd::Zero(3), 0.0);
}

TEST(Dynamics, CoriolisMatchesLagrangianFormulationFromMassMatrixDifferences) {
  // c(q, q̇) = Ṁ q̇ − ½ ∂(q̇ᵀ M q̇)/∂q, with Ṁ = Σ_k (∂M/∂q_k) q̇_k taken as a directional central
  // difference of compute_mass_matrix() and the gradient by central differences: an
  // Euler–Lagrange derivation independent of the Newton–Euler recursion in rnea().
  std::mt19937 rng(8);
  for (const ArmModel& arm : test_arms()) {
    for (int trial = 0; trial < 20; ++trial) {
      const int n = arm.nq();
      const Eigen::VectorXd q = uniform_vec(rng, n, -kPi, kPi);
      const Eigen::VectorXd dq = uniform_vec(rng, n, -2.0, 2.0);
      const Eigen::MatrixXd M_dot =
          (mass_matrix(arm, q + kFdStep * dq) - mass_matrix(arm, q - kFdStep * dq)) /
          (2.0 * kFdStep);
      const Eigen::VectorXd grad_T = test::central_gradient(
          [&](const Eigen::VectorXd& x) { return dq.dot(mass_matrix(arm, x) * dq); }, q, kFdStep);
      const Eigen::VectorXd c_lagrange = M_dot * dq - 0.5 * grad_T;
      ArmData d(arm);
      const Eigen::VectorXd c = compute_bias(arm, d, q, dq, kNoGravity);
      // |M| ~ 10, |q̇| ≤ 2: round-off ≈ eps·10·4/h ~ 1e-8, truncation ~ h² ~ 1e-12 → 1e-6.
      EXPECT_MATRIX_NEAR(c, c_lagrange, 1e-6) << arm.name << " trial " << trial;
      EXPECT_GT(c.cwiseAbs().maxCoeff(), 1e-2);  // a non-trivial velocity term was tested
    }
  }
}

TEST(Dynamics, VelocityTermIsQuadraticInJointVelocity) {
  std::mt19937 rng(9);
  for (const ArmModel& arm : test_arms()) {
    const int n = arm.nq();
    const Eigen::VectorXd q = uniform_vec(rng, n, -kPi, kPi);
    const Eigen::VectorXd dq = uniform_vec(rng, n, -2.0, 2.0);
    ArmData d(arm);
    const Eigen::VectorXd c1 = compute_bias(arm, d, q, dq, kNoGravity);
    const Eigen::VectorXd c3 = compute_bias(arm, d, q, 3.0 * dq, kNoGravity);
    const Eigen::VectorXd cm = compute_bias(arm, d, q, -dq, kNoGravity);
    EXPECT_MATRIX_NEAR(c3, 9.0 * c1, 1e-10);
    EXPECT_MATRIX_NEAR(cm, c1, 1e-12);
    // With gravity, the bias is c + g.
    const Eigen::VectorXd b = compute_bias(arm, d, q, dq, kGravity);
    const Eigen::VectorXd g = compute_gravity(arm, d, q, kGravity);
    EXPECT_MATRIX_NEAR(b, c1 + g, 1e-11);
  }
}

TEST(Dynamics, OneLinkPendulumMatchesAnalyticModel) {
  ArmModel arm;
  arm.name = "pendulum";
  const double l = 0.5, lc = 0.3, m = 2.0, I = 0.04, dmp = 0.7, g0 = 9.81;
  arm.links = {{l, lc, m, I, dmp}};
  const double M_expected = I + m * lc * lc;
  for (double q : {-2.0, -0.3, 0.0, 0.7, 1.9}) {
    const Eigen::VectorXd qv = Eigen::VectorXd::Constant(1, q);
    ArmData d(arm);
    forward_kinematics(arm, d, qv);
    EXPECT_NEAR(compute_mass_matrix(arm, d)(0, 0), M_expected, 1e-14);
    // g(q) = m g lc cos q for gravity (0, −g)
    EXPECT_NEAR(compute_gravity(arm, d, qv, Vector2(0.0, -g0))[0], m * g0 * lc * std::cos(q),
                1e-13);
    const double dq = 1.3, ddq = -2.1;
    // τ = (I + m lc²) q̈ + m g lc cos q: a single link has no velocity term.
    EXPECT_NEAR(rnea(arm, d, qv, Eigen::VectorXd::Constant(1, dq),
                     Eigen::VectorXd::Constant(1, ddq), Vector2(0.0, -g0))[0],
                M_expected * ddq + m * g0 * lc * std::cos(q), 1e-12);
    // Forward dynamics with damping and a tip force f = (0, f_y): Jᵀh = l cos q · f_y.
    const double tau = 3.0, fy = 4.0;
    const double ddq_expected =
        (tau - m * g0 * lc * std::cos(q) - dmp * dq - l * std::cos(q) * fy) / M_expected;
    EXPECT_NEAR(forward_dynamics(arm, d, qv, Eigen::VectorXd::Constant(1, dq),
                                 Eigen::VectorXd::Constant(1, tau), Vector2(0.0, -g0),
                                 Vector3(0.0, fy, 0.0))[0],
                ddq_expected, 1e-12);
    EXPECT_NEAR(kinetic_energy(d, Eigen::VectorXd::Constant(1, dq)), 0.5 * M_expected * dq * dq,
                1e-14);
    // V = m g (lc sin q) relative to the base height.
    EXPECT_NEAR(potential_energy(arm, d, Vector2(0.0, -g0)), m * g0 * lc * std::sin(q), 1e-13);
  }
}

TEST(Dynamics, TwoLinkArmMatchesTextbookClosedForm) {
  ArmModel arm;
  arm.name = "two";
  const double l1 = 0.7, lc1 = 0.35, m1 = 4.0, I1 = 0.2;
  const double l2 = 0.5, lc2 = 0.2, m2 = 2.5, I2 = 0.08;
  arm.links = {{l1, lc1, m1, I1, 0.0}, {l2, lc2, m2, I2, 0.0}};
  const double g0 = 9.81;
  std::mt19937 rng(10);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = uniform_vec(rng, 2, -kPi, kPi);
    const Eigen::VectorXd dq = uniform_vec(rng, 2, -3.0, 3.0);
    const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    Eigen::Matrix2d M;
    M(0, 0) = I1 + I2 + m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2);
    M(0, 1) = M(1, 0) = I2 + m2 * (lc2 * lc2 + l1 * lc2 * c2);
    M(1, 1) = I2 + m2 * lc2 * lc2;
    const double hh = m2 * l1 * lc2 * s2;
    const Eigen::Vector2d c(-hh * (2.0 * dq[0] * dq[1] + dq[1] * dq[1]), hh * dq[0] * dq[0]);
    const Eigen::Vector2d g((m1 * lc1 + m2 * l1) * g0 * std::cos(q[0]) +
                                m2 * lc2 * g0 * std::cos(q[0] + q[1]),
                            m2 * lc2 * g0 * std::cos(q[0] + q[1]));
    ArmData d(arm);
    forward_kinematics(arm, d, q);
    EXPECT_MATRIX_NEAR(compute_mass_matrix(arm, d), M, 1e-13);
    EXPECT_MATRIX_NEAR(compute_gravity(arm, d, q, Vector2(0.0, -g0)), g, 1e-12);
    EXPECT_MATRIX_NEAR(compute_bias(arm, d, q, dq, kNoGravity), c, 1e-12);
    EXPECT_MATRIX_NEAR(compute_bias(arm, d, q, dq, Vector2(0.0, -g0)), c + g, 1e-12);
  }
}

TEST(Dynamics, KineticEnergyEqualsHalfQuadraticFormAndSumOverLinks) {
  std::mt19937 rng(11);
  for (const ArmModel& arm : test_arms()) {
    for (int trial = 0; trial < 10; ++trial) {
      const int n = arm.nq();
      const Eigen::VectorXd q = uniform_vec(rng, n, -kPi, kPi);
      const Eigen::VectorXd dq = uniform_vec(rng, n, -2.0, 2.0);
      ArmData d(arm);
      forward_kinematics(arm, d, q);
      const Eigen::MatrixXd M = compute_mass_matrix(arm, d);
      const double T = kinetic_energy(d, dq);
      EXPECT_NEAR(T, 0.5 * dq.dot(M * dq), 1e-12);
      // Independent: Σ ½ m_k |v_ck|² + ½ I_k ω_k², with v_ck = Σ_{j≤k} q̇_j ẑ × (c_k − o_j).
      double T_links = 0.0;
      double omega = 0.0;
      for (int k = 0; k < n; ++k) {
        const Link& link = arm.links[static_cast<std::size_t>(k)];
        omega += dq[k];
        const double th = d.link_angles[k];
        const Vector2 c_k =
            d.joint_positions.col(k) + link.com * Vector2(std::cos(th), std::sin(th));
        Vector2 v = Vector2::Zero();
        for (int j = 0; j <= k; ++j) {
          const Vector2 r = c_k - d.joint_positions.col(j);
          v += dq[j] * Vector2(-r.y(), r.x());
        }
        T_links += 0.5 * link.mass * v.squaredNorm() + 0.5 * link.inertia * omega * omega;
      }
      EXPECT_NEAR(T, T_links, 1e-11 * (1.0 + T_links)) << arm.name;
    }
  }
}

TEST(Dynamics, PaperArmMassMatrixAtInitialConfigurationIsTranslationInvariant) {
  // Arm 2 is arm 1 moved by 0.6 m along x: the CRBA about the world origin must not depend on
  // where the base sits.
  ArmModel a1 = paper_arm(0);
  ArmModel a2 = paper_arm(1);
  std::mt19937 rng(12);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = uniform_vec(rng, 3, -kPi, kPi);
    EXPECT_MATRIX_NEAR(mass_matrix(a1, q), mass_matrix(a2, q), 1e-12);
    ArmData d1(a1), d2(a2);
    EXPECT_MATRIX_NEAR(compute_gravity(a1, d1, q, kGravity), compute_gravity(a2, d2, q, kGravity),
                       1e-12);
  }
}

}  // namespace
}  // namespace coop
