// N arms with virtual sticks (include/coop/cooperative/cooperative_model.hpp).

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "coop/cooperative/system_model.hpp"
#include "coop/cooperative/grasp.hpp"
#include "support/compare.hpp"
#include "support/finite_difference.hpp"
#include "support/paper_fixture.hpp"

namespace coop {
namespace {

using test::paper_arm;
using test::paper_cooperative_model;
using test::paper_q0;

constexpr double kFdStep = 1e-6;
// Central differences, h = 1e-6, on O(1 m) smooth kinematics: truncation ~1e-13, round-off
// ~eps/h ~ 1e-10; 1e-8 leaves margin while a wrong entry would be off by O(0.1).
constexpr double kFdTol = 1e-8;

// A three-arm system mixing the paper arms and a redundant 4-link arm with a rotated base.
SystemModel three_arm_model() {
  SystemModel m;
  ArmModel a4;
  a4.name = "four";
  a4.base = Vector3(0.3, 1.2, -kPi / 2);
  a4.links = {{0.3, 0.15, 3.0, 0.05, 0.1},
              {0.25, 0.1, 2.0, 0.03, 0.1},
              {0.2, 0.1, 1.5, 0.02, 0.1},
              {0.15, 0.05, 1.0, 0.01, 0.1}};
  m.arms = {paper_arm(0), paper_arm(1), a4};
  m.sticks = {Vector2(0.1, 0.0), Vector2(0.1, 0.02), Vector2(-0.05, 0.08)};
  m.finalize();
  return m;
}

Eigen::VectorXd random_vec(std::mt19937& rng, int n, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  Eigen::VectorXd v(n);
  for (int k = 0; k < n; ++k) v[k] = u(rng);
  return v;
}

Eigen::VectorXd stick_poses(const SystemModel& m, const Eigen::VectorXd& q) {
  SystemData d(m);
  compute_stick_kinematics(m, d, q);
  return d.x_s;
}

Eigen::VectorXd object_variables(const SystemModel& m, const Eigen::VectorXd& q) {
  SystemData d(m);
  compute_stick_kinematics(m, d, q);
  return compute_object_variables(m, d);
}

// J_s = diag(J_1s, …, J_Ns) built explicitly.
Eigen::MatrixXd block_diagonal_stick_jacobian(const SystemModel& m,
                                              const SystemData& d) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3 * m.n_arms(), m.nq());
  for (int i = 0; i < m.n_arms(); ++i) {
    const auto iu = static_cast<std::size_t>(i);
    J.block(3 * i, m.joint_offset(i), 3, m.arms[iu].nq()) = d.J_s[iu];
  }
  return J;
}

TEST(SystemModel, JointBookkeeping) {
  const SystemModel m = three_arm_model();
  EXPECT_EQ(m.n_arms(), 3);
  EXPECT_EQ(m.nq(), 10);
  EXPECT_EQ(m.joint_offset(0), 0);
  EXPECT_EQ(m.joint_offset(1), 3);
  EXPECT_EQ(m.joint_offset(2), 6);
  EXPECT_EQ(m.U.rows(), 9);
  EXPECT_MATRIX_NEAR(m.U, decomposition_matrix(3), 0.0);
}

TEST(SystemModel, FinalizeRejectsStickCountMismatch) {
  SystemModel m = paper_cooperative_model();
  m.sticks.pop_back();
  EXPECT_THROW(m.finalize(), std::invalid_argument);
  SystemModel empty;
  EXPECT_THROW(empty.finalize(), std::invalid_argument);
}

TEST(SystemModel, PaperStickTipsAndObjectVariablesAtInitialConfiguration) {
  // docs/model.md §4: x_1s = (0.3, 0.5, 0), x_2s = (0.3, 0.5, π);
  // docs/model.md §6: x_a = (0.3, 0.5, π/2), x_r = (0, 0, π).
  const SystemModel m = paper_cooperative_model();
  SystemData d(m);
  compute_stick_kinematics(m, d, paper_q0());
  Eigen::VectorXd x_s_expected(6), x_o_expected(6);
  x_s_expected << 0.3, 0.5, 0.0, 0.3, 0.5, kPi;
  x_o_expected << 0.3, 0.5, kPi / 2, 0.0, 0.0, kPi;
  EXPECT_MATRIX_NEAR(d.x_s, x_s_expected, 1e-12);
  EXPECT_MATRIX_NEAR(compute_object_variables(m, d), x_o_expected, 1e-12);
  EXPECT_MATRIX_NEAR(d.x_o, x_o_expected, 1e-12);
}

TEST(SystemModel, StickJacobiansMatchFiniteDifferences) {
  std::mt19937 rng(41);
  for (const SystemModel& m : {paper_cooperative_model(), three_arm_model()}) {
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = random_vec(rng, m.nq(), -kPi, kPi);
      SystemData d(m);
      compute_stick_kinematics(m, d, q);
      const Eigen::MatrixXd J = block_diagonal_stick_jacobian(m, d);
      const Eigen::MatrixXd J_fd = test::central_difference(
          [&](const Eigen::VectorXd& x) { return stick_poses(m, x); }, q, kFdStep);
      EXPECT_MATRIX_NEAR(J, J_fd, kFdTol) << "N=" << m.n_arms() << " trial " << trial;
      EXPECT_GT((J - J_fd).cwiseAbs().maxCoeff(), 0.0);
    }
  }
}

TEST(SystemModel, ObjectVelocityIsDecompositionOfStickVelocities) {
  // ẋ_o = Uᵀ J_s q̇ equals the time derivative of compute_object_variables() along
  // q(t) = q0 + t·v, by central differences.
  std::mt19937 rng(42);
  for (const SystemModel& m : {paper_cooperative_model(), three_arm_model()}) {
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q0 =
          m.n_arms() == 2 && trial == 0 ? paper_q0() : random_vec(rng, m.nq(), -kPi, kPi);
      const Eigen::VectorXd v = random_vec(rng, m.nq(), -1.5, 1.5);
      SystemData d(m);
      compute_stick_kinematics(m, d, q0);
      StackedTaskVector v_s;
      stick_velocities(m, d, v, v_s);
      EXPECT_MATRIX_NEAR(v_s, Eigen::VectorXd(block_diagonal_stick_jacobian(m, d) * v), 1e-14);
      const Eigen::VectorXd dx_o = m.U.transpose() * v_s;
      const Eigen::VectorXd dx_o_fd =
          (object_variables(m, q0 + kFdStep * v) - object_variables(m, q0 - kFdStep * v)) /
          (2.0 * kFdStep);
      EXPECT_MATRIX_NEAR(dx_o, dx_o_fd, kFdTol) << "N=" << m.n_arms() << " trial " << trial;
    }
  }
}

TEST(SystemModel, StickWrenchTorquesAddJacobianTransposeProduct) {
  std::mt19937 rng(43);
  for (const SystemModel& m : {paper_cooperative_model(), three_arm_model()}) {
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::VectorXd q = random_vec(rng, m.nq(), -kPi, kPi);
      SystemData d(m);
      compute_stick_kinematics(m, d, q);
      const StackedTaskVector h_s = random_vec(rng, 3 * m.n_arms(), -50.0, 50.0);
      const Eigen::VectorXd tau0 = random_vec(rng, m.nq(), -10.0, 10.0);
      Eigen::VectorXd tau = tau0;
      add_stick_wrench_torques(m, d, h_s, tau);
      // "τ +=": the previous content is kept.
      const Eigen::VectorXd expected =
          tau0 + block_diagonal_stick_jacobian(m, d).transpose() * Eigen::VectorXd(h_s);
      EXPECT_MATRIX_NEAR(tau, expected, 1e-12);
    }
  }
}

TEST(SystemModel, StickWrenchTorquesArePowerDualToStickVelocities) {
  // τ = J_sᵀ h_s and v_s = J_s q̇ give τᵀ q̇ = h_sᵀ v_s.
  std::mt19937 rng(44);
  for (const SystemModel& m : {paper_cooperative_model(), three_arm_model()}) {
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = random_vec(rng, m.nq(), -kPi, kPi);
      const Eigen::VectorXd dq = random_vec(rng, m.nq(), -2.0, 2.0);
      SystemData d(m);
      compute_stick_kinematics(m, d, q);
      const StackedTaskVector h_s = random_vec(rng, 3 * m.n_arms(), -50.0, 50.0);
      Eigen::VectorXd tau = Eigen::VectorXd::Zero(m.nq());
      add_stick_wrench_torques(m, d, h_s, tau);
      StackedTaskVector v_s;
      stick_velocities(m, d, dq, v_s);
      // Power ~1e2 W, round-off ~1e-13.
      EXPECT_NEAR(tau.dot(dq), h_s.dot(v_s), 1e-10);
    }
  }
}

}  // namespace
}  // namespace coop
