// Per-arm inverse kinematics (include/coop/planning/chain_inverse_kinematics.hpp,
// docs/model.md §5.3): the pose solver on random targets of the Panda, the UR5e and a planar 4R
// arm; the velocity inversion against J⁺ (CompleteOrthogonalDecomposition) and against the planar
// inverse_velocity(); the null-space objectives, their gradients against finite differences of a
// different step, and their optima on the self-motion manifold; joint limits; singular poses.
// The allocation checks are in tests/sim/test_realtime.cpp (RealTime.ChainIkDoesNotAllocate).

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "coop/arm/urdf.hpp"
#include "coop/planning/chain_inverse_kinematics.hpp"
#include "support/compare.hpp"
#include "support/paper_fixture.hpp"

namespace coop {
namespace {

const std::string kRobots = std::string(COOP_SOURCE_DIR) + "/robots/";

ChainModel<Spatial> panda() { return load_urdf(kRobots + "panda.urdf", {}); }
ChainModel<Spatial> ur5e() { return load_urdf(kRobots + "ur5e.urdf", {}); }
ChainModel<Planar> planar_4r() { return to_chain(test::four_link_arm(Vector3(0.1, -0.2, 0.3))); }

// The planar 4R arm with the joint range [−2, 2] rad (the shipped arm has none).
ChainModel<Planar> planar_4r_limited() {
  ChainModel<Planar> m = planar_4r();
  for (ChainJoint<Planar>& j : m.joints) {
    j.limits.lower = -2.0;
    j.limits.upper = 2.0;
  }
  return m;
}

// Uniform in [lower + margin, upper − margin] ∩ [−π, π] per joint.
template <class S>
Eigen::VectorXd random_configuration(const ChainModel<S>& model, std::mt19937& rng, double margin) {
  Eigen::VectorXd q(model.nq());
  for (int i = 0; i < model.nq(); ++i) {
    const JointLimits& l = model.joints[static_cast<std::size_t>(i)].limits;
    const double lo = std::max(l.lower + margin, -kPi);
    const double hi = std::min(l.upper - margin, kPi);
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

template <class S>
Pose<S> tip_pose(const ChainModel<S>& model, const Eigen::VectorXd& q) {
  ChainData<S> d(model);
  forward_kinematics(model, d, q);
  return d.X_W_tip;
}

template <class S>
Eigen::MatrixXd tip_jacobian(const ChainModel<S>& model, const Eigen::VectorXd& q) {
  ChainData<S> d(model);
  forward_kinematics(model, d, q);
  return compute_tip_jacobian(model, d);
}

Eigen::MatrixXd pseudo_inverse(const Eigen::MatrixXd& J) {
  return J.completeOrthogonalDecomposition().pseudoInverse();
}

// (I − J⁺ J) v
Eigen::VectorXd project_null(const Eigen::MatrixXd& J, const Eigen::VectorXd& v) {
  return v - pseudo_inverse(J) * (J * v);
}

template <class S>
double limit_violation(const ChainModel<S>& model, const Eigen::VectorXd& q) {
  double worst = 0.0;
  for (int i = 0; i < model.nq(); ++i) {
    const JointLimits& l = model.joints[static_cast<std::size_t>(i)].limits;
    worst = std::max({worst, l.lower - q[i], q[i] - l.upper});
  }
  return worst;
}

template <class S>
double objective(const ChainModel<S>& model, const Eigen::VectorXd& q, NullSpaceObjective o) {
  ChainIkData<S> d(model);
  return null_space_objective(model, d, q, o);
}

template <class S>
Eigen::VectorXd gradient(const ChainModel<S>& model, const Eigen::VectorXd& q,
                         NullSpaceObjective o) {
  ChainIkData<S> d(model);
  return null_space_objective_gradient(model, d, q, o);
}

// 100 targets X_ref = FK(q_true), warm start q_true + U(−0.3, 0.3) per joint.
template <class S>
void expect_random_targets_converge(const ChainModel<S>& model, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> noise(-0.3, 0.3);
  ChainIkData<S> data(model);
  const ChainIkOptions options;
  double worst_error = 0.0;
  double worst_fk = 0.0;
  double worst_violation = -1.0;
  int worst_iterations = 0;
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXd q_true = random_configuration(model, rng, 0.3);
    const Pose<S> X_ref = tip_pose(model, q_true);
    Eigen::VectorXd q = q_true;
    for (int i = 0; i < q.size(); ++i) q[i] += noise(rng);
    const ClikResult r = solve_chain_ik(model, data, X_ref, q, options);
    EXPECT_EQ(r.status, Status::kOk) << model.name << " target " << k << ": |e| " << r.error_norm;
    const Pose<S> X = tip_pose(model, q);
    worst_error = std::max(worst_error, r.error_norm);
    worst_fk = std::max(
        {worst_fk, (X.p - X_ref.p).cwiseAbs().maxCoeff(), (X.R - X_ref.R).cwiseAbs().maxCoeff()});
    worst_violation = std::max(worst_violation, limit_violation(model, q));
    worst_iterations = std::max(worst_iterations, r.iterations);
  }
  std::printf("%s: worst |e|inf %.3g, worst |FK(q) - X_ref| %.3g, max iterations %d\n",
              model.name.c_str(), worst_error, worst_fk, worst_iterations);
  EXPECT_LE(worst_error, 1e-12);
  // |R − R_ref| entrywise ≤ |θ|₂ ≤ √3 |e|∞ for the rotation error θ: 1.73e-12.
  EXPECT_LE(worst_fk, 1.8e-12);
  EXPECT_LE(worst_violation, 0.0);  // respect_limits: every solution inside [lower, upper]
}

TEST(ChainIk, PandaConvergesOnRandomTargets) { expect_random_targets_converge(panda(), 1); }
TEST(ChainIk, Ur5eConvergesOnRandomTargets) { expect_random_targets_converge(ur5e(), 2); }
TEST(ChainIk, Planar4RConvergesOnRandomTargets) { expect_random_targets_converge(planar_4r(), 3); }

// J q̇ = V, and q̇ = J⁺ V for redundant arms, at random configurations with σ_min ≥ 0.05.
template <class S>
void expect_exact_velocity(const ChainModel<S>& model, unsigned seed, double tol_task,
                           double tol_min_norm) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ChainIkData<S> data(model);
  const ChainIkOptions options;
  double worst_task = 0.0;
  double worst_min_norm = 0.0;
  int used = 0;
  for (int k = 0; k < 200 && used < 100; ++k) {
    const Eigen::VectorXd q = random_configuration(model, rng, 0.0);
    typename S::Motion V;
    for (int i = 0; i < S::kDim; ++i) V[i] = u(rng);
    Eigen::VectorXd dq(model.nq());
    double sigma = 0.0;
    const Status s = chain_inverse_velocity(model, data, q, V, dq, options, &sigma);
    if (sigma < 0.05) continue;
    ++used;
    EXPECT_EQ(s, Status::kOk);
    const Eigen::MatrixXd J = tip_jacobian(model, q);
    worst_task = std::max(worst_task, (J * dq - V).cwiseAbs().maxCoeff());
    worst_min_norm = std::max(worst_min_norm, (dq - pseudo_inverse(J) * V).cwiseAbs().maxCoeff());
  }
  std::printf("%s: %d configurations, worst |J dq - V| %.3g, worst |dq - J+ V| %.3g\n",
              model.name.c_str(), used, worst_task, worst_min_norm);
  EXPECT_GE(used, 50);
  EXPECT_LE(worst_task, tol_task);
  EXPECT_LE(worst_min_norm, tol_min_norm);
}

// Measured |J q̇ − V|∞ ≤ 4.9e-14 and |q̇ − J⁺ V|∞ ≤ 2.4e-13 at σ_min ≥ 0.05.
TEST(ChainInverseVelocity, SolvesTheTaskWithTheMinimumNorm) {
  expect_exact_velocity(panda(), 11, 1e-12, 1e-12);
  expect_exact_velocity(ur5e(), 12, 1e-12, 1e-12);
  expect_exact_velocity(planar_4r(), 13, 1e-12, 1e-12);
}

// With an objective, J q̇ is still V, q̇ − q̇₀ lies in the null space, and ∇wᵀ q̇ grows by
// k ∇wᵀ P ∇w > 0.
template <class S>
void expect_null_space_term(const ChainModel<S>& model, NullSpaceObjective o, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ChainIkData<S> data(model);
  ChainIkOptions off;
  ChainIkOptions on;
  on.objective = o;
  double worst_task = 0.0;
  double worst_rate = 0.0;
  int used = 0;
  for (int k = 0; k < 100 && used < 30; ++k) {
    const Eigen::VectorXd q = random_configuration(model, rng, 0.1);
    typename S::Motion V;
    for (int i = 0; i < S::kDim; ++i) V[i] = u(rng);
    Eigen::VectorXd dq0(model.nq());
    Eigen::VectorXd dq1(model.nq());
    double sigma = 0.0;
    ASSERT_EQ(chain_inverse_velocity(model, data, q, V, dq0, off, &sigma), Status::kOk);
    if (sigma < 0.05) continue;
    ++used;
    ASSERT_EQ(chain_inverse_velocity(model, data, q, V, dq1, on), Status::kOk);
    const Eigen::MatrixXd J = tip_jacobian(model, q);
    const Eigen::VectorXd g = gradient(model, q, o);
    worst_task = std::max(worst_task, (J * dq1 - V).cwiseAbs().maxCoeff());
    const double gain = on.objective_gain * g.dot(project_null(J, g));
    EXPECT_GT(gain, 0.0);
    EXPECT_GE(g.dot(dq1), g.dot(dq0));
    worst_rate = std::max(worst_rate, std::abs(g.dot(dq1) - g.dot(dq0) - gain) / gain);
  }
  std::printf(
      "%s objective %d: worst |J dq - V| %.3g, worst relative error of the rate gain %.3g\n",
      model.name.c_str(), static_cast<int>(o), worst_task, worst_rate);
  EXPECT_GE(used, 20);
  EXPECT_LE(worst_task, 1e-12);
  // Measured 9.4e-10 (Panda, manipulability): P of the LDLT solve against P of J⁺.
  EXPECT_LE(worst_rate, 1e-8);
}

TEST(ChainInverseVelocity, NullSpaceTermKeepsTheTaskAndRaisesTheObjective) {
  expect_null_space_term(panda(), NullSpaceObjective::kManipulability, 21);
  expect_null_space_term(panda(), NullSpaceObjective::kJointCentring, 22);
  expect_null_space_term(planar_4r(), NullSpaceObjective::kManipulability, 23);
  expect_null_space_term(planar_4r_limited(), NullSpaceObjective::kJointCentring, 24);
}

// Without objective the planar case is inverse_velocity(), including its damped branch.
TEST(ChainInverseVelocity, PlanarReproducesInverseVelocity) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  int damped = 0;
  for (const ChainModel<Planar>& model : {planar_4r(), to_chain(test::paper_arm(1))}) {
    ChainIkData<Planar> data(model);
    ChainData<Planar> reference(model);
    const ChainIkOptions options;
    for (int k = 0; k < 200; ++k) {
      Eigen::VectorXd q = random_configuration(model, rng, 0.0);
      if (k % 10 == 0) q.tail(model.nq() - 1) *= 1e-4;  // near the straight arm: damped
      const Vector3 V(u(rng), u(rng), u(rng));
      Eigen::VectorXd dq(model.nq());
      JointVector dq_ref;
      double sigma = 0.0;
      double sigma_ref = 0.0;
      const Status s = chain_inverse_velocity(model, data, q, V, dq, options, &sigma);
      const Status s_ref = inverse_velocity(model, reference, q, V, dq_ref, {}, &sigma_ref);
      EXPECT_EQ(s, s_ref);
      EXPECT_EQ(sigma, sigma_ref);
      damped += s == Status::kDamped ? 1 : 0;
      worst = std::max(worst, (dq - dq_ref).cwiseAbs().maxCoeff() / dq_ref.cwiseAbs().maxCoeff());
    }
  }
  std::printf("planar: worst relative |dq - inverse_velocity| %.3g, %d damped\n", worst, damped);
  EXPECT_GE(damped, 20);
  EXPECT_LE(worst, 1e-15);
}

// The manipulability gradient (central differences, h = 1e-6) against central differences of
// w with h = 1e-4, and the analytic centring gradient against the same.
template <class S>
void expect_gradient_matches(const ChainModel<S>& model, NullSpaceObjective o, unsigned seed,
                             double tol) {
  std::mt19937 rng(seed);
  constexpr double h = 1e-4;
  double worst = 0.0;
  double smallest_change = 1e300;
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = random_configuration(model, rng, 0.1);
    const Eigen::VectorXd g = gradient(model, q, o);
    Eigen::VectorXd fd(model.nq());
    for (int i = 0; i < model.nq(); ++i) {
      Eigen::VectorXd qp = q;
      Eigen::VectorXd qm = q;
      qp[i] += h;
      qm[i] -= h;
      fd[i] = (objective(model, qp, o) - objective(model, qm, o)) / (2.0 * h);
    }
    const double scale = std::max(1.0, g.cwiseAbs().maxCoeff());
    worst = std::max(worst, (g - fd).cwiseAbs().maxCoeff() / scale);
    smallest_change = std::min(smallest_change, (g - fd).cwiseAbs().maxCoeff());
    EXPECT_GT(g.cwiseAbs().maxCoeff(), 1e-3);
  }
  std::printf("%s objective %d: worst |grad - FD(h=1e-4)| %.3g\n", model.name.c_str(),
              static_cast<int>(o), worst);
  EXPECT_LE(worst, tol);
  if (o == NullSpaceObjective::kManipulability) {
    EXPECT_GT(smallest_change, 0.0);  // two different differences, not the same numbers
  }
}

TEST(NullSpaceObjective, GradientsMatchFiniteDifferences) {
  // The O(h²) error of the h = 1e-4 differences dominates: measured 3.8e-9 (Panda), 4.7e-8 (4R).
  expect_gradient_matches(panda(), NullSpaceObjective::kManipulability, 41, 1e-7);
  expect_gradient_matches(planar_4r(), NullSpaceObjective::kManipulability, 42, 1e-7);
  // w is quadratic: the differences are exact up to round-off, measured 6.4e-14.
  expect_gradient_matches(panda(), NullSpaceObjective::kJointCentring, 43, 1e-12);
  expect_gradient_matches(planar_4r_limited(), NullSpaceObjective::kJointCentring, 44, 1e-12);
}

// solve_chain_ik with an objective ends at the maximum of w on the self-motion manifold:
// w ≥ w of the plain solution, P ∇w ≈ 0, the task still solved.
template <class S>
void expect_null_space_optimum(const ChainModel<S>& model, NullSpaceObjective o, double gain,
                               unsigned seed, double tol_projected) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> noise(-0.3, 0.3);
  ChainIkData<S> data(model);
  ChainIkOptions plain;
  ChainIkOptions with;
  with.objective = o;
  with.objective_gain = gain;
  with.max_iterations = 5000;
  double worst_projected = 0.0;
  double least_gain = 1e300;
  int most_iterations = 0;
  int most_held = 0;
  for (int k = 0; k < 10; ++k) {
    const Eigen::VectorXd q_true = random_configuration(model, rng, 0.4);
    const Pose<S> X_ref = tip_pose(model, q_true);
    Eigen::VectorXd start = q_true;
    for (int i = 0; i < start.size(); ++i) start[i] += noise(rng);
    Eigen::VectorXd q0 = start;
    Eigen::VectorXd q1 = start;
    ASSERT_EQ(solve_chain_ik(model, data, X_ref, q0, plain).status, Status::kOk);
    const ClikResult r = solve_chain_ik(model, data, X_ref, q1, with);
    ASSERT_EQ(r.status, Status::kOk) << "target " << k;
    EXPECT_LE(r.error_norm, 1e-12);
    EXPECT_LT(r.iterations, with.max_iterations);  // ended by |α P ∇w|∞ ≤ 1e-10, not the cap
    // The joints at a limit are held: P ∇w over the free joints.
    Eigen::MatrixXd J = tip_jacobian(model, q1);
    Eigen::VectorXd g = gradient(model, q1, o);
    int held = 0;
    for (int i = 0; i < model.nq(); ++i) {
      const JointLimits& l = model.joints[static_cast<std::size_t>(i)].limits;
      if (q1[i] - l.lower <= 1e-9 || l.upper - q1[i] <= 1e-9) {
        J.col(i).setZero();
        g[i] = 0.0;
        ++held;
      }
    }
    most_held = std::max(most_held, held);
    const double w0 = objective(model, q0, o);
    const double w1 = objective(model, q1, o);
    EXPECT_GE(w1, w0) << "target " << k;
    least_gain = std::min(least_gain, w1 - w0);
    worst_projected = std::max(worst_projected, project_null(J, g).cwiseAbs().maxCoeff());
    most_iterations = std::max(most_iterations, r.iterations);
  }
  std::printf(
      "%s objective %d, gain %g: worst |P grad w| %.3g, least w1 - w0 %.3g, max iterations %d\n",
      model.name.c_str(), static_cast<int>(o), gain, worst_projected, least_gain, most_iterations);
  EXPECT_LE(worst_projected, tol_projected);
}

// The gains: measured rates (iterations to the criterion) for α ∈ {2, 5, 10, 20}, the largest
// α that converges on all ten targets within 5000 iterations without hitting the cap. The
// criterion |α P ∇w|∞ ≤ 1e-10 bounds |P ∇w|∞ by 1e-10/α; the tolerance is twice that (the test
// projects with J⁺ of CompleteOrthogonalDecomposition, the solver with λ = 1e-6). Measured:
// 4R 5.2e-12 (158 iterations), Panda 4.3e-11 (2749).
TEST(ChainIk, ManipulabilityObjectiveReachesTheSelfMotionOptimum) {
  expect_null_space_optimum(planar_4r(), NullSpaceObjective::kManipulability, 20.0, 51, 1e-11);
  expect_null_space_optimum(panda(), NullSpaceObjective::kManipulability, 2.0, 52, 1e-10);
}

// w1 ≥ w0: the weighted distance of the joints from their range centres is smaller with the
// objective. Measured |P ∇w|∞: Panda 1.0e-11 (α = 10, 1410 iterations), 4R 4.9e-12 (α = 20,
// 453).
TEST(ChainIk, JointCentringObjectiveMovesJointsTowardTheCentre) {
  expect_null_space_optimum(panda(), NullSpaceObjective::kJointCentring, 10.0, 61, 2e-11);
  expect_null_space_optimum(planar_4r_limited(), NullSpaceObjective::kJointCentring, 20.0, 62,
                            1e-11);
}

// Panda: a target made with joint 4 at +0.8 rad, beyond its upper limit −0.0698, is unreachable
// from starts inside the limits; without the limits the same starts reach it.
TEST(ChainIk, TargetBeyondAJointLimitIsUnreachable) {
  const ChainModel<Spatial> model = panda();
  const double upper = model.joints[3].limits.upper;
  std::mt19937 rng(71);
  std::uniform_real_distribution<double> noise(-0.2, 0.2);
  ChainIkData<Spatial> data(model);
  ChainIkOptions limited;
  ChainIkOptions unlimited;
  unlimited.respect_limits = false;
  int reached_without_limits = 0;
  for (int k = 0; k < 10; ++k) {
    Eigen::VectorXd q_true = random_configuration(model, rng, 0.3);
    q_true[3] = 0.8;
    const Pose<Spatial> X_ref = tip_pose(model, q_true);
    Eigen::VectorXd q = q_true;
    for (int i = 0; i < q.size(); ++i) q[i] += noise(rng);
    Eigen::VectorXd q_free = q;
    const ClikResult r = solve_chain_ik(model, data, X_ref, q, limited);
    EXPECT_EQ(r.status, Status::kUnreachable) << "target " << k << ": |e| " << r.error_norm;
    EXPECT_GT(r.error_norm, 1e-3);
    EXPECT_LE(limit_violation(model, q), 0.0);
    EXPECT_LE(upper - q[3], 1e-9);  // held at the limit (within the solver's 1e-9 slack)
    const ClikResult r_free = solve_chain_ik(model, data, X_ref, q_free, unlimited);
    if (r_free.status == Status::kOk) {
      ++reached_without_limits;
      EXPECT_GT(q_free[3], upper);
    }
  }
  EXPECT_GE(reached_without_limits, 8);
}

TEST(ChainIk, TargetInsideTheLimitsIsSolvedWithinThem) {
  // Targets near the limits (margin 0.05 rad), starts pushed outward past them.
  const ChainModel<Spatial> model = panda();
  std::mt19937 rng(72);
  std::uniform_real_distribution<double> noise(-0.3, 0.3);
  ChainIkData<Spatial> data(model);
  const ChainIkOptions options;
  int ok_count = 0;
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd q_true = random_configuration(model, rng, 0.05);
    const Pose<Spatial> X_ref = tip_pose(model, q_true);
    Eigen::VectorXd q = q_true;
    for (int i = 0; i < q.size(); ++i) q[i] += noise(rng);
    const ClikResult r = solve_chain_ik(model, data, X_ref, q, options);
    EXPECT_LE(limit_violation(model, q), 0.0);
    if (r.status == Status::kOk) {
      ++ok_count;
      EXPECT_LE(r.error_norm, 1e-12);
    }
  }
  std::printf("panda near the limits: %d of 50 solved\n", ok_count);
  EXPECT_GE(ok_count, 45);
}

// Straight arms: σ_min ≈ 0, the damping is on, q̇ is finite and |q̇|₂ ≤ |V|₂ / (2 λ).
template <class S>
void expect_damped(const ChainModel<S>& model, const Eigen::VectorXd& q,
                   const typename S::Motion& V) {
  ChainIkData<S> data(model);
  ChainIkOptions options;
  Eigen::VectorXd dq(model.nq());
  double sigma = 1.0;
  EXPECT_EQ(chain_inverse_velocity(model, data, q, V, dq, options, &sigma), Status::kDamped);
  EXPECT_LT(sigma, 1e-6);
  EXPECT_TRUE(dq.allFinite());
  const double lambda = options.velocity.max_damping * std::sqrt(1.0 - std::pow(sigma / 1e-3, 2));
  EXPECT_LE(dq.norm(), V.norm() / (2.0 * lambda) * (1.0 + 1e-12));
  options.objective = NullSpaceObjective::kManipulability;
  EXPECT_EQ(chain_inverse_velocity(model, data, q, V, dq, options), Status::kDamped);
  EXPECT_TRUE(dq.allFinite());
  std::printf("%s straight: sigma_min %.3g, |dq| %.3g\n", model.name.c_str(), sigma, dq.norm());
}

TEST(ChainInverseVelocity, StraightArmIsDampedAndFinite) {
  expect_damped(planar_4r(), Eigen::VectorXd::Zero(4), Vector3(1.0, 0.5, -0.3));
  Eigen::VectorXd q_panda = Eigen::VectorXd::Zero(7);  // joints 1, 3, 5, 7 on one vertical axis
  Eigen::Matrix<double, 6, 1> V;
  V << 0.3, -0.2, 0.1, 0.5, 0.4, -0.6;
  expect_damped(panda(), q_panda, V);
  Eigen::VectorXd q_ur = Eigen::VectorXd::Zero(6);
  q_ur << 0.3, -1.0, 0.0, -1.2, 0.7, 0.1;  // elbow straight
  expect_damped(ur5e(), q_ur, V);
}

}  // namespace
}  // namespace coop
