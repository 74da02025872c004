// Forward kinematics and Jacobians of a planar revolute arm (include/coop/arm/kinematics.hpp).

#include <gtest/gtest.h>

#include <random>

#include "planar_arm/kinematics.hpp"
#include "support/compare.hpp"
#include "support/finite_difference.hpp"
#include "support/paper_fixture.hpp"

namespace coop {
namespace {

using test::paper_arm;
using test::paper_q0;

// Central differences with h = 1e-6 on O(1 m) quantities: truncation h²/6·|f'''| ~ 1e-13 and
// round-off ~ eps·|f|/h ~ 1e-10, so 1e-8 leaves two orders of margin yet catches any wrong
// column (errors O(ℓ) ~ 0.1).
constexpr double kFdStep = 1e-6;
constexpr double kFdTol = 1e-8;

Eigen::VectorXd random_q(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-kPi, kPi);
  Eigen::VectorXd q(n);
  for (int k = 0; k < n; ++k) q[k] = u(rng);
  return q;
}

Vector3 fk(const ArmModel& model, const Eigen::VectorXd& q) {
  ArmData data(model);
  return forward_kinematics(model, data, q);
}

Eigen::MatrixXd fd_jacobian_tip(const ArmModel& model, const Eigen::VectorXd& q) {
  return test::central_difference([&](const Eigen::VectorXd& x) { return fk(model, x); }, q,
                                  kFdStep);
}

ArmModel two_link_arm() {
  ArmModel arm;
  arm.name = "two";
  arm.links = {{1.0, 0.5, 1.0, 0.1, 0.0}, {0.5, 0.25, 1.0, 0.1, 0.0}};
  return arm;
}

using test::four_link_arm;

TEST(Kinematics, PaperInitialConfigurationGivesSpecTipPoses) {
  // docs/model.md §5: arm 1 tip (0.2, 0.5), φ = 0; arm 2 tip (0.4, 0.5), φ = π.
  const Eigen::VectorXd q0 = paper_q0();
  const Vector3 x1 = fk(paper_arm(0), q0.head(3));
  const Vector3 x2 = fk(paper_arm(1), q0.tail(3));
  // q0 is exact to 1e-17 and FK involves a handful of flops: 1e-12 is pure round-off slack.
  EXPECT_MATRIX_NEAR(x1, Vector3(0.2, 0.5, 0.0), 1e-12);
  EXPECT_MATRIX_NEAR(x2, Vector3(0.4, 0.5, kPi), 1e-12);
}

TEST(Kinematics, PaperInitialConfigurationJointPositions) {
  // Arm 1: o_2 = 0.4 (cos, sin)(π/2 + a) = (−0.24, 0.32); o_3 = o_2 + 0.3 (cos, sin)(a)
  // = (0, 0.5); tip = (0.2, 0.5).
  const ArmModel arm = paper_arm(0);
  ArmData data(arm);
  forward_kinematics(arm, data, paper_q0().head(3));
  EXPECT_MATRIX_NEAR(data.joint_positions.col(0), Vector2(0.0, 0.0), 1e-15);
  EXPECT_MATRIX_NEAR(data.joint_positions.col(1), Vector2(-0.24, 0.32), 1e-12);
  EXPECT_MATRIX_NEAR(data.joint_positions.col(2), Vector2(0.0, 0.5), 1e-12);
  EXPECT_MATRIX_NEAR(data.joint_positions.col(3), Vector2(0.2, 0.5), 1e-12);
  const double a = std::atan2(3.0, 4.0);
  EXPECT_NEAR(data.link_angles[0], kPi / 2 + a, 1e-15);
  EXPECT_NEAR(data.link_angles[1], a, 1e-15);
  EXPECT_NEAR(data.link_angles[2], 0.0, 1e-15);
}

TEST(Kinematics, HandComputedTwoLinkPoseAndJacobian) {
  // ℓ = (1, 0.5), q = (π/2, −π/2): link 1 points up, link 2 along +x.
  // Tip (0.5, 1), φ = 0. J_1 = (−p_y, p_x, 1) = (−1, 0.5, 1);
  // J_2 = (−(p_y − 1), p_x − 0, 1) = (0, 0.5, 1).
  const ArmModel arm = two_link_arm();
  ArmData data(arm);
  const Eigen::Vector2d q(kPi / 2, -kPi / 2);
  EXPECT_MATRIX_NEAR(forward_kinematics(arm, data, q), Vector3(0.5, 1.0, 0.0), 1e-15);
  Eigen::Matrix<double, 3, 2> J_expected;
  J_expected << -1.0, 0.0, 0.5, 0.5, 1.0, 1.0;
  EXPECT_MATRIX_NEAR(compute_jacobian(arm, data), J_expected, 1e-15);

  // q = (π/4, π/4): tip = (√2/2, √2/2) + 0.5 (0, 1), φ = π/2.
  const Eigen::Vector2d q2(kPi / 4, kPi / 4);
  const double r = std::sqrt(0.5);
  EXPECT_MATRIX_NEAR(forward_kinematics(arm, data, q2), Vector3(r, r + 0.5, kPi / 2), 1e-15);
  J_expected << -(r + 0.5), -0.5, r, 0.0, 1.0, 1.0;
  EXPECT_MATRIX_NEAR(compute_jacobian(arm, data), J_expected, 1e-15);
}

TEST(Kinematics, AnglesAreNotWrapped) {
  // docs/model.md §1: φ = Σ q as a real number.
  const ArmModel arm = paper_arm(0);
  const Eigen::Vector3d q(3.0, 2.5, 2.0);
  EXPECT_DOUBLE_EQ(fk(arm, q).z(), 7.5);
  const Eigen::Vector3d qn(-3.0, -2.5, -2.0);
  EXPECT_DOUBLE_EQ(fk(arm, qn).z(), -7.5);
}

TEST(Kinematics, GeometricJacobianMatchesCentralDifferences) {
  std::mt19937 rng(12345);
  const std::vector<ArmModel> arms = {paper_arm(0), paper_arm(1), two_link_arm(),
                                      four_link_arm(Vector3(0.3, -0.2, 0.7))};
  for (const ArmModel& arm : arms) {
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = random_q(rng, arm.nq());
      ArmData data(arm);
      forward_kinematics(arm, data, q);
      const Eigen::MatrixXd J = compute_jacobian(arm, data);
      const Eigen::MatrixXd J_fd = fd_jacobian_tip(arm, q);
      EXPECT_MATRIX_NEAR(J, J_fd, kFdTol) << arm.name << " trial " << trial;
      // The FD estimate is a genuinely independent computation: it carries truncation and
      // round-off error, so it must not coincide bit for bit with the analytic Jacobian.
      EXPECT_GT((J - J_fd).cwiseAbs().maxCoeff(), 0.0) << arm.name << " trial " << trial;
    }
  }
}

TEST(Kinematics, HandPointPoseIsTipPlusRotatedOffset) {
  // x_s = (p + R(φ) s, φ): explicit check at a hand angle of π/2.
  const ArmModel arm = two_link_arm();
  ArmData data(arm);
  forward_kinematics(arm, data, Eigen::Vector2d(kPi / 4, kPi / 4));  // φ = π/2
  const Vector3 xs = hand_point_pose(data, Vector2(0.1, 0.02));
  const double r = std::sqrt(0.5);
  // R(π/2)(0.1, 0.02) = (−0.02, 0.1)
  EXPECT_MATRIX_NEAR(xs, Vector3(r - 0.02, r + 0.5 + 0.1, kPi / 2), 1e-15);
}

TEST(Kinematics, PaperStickTipsAtInitialConfiguration) {
  // docs/model.md §4: sticks s = (0.1, 0) in both hands give x_1s = (0.3, 0.5, 0),
  // x_2s = (0.3, 0.5, π).
  const Eigen::VectorXd q0 = paper_q0();
  ArmModel a1 = paper_arm(0), a2 = paper_arm(1);
  ArmData d1(a1), d2(a2);
  forward_kinematics(a1, d1, q0.head(3));
  forward_kinematics(a2, d2, q0.tail(3));
  EXPECT_MATRIX_NEAR(hand_point_pose(d1, Vector2(0.1, 0.0)), Vector3(0.3, 0.5, 0.0), 1e-12);
  EXPECT_MATRIX_NEAR(hand_point_pose(d2, Vector2(0.1, 0.0)), Vector3(0.3, 0.5, kPi), 1e-12);
}

TEST(Kinematics, HandPointJacobianMatchesCentralDifferencesOfHandPointPose) {
  std::mt19937 rng(777);
  std::uniform_real_distribution<double> us(-0.3, 0.3);
  const std::vector<ArmModel> arms = {paper_arm(0), paper_arm(1),
                                      four_link_arm(Vector3(-0.1, 0.4, -1.2))};
  for (const ArmModel& arm : arms) {
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = random_q(rng, arm.nq());
      const Vector2 s(us(rng), us(rng));
      ArmData data(arm);
      forward_kinematics(arm, data, q);
      compute_jacobian(arm, data);
      PlanarJacobian J_s;
      hand_point_jacobian(data, s, J_s);
      ASSERT_EQ(J_s.cols(), arm.nq());
      const Eigen::MatrixXd J_fd = test::central_difference(
          [&](const Eigen::VectorXd& x) {
            ArmData dx(arm);
            forward_kinematics(arm, dx, x);
            return hand_point_pose(dx, s);
          },
          q, kFdStep);
      EXPECT_MATRIX_NEAR(J_s, J_fd, kFdTol) << arm.name << " trial " << trial;
      EXPECT_GT((J_s - J_fd).cwiseAbs().maxCoeff(), 0.0);
    }
  }
}

TEST(Kinematics, HandPointJacobianWithZeroOffsetIsTipJacobian) {
  const ArmModel arm = paper_arm(1);
  ArmData data(arm);
  forward_kinematics(arm, data, Eigen::Vector3d(0.3, -1.1, 2.0));
  compute_jacobian(arm, data);
  PlanarJacobian J_s;
  hand_point_jacobian(data, Vector2::Zero(), J_s);
  EXPECT_MATRIX_NEAR(J_s, data.J, 0.0);
}

TEST(Kinematics, BaseTranslationShiftsTipAndLeavesJacobianUnchanged) {
  std::mt19937 rng(99);
  const ArmModel a0 = four_link_arm(Vector3(0.0, 0.0, 0.0));
  const ArmModel a1 = four_link_arm(Vector3(0.7, -0.3, 0.0));
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = random_q(rng, 4);
    ArmData d0(a0), d1(a1);
    const Vector3 x0 = forward_kinematics(a0, d0, q);
    const Vector3 x1 = forward_kinematics(a1, d1, q);
    EXPECT_MATRIX_NEAR(x1, x0 + Vector3(0.7, -0.3, 0.0), 1e-14);
    EXPECT_MATRIX_NEAR(compute_jacobian(a1, d1), compute_jacobian(a0, d0), 1e-14);
  }
}

TEST(Kinematics, BaseAngleActsAsOffsetOfFirstJointAndRotatesTheChain) {
  std::mt19937 rng(4242);
  const double theta_b = 0.9;
  const Vector2 base_p(0.2, 0.1);
  const ArmModel rotated = four_link_arm(Vector3(base_p.x(), base_p.y(), theta_b));
  const ArmModel plain = four_link_arm(Vector3(base_p.x(), base_p.y(), 0.0));
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = random_q(rng, 4);
    Eigen::VectorXd q_shift = q;
    q_shift[0] += theta_b;
    // Base angle θ_b adds to every link angle, exactly like an offset on joint 1.
    const Vector3 x_rot = fk(rotated, q);
    EXPECT_MATRIX_NEAR(x_rot, fk(plain, q_shift), 1e-14);
    // Equivalently: the tip relative to the base is rotated by R(θ_b).
    const Vector3 x_plain = fk(plain, q);
    const Vector2 p_expected = base_p + rotation(theta_b) * (x_plain.head<2>() - base_p);
    EXPECT_MATRIX_NEAR(x_rot.head<2>(), p_expected, 1e-14);
    EXPECT_NEAR(x_rot.z(), x_plain.z() + theta_b, 1e-14);
    // Link angles include the base angle.
    ArmData d(rotated);
    forward_kinematics(rotated, d, q);
    EXPECT_NEAR(d.link_angles[0], theta_b + q[0], 1e-15);
    EXPECT_NEAR(d.link_angles[3], theta_b + q.sum(), 1e-14);
  }
  // Base at angle π/2 with q = 0: the chain points straight up from the base.
  const ArmModel up = four_link_arm(Vector3(1.0, 2.0, kPi / 2));
  EXPECT_MATRIX_NEAR(fk(up, Eigen::VectorXd::Zero(4)), Vector3(1.0, 2.9, kPi / 2), 1e-14);
}

TEST(Kinematics, JacobianWithBaseAngleMatchesCentralDifferences) {
  std::mt19937 rng(31337);
  const ArmModel arm = four_link_arm(Vector3(0.5, 0.5, -2.3));
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = random_q(rng, 4);
    ArmData data(arm);
    forward_kinematics(arm, data, q);
    EXPECT_MATRIX_NEAR(compute_jacobian(arm, data), fd_jacobian_tip(arm, q), kFdTol);
  }
}

}  // namespace
}  // namespace coop
