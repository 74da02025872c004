#pragma once
/// @file
/// Inverse kinematics of one arm, ChainModel<Planar> or ChainModel<Spatial>, on the tip pose
/// (docs/model.md §5.3): velocity inversion by damped least squares with variable damping, and a
/// Newton/DLS pose solver, both with an optional null-space objective for redundant arms and, for
/// the solver, joint limits.
///
/// Notation: J the tip Jacobian (kDim × nq, world-aligned, at the tip origin, linear rows first,
/// compute_tip_jacobian()), J# = Jᵀ (J Jᵀ + λ² I)⁻¹ its damped pseudo-inverse (J⁺ at λ = 0 for a
/// full-row-rank J), P = I − J# J the null-space projector, w(q) the objective.

#include "coop/arm/chain_algorithms.hpp"
#include "coop/planning/kinematic_inversion.hpp"

namespace coop {

/// The secondary objective w(q) ascended in the null space of J (docs/model.md §5.3).
enum class NullSpaceObjective {
  kNone,
  /// w = √det(J Jᵀ) [Yoshikawa 1985]; ∇w by central differences of w in q, h = 1e-6
  /// (null_space_objective_gradient()).
  kManipulability,
  /// w = −(1/2n) Σ_i ((q_i − q̄_i)/(q_max,i − q_min,i))², q̄_i = ½ (q_min,i + q_max,i), the sum
  /// over the joints with finite limits, n = nq [Siciliano et al. 2009, §3.5.1]; ∇w analytic:
  /// ∂w/∂q_i = −(q_i − q̄_i) / (n (q_max,i − q_min,i)²).
  kJointCentring,
};

struct ChainIkOptions {
  int max_iterations = 200;
  double tolerance = 1e-12;  ///< on |pose_difference(X_tip, X_ref)|∞ (mixed units m and rad)
  double damping = 1e-6;     ///< λ of the solver's Δq = J# e (fixed)
  double max_step = 0.5;     ///< bound on |Δq|∞ per iteration [rad or m]
  VelocityInversionOptions velocity;  ///< variable damping of chain_inverse_velocity()
  NullSpaceObjective objective = NullSpaceObjective::kNone;
  double objective_gain = 0.5;  ///< k (velocity) or α (solver) of the null-space term
  /// The solver's null-space phase ends when |α P ∇w|∞ falls below this.
  double null_space_tolerance = 1e-10;
  /// The solver holds joints with finite limits inside [lower, upper].
  bool respect_limits = true;
};

/// Workspace of chain_inverse_velocity() and solve_chain_ik(), sized from the model (allocates);
/// the functions themselves do not allocate.
template <class S>
struct ChainIkData {
  using Jacobian = typename ChainData<S>::MotionColumns;

  explicit ChainIkData(const ChainModel<S>& model);

  ChainData<S> chain;  ///< forward_kinematics() and compute_tip_jacobian() at the last q
  ChainData<S> probe;  ///< null_space_objective_gradient(): w at q ± h e_i
  Jacobian J_active;  ///< solve_chain_ik(): J with the columns of the joints held at a limit zeroed
  JointVector q_probe;      ///< q ± h e_i
  JointVector gradient;     ///< ∇w at the last q (null_space_objective_gradient())
  JointVector z;            ///< k ∇w (or α ∇w), held joints zeroed
  JointVector dq;           ///< solve_chain_ik(): the step Δq
  JointVector null_step;    ///< solve_chain_ik(): P z, the null-space part of Δq
  JointVector active;       ///< solve_chain_ik(): 1 for a free joint, 0 for one held at a limit
  JointVector q_converged;  ///< solve_chain_ik(): the last iterate with |e|∞ ≤ tolerance
};

/// w(q) of the objective (0 for kNone). Writes data.chain (forward kinematics and J at q).
/// @param q size model.nq()
/// @note Real-time safe.
template <class S>
double null_space_objective(const ChainModel<S>& model, ChainIkData<S>& data,
                            const Eigen::Ref<const Eigen::VectorXd>& q,
                            NullSpaceObjective objective) noexcept;

/// ∇w(q) into data.gradient (zero for kNone). kManipulability: central differences
///   ∂w/∂q_i ≈ (w(q + h e_i) − w(q − h e_i)) / 2h,  h = 1e-6,
/// evaluated in data.probe (data.chain is left untouched); kJointCentring: analytic.
/// @return data.gradient
/// @note Real-time safe.
template <class S>
const JointVector& null_space_objective_gradient(const ChainModel<S>& model, ChainIkData<S>& data,
                                                 const Eigen::Ref<const Eigen::VectorXd>& q,
                                                 NullSpaceObjective objective) noexcept;

/// Joint velocity for the tip twist V_tip (world-aligned, at the tip origin, linear first):
///   q̇ = J# V_tip + (I − J# J) k ∇w,   J# = Jᵀ (J Jᵀ + λ² I)⁻¹,
///   λ² = (1 − (σ_min/ε)²) λ_max² if σ_min < ε, else 0   [Chiaverini 1997],
/// with ε, λ_max from options.velocity and k = options.objective_gain. Away from singularities
/// q̇ solves J q̇ = V_tip exactly (square J) or is the minimum-norm solution J⁺ V_tip (redundant
/// arm, objective kNone); the null-space term, used only for nq > kDim and an objective other
/// than kNone, leaves J q̇ unchanged. For a planar arm with kNone this is inverse_velocity(),
/// operation for operation.
/// @param q size model.nq()
/// @param[out] dq size model.nq()
/// @param[out] sigma_min if not null, σ_min(J)
/// @return kOk, kDamped (σ_min < ε), kSingular (no finite solution).
/// @note Real-time safe.
template <class S>
Status chain_inverse_velocity(const ChainModel<S>& model, ChainIkData<S>& data,
                              const Eigen::Ref<const Eigen::VectorXd>& q,
                              const typename S::Motion& V_tip, Eigen::Ref<Eigen::VectorXd> dq,
                              const ChainIkOptions& options, double* sigma_min = nullptr) noexcept;

/// Solves X_tip(q) = X_ref from the warm start q by the iteration (docs/model.md §5.3)
///   e = pose_difference(X_tip(q), X_ref) = (p_ref − p, log(R_ref Rᵀ)),
///   Δq = J# e + (I − J# J) α ∇w,   J# = Jᵀ (J Jᵀ + λ² I)⁻¹,  λ = options.damping,
///   Δq ← s Δq,  s = min(1, max_step / |Δq|∞, ½ r_i / |Δq_i|),   q ← q + Δq,
/// r_i the distance to the limit that a free joint i moves toward (respect_limits; ∞ without
/// limits). The null-space term is used only for nq > kDim and an objective other than kNone, and
/// only at the iterates where |e|∞ meets the tolerance: once it has, the iteration alternates
/// null-space steps with the Newton corrections Δq = J# e that restore the task.
///
/// Limits (respect_limits): the warm start is clamped into [lower, upper] for the joints with
/// finite limits; a step covers at most half of the distance left to a limit (s above), so that
/// joints approach their limits without sticking to them early; a joint within 1e-9 of a limit
/// whose step points out of the range is held (its column of J and its component of ∇w are
/// zeroed, J_active) and the step recomputed, so that the other joints do the work. Every
/// iterate is clamped again against round-off.
///
/// Termination: without objective, at |e|∞ ≤ tolerance. With one, the iteration continues in
/// the null-space phase until |e|∞ ≤ tolerance and |α P ∇w|∞ ≤ null_space_tolerance hold at
/// once, so that q is the local maximum of w on the self-motion manifold of X_ref (subject to
/// the held joints) reached by gradient ascent from the warm start: deterministic for a given
/// basin. The ascent converges linearly, with rate 1 − α κ for a curvature κ of w along the
/// self-motion, so α sets its speed (and α κ < 2 its stability). If the iteration cap ends the
/// null-space phase, q is the last iterate that met the task tolerance (kOk, w not optimal).
/// Stagnation is detected only before the null-space phase: |e|∞ that stays above 0.999 times
/// its smallest value so far for 20 iterations (clik_solve() compares with the previous
/// iteration instead; the two agree while |e|∞ decreases, this one also catches an oscillation).
/// @return status kOk, kUnreachable (stagnation: the target is out of reach, or only reachable
/// outside the limits), kNoConvergence (iteration cap before |e|∞ met the tolerance, or a
/// non-finite error); iterations, |e|∞ at exit and σ_min(J) at exit.
/// @param[in,out] q size model.nq()
/// @note Real-time safe (bounded iterations, no allocation).
template <class S>
ClikResult solve_chain_ik(const ChainModel<S>& model, ChainIkData<S>& data, const Pose<S>& X_ref,
                          Eigen::Ref<Eigen::VectorXd> q, const ChainIkOptions& options) noexcept;

}  // namespace coop
