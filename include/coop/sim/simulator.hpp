#pragma once
/// @file
/// Closed-loop simulation: the plant (arms, object) driven by a ControllerTpl, integrated by the
/// implicit Radau IIA order 5 (radau5.hpp, for the stiff closed loops), an error-controlled
/// Dormand–Prince 5(4) or a fixed-step RK4 stepper (Boost.Odeint), with continuous or
/// sampled-data (zero-order hold) control, recorded at a fixed output step in the paper's form
/// or the object-space form (RecordingForm).

#include <atomic>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "coop/control/controller.hpp"
#include "coop/sim/plant.hpp"
#include "coop/sim/simulation_options.hpp"

namespace coop {

/// Outcome of SimulatorTpl::advance_to(); negative values are failures.
enum class StepStatus : int {
  kOk = 0,
  kDiverged = -1,          ///< a state is NaN/Inf, or |q̇| > max_joint_speed, or |f_i| > max_force
  kStepTooSmall = -2,      ///< the adaptive step fell below min_step
  kControllerFailed = -3,  ///< ControllerTpl::update() returned a failure status
};

/// How often one joint's demanded torque exceeded its effort limit (SimulationOptions::
/// torque_limits), counted at the control instants: every zero-order-hold sample, or, with
/// continuous control, every accepted integrator step.
struct TorqueSaturation {
  long instants = 0;  ///< control instants at which |τ_demanded| > effort
  double first_time = std::numeric_limits<double>::quiet_NaN();  ///< the first of them [s]
  double peak_ratio = 0.0;  ///< max |τ_demanded| / effort over all control instants
};

/// How often one joint was beyond its position limits, or faster than its velocity limit
/// (URDF <limit lower upper velocity>), counted at every accepted integrator step
/// (SimulationOptions::count_joint_limits). With joint stops (SystemModelTpl::joint_stops) a
/// position excursion is the stop's penetration; a velocity excursion is what would fault a
/// drive: the plant does not clamp rates.
struct LimitExcursion {
  long instants = 0;  ///< accepted steps that ended beyond the limit
  double first_time = std::numeric_limits<double>::quiet_NaN();  ///< the first of them [s]
  /// position: the largest distance beyond the limit [rad or m]; velocity: max |q̇| / limit
  double peak = 0.0;
};

/// A period-two oscillation of one joint's demanded torque at the control rate (zero-order
/// hold), the limit cycle of a sampled loop whose period is above its stable bound: the second
/// difference d_k = τ_k − 2 τ_{k−1} + τ_{k−2} of the samples alternates in sign at consecutive
/// samples with |d_k|/4 above SimulationOptions::chatter_amplitude. A smooth torque has
/// |d_k| ≈ T² |τ̈|; a cycle τ_k = τ̄ + (−1)^k a has |d_k| = 4a. An output step of one period
/// or more aliases such a cycle; these counters see every sample.
struct SampledChatter {
  long longest = 0;  ///< the longest run of consecutive such samples
  /// when a run first reached kChatterSamples samples [s]
  double first_time = std::numeric_limits<double>::quiet_NaN();
  double amplitude = 0.0;  ///< the largest |d_k|/4 within runs of kChatterSamples or more
};
/// Consecutive alternating samples that make a limit cycle (SampledChatter): 100 periods.
inline constexpr long kChatterSamples = 100;

/// Counters of one simulation; all measured, none estimated.
struct SimulationStats {
  long steps = 0;            ///< accepted integrator steps
  long rejected_steps = 0;   ///< adaptive steps rejected by the error control
  long rhs_evaluations = 0;  ///< evaluations of the closed-loop right-hand side (all of them)
  long jacobians = 0;        ///< radau: finite-difference Jacobians (n evaluations each)
  long decompositions = 0;   ///< radau: LU factorizations of the stage matrix
  double wall_time_s = 0.0;  ///< wall-clock time of the integration (excludes recording I/O)
  /// Per joint (stacked order), with torque_limits: written by simulate(); empty otherwise.
  std::vector<TorqueSaturation> torque_saturation;
  /// Per joint (stacked order), with count_joint_limits: written by simulate(); empty otherwise.
  std::vector<LimitExcursion> position_limits, velocity_limits;
  /// Per joint (stacked order), with sampled control: written by simulate(); empty otherwise.
  std::vector<SampledChatter> chatter;
};

/// Steps the closed loop of a planar or spatial system, x as plant_derivative() defines it
/// ((q; q̇), then the rigid object's state). Construction allocates; reset() and advance_to()
/// do not, and do not throw (the real-time path).
template <class S>
class SimulatorTpl {
 public:
  SimulatorTpl(const SystemModelTpl<S>& plant, ControllerTpl<S>& controller,
               const SimulationOptions& options);
  ~SimulatorTpl();
  SimulatorTpl(const SimulatorTpl&) = delete;
  SimulatorTpl& operator=(const SimulatorTpl&) = delete;

  /// Sets x at time t (size plant.state_size()) and, for sampled control, samples the
  /// controller.
  void reset(double t, const Eigen::Ref<const Eigen::VectorXd>& x) noexcept;

  /// Integrates to t_end, stopping at every control sample instant on the way. After a
  /// failure it returns that failure again, without integrating, until reset().
  /// @note Real-time safe.
  StepStatus advance_to(double t_end) noexcept;

  double time() const { return t_; }
  const Eigen::VectorXd& state() const { return x_; }
  /// Torque applied at the current state: the held sample, or (continuous control) the
  /// controller evaluated at (t, x).
  const Eigen::VectorXd& torque() noexcept;
  const SimulationStats& stats() const { return stats_; }
  /// The plant's kinematics and wrenches (plant_kinematics()) at (time(), state()): set by
  /// reset() and by every advance_to() that returned kOk.
  const SystemDataTpl<S>& plant_data() const noexcept;
  /// After a failure: index into x of the first offending entry, kForceIndex for a contact
  /// force beyond max_force, −1 if none.
  int failed_index() const { return failed_index_; }
  static constexpr int kForceIndex = -2;
  /// After a failure: the largest contact force |f_i| at the current state [N].
  double contact_force() const { return contact_force_; }
  /// The status of the controller's last failed update.
  Status controller_status() const { return controller_status_; }
  /// Per joint, with options.torque_limits: the control instants so far at which the demand
  /// exceeded the effort limit (sized at construction, zeroed by reset()).
  const std::vector<TorqueSaturation>& torque_saturation() const { return saturation_; }
  /// Per joint, with options.count_joint_limits: the accepted steps so far that ended beyond
  /// the position limits or above the velocity limit (sized at construction, zeroed by reset()).
  const std::vector<LimitExcursion>& position_limits() const { return position_limits_; }
  const std::vector<LimitExcursion>& velocity_limits() const { return velocity_limits_; }
  /// Per joint, with sampled control: the period-two content of the demanded torque samples so
  /// far (sized at construction, zeroed by reset()).
  const std::vector<SampledChatter>& chatter() const { return chatter_; }

 private:
  struct Impl;

  /// controller_.update() at (t, x), with the wrist wrenches at x first for a controller that
  /// senses them (ControllerTpl::senses_wrenches()).
  Status control(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                 Eigen::Ref<Eigen::VectorXd> tau) noexcept;
  StepStatus check_state() noexcept;
  /// The first entry of x that is not finite, or a joint rate with |q̇| > max_joint_speed; −1
  /// if none (the divergence test of check_state() and check_step()).
  int divergent_entry(const Eigen::Ref<const Eigen::VectorXd>& x) const noexcept;
  /// At the end of every accepted step (t, x): divergence (x not finite, |q̇| > max_joint_speed)
  /// and the counters of the joint limits and, with continuous control, of the torque limits.
  StepStatus check_step(double t, const Eigen::Ref<const Eigen::VectorXd>& x) noexcept;
  StepStatus integrate_segment(double t_end) noexcept;
  /// The chatter counters at a control sample (t, the demanded τ).
  void count_chatter(double t, const Eigen::VectorXd& tau) noexcept;
  /// Clamps tau to the effort limits (options.torque_limits) and, if `count`, records the
  /// joints that were clamped at time t.
  void saturate(double t, Eigen::Ref<Eigen::VectorXd> tau, bool count) noexcept;

  const SystemModelTpl<S>& plant_;
  ControllerTpl<S>& controller_;
  SimulationOptions options_;
  std::unique_ptr<Impl> impl_;
  double t_ = 0.0;
  double next_sample_ = 0.0;
  long sample_index_ = 0;
  double sample_origin_ = 0.0;  ///< t_0 of reset(): samples at t_0 + k·control_period
  Eigen::VectorXd x_;
  Eigen::VectorXd tau_;
  SimulationStats stats_;
  int failed_index_ = -1;
  StepStatus failure_ = StepStatus::kOk;  ///< the failure of advance_to(), until reset()
  double contact_force_ = 0.0;
  Status controller_status_ = Status::kOk;
  Eigen::VectorXd effort_;  ///< per joint, +∞ where the plant gives none
  std::vector<TorqueSaturation> saturation_;
  std::vector<LimitExcursion> position_limits_, velocity_limits_;
  std::vector<JointLimits> limits_;  ///< per joint (stacked), the plant's
  Eigen::VectorXd step_tau_;         ///< continuous control: τ demanded at a step's end
  std::vector<SampledChatter> chatter_;
  Eigen::VectorXd tau_1_, tau_2_, d_1_;  ///< τ at the last two samples, the last d_k
  std::vector<long> chatter_run_;        ///< per joint, the current run of alternating samples
  long samples_ = 0;                     ///< samples since reset()
};

using Simulator = SimulatorTpl<Planar>;
using SpatialSimulator = SimulatorTpl<Spatial>;

/// Recorded signals, one row per output step from t = 0; columns as in docs/output.md.
/// Which columns a recording has (docs/output.md): the paper's two-arm form (p_a, h_r of
/// Eqs. (10)–(14), …) or the object-space form (the object's pose and error, h_r… per arm, …).
enum class RecordingForm { kPaper, kObjectSpace };

/// "paper" or "object_space", as summary.json's "form" names them.
constexpr const char* to_string(RecordingForm form) {
  return form == RecordingForm::kPaper ? "paper" : "object_space";
}

struct Recording {
  RecordingForm form = RecordingForm::kPaper;  ///< set by the recorder that wrote the columns
  std::vector<std::string> columns;
  std::vector<double> values;  ///< row-major, rows() × columns.size()
  /// Smallest singular value of the task Jacobian of Eqs. (10)–(14) at the recorded states:
  /// how close the arms came to a singular configuration.
  double min_task_singular_value = std::numeric_limits<double>::infinity();

  std::size_t rows() const { return columns.empty() ? 0 : values.size() / columns.size(); }
  double at(std::size_t row, std::size_t col) const { return values[row * columns.size() + col]; }
  /// Index of a column; throws std::out_of_range if absent.
  std::size_t column(const std::string& name) const;
  /// A copy of one column.
  std::vector<double> column_values(const std::string& name) const;
};

/// A simulation that stopped early: when, why, and what was recorded up to then.
class SimulationError : public std::runtime_error {
 public:
  SimulationError(const std::string& what, double time, Recording partial, SimulationStats stats)
      : std::runtime_error(what), time_(time), partial_(std::move(partial)), stats_(stats) {}
  double time() const { return time_; }
  const Recording& partial() const { return partial_; }
  const SimulationStats& stats() const { return stats_; }

 private:
  double time_;
  Recording partial_;
  SimulationStats stats_;
};

/// A simulation stopped on request (SIGINT/SIGTERM in the CLI); partial() holds what was done.
class SimulationInterrupted : public SimulationError {
 public:
  using SimulationError::SimulationError;
};

/// Where a rigid object starts (docs/model.md §7).
enum class ObjectStart {
  kStatic,   ///< at rest where its grasps carry it, gravity included: no drop at t = 0
  kRelaxed,  ///< at rest where the hands hold it, the mean of X_i X_OG,i⁻¹: springs near relaxed
};

/// What simulate() needs beyond the plant and the controller.
template <class S>
struct SimulationSetupTpl {
  SystemModelTpl<S> plant;           ///< the system as it is; finalize()d
  ControllerSetupTpl<S> controller;  ///< the controllers' model and task (for references, q̄(0))
  SimulationOptions options;
  /// x(0) = (q; q̇; the object's state); empty q means q(0) = q̄(0) (docs/model.md §7), empty
  /// dq means q̇(0) = 0. A rigid object starts at rest where the hands hold it (initial_state()).
  Eigen::VectorXd q0, dq0;
  /// A rigid object's start (scenario key object.start: static, the default, or relaxed).
  ObjectStart object_start = ObjectStart::kStatic;
};

using SimulationSetup = SimulationSetupTpl<Planar>;
using SpatialSimulationSetup = SimulationSetupTpl<Spatial>;

/// Whether simulate() records this setup in the paper's two-arm form (docs/output.md, "The
/// planar two-arm form"): planar, two arms (or one), an elastic object or none, the task of Eqs.
/// (10)–(14) (no object-space task). Otherwise it records the object-space form.
template <class S>
bool records_task_variables(const SimulationSetupTpl<S>& setup);

/// The columns simulate() records for this plant in the paper's two-arm form (docs/output.md),
/// in order; with kMetrics the subset that the sweep metrics and the health verdict read: t,
/// dq_<arm>_<k>, p_a_x, p_a_y, p_a_ref_x, p_a_ref_y, h_r_fx, h_r_fy, h_r_m, h_a_fx, h_a_fy,
/// h_a_m, whose values are those of the full recording.
std::vector<std::string> recording_columns(const SystemModel& plant,
                                           RecordingContent content = RecordingContent::kFull);

/// The columns simulate() records for this setup, in order (docs/output.md): the paper's form
/// when records_task_variables(), else the object-space form, whose names come from the model:
/// t; q_/dq_/tau_<arm>_<k>; the object's pose p_o_* and orientation (phi_o in the plane,
/// quat_o_w … quat_o_z in space), for a rigid object its body twist v_o_*, w_o*; the reference
/// pose (…_ref_…); the errors e_p_o [m] and e_R_o [rad] (angle of the log map); h_a and the
/// N−1 internal wrenches (h_r for two arms, h_r1 … beyond) at the object centre, world frame,
/// then the same in the object frame (…_obj_…); each hand's wrench on the object at its
/// tip, world frame (h_<arm>_…); energy. simulate() appends, for a controller with a joint
/// reference (ControllerTpl::last_joint_reference(): schemes 2 and 3), qbar_<arm>_<k>.
/// @throws std::invalid_argument for kMetrics in the object-space form (not recorded yet).
template <class S>
std::vector<std::string> recording_columns(const SimulationSetupTpl<S>& setup);

/// x(0) for a setup: the given state or q̄(0) and zero velocity; a rigid object at rest, where
/// its grasps carry it (ObjectStart::kStatic: Newton from the next pose) or at the pose where
/// the hands hold it, the mean over the arms of X_i X_OG,i⁻¹ (kRelaxed: the plant's grasps,
/// absolute_pose()), so that its grasp springs start nearly relaxed.
/// @throws std::invalid_argument if the reference cannot be inverted at t = 0, or if the
/// grasps cannot carry the object (kStatic).
template <class S>
Eigen::VectorXd initial_state(const SimulationSetupTpl<S>& setup);

/// Runs one controller from t = 0 to options.duration and records every output step, the
/// columns of recording_columns(setup). In the paper's form: t; q_<arm>_<k>, dq_<arm>_<k>,
/// tau_<arm>_<k>; the task variables of Eqs. (10)–(14); p_a_ref_x, p_a_ref_y; h_r and h_a
/// (docs/model.md §8); energy (kinetic + elastic); h_r in the object frame.
/// @param stop checked at every output step; when it reads true, the run ends with
///        SimulationInterrupted (safe to set from a signal handler: std::atomic<bool> is lock-free)
/// @param reached if not null, set to each output instant once it is recorded [s]: another
///        thread may read it for a progress display (`coop run`)
/// @throws SimulationError on divergence, step-size underflow or a failed controller.
template <class S>
Recording simulate(const SimulationSetupTpl<S>& setup, const ControllerParams& params,
                   SimulationStats* stats = nullptr, const std::atomic<bool>* stop = nullptr,
                   std::atomic<double>* reached = nullptr);

/// simulate() with a controller of one's own (docs/own-controller.md): `controller`, configured
/// by the caller, closes the loop instead of one built from ControllerParams; the recording,
/// its columns and the failures are those of the built-in schemes. A controller that
/// senses_wrenches() gets the wrist wrenches before every update().
template <class S>
Recording simulate(const SimulationSetupTpl<S>& setup, ControllerTpl<S>& controller,
                   SimulationStats* stats = nullptr, const std::atomic<bool>* stop = nullptr,
                   std::atomic<double>* reached = nullptr);

}  // namespace coop
