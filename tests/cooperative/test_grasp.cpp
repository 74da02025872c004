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
  // docs/model.md §4: V = (−I; I), h_1s = ½h_a − h_r, h_2s = ½h_a + h_r, v_a = ½(v_1s + v_2s),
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

// U checked against formulas written out here, independently of grasp.cpp, for N arms:
//   h_s = U h_o:  h_1s = (1/N) h_a − Σ_k h_r,k,   h_(k+1)s = (1/N) h_a + h_r,k    (Eqs. (2), (3))
//   v_o = Uᵀ v_s: v_a = (1/N) Σ_i v_is,            v_r,k = v_(k+1)s − v_1s          (Eq. (4))
//   W U = (I 0) with W = (I … I) built here: W W† = I (the absolute wrench is h_a) and W V = 0
//   (internal wrenches do not change the absolute wrench).
// (Power duality h_sᵀ v_s = h_oᵀ v_o holds for any U once v_o := Uᵀ v_s, so it tests nothing.)
// Returns the first violation; the Perturbed* test below shows that wrong matrices are caught.
// b = 3 (planar) or 6 (spatial): the dimension of one twist or wrench.
::testing::AssertionResult decomposition_matches_formulas(const Eigen::MatrixXd& U, int n,
                                                          unsigned seed, int b = 3) {
  const int m = b * n;
  if (U.rows() != m || U.cols() != m) {
    return ::testing::AssertionFailure() << "U is " << U.rows() << "x" << U.cols();
  }
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(b, m);
  for (int i = 0; i < n; ++i) W.block(0, b * i, b, b).setIdentity();
  const Eigen::MatrixXd WU = W * U;
  // Entries are 0, ±1, ±1/N: sums of ≤ 8 such terms are exact to a few ulps.
  const double exact = kExactTol;
  if ((WU.leftCols(b) - Eigen::MatrixXd::Identity(b, b)).cwiseAbs().maxCoeff() > exact) {
    return ::testing::AssertionFailure() << "W W† != I:\n" << WU.leftCols(b);
  }
  if (n > 1 && WU.rightCols(m - b).cwiseAbs().maxCoeff() > exact) {
    return ::testing::AssertionFailure() << "W V != 0:\n" << WU.rightCols(m - b);
  }
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd h_o = random_vec(rng, m);
    const Eigen::VectorXd h_s = U * h_o;
    const Eigen::VectorXd h_a = h_o.head(b);
    Eigen::VectorXd sum_h_r = Eigen::VectorXd::Zero(b);
    for (int k = 0; k + 1 < n; ++k) sum_h_r += h_o.segment(b * (k + 1), b);
    // |h| ≤ 10, ≤ 8 terms: round-off ≲ 1e-14 · 10 · 8; 1e-12 leaves a margin and is still 1e10
    // times below the 1e-2 … 10 changes a wrong entry makes.
    const double tol = 1e-12;
    if ((h_s.head(b) - (h_a / n - sum_h_r)).cwiseAbs().maxCoeff() > tol) {
      return ::testing::AssertionFailure()
             << "h_1s != h_a/N - sum h_r: " << h_s.head(b).transpose() << " vs "
             << (h_a / n - sum_h_r).transpose();
    }
    for (int k = 0; k + 1 < n; ++k) {
      const Eigen::VectorXd expected = h_a / n + h_o.segment(b * (k + 1), b);
      if ((h_s.segment(b * (k + 1), b) - expected).cwiseAbs().maxCoeff() > tol) {
        return ::testing::AssertionFailure() << "h_" << k + 2 << "s != h_a/N + h_r," << k + 1;
      }
    }
    const Eigen::VectorXd v_s = random_vec(rng, m);
    const Eigen::VectorXd v_o = U.transpose() * v_s;
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(b);
    for (int i = 0; i < n; ++i) mean += v_s.segment(b * i, b);
    mean /= n;
    if ((v_o.head(b) - mean).cwiseAbs().maxCoeff() > tol) {
      return ::testing::AssertionFailure() << "v_a != mean of v_is";
    }
    for (int k = 0; k + 1 < n; ++k) {
      const Eigen::VectorXd expected = v_s.segment(b * (k + 1), b) - v_s.head(b);
      if ((v_o.segment(b * (k + 1), b) - expected).cwiseAbs().maxCoeff() > tol) {
        return ::testing::AssertionFailure() << "v_r," << k + 1 << " != v_" << k + 2
                                             << "s - v_1s";
      }
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(Grasp, DecompositionMatchesIndependentFormulasForOneToEightArms) {
  for (int n = 1; n <= kMaxArms; ++n) {
    EXPECT_TRUE(decomposition_matches_formulas(decomposition_matrix(n), n, 22u + n)) << "N=" << n;
    // SE(3): the same blocks, 6 × 6 (every stick tip at the object centre: no moment arms).
    EXPECT_TRUE(decomposition_matches_formulas(decomposition_matrix<Spatial>(n), n, 52u + n, 6))
        << "spatial, N=" << n;
  }
}

TEST(Grasp, SpatialDecompositionIsThePlanarOneOnTheEmbeddedComponents) {
  // Planar (f_x, f_y, m_z) are the spatial components (0, 1, 5): U_planar is U_spatial restricted
  // to them, so a planar system and its spatial embedding split wrenches identically.
  const int sel[3] = {0, 1, 5};
  for (int n = 1; n <= kMaxArms; ++n) {
    const Eigen::MatrixXd Us = decomposition_matrix<Spatial>(n);
    const Eigen::MatrixXd Up = decomposition_matrix(n);
    for (int r = 0; r < 3 * n; ++r) {
      for (int c = 0; c < 3 * n; ++c) {
        EXPECT_EQ(Up(r, c), Us(6 * (r / 3) + sel[r % 3], 6 * (c / 3) + sel[c % 3]))
            << "N=" << n << " (" << r << ", " << c << ")";
      }
    }
  }
}

TEST(Grasp, PerturbedDecompositionMatricesFailTheFormulas) {
  for (int n = 2; n <= 4; ++n) {
    const Eigen::MatrixXd U = decomposition_matrix(n);
    ASSERT_TRUE(decomposition_matches_formulas(U, n, 40u + n));
    // The paper's printed sign V = (I; −I): W V = 0 and W W† = I still hold, but v_r = v_1s − v_2s
    // and h_1s = ½h_a + h_r: the velocity/wrench formulas must catch it.
    Eigen::MatrixXd printed = U;
    printed.rightCols(3 * (n - 1)) *= -1.0;
    EXPECT_FALSE(decomposition_matches_formulas(printed, n, 40u + n)) << "V sign, N=" << n;
    // W† = (1/(N−1))(I; …; I) or a W† with unequal shares ((1 ± ε)/N on arms 1, 2).
    Eigen::MatrixXd scaled = U;
    scaled.leftCols(3) *= static_cast<double>(n) / (n - 1);
    EXPECT_FALSE(decomposition_matches_formulas(scaled, n, 40u + n)) << "W† scale, N=" << n;
    Eigen::MatrixXd unequal = U;
    unequal.block(0, 0, 3, 3) *= 1.0 + 1e-3;
    unequal.block(3, 0, 3, 3) *= 1.0 - 1e-3;  // still W W† = I
    EXPECT_FALSE(decomposition_matches_formulas(unequal, n, 40u + n)) << "W† shares, N=" << n;
    // V's block on the wrong arm (internal wrench between arms 1 and 3 instead of 1 and 2).
    if (n > 2) {
      Eigen::MatrixXd swapped = U;
      swapped.block(3, 3, 3, 3) = U.block(6, 3, 3, 3);
      swapped.block(6, 3, 3, 3) = U.block(3, 3, 3, 3);
      EXPECT_FALSE(decomposition_matches_formulas(swapped, n, 40u + n)) << "V blocks, N=" << n;
    }
    // One entry off by 1e-6 anywhere.
    for (int r = 0; r < 3 * n; r += 2) {
      Eigen::MatrixXd one = U;
      one(r, (r * 7 + 1) % (3 * n)) += 1e-6;
      EXPECT_FALSE(decomposition_matches_formulas(one, n, 40u + n)) << "entry " << r << ", N=" << n;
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
