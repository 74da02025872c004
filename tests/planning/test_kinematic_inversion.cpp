// Kinematic inversion: closed-form 3R and CLIK (include/coop/planning/kinematic_inversion.hpp).

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <random>

#include "planar_arm/kinematics.hpp"
#include "coop/planning/kinematic_inversion.hpp"
#include "support/compare.hpp"
#include "support/paper_fixture.hpp"

namespace coop {
namespace {

using test::paper_arm;
using test::paper_cooperative_model;
using test::paper_q0;
using test::paper_task;

constexpr double kFdStep = 1e-6;

JointReferenceModel paper_reference(InversionMethod method = InversionMethod::kClosedForm) {
  JointReferenceModel ref;
  ref.task = paper_task();
  ref.task.inversion = method;
  ref.elbows = {Elbow::kNegative, Elbow::kPositive};
  return ref;
}

// Tip pose by the reference planar algorithms (tests/support/planar_arm).
Vector3 fk(const ArmModel& arm, const Eigen::VectorXd& q) {
  ArmData d(arm);
  return forward_kinematics(arm, d, q);
}
Vector3 fk(const ChainModel<Planar>& arm, const Eigen::VectorXd& q) {
  return fk(to_arm_model(arm), q);
}

TaskVector task_of(const SystemModel& m, const Eigen::VectorXd& q) {
  const int n1 = m.arms[0].nq();
  return task_variables(fk(m.arms[0], q.head(n1)), fk(m.arms[1], q.tail(m.arms[1].nq())));
}

void tips_at(const TaskReference& task, double t, Vector3& x1, Vector3& dx1, Vector3& x2,
             Vector3& dx2) {
  TaskVector x, dx;
  evaluate_task_reference(task, t, x, dx);
  tip_poses_from_task(x, dx, x1, dx1, x2, dx2);
}

using test::four_link_arm;

SystemModel four_link_pair() {
  SystemModel m;
  m.arms = {four_link_arm(Vector3(0.0, 0.0, 0.0)), four_link_arm(Vector3(0.6, 0.0, 0.0))};
  m.sticks = {planar_pose(0.1, 0.0, 0.0), planar_pose(0.1, 0.0, kPi)};
  m.finalize();
  return m;
}

TEST(KinematicInversion, ClosedFormAtStartGivesSpecJointAngles) {
  // docs/model.md §5: q̄_1(0) = (2.2143, −π/2, −0.6435), q̄_2(0) = (0.9273, π/2, 0.6435).
  const SystemModel m = paper_cooperative_model();
  const JointReferenceModel ref = paper_reference();
  JointReferenceData data(m);
  ASSERT_EQ(compute_joint_reference(m, ref, data, 0.0), Status::kOk);
  // The closed form is a handful of atan2/acos evaluations: round-off ~1e-15. acos near
  // c_2 = 0 (q_2 = ±π/2) is well conditioned.
  EXPECT_MATRIX_NEAR(data.q_bar, paper_q0(), 1e-12);
  // The four-digit values printed in docs/model.md §5.
  EXPECT_NEAR(data.q_bar[0], 2.2143, 5e-5);
  EXPECT_NEAR(data.q_bar[2], -0.6435, 5e-5);
  EXPECT_NEAR(data.q_bar[3], 0.9273, 5e-5);
  // Elbows point outward: arm 1 negative, arm 2 positive.
  EXPECT_LT(data.q_bar[1], 0.0);
  EXPECT_GT(data.q_bar[4], 0.0);
  // At rest at t = 0.
  EXPECT_MATRIX_NEAR(data.dq_bar, Eigen::VectorXd::Zero(6), 1e-15);
}

TEST(KinematicInversion, InverseKinematics3rDirectlyAndBothElbows) {
  const Eigen::VectorXd q0 = paper_q0();
  const ArmModel a1 = paper_arm(0), a2 = paper_arm(1);
  JointVector q;
  ASSERT_EQ(inverse_kinematics_3r(a1, Vector3(0.2, 0.5, 0.0), Elbow::kNegative, q), Status::kOk);
  EXPECT_MATRIX_NEAR(q, q0.head(3), 1e-12);
  ASSERT_EQ(inverse_kinematics_3r(a2, Vector3(0.4, 0.5, kPi), Elbow::kPositive, q), Status::kOk);
  EXPECT_MATRIX_NEAR(q, q0.tail(3), 1e-12);
  // The other elbow reaches the same pose with the mirrored elbow angle.
  ASSERT_EQ(inverse_kinematics_3r(a1, Vector3(0.2, 0.5, 0.0), Elbow::kPositive, q), Status::kOk);
  EXPECT_NEAR(q[1], kPi / 2, 1e-12);
  EXPECT_MATRIX_NEAR(fk(a1, q), Vector3(0.2, 0.5, 0.0), 1e-12);
}

TEST(KinematicInversion, InverseKinematics3rRoundTripsAtRandomReachablePoses) {
  std::mt19937 rng(51);
  std::uniform_real_distribution<double> u(-kPi, kPi);
  ArmModel arm = paper_arm(1);
  arm.base.z() = 0.4;  // a rotated base must be handled too
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector3d q_true(u(rng), u(rng), u(rng));
    if (std::abs(std::sin(q_true[1])) < 0.05) continue;  // skip near-singular elbows
    const Elbow elbow = q_true[1] > 0 ? Elbow::kPositive : Elbow::kNegative;
    const Vector3 x = fk(arm, q_true);
    JointVector q;
    JointVector near = q_true;
    ASSERT_EQ(inverse_kinematics_3r(arm, x, elbow, q, &near), Status::kOk);
    // Conditioning of acos at |sin q_2| ≥ 0.05 amplifies round-off by ≤ 20: 1e-11.
    EXPECT_MATRIX_NEAR(q, q_true, 1e-11) << "trial " << trial;
  }
}

TEST(KinematicInversion, InverseKinematics3rPicksFirstJointNearestToHint) {
  const ArmModel a1 = paper_arm(0);
  const Eigen::VectorXd q0 = paper_q0().head(3);
  for (int k : {-2, -1, 1, 3}) {
    JointVector near = q0;
    near[0] += 2.0 * kPi * k + 0.3;  // off by a turn count plus less than π
    JointVector q;
    ASSERT_EQ(inverse_kinematics_3r(a1, Vector3(0.2, 0.5, 0.0), Elbow::kNegative, q, &near),
              Status::kOk);
    EXPECT_NEAR(q[0], q0[0] + 2.0 * kPi * k, 1e-12) << "k=" << k;
    EXPECT_NEAR(q[1], q0[1], 1e-12);
    // q_3 = φ − θ_b − q_1 − q_2 keeps the tip angle φ = 0 exactly as requested (unwrapped).
    EXPECT_NEAR(q.sum(), 0.0, 1e-12);
  }
}

TEST(KinematicInversion, InverseKinematics3rUnreachableLeavesJointsUntouched) {
  const ArmModel a1 = paper_arm(0);
  JointVector q = JointVector::Constant(3, 42.0);
  EXPECT_EQ(inverse_kinematics_3r(a1, Vector3(2.0, 2.0, 0.0), Elbow::kNegative, q),
            Status::kUnreachable);
  EXPECT_MATRIX_NEAR(q, Eigen::VectorXd::Constant(3, 42.0), 0.0);
  // Too close to the base for ℓ_1 − ℓ_2 = 0.1: wrist at distance 0.05.
  EXPECT_EQ(inverse_kinematics_3r(a1, Vector3(0.25, 0.0, 0.0), Elbow::kNegative, q),
            Status::kUnreachable);
  EXPECT_MATRIX_NEAR(q, Eigen::VectorXd::Constant(3, 42.0), 0.0);
}

TEST(KinematicInversion, InverseKinematics3rRejectsNon3rArms) {
  JointVector q;
  EXPECT_EQ(inverse_kinematics_3r(four_link_arm(Vector3::Zero()), Vector3(0.3, 0.3, 0.0),
                                  Elbow::kPositive, q),
            Status::kSingular);
  ArmModel two;
  two.name = "two";
  two.links = {{0.4, 0.2, 1.0, 0.1, 0.0}, {0.3, 0.15, 1.0, 0.1, 0.0}};
  EXPECT_EQ(inverse_kinematics_3r(two, Vector3(0.3, 0.3, 0.0), Elbow::kPositive, q),
            Status::kSingular);
}

TEST(KinematicInversion, InverseVelocitySolvesTipTwistAndDetectsSingularity) {
  std::mt19937 rng(52);
  std::uniform_real_distribution<double> u(-kPi, kPi), v(-1.0, 1.0);
  for (const ArmModel& arm : {paper_arm(0), four_link_arm(Vector3(0.1, 0.2, 0.3))}) {
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd q(arm.nq());
      for (int k = 0; k < arm.nq(); ++k) q[k] = u(rng);
      const Vector3 dx(v(rng), v(rng), v(rng));
      ArmData d(arm);
      ChainData<Planar> chain_data(to_chain(arm));
      JointVector dq;
      if (inverse_velocity(arm, chain_data, q, dx, dq) != Status::kOk) continue;  // near-singular
      forward_kinematics(arm, d, q);
      const Eigen::MatrixXd J = compute_jacobian(arm, d);
      EXPECT_MATRIX_NEAR(Eigen::VectorXd(J * dq), dx, 1e-8) << arm.name;
      if (arm.nq() > 3) {
        // Minimum norm: dq lies in the row space of J (no null-space component).
        const Eigen::MatrixXd P = J.transpose() * (J * J.transpose()).inverse() * J;
        EXPECT_MATRIX_NEAR(Eigen::VectorXd(P * dq), dq, 1e-8);
      }
    }
  }
  // Stretched 3R arm (q = 0): J has rank 2, J Jᵀ is singular. Damped least squares keeps q̇
  // bounded: ‖Jᵀ(J Jᵀ + λ²I)⁻¹‖ ≤ 1/(2λ) with λ = λ_max at σ_min = 0.
  const ArmModel a1 = paper_arm(0);
  ArmData d(a1);
  ChainData<Planar> chain_data(to_chain(a1));
  JointVector dq;
  double sigma = -1.0;
  const VelocityInversionOptions opt;
  const Vector3 dx(0.1, 0.0, 0.0);  // along the stretched arm: not achievable
  EXPECT_EQ(inverse_velocity(a1, chain_data, Eigen::VectorXd::Zero(3), dx, dq, opt, &sigma),
            Status::kDamped);
  EXPECT_NEAR(sigma, 0.0, 1e-7);
  ASSERT_TRUE(dq.allFinite());
  EXPECT_LE(dq.norm(), dx.norm() / (2.0 * opt.max_damping) + 1e-12);
  // An achievable twist at the singularity (rotation about the base) is still realised.
  const Vector3 dx_ok(0.0, 0.9, 1.0);  // q̇ = (1, 0, 0)
  EXPECT_EQ(inverse_velocity(a1, chain_data, Eigen::VectorXd::Zero(3), dx_ok, dq, opt), Status::kDamped);
  forward_kinematics(a1, d, Eigen::VectorXd::Zero(3));
  EXPECT_MATRIX_NEAR(Eigen::VectorXd(compute_jacobian(a1, d) * dq), dx_ok, 1e-3);
}

TEST(KinematicInversion, ClosedFormReproducesTipPosesAlongThePath) {
  const SystemModel m = paper_cooperative_model();
  const JointReferenceModel ref = paper_reference();
  JointReferenceData data(m);
  for (int i = 0; i < 50; ++i) {
    const double t = 4.0 * i / 49.0;
    ASSERT_EQ(compute_joint_reference(m, ref, data, t), Status::kOk) << "t=" << t;
    Vector3 x1, dx1, x2, dx2;
    tips_at(ref.task, t, x1, dx1, x2, dx2);
    const Eigen::VectorXd q = data.q_bar;
    EXPECT_MATRIX_NEAR(fk(m.arms[0], q.head(3)), x1, 1e-12) << "t=" << t;
    EXPECT_MATRIX_NEAR(fk(m.arms[1], q.tail(3)), x2, 1e-12) << "t=" << t;
    // The task variables themselves.
    TaskVector x, dx;
    evaluate_task_reference(ref.task, t, x, dx);
    EXPECT_MATRIX_NEAR(task_of(m, q), x, 1e-12) << "t=" << t;
    // Elbows stay outward all along.
    EXPECT_LT(q[1], 0.0);
    EXPECT_GT(q[4], 0.0);
  }
}

TEST(KinematicInversion, ClosedFormVelocityIsTimeDerivativeOfJointReference) {
  const SystemModel m = paper_cooperative_model();
  const JointReferenceModel ref = paper_reference();
  JointReferenceData data(m), dp(m), dm(m);
  double max_rate = 0.0;
  for (int i = 0; i < 60; ++i) {
    const double t = 0.05 + 3.9 * i / 59.0;
    ASSERT_EQ(compute_joint_reference(m, ref, data, t), Status::kOk);
    ASSERT_EQ(compute_joint_reference(m, ref, dp, t + kFdStep), Status::kOk);
    ASSERT_EQ(compute_joint_reference(m, ref, dm, t - kFdStep), Status::kOk);
    const Eigen::VectorXd fd = (dp.q_bar - dm.q_bar) / (2.0 * kFdStep);
    // |q̄| ~ 3 rad: round-off eps·3/h ~ 7e-10; truncation h²/6·|q̄'''| ~ 1e-12 → 1e-8.
    EXPECT_MATRIX_NEAR(data.dq_bar, fd, 1e-8) << "t=" << t;
    max_rate = std::max(max_rate, data.dq_bar.cwiseAbs().maxCoeff());
  }
  EXPECT_GT(max_rate, 0.05);  // the motion phase was sampled with non-trivial rates
}

TEST(KinematicInversion, ClikAgreesWithClosedFormAlongThePaperTask) {
  // docs/model.md §5: a CLIK solver must agree with the closed form to 1e-9 rad.
  const SystemModel m = paper_cooperative_model();
  const JointReferenceModel closed = paper_reference(InversionMethod::kClosedForm);
  const JointReferenceModel clik = paper_reference(InversionMethod::kClik);
  JointReferenceData dc(m), di(m);
  for (int i = 0; i < 100; ++i) {
    const double t = 4.0 * i / 99.0;
    ASSERT_EQ(compute_joint_reference(m, closed, dc, t), Status::kOk) << "t=" << t;
    const Status s = compute_joint_reference(m, clik, di, t);
    ASSERT_TRUE(ok(s)) << "t=" << t << " status " << to_string(s);
    EXPECT_MATRIX_NEAR(di.q_bar, dc.q_bar, 1e-9) << "t=" << t;
    // J is square here, so J⁺ ẋ̄ = J⁻¹ ẋ̄: the rates agree up to the conditioning of J.
    EXPECT_MATRIX_NEAR(di.dq_bar, dc.dq_bar, 1e-9) << "t=" << t;
    EXPECT_TRUE(ok(di.last.status));
    EXPECT_LE(di.last.error_norm, clik.clik.tolerance);
  }
}

TEST(KinematicInversion, ClikConvergesFromPerturbedStart) {
  const SystemModel m = paper_cooperative_model();
  ClikData data(m);
  TaskVector x_ref, dx_ref;
  evaluate_task_reference(paper_task(), 0.7, x_ref, dx_ref);
  std::mt19937 rng(53);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd q = paper_q0();
    for (int k = 0; k < 6; ++k) q[k] += u(rng);
    const ClikOptions options;
    const ClikResult r = clik_solve(m, data, x_ref, q, options);
    EXPECT_EQ(r.status, Status::kOk) << to_string(r.status) << " trial " << trial;
    EXPECT_LE(r.error_norm, options.tolerance);
    EXPECT_GT(r.iterations, 0);
    EXPECT_GT(r.min_singular_value, 0.0);
    // The reported residual is the actual one.
    EXPECT_MATRIX_NEAR(task_of(m, q), x_ref, 1e-12);
    // Same branch as the closed form (perturbation is far smaller than the elbow flip).
    EXPECT_LT(q[1], 0.0);
    EXPECT_GT(q[4], 0.0);
  }
}

TEST(KinematicInversion, UnreachableTargetIsReportedByClosedFormAndClik) {
  const SystemModel m = paper_cooperative_model();
  // Relative distance 3.0 m: the tips can be at most 0.6 + 2·0.9 = 2.4 m apart.
  // Absolute position (5, 5): out of reach of both arms.
  for (int variant = 0; variant < 2; ++variant) {
    JointReferenceModel closed = paper_reference(InversionMethod::kClosedForm);
    if (variant == 0) {
      closed.task.relative_distance = 3.0;
    } else {
      closed.task.absolute_position.start = Vector2(5.0, 5.0);
      closed.task.absolute_position.goal = Vector2(5.0, 5.0);
    }
    JointReferenceData dc(m);
    EXPECT_EQ(compute_joint_reference(m, closed, dc, 0.0), Status::kUnreachable)
        << "variant " << variant;

    // CLIK: the header promises kUnreachable for a stalled residual, kNoConvergence when the
    // iterations run out; either way not ok and the residual stays large.
    JointReferenceModel clik = closed;
    clik.task.inversion = InversionMethod::kClik;
    JointReferenceData di(m);
    const Status s = compute_joint_reference(m, clik, di, 0.0);
    EXPECT_FALSE(ok(s)) << "variant " << variant;
    EXPECT_TRUE(s == Status::kUnreachable || s == Status::kNoConvergence) << to_string(s);

    ClikData data(m);
    TaskVector x_ref, dx_ref;
    evaluate_task_reference(clik.task, 0.0, x_ref, dx_ref);
    Eigen::VectorXd q = paper_q0();
    const ClikResult r = clik_solve(m, data, x_ref, q);
    EXPECT_FALSE(ok(r.status)) << "variant " << variant;
    EXPECT_TRUE(r.status == Status::kUnreachable || r.status == Status::kNoConvergence)
        << to_string(r.status);
    EXPECT_GT(r.error_norm, 0.1);
    EXPECT_TRUE(q.allFinite());
  }
}

TEST(KinematicInversion, ClikSolvesRedundantFourLinkPair) {
  const SystemModel m = four_link_pair();
  ClikData data(m);
  Eigen::VectorXd q(8);
  q << 1.8, -0.9, -0.6, -0.3, 1.3, 0.9, 0.6, 0.3;  // elbows out, away from singularities
  for (double t : {0.0, 0.5, 1.0, 2.0}) {
    TaskVector x_ref, dx_ref;
    evaluate_task_reference(paper_task(), t, x_ref, dx_ref);
    const ClikResult r = clik_solve(m, data, x_ref, q);
    ASSERT_EQ(r.status, Status::kOk) << "t=" << t << " " << to_string(r.status);
    EXPECT_GT(r.min_singular_value, 0.0);
    EXPECT_MATRIX_NEAR(task_of(m, q), x_ref, 1e-10) << "t=" << t;
  }
}

TEST(KinematicInversion, JointReferenceForRedundantPairTracksTaskAndRates) {
  const SystemModel m = four_link_pair();
  JointReferenceModel ref = paper_reference(InversionMethod::kClik);
  JointReferenceData data(m);
  ClikData scratch(m);
  for (int i = 0; i < 40; ++i) {
    const double t = 3.0 * i / 39.0;
    const Status s = compute_joint_reference(m, ref, data, t);
    ASSERT_TRUE(ok(s)) << "t=" << t << " " << to_string(s);
    TaskVector x, dx;
    evaluate_task_reference(ref.task, t, x, dx);
    const Eigen::VectorXd q = data.q_bar;
    // Seeded from q = 0 (no closed form for 4 links), CLIK may settle on φ_2 = −π instead of
    // +π: the same hand pose, accepted because clik_solve() measures the error with
    // task_error(), which wraps the angles. Compare modulo 2π accordingly.
    EXPECT_MATRIX_NEAR(task_error(x, task_of(m, q)), TaskVector::Zero(), 1e-10) << "t=" << t;
    // q̄̇ realises ẋ̄: J(q̄) q̄̇ = ẋ̄ (the task Jacobian from the tip Jacobians).
    ArmData d1(m.arms[0]), d2(m.arms[1]);
    const Vector3 x1 = forward_kinematics(m.arms[0], d1, q.head(4));
    const Vector3 x2 = forward_kinematics(m.arms[1], d2, q.tail(4));
    compute_jacobian(m.arms[0], d1);
    compute_jacobian(m.arms[1], d2);
    TaskJacobian J;
    task_jacobian(x1, x2, d1.J, d2.J, J);
    EXPECT_MATRIX_NEAR(Eigen::VectorXd(J * data.dq_bar), Eigen::VectorXd(dx), 1e-10) << "t=" << t;
  }
}

}  // namespace
}  // namespace coop

namespace coop {
namespace {

TEST(KinematicInversion, CachedJointReferenceEqualsTheUncachedOne) {
  const SystemModel m = test::paper_cooperative_model();
  const ControllerSetup setup = test::paper_controller_setup();
  JointReferenceData cached(m), fresh(m);
  // Revisits, more distinct times than cache entries, and a time seen long ago.
  for (double t : {0.5, 0.7, 0.5, 1.1, 1.3, 1.7, 0.5, 0.7, 2.5, 2.5, 0.1}) {
    ASSERT_EQ(compute_joint_reference(m, setup.reference, cached, t), Status::kOk);
    ASSERT_EQ(compute_joint_reference_uncached(m, setup.reference, fresh, t), Status::kOk);
    EXPECT_EQ(cached.q_bar, fresh.q_bar) << t;
    EXPECT_EQ(cached.dq_bar, fresh.dq_bar) << t;
  }
  EXPECT_EQ(cached.cache.hits, 2);  // the second 0.5 and the second 2.5
}

}  // namespace
}  // namespace coop
