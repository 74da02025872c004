// The object-space form of a scenario in space (`space: spatial`, docs/scenario.md "Spatial
// scenarios"): N URDF arms, an elastic, rigid or no object, the object's reference motion in
// SE(3) and the per-arm inverse kinematics.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string_view>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/planning/chain_inverse_kinematics.hpp"
#include "limits.hpp"
#include "scenario_readers.hpp"

namespace coop::internal {

namespace {

constexpr std::string_view kMotionWhat6 =
    "6 values (x, y, z [N/m or N s/m], about x, y, z [N m/rad or N m s/rad])";
/// Reachability samples of the task over its duration.
constexpr int kReachSamples = 200;
// Hostile-input limits (as scenario.cpp's): the reachability check solves the inverse kinematics
// of every arm at every sample, and the controllers at every control update.
constexpr std::size_t kMaxWaypoints = 256;
constexpr int kMaxIkIterations = 1000;

struct SpatialArmEntry {
  ChainModel<Spatial> arm;
  JointVector seed;
  std::optional<Pose<Spatial>> stick;
  Field field;
  Field seed_field;
};

SpatialArmEntry read_spatial_arm(const Reader& r, const Field& field,
                                 const std::filesystem::path& folder) {
  const MapView m(r, field,
                  {"name", "urdf", "tip", "tool", "base", "seed", "stick", "links", "elbow"});
  const Field name_field = m.require("name");
  const std::string name = r.name(name_field.mark, name_field.path, name_field.node);
  for (const char* key : {"links", "elbow"}) {
    if (auto f = m.get(key)) {
      r.fail(*f, fmt::format("'{}' belongs to a planar scenario; a spatial arm comes from a URDF "
                             "file (urdf:) and a seed posture (seed:)",
                             key));
    }
  }
  SpatialArmEntry out{read_urdf_chain(r, m, m.require("urdf"), name, folder),
                      {},
                      std::nullopt,
                      field,
                      m.require("seed")};
  const auto n = static_cast<std::size_t>(out.arm.nq());
  out.seed = r.vector(out.seed_field, n, Sign::kAny,
                      fmt::format("{} values (one per joint of {})", n, name));
  if (auto f = m.get("stick")) out.stick = read_xyz_rpy(r, *f);
  return out;
}

std::vector<Pose<Spatial>> read_pose_list(const Reader& r, const Field& field, int n,
                                          std::string_view what) {
  if (!field.node.IsSequence() || field.node.size() != static_cast<std::size_t>(n)) {
    r.fail(field, fmt::format("expected {} {} (one {{xyz, rpy}} per arm), got {}", n, what,
                              field.node.IsSequence() ? fmt::format("{}", field.node.size())
                                                      : std::string(describe(field.node))));
  }
  std::vector<Pose<Spatial>> out;
  for (std::size_t i = 0; i < field.node.size(); ++i) {
    const YAML::Node node = field.node[i];
    out.push_back(read_xyz_rpy(
        r, Field{node, index_path(field.path, i), node.IsNull() ? field.mark : node.Mark()}));
  }
  return out;
}

/// mass, com, inertia [ixx, iyy, izz, ixy, ixz, iyz] (about the centre of mass, object frame).
void read_body(const Reader& r, const MapView& m, bool required, Inertia<Spatial>& I) {
  if (auto f = required ? std::optional<Field>(m.require("mass")) : m.get("mass")) {
    I.mass = r.number(*f, Sign::kPositive);
  }
  if (auto f = m.get("com")) I.com = r.vector(*f, 3, Sign::kAny, "3 values (x, y, z) [m]");
  if (auto f = required ? std::optional<Field>(m.require("inertia")) : m.get("inertia")) {
    const Eigen::VectorXd v =
        r.vector(*f, 6, Sign::kAny, "6 values (ixx, iyy, izz, ixy, ixz, iyz) [kg m^2]");
    I.I_c << v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2];
  }
}

void read_spatial_object(const Reader& r, const Field& field, Scenario& sc) {
  SpatialScenario& sp = *sc.spatial;
  const int n = sp.plant.n_arms();
  const MapView m(r, field,
                  {"type", "stiffness", "length", "model_length", "rest", "mass", "com", "inertia",
                   "grasps", "grasp_stiffness", "grasp_damping", "model"});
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
  sp.plant.object.type = type;
  if (type == ObjectType::kElastic) {
    refuse({"mass", "com", "inertia", "grasps", "grasp_stiffness", "grasp_damping", "model"});
    if (n != 2) r.fail(field, fmt::format("the elastic object joins 2 arms, got {}", n));
    SpatialElasticObjectModel& o = sp.plant.object;
    o.stiffness = r.vector(m.require("stiffness"), 6, Sign::kNonNegative, kMotionWhat6);
    o.length = r.number(m.require("length"), Sign::kPositive);
    if (auto f = m.get("rest")) o.rest = read_xyz_rpy(r, *f);
    sp.model.object = o;
    if (auto f = m.get("model_length")) sp.model.object.length = r.number(*f, Sign::kPositive);
  } else if (type == ObjectType::kRigid) {
    refuse({"stiffness", "length", "model_length", "rest"});
    SpatialRigidObjectModel& o = sp.plant.rigid_object;
    read_body(r, m, true, o.inertia);
    o.grasps = read_pose_list(r, m.require("grasps"), n, "grasp frames");
    o.grasp_stiffness = r.vector(m.require("grasp_stiffness"), 6, Sign::kNonNegative, kMotionWhat6);
    if (auto f = m.get("grasp_damping")) {
      o.grasp_damping = r.vector(*f, 6, Sign::kNonNegative, kMotionWhat6);
    }
    sp.model.object = sp.plant.object;
    sp.model.rigid_object = o;
    // What the controllers believe: the same body unless `model` says otherwise.
    if (auto f = m.get("model")) {
      const MapView mm(r, *f, {"mass", "com", "inertia", "grasps"});
      read_body(r, mm, false, sp.model.rigid_object.inertia);
      if (auto g = mm.get("grasps")) {
        sp.model.rigid_object.grasps = read_pose_list(r, *g, n, "grasp frames");
      }
    }
  } else {
    refuse({"stiffness", "length", "model_length", "rest", "mass", "com", "inertia", "grasps",
            "grasp_stiffness", "grasp_damping", "model"});
    sp.model.object = sp.plant.object;
  }
}

void read_spatial_task(const Reader& r, const Field& field, Scenario& sc) {
  SpatialScenario& sp = *sc.spatial;
  const MapView m(r, field, {"object", "grasps", "inversion"});
  {
    const MapView o(r, m.require("object"), {"start", "waypoints"});
    sp.task.trajectory.start = read_xyz_rpy(r, o.require("start"));
    if (auto f = o.get("waypoints")) {
      if (!f->node.IsSequence() || f->node.size() > static_cast<std::size_t>(kMaxWaypoints)) {
        r.fail(*f, fmt::format("expected a sequence of at most {} waypoints {{xyz, rpy, "
                               "duration}}, got {}",
                               kMaxWaypoints, describe(f->node)));
      }
      for (std::size_t k = 0; k < f->node.size(); ++k) {
        const YAML::Node node = f->node[k];
        const Field w{node, index_path(f->path, k), node.IsNull() ? f->mark : node.Mark()};
        const MapView wm(r, w, {"xyz", "rpy", "duration"});
        PoseWaypoint<Spatial> wp;
        if (auto g = wm.get("xyz")) {
          wp.pose.p = r.vector(*g, 3, Sign::kAny, "3 values (x, y, z) [m]");
        }
        Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
        if (auto g = wm.get("rpy")) {
          rpy = r.vector(*g, 3, Sign::kAny, "3 values (roll, pitch, yaw) [rad]");
        }
        wp.pose = pose_from_xyz_rpy(wp.pose.p, rpy);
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
    sp.task.grasps = read_pose_list(r, *f, sp.plant.n_arms(), "stick-tip poses");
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
void check_spatial_reach(const Reader& r, const Field& task_field, const Scenario& sc) {
  const SpatialScenario& sp = *sc.spatial;
  const SpatialSystemModel& model = sp.model;
  const int n = model.n_arms();
  const double T = std::max(sp.task.trajectory.duration(), 0.0);
  std::vector<double> times;
  for (int k = 0; k <= kReachSamples; ++k) times.push_back(T * k / kReachSamples);
  std::vector<Pose<Spatial>> X_s(static_cast<std::size_t>(n));
  std::vector<Spatial::Motion> V_s(static_cast<std::size_t>(n));
  std::vector<ChainIkData<Spatial>> data;
  std::vector<Eigen::VectorXd> q;
  for (int i = 0; i < n; ++i) {
    data.emplace_back(model.arms[static_cast<std::size_t>(i)]);
    q.push_back(sp.inversion.seeds[static_cast<std::size_t>(i)]);
  }
  for (const double t : times) {
    stick_tip_references<Spatial>(sp.task, t, X_s, V_s);
    for (int i = 0; i < n; ++i) {
      const auto a = static_cast<std::size_t>(i);
      const ChainModel<Spatial>& arm = model.arms[a];
      const Pose<Spatial> X_ref = X_s[a] * model.sticks[a].inverse();
      const ClikResult res = solve_chain_ik(arm, data[a], X_ref, q[a], sp.inversion.ik);
      if (ok(res.status)) continue;
      // The distance from the arm's base to the hand's reference, against the sum of its
      // joint-to-joint distances at the seed: a bound on how far the arm reaches.
      ChainData<Spatial> d(arm);
      forward_kinematics(arm, d, sp.inversion.seeds[a]);
      double reach = 0.0;
      Eigen::Vector3d prev = arm.base.p;
      for (std::size_t k = 0; k < d.X_W.size(); ++k) {
        reach += (d.X_W[k].p - prev).norm();
        prev = d.X_W[k].p;
      }
      reach += (d.X_W_tip.p - prev).norm();
      const Eigen::Vector3d rpy = X_ref.R.eulerAngles(2, 1, 0).reverse();
      r.fail_involving(
          task_field.mark, task_field.path, {"task", "arms", "object"},
          fmt::format("arm '{}' cannot reach its hand's reference at t = {:.4g} s: pose xyz = "
                      "[{:.4g}, {:.4g}, {:.4g}] m, rpy = [{:.4g}, {:.4g}, {:.4g}] rad is {:.4g} m "
                      "from the base, the arm reaches about {:.4g} m; the inverse kinematics "
                      "ended with {} (error {:.3g} after {} iterations)",
                      arm.name, t, X_ref.p.x(), X_ref.p.y(), X_ref.p.z(), rpy.x(), rpy.y(), rpy.z(),
                      (X_ref.p - arm.base.p).norm(), reach, to_string(res.status), res.error_norm,
                      res.iterations));
    }
  }
}

}  // namespace

void read_spatial_system(const Reader& r, const MapView& top, const std::filesystem::path& folder,
                         Scenario& sc) {
  sc.spatial.emplace();
  SpatialScenario& sp = *sc.spatial;
  if (auto f = top.get("gravity")) {
    sp.plant.gravity = r.vector(*f, 3, Sign::kAny, "3 values (g_x, g_y, g_z) [m/s^2]");
  }
  const Field arms = top.require("arms");
  if (!arms.node.IsSequence()) {
    r.fail(arms, fmt::format("expected a sequence of arms, got {}", describe(arms.node)));
  }
  if (arms.node.size() < 2 || arms.node.size() > static_cast<std::size_t>(kMaxArms)) {
    r.fail(arms, fmt::format("expected 2 to {} arms, got {}", kMaxArms, arms.node.size()));
  }
  std::vector<SpatialArmEntry> entries;
  for (std::size_t i = 0; i < arms.node.size(); ++i) {
    const YAML::Node arm = arms.node[i];
    entries.push_back(read_spatial_arm(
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
  for (const SpatialArmEntry& e : entries) {
    const std::string& a = e.arm.name;
    const std::string base = a.ends_with("_obj") ? a.substr(0, a.size() - 4) : a;
    const bool internal_name =
        base == "a" || base == "r" ||
        (base.size() >= 2 && base[0] == 'r' &&
         std::all_of(base.begin() + 1, base.end(), [](char ch) { return ch >= '0' && ch <= '9'; }));
    if (internal_name) {
      r.fail(e.field, fmt::format("arm name '{}' would give columns h_{}_… that read as the "
                                  "object's wrenches (h_a, h_r, h_rK, …_obj); choose another name",
                                  a, a));
    }
  }
  const bool some_stick = std::any_of(entries.begin(), entries.end(),
                                      [](const SpatialArmEntry& e) { return e.stick.has_value(); });
  if (some_stick) {
    for (const SpatialArmEntry& e : entries) {
      if (!e.stick) {
        r.fail(e.field, "expected stick: {xyz, rpy} on every arm once one arm gives it");
      }
      sp.model.sticks.push_back(*e.stick);
    }
  }
  const Field object = top.require("object");
  read_spatial_object(r, object, sc);
  sp.model.arms = sp.plant.arms;
  sp.model.gravity = sp.plant.gravity;
  try {
    sp.plant.finalize();
    sp.model.finalize();
  } catch (const std::invalid_argument& e) {
    r.fail(object, e.what());
  }
  const Field task = top.require("task");
  read_spatial_task(r, task, sc);
  try {
    sp.task.validate(n);
    sp.inversion.validate(sp.model);
  } catch (const std::invalid_argument& e) {
    r.fail(task, e.what());
  }
  check_spatial_reach(r, task, sc);
  if (auto f = top.get("initial")) {
    const std::vector<ArmInitial> given = read_initial(r, *f, sp.plant.arms);
    sp.initial.q.resize(0);
    // Joints not given start on the reference (q̄(0) of the controllers' inversion).
    SpatialSimulationSetup setup;
    setup.plant = sp.plant;
    setup.controller = sc.spatial_controller_setup();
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

}  // namespace coop::internal
