#include "coop/planning/object_trajectory.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "coop/core/types.hpp"
#include "coop/planning/trajectory.hpp"

namespace coop {

template <class S>
void ObjectTrajectory<S>::validate() const {
  auto finite = [](const Pose<S>& X) { return X.p.allFinite() && X.R.allFinite(); };
  if (!finite(start)) throw std::invalid_argument("object trajectory: start pose is not finite");
  Pose<S> previous = start;
  for (std::size_t k = 0; k < waypoints.size(); ++k) {
    const PoseWaypoint<S>& w = waypoints[k];
    if (!(std::isfinite(w.duration) && w.duration > 0.0)) {
      throw std::invalid_argument(fmt::format(
          "object trajectory: waypoint {} has duration {}, expected a finite time > 0 s", k + 1,
          w.duration));
    }
    if (!finite(w.pose)) {
      throw std::invalid_argument(
          fmt::format("object trajectory: waypoint {} pose is not finite", k + 1));
    }
    const double angle = S::rotation_log(previous.R.transpose() * w.pose.R).norm();
    if (angle > kPi - 1e-9) {
      throw std::invalid_argument(fmt::format(
          "object trajectory: waypoint {} turns by {:.6g} rad from the previous one; a segment "
          "must turn by less than π (split it with an intermediate waypoint)",
          k + 1, angle));
    }
    previous = w.pose;
  }
}

template <class S>
double ObjectTrajectory<S>::duration() const {
  double t = 0.0;
  for (const PoseWaypoint<S>& w : waypoints) t += w.duration;
  return t;
}

template <class S>
ObjectSample<S> evaluate(const ObjectTrajectory<S>& trajectory, double t) {
  using Angular = typename S::Angular;
  using Vector = typename S::Vector;
  ObjectSample<S> out{trajectory.start, S::Motion::Zero(), S::Motion::Zero()};
  double t_start = 0.0;
  const Pose<S>* from = &trajectory.start;
  for (const PoseWaypoint<S>& w : trajectory.waypoints) {
    const double t_end = t_start + w.duration;
    if (t >= t_end) {  // segment done: hold its goal until a later segment starts
      out.X = w.pose;
      from = &w.pose;
      t_start = t_end;
      continue;
    }
    if (t <= t_start) break;
    const QuinticLaw law = quintic_law(t - t_start, w.duration);
    const Vector dp = w.pose.p - from->p;
    const Angular theta = S::rotation_log(from->R.transpose() * w.pose.R);
    const Angular axis_world = S::rotate(from->R, theta);
    out.X.p = from->p + law.s * dp;
    out.X.R = from->R * S::rotation_exp(Angular(law.s * theta));
    out.V << law.ds * dp, law.ds * axis_world;
    out.dV << law.dds * dp, law.dds * axis_world;
    return out;
  }
  return out;
}

template struct ObjectTrajectory<Planar>;
template struct ObjectTrajectory<Spatial>;
template ObjectSample<Planar> evaluate<Planar>(const ObjectTrajectory<Planar>&, double);
template ObjectSample<Spatial> evaluate<Spatial>(const ObjectTrajectory<Spatial>&, double);

}  // namespace coop
