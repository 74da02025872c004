#pragma once
/// @file
/// `coop analyze`: per run of a scenario, the steady state (equilibrium.hpp), the closed loop
/// linearized at chosen instants (linearization.hpp) with its modes and the largest stable
/// explicit steps (spectrum.hpp), the largest stable zero-order-hold period and the gain scale
/// for a requested one (sampled_data.hpp); and, once for the scenario, the manipulability along
/// the path (manipulability.hpp). docs/analysis.md describes every number and analysis.json.

#include <string>
#include <vector>

#include "coop/analysis/equilibrium.hpp"
#include "coop/analysis/linearization.hpp"
#include "coop/analysis/manipulability.hpp"
#include "coop/analysis/sampled_data.hpp"
#include "coop/analysis/spectrum.hpp"
#include "coop/io/scenario.hpp"

namespace coop {

struct AnalysisOptions {
  /// Instants of the linearizations [s], each in [0, simulation.duration]; empty: t = 0, the
  /// middle of the motion and the horizon (default_instants()).
  std::vector<double> instants;
  double period = 1e-3;   ///< requested zero-order-hold period [s], > 0
  int path_samples = 21;  ///< manipulability samples along the motion, ≥ 2
  LinearizationOptions linearization;
  EquilibriumOptions equilibrium;
};

/// The closed loop linearized at one operating point.
struct OperatingPointAnalysis {
  double t = 0.0;
  Linearization linearization;
  Spectrum spectrum;
  double euler_step = 0.0;  ///< largest explicit Euler step stable for the decaying modes [s]
  double rk4_step = 0.0;    ///< same for RK4 [s]
  /// Largest stable zero-order-hold period at this point [s]; NaN when the continuous loop
  /// itself is unstable here (spectrum.stable false).
  double max_period = 0.0;
};

struct RunAnalysis {
  std::string name;
  ControllerParams controller;
  /// The steady state at the final reference (t = simulation.duration, after the motion).
  Equilibrium steady_state;
  double steady_state_time = 0.0;
  OperatingPointAnalysis at_steady_state;  ///< linearization at (q_eq, 0)
  /// Linearizations on the reference, x = (q̄(t), q̄̇(t)), one per instant.
  std::vector<OperatingPointAnalysis> instants;
  double euler_step = 0.0;  ///< minimum over the instants and the steady state [s]
  double rk4_step = 0.0;    ///< same for RK4 [s]
  /// Minimum over the instants and the steady state where the continuous loop is stable [s].
  double max_period = 0.0;
  GainScaleForPeriod gains;  ///< for AnalysisOptions::period, over the same points
  Eigen::VectorXd kp, kd;    ///< the gains of `gains.scale`
};

struct ScenarioAnalysis {
  std::string source;
  std::vector<double> instants;  ///< as analysed (defaults resolved)
  double period = 0.0;
  double motion_duration = 0.0;  ///< t_f of the task reference [s]
  double horizon = 0.0;          ///< simulation.duration [s]
  std::vector<RunAnalysis> runs;
  std::vector<double> path_times;                 ///< of the manipulability samples
  std::vector<Manipulability> manipulability;     ///< empty unless two arms
  /// Per sample, per arm: the joint origins and the tip at q̄(t) (nq_i + 1 rows of (x, y)) [m].
  std::vector<std::vector<Eigen::MatrixX2d>> path_arms;
  double wall_time_s = 0.0;                       ///< measured
};

/// t = 0, t_f/2 (t_f the motion's duration, clipped to the horizon) and the horizon.
std::vector<double> default_instants(const Scenario& scenario);

/// Checks that the analysis applies: the paper's planar two-arm form (the linearized analysis of
/// the object-space form, spatial or `task.object`, is not implemented yet).
/// @throws std::invalid_argument naming the scenario and its form otherwise.
void check_analysis_form(const Scenario& scenario);

/// Checks the options against the scenario.
/// @throws std::invalid_argument naming the offending value: an instant outside
/// [0, simulation.duration], a period ≤ 0 (or not finite), path_samples < 2.
void validate_analysis_options(const Scenario& scenario, const AnalysisOptions& options);

/// Analyses the given runs of the scenario (all when `runs` is empty).
/// @throws std::invalid_argument as check_analysis_form() and validate_analysis_options(), or
/// when the reference cannot be inverted at an instant.
ScenarioAnalysis analyze_scenario(const Scenario& scenario, const std::vector<RunSpec>& runs,
                                  const AnalysisOptions& options = {});

/// analysis.json (docs/analysis.md).
std::string to_analysis_json(const ScenarioAnalysis& analysis);

/// The table `coop analyze` prints.
std::string to_analysis_table(const ScenarioAnalysis& analysis);

}  // namespace coop
