#pragma once
// Readers shared by the two forms of a scenario (scenario.cpp: the paper's planar two-arm form;
// object_space_scenario.cpp: the object-space form, planar or spatial). Internal.

#include <filesystem>
#include <string>
#include <vector>

#include "coop/arm/chain_model.hpp"
#include "coop/io/scenario.hpp"
#include "yaml_reader.hpp"

namespace coop::internal {

/// A pose {xyz: [x, y, z], rpy: [roll, pitch, yaw]} (URDF convention), both keys optional.
Pose<Spatial> read_xyz_rpy(const Reader& r, const Field& field);
/// The same from a map that may hold other keys as well (a waypoint's `duration`).
Pose<Spatial> read_xyz_rpy(const Reader& r, const MapView& m);

/// `urdf:` (path relative to the scenario's folder), `tip:`, `tool:`, `base: {xyz, rpy}` of the
/// arm map `m`: the chain as loaded, named `name`.
ChainModel<Spatial> read_urdf_chain(const Reader& r, const MapView& m, const Field& urdf,
                                    const std::string& name, const std::filesystem::path& folder);

bool uses_object_space(ControllerType type);

/// The keys of a run's map.
const std::vector<std::string_view>& run_keys();

/// One entry of `runs`: gains of task_dim·n_arms (schemes 1, 3) or nq (scheme 2) values.
RunSpec read_run(const Reader& r, const Entry& entry, int n_arms, int nq, int task_dim);

/// A run's `model:` over the file (read_run_model()).
struct RunModelTree {
  YAML::Node root;                       ///< the file's tree with the run's model keys written
  std::vector<AppliedOverride> applied;  ///< each key written, with the run's key it came from
  std::vector<std::string> keys;         ///< "arms[1].model.mass_scale=1.2", in the run's order
};

/// `runs.<name>.model` (docs/scenario.md, "A run's own model") of a scenario `sc` read from
/// `top`: `arms.<name>.{mass_scale, links, stick}` stand for `arms[i].model.…` and
/// `arms[i].stick`, `object.length` for `object.model_length`, `object.{mass, com, inertia,
/// grasps}` for `object.model.…`. Written over a copy of the tree (`top` unchanged); an empty
/// root when the map sets nothing.
RunModelTree read_run_model(const Reader& r, const MapView& top, const Field& model,
                            const Scenario& sc);

/// Per-arm initial state as read (empty = not given).
struct ArmInitial {
  Eigen::VectorXd q, dq;
};

/// `initial:` a map from arm name to {q, dq}.
template <class S>
std::vector<ArmInitial> read_initial(const Reader& r, const Field& field,
                                     const std::vector<ChainModel<S>>& arms);

/// `links:` (the paper's planar arm, with `base: [x, y, angle]`) or `urdf:` (a chain that moves
/// in the x–y plane, with `tip`, `tool`, `base: {xyz, rpy}`) of the arm map `m`, named `name`.
/// @param joints if not null, receives the field an error about the arm's joints points at.
ChainModel<Planar> read_planar_chain(const Reader& r, const MapView& m, Field* joints,
                                     const std::string& name, const std::filesystem::path& folder);

/// `arms[i].model`: arm i as the controllers believe it, from the plant's arm (docs/scenario.md).
/// `links` (an arm given by links, `by_links`) replaces each link's mass, com and inertia (any
/// subset per link); then `mass_scale` s > 0 scales every body's mass and rotational inertia
/// about its centre of mass.
template <class S>
ChainModel<S> read_arm_model(const Reader& r, const Field& field, const ChainModel<S>& plant,
                             bool by_links);

/// A planar file's `gravity`: 2 numbers, or 3 whose g_z acts across the plane of motion.
Planar::Vector read_planar_gravity(const Reader& r, const Field& field);

/// The object-space form (docs/scenario.md "Object-space scenarios"): gravity, arms, object,
/// task and initial state of the top-level map; runs and simulation options are read by the
/// caller.
template <class S>
void read_object_space_system(const Reader& r, const MapView& top,
                              const std::filesystem::path& folder, ObjectSpaceSystem<S>& out);

}  // namespace coop::internal
