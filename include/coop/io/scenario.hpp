#pragma once
/// @file
/// Scenario files (YAML): parse, validate, apply `--set` overrides. The schema is documented in
/// docs/scenario.md.

#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "coop/control/controller.hpp"
#include "coop/io/health.hpp"
#include "coop/planning/reference_check.hpp"
#include "coop/planning/task_reference.hpp"
#include "coop/sim/plant.hpp"
#include "coop/sim/simulation_options.hpp"
#include "coop/sim/simulator.hpp"

namespace coop {

/// A rejected scenario: where (file:line:column), which key (e.g. `arms[0].links[1].mass`) and
/// what was expected. what() is "file:line:column: key: message".
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, int line, int column, std::string key, std::string message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }      ///< 1-based; 0 if unknown
  int column() const { return column_; }  ///< 1-based; 0 if unknown
  const std::string& key() const { return key_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string key_;
  std::string message_;
};

struct Scenario;

/// One named run: a controller, its gains and, when it gives `model:`, what its controllers
/// believe (docs/scenario.md, "A run's own model").
struct RunSpec {
  std::string name;
  ControllerParams controller;
  /// The scenario as this run's controllers believe it: the file with the run's model keys
  /// written over its own, read again (its plant is the file's). Null: the file's model.
  std::shared_ptr<const Scenario> model;
  /// Those keys as the file's key paths and values, e.g. `arms[1].model.mass_scale=1.2`.
  std::vector<std::string> model_keys;
};

/// Optional initial state; empty vectors mean q(0) = q̄(0), q̇(0) = 0 (docs/model.md §7).
struct InitialState {
  Eigen::VectorXd q;   ///< stacked, size nq, or empty
  Eigen::VectorXd dq;  ///< stacked, size nq, or empty
};

/// The object-space form of a scenario (docs/scenario.md "Object-space scenarios"): the system
/// as it is and as the controllers believe it (arms, object, sticks, gravity), the task in
/// object space and its per-arm inversion (one seed posture per arm). In space
/// (`space: spatial`) or in the plane (a planar file whose task has `object:`).
template <class S>
struct ObjectSpaceSystem {
  SystemModelTpl<S> plant;
  SystemModelTpl<S> model;
  ObjectTask<S> task;
  ObjectJointReferenceModel<S> inversion;
  InitialState initial;
  ObjectStart object_start = ObjectStart::kStatic;  ///< a rigid object's (object.start)
};

using SpatialScenario = ObjectSpaceSystem<Spatial>;

struct Scenario {
  std::string source;  ///< file the scenario came from
  /// The effective scenario as YAML: the file's text, or, after `--set` overrides, the
  /// overridden tree re-emitted (loading it again gives the same Scenario).
  std::string text;
  /// The system as it is (arms, actual object, gravity) and as the controllers believe it is
  /// (the same arms and gravity, the object of length `model_length`, sticks from it): two
  /// parameter sets of one description (docs/design.md); both finalize()d.
  SystemModel plant;
  SystemModel model;
  JointReferenceModel reference;  ///< task reference, elbows (one per arm), CLIK options
  InitialState initial;
  SimulationOptions simulation;
  std::vector<RunSpec> runs;              ///< in file order
  HealthBounds health;                    ///< the `health:` bounds of every run's verdict
  std::vector<ReferenceBranch> branches;  ///< one per arm, from check_reference()
  /// Set for a planar file in the object-space form (`task.object`): the task and its per-arm
  /// inversion; plant, model and initial above hold the rest of the system, `reference` and
  /// `branches` are then empty.
  std::optional<ObjectTask<Planar>> object_task;
  ObjectJointReferenceModel<Planar> inversion;
  ObjectStart object_start = ObjectStart::kStatic;  ///< a planar rigid object's (object.start)
  /// Set for `space: spatial`; the planar fields above (plant, model, reference, initial,
  /// branches, object_task) are then empty.
  std::optional<SpatialScenario> spatial;

  bool is_spatial() const { return spatial.has_value(); }
  /// Whether the file is in the object-space form (spatial, or a planar `task.object`): the
  /// paper's task of Eqs. (10)–(14) and its analysis do not apply.
  bool is_object_space() const { return spatial.has_value() || object_task.has_value(); }
  /// Number of arms of either form.
  int n_arms() const { return spatial ? spatial->plant.n_arms() : plant.n_arms(); }

  /// The scenario as `run`'s controllers believe it: `*run.model` when the run gives `model:`,
  /// else this one.
  const Scenario& believed_by(const RunSpec& run) const { return run.model ? *run.model : *this; }

  /// The controllers' model and the task reference.
  ControllerSetup controller_setup() const;
  /// The same for a spatial scenario. @pre is_spatial()
  SpatialControllerSetup spatial_controller_setup() const;
  /// simulation_setup() for a spatial scenario. @pre is_spatial()
  SpatialSimulationSetup spatial_simulation_setup() const;
  /// Everything simulate() needs for one run of this scenario: plant, controllers' setup,
  /// options and initial state.
  SimulationSetup simulation_setup() const;
  /// simulation_setup() for `run`: the controllers' setup and the initial state that follows
  /// from it (q̄(0)) as the run's controllers believe them; the plant and options are the file's.
  SimulationSetup simulation_setup(const RunSpec& run) const;
  /// The same for a spatial scenario. @pre is_spatial()
  SpatialSimulationSetup spatial_simulation_setup(const RunSpec& run) const;
};

/// The effective scenario text (`sc.text`) as it reads from `folder`: every relative `urdf:` path
/// of an arm rewritten relative to `folder`, the rest byte for byte (comments included), so that
/// a results folder's scenario.yaml loads again from there. `sc.text` when there is nothing to
/// rewrite.
std::string relocated_text(const Scenario& sc, const std::filesystem::path& folder);

/// What a run of a valid scenario is likely to get wrong, one sentence each ("run 'x': …"): a
/// redundant arm whose self-motion schemes 1 and 3 leave free (null_space_kp = 0, docs/model.md
/// §6.1). `coop run` prints them before the run.
std::vector<std::string> run_warnings(const Scenario& sc, const RunSpec& run);

/// What a valid scenario is likely to get wrong, whatever the run: joints without an effort
/// limit under simulation.torque_limits. `coop run` prints them first.
std::vector<std::string> scenario_warnings(const Scenario& sc);

/// Reads, overrides and validates a scenario file.
/// @param overrides "key.path=value" strings (`--set`), applied in order before validation;
///        value is YAML (a scalar or a flow sequence like [1, 2, 3]).
/// @throws ScenarioError on any defect (missing file, syntax, unknown key, wrong type or size,
///         out-of-range value, unreachable task reference).
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

/// As load_scenario() for YAML text; `source` names it in errors.
Scenario parse_scenario(const std::string& yaml_text, const std::string& source,
                        const std::vector<std::string>& overrides = {});

/// A scenario's YAML text parsed once, to be read with many sets of overrides (the points of
/// coop sweep) without parsing the text again: read(o) returns what parse_scenario(text,
/// source, o) returns, and throws the same ScenarioError, line and column included. The
/// reference check's results are kept by their inputs (ReferenceCheckCache), so that points that
/// vary only the plant, the gains or the sampling check the task reference once. One per
/// thread: read() is const but not safe to call concurrently (yaml-cpp's trees are not).
class ScenarioDocument {
 public:
  /// @throws ScenarioError for the text itself (size, binary bytes, nesting, YAML syntax).
  ScenarioDocument(std::string yaml_text, std::string source);
  ~ScenarioDocument();
  ScenarioDocument(ScenarioDocument&&) noexcept;
  ScenarioDocument& operator=(ScenarioDocument&&) noexcept;

  /// @param effective_text false leaves Scenario::text empty when there are overrides (the
  ///        re-emitted tree is not needed: a sweep point that is not recorded).
  Scenario read(const std::vector<std::string>& overrides, bool effective_text = true) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace coop
