#include "coop/io/scenario.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>

#include "coop/arm/arm_model.hpp"
#include "coop/arm/planar_chain.hpp"
#include "coop/arm/urdf.hpp"
#include "coop/io/scenario_completion.hpp"
#include "coop/planning/reference_check.hpp"
#include "coop/sim/simulator.hpp"
#include "limits.hpp"
#include "overrides.hpp"
#include "scenario_readers.hpp"
#include "yaml_reader.hpp"

namespace coop {

namespace internal {

Pose<Spatial> read_xyz_rpy(const Reader& r, const Field& field) {
  return read_xyz_rpy(r, MapView(r, field, {"xyz", "rpy"}));
}

Pose<Spatial> read_xyz_rpy(const Reader& r, const MapView& m) {
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  if (auto f = m.get("xyz")) xyz = r.vector(*f, 3, Sign::kAny, "3 values (x, y, z) [m]");
  if (auto f = m.get("rpy")) {
    rpy = r.vector(*f, 3, Sign::kAny, "3 values (roll, pitch, yaw) [rad]");
  }
  return pose_from_xyz_rpy(xyz, rpy);
}

ChainModel<Spatial> read_urdf_chain(const Reader& r, const MapView& m, const Field& urdf,
                                    const std::string& name, const std::filesystem::path& folder) {
  const std::string file = r.scalar(urdf, "a URDF file path");
  if (file.empty()) r.fail(urdf, "expected a URDF file path, got an empty string");
  UrdfOptions options;
  if (auto f = m.get("tip")) options.tip = r.scalar(*f, "a link name");
  if (auto f = m.get("tool")) options.tool = read_xyz_rpy(r, *f);
  if (auto f = m.get("base")) {
    if (!f->node.IsMap()) {
      r.fail(*f, fmt::format("expected {{xyz: [x, y, z], rpy: [roll, pitch, yaw]}} for a URDF "
                             "arm, got {}",
                             describe(f->node)));
    }
    options.placement = read_xyz_rpy(r, *f);
  }
  const std::filesystem::path path = folder / file;
  ChainModel<Spatial> spatial;
  try {
    spatial = load_urdf(path.string(), options);
  } catch (const UrdfError& e) {
    // About the tip link the scenario names: reported at `tip:` (or its --set), not at `urdf:`.
    const std::optional<Field> tip = m.get("tip");
    if (tip && !options.tip.empty() && e.element() == fmt::format("link '{}'", options.tip)) {
      r.fail(*tip, e.what());
    }
    r.fail(urdf, e.what());
  }
  spatial.name = name;
  return spatial;
}

bool uses_object_space(ControllerType type) {
  return type == ControllerType::kObjectSpace || type == ControllerType::kObjectSpaceTaskSpec;
}

const std::vector<std::string_view>& run_keys() {
  static const std::vector<std::string_view> keys = {
      "controller", "kp", "kd", "null_space_kp", "null_space_kd", "weight_feedforward", "model"};
  return keys;
}

RunSpec read_run(const Reader& r, const Entry& entry, int n_arms, int nq, int task_dim) {
  RunSpec run;
  run.name = r.name(entry.key_mark, entry.value.path, YAML::Node(entry.key));
  const MapView m(r, entry.value, run_keys());
  run.controller.type = r.choice<ControllerType>(
      m.require("controller"), {{"none", ControllerType::kNone},
                                {"gravity", ControllerType::kGravity},
                                {"object_space", ControllerType::kObjectSpace},
                                {"joint_space", ControllerType::kJointSpace},
                                {"object_space_task_spec", ControllerType::kObjectSpaceTaskSpec}});
  const ControllerType type = run.controller.type;
  if (auto f = m.get("weight_feedforward")) {
    run.controller.weight_feedforward = r.choice<bool>(*f, {{"true", true}, {"false", false}});
  }
  for (const char* key : {"null_space_kp", "null_space_kd"}) {
    if (auto f = m.get(key)) {
      if (!accepts_null_space(type)) {
        r.fail(*f, fmt::format("'{}' belongs to controllers object_space and "
                               "object_space_task_spec (docs/model.md §6.1)",
                               key));
      }
      (std::string_view(key) == "null_space_kp" ? run.controller.null_space_kp
                                                : run.controller.null_space_kd) =
          r.number(*f, Sign::kNonNegative);
    }
  }
  if (type == ControllerType::kNone || type == ControllerType::kGravity) {
    for (const char* gain : {"kp", "kd"}) {
      if (auto f = m.get(gain)) {
        r.fail(f->mark, f->path,
               fmt::format("controller {} takes no gains; remove '{}'", to_string(type), gain));
      }
    }
    return run;
  }
  const bool joint = type == ControllerType::kJointSpace;
  const std::size_t n = static_cast<std::size_t>(joint ? nq : task_dim * n_arms);
  const std::string what = joint ? fmt::format("{} values (one per joint)", n)
                                 : fmt::format("{} values ({} per arm)", n, task_dim);
  run.controller.kp = r.vector(m.require("kp"), n, Sign::kNonNegative, what);
  run.controller.kd = r.vector(m.require("kd"), n, Sign::kNonNegative, what);
  return run;
}

template <class S>
std::vector<ArmInitial> read_initial(const Reader& r, const Field& field,
                                     const std::vector<ChainModel<S>>& arms) {
  std::vector<ArmInitial> out(arms.size());
  std::vector<std::string_view> names;
  for (const ChainModel<S>& arm : arms) names.push_back(arm.name);
  for (const Entry& e : r.entries(field, "a map from arm name to {q, dq}")) {
    const auto it = std::find(names.begin(), names.end(), e.key);
    if (it == names.end()) {
      r.fail(e.key_mark, e.value.path,
             fmt::format("unknown arm '{}'; arms are: {}", e.key, join(names, ", ")));
    }
    const auto i = static_cast<std::size_t>(it - names.begin());
    const auto nq = static_cast<std::size_t>(arms[i].nq());
    const std::string what = fmt::format("{} values (one per joint of {})", nq, arms[i].name);
    const MapView m(r, e.value, {"q", "dq"});
    if (auto f = m.get("q")) out[i].q = r.vector(*f, nq, Sign::kAny, what);
    if (auto f = m.get("dq")) out[i].dq = r.vector(*f, nq, Sign::kAny, what);
  }
  return out;
}

namespace {

// Link k's length of a planar chain read from links: the next joint's offset, or the tip's.
double link_length(const ChainModel<Planar>& arm, std::size_t k) {
  return k + 1 < arm.joints.size() ? arm.joints[k + 1].placement.p.norm() : arm.tip.p.norm();
}

void read_model_links(const Reader& r, const Field& field, ChainModel<Planar>& arm) {
  const std::size_t n = arm.bodies.size();
  const std::string what = fmt::format("{} maps (one per link, each any of mass, com, inertia)", n);
  if (!field.node.IsSequence() || field.node.size() != n) {
    r.fail(field, fmt::format("expected {}, got {}", what,
                              field.node.IsSequence() ? fmt::format("{}", field.node.size())
                                                      : std::string(describe(field.node))));
  }
  for (std::size_t k = 0; k < n; ++k) {
    const YAML::Node node = field.node[k];
    const Field entry{node, index_path(field.path, k), node.IsNull() ? field.mark : node.Mark()};
    if (node.IsNull()) continue;  // `{}` or `~`: the plant's link
    const MapView m(r, entry, {"mass", "com", "inertia"});
    Inertia<Planar>& body = arm.bodies[k];
    if (auto f = m.get("mass")) body.mass = r.number(*f, Sign::kPositive);
    if (auto f = m.get("inertia")) body.I_c(0, 0) = r.number(*f, Sign::kPositive);
    if (auto f = m.get("com")) {
      const double com = r.number(*f, Sign::kNonNegative);
      const double length = link_length(arm, k);
      if (com > length) {
        r.fail(*f, fmt::format("expected a number in [0, length] = [0, {:g}], got {}", length,
                               f->node.Scalar()));
      }
      body.com = Planar::Vector(com, 0.0);
    }
  }
}

}  // namespace

template <class S>
ChainModel<S> read_arm_model(const Reader& r, const Field& field, const ChainModel<S>& plant,
                             bool by_links) {
  const MapView m(r, field, {"mass_scale", "links"});
  ChainModel<S> model = plant;
  if (auto f = m.get("links")) {
    if (!by_links) {
      r.fail(*f, "'links' belongs to an arm given by links; a urdf arm's model takes mass_scale");
    }
    // Only planar chains are given by links.
    if constexpr (std::is_same_v<S, Planar>) read_model_links(r, *f, model);
  }
  if (auto f = m.get("mass_scale")) {
    const double s = r.number(*f, Sign::kPositive);
    for (Inertia<S>& body : model.bodies) {
      body.mass *= s;
      body.I_c *= s;
    }
  }
  try {
    model.validate();
  } catch (const std::invalid_argument& e) {
    r.fail(field, e.what());
  }
  return model;
}

template ChainModel<Planar> read_arm_model<Planar>(const Reader&, const Field&,
                                                   const ChainModel<Planar>&, bool);
template ChainModel<Spatial> read_arm_model<Spatial>(const Reader&, const Field&,
                                                     const ChainModel<Spatial>&, bool);

template std::vector<ArmInitial> read_initial<Planar>(const Reader&, const Field&,
                                                      const std::vector<ChainModel<Planar>>&);
template std::vector<ArmInitial> read_initial<Spatial>(const Reader&, const Field&,
                                                       const std::vector<ChainModel<Spatial>>&);

namespace {

constexpr std::string_view kBaseWhat = "3 values (x [m], y [m], angle [rad])";

Link read_link(const Reader& r, const Field& field) {
  const MapView m(r, field, {"length", "com", "mass", "inertia", "damping"});
  Link link;
  link.length = r.number(m.require("length"), Sign::kPositive);
  const Field com = m.require("com");
  link.com = r.number(com, Sign::kNonNegative);
  if (link.com > link.length) {
    r.fail(com, fmt::format("expected a number in [0, length] = [0, {:g}], got {}", link.length,
                            com.node.Scalar()));
  }
  link.mass = r.number(m.require("mass"), Sign::kPositive);
  link.inertia = r.number(m.require("inertia"), Sign::kPositive);
  if (auto f = m.get("damping")) link.damping = r.number(*f, Sign::kNonNegative);
  return link;
}

/// `links:` — the paper's planar arm description (docs/model.md §2).
ChainModel<Planar> read_links(const Reader& r, const MapView& m, const Field& links,
                              const std::string& name) {
  ArmModel arm;
  arm.name = name;
  if (auto f = m.get("base")) arm.base = r.vector(*f, 3, Sign::kAny, kBaseWhat);
  const std::string links_what = fmt::format("a sequence of 1 to {} links", kMaxJoints);
  if (!links.node.IsSequence()) {
    r.fail(links, fmt::format("expected {}, got {}", links_what, describe(links.node)));
  }
  if (links.node.size() == 0 || links.node.size() > static_cast<std::size_t>(kMaxJoints)) {
    r.fail(links, fmt::format("expected {}, got {}", links_what, links.node.size()));
  }
  for (std::size_t k = 0; k < links.node.size(); ++k) {
    const YAML::Node link = links.node[k];
    const YAML::Mark mark = link.IsNull() ? links.mark : link.Mark();
    arm.links.push_back(read_link(r, Field{link, index_path(links.path, k), mark}));
  }
  try {
    arm.validate();
  } catch (const std::invalid_argument& e) {
    r.fail(links, e.what());
  }
  return to_chain(arm);
}

/// `urdf:` (path relative to the scenario's folder), `tip:`, `tool:`, `base: {xyz, rpy}`
/// (docs/scenario.md): a URDF chain that moves in the x–y plane.
ChainModel<Planar> read_urdf_arm(const Reader& r, const MapView& m, const Field& urdf,
                                 const std::string& name, const std::filesystem::path& folder) {
  const ChainModel<Spatial> spatial = internal::read_urdf_chain(r, m, urdf, name, folder);
  try {
    return to_planar(spatial);
  } catch (const std::invalid_argument& e) {
    r.fail(urdf, fmt::format("{}: {}; a planar scenario runs arms that move in the x-y plane "
                             "(give space: spatial for any arm, docs/scenario.md)",
                             (folder / r.scalar(urdf, "a URDF file path")).string(), e.what()));
  }
}

}  // namespace

ChainModel<Planar> read_planar_chain(const Reader& r, const MapView& m, Field* joints,
                                     const std::string& name, const std::filesystem::path& folder) {
  const std::optional<Field> links = m.get("links");
  const std::optional<Field> urdf = m.get("urdf");
  if (links && urdf) r.fail(*urdf, "expected either links or urdf, not both");
  if (!links && !urdf) {
    r.fail(m.field(), "expected links (a planar arm) or urdf (a robot description file)");
  }
  if (joints) *joints = links ? *links : *urdf;
  if (links) {
    for (const char* key : {"tip", "tool"}) {
      if (auto f = m.get(key)) {
        r.fail(*f, fmt::format("'{}' belongs to a urdf arm; this arm is given by links", key));
      }
    }
    return read_links(r, m, *links, name);
  }
  return read_urdf_arm(r, m, *urdf, name, folder);
}

Planar::Vector read_planar_gravity(const Reader& r, const Field& field) {
  // 2 numbers (the plane) or 3 (space): the arms move in the x-y plane, so g_z acts across
  // the plane of motion, is borne by the joints' bearings and does no work (docs/scenario.md).
  constexpr std::string_view what = "2 values (g_x, g_y) or 3 values (g_x, g_y, g_z) [m/s^2]";
  const std::size_t n = field.node.IsSequence() && field.node.size() == 3 ? 3 : 2;
  return r.vector(field, n, Sign::kAny, what).head<2>();
}

}  // namespace internal

namespace {

using internal::ArmInitial;
using internal::CompletionContext;
using internal::read_initial;
using internal::read_run;
using internal::read_xyz_rpy;
using internal::uses_object_space;

using internal::AppliedOverride;
using internal::apply_override;
using internal::child_path;
using internal::describe;
using internal::Entry;
using internal::Field;
using internal::find_binary_byte;
using internal::find_excess_nesting;
using internal::index_path;
using internal::join;
using internal::kMaxNestingDepth;
using internal::MapView;
using internal::override_section;
using internal::Reader;
using internal::Sign;
using internal::TextPos;

// Hostile-input limits of the schema (tested in tests/io/test_scenario_fuzz_regressions.cpp;
// those shared with the reader are in limits.hpp). A scenario beyond them is rejected with a
// ScenarioError before it can exhaust the stack, memory or time.
/// Largest scenario text (file or string) accepted [bytes].
constexpr std::size_t kMaxScenarioBytes = std::size_t{1} << 20;  // 1 MiB
/// Largest task.clik.max_iterations. The scenario check inverts the task at ~200 instants and the
/// controllers at every control update; an unreachable tolerance (e.g. 1e-300) made CLIK run
/// all of max_iterations = 2e9 iterations (a hang; tests/fuzz/overrides/regress_clik_hang.txt).
constexpr int kMaxClikIterations = 1000;
/// Most output rows (simulation.duration / simulation.output_step) a run may record.
constexpr double kMaxOutputRows = 1e7;
/// Largest simulation.max_recorded_values a scenario may ask for (8 GB of doubles).
constexpr double kMaxRecordedValues = 1e9;
// Each run is a whole simulation: a file may not ask for more than this many.
constexpr std::size_t kMaxRuns = 64;

struct ArmEntry {
  ChainModel<Planar> arm;
  Elbow elbow = Elbow::kPositive;
  JointVector seed;  ///< empty if not given
  Field name;
  Field joints;  ///< `links` or `urdf`: where an error about the arm's joints points
  std::optional<Field> seed_field;
  std::optional<Field> model;  ///< `model`: the arm as the controllers believe it
  bool by_links = false;
};

ArmEntry read_arm(const Reader& r, const Field& field, const std::filesystem::path& folder) {
  const MapView m(r, field,
                  {"name", "base", "elbow", "seed", "links", "urdf", "tip", "tool", "model"});
  ArmEntry out;
  out.model = m.get("model");
  out.by_links = m.get("links").has_value();
  out.name = m.require("name");
  const std::string name = r.name(out.name.mark, out.name.path, out.name.node);
  if (auto f = m.get("elbow")) {
    out.elbow =
        r.choice<Elbow>(*f, {{"positive", Elbow::kPositive}, {"negative", Elbow::kNegative}});
  }
  out.arm = internal::read_planar_chain(r, m, &out.joints, name, folder);
  out.seed_field = m.get("seed");
  if (out.seed_field) {
    const auto n = static_cast<std::size_t>(out.arm.nq());
    out.seed = r.vector(*out.seed_field, n, Sign::kAny,
                        fmt::format("{} values (one per joint of {})", n, name));
  }
  return out;
}

/// Reads `object` into sc.plant.object and sc.model.object (the same, with `model_length` as the
/// length when given); returns the model_length field if given.
std::optional<Field> read_object(const Reader& r, const Field& field, Scenario& sc) {
  const MapView m(r, field, {"type", "stiffness", "length", "model_length"});
  ElasticObjectModel& object = sc.plant.object;
  object.type = r.choice<ObjectType>(
      m.require("type"), {{"elastic", ObjectType::kElastic}, {"none", ObjectType::kNone}});
  // Type none: stiffness and length are optional.
  const bool elastic = object.type == ObjectType::kElastic;
  constexpr std::string_view stiffness_what = "3 values (k_x [N/m], k_y [N/m], k_phi [N m/rad])";
  if (auto f = elastic ? std::optional<Field>(m.require("stiffness")) : m.get("stiffness")) {
    object.stiffness = r.vector(*f, 3, Sign::kNonNegative, stiffness_what);
  }
  if (auto f = elastic ? std::optional<Field>(m.require("length")) : m.get("length")) {
    object.length = r.number(*f, Sign::kPositive);
  }
  object.rest_angle = kPi;
  sc.model.object = object;
  const std::optional<Field> model_length = m.get("model_length");
  if (model_length) sc.model.object.length = r.number(*model_length, Sign::kPositive);
  return model_length;
}

void read_task(const Reader& r, const Field& field, Scenario& sc) {
  const MapView m(r, field,
                  {"absolute_position", "absolute_orientation", "relative_distance", "grasp_angles",
                   "inversion", "clik"});
  TaskReference& task = sc.reference.task;
  {
    const MapView p(r, m.require("absolute_position"), {"start", "goal", "duration"});
    constexpr std::string_view what = "2 values (x [m], y [m])";
    task.absolute_position.start = r.vector(p.require("start"), 2, Sign::kAny, what);
    task.absolute_position.goal = r.vector(p.require("goal"), 2, Sign::kAny, what);
    task.absolute_position.duration = r.number(p.require("duration"), Sign::kPositive);
  }
  if (auto f = m.get("absolute_orientation")) task.absolute_orientation = r.number(*f);
  task.relative_distance = r.number(m.require("relative_distance"), Sign::kPositive);
  if (auto f = m.get("grasp_angles")) {
    task.grasp_angles = r.vector(*f, 2, Sign::kAny, "2 values (phi_r1 [rad], phi_r2 [rad])");
  }
  if (auto f = m.get("inversion")) {
    task.inversion = r.choice<InversionMethod>(
        *f, {{"closed_form", InversionMethod::kClosedForm}, {"clik", InversionMethod::kClik}});
  }
  if (auto f = m.get("clik")) {
    const MapView c(r, *f, {"max_iterations", "tolerance", "damping", "max_step"});
    ClikOptions& clik = sc.reference.clik;
    if (auto g = c.get("max_iterations")) {
      clik.max_iterations = r.integer(*g, 1, kMaxClikIterations);
    }
    if (auto g = c.get("tolerance")) clik.tolerance = r.number(*g, Sign::kPositive);
    if (auto g = c.get("damping")) clik.damping = r.number(*g, Sign::kNonNegative);
    if (auto g = c.get("max_step")) clik.max_step = r.number(*g, Sign::kPositive);
  }
}

/// A scenario's joint stops without simulation.joint_limits: on, at the default stiffness and
/// damping (JointStops), wherever the URDF gives position limits.
JointStops default_joint_stops() {
  JointStops stops;
  stops.enabled = true;
  return stops;
}

/// The simulation options, and the plant's joint stops that simulation.joint_limits and
/// joint_stop_* give (docs/scenario.md): stop (the default) puts stops at the URDF's position
/// limits and counts the excursions, report counts them only, off does neither.
void read_simulation(const Reader& r, const Field& field, SimulationOptions& sim,
                     JointStops& stops) {
  const MapView m(
      r, field,
      {"duration", "integrator", "step", "tolerance", "min_step", "output_step", "control_period",
       "max_joint_speed", "max_force", "max_step", "max_recorded_values", "torque_limits",
       "joint_limits", "joint_stop_stiffness", "joint_stop_damping"});
  if (auto f = m.get("joint_limits")) {
    enum class Mode { kStop, kReport, kOff };
    const Mode mode =
        r.choice<Mode>(*f, {{"stop", Mode::kStop}, {"report", Mode::kReport}, {"off", Mode::kOff}});
    stops.enabled = mode == Mode::kStop;
    sim.count_joint_limits = mode != Mode::kOff;
  }
  if (auto f = m.get("joint_stop_stiffness")) stops.stiffness = r.number(*f, Sign::kPositive);
  if (auto f = m.get("joint_stop_damping")) stops.damping = r.number(*f, Sign::kNonNegative);
  if (auto f = m.get("duration")) sim.duration = r.number(*f, Sign::kPositive);
  if (auto f = m.get("integrator")) {
    sim.integrator = r.choice<IntegratorType>(*f, {{"rk4", IntegratorType::kRk4},
                                                   {"dopri5", IntegratorType::kAdaptive},
                                                   {"adaptive", IntegratorType::kAdaptive},
                                                   {"radau", IntegratorType::kRadau}});
  }
  if (auto f = m.get("step")) sim.step = r.number(*f, Sign::kPositive);
  if (auto f = m.get("tolerance")) sim.tolerance = r.number(*f, Sign::kPositive);
  if (auto f = m.get("min_step")) sim.min_step = r.number(*f, Sign::kPositive);
  if (auto f = m.get("output_step")) {
    sim.output_step = r.number(*f, Sign::kPositive);
    if (sim.output_step > sim.duration) {
      r.fail_involving(f->mark, f->path, {"simulation.duration"},
                       fmt::format("expected a number <= simulation.duration = {:g}, got {}",
                                   sim.duration, f->node.Scalar()));
    }
  } else if (sim.output_step > sim.duration) {
    r.fail_involving(m.field().mark, child_path(m.field().path, "output_step"),
                     {"simulation.duration"},
                     fmt::format("the default output_step {:g} exceeds simulation.duration = "
                                 "{:g}; set output_step <= duration",
                                 sim.output_step, sim.duration));
  }
  // Hostile-input limit: the output table has about duration / output_step rows.
  const double rows = sim.duration / sim.output_step;
  if (rows > kMaxOutputRows) {
    const std::string message = fmt::format(
        "simulation.duration / simulation.output_step = {:g} / {:g} = {:.0f} output rows; at most "
        "{:.0f} rows are allowed (increase output_step)",
        sim.duration, sim.output_step, rows, kMaxOutputRows);
    if (auto f = m.get("output_step")) {
      r.fail_involving(f->mark, f->path, {"simulation.duration"}, message);
    }
    r.fail_involving(m.field().mark, child_path(m.field().path, "output_step"),
                     {"simulation.duration"}, message);
  }
  if (auto f = m.get("control_period")) {
    sim.control_period = r.number(*f, Sign::kNonNegative);
    if (sim.control_period > sim.duration) {
      r.fail_involving(f->mark, f->path, {"simulation.duration"},
                       fmt::format("expected a number <= simulation.duration = {:g} (0 for "
                                   "continuous control), got {}",
                                   sim.duration, f->node.Scalar()));
    }
  }
  if (auto f = m.get("max_joint_speed")) sim.max_joint_speed = r.number(*f, Sign::kPositive);
  if (auto f = m.get("max_force")) sim.max_force = r.number(*f, Sign::kPositive);
  if (auto f = m.get("max_step")) sim.max_step = r.number(*f, Sign::kPositive);
  if (auto f = m.get("torque_limits")) {
    sim.torque_limits = r.choice<bool>(*f, {{"true", true}, {"false", false}});
  }
  if (auto f = m.get("max_recorded_values")) {
    sim.max_recorded_values = r.number(*f, Sign::kPositive);
    if (sim.max_recorded_values > kMaxRecordedValues) {
      r.fail(*f, fmt::format("expected a number in (0, {:g}], got {}", kMaxRecordedValues,
                             f->node.Scalar()));
    }
  }
}

/// Refuses a recording larger than simulation.max_recorded_values (rows × columns).
void check_recording_size(const Reader& r, const std::optional<Field>& simulation,
                          const Scenario& sc) {
  const SimulationOptions& sim = sc.simulation;
  const double rows = std::floor(sim.duration / sim.output_step + 0.5) + 1.0;
  const double columns = static_cast<double>(recording_columns(sc.plant).size());
  if (rows * columns <= sim.max_recorded_values) return;
  const std::string message = fmt::format(
      "each run would record {:.0f} rows × {:.0f} columns = {:.4g} values (about {:.0f} MB of "
      "CSV), above simulation.max_recorded_values = {:.4g}; increase simulation.output_step, "
      "shorten simulation.duration, or raise max_recorded_values (at most {:g})",
      rows, columns, rows * columns, rows * columns * 20.0 / 1e6, sim.max_recorded_values,
      kMaxRecordedValues);
  const YAML::Mark mark = simulation ? simulation->mark : YAML::Mark::null_mark();
  const std::string path = simulation ? child_path(simulation->path, "output_step")
                                      : std::string("simulation.output_step");
  r.fail_involving(
      mark, path,
      {"simulation.duration", "simulation.output_step", "simulation.max_recorded_values", "arms"},
      message);
}

/// The entries of `runs`, in file order: 1 to kMaxRuns of them.
std::vector<Entry> run_entries_of(const Reader& r, const Field& runs) {
  std::vector<Entry> entries = r.entries(runs, "a map from run name to {controller, kp, kd}");
  if (entries.empty()) r.fail(runs, "expected at least one run");
  if (entries.size() > kMaxRuns) {
    r.fail(runs, fmt::format("expected at most {} runs, got {}", kMaxRuns, entries.size()));
  }
  return entries;
}

std::filesystem::path scenario_folder(const std::string& source) {
  return source.empty() || source.front() == '<' ? std::filesystem::path()
                                                 : std::filesystem::path(source).parent_path();
}

/// The object-space form's simulation options and runs (the system is read already and is in
/// `setup`), each run's controller configured once here so that a bad gain fails at load.
template <class S>
void read_object_space_runs(const Reader& r, const MapView& top, Scenario& sc,
                            SimulationSetupTpl<S> setup) {
  const std::optional<Field> simulation = top.get("simulation");
  JointStops stops = default_joint_stops();
  if (simulation) read_simulation(r, *simulation, sc.simulation, stops);
  setup.options = sc.simulation;
  setup.plant.joint_stops = stops;
  if constexpr (std::is_same_v<S, Spatial>) {
    sc.spatial->plant.joint_stops = stops;
  } else {
    sc.plant.joint_stops = stops;
  }
  const double rows = std::floor(sc.simulation.duration / sc.simulation.output_step + 0.5) + 1.0;
  // and qbar_<arm>_<k>, which schemes 2 and 3 add: the most any run records
  const double columns = static_cast<double>(recording_columns(setup).size() +
                                             static_cast<std::size_t>(setup.plant.nq()));
  if (rows * columns > sc.simulation.max_recorded_values) {
    r.fail_involving(simulation ? simulation->mark : YAML::Mark::null_mark(),
                     "simulation.output_step",
                     {"simulation.duration", "simulation.max_recorded_values", "arms"},
                     fmt::format("each run would record {:.0f} rows × {:.0f} columns = {:.4g} "
                                 "values, above simulation.max_recorded_values = {:.4g}",
                                 rows, columns, rows * columns, sc.simulation.max_recorded_values));
  }
  const std::vector<Entry> run_entries = run_entries_of(r, top.require("runs"));
  for (const Entry& e : run_entries) {
    sc.runs.push_back(read_run(r, e, setup.plant.n_arms(), setup.plant.nq(), S::kDim));
    try {
      make_configured_controller<S>(setup.controller, sc.runs.back().controller);
    } catch (const std::invalid_argument& ex) {
      r.fail(e.value, ex.what());
    }
  }
  if (setup.plant.object_has_state() && setup.object_start == ObjectStart::kStatic) {
    // the static start is solved once here, so that an object its grasps cannot carry is
    // refused at load, naming object.start
    try {
      initial_state(setup);
    } catch (const std::invalid_argument& ex) {
      if (std::string_view(ex.what()).find("no static start") == std::string_view::npos) {
        r.fail(top.require("task"), ex.what());  // the reference at t = 0
      }
      const Field object = top.require("object");
      r.fail(object.mark, child_path(object.path, "start"), ex.what());
    }
  }
}

/// The bounds of the health verdict (docs/robustness.md, "The health verdict").
void read_health(const Reader& r, const MapView& top, HealthBounds& h) {
  const std::optional<Field> field = top.get("health");
  if (!field) return;
  const MapView m(r, *field,
                  {"tracking_error", "orientation_error", "fall_distance", "torque_demand",
                   "initial_force", "settled_joint_speed"});
  if (auto f = m.get("tracking_error")) h.tracking_error = r.number(*f, Sign::kPositive);
  if (auto f = m.get("orientation_error")) h.orientation_error = r.number(*f, Sign::kPositive);
  if (auto f = m.get("fall_distance")) h.fall_distance = r.number(*f, Sign::kPositive);
  if (auto f = m.get("torque_demand")) h.torque_demand = r.number(*f, Sign::kPositive);
  if (auto f = m.get("initial_force")) h.initial_force = r.number(*f, Sign::kPositive);
  if (auto f = m.get("settled_joint_speed")) {
    h.settled_joint_speed = r.number(*f, Sign::kPositive);
  }
}

/// Whether a planar file is in the object-space form: its task gives `object:`.
bool has_object_task(const MapView& top) {
  const std::optional<Field> task = top.get("task");
  return task && task->node.IsMap() && std::as_const(task->node)["object"];
}

/// The keys of a scenario's top level.
const std::vector<std::string_view>& top_level_keys() {
  static const std::vector<std::string_view> keys = {
      "space", "gravity", "arms", "object", "task", "simulation", "runs", "initial", "health"};
  return keys;
}

/// The field of a scenario's root.
Field root_field(const YAML::Node& root) {
  return Field{root, "", root.IsNull() ? YAML::Mark::null_mark() : root.Mark()};
}

/// @param top the scenario's top level (a MapView of top_level_keys())
/// @param checks if not null, where the reference check's results are kept across reads
Scenario read_scenario_form(const Reader& r, const MapView& top, const std::string& source,
                            ReferenceCheckCache* checks) {
  Scenario sc;
  sc.source = source;
  read_health(r, top, sc.health);
  if (auto f = top.get("space")) {
    if (r.choice<bool>(*f, {{"planar", false}, {"spatial", true}})) {
      internal::read_object_space_system(r, top, scenario_folder(source), sc.spatial.emplace());
      read_object_space_runs(r, top, sc, sc.spatial_simulation_setup());
      return sc;
    }
  }
  if (has_object_task(top)) {
    ObjectSpaceSystem<Planar> sp;
    internal::read_object_space_system(r, top, scenario_folder(source), sp);
    sc.plant = std::move(sp.plant);
    sc.model = std::move(sp.model);
    sc.object_task = std::move(sp.task);
    sc.inversion = std::move(sp.inversion);
    sc.initial = std::move(sp.initial);
    sc.object_start = sp.object_start;
    read_object_space_runs(r, top, sc, sc.simulation_setup());
    return sc;
  }

  if (auto f = top.get("gravity")) sc.plant.gravity = internal::read_planar_gravity(r, *f);
  const std::filesystem::path folder = scenario_folder(source);

  // arms
  const Field arms = top.require("arms");
  if (!arms.node.IsSequence()) {
    r.fail(arms, fmt::format("expected a sequence of arms, got {}", describe(arms.node)));
  }
  if (arms.node.size() > static_cast<std::size_t>(kMaxArms)) {
    r.fail(arms, fmt::format("expected at most {} arms, got {}", kMaxArms, arms.node.size()));
  }
  std::vector<ArmEntry> arm_entries;
  for (std::size_t i = 0; i < arms.node.size(); ++i) {
    const YAML::Node arm = arms.node[i];
    arm_entries.push_back(read_arm(
        r, Field{arm, index_path(arms.path, i), arm.IsNull() ? arms.mark : arm.Mark()}, folder));
    sc.plant.arms.push_back(arm_entries.back().arm);
    sc.reference.elbows.push_back(arm_entries.back().elbow);
    sc.reference.seeds.push_back(arm_entries.back().seed);
    for (std::size_t j = 0; j < i; ++j) {
      if (sc.plant.arms[j].name == sc.plant.arms[i].name) {
        r.fail(arm_entries.back().name,
               fmt::format("duplicate arm name '{}' (also {})", sc.plant.arms[i].name,
                           index_path(arms.path, j)));
      }
    }
  }
  // The two-arm task of Eqs. (10)-(14) and the elastic object both need exactly two arms.
  if (sc.plant.arms.size() != 2) {
    r.fail(arms, fmt::format("expected exactly 2 arms (the task of Eqs. (10)-(14) is defined for "
                             "two arms; for N arms give the task in object space, task.object, "
                             "docs/scenario.md), got {}",
                             sc.plant.arms.size()));
  }
  const int n_arms = static_cast<int>(sc.plant.arms.size());
  int nq = 0;
  for (const ChainModel<Planar>& arm : sc.plant.arms) nq += arm.nq();

  const Field object = top.require("object");
  const std::optional<Field> model_length = read_object(r, object, sc);
  const Field task = top.require("task");
  read_task(r, task, sc);
  // The closed-form inversion is for 3R arms.
  if (sc.reference.task.inversion == InversionMethod::kClosedForm) {
    for (std::size_t i = 0; i < sc.plant.arms.size(); ++i) {
      if (arm_entries[i].seed_field) {
        r.fail_involving(arm_entries[i].seed_field->mark, arm_entries[i].seed_field->path,
                         {"task.inversion"},
                         "a CLIK seed needs task.inversion: clik (the closed form takes the "
                         "elbow only)");
      }
      if (sc.plant.arms[i].nq() != 3) {
        r.fail(arm_entries[i].joints,
               fmt::format("expected 3 joints (task.inversion closed_form is for 3R arms; "
                           "use clik otherwise), got {}",
                           sc.plant.arms[i].nq()));
      }
      if (!straight_links(sc.plant.arms[i])) {
        r.fail(arm_entries[i].joints,
               "expected straight links (joint k+1 at (l_k, 0) in link k, the tip at (l_3, 0), "
               "no rotation between them): task.inversion closed_form is for the paper's 3R "
               "arm; use clik otherwise");
      }
    }
  }

  const std::optional<Field> simulation = top.get("simulation");
  JointStops stops = default_joint_stops();
  if (simulation) read_simulation(r, *simulation, sc.simulation, stops);
  sc.plant.joint_stops = stops;
  check_recording_size(r, simulation, sc);

  // runs, in file order
  const std::vector<Entry> run_entries = run_entries_of(r, top.require("runs"));
  for (const Entry& e : run_entries) {
    sc.runs.push_back(read_run(r, e, n_arms, nq, kPlanarTaskDim));
    const ControllerType type = sc.runs.back().controller.type;
    if (uses_object_space(type) && !(sc.model.object.length > 0.0)) {
      const std::string message = fmt::format(
          "expected a number > 0: run '{}' (controller {}) needs the modelled object "
          "length, got {:g}",
          e.key, to_string(type), sc.model.object.length);
      if (model_length) r.fail(*model_length, message);
      r.fail(object.mark, child_path(object.path, "model_length"), message);
    }
  }

  std::vector<ArmInitial> initial;
  const std::optional<Field> initial_field = top.get("initial");
  if (initial_field) initial = read_initial(r, *initial_field, sc.plant.arms);

  // The system as it is and as the controllers believe it: the same gravity; the same arms
  // unless an arm gives its model; the object's length differs when model_length is given
  // (docs/model.md §4).
  sc.model.arms = sc.plant.arms;
  for (std::size_t i = 0; i < arm_entries.size(); ++i) {
    const ArmEntry& e = arm_entries[i];
    if (e.model) sc.model.arms[i] = internal::read_arm_model(r, *e.model, e.arm, e.by_links);
  }
  sc.model.gravity = sc.plant.gravity;
  try {
    sc.plant.object.validate();
    sc.plant.finalize();
    sc.model.finalize();
  } catch (const std::invalid_argument& e) {
    r.fail(object, e.what());
  }
  const SystemModel& model = sc.model;

  // Reachability of the task reference, last: it needs everything above.
  const ReferenceCheck check = checks != nullptr
                                   ? checks->check(model, sc.reference, sc.simulation.duration)
                                   : check_reference(model, sc.reference, sc.simulation.duration);
  if (!check.ok) {
    r.fail_involving(task.mark, task.path, {"task", "arms", "object", "simulation.duration"},
                     check.message);
  }
  sc.branches = check.branches;
  const Eigen::VectorXd& q0 = check.q0;

  if (initial_field) {
    sc.initial.q = q0;
    sc.initial.dq = Eigen::VectorXd::Zero(nq);
    for (int i = 0; i < n_arms; ++i) {
      const ArmInitial& given = initial[static_cast<std::size_t>(i)];
      const int offset = model.joint_offset(i);
      const int n = model.arms[static_cast<std::size_t>(i)].nq();
      if (given.q.size() > 0) sc.initial.q.segment(offset, n) = given.q;
      if (given.dq.size() > 0) sc.initial.dq.segment(offset, n) = given.dq;
    }
  }
  return sc;
}

/// read_scenario_form(), then each run's `model:` (docs/scenario.md, "A run's own model"): the
/// scenario read again with the run's keys written over the file's, as the run's controllers
/// believe it.
Scenario read_scenario(const Reader& r, const MapView& top, const std::string& source,
                       ReferenceCheckCache* checks) {
  Scenario sc = read_scenario_form(r, top, source, checks);
  const std::vector<Entry> runs = r.entries(top.require("runs"), "");
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const std::optional<Field> model = MapView(r, runs[k].value, internal::run_keys()).get("model");
    if (!model) continue;
    internal::RunModelTree tree = internal::read_run_model(r, top, *model, sc);
    if (tree.applied.empty()) continue;
    // runs with the same keys share one reading
    const auto same = std::find_if(sc.runs.begin(), sc.runs.begin() + static_cast<long>(k),
                                   [&](const RunSpec& o) { return o.model_keys == tree.keys; });
    if (same != sc.runs.begin() + static_cast<long>(k)) {
      sc.runs[k].model = same->model;
      sc.runs[k].model_keys = std::move(tree.keys);
      continue;
    }
    const Reader believed = r.with(std::move(tree.applied));
    try {
      sc.runs[k].model = std::make_shared<const Scenario>(read_scenario_form(
          believed, MapView(believed, root_field(tree.root), top_level_keys()), source, checks));
    } catch (const ScenarioError& e) {
      if (e.line() > 0 || e.file() != source) throw;
      // about a map the run's keys were written into, which has no place in the file
      r.fail(*model, e.key().empty() ? e.message() : fmt::format("{}: {}", e.key(), e.message()));
    }
    sc.runs[k].model_keys = std::move(tree.keys);
  }
  return sc;
}

}  // namespace

namespace {

template <class S>
void add_self_motion_warnings(const std::vector<ChainModel<S>>& arms, const RunSpec& run,
                              std::vector<std::string>& out) {
  if (!accepts_null_space(run.controller.type) || run.controller.null_space_kp > 0.0) return;
  for (const ChainModel<S>& arm : arms) {
    if (arm.nq() <= S::kDim) continue;
    out.push_back(fmt::format(
        "run '{}': arm '{}' is redundant ({} joints for a task of {}) and {} leaves its "
        "self-motion free: give the run null_space_kp and null_space_kd (docs/model.md §6.1)",
        run.name, arm.name, arm.nq(), S::kDim, to_string(run.controller.type)));
  }
}

}  // namespace

namespace {

template <class S>
void add_effort_warnings(const std::vector<ChainModel<S>>& arms, std::vector<std::string>& out) {
  for (const ChainModel<S>& arm : arms) {
    std::string joints;
    for (int k = 0; k < arm.nq(); ++k) {
      if (std::isfinite(arm.joints[static_cast<std::size_t>(k)].limits.effort)) continue;
      joints += fmt::format("{}{}", joints.empty() ? "" : ", ", k + 1);
    }
    if (joints.empty()) continue;
    out.push_back(fmt::format(
        "simulation.torque_limits is on, but arm '{}' has joints without an effort limit ({}): "
        "their torque is not clamped, and a health finding torque_demand cannot see them",
        arm.name, joints));
  }
}

// The start and layout of every form (docs/scenario.md, "What is checked"): bases closer
// than a quarter of the smaller arm's reach, joints starting outside their position limits, and
// a hand force at t = 0 beyond ten times what the model error implies (health_inputs()).
template <class S>
void add_layout_warnings(const SystemModelTpl<S>& plant, std::vector<std::string>& out) {
  const auto& arms = plant.arms;
  for (std::size_t j = 0; j < arms.size(); ++j) {
    for (std::size_t i = 0; i < j; ++i) {
      const double d = (arms[j].base.p - arms[i].base.p).norm();
      const double reach = std::min(chain_reach(arms[i]), chain_reach(arms[j]));
      if (d < 0.25 * reach) {
        out.push_back(fmt::format(
            "the bases of arms '{}' and '{}' are {:.3g} m apart, less than a quarter of their "
            "reach ({:.3g} m): their links may overlap, and coop does not check collisions",
            arms[i].name, arms[j].name, d, reach));
      }
    }
  }
}

/// `prefix` ("" or "run 'x': ") before each warning; `health` gives the model error.
template <class S>
void add_start_warnings(const HealthInputs& health, const SimulationSetupTpl<S>& setup,
                        const std::string& prefix, std::vector<std::string>& out) {
  const SystemModelTpl<S>& plant = setup.plant;
  const auto& arms = plant.arms;
  Eigen::VectorXd x0;
  try {
    x0 = initial_state(setup);
  } catch (const std::invalid_argument&) {
    return;  // the run says why
  }
  for (int i = 0; i < plant.n_arms(); ++i) {
    const ChainModel<S>& arm = arms[static_cast<std::size_t>(i)];
    for (int k = 0; k < arm.nq(); ++k) {
      const JointLimits& l = arm.joints[static_cast<std::size_t>(k)].limits;
      const double q = x0[plant.joint_offset(i) + k];
      if (beyond_limits(l, q) > 0.0) {
        out.push_back(fmt::format(
            "{}arm '{}' starts with joint {} at {:.4g}, outside its position limits [{:.4g}, "
            "{:.4g}]: give arms[].seed (or initial) within them",
            prefix, arm.name, k + 1, q, l.lower, l.upper));
      }
    }
  }
  SystemDataTpl<S> data(plant);
  plant_kinematics(plant, data, x0);
  std::vector<double> forces;
  std::vector<typename S::Vector> hands;
  for (std::size_t i = 0; i < data.hand_wrenches.size(); ++i) {
    forces.push_back(data.hand_wrenches[i].template head<S::kLinear>().norm());
    hands.push_back(data.arms[i].X_W_tip.p);
  }
  const double force = forces.empty() ? 0.0 : *std::max_element(forces.begin(), forces.end());
  // The arm named: the one with the largest force; among equal ones (the two ends of an elastic
  // object carry the same force), the hand farthest from where the joint references put it.
  std::size_t arm = 0;
  if (!forces.empty()) {
    std::vector<double> offset(forces.size(), 0.0);
    if (setup.q0.size() > 0) {  // else x(0) is the references' start: no hand is off
      SimulationSetupTpl<S> reference = setup;
      reference.q0.resize(0);
      try {
        plant_kinematics(plant, data, initial_state(reference));
        for (std::size_t i = 0; i < forces.size(); ++i) {
          offset[i] = (hands[i] - data.arms[i].X_W_tip.p).norm();
        }
      } catch (const std::invalid_argument&) {
        // no reference start to compare with: the largest force alone names the arm
      }
    }
    for (std::size_t i = 1; i < forces.size(); ++i) {
      const bool tie = std::abs(forces[i] - forces[arm]) <= 1e-9 * force;
      if ((!tie && forces[i] > forces[arm]) || (tie && offset[i] > offset[arm])) arm = i;
    }
  }
  const double implied = std::max(health.model_error_force, 1.0);
  if (force > health.bounds.initial_force * implied) {
    out.push_back(fmt::format(
        "{}arm '{}' starts with a force of {:.4g} N on the object, {:.3g} times the {:.4g} N the "
        "object-model error implies: the hands do not start where the object is held",
        prefix, arms[arm].name, force, force / implied, health.model_error_force));
  }
}

}  // namespace

std::vector<std::string> scenario_warnings(const Scenario& sc) {
  std::vector<std::string> out;
  if (sc.simulation.torque_limits) {
    if (sc.is_spatial()) {
      add_effort_warnings(sc.spatial->plant.arms, out);
    } else {
      add_effort_warnings(sc.plant.arms, out);
    }
  }
  const HealthInputs health = health_inputs(sc);
  if (sc.is_spatial()) {
    add_layout_warnings(sc.spatial->plant, out);
    add_start_warnings(health, sc.spatial_simulation_setup(), "", out);
  } else {
    add_layout_warnings(sc.plant, out);
    add_start_warnings(health, sc.simulation_setup(), "", out);
  }
  return out;
}

std::vector<std::string> run_warnings(const Scenario& sc, const RunSpec& run) {
  std::vector<std::string> out;
  if (sc.is_spatial()) {
    add_self_motion_warnings(sc.spatial->plant.arms, run, out);
  } else {
    add_self_motion_warnings(sc.plant.arms, run, out);
  }
  if (run.model) {  // its own start (q̄(0) as its controllers believe it) and model error
    const std::string prefix = fmt::format("run '{}': ", run.name);
    if (sc.is_spatial()) {
      add_start_warnings(health_inputs(sc, run), sc.spatial_simulation_setup(run), prefix, out);
    } else {
      add_start_warnings(health_inputs(sc, run), sc.simulation_setup(run), prefix, out);
    }
  }
  return out;
}

ControllerSetup Scenario::controller_setup() const {
  ControllerSetup setup;
  setup.model = model;
  setup.reference = reference;
  setup.task = object_task;
  setup.inversion = inversion;
  return setup;
}

SpatialControllerSetup Scenario::spatial_controller_setup() const {
  assert(spatial.has_value());  // @pre is_spatial()
  SpatialControllerSetup setup;
  setup.model = spatial->model;
  setup.task = spatial->task;
  setup.inversion = spatial->inversion;
  return setup;
}

SpatialSimulationSetup Scenario::spatial_simulation_setup() const {
  assert(spatial.has_value());  // @pre is_spatial()
  SpatialSimulationSetup setup;
  setup.plant = spatial->plant;
  setup.controller = spatial_controller_setup();
  setup.options = simulation;
  setup.q0 = spatial->initial.q;
  setup.dq0 = spatial->initial.dq;
  setup.object_start = spatial->object_start;
  return setup;
}

SimulationSetup Scenario::simulation_setup(const RunSpec& run) const {
  SimulationSetup setup = simulation_setup();
  if (!run.model) return setup;
  setup.controller = run.model->controller_setup();
  setup.q0 = run.model->initial.q;
  setup.dq0 = run.model->initial.dq;
  return setup;
}

SpatialSimulationSetup Scenario::spatial_simulation_setup(const RunSpec& run) const {
  SpatialSimulationSetup setup = spatial_simulation_setup();
  if (!run.model) return setup;
  setup.controller = run.model->spatial_controller_setup();
  setup.q0 = run.model->spatial->initial.q;
  setup.dq0 = run.model->spatial->initial.dq;
  return setup;
}

SimulationSetup Scenario::simulation_setup() const {
  SimulationSetup setup;
  setup.plant = plant;
  setup.controller = controller_setup();
  setup.options = simulation;
  setup.q0 = initial.q;
  setup.dq0 = initial.dq;
  setup.object_start = object_start;
  return setup;
}

namespace {

/// The checks of the raw text, then yaml-cpp's parse of it.
YAML::Node load_yaml(const std::string& yaml_text, const std::string& source) {
  if (yaml_text.size() > kMaxScenarioBytes) {
    throw ScenarioError(
        source, 0, 0, "",
        fmt::format("the scenario is {} bytes; at most {} bytes (1 MiB) are allowed",
                    yaml_text.size(), kMaxScenarioBytes));
  }
  if (const std::optional<std::size_t> at = find_binary_byte(yaml_text)) {
    throw ScenarioError(source, 0, 0, "",
                        fmt::format("not a text YAML file: byte {} is 0x{:02x}, which is not "
                                    "UTF-8 text",
                                    *at + 1, static_cast<unsigned char>(yaml_text[*at])));
  }
  if (const std::optional<TextPos> at = find_excess_nesting(yaml_text)) {
    throw ScenarioError(source, at->line, at->column, "",
                        fmt::format("YAML nested deeper than {} levels", kMaxNestingDepth));
  }
  try {
    return YAML::Load(yaml_text);
  } catch (const YAML::DeepRecursion& e) {
    throw ScenarioError(source, e.mark.line + 1, e.mark.column + 1, "",
                        fmt::format("YAML nested too deeply (more than {} levels of yaml-cpp's "
                                    "parser recursion)",
                                    e.depth()));
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(source, e.mark.line + 1, e.mark.column + 1, "",
                        fmt::format("YAML syntax error: {}", e.msg));
  } catch (const YAML::Exception& e) {
    throw ScenarioError(source, 0, 0, "", fmt::format("cannot read YAML: {}", e.msg));
  }
}

/// A yaml-cpp exception met while reading, as a ScenarioError at its mark.
[[noreturn]] void throw_yaml_error(const std::string& source, const YAML::Exception& e) {
  const int line = e.mark.is_null() ? 0 : e.mark.line + 1;
  const int column = e.mark.is_null() ? 0 : e.mark.column + 1;
  throw ScenarioError(source, line, column, "", fmt::format("cannot read YAML: {}", e.msg));
}

/// The overrides applied to `root` (the tree of `yaml_text`), then the scenario read from it.
Scenario read_tree(YAML::Node root, const std::string& yaml_text, const std::string& source,
                   const std::vector<std::string>& overrides, bool effective_text,
                   ReferenceCheckCache* checks = nullptr, CompletionContext* completion = nullptr) {
  std::vector<AppliedOverride> applied;
  for (const std::string& text : overrides) applied.push_back(apply_override(root, text));
  Reader reader(source, std::move(applied));
  reader.completion = completion;
  try {
    Scenario sc =
        read_scenario(reader, MapView(reader, root_field(root), top_level_keys()), source, checks);
    if (overrides.empty()) {
      sc.text = yaml_text;
    } else if (effective_text) {
      // The effective scenario: the overridden tree, re-emitted (comments are lost).
      std::string header = fmt::format("# {} with", source);
      for (const std::string& o : overrides) header += fmt::format(" --set {}", o);
      YAML::Emitter emitter;
      emitter << root;
      sc.text = header + "\n" + emitter.c_str() + "\n";
    }
    return sc;
  } catch (const YAML::Exception& e) {
    throw_yaml_error(source, e);
  }
}

/// read_tree(Clone(root), …) without copying the whole tree: the top-level sections that the
/// overrides write below are copied and overridden, the others are read where they are in `root`
/// (reading does not write to a tree). nullopt when an override's section cannot be told from
/// its text or is not the one it writes, or the root is not a map: the caller copies the tree.
/// Scenario::text is left empty when there are overrides.
std::optional<Scenario> read_sections(const YAML::Node& root, const std::string& yaml_text,
                                      const std::string& source,
                                      const std::vector<std::string>& overrides,
                                      ReferenceCheckCache* checks) {
  if (!root.IsMap()) return std::nullopt;
  std::vector<std::string> copied;
  YAML::Node sections(YAML::NodeType::Map);
  for (const std::string& text : overrides) {
    const std::optional<std::string> key = override_section(text);
    if (!key) return std::nullopt;
    if (std::find(copied.begin(), copied.end(), *key) != copied.end()) continue;
    copied.push_back(*key);
    if (const YAML::Node section = root[*key]) sections[*key] = YAML::Clone(section);
  }
  std::vector<AppliedOverride> applied;
  for (const std::string& text : overrides) applied.push_back(apply_override(sections, text));
  const auto was_copied = [&copied](const std::string& key) {
    return std::find(copied.begin(), copied.end(), key) != copied.end();
  };
  for (auto it = sections.begin(); it != sections.end(); ++it) {
    const std::string& key = it->first.Scalar();
    if (root[key] && !was_copied(key)) return std::nullopt;  // written outside its section
  }
  const Reader reader(source, std::move(applied));
  try {
    // The file's keys in their order, the copied sections in place of theirs, then the sections
    // that only overrides write, in the order they were written (as in the overridden tree).
    std::vector<Entry> entries = reader.entries(root_field(root), "");
    const YAML::Node& overridden = sections;
    for (Entry& e : entries) {
      if (!was_copied(e.key)) continue;
      const YAML::Node node = overridden[e.key];
      e.value = Field{node, e.value.path, node.IsNull() ? e.key_mark : node.Mark()};  // rebinds
    }
    for (Entry& e : reader.entries(root_field(sections), "")) {
      if (!root[e.key]) entries.push_back(std::move(e));
    }
    Scenario sc = read_scenario(
        reader, MapView(reader, root_field(root), std::move(entries), top_level_keys()), source,
        checks);
    if (overrides.empty()) sc.text = yaml_text;
    return sc;
  } catch (const YAML::Exception& e) {
    throw_yaml_error(source, e);
  }
}

}  // namespace

Scenario parse_scenario(const std::string& yaml_text, const std::string& source,
                        const std::vector<std::string>& overrides) {
  return read_tree(load_yaml(yaml_text, source), yaml_text, source, overrides, true);
}

struct ScenarioDocument::Impl {
  std::string text;
  std::string source;
  YAML::Node root;
  ReferenceCheckCache checks;
};

ScenarioDocument::ScenarioDocument(std::string yaml_text, std::string source)
    : impl_(std::make_unique<Impl>()) {
  impl_->text = std::move(yaml_text);
  impl_->source = std::move(source);
  impl_->root = load_yaml(impl_->text, impl_->source);
}

ScenarioDocument::~ScenarioDocument() = default;
ScenarioDocument::ScenarioDocument(ScenarioDocument&&) noexcept = default;
ScenarioDocument& ScenarioDocument::operator=(ScenarioDocument&&) noexcept = default;

Scenario ScenarioDocument::read(const std::vector<std::string>& overrides,
                                bool effective_text) const {
  try {
    if (!effective_text || overrides.empty()) {
      if (std::optional<Scenario> sc =
              read_sections(impl_->root, impl_->text, impl_->source, overrides, &impl_->checks)) {
        return std::move(*sc);
      }
    }
    return read_tree(YAML::Clone(impl_->root), impl_->text, impl_->source, overrides,
                     effective_text, &impl_->checks);
  } catch (const ScenarioError&) {
    // A clone carries no marks (yaml-cpp): the same error again from the text, at its line.
    return read_tree(load_yaml(impl_->text, impl_->source), impl_->text, impl_->source, overrides,
                     effective_text);
  }
}

std::string relocated_text(const Scenario& sc, const std::filesystem::path& folder) {
  namespace fs = std::filesystem;
  const YAML::Node root = YAML::Load(sc.text);
  const YAML::Node arms = root["arms"];
  if (!arms || !arms.IsSequence()) return sc.text;
  const fs::path from = scenario_folder(sc.source);
  std::error_code ec;
  const fs::path to = fs::weakly_canonical(fs::absolute(folder, ec), ec);
  // (position, length) of each scalar to replace, and its new text; replaced back to front.
  struct Edit {
    std::size_t at, length;
    std::string text;
  };
  std::vector<Edit> edits;
  for (const YAML::Node& arm : arms) {
    const YAML::Node urdf = arm.IsMap() ? arm["urdf"] : YAML::Node();
    if (!urdf || !urdf.IsScalar() || fs::path(urdf.Scalar()).is_absolute()) continue;
    const fs::path target = fs::weakly_canonical(fs::absolute(from / urdf.Scalar(), ec), ec);
    fs::path rel = target.lexically_relative(to);
    if (rel.empty()) rel = target;
    const auto at = static_cast<std::size_t>(urdf.Mark().pos);
    if (at >= sc.text.size()) return sc.text;
    std::size_t length = urdf.Scalar().size();
    const char quote = sc.text[at];
    if (quote == '"' || quote == '\'') {
      const std::size_t end = sc.text.find(quote, at + 1);
      if (end == std::string::npos) return sc.text;
      length = end + 1 - at;
    } else if (sc.text.compare(at, length, urdf.Scalar()) != 0) {
      return sc.text;  // a block or escaped scalar: left as written
    }
    YAML::Emitter e;
    e << YAML::DoubleQuoted << rel.generic_string();
    edits.push_back({at, length, e.c_str()});
  }
  std::string out = sc.text;
  std::sort(edits.begin(), edits.end(), [](const Edit& a, const Edit& b) { return a.at > b.at; });
  for (const Edit& e : edits) out.replace(e.at, e.length, e.text);
  return out;
}

namespace {

// The text of a scenario file, refused when unreadable or larger than kMaxScenarioBytes.
std::string read_scenario_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ScenarioError(path, 0, 0, "", "cannot read the scenario file: it is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const std::string reason =
        std::filesystem::exists(path, ec) ? "permission denied or unreadable" : "no such file";
    throw ScenarioError(path, 0, 0, "", fmt::format("cannot open the scenario file: {}", reason));
  }
  // Read at most one byte more than the limit: a FIFO or a device like /dev/zero has no size.
  std::string text(kMaxScenarioBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw ScenarioError(path, 0, 0, "", "cannot read the scenario file");
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxScenarioBytes) {
    throw ScenarioError(
        path, 0, 0, "",
        fmt::format("the scenario file is larger than {} bytes (1 MiB)", kMaxScenarioBytes));
  }
  return text;
}

}  // namespace

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  return parse_scenario(read_scenario_file(path), path, overrides);
}

ScenarioCompletion complete_scenario(const std::string& path, const ChainIkSearchOptions& search) {
  const std::string text = read_scenario_file(path);
  ScenarioCompletion out;
  CompletionContext context{&search, &out.arms};
  out.scenario = read_tree(load_yaml(text, path), text, path, {}, true, nullptr, &context);
  if (!out.scenario.is_object_space()) {
    throw ScenarioError(path, 0, 0, "task",
                        "coop complete takes the object-space form (space: spatial, or a planar "
                        "task.object): the paper's task of Eqs. (10)-(14) needs no seeds");
  }
  // `seed: [...]` at each searched arm's map, back to front so that offsets stay valid
  std::vector<const ArmCompletion*> searched;
  for (const ArmCompletion& a : out.arms) {
    if (a.searched) searched.push_back(&a);
  }
  std::sort(searched.begin(), searched.end(), [](const ArmCompletion* a, const ArmCompletion* b) {
    return a->insert_at > b->insert_at;
  });
  std::string completed = text;
  for (const ArmCompletion* a : searched) {
    std::vector<std::string> values;
    for (Eigen::Index k = 0; k < a->seed.size(); ++k)
      values.push_back(fmt::format("{:.6g}", a->seed[k]));
    const std::string seed = fmt::format("seed: [{}]", fmt::join(values, ", "));
    if (a->flow) {
      completed.insert(a->insert_at + 1, seed + ", ");  // after `{`
    } else {
      // before the first key, on its own line at the key's column
      const std::size_t line_start = completed.rfind('\n', a->insert_at);
      const std::size_t column =
          a->insert_at - (line_start == std::string::npos ? 0 : line_start + 1);
      completed.insert(a->insert_at, seed + "\n" + std::string(column, ' '));
    }
  }
  out.scenario.text = completed;
  return out;
}

}  // namespace coop
