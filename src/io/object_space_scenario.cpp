// The object-space form of a scenario (docs/scenario.md "Object-space scenarios"), in space
// (`space: spatial`) and in the plane (a planar file whose task has `object:`), one reader over
// S: N arms, an elastic, rigid or no object, the object's reference motion in SE(n) and the
// per-arm inverse kinematics. What differs between the plane and space (pose syntax, vector
// sizes, the arms' description) is in Form<S>.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string_view>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/arm/planar_chain.hpp"
#include "coop/io/scenario_completion.hpp"
#include "coop/planning/chain_ik_search.hpp"
#include "coop/planning/chain_inverse_kinematics.hpp"
#include "limits.hpp"
#include "scenario_readers.hpp"

namespace coop::internal {

namespace {

/// Reachability samples of the task over its duration.
constexpr int kReachSamples = 200;
// Hostile-input limits (as scenario.cpp's): the reachability check solves the inverse kinematics
// of every arm at every sample, and the controllers at every control update.
constexpr std::size_t kMaxWaypoints = 256;
constexpr int kMaxIkIterations = 1000;

template <class S>
struct Form;

/// Space: poses {xyz, rpy} (URDF convention), URDF arms.
template <>
struct Form<Spatial> {
  static constexpr std::string_view kMotionWhat =
      "6 values (x, y, z [N/m or N s/m], about x, y, z [N m/rad or N m s/rad])";
  static constexpr std::string_view kComWhat = "3 values (x, y, z) [m]";
  static constexpr std::string_view kInertiaWhat =
      "6 values (ixx, iyy, izz, ixy, ixz, iyz) [kg m^2]";
  static constexpr std::string_view kPoseWhat = "{xyz, rpy}";
  static std::vector<std::string_view> pose_keys() { return {"xyz", "rpy"}; }

  static Pose<Spatial> read_pose(const Reader& r, const MapView& m) { return read_xyz_rpy(r, m); }
  static Spatial::AngularInertia inertia(const Eigen::VectorXd& v) {
    Spatial::AngularInertia I;
    I << v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2];
    return I;
  }
  static Spatial::Vector gravity(const Reader& r, const Field& f) {
    return r.vector(f, 3, Sign::kAny, "3 values (g_x, g_y, g_z) [m/s^2]");
  }
  static std::string describe(const Pose<Spatial>& X) {
    const Eigen::Vector3d rpy = X.R.eulerAngles(2, 1, 0).reverse();
    return fmt::format("xyz = [{:.4g}, {:.4g}, {:.4g}] m, rpy = [{:.4g}, {:.4g}, {:.4g}] rad",
                       X.p.x(), X.p.y(), X.p.z(), rpy.x(), rpy.y(), rpy.z());
  }
  static ChainModel<Spatial> read_chain(const Reader& r, const MapView& m, const std::string& name,
                                        const std::filesystem::path& folder) {
    for (const char* key : {"links", "elbow"}) {
      if (auto f = m.get(key)) {
        r.fail(*f, fmt::format("'{}' belongs to a planar scenario; a spatial arm comes from a "
                               "URDF file (urdf:) and a seed posture (seed:)",
                               key));
      }
    }
    return read_urdf_chain(r, m, m.require("urdf"), name, folder);
  }
};

/// The plane: poses {xy, angle}, arms by links or planar URDF chains (as the paper's form).
template <>
struct Form<Planar> {
  static constexpr std::string_view kMotionWhat =
      "3 values (x, y [N/m or N s/m], about z [N m/rad or N m s/rad])";
  static constexpr std::string_view kComWhat = "2 values (x, y) [m]";
  static constexpr std::string_view kInertiaWhat = "1 value (izz) [kg m^2]";
  static constexpr std::string_view kPoseWhat = "{xy, angle}";
  static std::vector<std::string_view> pose_keys() { return {"xy", "angle"}; }

  static Pose<Planar> read_pose(const Reader& r, const MapView& m) {
    Eigen::Vector2d xy = Eigen::Vector2d::Zero();
    double angle = 0.0;
    if (auto f = m.get("xy")) xy = r.vector(*f, 2, Sign::kAny, "2 values (x, y) [m]");
    if (auto f = m.get("angle")) angle = r.number(*f);
    return planar_pose(xy.x(), xy.y(), angle);
  }
  static Planar::AngularInertia inertia(const Eigen::VectorXd& v) {
    return Planar::AngularInertia(v[0]);
  }
  static Planar::Vector gravity(const Reader& r, const Field& f) {
    return read_planar_gravity(r, f);
  }
  static std::string describe(const Pose<Planar>& X) {
    return fmt::format("(x, y, angle) = ({:.4g} m, {:.4g} m, {:.4g} rad)", X.p.x(), X.p.y(),
                       Planar::rotation_log(X.R)[0]);
  }
  static ChainModel<Planar> read_chain(const Reader& r, const MapView& m, const std::string& name,
                                       const std::filesystem::path& folder) {
    if (auto f = m.get("elbow")) {
      r.fail(*f,
             "'elbow' belongs to the paper's task (Eqs. (10)-(14)); with task.object an "
             "arm's branch is its seed posture (seed:)");
    }
    return read_planar_chain(r, m, nullptr, name, folder);
  }
};

template <class S>
Pose<S> read_pose(const Reader& r, const Field& field) {
  return Form<S>::read_pose(r, MapView(r, field, Form<S>::pose_keys()));
}

template <class S>
struct ArmEntry {
  ChainModel<S> arm;
  JointVector seed;
  std::optional<Pose<S>> stick;
  Field field;
  Field seed_field;
  std::optional<Field> model;  ///< `model`: the arm as the controllers believe it
  bool by_links = false;
};

template <class S>
ArmEntry<S> read_arm(const Reader& r, const Field& field, const std::filesystem::path& folder) {
  const MapView m(
      r, field,
      {"name", "urdf", "tip", "tool", "base", "seed", "stick", "links", "elbow", "model"});
  const Field name_field = m.require("name");
  const std::string name = r.name(name_field.mark, name_field.path, name_field.node);
  // complete_scenario() finds the seeds a file leaves out (empty here).
  const std::optional<Field> seed = r.completion != nullptr ? m.get("seed") : m.require("seed");
  ArmEntry<S> out{Form<S>::read_chain(r, m, name, folder),
                  {},
                  std::nullopt,
                  field,
                  seed.value_or(field),
                  m.get("model"),
                  m.get("links").has_value()};
  const auto n = static_cast<std::size_t>(out.arm.nq());
  if (seed) {
    out.seed = r.vector(out.seed_field, n, Sign::kAny,
                        fmt::format("{} values (one per joint of {})", n, name));
  }
  if (auto f = m.get("stick")) out.stick = read_pose<S>(r, *f);
  return out;
}

template <class S>
std::vector<Pose<S>> read_pose_list(const Reader& r, const Field& field, int n,
                                    std::string_view what) {
  if (!field.node.IsSequence() || field.node.size() != static_cast<std::size_t>(n)) {
    r.fail(field,
           fmt::format("expected {} {} (one {} per arm), got {}", n, what, Form<S>::kPoseWhat,
                       field.node.IsSequence() ? fmt::format("{}", field.node.size())
                                               : std::string(describe(field.node))));
  }
  std::vector<Pose<S>> out;
  for (std::size_t i = 0; i < field.node.size(); ++i) {
    const YAML::Node node = field.node[i];
    out.push_back(read_pose<S>(
        r, Field{node, index_path(field.path, i), node.IsNull() ? field.mark : node.Mark()}));
  }
  return out;
}

/// mass, com, inertia (about the centre of mass, object frame): in space [ixx, iyy, izz, ixy,
/// ixz, iyz], in the plane [izz].
template <class S>
void read_body(const Reader& r, const MapView& m, bool required, Inertia<S>& I) {
  if (auto f = required ? std::optional<Field>(m.require("mass")) : m.get("mass")) {
    I.mass = r.number(*f, Sign::kPositive);
  }
  if (auto f = m.get("com")) I.com = r.vector(*f, S::kLinear, Sign::kAny, Form<S>::kComWhat);
  if (auto f = required ? std::optional<Field>(m.require("inertia")) : m.get("inertia")) {
    const std::size_t n = S::kAngular == 1 ? 1 : 6;
    I.I_c = Form<S>::inertia(r.vector(*f, n, Sign::kAny, Form<S>::kInertiaWhat));
    // The rotational inertia alone through the body's own check (a unit mass at the origin, one
    // grasp): a non-physical one is reported at this key.
    RigidObjectModelTpl<S> probe;
    probe.inertia.mass = 1.0;
    probe.inertia.I_c = I.I_c;
    probe.grasps.assign(1, Pose<S>{});
    try {
      probe.finalize(1);
    } catch (const std::invalid_argument& e) {
      r.fail(*f, e.what());
    }
  }
}

template <class S>
void read_object(const Reader& r, const Field& field, ObjectSpaceSystem<S>& sp) {
  const int n = sp.plant.n_arms();
  const MapView m(r, field,
                  {"type", "stiffness", "length", "model_length", "rest", "mass", "com", "inertia",
                   "grasps", "grasp_stiffness", "grasp_damping", "model", "start"});
  const ObjectType type =
      r.choice<ObjectType>(m.require("type"), {{"elastic", ObjectType::kElastic},
                                               {"rigid", ObjectType::kRigid},
                                               {"none", ObjectType::kNone}});
  const auto refuse = [&](std::initializer_list<const char*> keys) {
    for (const char* key : keys) {
      if (auto f = m.get(key)) {
        r.fail(*f, fmt::format("'{}' does not belong to an object of type {}", key,
                               m.require("type").node.Scalar()));
      }
    }
  };
  constexpr auto kDim = static_cast<std::size_t>(S::kDim);
  sp.plant.object.type = type;
  if (type == ObjectType::kElastic) {
    refuse(
        {"mass", "com", "inertia", "grasps", "grasp_stiffness", "grasp_damping", "model", "start"});
    if (n != 2) r.fail(field, fmt::format("the elastic object joins 2 arms, got {}", n));
    ElasticObjectModelTpl<S>& o = sp.plant.object;
    o.stiffness = r.vector(m.require("stiffness"), kDim, Sign::kNonNegative, Form<S>::kMotionWhat);
    o.length = r.number(m.require("length"), Sign::kPositive);
    if (auto f = m.get("rest")) o.rest = read_pose<S>(r, *f);
    sp.model.object = o;
    if (auto f = m.get("model_length")) sp.model.object.length = r.number(*f, Sign::kPositive);
  } else if (type == ObjectType::kRigid) {
    refuse({"stiffness", "length", "model_length", "rest"});
    RigidObjectModelTpl<S>& o = sp.plant.rigid_object;
    read_body(r, m, true, o.inertia);
    o.grasps = read_pose_list<S>(r, m.require("grasps"), n, "grasp frames");
    o.grasp_stiffness =
        r.vector(m.require("grasp_stiffness"), kDim, Sign::kNonNegative, Form<S>::kMotionWhat);
    if (auto f = m.get("grasp_damping")) {
      o.grasp_damping = r.vector(*f, kDim, Sign::kNonNegative, Form<S>::kMotionWhat);
    }
    if (auto f = m.get("start")) {
      sp.object_start = r.choice<ObjectStart>(
          *f, {{"static", ObjectStart::kStatic}, {"relaxed", ObjectStart::kRelaxed}});
    }
    sp.model.object = sp.plant.object;
    sp.model.rigid_object = o;
    // What the controllers believe: the same body unless `model` says otherwise.
    if (auto f = m.get("model")) {
      const MapView mm(r, *f, {"mass", "com", "inertia", "grasps"});
      read_body(r, mm, false, sp.model.rigid_object.inertia);
      if (auto g = mm.get("grasps")) {
        sp.model.rigid_object.grasps = read_pose_list<S>(r, *g, n, "grasp frames");
      }
    }
  } else {
    refuse({"stiffness", "length", "model_length", "rest", "mass", "com", "inertia", "grasps",
            "grasp_stiffness", "grasp_damping", "model", "start"});
    sp.model.object = sp.plant.object;
  }
}

template <class S>
void read_task(const Reader& r, const Field& field, ObjectSpaceSystem<S>& sp) {
  const MapView m(r, field, {"object", "grasps", "inversion"});
  {
    const MapView o(r, m.require("object"), {"start", "waypoints"});
    sp.task.trajectory.start = read_pose<S>(r, o.require("start"));
    if (auto f = o.get("waypoints")) {
      if (!f->node.IsSequence() || f->node.size() > static_cast<std::size_t>(kMaxWaypoints)) {
        r.fail(*f, fmt::format("expected a sequence of at most {} waypoints {{{}, duration}}, "
                               "got {}",
                               kMaxWaypoints,
                               Form<S>::kPoseWhat.substr(1, Form<S>::kPoseWhat.size() - 2),
                               describe(f->node)));
      }
      for (std::size_t k = 0; k < f->node.size(); ++k) {
        const YAML::Node node = f->node[k];
        const Field w{node, index_path(f->path, k), node.IsNull() ? f->mark : node.Mark()};
        std::vector<std::string_view> keys = Form<S>::pose_keys();
        keys.push_back("duration");
        const MapView wm(r, w, keys);
        PoseWaypoint<S> wp;
        wp.pose = Form<S>::read_pose(r, wm);
        wp.duration = r.number(wm.require("duration"), Sign::kPositive);
        sp.task.trajectory.waypoints.push_back(wp);
      }
    }
    try {
      sp.task.trajectory.validate();
    } catch (const std::invalid_argument& e) {
      r.fail(o.field(), e.what());
    }
  }
  if (auto f = m.get("grasps")) {
    sp.task.grasps = read_pose_list<S>(r, *f, sp.plant.n_arms(), "stick-tip poses");
  }
  if (auto f = m.get("inversion")) {
    const MapView c(r, *f,
                    {"max_iterations", "tolerance", "damping", "max_step", "objective",
                     "objective_gain", "joint_limits"});
    ChainIkOptions& ik = sp.inversion.ik;
    if (auto g = c.get("max_iterations")) ik.max_iterations = r.integer(*g, 1, kMaxIkIterations);
    if (auto g = c.get("tolerance")) ik.tolerance = r.number(*g, Sign::kPositive);
    if (auto g = c.get("damping")) ik.damping = r.number(*g, Sign::kNonNegative);
    if (auto g = c.get("max_step")) ik.max_step = r.number(*g, Sign::kPositive);
    if (auto g = c.get("objective")) {
      ik.objective = r.choice<NullSpaceObjective>(
          *g, {{"none", NullSpaceObjective::kNone},
               {"manipulability", NullSpaceObjective::kManipulability},
               {"joint_centring", NullSpaceObjective::kJointCentring}});
    }
    if (auto g = c.get("objective_gain")) ik.objective_gain = r.number(*g, Sign::kNonNegative);
    if (auto g = c.get("joint_limits")) {
      ik.respect_limits = r.choice<bool>(*g, {{"true", true}, {"false", false}});
    }
  }
}

/// The task must be reachable by every arm: the inverse kinematics of each arm, warm-started
/// along the task from its seed, at kReachSamples + 1 instants and at every waypoint.
/// The layouts no system can have (docs/scenario.md, "What is checked"): two arms on one base
/// (their base frames within 1 mm), and a rigid object's grasp frame more than four times the
/// half-diagonal of the box with the object's inertia from its centre of mass: for a uniform
/// box of sides a, b, c, a² + b² + c² = 6 tr(I_c)/m, so the half-diagonal is √(1.5 tr(I_c)/m)
/// (√(3 I_c/m) for the rectangle of a planar I_c).
template <class S>
void check_layout(const Reader& r, const std::vector<ArmEntry<S>>& entries, const Field& object,
                  const ObjectSpaceSystem<S>& sp) {
  const auto& arms = sp.plant.arms;
  for (std::size_t j = 0; j < arms.size(); ++j) {
    for (std::size_t i = 0; i < j; ++i) {
      const double d = (arms[j].base.p - arms[i].base.p).norm();
      if (d < 1e-3) {
        r.fail(entries[j].field,
               fmt::format("arm '{}' stands on the base of arm '{}' ({:.3g} m apart): two arms "
                           "cannot share one base",
                           arms[j].name, arms[i].name, d));
      }
    }
  }
  if (sp.plant.object.type != ObjectType::kRigid) return;
  const RigidObjectModelTpl<S>& body = sp.plant.rigid_object;
  const double trace = body.inertia.I_c.trace();
  const double half_diagonal =
      std::sqrt((S::kAngular == 1 ? 3.0 : 1.5) * trace / body.inertia.mass);
  for (std::size_t i = 0; i < body.grasps.size(); ++i) {
    const double d = (body.grasps[i].p - body.inertia.com).norm();
    if (d > 4.0 * half_diagonal && d > 0.05) {
      r.fail(
          object.mark, child_path(object.path, fmt::format("grasps[{}]", i)),
          fmt::format("the grasp frame of arm '{}' is {:.3g} m from the object's centre of "
                      "mass, more than four times the half-diagonal {:.3g} m of the box with the "
                      "object's inertia: the hand would hold the object outside it (check "
                      "the grasp, or the mass and inertia)",
                      arms[i].name, d, half_diagonal));
    }
  }
}

/// complete_scenario(): each arm's entry in the completion, and the seed of every arm without
/// one: search_chain_ik() on its hand's reference at t = 0 (the controllers' model, as the
/// inversion runs), within the joint limits.
template <class S>
void find_seeds(const Reader& r, const std::vector<ArmEntry<S>>& entries,
                ObjectSpaceSystem<S>& sp) {
  const SystemModelTpl<S>& model = sp.model;
  const auto n = static_cast<std::size_t>(model.n_arms());
  std::vector<Pose<S>> X_s(n);
  std::vector<typename S::Motion> V_s(n);
  stick_tip_references<S>(sp.task, 0.0, X_s, V_s);
  std::vector<ArmCompletion>& out = *r.completion->arms;
  out.clear();
  for (std::size_t a = 0; a < n; ++a) {
    const ChainModel<S>& arm = model.arms[a];
    ArmCompletion& c = out.emplace_back();
    c.arm = arm.name;
    c.reach = chain_reach(arm);
    if (entries[a].seed.size() == arm.nq()) {
      c.seed = entries[a].seed;
      continue;
    }
    c.searched = true;
    c.insert_at = static_cast<std::size_t>(entries[a].field.node.Mark().pos);
    c.flow = entries[a].field.node.Style() == YAML::EmitterStyle::Flow;
    ChainIkSearchOptions search = *r.completion->search;
    search.ik.respect_limits = true;
    const Pose<S> X_ref = X_s[a] * model.sticks[a].inverse();
    const ChainIkSolution found = search_chain_ik(arm, X_ref, nullptr, search);
    c.attempts = found.attempts;
    c.solutions = found.solutions;
    c.manipulability = found.manipulability;
    if (!found.converged()) {
      const double distance = (X_ref.p - chain_reach_origin(arm)).norm();
      r.fail(entries[a].field,
             fmt::format("no seed posture for arm '{}': its hand's start pose {} is {:.4g} m from "
                         "its joint 1 ({} its reach {:.4g} m); none of {} inverse kinematics "
                         "solves within the joint limits converged (the best ended with {}, "
                         "error {:.3g})",
                         arm.name, Form<S>::describe(X_ref), distance,
                         distance > c.reach ? "beyond" : "within", c.reach, found.attempts,
                         to_string(found.result.status), found.result.error_norm));
    }
    c.seed = found.q;
    sp.inversion.seeds[a] = found.q;
  }
}

template <class S>
void check_reach(const Reader& r, const Field& task_field, const ObjectSpaceSystem<S>& sp) {
  const SystemModelTpl<S>& model = sp.model;
  const int n = model.n_arms();
  const double T = std::max(sp.task.trajectory.duration(), 0.0);
  std::vector<double> times;
  for (int k = 0; k <= kReachSamples; ++k) times.push_back(T * k / kReachSamples);
  std::vector<Pose<S>> X_s(static_cast<std::size_t>(n));
  std::vector<typename S::Motion> V_s(static_cast<std::size_t>(n));
  std::vector<ChainIkData<S>> data;
  std::vector<Eigen::VectorXd> q;
  for (int i = 0; i < n; ++i) {
    data.emplace_back(model.arms[static_cast<std::size_t>(i)]);
    q.push_back(sp.inversion.seeds[static_cast<std::size_t>(i)]);
  }
  for (const double t : times) {
    stick_tip_references<S>(sp.task, t, X_s, V_s);
    for (int i = 0; i < n; ++i) {
      const auto a = static_cast<std::size_t>(i);
      const ChainModel<S>& arm = model.arms[a];
      const Pose<S> X_ref = X_s[a] * model.sticks[a].inverse();
      const ClikResult res = solve_chain_ik(arm, data[a], X_ref, q[a], sp.inversion.ik);
      if (ok(res.status) && r.completion != nullptr) {
        ArmCompletion& c = (*r.completion->arms)[a];
        const double margin = c.reach - (X_ref.p - chain_reach_origin(arm)).norm();
        if (margin < c.reach_margin) {
          c.reach_margin = margin;
          c.reach_margin_time = t;
        }
        const auto [joint, limit] = nearest_joint_limit(arm, q[a]);
        if (joint >= 0 && limit < c.limit_margin) {
          c.limit_margin = limit;
          c.limit_joint = arm.joints[static_cast<std::size_t>(joint)].name;
          c.limit_time = t;
        }
      }
      if (ok(res.status)) continue;
      // The distance from joint 1 to the hand's reference, against the arm's reach from there
      // (chain_reach(), what `coop inspect` prints).
      const double reach = chain_reach(arm);
      const double distance = (X_ref.p - chain_reach_origin(arm)).norm();
      r.fail_involving(
          task_field.mark, task_field.path, {"task", "arms", "object"},
          fmt::format("arm '{}' cannot reach its hand's reference at t = {:.4g} s: pose {} is "
                      "{:.4g} m from the arm's joint 1, {} its reach {:.4g} m (coop inspect); "
                      "the inverse kinematics from its seed ended with {} (error {:.3g} after {} "
                      "iterations){}",
                      arm.name, t, Form<S>::describe(X_ref), distance,
                      distance > reach ? "beyond" : "within", reach, to_string(res.status),
                      res.error_norm, res.iterations,
                      distance > reach ? ""
                                       : ": the orientation, the joint limits or the seed's "
                                         "branch may stop it (coop complete searches for a seed)"));
    }
  }
}

template <class S>
ControllerSetupTpl<S> controller_setup_of(const ObjectSpaceSystem<S>& sp) {
  ControllerSetupTpl<S> setup;
  setup.model = sp.model;
  setup.task = sp.task;
  setup.inversion = sp.inversion;
  return setup;
}

}  // namespace

template <class S>
void read_object_space_system(const Reader& r, const MapView& top,
                              const std::filesystem::path& folder, ObjectSpaceSystem<S>& sp) {
  if (auto f = top.get("gravity")) sp.plant.gravity = Form<S>::gravity(r, *f);
  const Field arms = top.require("arms");
  if (!arms.node.IsSequence()) {
    r.fail(arms, fmt::format("expected a sequence of arms, got {}", describe(arms.node)));
  }
  if (arms.node.size() < 2 || arms.node.size() > static_cast<std::size_t>(kMaxArms)) {
    r.fail(arms, fmt::format("expected 2 to {} arms, got {}", kMaxArms, arms.node.size()));
  }
  std::vector<ArmEntry<S>> entries;
  for (std::size_t i = 0; i < arms.node.size(); ++i) {
    const YAML::Node arm = arms.node[i];
    entries.push_back(read_arm<S>(
        r, Field{arm, index_path(arms.path, i), arm.IsNull() ? arms.mark : arm.Mark()}, folder));
    for (std::size_t j = 0; j < i; ++j) {
      if (entries[j].arm.name == entries[i].arm.name) {
        r.fail(entries[i].field, fmt::format("duplicate arm name '{}' (also {})",
                                             entries[i].arm.name, index_path(arms.path, j)));
      }
    }
    sp.plant.arms.push_back(entries.back().arm);
    sp.inversion.seeds.push_back(entries.back().seed);
  }
  const int n = sp.plant.n_arms();
  // Each hand's wrench is recorded as h_<arm>_…, beside h_a_…, h_r_… (docs/output.md).
  for (const ArmEntry<S>& e : entries) {
    const std::string& a = e.arm.name;
    const std::string base = a.ends_with("_obj") ? a.substr(0, a.size() - 4) : a;
    const bool internal_name =
        base == "a" || base == "r" || a == "int" || a.starts_with("int_") ||
        (base.size() >= 2 && base[0] == 'r' &&
         std::all_of(base.begin() + 1, base.end(), [](char ch) { return ch >= '0' && ch <= '9'; }));
    if (internal_name) {
      r.fail(e.field,
             fmt::format("arm name '{}' would give columns h_{}_… that read as the "
                         "object's wrenches (h_a, h_r, h_rK, h_int_<arm>, …_obj); choose another "
                         "name",
                         a, a));
    }
  }
  const bool some_stick = std::any_of(entries.begin(), entries.end(),
                                      [](const ArmEntry<S>& e) { return e.stick.has_value(); });
  if (some_stick) {
    for (const ArmEntry<S>& e : entries) {
      if (!e.stick) {
        r.fail(e.field, fmt::format("expected stick: {} on every arm once one arm gives it",
                                    Form<S>::kPoseWhat));
      }
      sp.model.sticks.push_back(*e.stick);
    }
  }
  const Field object = top.require("object");
  read_object(r, object, sp);
  sp.model.arms = sp.plant.arms;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const ArmEntry<S>& e = entries[i];
    if (e.model) sp.model.arms[i] = read_arm_model(r, *e.model, e.arm, e.by_links);
  }
  sp.model.gravity = sp.plant.gravity;
  try {
    sp.plant.finalize();
    sp.model.finalize();
  } catch (const std::invalid_argument& e) {
    r.fail(object, e.what());
  }
  check_layout(r, entries, object, sp);
  const Field task = top.require("task");
  read_task(r, task, sp);
  if (r.completion != nullptr) find_seeds(r, entries, sp);
  try {
    sp.task.validate(n);
    sp.inversion.validate(sp.model);
  } catch (const std::invalid_argument& e) {
    r.fail(task, e.what());
  }
  check_reach(r, task, sp);
  if (auto f = top.get("initial")) {
    const std::vector<ArmInitial> given = read_initial(r, *f, sp.plant.arms);
    // Joints not given start on the reference (q̄(0) of the controllers' inversion).
    SimulationSetupTpl<S> setup;
    setup.plant = sp.plant;
    setup.controller = controller_setup_of(sp);
    setup.object_start = ObjectStart::kRelaxed;  // only q̄(0) is read here
    Eigen::VectorXd x0;
    try {
      x0 = initial_state(setup);
    } catch (const std::invalid_argument& e) {
      r.fail(task, e.what());
    }
    const int nq = sp.plant.nq();
    sp.initial.q = x0.head(nq);
    sp.initial.dq = Eigen::VectorXd::Zero(nq);
    for (int i = 0; i < n; ++i) {
      const ArmInitial& g = given[static_cast<std::size_t>(i)];
      const int offset = sp.plant.joint_offset(i);
      const int ni = sp.plant.arms[static_cast<std::size_t>(i)].nq();
      if (g.q.size() > 0) sp.initial.q.segment(offset, ni) = g.q;
      if (g.dq.size() > 0) sp.initial.dq.segment(offset, ni) = g.dq;
    }
  }
}

template void read_object_space_system<Planar>(const Reader&, const MapView&,
                                               const std::filesystem::path&,
                                               ObjectSpaceSystem<Planar>&);
template void read_object_space_system<Spatial>(const Reader&, const MapView&,
                                                const std::filesystem::path&,
                                                ObjectSpaceSystem<Spatial>&);

}  // namespace coop::internal
