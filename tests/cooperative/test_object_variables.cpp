// Absolute and relative variables in SE(2) and SE(3) (include/coop/cooperative/object_variables.hpp).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "coop/cooperative/object_variables.hpp"
#include "coop/cooperative/system_model.hpp"
#include "support/compare.hpp"
#include "support/paper_fixture.hpp"

namespace coop {
namespace {

std::mt19937 rng(20261216);

double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

template <class S>
typename S::Angular random_angular(double scale) {
  typename S::Angular w;
  for (int k = 0; k < S::kAngular; ++k) w[k] = uniform(-scale, scale);
  return w;
}

template <class S>
typename S::Vector random_vector(double scale) {
  typename S::Vector v;
  for (int k = 0; k < S::kLinear; ++k) v[k] = uniform(-scale, scale);
  return v;
}

// N poses whose rotations lie within `spread` rad (per axis) of a random centre.
template <class S>
std::vector<Pose<S>> clustered_poses(int n, double spread) {
  const typename S::Rotation centre = S::rotation_exp(random_angular<S>(3.0));
  std::vector<Pose<S>> X(static_cast<std::size_t>(n));
  for (Pose<S>& x : X) {
    x.R = S::rotation_exp(random_angular<S>(spread)) * centre;
    x.p = random_vector<S>(1.0);
  }
  return X;
}

template <class S>
double rotation_distance(const typename S::Rotation& A, const typename S::Rotation& B) {
  return S::rotation_log(A.transpose() * B).norm();
}

template <class S>
void check_geodesic_midpoint() {
  for (int trial = 0; trial < 100; ++trial) {
    const std::vector<Pose<S>> X = clustered_poses<S>(2, 1.2);
    const typename S::Rotation R_a = mean_rotation<S>(X);
    // Symmetric: R_2 exp(½ log(R_2ᵀ R_1)) is the same point; and it halves the geodesic.
    const typename S::Rotation R_b =
        X[1].R * S::rotation_exp(0.5 * S::rotation_log(X[1].R.transpose() * X[0].R));
    EXPECT_MATRIX_NEAR(R_a, R_b, 1e-14);
    const double d = rotation_distance<S>(X[0].R, X[1].R);
    EXPECT_NEAR(rotation_distance<S>(X[0].R, R_a), 0.5 * d, 1e-14);
    EXPECT_NEAR(rotation_distance<S>(R_a, X[1].R), 0.5 * d, 1e-14);
  }
}

TEST(ObjectVariables, MeanOfTwoRotationsIsTheGeodesicMidpoint) {
  check_geodesic_midpoint<Planar>();
  check_geodesic_midpoint<Spatial>();
}

// The Karcher mean's defining condition: Σ log(R_aᵀ R_i) = 0. The chordal mean it starts from
// does not satisfy it for N > 2 unless the rotations are symmetric about it (checked: the
// iteration is what makes the residual small).
template <class S>
void check_karcher_condition() {
  double worst = 0.0;
  double chordal_worst = 0.0;
  for (int n = 2; n <= kMaxArms; ++n) {
    for (int trial = 0; trial < 30; ++trial) {
      const std::vector<Pose<S>> X = clustered_poses<S>(n, 0.7);
      const typename S::Rotation R_a = mean_rotation<S>(X);
      EXPECT_NEAR((R_a.transpose() * R_a - S::Rotation::Identity()).norm(), 0.0, 1e-14);
      EXPECT_NEAR(R_a.determinant(), 1.0, 1e-14);
      typename S::Angular residual = S::Angular::Zero();
      for (const Pose<S>& x : X) residual += S::rotation_log(R_a.transpose() * x.R);
      worst = std::max(worst, residual.norm());
      // One step from R_1 instead (not the Karcher mean for N > 2 in SO(3)): a reference size.
      typename S::Angular from_first = S::Angular::Zero();
      for (const Pose<S>& x : X) from_first += S::rotation_log(X[0].R.transpose() * x.R);
      const typename S::Rotation one_step =
          X[0].R * S::rotation_exp(from_first / static_cast<double>(n));
      typename S::Angular r1 = S::Angular::Zero();
      for (const Pose<S>& x : X) r1 += S::rotation_log(one_step.transpose() * x.R);
      chordal_worst = std::max(chordal_worst, r1.norm());
    }
  }
  // Round-off of ≤ 8 logs of O(1) rotations: a few 1e-16 each.
  EXPECT_LT(worst, 1e-14);
  if constexpr (S::kAngular == 3) {
    EXPECT_GT(chordal_worst, 1e-4);  // the condition discriminates
  }
}

TEST(ObjectVariables, MeanRotationSatisfiesTheKarcherCondition) {
  check_karcher_condition<Planar>();
  check_karcher_condition<Spatial>();
}

template <class S>
void check_reordering() {
  for (int n = 2; n <= 6; ++n) {
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<Pose<S>> X = clustered_poses<S>(n, 0.7);
      const Pose<S> X_a = absolute_pose<S>(X);
      std::shuffle(X.begin(), X.end(), rng);
      const Pose<S> X_b = absolute_pose<S>(X);
      EXPECT_MATRIX_NEAR(X_a.R, X_b.R, 1e-14) << "N=" << n;
      EXPECT_MATRIX_NEAR(X_a.p, X_b.p, 1e-15) << "N=" << n;
    }
  }
}

TEST(ObjectVariables, AbsolutePoseDoesNotDependOnTheOrderOfTheArms) {
  check_reordering<Planar>();
  check_reordering<Spatial>();
}

TEST(ObjectVariables, PlanarMeanRotationIsTheRotationByTheMeanAngle) {
  // Angles spread ±1 rad around a centre anywhere, crossing ±π: R_a = R(φ_0 + mean(φ_i − φ_0)).
  for (int n = 1; n <= kMaxArms; ++n) {
    for (int trial = 0; trial < 20; ++trial) {
      const double centre = uniform(-kPi, kPi);
      std::vector<Pose<Planar>> X;
      double mean_offset = 0.0;
      for (int i = 0; i < n; ++i) {
        const double offset = uniform(-1.0, 1.0);
        mean_offset += offset / n;
        X.push_back(planar_pose(0.0, 0.0, centre + offset + 2.0 * kPi * (i % 3 - 1)));
      }
      const double phi_a = Planar::rotation_log(mean_rotation<Planar>(X))[0];
      EXPECT_NEAR(wrap_angle(phi_a - (centre + mean_offset)), 0.0, 1e-14) << "N=" << n;
    }
  }
}

// v_o = Uᵀ v_s is the time derivative of (X_a, X_r,k) where the stick-tip frames coincide:
// each stick tip moves as X_i(t) = (p_i + t v_i, exp(t [ω_i]) R); central differences of
// absolute_pose() and relative_pose() with step h against Uᵀ v_s.
template <class S>
void check_twists_are_derivatives() {
  constexpr int m = S::kDim;
  constexpr double h = 1e-5;
  double worst = 0.0;
  for (int n = 2; n <= 6; ++n) {
    const StackedMotionMatrix<S> U = decomposition_matrix<S>(n);
    for (int trial = 0; trial < 10; ++trial) {
      const typename S::Rotation R = S::rotation_exp(random_angular<S>(3.0));
      std::vector<Pose<S>> X(static_cast<std::size_t>(n));
      StackedMotion<S> v_s(m * n);
      for (int i = 0; i < n; ++i) {
        X[static_cast<std::size_t>(i)] = {R, random_vector<S>(1.0)};
        v_s.template segment<m>(m * i).template head<S::kLinear>() = random_vector<S>(1.0);
        v_s.template segment<m>(m * i).template tail<S::kAngular>() = random_angular<S>(1.0);
      }
      auto moved = [&](double t) {
        std::vector<Pose<S>> Y = X;
        for (int i = 0; i < n; ++i) {
          const auto v = v_s.template segment<m>(m * i);
          Pose<S>& y = Y[static_cast<std::size_t>(i)];
          y.p += t * v.template head<S::kLinear>();
          y.R = S::rotation_exp(t * typename S::Angular(v.template tail<S::kAngular>())) * y.R;
        }
        return Y;
      };
      const std::vector<Pose<S>> Xp = moved(h);
      const std::vector<Pose<S>> Xm = moved(-h);
      StackedMotion<S> v_o_fd(m * n);
      // d/dt X = (ṗ, ω) with exp([ω] 2h) ≈ R(t + h) R(t − h)ᵀ
      auto rate = [&](const Pose<S>& a, const Pose<S>& b) {
        typename S::Motion d;
        d.template head<S::kLinear>() = (a.p - b.p) / (2.0 * h);
        d.template tail<S::kAngular>() = S::rotation_log(a.R * b.R.transpose()) / (2.0 * h);
        return d;
      };
      v_o_fd.template head<m>() = rate(absolute_pose<S>(Xp), absolute_pose<S>(Xm));
      for (int k = 1; k < n; ++k) {
        const auto ku = static_cast<std::size_t>(k);
        v_o_fd.template segment<m>(m * k) =
            rate(relative_pose<S>(Xp[0], Xp[ku]), relative_pose<S>(Xm[0], Xm[ku]));
      }
      const StackedMotion<S> v_o = U.transpose() * v_s;
      worst = std::max(worst, (v_o - v_o_fd).cwiseAbs().maxCoeff());
    }
  }
  // Truncation O(h² |ω|³) ≈ 1e-10 plus round-off 1e-16/h ≈ 1e-11; a wrong share (1/(N−1)) or
  // sign is O(1).
  EXPECT_LT(worst, 1e-9);
}

TEST(ObjectVariables, TwistsUTransposeAreTheDerivativesOfTheAbsoluteAndRelativePoses) {
  check_twists_are_derivatives<Planar>();
  check_twists_are_derivatives<Spatial>();
}

// e_o = Uᵀ δ + O(|δ|²) when the reference is the actual pose moved by small world twists δ_i.
template <class S>
void check_error_first_order() {
  constexpr int m = S::kDim;
  for (int n = 2; n <= 6; ++n) {
    const StackedMotionMatrix<S> U = decomposition_matrix<S>(n);
    for (double eps : {1e-3, 1e-4}) {
      std::vector<Pose<S>> X = clustered_poses<S>(n, 0.0);
      std::vector<Pose<S>> X_ref = X;
      StackedMotion<S> delta(m * n);
      for (int i = 0; i < n; ++i) {
        auto d = delta.template segment<m>(m * i);
        d.template head<S::kLinear>() = random_vector<S>(eps);
        d.template tail<S::kAngular>() = random_angular<S>(eps);
        Pose<S>& x = X_ref[static_cast<std::size_t>(i)];
        x.p += d.template head<S::kLinear>();
        x.R = S::rotation_exp(typename S::Angular(d.template tail<S::kAngular>())) * x.R;
      }
      StackedMotion<S> e_o;
      object_pose_error<S>(X_ref, X, e_o);
      const double residual = (e_o - U.transpose() * delta).cwiseAbs().maxCoeff();
      // Second order: ≤ |δ|² (BCH of the rotation means), 4e-6 at eps = 1e-3.
      EXPECT_LT(residual, 4.0 * eps * eps) << "N=" << n << " eps=" << eps;
      if constexpr (S::kAngular == 1) {
        EXPECT_LT(residual, 1e-15) << "planar: exact";
      }
    }
  }
}

TEST(ObjectVariables, PoseErrorIsUTransposeOfTheStickDisplacementToFirstOrder) {
  check_error_first_order<Planar>();
  check_error_first_order<Spatial>();
}

// The planar two-arm case is the paper's: object_pose_error() on the stick-tip frames equals
// x̄_o − x_o = Uᵀ(x̄_s ⊖ x_s) (Eqs. (6), (7), coop 0.1's formula), whose stick tips carry the hand
// angles, 2 facing 1 (φ_2s = φ_1s + π). As transforms, stick 2 turns by π so that the
// two frames coincide; the errors are differences, so the constant turn drops out. Measured
// angles are given with arbitrary multiples of 2π, as unwrapped joint angles produce them.
TEST(ObjectVariables, PlanarTwoArmErrorIsThePapersObjectError) {
  const SystemModel model = test::paper_cooperative_model();
  for (int trial = 0; trial < 200; ++trial) {
    const double phi_1 = uniform(-kPi, kPi);
    StackedTaskVector x_s(6), x_s_ref(6);
    x_s << uniform(-1, 1), uniform(-1, 1), phi_1, uniform(-1, 1), uniform(-1, 1),
        phi_1 + kPi + uniform(-1.0, 1.0);
    x_s_ref = x_s;
    for (int k = 0; k < 6; ++k) x_s_ref[k] += uniform(-1.0, 1.0);
    StackedTaskVector x_s_measured = x_s;
    x_s_measured[2] += 2.0 * kPi * std::round(uniform(-3, 3));
    x_s_measured[5] += 2.0 * kPi * std::round(uniform(-3, 3));
    // The paper's error, coop 0.1's formula: Uᵀ(x̄_s ⊖ x_s), each measured angle taken as its
    // 2π-equivalent nearest the reference.
    StackedTaskVector x_s_near = x_s_measured;
    for (int i = 0; i < 2; ++i) {
      x_s_near[3 * i + 2] += 2.0 * kPi * std::round((x_s_ref[3 * i + 2] - x_s_near[3 * i + 2]) /
                                                    (2.0 * kPi));
    }
    const StackedTaskVector e_paper = model.U.transpose() * (x_s_ref - x_s_near);

    const Pose<Planar> turn = planar_pose(0.0, 0.0, kPi);  // stick 2's rotation
    const std::vector<Pose<Planar>> X = {
        planar_pose(x_s_measured[0], x_s_measured[1], x_s_measured[2]),
        planar_pose(x_s_measured[3], x_s_measured[4], x_s_measured[5]) * turn};
    const std::vector<Pose<Planar>> X_ref = {
        planar_pose(x_s_ref[0], x_s_ref[1], x_s_ref[2]),
        planar_pose(x_s_ref[3], x_s_ref[4], x_s_ref[5]) * turn};
    StackedMotion<Planar> e_o;
    object_pose_error<Planar>(X_ref, X, e_o);
    // Round-off of angles up to 7π: 1e-14.
    EXPECT_MATRIX_NEAR(e_o, e_paper, 1e-13) << "trial " << trial;
  }
}

}  // namespace
}  // namespace coop
