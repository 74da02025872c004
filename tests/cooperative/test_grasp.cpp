// Grasp matrix and symmetric absolute/relative decomposition (include/coop/cooperative/grasp.hpp).

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <random>
#include <stdexcept>

#include "coop/cooperative/grasp.hpp"
#include "support/compare.hpp"

namespace coop {
namespace {

// All entries are 0, ±1, ±1/N: products of these are exact or within a few ulps.
constexpr double kExactTol = 1e-14;

Eigen::VectorXd random_vec(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  Eigen::VectorXd v(n);
  for (int k = 0; k < n; ++k) v[k] = u(rng);
  return v;
}

TEST(Grasp, MatrixShapesForOneToFourArms) {
  for (int n = 1; n <= 4; ++n) {
    EXPECT_EQ(grasp_matrix(n).rows(), 3);
    EXPECT_EQ(grasp_matrix(n).cols(), 3 * n);
    EXPECT_EQ(grasp_pseudoinverse(n).rows(), 3 * n);
    EXPECT_EQ(grasp_pseudoinverse(n).cols(), 3);
    EXPECT_EQ(internal_basis(n).rows(), 3 * n);
    EXPECT_EQ(internal_basis(n).cols(), 3 * (n - 1));
    EXPECT_EQ(decomposition_matrix(n).rows(), 3 * n);
    EXPECT_EQ(decomposition_matrix(n).cols(), 3 * n);
  }
}

TEST(Grasp, GraspMatrixIsRowOfIdentities) {
  for (int n = 1; n <= 4; ++n) {
    const Eigen::MatrixXd W = grasp_matrix(n);
    for (int i = 0; i < n; ++i) {
      EXPECT_MATRIX_NEAR(W.block(0, 3 * i, 3, 3), Matrix3::Identity(), 0.0) << "N=" << n;
    }
  }
}

TEST(Grasp, PseudoinverseIsRightInverseAndMoorePenrose) {
  for (int n = 1; n <= 4; ++n) {
    const Eigen::MatrixXd W = grasp_matrix(n);
    const Eigen::MatrixXd Wp = grasp_pseudoinverse(n);
    EXPECT_MATRIX_NEAR(W * Wp, Matrix3::Identity(), kExactTol) << "N=" << n;
    // Moore–Penrose conditions: W† W is symmetric and W† W W† = W†.
    const Eigen::MatrixXd P = Wp * W;
    EXPECT_MATRIX_NEAR(P, P.transpose(), kExactTol);
    EXPECT_MATRIX_NEAR(P * Wp, Wp, kExactTol);
    // Explicitly W† = (1/N)(I; …; I).
    for (int i = 0; i < n; ++i) {
      EXPECT_MATRIX_NEAR(Wp.block(3 * i, 0, 3, 3), Matrix3::Identity() / n, kExactTol);
    }
  }
}

TEST(Grasp, InternalBasisSpansNullSpaceOfGraspMatrix) {
  for (int n = 1; n <= 4; ++n) {
    const Eigen::MatrixXd W = grasp_matrix(n);
    const Eigen::MatrixXd V = internal_basis(n);
    if (n > 1) {
      EXPECT_MATRIX_NEAR(W * V, Eigen::MatrixXd::Zero(3, 3 * (n - 1)), 0.0) << "N=" << n;
      // Full column rank: V spans the whole 3(N−1)-dimensional null space.
      EXPECT_EQ(Eigen::FullPivLU<Eigen::MatrixXd>(V).rank(), 3 * (n - 1));
    }
    // Column block k = −I on arm 1, +I on arm k+1, zero elsewhere.
    for (int k = 0; k + 1 < n; ++k) {
      for (int i = 0; i < n; ++i) {
        const Matrix3 expected = i == 0 ? Matrix3(-Matrix3::Identity())
                                 : i == k + 1 ? Matrix3(Matrix3::Identity())
                                              : Matrix3(Matrix3::Zero());
        EXPECT_MATRIX_NEAR(V.block(3 * i, 3 * k, 3, 3), expected, 0.0) << "N=" << n;
      }
    }
  }
}

TEST(Grasp, DecompositionMatrixIsInvertibleAndStacksPseudoinverseAndBasis) {
  for (int n = 1; n <= 4; ++n) {
    const Eigen::MatrixXd U = decomposition_matrix(n);
    const Eigen::MatrixXd Wp = grasp_pseudoinverse(n);
    const Eigen::MatrixXd V = internal_basis(n);
    EXPECT_MATRIX_NEAR(U.leftCols(3), Wp, 0.0);
    if (n > 1) {
      EXPECT_MATRIX_NEAR(U.rightCols(3 * (n - 1)), V, 0.0);
    }
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(U);
    EXPECT_TRUE(lu.isInvertible()) << "N=" << n;
    EXPECT_GT(std::abs(U.determinant()), 1e-6) << "N=" << n;
    EXPECT_MATRIX_NEAR(Eigen::MatrixXd(U * lu.inverse()), Eigen::MatrixXd::Identity(3 * n, 3 * n),
                       1e-13);
    // W U = (I 0): h_a = W h_s recovers exactly the absolute part of h_o.
    Eigen::MatrixXd WU_expected = Eigen::MatrixXd::Zero(3, 3 * n);
    WU_expected.leftCols(3).setIdentity();
    EXPECT_MATRIX_NEAR(grasp_matrix(n) * U, WU_expected, kExactTol);
  }
}

TEST(Grasp, TwoArmExplicitForm) {
  // Spec §4: V = (−I; I), h_1s = ½h_a − h_r, h_2s = ½h_a + h_r, v_a = ½(v_1s + v_2s),
  // v_r = v_2s − v_1s.
  Eigen::MatrixXd V_expected(6, 3);
  V_expected << -Matrix3::Identity(), Matrix3::Identity();
  EXPECT_MATRIX_NEAR(internal_basis(2), V_expected, 0.0);

  const Eigen::MatrixXd U = decomposition_matrix(2);
  std::mt19937 rng(21);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd h_o = random_vec(rng, 6);
    const Vector3 h_a = h_o.head<3>(), h_r = h_o.tail<3>();
    const Eigen::VectorXd h_s = U * h_o;
    EXPECT_MATRIX_NEAR(h_s.head<3>(), Vector3(0.5 * h_a - h_r), kExactTol * 10);
    EXPECT_MATRIX_NEAR(h_s.tail<3>(), Vector3(0.5 * h_a + h_r), kExactTol * 10);

    const Eigen::VectorXd v_s = random_vec(rng, 6);
    const Eigen::VectorXd v_o = U.transpose() * v_s;
    EXPECT_MATRIX_NEAR(v_o.head<3>(), Vector3(0.5 * (v_s.head<3>() + v_s.tail<3>())),
                       kExactTol * 10);
    EXPECT_MATRIX_NEAR(v_o.tail<3>(), Vector3(v_s.tail<3>() - v_s.head<3>()), kExactTol * 10);
  }
}

TEST(Grasp, PowerDualityBetweenStickAndObjectSpaces) {
  // h_s = U h_o and v_o = Uᵀ v_s give h_sᵀ v_s = h_oᵀ v_o (Eqs. (2)–(4)).
  std::mt19937 rng(22);
  for (int n = 1; n <= 4; ++n) {
    const Eigen::MatrixXd U = decomposition_matrix(n);
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd h_o = random_vec(rng, 3 * n);
      const Eigen::VectorXd v_s = random_vec(rng, 3 * n);
      const Eigen::VectorXd h_s = U * h_o;
      const Eigen::VectorXd v_o = U.transpose() * v_s;
      // Terms ~1e2 summed over ≤ 12 entries: round-off ~1e-12.
      EXPECT_NEAR(h_s.dot(v_s), h_o.dot(v_o), 1e-10) << "N=" << n;
    }
  }
}

TEST(Grasp, RejectsInvalidArmCounts) {
  EXPECT_THROW(grasp_matrix(0), std::invalid_argument);
  EXPECT_THROW(grasp_matrix(kMaxArms + 1), std::invalid_argument);
  EXPECT_THROW(internal_basis(0), std::invalid_argument);
  EXPECT_THROW(decomposition_matrix(kMaxArms + 1), std::invalid_argument);
  EXPECT_NO_THROW(decomposition_matrix(kMaxArms));
}

}  // namespace
}  // namespace coop
