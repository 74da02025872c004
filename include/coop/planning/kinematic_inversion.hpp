#pragma once
/// @file
/// Kinematic inversion: closed form for 3R planar arms, and damped-least-squares closed-loop
/// inverse kinematics (CLIK) on the two-arm cooperative task variables of Eqs. (10)–(14) for any
/// number of joints.

#include <limits>

#include "coop/cooperative/system_model.hpp"
#include "coop/cooperative/task_space.hpp"
#include "coop/core/status.hpp"
#include "coop/planning/reference_cache.hpp"
#include "coop/planning/task_reference.hpp"

namespace coop {

/// Closed-form inverse kinematics of a 3R planar arm for the tip pose x = (p, φ):
///   wrist w = p − ℓ_3 (cos φ, sin φ) − base,  c_2 = (|w|² − ℓ_1² − ℓ_2²) / (2 ℓ_1 ℓ_2),
///   q_2 = ±acos c_2 (sign = elbow),  q_1 = atan2(w_y, w_x) − θ_b − atan2(ℓ_2 sin q_2, ℓ_1 + ℓ_2
///   c_2), q_3 = φ − θ_b − q_1 − q_2.
/// q_1 is taken as the 2π-equivalent nearest to q_near(0) when q_near is given (continuity).
/// @return kOk, kUnreachable (|c_2| > 1: q left untouched), or kSingular (model is not a 3R arm
/// with straight links, straight_links()).
/// @note Real-time safe.
Status inverse_kinematics_3r(const ChainModel<Planar>& model, const Vector3& x_tip, Elbow elbow,
                             JointVector& q, const JointVector* q_near = nullptr);

/// CLIK seed from the elbow choice, for a planar arm of n ≥ 3 links: the closed form of the
/// virtual 3R arm (ℓ_1, ℓ_2 + … + ℓ_{n−1}, ℓ_n), i.e. q = (q_1, q_2, 0, …, 0, q_3) with the middle
/// links straight. For n = 3 this is inverse_kinematics_3r().
/// @return kOk, kUnreachable (the virtual arm cannot reach x_tip), kSingular (n < 3, or links
/// that are not straight).
/// @note Real-time safe.
Status elbow_seed(const ChainModel<Planar>& model, const Vector3& x_tip, Elbow elbow,
                  JointVector& q);

/// The elbow branch of a planar arm at q: kPositive when the elbow (joint 2) lies right of the
/// line from the base to the wrist (the last joint), seen along that line; for a 3R arm this is
/// the sign of q_2. @note Real-time safe.
Elbow elbow_branch(const ChainModel<Planar>& model, ChainData<Planar>& data,
                   const Eigen::Ref<const Eigen::VectorXd>& q);

/// Damping of the velocity inversion near singularities.
struct VelocityInversionOptions {
  double singular_threshold = 1e-3;  ///< ε: damping acts when σ_min(J) < ε
  double max_damping = 1e-2;         ///< λ_max, reached at σ_min = 0
};

/// Joint velocity for a tip twist by damped least squares with variable damping
///   q̇ = Jᵀ (J Jᵀ + λ² I)⁻¹ ẋ,   λ² = (1 − (σ_min/ε)²) λ_max² if σ_min < ε, else 0,
/// so that q̇ = J⁻¹ ẋ exactly (square J) or the minimum-norm solution (redundant arm) away from
/// singularities, and stays bounded near them.
/// @param[out] sigma_min if not null, σ_min(J)
/// @return kOk, kDamped (near a singularity), kSingular (no finite solution).
/// @note Real-time safe.
Status inverse_velocity(const ChainModel<Planar>& model, ChainData<Planar>& data,
                        const Eigen::Ref<const Eigen::VectorXd>& q, const Vector3& dx,
                        JointVector& dq, const VelocityInversionOptions& options = {},
                        double* sigma_min = nullptr);

struct ClikOptions {
  int max_iterations = 200;
  double tolerance = 1e-13;  ///< on |x̄ − x(q)|∞ (mixed units m and rad)
  double damping = 1e-6;     ///< λ of Δq = Jᵀ(J Jᵀ + λ² I)⁻¹ e
  double max_step = 0.5;     ///< bound on |Δq|∞ per iteration [rad]
};

struct ClikResult {
  Status status = Status::kNoConvergence;
  int iterations = 0;
  double error_norm = 0.0;          ///< |x̄ − x(q)|∞ at exit
  double min_singular_value = 0.0;  ///< σ_min of the task Jacobian at exit
};

/// Workspace of clik_solve(), built once (allocates).
struct ClikData {
  explicit ClikData(const SystemModel& model);
  SystemData system;
  TaskJacobian J;
  StackedJointVector dq;
};

/// Solves task_variables(x_1(q_1), x_2(q_2)) = x̄ by damped least squares (CLIK iteration):
///   q ← q + Jᵀ(J Jᵀ + λ² I)⁻¹ (x̄ − x(q)),
/// starting from q. A residual that stops decreasing above the tolerance is reported as
/// kUnreachable; running out of iterations as kNoConvergence.
/// @pre model.n_arms() == 2. @param[in,out] q stacked joints, size model.nq()
/// @note Real-time safe (bounded iterations, no allocation).
ClikResult clik_solve(const SystemModel& model, ClikData& data, const TaskVector& x_ref,
                      Eigen::Ref<Eigen::VectorXd> q, const ClikOptions& options = {});

/// Task-space velocity inversion q̇ = Jᵀ (J Jᵀ + λ² I)⁻¹ ẋ̄ at q, damped as inverse_velocity().
Status clik_velocity(const SystemModel& model, ClikData& data,
                     const Eigen::Ref<const Eigen::VectorXd>& q, const TaskVector& dx_ref,
                     Eigen::Ref<Eigen::VectorXd> dq, const VelocityInversionOptions& options = {},
                     double* sigma_min = nullptr);

/// Joint references q̄(t), q̄̇(t) for a task reference (the k⁻¹ block of Fig. 2).
struct JointReferenceModel {
  TaskReference task;
  std::vector<Elbow> elbows;  ///< one per arm, used by the closed form and to seed CLIK
  /// Optional CLIK seed q̄_i at t = 0, per arm (empty = seed from the elbow, elbow_seed()).
  std::vector<JointVector> seeds;
  ClikOptions clik;
  VelocityInversionOptions velocity;
};

struct JointReferenceData {
  explicit JointReferenceData(const SystemModel& model);
  ClikData clik;
  StackedJointVector q_bar, dq_bar;  ///< written by compute_joint_reference()
  StackedJointVector q_warm;         ///< CLIK warm start (last solution)
  bool warm = false;
  ClikResult last;       ///< diagnostics of the last CLIK solve
  ReferenceCache cache;  ///< the last few (t, q̄, q̄̇, status)
};

/// Writes the CLIK seed into data.q_bar: per arm ref.seeds[i] if given, else elbow_seed() for
/// the tip pose of the task reference x (zero where that fails: returns kUnreachable then).
/// kSingular unless the model has two arms (the task reference is two-arm).
Status seed_clik(const SystemModel& model, const JointReferenceModel& ref, JointReferenceData& data,
                 const TaskVector& x, const TaskVector& dx);

/// Writes data.q_bar, data.dq_bar for time t.
/// Closed form: per arm, tip pose from tip_poses_from_task() then inverse_kinematics_3r(), and
/// q̄̇_i = J_i⁻¹ ẋ̄_i (docs/model.md §5: exact derivative). CLIK: clik_solve() warm-started from
/// the last solution (seeded by seed_clik() at the first call), q̄̇ = J⁺ ẋ̄.
/// CLIK measures angle errors wrapped to (−π, π], so q̄ may differ from the closed form by a
/// multiple of 2π in a hand angle: the same pose, which the object and the schemes treat alike
/// (they wrap every angle difference).
/// Results are cached for the last ReferenceCache::kSize distinct times.
/// @note Real-time safe.
Status compute_joint_reference(const SystemModel& model, const JointReferenceModel& ref,
                               JointReferenceData& data, double t);

/// compute_joint_reference() without the cache.
Status compute_joint_reference_uncached(const SystemModel& model, const JointReferenceModel& ref,
                                        JointReferenceData& data, double t);

}  // namespace coop
