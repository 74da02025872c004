#pragma once
/// @file
/// Options of a simulation run (scenario key `simulation`).

namespace coop {

enum class IntegratorType {
  kRk4,       ///< classical fixed-step Runge–Kutta (Boost.Odeint runge_kutta4)
  kAdaptive,  ///< error-controlled Dormand–Prince 5(4) (Boost.Odeint runge_kutta_dopri5)
  kRadau,     ///< implicit Radau IIA order 5, error-controlled, for stiff closed loops (radau5.hpp)
};

/// What simulate() records at each output step.
enum class RecordingContent {
  kFull,  ///< every column of recording_columns() (docs/output.md)
  /// t, p_a, p̄_a and h_r only: what sweep_metrics() and summarize() read. The controller is
  /// not evaluated at the output instants (no τ column).
  kMetrics,
};

struct SimulationOptions {
  double duration = 4.0;  ///< horizon [s]
  IntegratorType integrator = IntegratorType::kRadau;
  double step = 1e-5;            ///< RK4 step; initial step of the adaptive integrator [s]
  double tolerance = 1e-8;       ///< adaptive, radau: relative and absolute error tolerance
  double min_step = 1e-12;       ///< adaptive, radau: smallest step before giving up [s]
  double max_step = 0.1;         ///< radau: largest step [s]
  double output_step = 1e-3;     ///< recording period [s]
  double control_period = 0.0;   ///< zero-order-hold period; 0 = continuous control [s]
  double max_joint_speed = 1e3;  ///< |q̇| beyond this is divergence [rad/s]
  double max_force = 1e6;        ///< a contact force |f_i| beyond this is divergence [N]
  /// The actuators saturate: the applied τ_k is the controller's clamped to ±effort_k, the
  /// plant's joint effort limits (URDF `<limit effort>`; joints without one are not clamped).
  bool torque_limits = false;
  /// Count, per joint, the accepted steps that end beyond the plant's position limits or above
  /// its velocity limits (SimulationStats::position_limits, velocity_limits). The stops
  /// themselves are the plant's (SystemModelTpl::joint_stops); scenario key
  /// simulation.joint_limits: stop (stops and counts), report (counts), off.
  bool count_joint_limits = true;
  /// Sampled control: the smallest amplitude of a period-two torque oscillation that counts as
  /// chatter (SampledChatter) [N·m or N].
  double chatter_amplitude = 0.1;
  /// Largest recording, rows × columns (duration/output_step + 1 rows); the scenario loader
  /// refuses a run above it (scenario key simulation.max_recorded_values).
  double max_recorded_values = 2e7;
  /// Not a scenario key: coop sweep records metrics only unless --keep-runs.
  RecordingContent recording = RecordingContent::kFull;
  /// Not a scenario key: SimulationStats::wall_time_s is measured (two clock reads per
  /// advance_to(), 4 % of a sweep point's time here); coop sweep, which times its points
  /// itself, turns it off and gets 0.
  bool time_integration = true;
};

}  // namespace coop
