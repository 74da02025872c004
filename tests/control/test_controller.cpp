// Controllers of docs/model.md §6 against the zero-error property τ = g(q) and against independent,
// explicitly written 6×6 formulations of Eqs. (8), (9), (15) and (16).

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "coop/control/controller.hpp"
#include "planar_arm/dynamics.hpp"
#include "planar_arm/kinematics.hpp"
#include "support/compare.hpp"
#include "support/paper_fixture.hpp"

namespace coop {
namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

Vector6 gravity_torques(const SystemModel& m, const Eigen::VectorXd& q) {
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

// J_s = diag(J_1s, J_2s) written out from the docs/model.md §4 formula, stick (0.1, 0).
Matrix6 stick_jacobian(const SystemModel& m, const Eigen::VectorXd& q, Vector6* x_s) {
  Matrix6 J = Matrix6::Zero();
  for (int i = 0; i < 2; ++i) {
    const ArmModel arm = to_arm_model(m.arms[static_cast<std::size_t>(i)]);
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

// U = (W† V) with W† = ½(I; I), V = (−I; I) (docs/model.md §4).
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
  const SystemModel m = test::paper_cooperative_model();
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
  const SystemModel m = test::paper_cooperative_model();
  const ControllerParams p = test::paper_params(ControllerType::kObjectSpace);
  Vector6 x_s;
  const Matrix6 J_s = stick_jacobian(m, q, &x_s);
  // Eqs. (6), (7)
  Vector6 x_o;
  x_o << 0.5 * (x_s.head<3>() + x_s.tail<3>()), x_s.tail<3>() - x_s.head<3>();
  const Vector6 dx_o = explicit_U().transpose() * J_s * dq;
  // docs/model.md §6: x̄_a = (p̄_a(t), π/2), x̄_r = (0, 0, π); ẋ̄_o = (ṗ̄_a, 0, 0, 0, 0).
  const SegmentSample s = evaluate(test::paper_task().absolute_position, t);
  Vector6 x_ref, dx_ref;
  x_ref << s.p, kPi / 2, 0.0, 0.0, kPi;
  dx_ref << s.dp, 0.0, 0.0, 0.0, 0.0;
  // Eq. (8), Eq. (3), Eq. (9)
  const Vector6 h_o = p.kp.asDiagonal() * (x_ref - x_o) + p.kd.asDiagonal() * (dx_ref - dx_o);
  const Vector6 expected = J_s.transpose() * (explicit_U() * h_o) + gravity_torques(m, q);
  EXPECT_MATRIX_NEAR(run_update(ControllerType::kObjectSpace, t, q, dq), expected, 1e-7);
}

// --- A task other than the paper's ---------------------------------------------------------------
// Every quantity the paper's task sets to zero or to a symmetric value is nonzero or asymmetric
// here: absolute orientation φ̄_a = 0.2 rad, grasp angles (0.1, −0.15) rad, relative distance
// 0.25 m with sticks (0.125, 0) (a 0.25 m object), a different start, goal and duration, arm 2 on a
// rotated and displaced base, gravity with a horizontal component, nonzero proportional gains on
// the relative variables and gains that differ per component. Each scheme's torque is compared
// with Eqs. (8), (9), (15), (16) evaluated on quantities written out below: the quintic, the task
// inversion of Eqs. (10)–(14), a 3R closed-form inverse kinematics, the stick kinematics, J_s, U
// and g(q) (none of them taken from the library).
const Vector2 kOtherGravity(0.4, -9.81);

ControllerSetup other_setup(InversionMethod inversion = InversionMethod::kClosedForm) {
  ControllerSetup s;
  ArmModel a2 = test::paper_arm(1);
  a2.base = Vector3(0.62, 0.03, 0.1);
  s.model.arms = {test::paper_arm(0), a2};
  s.model.sticks = {planar_pose(0.125, 0.0, 0.0), planar_pose(0.125, 0.0, kPi)};
  s.model.gravity = kOtherGravity;
  s.model.finalize();
  s.reference.task.absolute_position = {Vector2(0.32, 0.45), Vector2(0.25, 0.5), 1.5};
  s.reference.task.absolute_orientation = 0.2;
  s.reference.task.relative_distance = 0.25;
  s.reference.task.grasp_angles = Vector2(0.1, -0.15);
  s.reference.task.inversion = inversion;
  s.reference.elbows = {Elbow::kNegative, Elbow::kPositive};
  return s;
}

ControllerParams other_params(ControllerType type) {
  ControllerParams p;
  p.type = type;
  switch (type) {
    case ControllerType::kObjectSpace:
      p.kp = test::vec({11000, 13000, 900, 400, 700, 30});
      p.kd = test::vec({9000, 7000, 800, 3000, 2000, 700});
      break;
    case ControllerType::kJointSpace:
      p.kp = test::vec({20000, 18000, 15000, 21000, 17000, 12000});
      p.kd = test::vec({400, 350, 300, 450, 320, 250});
      break;
    case ControllerType::kObjectSpaceTaskSpec:
      p.kp = test::vec({200000, 150000, 20000, 3000, 4000, 500});
      p.kd = test::vec({4000, 6000, 300, 2000, 1500, 400});
      break;
    default: break;
  }
  return p;
}

// Written-out planar chain of one 3R arm: joint origins, tip pose and geometric Jacobian.
struct Chain3 {
  Eigen::Matrix<double, 2, 4> o;  // o_1, o_2, o_3, tip
  Vector3 x;
  Matrix3 J;
  Vector2 c[3];  // link centres of mass
};

Chain3 chain3(const ArmModel& arm, const Eigen::Vector3d& q) {
  Chain3 ch;
  Vector2 o(arm.base.x(), arm.base.y());
  double th = arm.base.z();
  for (int k = 0; k < 3; ++k) {
    const Link& l = arm.links[static_cast<std::size_t>(k)];
    th += q[k];
    const Vector2 u(std::cos(th), std::sin(th));
    ch.o.col(k) = o;
    ch.c[k] = o + l.com * u;
    o += l.length * u;
  }
  ch.o.col(3) = o;
  ch.x << o, th;
  for (int k = 0; k < 3; ++k) {
    const Vector2 r = o - ch.o.col(k);
    ch.J.col(k) << -r.y(), r.x(), 1.0;
  }
  return ch;
}

// g_k = −Σ_{j≥k} (c_j − o_k) × m_j g: the torque that holds the links against gravity.
Eigen::Vector3d gravity3(const ArmModel& arm, const Eigen::Vector3d& q, const Vector2& g) {
  const Chain3 ch = chain3(arm, q);
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    for (int j = k; j < 3; ++j) {
      out[k] -= cross2(ch.c[j] - ch.o.col(k), arm.links[static_cast<std::size_t>(j)].mass * g);
    }
  }
  return out;
}

// 3R closed form: wrist w = p − ℓ_3 u(φ) − base, q_2 = ±acos((|w|² − ℓ_1² − ℓ_2²)/(2ℓ_1ℓ_2)),
// q_1 = atan2(w) − θ_b − atan2(ℓ_2 sin q_2, ℓ_1 + ℓ_2 cos q_2), q_3 = φ − θ_b − q_1 − q_2.
Eigen::Vector3d ik3(const ArmModel& arm, const Vector3& x, double elbow_sign) {
  const double l1 = arm.links[0].length, l2 = arm.links[1].length, l3 = arm.links[2].length;
  const Vector2 w =
      x.head<2>() - l3 * Vector2(std::cos(x.z()), std::sin(x.z())) - arm.base.head<2>();
  const double q2 = elbow_sign * std::acos((w.squaredNorm() - l1 * l1 - l2 * l2) / (2 * l1 * l2));
  const double q1 = std::atan2(w.y(), w.x()) - arm.base.z() -
                    std::atan2(l2 * std::sin(q2), l1 + l2 * std::cos(q2));
  return {q1, q2, x.z() - arm.base.z() - q1 - q2};
}

struct OtherReference {
  Vector3 x_tip[2], dx_tip[2];  // reference tip poses and twists, Eqs. (10)–(14) inverted
  Vector3 x_stick[2], dx_stick[2];
  Vector6 q_bar, dq_bar;
};

OtherReference other_reference(const ControllerSetup& s, double t) {
  const TaskReference& task = s.reference.task;
  const QuinticSegment& seg = task.absolute_position;
  const double tau = std::clamp(t / seg.duration, 0.0, 1.0);
  const double sv = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
  const double ds = (t >= 0.0 && t <= seg.duration)
                        ? 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / seg.duration
                        : 0.0;
  const Vector2 p_a = seg.start + sv * (seg.goal - seg.start);
  const Vector2 dp_a = ds * (seg.goal - seg.start);
  const double phi_a = task.absolute_orientation;
  const Vector2 u(std::cos(phi_a), std::sin(phi_a));
  OtherReference r;
  // p̄_1,2 = p̄_a ∓ ½ p̄_r u(φ̄_a), φ̄_1 = φ̄_a − φ̄_r1, φ̄_2 = π + φ̄_a − φ̄_r2; only p̄_a moves.
  r.x_tip[0] << p_a - 0.5 * task.relative_distance * u, phi_a - task.grasp_angles.x();
  r.x_tip[1] << p_a + 0.5 * task.relative_distance * u, kPi + phi_a - task.grasp_angles.y();
  const double elbow[2] = {-1.0, 1.0};
  for (int i = 0; i < 2; ++i) {
    r.dx_tip[i] << dp_a, 0.0;
    const double phi = r.x_tip[i].z();
    r.x_stick[i] << r.x_tip[i].head<2>() +
                        rotation(phi) * s.model.sticks[static_cast<std::size_t>(i)].p,
        phi;
    r.dx_stick[i] << dp_a, 0.0;  // φ̄_i is constant
    const ArmModel arm = to_arm_model(s.model.arms[static_cast<std::size_t>(i)]);
    const Eigen::Vector3d q = ik3(arm, r.x_tip[i], elbow[i]);
    r.q_bar.segment<3>(3 * i) = q;
    r.dq_bar.segment<3>(3 * i) = chain3(arm, q).J.partialPivLu().solve(r.dx_tip[i]);
  }
  return r;
}

// Stick tips x_is = (p_i + R(φ_i) s_i, φ_i) and J_s = diag(J_1s, J_2s), J_is = [J_p + R'(φ)s J_φ;
// J_φ].
Matrix6 other_stick_jacobian(const ControllerSetup& s, const Vector6& q, Vector6& x_s) {
  Matrix6 J = Matrix6::Zero();
  for (int i = 0; i < 2; ++i) {
    const Chain3 ch =
        chain3(to_arm_model(s.model.arms[static_cast<std::size_t>(i)]), q.segment<3>(3 * i));
    const Vector2& st = s.model.sticks[static_cast<std::size_t>(i)].p;
    const double phi = ch.x.z();
    x_s.segment<2>(3 * i) = ch.x.head<2>() + rotation(phi) * st;
    x_s[3 * i + 2] = phi;
    J.block<2, 3>(3 * i, 3 * i) = ch.J.topRows<2>() + rotation_derivative(phi) * st * ch.J.row(2);
    J.block<1, 3>(3 * i + 2, 3 * i) = ch.J.row(2);
  }
  return J;
}

Vector6 other_gravity(const ControllerSetup& s, const Vector6& q) {
  Vector6 g;
  for (int i = 0; i < 2; ++i) {
    g.segment<3>(3 * i) = gravity3(to_arm_model(s.model.arms[static_cast<std::size_t>(i)]),
                                   q.segment<3>(3 * i), s.model.gravity);
  }
  return g;
}

// τ of each scheme from the written-out formulas.
Vector6 other_expected(ControllerType type, const ControllerSetup& s, double t, const Vector6& q,
                       const Vector6& dq) {
  const OtherReference r = other_reference(s, t);
  const ControllerParams p = other_params(type);
  const Vector6 g = other_gravity(s, q);
  Vector6 x_s;
  const Matrix6 J_s = other_stick_jacobian(s, q, x_s);
  const Matrix6 U = explicit_U();
  switch (type) {
    case ControllerType::kNone: return Vector6::Zero();
    case ControllerType::kGravity: return g;
    case ControllerType::kJointSpace:  // Eq. (15)
      return p.kp.cwiseProduct(r.q_bar - q) + p.kd.cwiseProduct(r.dq_bar - dq) + g;
    case ControllerType::kObjectSpace: {  // Eqs. (6)–(9)
      Vector6 x_o, x_o_ref, dx_o_ref;
      x_o << 0.5 * (x_s.head<3>() + x_s.tail<3>()), x_s.tail<3>() - x_s.head<3>();
      x_o_ref << 0.5 * (r.x_stick[0] + r.x_stick[1]), r.x_stick[1] - r.x_stick[0];
      dx_o_ref << 0.5 * (r.dx_stick[0] + r.dx_stick[1]), r.dx_stick[1] - r.dx_stick[0];
      const Vector6 h_o = p.kp.asDiagonal() * (x_o_ref - x_o) +
                          p.kd.asDiagonal() * (dx_o_ref - U.transpose() * J_s * dq);
      return J_s.transpose() * (U * h_o) + g;
    }
    case ControllerType::kObjectSpaceTaskSpec: {  // Eq. (16), (3), (9)
      const Vector6 h_o = p.kp.asDiagonal() * (U.transpose() * J_s * (r.q_bar - q)) +
                          p.kd.asDiagonal() * (U.transpose() * J_s * (r.dq_bar - dq));
      return J_s.transpose() * (U * h_o) + g;
    }
  }
  return Vector6::Zero();
}

constexpr ControllerType kEveryController[] = {
    ControllerType::kNone, ControllerType::kGravity, ControllerType::kObjectSpace,
    ControllerType::kJointSpace, ControllerType::kObjectSpaceTaskSpec};

TEST(OtherTask, WrittenOutReferenceIsTheTask) {
  // The test's own reference must realise the task (else the comparisons below prove nothing):
  // forward kinematics of q̄ gives the reference tip poses, J q̄̇ the reference twists, and the
  // elbows are on the requested branches.
  const ControllerSetup s = other_setup();
  for (double t : {0.0, 0.4, 0.75, 1.5, 2.0}) {
    const OtherReference r = other_reference(s, t);
    for (int i = 0; i < 2; ++i) {
      const Chain3 ch = chain3(to_arm_model(s.model.arms[static_cast<std::size_t>(i)]),
                               r.q_bar.segment<3>(3 * i));
      EXPECT_MATRIX_NEAR(ch.x, r.x_tip[i], 1e-14) << "t = " << t;
      EXPECT_MATRIX_NEAR(Vector3(ch.J * r.dq_bar.segment<3>(3 * i)), r.dx_tip[i], 1e-14);
    }
    EXPECT_LT(r.q_bar[1], 0.0);
    EXPECT_GT(r.q_bar[4], 0.0);
    // The relative stick variables are not the paper's (0, 0, π): the grasp angles rotate the
    // sticks apart (measured |x̄_r,p| = 6.5 mm).
    EXPECT_GT((r.x_stick[1] - r.x_stick[0]).head<2>().norm(), 5e-3);
  }
}

TEST(OtherTask, EverySchemeGivesGravityCompensationOnlyAtZeroError) {
  for (InversionMethod inversion : {InversionMethod::kClosedForm, InversionMethod::kClik}) {
    const ControllerSetup s = other_setup(inversion);
    for (double t : {0.0, 0.6, 1.5, 2.0}) {
      const OtherReference r = other_reference(s, t);
      const Vector6 g = other_gravity(s, r.q_bar);
      for (ControllerType type : kEveryController) {
        auto c = make_configured_controller(s, other_params(type));
        Eigen::VectorXd tau(6);
        ASSERT_EQ(c->update(t, r.q_bar, r.dq_bar, tau), Status::kOk) << to_string(type);
        const Vector6 expected = type == ControllerType::kNone ? Vector6::Zero() : g;
        // Measured worst 3.7e-13 N·m (closed form), 1.5e-12 N·m (CLIK, iterated to its 1e-13
        // tolerance from the closed-form seed); bounds 2e-12 and 1e-11 (5–7×).
        EXPECT_MATRIX_NEAR(tau, expected, inversion == InversionMethod::kClik ? 1e-11 : 2e-12)
            << to_string(type) << " t = " << t
            << (inversion == InversionMethod::kClik ? " clik" : "");
      }
    }
  }
}

TEST(OtherTask, EachSchemeMatchesItsWrittenOutFormulaAwayFromTheReference) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (InversionMethod inversion : {InversionMethod::kClosedForm, InversionMethod::kClik}) {
    const ControllerSetup s = other_setup(inversion);
    for (double t : {0.3, 0.9, 1.7}) {
      const OtherReference r = other_reference(s, t);
      const Vector6 q = r.q_bar + 0.03 * Vector6::NullaryExpr([&] { return u(rng); });
      const Vector6 dq = 0.5 * Vector6::NullaryExpr([&] { return u(rng); });
      for (ControllerType type : kEveryController) {
        auto c = make_configured_controller(s, other_params(type));
        Eigen::VectorXd tau(6);
        ASSERT_EQ(c->update(t, q, dq, tau), Status::kOk) << to_string(type);
        const Vector6 expected = other_expected(type, s, t, q, dq);
        const double err = (Vector6(tau) - expected).cwiseAbs().maxCoeff();
        const bool clik = inversion == InversionMethod::kClik;
        // Measured worst 9.0e-12 N·m for both inversions (round-off of ~1e3 N·m torques built
        // from gains up to 2e5); bound 5e-11 (5.5×).
        EXPECT_LE(err, 5e-11) << to_string(type) << " t = " << t << (clik ? " clik" : "") << "\n"
                              << Vector6(tau).transpose() << "\n"
                              << expected.transpose();
        // A nontrivial control action was compared (not just g(q)).
        if (type != ControllerType::kNone && type != ControllerType::kGravity) {
          EXPECT_GT((Vector6(tau) - other_gravity(s, q)).cwiseAbs().maxCoeff(), 1.0);
        }
      }
    }
  }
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

TEST(ControllerUpdate, ASequenceOfUpdatesGivesTheTorquesOfFreshControllersBitForBit) {
  // update() keeps the kinematics and g(q) of an arm whose joints are bit for bit those of the
  // last call. Along a sequence that moves arm 2 only, then one joint of arm 1 by one ulp, then
  // only q̇ and t, then a joint from +0.0 to −0.0, every scheme's τ must equal, to the last bit,
  // that of a controller configured afresh for each state. A cache that keeps an arm whose
  // joints moved (keyed on the wrong joints, or on one joint per arm) gives torques off by
  // 1e-14 … 1e-12 here at the one-ulp step.
  const ControllerSetup s = test::paper_controller_setup();
  const Reference r = joint_reference(0.8);
  std::vector<Eigen::VectorXd> qs, dqs;
  std::vector<double> ts;
  Eigen::VectorXd q = r.q_bar;
  q[0] = 0.0;  // a joint at exactly +0.0 for the last state
  q[4] += 0.03;
  Eigen::VectorXd dq = Eigen::VectorXd::LinSpaced(6, -0.4, 0.6);
  const auto push = [&](double t) {
    qs.push_back(q);
    dqs.push_back(dq);
    ts.push_back(t);
  };
  push(0.8);
  q.segment(3, 3) += Eigen::Vector3d(0.02, -0.01, 0.015);  // arm 2 only
  push(0.8);
  q[1] = std::nextafter(q[1], 10.0);  // arm 1, one ulp
  push(0.8);
  dq[2] += 0.1;  // q unchanged
  push(0.81);
  q[0] = -0.0;  // arm 1: the same value, another bit pattern
  push(0.81);
  for (ControllerType type :
       {ControllerType::kNone, ControllerType::kGravity, ControllerType::kObjectSpace,
        ControllerType::kJointSpace, ControllerType::kObjectSpaceTaskSpec}) {
    auto c = make_configured_controller(s, test::paper_params(type));
    Eigen::VectorXd tau(6), tau_fresh(6);
    for (std::size_t k = 0; k < qs.size(); ++k) {
      ASSERT_EQ(c->update(ts[k], qs[k], dqs[k], tau), Status::kOk);
      auto fresh = make_configured_controller(s, test::paper_params(type));
      ASSERT_EQ(fresh->update(ts[k], qs[k], dqs[k], tau_fresh), Status::kOk);
      EXPECT_TRUE((tau.array() == tau_fresh.array()).all())
          << to_string(type) << ", state " << k << ": " << (tau - tau_fresh).transpose();
    }
  }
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
