#include "coop/io/health.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "coop/io/scenario.hpp"

namespace coop {

namespace {

constexpr std::size_t kNone = static_cast<std::size_t>(-1);
constexpr double kInf = std::numeric_limits<double>::infinity();

std::size_t find_column(const Recording& rec, const std::string& name) {
  const auto it = std::find(rec.columns.begin(), rec.columns.end(), name);
  return it == rec.columns.end() ? kNone : static_cast<std::size_t>(it - rec.columns.begin());
}

/// The force part of a wrench column group `<name>_fx`, `_fy` (, `_fz`) at a row, as a
/// 3-vector (z = 0 in the plane); false if the group is absent.
bool force_columns(const Recording& rec, const std::string& name, std::size_t (&c)[3]) {
  c[0] = find_column(rec, name + "_fx");
  c[1] = find_column(rec, name + "_fy");
  c[2] = find_column(rec, name + "_fz");
  return c[0] != kNone && c[1] != kNone;
}
Eigen::Vector3d force_at(const Recording& rec, const std::size_t (&c)[3], std::size_t row) {
  return {rec.at(row, c[0]), rec.at(row, c[1]), c[2] == kNone ? 0.0 : rec.at(row, c[2])};
}

/// The worst value of a signal over the rows and the first time it exceeds `bound`.
struct Excess {
  double worst = -kInf;
  double first_time = std::numeric_limits<double>::quiet_NaN();
  void add(double t, double v, double bound) {
    worst = std::max(worst, v);
    if (v > bound && std::isnan(first_time)) first_time = t;
  }
  bool exceeded() const { return !std::isnan(first_time); }
};

/// Joints named in one finding: "left_2 (0.025), right_2 (0.026)", at most four, then "and
/// N more"; the earliest time and the worst value.
struct JointList {
  std::vector<std::string> items;
  std::size_t count = 0;
  double first_time = std::numeric_limits<double>::quiet_NaN();
  double worst = 0.0;
  void add(const std::string& joint, const std::string& value, double t, double v) {
    if (items.size() < 4) items.push_back(fmt::format("{} ({})", joint, value));
    ++count;
    if (std::isnan(first_time) || t < first_time) first_time = t;
    worst = std::max(worst, v);
  }
  bool empty() const { return count == 0; }
  std::string text() const {
    std::string out;
    for (const std::string& i : items) out += (out.empty() ? "" : ", ") + i;
    if (count > items.size()) out += fmt::format(" and {} more", count - items.size());
    return out;
  }
};

template <class S>
Eigen::Vector3d to_3d(const typename S::Vector& v) {
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  out.head<S::kLinear>() = v;
  return out;
}

/// The object's size, weight and the force of its model error, from the plant and the
/// controllers' model (docs/robustness.md, "The health verdict").
template <class S>
void object_inputs(const SystemModelTpl<S>& plant, const SystemModelTpl<S>& model,
                   HealthInputs& in) {
  const Eigen::Vector3d g = to_3d<S>(plant.gravity);
  if (g.norm() > 0.0) in.gravity_direction = g.normalized();
  if (plant.object.type == ObjectType::kElastic) {
    in.object_size = plant.object.length;
    // k_x |L − L_model|: the object's force when the hands hold it at the modelled length
    in.model_error_force =
        plant.object.stiffness[0] * std::abs(plant.object.length - model.object.length);
  } else if (plant.object.type == ObjectType::kRigid) {
    const RigidObjectModelTpl<S>& body = plant.rigid_object;
    in.object_weight = body.inertia.mass * g.norm();
    const double k = body.grasp_stiffness.template head<S::kLinear>().maxCoeff();
    for (std::size_t i = 0; i < body.grasps.size(); ++i) {
      const typename S::Vector& p_i = body.grasps[i].p;
      in.object_size = std::max(in.object_size, 2.0 * (p_i - body.inertia.com).norm());
      for (std::size_t j = 0; j < i; ++j) {
        in.object_size = std::max(in.object_size, (p_i - body.grasps[j].p).norm());
      }
      if (model.object.type == ObjectType::kRigid && i < model.rigid_object.grasps.size()) {
        // the grasp spring's stretch when the hand sits where the controllers' grasp puts it
        in.model_error_force =
            std::max(in.model_error_force, k * (model.rigid_object.grasps[i].p - p_i).norm());
      }
    }
  }
  for (const ChainModel<S>& arm : plant.arms) {
    in.arms.push_back(arm.name);
    for (const ChainJoint<S>& j : arm.joints) in.effort.push_back(j.limits.effort);
  }
}

}  // namespace

double HealthInputs::tracking_bound() const {
  return std::isnan(bounds.tracking_error) ? std::max(0.25 * object_size, 5e-3)
                                           : bounds.tracking_error;
}

double HealthInputs::fall_bound() const {
  return std::isnan(bounds.fall_distance) ? std::max(object_size, 0.05) : bounds.fall_distance;
}

HealthInputs health_inputs(const Scenario& sc) { return health_inputs(sc, RunSpec{}); }

HealthInputs health_inputs(const Scenario& sc, const RunSpec& run) {
  const Scenario& believed = sc.believed_by(run);
  HealthInputs in;
  in.bounds = sc.health;
  in.torque_limits = sc.simulation.torque_limits;
  in.chatter_amplitude = sc.simulation.chatter_amplitude;
  in.duration = sc.simulation.duration;
  if (sc.is_spatial()) {
    object_inputs(sc.spatial->plant, believed.spatial->model, in);
    in.motion_end = sc.spatial->task.trajectory.duration();
  } else {
    object_inputs(sc.plant, believed.model, in);
    in.motion_end = sc.object_task ? sc.object_task->trajectory.duration()
                                   : sc.reference.task.absolute_position.duration;
  }
  return in;
}

HealthVerdict assess_health(const Recording& rec, const SimulationStats& stats,
                            const HealthInputs& in) {
  HealthVerdict v;
  const std::size_t rows = rec.rows();
  if (rows == 0) return v;
  auto add = [&v](const char* code, double time, std::string what, double value, double bound) {
    v.findings.push_back({code, time, std::move(what), value, bound});
  };
  const std::size_t t_col = 0;

  // tracking_error, orientation_error: e_p_o and e_R_o (object-space form), |p̄_a − p_a| (paper)
  const std::size_t e_p = find_column(rec, "e_p_o");
  const std::size_t e_R = find_column(rec, "e_R_o");
  const std::size_t pa[2] = {find_column(rec, "p_a_x"), find_column(rec, "p_a_y")};
  const std::size_t pr[2] = {find_column(rec, "p_a_ref_x"), find_column(rec, "p_a_ref_y")};
  const double tracking_bound = in.tracking_bound();
  Excess tracking, orientation;
  for (std::size_t r = 0; r < rows; ++r) {
    const double t = rec.at(r, t_col);
    if (e_p != kNone) {
      tracking.add(t, rec.at(r, e_p), tracking_bound);
    } else if (pa[0] != kNone && pr[0] != kNone) {
      tracking.add(
          t, std::hypot(rec.at(r, pr[0]) - rec.at(r, pa[0]), rec.at(r, pr[1]) - rec.at(r, pa[1])),
          tracking_bound);
    }
    if (e_R != kNone) orientation.add(t, rec.at(r, e_R), in.bounds.orientation_error);
  }
  if (tracking.exceeded()) {
    add("tracking_error", tracking.first_time,
        fmt::format("the object's position error reached {:.3g} m (bound {:.3g} m)", tracking.worst,
                    tracking_bound),
        tracking.worst, tracking_bound);
  }
  if (orientation.exceeded()) {
    add("orientation_error", orientation.first_time,
        fmt::format("the object's orientation error reached {:.3g} rad (bound {:.3g} rad)",
                    orientation.worst, in.bounds.orientation_error),
        orientation.worst, in.bounds.orientation_error);
  }

  // object_falling: (p_o − p̄_o)·ĝ, how far below its reference the object went
  const std::size_t po[3] = {find_column(rec, "p_o_x"), find_column(rec, "p_o_y"),
                             find_column(rec, "p_o_z")};
  const std::size_t pref[3] = {find_column(rec, "p_o_ref_x"), find_column(rec, "p_o_ref_y"),
                               find_column(rec, "p_o_ref_z")};
  if (in.object_weight > 0.0 && po[0] != kNone && pref[0] != kNone) {
    const double bound = in.fall_bound();
    Excess drop;
    for (std::size_t r = 0; r < rows; ++r) {
      double d = 0.0;
      for (int k = 0; k < 3; ++k) {
        if (po[k] == kNone || pref[k] == kNone) continue;
        d += (rec.at(r, po[k]) - rec.at(r, pref[k])) * in.gravity_direction[k];
      }
      drop.add(rec.at(r, t_col), d, bound);
    }
    if (drop.exceeded()) {
      add("object_falling", drop.first_time,
          fmt::format("the object fell {:.3g} m below its reference (bound {:.3g} m)", drop.worst,
                      bound),
          drop.worst, bound);
    }
  }

  // object_not_held: the hands' total force h_a against gravity below half the weight for
  // 0.1 s or more
  std::size_t ha[3];
  if (in.object_weight > 0.0 && force_columns(rec, "h_a", ha)) {
    const double half = 0.5 * in.object_weight;
    double since = std::numeric_limits<double>::quiet_NaN(), least = kInf, first = since;
    for (std::size_t r = 0; r < rows; ++r) {
      const double t = rec.at(r, t_col);
      const double support = -force_at(rec, ha, r).dot(in.gravity_direction);
      if (support < half) {
        if (std::isnan(since)) since = t;
        least = std::min(least, support);
        if (t - since >= 0.1 - 1e-12 && std::isnan(first)) first = since;
      } else {
        since = std::numeric_limits<double>::quiet_NaN();
      }
    }
    if (!std::isnan(first)) {
      add("object_not_held", first,
          fmt::format("the hands carried as little as {:.3g} N of the object's {:.3g} N weight, "
                      "under half of it for 0.1 s or more",
                      least, in.object_weight),
          least, half);
    }
  }

  // initial_force: the largest hand force at t = 0
  double f0 = 0.0;
  std::size_t hr[3];
  bool have_hands = false;
  for (const std::string& arm : in.arms) {
    std::size_t c[3];
    if (!force_columns(rec, "h_" + arm, c)) continue;
    have_hands = true;
    f0 = std::max(f0, force_at(rec, c, 0).norm());
  }
  if (!have_hands && force_columns(rec, "h_a", ha) && force_columns(rec, "h_r", hr)) {
    // the paper's form: f_1 = ½ h_a − h_r, f_2 = ½ h_a + h_r (docs/model.md §4, §8)
    const Eigen::Vector3d a = force_at(rec, ha, 0), b = force_at(rec, hr, 0);
    f0 = std::max((0.5 * a - b).norm(), (0.5 * a + b).norm());
  }
  const double f_bound = in.bounds.initial_force * std::max(in.model_error_force, 1.0);
  if (f0 > f_bound) {
    add("initial_force", 0.0,
        fmt::format("a hand starts with a force of {:.4g} N on the object, {:.3g} times the "
                    "{:.4g} N the object-model error implies (bound {:.3g} times): the hands do "
                    "not start where the object is held",
                    f0, f0 / std::max(in.model_error_force, 1.0), in.model_error_force,
                    in.bounds.initial_force),
        f0, f_bound);
  }

  // the joints' names: dq_<arm>_<k> (a metrics-only recording has no q_ columns)
  std::vector<std::string> joints;
  for (const std::string& c : rec.columns) {
    if (c.rfind("dq_", 0) == 0) joints.push_back(c.substr(3));
  }
  const auto joint_name = [&joints](std::size_t k) {
    return k < joints.size() ? joints[k] : fmt::format("joint {}", k + 1);
  };

  // limit_cycle: SampledChatter, one finding for every joint that chattered
  {
    JointList chattering;
    for (std::size_t k = 0; k < stats.chatter.size(); ++k) {
      const SampledChatter& z = stats.chatter[k];
      if (z.longest < kChatterSamples) continue;
      chattering.add(joint_name(k), fmt::format("±{:.3g} N m", z.amplitude), z.first_time,
                     z.amplitude);
    }
    if (!chattering.empty()) {
      add("limit_cycle", chattering.first_time,
          fmt::format("the torque oscillates with period two at the control rate ({} joints: "
                      "{}) for {} samples or more: the control period is above the closed "
                      "loop's stable bound, or the gains too high for it",
                      chattering.count, chattering.text(), kChatterSamples),
          chattering.worst, in.chatter_amplitude);
    }
  }

  // torque_demand: with torque limits the simulator's counters, else the recorded τ
  {
    double worst = 0.0, when = std::numeric_limits<double>::quiet_NaN();
    std::size_t joint = 0;
    if (in.torque_limits) {
      for (std::size_t k = 0; k < stats.torque_saturation.size(); ++k) {
        if (stats.torque_saturation[k].peak_ratio > worst) {
          worst = stats.torque_saturation[k].peak_ratio;
          when = stats.torque_saturation[k].first_time;
          joint = k;
        }
      }
    } else {
      std::size_t k = 0;
      for (std::size_t c = 0; c < rec.columns.size(); ++c) {
        if (rec.columns[c].rfind("tau_", 0) != 0) continue;
        const double effort = k < in.effort.size() ? in.effort[k] : kInf;
        if (std::isfinite(effort)) {
          for (std::size_t r = 0; r < rows; ++r) {
            const double ratio = std::abs(rec.at(r, c)) / effort;
            if (ratio > in.bounds.torque_demand && std::isnan(when)) when = rec.at(r, t_col);
            if (ratio > worst) {
              worst = ratio;
              joint = k;
            }
          }
        }
        ++k;
      }
    }
    if (worst > in.bounds.torque_demand) {
      add("torque_demand", when,
          fmt::format(
              "joint {}'s demanded torque reached {:.3g} times its effort limit (bound "
              "{:.3g} times){}",
              joint_name(joint), worst, in.bounds.torque_demand,
              in.torque_limits ? "" : "; simulation.torque_limits is off, so it was applied"),
          worst, in.bounds.torque_demand);
    }
  }

  // position_limits, velocity_limits: one finding each, naming the joints
  JointList beyond, fast;
  for (std::size_t k = 0; k < stats.position_limits.size(); ++k) {
    const LimitExcursion& z = stats.position_limits[k];
    if (z.instants > 0)
      beyond.add(joint_name(k), fmt::format("{:.3g}", z.peak), z.first_time, z.peak);
  }
  for (std::size_t k = 0; k < stats.velocity_limits.size(); ++k) {
    const LimitExcursion& z = stats.velocity_limits[k];
    if (z.instants > 0)
      fast.add(joint_name(k), fmt::format("{:.3g}×", z.peak), z.first_time, z.peak);
  }
  if (!beyond.empty()) {
    add("position_limits", beyond.first_time,
        fmt::format("{} joints went past their position limits, by up to (rad, or m if "
                    "prismatic): {}",
                    beyond.count, beyond.text()),
        beyond.worst, 0.0);
  }
  if (!fast.empty()) {
    add("velocity_limits", fast.first_time,
        fmt::format("{} joints exceeded their velocity limits, by up to: {}", fast.count,
                    fast.text()),
        fast.worst, 1.0);
  }

  // not_settled: the largest |q̇| over the last fifth of the hold after the motion
  const double hold = in.duration - in.motion_end;
  if (hold >= 0.5) {
    const double from = in.duration - 0.2 * hold;
    double worst = 0.0, when = std::numeric_limits<double>::quiet_NaN();
    std::size_t joint = 0, k = 0;
    for (std::size_t c = 0; c < rec.columns.size(); ++c) {
      if (rec.columns[c].rfind("dq_", 0) != 0) continue;
      for (std::size_t r = 0; r < rows; ++r) {
        const double t = rec.at(r, t_col);
        if (t < from - 1e-12) continue;
        const double rate = std::abs(rec.at(r, c));
        if (rate > worst) {
          worst = rate;
          joint = k;
          when = t;
        }
      }
      ++k;
    }
    if (worst > in.bounds.settled_joint_speed) {
      add("not_settled", when,
          fmt::format("joint {} still moves at {:.3g} rad/s (or m/s) in the last {:.3g} s of the "
                      "hold after the motion (bound {:.3g}): a self-motion left free, or an "
                      "oscillation",
                      joint_name(joint), worst, 0.2 * hold, in.bounds.settled_joint_speed),
          worst, in.bounds.settled_joint_speed);
    }
  }
  return v;
}

std::string finding_codes(const HealthVerdict& verdict) {
  if (verdict.ok()) return "ok";
  std::string codes;
  for (const HealthFinding& f : verdict.findings) {
    if ((" " + codes + " ").find(" " + f.code + " ") != std::string::npos) continue;
    codes += (codes.empty() ? "" : " ") + f.code;
  }
  return codes;
}

}  // namespace coop
