#pragma once
/// @file
/// The health verdict of a run: what a recording and the simulator's counters show went wrong
/// physically, although the integration completed (docs/robustness.md, "The health verdict").
/// One function over the recording, for every form (the paper's two-arm form and the
/// object-space form, planar or spatial, N arms).

#include <limits>
#include <string>
#include <vector>

#include "coop/sim/simulator.hpp"

namespace coop {

struct Scenario;
struct RunSpec;

/// One thing that went wrong in a run.
struct HealthFinding {
  std::string code;  ///< tracking_error, orientation_error, object_falling, … (docs/robustness.md)
  double time = std::numeric_limits<double>::quiet_NaN();  ///< when it first happened [s]
  std::string what;    ///< one sentence, with the quantity's name and unit
  double value = 0.0;  ///< the measured value (its worst)
  double bound = 0.0;  ///< the bound it broke
};

struct HealthVerdict {
  std::vector<HealthFinding> findings;
  bool ok() const { return findings.empty(); }
};

/// The bounds of the verdict (scenario key `health:`); NaN: derived from the object's size.
struct HealthBounds {
  /// the object's position error [m]; NaN: a quarter of the object's size, at least 5 mm
  double tracking_error = std::numeric_limits<double>::quiet_NaN();
  double orientation_error = 0.35;  ///< the object's orientation error (log map) [rad]
  /// how far below its reference the object may go along gravity [m]; NaN: the object's size
  double fall_distance = std::numeric_limits<double>::quiet_NaN();
  /// the largest demanded |τ| over the effort limit, max_t |τ_k| / effort_k
  double torque_demand = 2.0;
  /// the largest hand force at t = 0 over the force the model error implies (at least 1 N)
  double initial_force = 10.0;
  /// the largest |q̇| over the last fifth of the hold after the motion [rad/s or m/s]
  double settled_joint_speed = 0.01;
};

/// What the verdict needs to know of the scenario besides the recording.
struct HealthInputs {
  HealthBounds bounds;
  double object_size = 0.0;    ///< [m]: the elastic object's length, a rigid one's grasp span
  double object_weight = 0.0;  ///< m |g| of a rigid object [N]; 0 for the others
  Eigen::Vector3d gravity_direction = -Eigen::Vector3d::UnitZ();  ///< unit, world frame
  std::vector<std::string> arms;                                  ///< arm names, in order
  std::vector<double> effort;      ///< per joint, stacked; +∞ where the plant gives none
  bool torque_limits = false;      ///< simulation.torque_limits
  double chatter_amplitude = 0.1;  ///< SimulationOptions::chatter_amplitude [N·m]
  /// the largest hand force the object-model error alone implies at the start [N]
  double model_error_force = 0.0;
  double motion_end = 0.0;  ///< the end of the task's motion [s]
  double duration = 0.0;    ///< the horizon [s]

  double tracking_bound() const;
  double fall_bound() const;
};

/// The inputs of a scenario: its `health:` bounds, the object's size, weight and model error,
/// the plant's effort limits, the task's end.
HealthInputs health_inputs(const Scenario& sc);
/// The same for one run: its model error is that of the model the run's controllers believe
/// (Scenario::believed_by()).
HealthInputs health_inputs(const Scenario& sc, const RunSpec& run);

/// Every finding of a completed run, in the order of docs/robustness.md's table:
/// - tracking_error, orientation_error: the object's pose error beyond its bound;
/// - object_falling: the object (rigid) more than fall_distance below its reference;
/// - object_not_held: the hands carry less than half the object's weight for 0.1 s or more;
/// - initial_force: a hand force at t = 0 beyond initial_force × what the model error implies;
/// - limit_cycle: a period-two torque oscillation at the control rate (SampledChatter);
/// - torque_demand: a demanded torque beyond torque_demand × its effort limit;
/// - position_limits, velocity_limits: a joint beyond them (SimulationStats);
/// - not_settled: a joint still moving at the end of the hold after the motion.
HealthVerdict assess_health(const Recording& recording, const SimulationStats& stats,
                            const HealthInputs& inputs);

/// "ok" for a verdict without findings, else its distinct finding codes in order, separated by
/// spaces (sweep.csv's health column).
std::string finding_codes(const HealthVerdict& verdict);

}  // namespace coop
