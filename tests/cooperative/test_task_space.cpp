// Two-arm cooperative task variables, Eqs. (10)–(14) (include/coop/cooperative/task_space.hpp).

#include <gtest/gtest.h>

#include <random>

#include "planar_arm/kinematics.hpp"
#include "coop/cooperative/task_space.hpp"
#include "support/compare.hpp"
#include "support/finite_difference.hpp"
#include "support/paper_fixture.hpp"

namespace coop {
namespace {

using test::paper_arm;
using test::paper_q0;

constexpr double kFdStep = 1e-6;

struct PaperArms {
  ArmModel a1 = paper_arm(0), a2 = paper_arm(1);
  ArmData d1{a1}, d2{a2};

  TaskVector task(const Eigen::VectorXd& q) {
    const Vector3 x1 = forward_kinematics(a1, d1, q.head(3));
    const Vector3 x2 = forward_kinematics(a2, d2, q.tail(3));
    return task_variables(x1, x2);
  }
};

// Random configurations around q̄(0), resampled until the tips are well apart and w_x > 0, so
// that φ_a = atan2(w_y, w_x) stays away from its ±π branch cut and from |w| = 0.
Eigen::VectorXd random_paper_q(std::mt19937& rng, PaperArms& arms) {
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  for (;;) {
    Eigen::VectorXd q = paper_q0();
    for (int k = 0; k < 6; ++k) q[k] += u(rng);
    const Vector3 x1 = forward_kinematics(arms.a1, arms.d1, q.head(3));
    const Vector3 x2 = forward_kinematics(arms.a2, arms.d2, q.tail(3));
    const Vector2 w = x2.head<2>() - x1.head<2>();
    if (w.norm() > 0.08 && w.x() > 0.02) return q;
  }
}

TEST(TaskSpace, PaperStartValues) {
  // docs/model.md §5 references at t = 0: p_a = (0.3, 0.5), φ_a = 0, p_r = 0.2, φ_r1 = φ_r2 = 0.
  TaskVector expected;
  expected << 0.3, 0.5, 0.0, 0.2, 0.0, 0.0;
  EXPECT_MATRIX_NEAR(task_variables(Vector3(0.2, 0.5, 0.0), Vector3(0.4, 0.5, kPi)), expected,
                     1e-15);
  PaperArms arms;
  EXPECT_MATRIX_NEAR(arms.task(paper_q0()), expected, 1e-12);
}

TEST(TaskSpace, HandComputedRotatedPair) {
  // Tips at (1, 1) and (1, 3): w = (0, 2) → φ_a = π/2 (atan2(w_y, w_x), docs/model.md §5),
  // p_r = 2, p_a = (1, 2). With φ_1 = 0.3, φ_2 = 4.0: φ_r1 = π/2 − 0.3, φ_r2 = 3π/2 − 4.
  const TaskVector x = task_variables(Vector3(1.0, 1.0, 0.3), Vector3(1.0, 3.0, 4.0));
  TaskVector expected;
  expected << 1.0, 2.0, kPi / 2, 2.0, kPi / 2 - 0.3, 1.5 * kPi - 4.0;
  EXPECT_MATRIX_NEAR(x, expected, 1e-15);
}

TEST(TaskSpace, TaskJacobianMatchesFiniteDifferencesOfTaskVariables) {
  std::mt19937 rng(31);
  PaperArms arms;
  for (int trial = 0; trial < 30; ++trial) {
    const Eigen::VectorXd q = random_paper_q(rng, arms);
    const Vector3 x1 = forward_kinematics(arms.a1, arms.d1, q.head(3));
    const Vector3 x2 = forward_kinematics(arms.a2, arms.d2, q.tail(3));
    compute_jacobian(arms.a1, arms.d1);
    compute_jacobian(arms.a2, arms.d2);
    TaskJacobian J;
    task_jacobian(x1, x2, arms.d1.J, arms.d2.J, J);
    ASSERT_EQ(J.rows(), 6);
    ASSERT_EQ(J.cols(), 6);
    const Eigen::MatrixXd J_fd = test::central_difference(
        [&](const Eigen::VectorXd& x) { return arms.task(x); }, q, kFdStep);
    // |w| ≥ 0.08 m bounds the φ_a curvature (~1/|w|²): truncation h²/6·|x'''| ≲ 1e-9,
    // round-off eps/h ~ 1e-10 → 1e-7.
    EXPECT_MATRIX_NEAR(J, J_fd, 1e-7) << "trial " << trial;
    EXPECT_GT((J - J_fd).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(TaskSpace, TipPosesFromTaskRoundTripsWithTaskVariables) {
  std::mt19937 rng(32);
  std::uniform_real_distribution<double> pos(-1.0, 1.0), ang(-3.0, 3.0), pr(0.05, 1.5),
      gr(-1.0, 1.0);
  const TaskVector zero = TaskVector::Zero();
  for (int trial = 0; trial < 50; ++trial) {
    TaskVector x;
    x << pos(rng), pos(rng), ang(rng), pr(rng), gr(rng), gr(rng);
    Vector3 x1, dx1, x2, dx2;
    tip_poses_from_task(x, zero, x1, dx1, x2, dx2);
    EXPECT_NEAR((x2 - x1).head<2>().norm(), x[3], 1e-14);
    EXPECT_MATRIX_NEAR(task_variables(x1, x2), x, 1e-13) << "trial " << trial;
    EXPECT_MATRIX_NEAR(dx1, Vector3::Zero(), 0.0);
    EXPECT_MATRIX_NEAR(dx2, Vector3::Zero(), 0.0);
  }
  // The other way round: arbitrary tip poses (angles unwrapped, up to ±3π) are recovered, the
  // hand angles up to a multiple of 2π: task_variables() wraps φ_r1, φ_r2 to (−π, π]
  // (task_space.hpp; hand angles that differ by 2π are one pose).
  for (int trial = 0; trial < 50; ++trial) {
    const Vector3 x1(pos(rng), pos(rng), 3.0 * ang(rng));
    const Vector3 x2(pos(rng), pos(rng), 3.0 * ang(rng));
    const TaskVector x = task_variables(x1, x2);
    for (int k : {2, 4, 5}) {
      EXPECT_GT(x[k], -kPi);
      EXPECT_LE(x[k], kPi);
    }
    Vector3 y1, dy1, y2, dy2;
    tip_poses_from_task(x, zero, y1, dy1, y2, dy2);
    EXPECT_MATRIX_NEAR(y1.head<2>(), x1.head<2>(), 1e-13);
    EXPECT_MATRIX_NEAR(y2.head<2>(), x2.head<2>(), 1e-13);
    EXPECT_NEAR(wrap_angle(y1.z() - x1.z()), 0.0, 1e-13);
    EXPECT_NEAR(wrap_angle(y2.z() - x2.z()), 0.0, 1e-13);
  }
}

TEST(TaskSpace, TipVelocitiesMatchTimeDerivativeOfTipPoses) {
  // x(t) with non-zero rates in all six components; compare dx_i of tip_poses_from_task with
  // central differences in time of its position output.
  auto x_of_t = [](double t) {
    TaskVector x;
    x << 0.3 + 0.2 * std::sin(1.3 * t), 0.5 - 0.1 * std::cos(0.7 * t), 0.4 * std::sin(2.1 * t),
        0.25 + 0.05 * std::sin(1.7 * t), 0.3 * std::cos(1.1 * t), -0.2 * std::sin(0.9 * t + 0.4);
    return x;
  };
  auto dx_of_t = [](double t) {
    TaskVector dx;
    dx << 0.26 * std::cos(1.3 * t), 0.07 * std::sin(0.7 * t), 0.84 * std::cos(2.1 * t),
        0.085 * std::cos(1.7 * t), -0.33 * std::sin(1.1 * t), -0.18 * std::cos(0.9 * t + 0.4);
    return dx;
  };
  for (int i = 0; i < 25; ++i) {
    const double t = 0.13 + 0.17 * i;
    const TaskVector dx = dx_of_t(t);
    ASSERT_GT(dx.cwiseAbs().minCoeff(), 1e-3) << "every rate must be non-zero at t=" << t;
    Vector3 x1, dx1, x2, dx2, x1p, x1m, x2p, x2m, unused1, unused2;
    tip_poses_from_task(x_of_t(t), dx, x1, dx1, x2, dx2);
    tip_poses_from_task(x_of_t(t + kFdStep), dx, x1p, unused1, x2p, unused2);
    tip_poses_from_task(x_of_t(t - kFdStep), dx, x1m, unused1, x2m, unused2);
    // O(1) smooth signals: truncation ~h² ~ 1e-12, round-off ~eps/h ~ 1e-10 → 1e-8.
    EXPECT_MATRIX_NEAR(dx1, Vector3((x1p - x1m) / (2.0 * kFdStep)), 1e-8) << "t=" << t;
    EXPECT_MATRIX_NEAR(dx2, Vector3((x2p - x2m) / (2.0 * kFdStep)), 1e-8) << "t=" << t;
  }
}

TEST(TaskSpace, TaskErrorWrapsAnglesOnly) {
  TaskVector ref, x;
  ref << 10.0, -4.0, kPi - 0.1, 7.0, 3.0, -3.0;
  x << 0.0, 0.0, -kPi + 0.1, 0.0, -3.0, 3.0;
  const TaskVector e = task_error(ref, x);
  // Positions and p_r are plain differences, even when large.
  EXPECT_DOUBLE_EQ(e[0], 10.0);
  EXPECT_DOUBLE_EQ(e[1], -4.0);
  EXPECT_DOUBLE_EQ(e[3], 7.0);
  // Angles: 2π − 0.2 → −0.2; 6 → 6 − 2π; −6 → 2π − 6.
  EXPECT_NEAR(e[2], -0.2, 1e-14);
  EXPECT_NEAR(e[4], 6.0 - 2.0 * kPi, 1e-14);
  EXPECT_NEAR(e[5], 2.0 * kPi - 6.0, 1e-14);
  // Multiples of 2π vanish; results lie in (−π, π].
  ref << 0, 0, 4.0 * kPi + 0.5, 0, -6.0 * kPi, 2.0 * kPi;
  x.setZero();
  const TaskVector e2 = task_error(ref, x);
  EXPECT_NEAR(e2[2], 0.5, 1e-13);
  EXPECT_NEAR(e2[4], 0.0, 1e-13);
  EXPECT_NEAR(e2[5], 0.0, 1e-13);
  std::mt19937 rng(33);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  for (int trial = 0; trial < 100; ++trial) {
    TaskVector a, b;
    for (int k = 0; k < 6; ++k) {
      a[k] = u(rng);
      b[k] = u(rng);
    }
    const TaskVector err = task_error(a, b);
    for (int k : {2, 4, 5}) {
      EXPECT_GT(err[k], -kPi);
      EXPECT_LE(err[k], kPi);
      // Same angle modulo 2π.
      EXPECT_NEAR(std::remainder(err[k] - (a[k] - b[k]), 2.0 * kPi), 0.0, 1e-12);
    }
    for (int k : {0, 1, 3}) EXPECT_DOUBLE_EQ(err[k], a[k] - b[k]);
  }
}

}  // namespace
}  // namespace coop
