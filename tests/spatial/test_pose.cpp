// The left Jacobian of SO(3) and its inverse (include/coop/spatial/pose.hpp), which the spatial
// elastic object's moments rest on (docs/model.md §3.1).

#include <gtest/gtest.h>

#include <random>

#include "coop/spatial/pose.hpp"
#include "support/compare.hpp"

namespace coop {
namespace {

// Rotation vectors of every size the object meets: near 0 (the series branch), moderate,
// and up to just below π.
std::vector<Eigen::Vector3d> rotation_vectors() {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> out;
  for (double t : {1e-7, 5e-5, 2e-4, 0.3, 1.0, 2.0, 3.0, 3.14}) {
    for (int k = 0; k < 10; ++k) {
      out.push_back(Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized() * t);
    }
  }
  return out;
}

TEST(RotationLeftJacobian, IsTheDerivativeOfTheExponential) {
  // exp(θ + ε δ) exp(θ)ᵀ = exp([ε J_l(θ) δ]×) + O(ε²): central differences of the log at
  // ε = 1e-6 (truncation ε² ~ 1e-12, round-off 1e-16/ε ~ 1e-10).
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double eps = 1e-6;
  for (const Eigen::Vector3d& theta : rotation_vectors()) {
    const Eigen::Vector3d d(u(rng), u(rng), u(rng));
    const Eigen::Matrix3d R = Spatial::rotation_exp(theta);
    const Eigen::Vector3d fd =
        (Spatial::rotation_log(Spatial::rotation_exp(theta + eps * d) * R.transpose()) -
         Spatial::rotation_log(Spatial::rotation_exp(theta - eps * d) * R.transpose())) /
        (2.0 * eps);
    EXPECT_MATRIX_NEAR(Eigen::Vector3d(rotation_left_jacobian(theta) * d), fd, 1e-8)
        << "|θ| = " << theta.norm();
  }
}

TEST(RotationLeftJacobian, ClosedFormInverseIsTheInverse) {
  // Measured worst 4.4e-16 over the sizes above (the series branch below 1e-2 included); the
  // closed form of J_l with 1 − cos t lost 3e-13 just above its old 1e-4 threshold.
  for (const Eigen::Vector3d& theta : rotation_vectors()) {
    const Eigen::Matrix3d P = rotation_left_jacobian_inverse(theta) * rotation_left_jacobian(theta);
    EXPECT_MATRIX_NEAR(P, Eigen::Matrix3d::Identity(), 2e-15) << "|θ| = " << theta.norm();
  }
}

}  // namespace
}  // namespace coop
