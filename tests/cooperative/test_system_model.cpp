// N arms with virtual sticks (include/coop/cooperative/system_model.hpp), planar and spatial.

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/arm/urdf.hpp"
#include "coop/cooperative/grasp.hpp"
#include "coop/cooperative/object_variables.hpp"
#include "coop/cooperative/system_model.hpp"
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
  m.sticks = {planar_pose(0.1, 0.0, 0.0), planar_pose(0.1, 0.02, kPi), planar_pose(-0.05, 0.08, 1.0)};
  m.finalize();
  return m;
}

// Two spatial arms: a Panda and a UR5e from robots/, the UR5e's base placed 0.8 m away and
// turned, sticks with general rotations.
SpatialSystemModel spatial_model() {
  const std::string robots = std::string(COOP_SOURCE_DIR) + "/robots/";
  SpatialSystemModel m;
  UrdfOptions panda;
  panda.tip = "panda_link8";
  UrdfOptions ur;
  ur.tip = "tool0";
  ur.placement = pose_from_xyz_rpy(Eigen::Vector3d(0.8, 0.1, 0.0), Eigen::Vector3d(0.0, 0.0, 2.5));
  m.arms = {load_urdf(robots + "panda.urdf", panda), load_urdf(robots + "ur5e.urdf", ur)};
  m.sticks = {pose_from_xyz_rpy(Eigen::Vector3d(0.0, 0.0, 0.1), Eigen::Vector3d(0.3, -0.2, 0.1)),
              pose_from_xyz_rpy(Eigen::Vector3d(0.05, 0.0, 0.12), Eigen::Vector3d(2.9, 0.1, -0.4))};
  m.finalize();
  return m;
}

Eigen::VectorXd random_vec(std::mt19937& rng, int n, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  Eigen::VectorXd v(n);
  for (int k = 0; k < n; ++k) v[k] = u(rng);
  return v;
}

// ∂X_is/∂q_k as a world twist (ṗ, ω) by central differences: ((p₊ − p₋)/2h, log(R₊ R₋ᵀ)/2h).
template <class S>
Eigen::MatrixXd stick_jacobian_fd(const SystemModelTpl<S>& m, const Eigen::VectorXd& q) {
  constexpr int d = S::kDim;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(d * m.n_arms(), m.nq());
  SystemDataTpl<S> plus(m), minus(m);
  for (int k = 0; k < m.nq(); ++k) {
    Eigen::VectorXd qp = q, qm = q;
    qp[k] += kFdStep;
    qm[k] -= kFdStep;
    compute_stick_kinematics(m, plus, qp);
    compute_stick_kinematics(m, minus, qm);
    for (int i = 0; i < m.n_arms(); ++i) {
      const auto iu = static_cast<std::size_t>(i);
      const Pose<S>& a = plus.X_s[iu];
      const Pose<S>& b = minus.X_s[iu];
      const typename S::Vector v = (a.p - b.p) / (2.0 * kFdStep);
      const typename S::Angular w = S::rotation_log(a.R * b.R.transpose()) / (2.0 * kFdStep);
      for (int r = 0; r < S::kLinear; ++r) J(d * i + r, k) = v[r];
      for (int r = 0; r < S::kAngular; ++r) J(d * i + S::kLinear + r, k) = w[r];
    }
  }
  return J;
}

// Planar x_o = (p_a, φ_a, p_r,k, φ_r,k) of compute_object_variables' poses.
Eigen::VectorXd planar_object_variables(const SystemModel& m, const Eigen::VectorXd& q) {
  SystemData d(m);
  compute_stick_kinematics(m, d, q);
  Eigen::VectorXd x(3 * m.n_arms());
  const Pose<Planar> X_a = absolute_pose<Planar>(d.X_s);
  x << X_a.p, Planar::rotation_log(X_a.R), Eigen::VectorXd::Zero(3 * (m.n_arms() - 1));
  for (int k = 1; k < m.n_arms(); ++k) {
    const Pose<Planar> X_r = relative_pose<Planar>(d.X_s[0], d.X_s[static_cast<std::size_t>(k)]);
    x.segment<2>(3 * k) = X_r.p;
    x[3 * k + 2] = Planar::rotation_log(X_r.R)[0];
  }
  return x;
}

// J_s = diag(J_1s, …, J_Ns) built explicitly.
template <class S>
Eigen::MatrixXd block_diagonal_stick_jacobian(const SystemModelTpl<S>& m,
                                              const SystemDataTpl<S>& d) {
  constexpr int dim = S::kDim;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(dim * m.n_arms(), m.nq());
  for (int i = 0; i < m.n_arms(); ++i) {
    const auto iu = static_cast<std::size_t>(i);
    J.block(dim * i, m.joint_offset(i), dim, m.arms[iu].nq()) = d.J_s[iu];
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

TEST(SystemModel, PaperStickTipsCoincideAtTheInitialConfiguration) {
  // docs/model.md §4: both stick tips at (0.3, 0.5), hand 1 along +x, hand 2 along −x, stick 2
  // a half turn: both stick-tip frames are the object frame, x_o = (0.3, 0.5, 0, 0, 0, 0).
  const SystemModel m = paper_cooperative_model();
  SystemData d(m);
  compute_stick_kinematics(m, d, paper_q0());
  for (const Pose<Planar>& X : d.X_s) {
    EXPECT_MATRIX_NEAR(X.p, Vector2(0.3, 0.5), 1e-12);
    EXPECT_MATRIX_NEAR(X.R, Matrix2::Identity(), 1e-12);
  }
  EXPECT_NEAR(d.x_tip[1].z(), kPi, 1e-12);
  Eigen::VectorXd x_o_expected(6);
  x_o_expected << 0.3, 0.5, 0.0, 0.0, 0.0, 0.0;
  EXPECT_MATRIX_NEAR(planar_object_variables(m, paper_q0()), x_o_expected, 1e-12);
}

TEST(SystemModel, FinalizeRejectsSticksThatAreNotRigidTransforms) {
  SystemModel m = paper_cooperative_model();
  m.sticks[1].R(0, 0) = 0.5;
  EXPECT_THROW(m.finalize(), std::invalid_argument);
  SpatialSystemModel s = spatial_model();
  s.sticks[0].R = -s.sticks[0].R;  // a reflection: orthogonal, det −1
  EXPECT_THROW(s.finalize(), std::invalid_argument);
}

template <class S>
void check_stick_jacobians(const SystemModelTpl<S>& m, unsigned seed) {
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = random_vec(rng, m.nq(), -kPi, kPi);
    SystemDataTpl<S> d(m);
    compute_stick_kinematics(m, d, q);
    const Eigen::MatrixXd J = block_diagonal_stick_jacobian(m, d);
    const Eigen::MatrixXd J_fd = stick_jacobian_fd(m, q);
    EXPECT_MATRIX_NEAR(J, J_fd, kFdTol) << "N=" << m.n_arms() << " trial " << trial;
    EXPECT_GT((J - J_fd).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(SystemModel, StickJacobiansMatchFiniteDifferences) {
  check_stick_jacobians(paper_cooperative_model(), 41);
  check_stick_jacobians(three_arm_model(), 45);
  check_stick_jacobians(spatial_model(), 46);
}

TEST(SystemModel, SpatialStickTipsAreTheTipFramesTimesTheSticks) {
  // X_is = X_i stick_i, with X_i from the arm's own forward kinematics.
  const SpatialSystemModel m = spatial_model();
  SpatialSystemData d(m);
  std::mt19937 rng(47);
  const Eigen::VectorXd q = random_vec(rng, m.nq(), -kPi, kPi);
  compute_stick_kinematics(m, d, q);
  for (int i = 0; i < 2; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    ChainData<Spatial> arm(m.arms[iu]);
    forward_kinematics(m.arms[iu], arm, q.segment(m.joint_offset(i), m.arms[iu].nq()));
    const Eigen::Vector3d p = arm.X_W_tip.R * m.sticks[iu].p + arm.X_W_tip.p;
    EXPECT_MATRIX_NEAR(d.X_s[iu].p, p, 1e-15);
    EXPECT_MATRIX_NEAR(d.X_s[iu].R, Eigen::Matrix3d(arm.X_W_tip.R * m.sticks[iu].R), 1e-15);
  }
}

TEST(SystemModel, ObjectVelocityIsDecompositionOfStickVelocities) {
  // ẋ_o = Uᵀ J_s q̇ equals the time derivative of the absolute and relative poses' coordinates
  // along q(t) = q0 + t·v, by central differences (planar: rotations commute, so this holds at
  // any configuration; in space only where the frames coincide, tests/cooperative/
  // test_object_variables.cpp).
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
      const Eigen::VectorXd dx_o_fd = (planar_object_variables(m, q0 + kFdStep * v) -
                                       planar_object_variables(m, q0 - kFdStep * v)) /
                                      (2.0 * kFdStep);
      EXPECT_MATRIX_NEAR(dx_o, dx_o_fd, kFdTol) << "N=" << m.n_arms() << " trial " << trial;
    }
  }
}

template <class S>
void check_stick_wrench_torques(const SystemModelTpl<S>& m, unsigned seed) {
  std::mt19937 rng(seed);
  {
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::VectorXd q = random_vec(rng, m.nq(), -kPi, kPi);
      SystemDataTpl<S> d(m);
      compute_stick_kinematics(m, d, q);
      const StackedMotion<S> h_s = random_vec(rng, S::kDim * m.n_arms(), -50.0, 50.0);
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

TEST(SystemModel, StickWrenchTorquesAddJacobianTransposeProduct) {
  check_stick_wrench_torques(paper_cooperative_model(), 43);
  check_stick_wrench_torques(three_arm_model(), 48);
  check_stick_wrench_torques(spatial_model(), 49);
}

template <class S>
void check_power_duality(const SystemModelTpl<S>& m, unsigned seed) {
  // τ = J_sᵀ h_s and v_s = J_s q̇ give τᵀ q̇ = h_sᵀ v_s.
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = random_vec(rng, m.nq(), -kPi, kPi);
    const Eigen::VectorXd dq = random_vec(rng, m.nq(), -2.0, 2.0);
    SystemDataTpl<S> d(m);
    compute_stick_kinematics(m, d, q);
    const StackedMotion<S> h_s = random_vec(rng, S::kDim * m.n_arms(), -50.0, 50.0);
    Eigen::VectorXd tau = Eigen::VectorXd::Zero(m.nq());
    add_stick_wrench_torques(m, d, h_s, tau);
    StackedMotion<S> v_s;
    stick_velocities(m, d, dq, v_s);
    // Power ~1e2 W, round-off ~1e-13.
    EXPECT_NEAR(tau.dot(dq), h_s.dot(v_s), 1e-10);
  }
}

TEST(SystemModel, StickWrenchTorquesArePowerDualToStickVelocities) {
  check_power_duality(paper_cooperative_model(), 44);
  check_power_duality(three_arm_model(), 50);
  check_power_duality(spatial_model(), 51);
}

}  // namespace
}  // namespace coop
