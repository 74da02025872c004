// Controllers of spec §6 against the zero-error property τ = g(q) and against independent,
// explicitly written 6×6 formulations of Eqs. (8), (9), (15) and (16).

#include "coop/control/controller.hpp"

#include <gtest/gtest.h>

#include <random>

#include "coop/arm/dynamics.hpp"
#include "coop/arm/kinematics.hpp"
#include "support/compare.hpp"
#include "support/paper_fixture.hpp"

namespace coop {
namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

Vector6 gravity_torques(const CooperativeModel& m, const Eigen::VectorXd& q) {
  Vector6 g;
  for (int i = 0; i < 2; ++i) {
    ArmData d(m.arms[static_cast<std::size_t>(i)]);
    g.segment<3>(3 * i) =
        compute_gravity(m.arms[static_cast<std::size_t>(i)], d, q.segment(3 * i, 3), m.gravity);
  }
  return g;
}

Vector6 run_update(ControllerType type, double t, const Eigen::VectorXd& q,
                   const Eigen::VectorXd& dq) {
  auto c = make_configured_controller(test::paper_controller_setup(), test::paper_params(type));
  Eigen::VectorXd tau(6);
  EXPECT_EQ(c->update(t, q, dq, tau), Status::kOk);
  return tau;
}

struct Reference {
  Eigen::VectorXd q_bar, dq_bar;
};

Reference joint_reference(double t) {
  const ControllerSetup s = test::paper_controller_setup();
  JointReferenceData r(s.model);
  EXPECT_EQ(compute_joint_reference(s.model, s.reference, r, t), Status::kOk);
  return {r.q_bar, r.dq_bar};
}

// J_s = diag(J_1s, J_2s) written out from the spec §4 formula, stick (0.1, 0).
Matrix6 stick_jacobian(const CooperativeModel& m, const Eigen::VectorXd& q, Vector6* x_s) {
  Matrix6 J = Matrix6::Zero();
  for (int i = 0; i < 2; ++i) {
    const ArmModel& arm = m.arms[static_cast<std::size_t>(i)];
    ArmData d(arm);
    const Vector3 x = forward_kinematics(arm, d, q.segment(3 * i, 3));
    compute_jacobian(arm, d);
    const double phi = x.z();
    const Vector2 dRs = 0.1 * Vector2(-std::sin(phi), std::cos(phi));
    J.block<2, 3>(3 * i, 3 * i) = d.J.topRows<2>() + dRs * d.J.row(2);
    J.block<1, 3>(3 * i + 2, 3 * i) = d.J.row(2);
    if (x_s != nullptr) {
      x_s->segment<2>(3 * i) = x.head<2>() + 0.1 * Vector2(std::cos(phi), std::sin(phi));
      (*x_s)[3 * i + 2] = phi;
    }
  }
  return J;
}

// U = (W† V) with W† = ½(I; I), V = (−I; I) (spec §4).
Matrix6 explicit_U() {
  Matrix6 U;
  const Matrix3 I = Matrix3::Identity();
  U << 0.5 * I, -I, 0.5 * I, I;
  return U;
}

class AtReference : public ::testing::TestWithParam<double> {};

TEST_P(AtReference, EverySchemeGivesGravityCompensationOnlyAtZeroError) {
  const double t = GetParam();
  const Reference r = joint_reference(t);
  const Vector6 g = gravity_torques(test::paper_cooperative_model(), r.q_bar);
  for (ControllerType type : {ControllerType::kObjectSpace, ControllerType::kJointSpace,
                              ControllerType::kObjectSpaceTaskSpec, ControllerType::kGravity}) {
    // Gains reach 3.6e5 N/m; the kinematic chain is exact to ~1e-16 m, so 1e-9 N·m is tight.
    EXPECT_MATRIX_NEAR(run_update(type, t, r.q_bar, r.dq_bar), g, 1e-9) << to_string(type);
  }
  EXPECT_MATRIX_NEAR(run_update(ControllerType::kNone, t, r.q_bar, r.dq_bar), Vector6::Zero(), 0);
}

INSTANTIATE_TEST_SUITE_P(Times, AtReference, ::testing::Values(0.0, 0.37, 1.0, 1.61, 2.0, 3.5));

class RandomState : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    r = joint_reference(t);
    q = r.q_bar + 0.05 * Eigen::VectorXd::NullaryExpr(6, [&] { return u(rng); });
    dq = Eigen::VectorXd::NullaryExpr(6, [&] { return u(rng); });
  }
  double t = 0.8;
  Reference r;
  Eigen::VectorXd q, dq;
};

TEST_F(RandomState, JointSpaceIsEq15) {
  const ControllerParams p = test::paper_params(ControllerType::kJointSpace);
  const Vector6 expected = p.kp.cwiseProduct(r.q_bar - q) + p.kd.cwiseProduct(r.dq_bar - dq) +
                           gravity_torques(test::paper_cooperative_model(), q);
  EXPECT_MATRIX_NEAR(run_update(ControllerType::kJointSpace, t, q, dq), expected, 1e-8);
}

TEST_F(RandomState, ObjectSpaceTaskSpecIsEq16) {
  const CooperativeModel m = test::paper_cooperative_model();
  const ControllerParams p = test::paper_params(ControllerType::kObjectSpaceTaskSpec);
  const Matrix6 J_s = stick_jacobian(m, q, nullptr);
  const Matrix6 U = explicit_U();
  // Eq. (16), then Eq. (3) and Eq. (9)
  const Vector6 h_o = p.kp.asDiagonal() * (U.transpose() * J_s * (r.q_bar - q)) +
                      p.kd.asDiagonal() * (U.transpose() * J_s * (r.dq_bar - dq));
  const Vector6 expected = J_s.transpose() * (U * h_o) + gravity_torques(m, q);
  EXPECT_MATRIX_NEAR(run_update(ControllerType::kObjectSpaceTaskSpec, t, q, dq), expected, 1e-7);
}

TEST_F(RandomState, ObjectSpaceIsEqs6To9WithSpecReferences) {
  const CooperativeModel m = test::paper_cooperative_model();
  const ControllerParams p = test::paper_params(ControllerType::kObjectSpace);
  Vector6 x_s;
  const Matrix6 J_s = stick_jacobian(m, q, &x_s);
  // Eqs. (6), (7)
  Vector6 x_o;
  x_o << 0.5 * (x_s.head<3>() + x_s.tail<3>()), x_s.tail<3>() - x_s.head<3>();
  const Vector6 dx_o = explicit_U().transpose() * J_s * dq;
  // Spec §6: x̄_a = (p̄_a(t), π/2), x̄_r = (0, 0, π); ẋ̄_o = (ṗ̄_a, 0, 0, 0, 0).
  const SegmentSample s = evaluate(test::paper_task().absolute_position, t);
  Vector6 x_ref, dx_ref;
  x_ref << s.p, kPi / 2, 0.0, 0.0, kPi;
  dx_ref << s.dp, 0.0, 0.0, 0.0, 0.0;
  // Eq. (8), Eq. (3), Eq. (9)
  const Vector6 h_o = p.kp.asDiagonal() * (x_ref - x_o) + p.kd.asDiagonal() * (dx_ref - dx_o);
  const Vector6 expected = J_s.transpose() * (explicit_U() * h_o) + gravity_torques(m, q);
  EXPECT_MATRIX_NEAR(run_update(ControllerType::kObjectSpace, t, q, dq), expected, 1e-7);
}

TEST(ControllerConfigure, RejectsWrongGainSizesNegativeGainsAndStrayGains) {
  const ControllerSetup s = test::paper_controller_setup();
  ControllerParams p = test::paper_params(ControllerType::kObjectSpace);
  p.kp.conservativeResize(5);
  EXPECT_THROW(make_configured_controller(s, p), std::invalid_argument);
  p = test::paper_params(ControllerType::kJointSpace);
  p.kd[3] = -1.0;
  EXPECT_THROW(make_configured_controller(s, p), std::invalid_argument);
  p = test::paper_params(ControllerType::kGravity);
  p.kp = Eigen::VectorXd::Ones(6);
  EXPECT_THROW(make_configured_controller(s, p), std::invalid_argument);
  p = test::paper_params(ControllerType::kObjectSpaceTaskSpec);
  p.kd[0] = std::nan("");
  EXPECT_THROW(make_configured_controller(s, p), std::invalid_argument);
}

TEST(ControllerUpdate, IsDeclaredNoexcept) {
  // noexcept is part of the member-function type since C++17.
  using CRef = const Eigen::Ref<const Eigen::VectorXd>&;
  using Update = Status (Controller::*)(double, CRef, CRef, Eigen::Ref<Eigen::VectorXd>) noexcept;
  static_assert(std::is_same_v<decltype(&Controller::update), Update>);
  SUCCEED();
}

TEST(ControllerUpdate, ReportsAFailedInversionAndFallsBackToGravity) {
  ControllerSetup s = test::paper_controller_setup();
  s.reference.task.relative_distance = 5.0;  // arms cannot be 5 m apart
  auto c = make_configured_controller(s, test::paper_params(ControllerType::kJointSpace));
  const Eigen::VectorXd q = test::paper_q0();
  Eigen::VectorXd tau(6);
  EXPECT_EQ(c->update(0.0, q, Eigen::VectorXd::Zero(6), tau), Status::kUnreachable);
  EXPECT_MATRIX_NEAR(tau, gravity_torques(s.model, q), 1e-12);
}

}  // namespace
}  // namespace coop
