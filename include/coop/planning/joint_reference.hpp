#pragma once
/// @file
/// Joint references q̄(t), q̄̇(t) of N arms for a task in object space, planar or spatial (the k⁻¹
/// block of the paper's Fig. 2, docs/model.md §5.4). Per arm, the reference hand pose and twist
/// follow from the reference stick tip (object_task.hpp) and the stick:
///   X̄_i = X̄_is stick_i⁻¹,   V̄_i = (v̄_is + ω̄_is × (p̄_i − p̄_is), ω̄_is),
/// q̄_i(t) = solve_chain_ik(X̄_i(t)) warm-started from the last solution (from the seed at the
/// first call), and q̄̇_i = J_i# V̄_i (chain_inverse_velocity() without the null-space term: the
/// task-consistent joint rate, minimum-norm on a redundant arm).
///
/// When some arm is redundant (nq_i > kDim), the reference is planned once instead
/// (plan_object_joint_reference()): the closed-loop inverse kinematics, with the gradient
/// projection of the null-space objective if there is one [Liégeois 1977],
///   q̄̇_i = J_i# V̄_i + (I − J_i# J_i) k ∇w_i(q̄_i),
/// integrated from the seed over knots t_k = k h of the task (h ≤ 1 ms; each knot an Euler step
/// of q̄̇ corrected onto X̄_i(t_k) by the solver), then q̄(t), q̄̇(t) are the cubic Hermite
/// interpolant of (q̄_k, q̄̇_k): C¹ and a function of t alone, so the right-hand side carries no
/// solver noise. After the task the reference holds its last knot (docs/model.md §5.4).

#include <vector>

#include "coop/planning/chain_inverse_kinematics.hpp"
#include "coop/planning/object_task.hpp"
#include "coop/planning/reference_cache.hpp"

namespace coop {

template <class S>
struct ObjectJointReferenceModel {
  /// q̄_i at the start of the task, per arm: the warm start of the first solve (the branch of
  /// the inverse kinematics: elbow up or down, wrist flipped or not).
  std::vector<JointVector> seeds;
  ChainIkOptions ik;  ///< solver, damping, null-space objective, joint limits

  /// @throws std::invalid_argument unless there is one seed per arm of the right size, naming
  /// the arm.
  void validate(const SystemModelTpl<S>& model) const;
};

template <class S>
struct ObjectJointReferenceData {
  explicit ObjectJointReferenceData(const SystemModelTpl<S>& model);
  std::vector<ChainIkData<S>> arms;
  std::vector<Pose<S>> X_s_ref;             ///< X̄_is(t)
  std::vector<typename S::Motion> V_s_ref;  ///< v̄_is(t)
  StackedJointVector q_bar, dq_bar;         ///< written by compute_object_joint_reference()
  StackedJointVector q_warm;                ///< warm start (last solution)
  bool warm = false;
  ClikResult last;       ///< the last solve of the arm that did worst
  ReferenceCache cache;  ///< the last few (t, q̄, q̄̇, status)
  /// The planned reference (plan_object_joint_reference()): q̄ and q̄̇ at the knots t_k = k
  /// knot_step, one column per knot; empty when the reference is solved at every t.
  Eigen::MatrixXd knots_q, knots_dq;
  double knot_step = 0.0;
};

/// Most knots of a planned reference (20 s of task at 1 ms); a longer task spaces them wider.
inline constexpr int kMaxReferenceKnots = 20000;

/// Plans the reference at knots when some arm is redundant (nq_i > kDim); otherwise leaves
/// data as it is (solved at every t). Allocates.
/// @throws std::invalid_argument naming the time and status when a knot cannot be solved.
template <class S>
void plan_object_joint_reference(const SystemModelTpl<S>& model, const ObjectTask<S>& task,
                                 const ObjectJointReferenceModel<S>& reference,
                                 ObjectJointReferenceData<S>& data);

/// q̄(0) into data.q_bar, as the reference starts (planned or not), without planning the knots:
/// the arms' initial posture. Allocates.
/// @throws std::invalid_argument naming the status when the task cannot be inverted at t = 0.
template <class S>
void start_object_joint_reference(const SystemModelTpl<S>& model, const ObjectTask<S>& task,
                                  const ObjectJointReferenceModel<S>& reference,
                                  ObjectJointReferenceData<S>& data);

/// Writes data.q_bar, data.dq_bar for time t (the file comment); cached for the last
/// ReferenceCache::kSize distinct times. @return kOk, kDamped (a velocity inversion was damped), or
/// the failed status of an arm's solve or velocity inversion. @pre reference.validate(model),
/// task.validate(model.n_arms()). @note Real-time safe.
template <class S>
Status compute_object_joint_reference(const SystemModelTpl<S>& model, const ObjectTask<S>& task,
                                      const ObjectJointReferenceModel<S>& reference,
                                      ObjectJointReferenceData<S>& data, double t) noexcept;

}  // namespace coop
