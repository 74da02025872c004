// Object-pose reference in SE(2) and SE(3) (include/coop/planning/object_trajectory.hpp).

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "coop/planning/object_trajectory.hpp"
#include "coop/planning/trajectory.hpp"
#include "support/compare.hpp"

namespace coop {
namespace {

// Three segments: a translation with a turn, a pure turn of 2.5 rad (close to π), a move back;
// in space each about a different axis (so that ω̄'s frame matters: R_(k−1) θ_k ≠ θ_k).
template <class S>
ObjectTrajectory<S> three_segments() {
  using Angular = typename S::Angular;
  using Vector = typename S::Vector;
  auto turn = [](double a, int axis) {
    Angular w = Angular::Zero();
    if constexpr (S::kAngular == 3) {
      w = Angular(1.0, axis == 1 ? -2.0 : 0.5, axis == 2 ? 3.0 : -0.2).normalized() * a;
    } else {
      w[0] = a;
    }
    return S::rotation_exp(w);
  };
  ObjectTrajectory<S> tr;
  tr.start = {turn(0.3, 0), Vector::Constant(0.1)};
  tr.waypoints = {{{turn(1.2, 1), Vector::Constant(0.4)}, 1.5},
                  {{turn(1.2, 1) * turn(2.5, 2), Vector::Constant(0.4)}, 0.7},
                  {{turn(-0.2, 0), Vector::Constant(-0.3)}, 2.0}};
  tr.validate();
  return tr;
}

template <class S>
double distance(const typename S::Rotation& A, const typename S::Rotation& B) {
  return S::rotation_log(A.transpose() * B).norm();
}

template <class S>
void check_waypoints_and_rest() {
  const ObjectTrajectory<S> tr = three_segments<S>();
  EXPECT_DOUBLE_EQ(tr.duration(), 4.2);
  double t = 0.0;
  const ObjectSample<S> at_start = evaluate(tr, -1.0);
  EXPECT_MATRIX_NEAR(at_start.X.R, tr.start.R, 0.0);
  EXPECT_MATRIX_NEAR(at_start.X.p, tr.start.p, 0.0);
  for (const PoseWaypoint<S>& w : tr.waypoints) {
    t += w.duration;
    for (double at : {t, t - 1e-12}) {  // exactly at the waypoint and just before
      const ObjectSample<S> x = evaluate(tr, at);
      EXPECT_MATRIX_NEAR(x.X.p, w.pose.p, 1e-11);
      EXPECT_NEAR(distance<S>(x.X.R, w.pose.R), 0.0, 1e-11);
      EXPECT_LT(x.V.cwiseAbs().maxCoeff(), 1e-9);  // at rest (ṡ ∝ τ²(1 − τ)²)
    }
  }
  const ObjectSample<S> after = evaluate(tr, 10.0);
  EXPECT_MATRIX_NEAR(after.X.R, tr.waypoints.back().pose.R, 0.0);
  EXPECT_EQ(after.V.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(after.dV.cwiseAbs().maxCoeff(), 0.0);
}

TEST(ObjectTrajectory, PassesThroughEveryWaypointAtRestAndHoldsTheLast) {
  check_waypoints_and_rest<Planar>();
  check_waypoints_and_rest<Spatial>();
}

// The twist and acceleration are the time derivatives of the pose and twist: central
// differences, h = 1e-5, at 200 random times.
template <class S>
void check_derivatives() {
  const ObjectTrajectory<S> tr = three_segments<S>();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> time(0.0, tr.duration());
  constexpr double h = 1e-5;
  double worst_V = 0.0;
  double worst_dV = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const double t = time(rng);
    const ObjectSample<S> x = evaluate(tr, t);
    const ObjectSample<S> p = evaluate(tr, t + h);
    const ObjectSample<S> m = evaluate(tr, t - h);
    typename S::Motion V_fd;
    V_fd << (p.X.p - m.X.p) / (2 * h), S::rotation_log(p.X.R * m.X.R.transpose()) / (2 * h);
    worst_V = std::max(worst_V, (V_fd - x.V).cwiseAbs().maxCoeff());
    worst_dV = std::max(worst_dV, ((p.V - m.V) / (2 * h) - x.dV).cwiseAbs().maxCoeff());
  }
  // Truncation h² |d³x/dt³| / 6 ≈ 1e-10 · 30 / 6 for these speeds, round-off 1e-16/h = 1e-11;
  // a wrong frame for ω (body instead of world) is O(1) off.
  EXPECT_LT(worst_V, 1e-8);
  EXPECT_LT(worst_dV, 1e-7);
}

TEST(ObjectTrajectory, TwistAndAccelerationAreTheTimeDerivatives) {
  check_derivatives<Planar>();
  check_derivatives<Spatial>();
}

// Along a segment, R̄ stays on the geodesic: its distance from the start is s(τ)|θ| and from the
// goal (1 − s(τ))|θ|.
TEST(ObjectTrajectory, OrientationFollowsTheGeodesicWithTheQuinticLaw) {
  const ObjectTrajectory<Spatial> tr = three_segments<Spatial>();
  const PoseWaypoint<Spatial>& w = tr.waypoints[1];  // 2.5 rad in 0.7 s, from t = 1.5 s
  const Eigen::Matrix3d& R0 = tr.waypoints[0].pose.R;
  for (double tau : {0.1, 0.25, 0.5, 0.8}) {
    const ObjectSample<Spatial> x = evaluate(tr, 1.5 + tau * w.duration);
    const double s = quintic_law(tau * w.duration, w.duration).s;
    EXPECT_NEAR(distance<Spatial>(R0, x.X.R), s * 2.5, 1e-12);
    EXPECT_NEAR(distance<Spatial>(x.X.R, w.pose.R), (1 - s) * 2.5, 1e-12);
    EXPECT_MATRIX_NEAR(x.X.p, w.pose.p, 1e-15);  // this segment only turns
  }
}

TEST(ObjectTrajectory, PlanarPositionIsThePapersQuinticSegment) {
  ObjectTrajectory<Planar> tr;
  tr.start = planar_pose(0.3, 0.5, 0.4);
  tr.waypoints = {{planar_pose(0.2, 0.4, -0.6), 2.0}};
  const QuinticSegment paper{Vector2(0.3, 0.5), Vector2(0.2, 0.4), 2.0};
  for (double t = -0.5; t < 3.0; t += 0.05) {
    const ObjectSample<Planar> x = evaluate(tr, t);
    const SegmentSample p = evaluate(paper, t);
    EXPECT_MATRIX_NEAR(x.X.p, p.p, 1e-15);
    EXPECT_MATRIX_NEAR(x.V.head<2>(), p.dp, 1e-15);
    EXPECT_MATRIX_NEAR(x.dV.head<2>(), p.ddp, 1e-14);
    // φ̄ = 0.4 + s (−1): the angle follows the same law
    const double s = quintic_law(t, 2.0).s;
    EXPECT_NEAR(Planar::rotation_log(x.X.R)[0], 0.4 - s, 1e-15);
  }
}

TEST(ObjectTrajectory, ValidateNamesTheBadWaypoint) {
  ObjectTrajectory<Spatial> tr = three_segments<Spatial>();
  auto message = [&] {
    try {
      tr.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  tr.waypoints[1].duration = 0.0;
  EXPECT_NE(message().find("waypoint 2 has duration 0"), std::string::npos) << message();
  tr.waypoints[1].duration = std::nan("");
  EXPECT_NE(message().find("waypoint 2"), std::string::npos) << message();
  tr = three_segments<Spatial>();
  tr.waypoints[2].pose.p.x() = INFINITY;
  EXPECT_NE(message().find("waypoint 3 pose is not finite"), std::string::npos) << message();
  tr = three_segments<Spatial>();
  // a half turn about x from the second waypoint: the geodesic is not unique
  tr.waypoints[2].pose.R = tr.waypoints[1].pose.R * Eigen::Matrix3d(Eigen::Vector3d(1, -1, -1).asDiagonal());
  EXPECT_NE(message().find("waypoint 3 turns by 3.14159"), std::string::npos) << message();
}

}  // namespace
}  // namespace coop
