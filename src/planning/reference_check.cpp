#include "coop/planning/reference_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <optional>
#include <type_traits>
#include <utility>

#include "coop/arm/planar_chain.hpp"
#include "coop/cooperative/task_space.hpp"

namespace coop {

namespace {

/// Number of instants sampled evenly over [0, horizon].
constexpr int kSamples = 200;

/// The sampled instants: kSamples evenly spaced over [0, horizon] and `motion_end`, sorted,
/// without repeats.
std::vector<double> sample_times(double horizon, double motion_end) {
  std::vector<double> times;
  times.reserve(kSamples + 1);
  for (int k = 0; k < kSamples; ++k) times.push_back(horizon * k / (kSamples - 1));
  times.push_back(motion_end);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

/// An arm that cannot reach its tip target, and the message that says so.
struct UnreachableArm {
  int arm = -1;
  std::string message;
};

/// The first arm that cannot follow the reference at t, if the cause is geometric: the tip
/// target lies outside the arm's reach (or, for the 3R closed form, the wrist outside its
/// annulus).
std::optional<UnreachableArm> unreachable_arm(const SystemModel& model,
                                              const JointReferenceModel& reference, double t) {
  TaskVector x;
  TaskVector dx;
  evaluate_task_reference(reference.task, t, x, dx);
  Vector3 x_tip[2];
  Vector3 dx_tip[2];
  tip_poses_from_task(x, dx, x_tip[0], dx_tip[0], x_tip[1], dx_tip[1]);
  for (int i = 0; i < 2; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const ChainModel<Planar>& arm = model.arms[iu];
    const double reach = chain_reach(arm);
    const Vector2 base = (arm.base * arm.joints.front().placement).p;  // joint 1's origin
    const double distance = (x_tip[i].head<2>() - base).norm();
    JointVector q;
    const bool closed_form = reference.task.inversion == InversionMethod::kClosedForm;
    if (distance > reach ||
        (closed_form &&
         inverse_kinematics_3r(arm, x_tip[i], reference.elbows[iu], q) == Status::kUnreachable)) {
      return UnreachableArm{
          i,
          fmt::format(
              "arm '{}' cannot reach its target at t = {:g} s: tip (x, y, angle) = ({:.6g}, "
              "{:.6g}, {:.6g}) is {:.6g} m from its base ({:.6g}, {:.6g}); the arm's reach is "
              "{:.6g} m{}",
              arm.name, t, x_tip[i].x(), x_tip[i].y(), x_tip[i].z(), distance, base.x(), base.y(),
              reach, distance > reach ? "" : " (with this tip angle the wrist is out of range)")};
    }
  }
  return std::nullopt;
}

/// The bytes of check_reference()'s inputs (ReferenceCheckCache): numbers bit for bit, sizes
/// before sequences, so that two keys are equal only if the inputs are.
class InputKey {
 public:
  template <class T>
  requires(std::is_arithmetic_v<T> || std::is_enum_v<T>)  // no padding bytes
      void add(const T& value) {
    const auto* bytes = reinterpret_cast<const char*>(&value);
    key_.append(bytes, sizeof(T));
  }
  void add(const std::string& text) {
    add(text.size());
    key_ += text;
  }
  template <class Derived>
  void add(const Eigen::MatrixBase<Derived>& m) {
    add(m.rows());
    add(m.cols());
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      for (Eigen::Index i = 0; i < m.rows(); ++i) add(m(i, j));
    }
  }
  void add(const Pose<Planar>& X) {
    add(X.R);
    add(X.p);
  }
  std::string take() { return std::move(key_); }

 private:
  std::string key_;
};

std::string input_key(const SystemModel& model, const JointReferenceModel& reference,
                      double horizon) {
  InputKey k;
  k.add(model.arms.size());
  for (const ChainModel<Planar>& arm : model.arms) {
    k.add(arm.name);
    k.add(arm.base);
    k.add(arm.tip);
    k.add(arm.joints.size());
    for (const ChainJoint<Planar>& joint : arm.joints) {
      k.add(joint.name);
      k.add(joint.type);
      k.add(joint.placement);
      k.add(joint.axis);
      k.add(joint.limits.lower);
      k.add(joint.limits.upper);
      k.add(joint.limits.velocity);
      k.add(joint.limits.effort);
    }
  }
  const ElasticObjectModelTpl<Planar>& object = model.object;
  k.add(object.type);
  k.add(object.stiffness);
  k.add(object.length);
  k.add(object.rest_angle);
  k.add(object.rest.has_value());
  if (object.rest) k.add(*object.rest);
  k.add(model.sticks.size());
  for (const Pose<Planar>& stick : model.sticks) k.add(stick);
  k.add(model.gravity);
  const TaskReference& task = reference.task;
  k.add(task.absolute_position.start);
  k.add(task.absolute_position.goal);
  k.add(task.absolute_position.duration);
  k.add(task.absolute_orientation);
  k.add(task.relative_distance);
  k.add(task.grasp_angles);
  k.add(task.inversion);
  k.add(reference.elbows.size());
  for (const Elbow elbow : reference.elbows) k.add(elbow);
  k.add(reference.seeds.size());
  for (const JointVector& seed : reference.seeds) k.add(seed);
  k.add(reference.clik.max_iterations);
  k.add(reference.clik.tolerance);
  k.add(reference.clik.damping);
  k.add(reference.clik.max_step);
  k.add(reference.velocity.singular_threshold);
  k.add(reference.velocity.max_damping);
  k.add(horizon);
  return k.take();
}

}  // namespace

ReferenceCheck ReferenceCheckCache::check(const SystemModel& model,
                                          const JointReferenceModel& reference, double horizon) {
  std::string key = input_key(model, reference, horizon);
  if (const auto it = results_.find(key); it != results_.end()) {
    ++hits_;
    return it->second;
  }
  ReferenceCheck result = check_reference(model, reference, horizon);
  if (results_.size() >= kCapacity) results_.clear();
  results_.emplace(std::move(key), result);
  return result;
}

ReferenceCheck check_reference(const SystemModel& model, const JointReferenceModel& reference,
                               double horizon) {
  ReferenceCheck check;
  JointReferenceData data(model);
  check.branches.assign(model.arms.size(), ReferenceBranch{});
  std::vector<ChainData<Planar>> arm_data;
  for (std::size_t i = 0; i < model.arms.size(); ++i) {
    arm_data.emplace_back(model.arms[i]);
    check.branches[i].arm = model.arms[i].name;
    check.branches[i].requested = reference.elbows[i];
    check.branches[i].seeded = i < reference.seeds.size() && reference.seeds[i].size() > 0;
  }
  const auto fail = [&check](double t, Status status, int arm, std::string message) {
    check.ok = false;
    check.time = t;
    check.status = status;
    check.arm = arm;
    check.message = std::move(message);
    return check;
  };
  // The closed form is a function of x̄(t) alone, and x̄ is constant once the motion has ended
  // (the quintic law holds the goal): the instants after the end give the end's result.
  const double motion_end = reference.task.absolute_position.duration;
  const bool stateless = reference.task.inversion == InversionMethod::kClosedForm;
  for (const double t : sample_times(horizon, motion_end)) {
    if (stateless && t > motion_end) break;
    const Status status = compute_joint_reference(model, reference, data, t);
    if (!ok(status)) {
      if (std::optional<UnreachableArm> why = unreachable_arm(model, reference, t)) {
        return fail(t, status, why->arm, std::move(why->message));
      }
      std::string detail;
      if (reference.task.inversion == InversionMethod::kClik) {
        detail = fmt::format(" (CLIK residual {:.3g} after {} iterations)", data.last.error_norm,
                             data.last.iterations);
      }
      return fail(t, status, -1,
                  fmt::format("the task reference cannot be inverted at t = {:g} s: "
                              "compute_joint_reference returned '{}'{}",
                              t, to_string(status), detail));
    }
    if (!data.q_bar.allFinite()) {
      return fail(t, status, -1,
                  fmt::format("the task reference cannot be inverted at t = {:g} s: "
                              "compute_joint_reference returned a non-finite q",
                              t));
    }
    for (std::size_t i = 0; i < model.arms.size(); ++i) {
      const int offset = model.joint_offset(static_cast<int>(i));
      const Elbow branch =
          elbow_branch(model.arms[i], arm_data[i], data.q_bar.segment(offset, model.arms[i].nq()));
      ReferenceBranch& b = check.branches[i];
      if (t == 0.0) {
        b.at_start = branch;
      } else if (branch != b.at_start && std::isnan(b.changes_at)) {
        b.changes_at = t;
      }
    }
    if (t == 0.0) check.q0 = data.q_bar;
  }
  return check;
}

}  // namespace coop
