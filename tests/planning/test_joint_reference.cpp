// Joint references of N arms for an object task (include/coop/planning/joint_reference.hpp,
// docs/model.md §5.4), on two redundant spatial arms.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "coop/control/controller.hpp"
#include "coop/planning/joint_reference.hpp"
#include "support/compare.hpp"
#include "support/spatial_fixture.hpp"

namespace coop {
namespace {

std::string fmt_g(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

// The largest stick-tip pose and twist errors of data's q̄, q̄̇ against the task at t, folded
// into worst_pose and worst_twist.
void accumulate_task_errors(const SpatialControllerSetup& s,
                            const ObjectJointReferenceData<Spatial>& data, double t,
                            double& worst_pose, double& worst_twist) {
  SpatialSystemData sys(s.model);
  std::vector<Pose<Spatial>> X_ref(2);
  std::vector<Spatial::Motion> V_ref(2);
  compute_stick_kinematics(s.model, sys, data.q_bar);
  stick_tip_references<Spatial>(*s.task, t, X_ref, V_ref);
  StackedMotion<Spatial> v_s(12);
  stick_velocities(s.model, sys, data.dq_bar, v_s);
  for (int i = 0; i < 2; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    worst_pose = std::max(worst_pose,
                          pose_difference<Spatial>(sys.X_s[iu], X_ref[iu]).cwiseAbs().maxCoeff());
    worst_twist = std::max(worst_twist, (v_s.segment<6>(6 * i) - V_ref[iu]).cwiseAbs().maxCoeff());
  }
}

// Along the task, every arm's q̄ puts its stick tip on X̄_is(t), and q̄̇ moves it with v̄_is:
// catches a stick applied on the wrong side, a twist not shifted to the hand, or a warm start
// that jumps branch. q̄̇ is also the time derivative of the sequence of solutions.
TEST(ObjectJointReference, StickTipsFollowTheTaskAndRatesAreTheDerivatives) {
  const SpatialControllerSetup s = test::two_pandas_setup();
  ObjectJointReferenceData<Spatial> data(s.model);
  double worst_pose = 0.0;
  double worst_twist = 0.0;
  double worst_rate = 0.0;
  const double h = 1e-4;
  StackedJointVector q_prev;
  StackedJointVector dq_prev;
  for (int k = 0; k <= 300; ++k) {
    const double t = k * h * 100.0;  // 0 … 3 s in steps of 10 ms, then t + h
    for (double at : {t, t + h}) {
      ASSERT_TRUE(ok(compute_object_joint_reference(s.model, *s.task, s.inversion, data, at)))
          << "t = " << at;
      accumulate_task_errors(s, data, at, worst_pose, worst_twist);
      if (at == t) {
        q_prev = data.q_bar;
        dq_prev = data.dq_bar;
      } else {
        // (q̄(t + h) − q̄(t)) / h = q̄̇(t) + O(h q̄̈)
        worst_rate =
            std::max(worst_rate, ((data.q_bar - q_prev) / h - dq_prev).cwiseAbs().maxCoeff());
      }
    }
  }
  // The solver stops at |e|∞ ≤ 1e-12 (measured 9.6e-13).
  EXPECT_LT(worst_pose, 1e-12 + 1e-15);
  // Exact inversion away from singularities: round-off of |J#| |V| (measured 6.7e-14 m/s); a
  // missing ω × r shift is O(0.01).
  EXPECT_LT(worst_twist, 1e-12);
  // Forward difference, h = 1e-4, of a motion with |q̈| ≲ 1 rad/s² (a 0.4 rad turn in 2 s):
  // error h |q̈| / 2 ~ 5e-5 rad/s, plus the solver tolerance 1e-12 / h = 1e-8. The minimum-norm
  // rate of the redundant arms is the one the warm-started solver follows; a rate that missed
  // the self-motion choice (e.g. J⁺ from another warm start) would be O(0.1). Measured 6.5e-5.
  EXPECT_LT(worst_rate, 2e-4);
  RecordProperty("worst_pose", fmt_g(worst_pose));
  RecordProperty("worst_twist", fmt_g(worst_twist));
  RecordProperty("worst_rate", fmt_g(worst_rate));
}

// Repeated times are served from the cache, bit for bit.
TEST(ObjectJointReference, RepeatedTimesGiveTheSameReference) {
  const SpatialControllerSetup s = test::two_pandas_setup();
  ObjectJointReferenceData<Spatial> data(s.model);
  ASSERT_TRUE(ok(compute_object_joint_reference(s.model, *s.task, s.inversion, data, 0.7)));
  const StackedJointVector q = data.q_bar;
  const StackedJointVector dq = data.dq_bar;
  ASSERT_TRUE(ok(compute_object_joint_reference(s.model, *s.task, s.inversion, data, 0.8)));
  ASSERT_TRUE(ok(compute_object_joint_reference(s.model, *s.task, s.inversion, data, 0.7)));
  EXPECT_MATRIX_NEAR(data.q_bar, q, 0.0);
  EXPECT_MATRIX_NEAR(data.dq_bar, dq, 0.0);
}

// The controllers plan a redundant arm's reference (docs/model.md §5.4). Between the 1 ms knots
// the cubic Hermite interpolant leaves the task by O(h⁴ |q̄⁽⁴⁾|); at every t it is the same,
// whatever was asked before (solved at every t, a Panda's solution on its self-motion manifold
// would depend on the warm start, i.e. on the times asked before).
TEST(ObjectJointReference, PlannedReferenceOfRedundantArmsFollowsTheTaskAtEveryTime) {
  const SpatialControllerSetup s = test::two_pandas_setup();
  ASSERT_EQ(s.inversion.ik.objective, NullSpaceObjective::kNone);
  ObjectJointReferenceData<Spatial> data(s.model);
  plan_object_joint_reference(s.model, *s.task, s.inversion, data);
  ASSERT_GT(data.knots_q.cols(), 1000);
  double worst_pose = 0.0, worst_twist = 0.0;
  for (int k = 0; k < 3000; k += 7) {
    const double t = (k + 0.37) * data.knot_step;  // between knots
    ASSERT_TRUE(ok(compute_object_joint_reference(s.model, *s.task, s.inversion, data, t)));
    accumulate_task_errors(s, data, t, worst_pose, worst_twist);
  }
  RecordProperty("worst_pose", fmt_g(worst_pose));
  RecordProperty("worst_twist", fmt_g(worst_twist));
  // Measured 5.6e-13 m (rad): the knots' solver tolerance 1e-12 dominates; and 1.3e-9 m/s
  // (rad/s). Linear interpolation (O(h² |q̄̈|)) or a rate off by a factor would be far above.
  EXPECT_LT(worst_pose, 2e-12);
  EXPECT_LT(worst_twist, 1e-8);
  // A function of t alone: the same bits after other times, and from a second plan.
  ObjectJointReferenceData<Spatial> other(s.model);
  plan_object_joint_reference(s.model, *s.task, s.inversion, other);
  for (double t : {2.5, 0.3, 4.0, 1.0}) {
    ASSERT_TRUE(ok(compute_object_joint_reference(s.model, *s.task, s.inversion, other, t)));
  }
  for (double t : {1.2345, 0.0, 2.999, 5.0}) {
    ASSERT_TRUE(ok(compute_object_joint_reference(s.model, *s.task, s.inversion, data, t)));
    ASSERT_TRUE(ok(compute_object_joint_reference(s.model, *s.task, s.inversion, other, t)));
    EXPECT_MATRIX_NEAR(data.q_bar, other.q_bar, 0.0) << "t = " << t;
    EXPECT_MATRIX_NEAR(data.dq_bar, other.dq_bar, 0.0) << "t = " << t;
  }
}

// At the start of the task the seeds are the solution (the sticks were built from them), and
// scheme 2 at rest there commands g(q). The Pandas are redundant, so their reference is planned
// at configure (docs/model.md §5.4): an object moved out of reach is refused there, naming the
// first knot that cannot be solved.
TEST(ObjectJointReference, SchemesTwoAndThreeInSpace) {
  SpatialControllerSetup s = test::two_pandas_setup();
  const Eigen::VectorXd q0 = test::two_pandas().q_nominal;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(14);
  auto g = make_configured_controller(s, ControllerParams{ControllerType::kGravity, {}, {}});
  Eigen::VectorXd tau_g(14);
  ASSERT_EQ(g->update(0.0, q0, zero, tau_g), Status::kOk);
  for (const ControllerParams& p :
       {test::spatial_joint_space_params(), test::spatial_task_spec_params()}) {
    auto c = make_configured_controller(s, p);
    Eigen::VectorXd tau(14);
    ASSERT_EQ(c->update(0.0, q0, zero, tau), Status::kOk);
    // q̄(0) = q0 to the solver's tolerance; K_P ≤ 3000 makes it ≤ 1e-8 N·m.
    EXPECT_MATRIX_NEAR(tau, tau_g, 1e-8) << to_string(p.type);
    ASSERT_EQ(c->update(2.0, q0, zero, tau), Status::kOk);  // the object has moved: τ ≠ g
    EXPECT_GT((tau - tau_g).norm(), 1.0) << to_string(p.type);
  }
  s.task->trajectory.waypoints[0].pose.p += Spatial::Vector(3.0, 0.0, 0.0);
  try {
    make_configured_controller(s, test::spatial_joint_space_params());
    ADD_FAILURE() << "an unreachable task was planned";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cannot be inverted at t = 0."), std::string::npos) << what;
    EXPECT_NE(what.find("unreachable"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace coop
