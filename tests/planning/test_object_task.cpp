// The task in object space (include/coop/planning/object_task.hpp, docs/model.md §5.2).

#include <gtest/gtest.h>

#include <array>
#include <stdexcept>

#include "coop/cooperative/task_space.hpp"
#include "coop/planning/object_task.hpp"
#include "coop/spatial/motion.hpp"
#include "support/compare.hpp"
#include "support/paper_fixture.hpp"

namespace coop {
namespace {

// The paper's task in object space reproduces X̄_i(t) stick_i and its twist, the stick tips the
// task of Eqs. (10)–(14) defines, at every t (before, during and after the motion). Catches a
// G_i composed on the wrong side or a twist not shifted to the stick tip.
TEST(ObjectTask, PapersTaskGivesThePapersStickTips) {
  const SystemModel model = test::paper_cooperative_model();
  for (const TaskReference& task :
       {test::paper_task(), [] {
          TaskReference t = test::paper_task();  // relative variables that move the tips apart
          t.absolute_orientation = 0.4;
          t.relative_distance = 0.23;
          t.grasp_angles = Vector2(0.1, -0.2);
          return t;
        }()}) {
    const ObjectTask<Planar> object = object_task_from(task, model);
    object.validate(2);
    std::array<Pose<Planar>, 2> X_s;
    std::array<Planar::Motion, 2> V_s;
    for (double t : {-0.5, 0.0, 0.3, 1.0, 1.7, 2.0, 3.5}) {
      stick_tip_references<Planar>(object, t, X_s, V_s);
      TaskVector x;
      TaskVector dx;
      evaluate_task_reference(task, t, x, dx);
      Vector3 x_tip[2];
      Vector3 dx_tip[2];
      tip_poses_from_task(x, dx, x_tip[0], dx_tip[0], x_tip[1], dx_tip[1]);
      for (int i = 0; i < 2; ++i) {
        Pose<Planar> X_ref;
        Planar::Motion V_ref;
        stick_tip_motion<Planar>(planar_pose(x_tip[i].x(), x_tip[i].y(), x_tip[i].z()), dx_tip[i],
                                 model.sticks[static_cast<std::size_t>(i)], X_ref, V_ref);
        // Round-off of two pose products on O(1) numbers.
        EXPECT_MATRIX_NEAR(X_s[i].p, X_ref.p, 1e-15);
        EXPECT_MATRIX_NEAR(X_s[i].R, X_ref.R, 1e-15);
        EXPECT_MATRIX_NEAR(V_s[i], V_ref, 1e-15);
      }
    }
  }
}

// In space, with grasp poses off the object frame and a trajectory that turns about a tilted
// axis: v̄_is is the time derivative of X̄_is (central differences of the pose, ω from
// Ṙ Rᵀ), and X̄_is is X̄_o G_i.
TEST(ObjectTask, SpatialStickTipTwistsAreTheTimeDerivativesOfTheirPoses) {
  ObjectTask<Spatial> task;
  task.trajectory.start = pose_from_xyz_rpy({0.4, -0.1, 0.6}, {0.1, 0.2, -0.3});
  task.trajectory.waypoints = {{pose_from_xyz_rpy({0.2, 0.2, 0.9}, {0.8, -0.4, 0.5}), 2.0},
                               {pose_from_xyz_rpy({0.3, 0.0, 0.7}, {-0.2, 0.3, 1.4}), 1.0}};
  task.grasps = {pose_from_xyz_rpy({0.1, 0.05, -0.02}, {0.0, 0.3, 0.2}),
                 pose_from_xyz_rpy({-0.12, 0.0, 0.04}, {2.8, 0.1, -0.2}),
                 Pose<Spatial>::identity()};
  task.validate(3);
  std::array<Pose<Spatial>, 3> X;
  std::array<Spatial::Motion, 3> V;
  std::array<Pose<Spatial>, 3> Xp;
  std::array<Pose<Spatial>, 3> Xm;
  std::array<Spatial::Motion, 3> unused;
  const double h = 1e-6;
  for (double t : {0.4, 1.1, 2.3, 2.8}) {
    stick_tip_references<Spatial>(task, t, X, V);
    stick_tip_references<Spatial>(task, t + h, Xp, unused);
    stick_tip_references<Spatial>(task, t - h, Xm, unused);
    const ObjectSample<Spatial> o = evaluate(task.trajectory, t);
    for (std::size_t i = 0; i < 3; ++i) {
      const Pose<Spatial> expected = o.X * task.grasps[i];
      EXPECT_MATRIX_NEAR(X[i].p, expected.p, 0.0);
      EXPECT_MATRIX_NEAR(X[i].R, expected.R, 0.0);
      Spatial::Motion fd;
      fd.head<3>() = (Xp[i].p - Xm[i].p) / (2.0 * h);
      const Eigen::Matrix3d W = (Xp[i].R - Xm[i].R) / (2.0 * h) * X[i].R.transpose();
      fd.tail<3>() = 0.5 * Eigen::Vector3d(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1));
      // Central differences, h = 1e-6, of O(1) smooth motions: truncation ~1e-12, round-off
      // ~1e-10; a missing ω × r shift is O(0.1).
      EXPECT_MATRIX_NEAR(V[i], fd, 1e-8) << "arm " << i + 1 << " at t = " << t;
    }
  }
}

TEST(ObjectTask, ValidateNamesTheBadGrasp) {
  ObjectTask<Spatial> task;
  task.grasps = {Pose<Spatial>::identity(), Pose<Spatial>::identity()};
  EXPECT_NO_THROW(task.validate(2));
  try {
    task.validate(3);
    FAIL() << "three arms, two grasps";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("2 grasp poses for 3 arms"), std::string::npos)
        << e.what();
  }
  task.grasps[1].R(0, 1) = 0.1;  // not a rotation
  try {
    task.validate(2);
    FAIL() << "not a rotation";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("arm 2"), std::string::npos) << e.what();
  }
  task.grasps[1] = Pose<Spatial>::rotation(-Eigen::Matrix3d::Identity());  // a reflection
  EXPECT_THROW(task.validate(2), std::invalid_argument);
}

}  // namespace
}  // namespace coop
