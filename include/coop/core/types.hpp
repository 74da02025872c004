#pragma once
/// @file
/// Fixed-size Eigen types used throughout coop.
///
/// Planar motion and force vectors are ordered linear then angular:
/// a pose is x = (p_x, p_y, φ), a twist (ṗ_x, ṗ_y, φ̇), a wrench h = (f_x, f_y, m).
/// The motion-space dimension of a planar task is kPlanarTaskDim = 3; spatial arms would use 6
/// with the same ordering.

#include <Eigen/Core>

#include <cmath>

namespace coop {

/// Largest number of joints of one arm. Joint-space buffers use it as a compile-time upper
/// bound so that they live inside the Data objects and never touch the heap.
inline constexpr int kMaxJoints = 16;
/// Largest number of arms in one cooperative system.
inline constexpr int kMaxArms = 8;
/// Dimension of a planar pose, twist or wrench.
inline constexpr int kPlanarTaskDim = 3;
/// Largest stacked task dimension (all arms).
inline constexpr int kMaxStackedTask = kPlanarTaskDim * kMaxArms;
/// Largest stacked joint dimension (all arms).
inline constexpr int kMaxStackedJoints = kMaxJoints * kMaxArms;

inline constexpr double kPi = 3.14159265358979323846;

using Vector2 = Eigen::Vector2d;
using Vector3 = Eigen::Vector3d;
using Matrix2 = Eigen::Matrix2d;
using Matrix3 = Eigen::Matrix3d;

/// Joint-space vector of one arm (size nq ≤ kMaxJoints), stored inline.
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1>;
/// Joint-space square matrix of one arm (nq × nq), stored inline.
using JointMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxJoints, kMaxJoints>;
/// Planar task Jacobian of one arm (3 × nq), stored inline.
using PlanarJacobian = Eigen::Matrix<double, kPlanarTaskDim, Eigen::Dynamic, 0, kPlanarTaskDim, kMaxJoints>;

/// Stacked task-space vector of all arms (size 3·n_arms), stored inline.
using StackedTaskVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxStackedTask, 1>;
/// Stacked task-space matrix (3·n_arms × 3·n_arms), stored inline.
using StackedTaskMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxStackedTask, kMaxStackedTask>;
/// Stacked joint-space vector of all arms, stored inline.
using StackedJointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxStackedJoints, 1>;

/// Planar rotation R(φ).
inline Matrix2 rotation(double phi) {
  const double c = std::cos(phi);
  const double s = std::sin(phi);
  Matrix2 R;
  R << c, -s, s, c;
  return R;
}

/// Derivative R'(φ) = dR/dφ.
inline Matrix2 rotation_derivative(double phi) {
  const double c = std::cos(phi);
  const double s = std::sin(phi);
  Matrix2 dR;
  dR << -s, -c, c, -s;
  return dR;
}

/// Planar cross product a × b = a_x b_y − a_y b_x (the z component).
inline double cross2(const Vector2& a, const Vector2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Wraps an angle to (−π, π].
inline double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}

}  // namespace coop
