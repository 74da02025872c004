#include "coop/planning/chain_inverse_kinematics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "damped_least_squares.hpp"

namespace coop {

namespace {

constexpr double kGradientStep = 1e-6;  // h of the central differences of w (docs/model.md §5.3)
constexpr double kLimitSlack = 1e-9;    // a joint this close to a limit is at it [rad or m]
constexpr double kLimitApproach = 0.5;  // a step covers at most this fraction of the room left

bool finite_range(const JointLimits& l) {
  return std::isfinite(l.lower) && std::isfinite(l.upper) && l.upper > l.lower;
}

// w = √det(J Jᵀ) (docs/model.md §5.3, manipulability)
template <class Jacobian>
double manipulability(const Jacobian& J) {
  using Square = Eigen::Matrix<double, Jacobian::RowsAtCompileTime, Jacobian::RowsAtCompileTime>;
  const Square A = J * J.transpose();
  const Eigen::LDLT<Square> ldlt(A);
  return std::sqrt(std::max(0.0, ldlt.vectorD().prod()));
}

// w = −(1/2n) Σ ((q_i − q̄_i)/(q_max,i − q_min,i))² over the joints with finite limits
template <class S>
double joint_centring(const ChainModel<S>& model, const Eigen::Ref<const Eigen::VectorXd>& q) {
  const int n = model.nq();
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const JointLimits& l = model.joints[static_cast<std::size_t>(i)].limits;
    if (!finite_range(l)) continue;
    const double r = (q[i] - 0.5 * (l.lower + l.upper)) / (l.upper - l.lower);
    sum += r * r;
  }
  return -sum / (2.0 * n);
}

template <class S>
void clamp_to_limits(const ChainModel<S>& model, Eigen::Ref<Eigen::VectorXd> q) {
  for (int i = 0; i < model.nq(); ++i) {
    const JointLimits& l = model.joints[static_cast<std::size_t>(i)].limits;
    if (std::isfinite(l.lower)) q[i] = std::max(q[i], l.lower);
    if (std::isfinite(l.upper)) q[i] = std::min(q[i], l.upper);
  }
}

template <class Jacobian>
double smallest_singular_value(const Jacobian& J) {
  using Square = Eigen::Matrix<double, Jacobian::RowsAtCompileTime, Jacobian::RowsAtCompileTime>;
  const Square A = J * J.transpose();
  const Eigen::SelfAdjointEigenSolver<Square> eig(A, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, eig.eigenvalues()[0]));
}

// q̇ = (JᵀJ + λ² I)⁻¹ Jᵀ V with the variable damping of Eq. (V) on the nq × nq normal matrix.
template <class Jacobian, class Motion>
Status joint_space_inverse(const Jacobian& J, const Motion& V, const VelocityInversionOptions& opt,
                           Eigen::Ref<Eigen::VectorXd> dq, double* sigma_min) noexcept {
  JointMatrix A = J.transpose() * J;
  const Eigen::SelfAdjointEigenSolver<JointMatrix> eig(A, Eigen::EigenvaluesOnly);
  const double sigma = std::sqrt(std::max(0.0, eig.eigenvalues()[0]));
  if (sigma_min != nullptr) *sigma_min = sigma;
  Status status = Status::kOk;
  if (sigma < opt.singular_threshold) {
    const double r = sigma / opt.singular_threshold;
    A.diagonal().array() += (1.0 - r * r) * opt.max_damping * opt.max_damping;
    status = Status::kDamped;
  }
  const Eigen::LDLT<JointMatrix> ldlt(A);
  const JointVector JtV = J.transpose() * V;
  dq = ldlt.solve(JtV);
  if (ldlt.info() != Eigen::Success || !dq.allFinite()) return Status::kSingular;
  return status;
}

bool uses_null_space(const ChainIkOptions& options, int nq, int task_dim) {
  return options.objective != NullSpaceObjective::kNone && nq > task_dim;
}

}  // namespace

template <class S>
ChainIkData<S>::ChainIkData(const ChainModel<S>& model) : chain(model), probe(model) {
  const int n = model.nq();
  J_active.setZero(S::kDim, n);
  q_probe.setZero(n);
  gradient.setZero(n);
  z.setZero(n);
  dq.setZero(n);
  null_step.setZero(n);
  active.setOnes(n);
  q_converged.setZero(n);
}

template <class S>
double null_space_objective(const ChainModel<S>& model, ChainIkData<S>& data,
                            const Eigen::Ref<const Eigen::VectorXd>& q,
                            NullSpaceObjective objective) noexcept {
  forward_kinematics(model, data.chain, q);
  compute_tip_jacobian(model, data.chain);
  switch (objective) {
    case NullSpaceObjective::kNone: return 0.0;
    case NullSpaceObjective::kManipulability: return manipulability(data.chain.J);
    case NullSpaceObjective::kJointCentring: return joint_centring(model, q);
  }
  return 0.0;
}

template <class S>
const JointVector& null_space_objective_gradient(const ChainModel<S>& model, ChainIkData<S>& data,
                                                 const Eigen::Ref<const Eigen::VectorXd>& q,
                                                 NullSpaceObjective objective) noexcept {
  const int n = model.nq();
  data.gradient.setZero(n);
  if (objective == NullSpaceObjective::kManipulability) {
    data.q_probe = q;
    for (int i = 0; i < n; ++i) {
      // ∂w/∂q_i ≈ (w(q + h e_i) − w(q − h e_i)) / 2h
      data.q_probe[i] = q[i] + kGradientStep;
      forward_kinematics(model, data.probe, data.q_probe);
      const double w_plus = manipulability(compute_tip_jacobian(model, data.probe));
      data.q_probe[i] = q[i] - kGradientStep;
      forward_kinematics(model, data.probe, data.q_probe);
      const double w_minus = manipulability(compute_tip_jacobian(model, data.probe));
      data.q_probe[i] = q[i];
      data.gradient[i] = (w_plus - w_minus) / (2.0 * kGradientStep);
    }
  } else if (objective == NullSpaceObjective::kJointCentring) {
    for (int i = 0; i < n; ++i) {
      const JointLimits& l = model.joints[static_cast<std::size_t>(i)].limits;
      if (!finite_range(l)) continue;
      // ∂w/∂q_i = −(q_i − q̄_i) / (n (q_max,i − q_min,i)²)
      const double range = l.upper - l.lower;
      data.gradient[i] = -(q[i] - 0.5 * (l.lower + l.upper)) / (n * range * range);
    }
  }
  return data.gradient;
}

template <class S>
Status chain_inverse_velocity(const ChainModel<S>& model, ChainIkData<S>& data,
                              const Eigen::Ref<const Eigen::VectorXd>& q,
                              const typename S::Motion& V_tip, Eigen::Ref<Eigen::VectorXd> dq,
                              const ChainIkOptions& options, double* sigma_min) noexcept {
  using Square = Eigen::Matrix<double, S::kDim, S::kDim>;
  using Motion = typename S::Motion;
  constexpr int kRows = S::kDim;
  const VelocityInversionOptions& opt = options.velocity;
  forward_kinematics(model, data.chain, q);
  const typename ChainIkData<S>::Jacobian& J = compute_tip_jacobian(model, data.chain);
  if (model.nq() < kRows) {
    // Fewer joints than task dimensions (a planar arm in space): the same damped least squares
    // in its joint-space form q̇ = (JᵀJ + λ² I)⁻¹ Jᵀ V (= Jᵀ (J Jᵀ + λ² I)⁻¹ V), σ_min the
    // smallest of the nq singular values of J; no null space.
    return joint_space_inverse(J, V_tip, opt, dq, sigma_min);
  }
  // docs/model.md §5.3, Eq. (V): q̇ = Jᵀ (J Jᵀ + λ² I)⁻¹ V + (I − J# J) k ∇w,
  // λ² = (1 − (σ_min/ε)²) λ_max² if σ_min < ε, else 0 [Chiaverini 1997]
  detail::DampedNormalMatrix<kRows> normal;
  const Status status = normal.compute(J, opt, sigma_min);
  const Eigen::LDLT<Square>& ldlt = normal.ldlt;
  dq.noalias() = J.transpose() * ldlt.solve(V_tip);
  if (uses_null_space(options, model.nq(), kRows)) {
    // (I − J# J) z = z − Jᵀ (J Jᵀ + λ² I)⁻¹ J z,  z = k ∇w
    data.z =
        options.objective_gain * null_space_objective_gradient(model, data, q, options.objective);
    const Motion Jz = J * data.z;
    const Motion y = ldlt.solve(Jz);
    dq += data.z;
    dq.noalias() -= J.transpose() * y;
  }
  if (ldlt.info() != Eigen::Success || !dq.allFinite()) return Status::kSingular;
  return status;
}

namespace {

// Δq = J_a# e + (I − J_a# J_a) z, J_a = J with the held joints' columns zeroed, z = α ∇w on the
// free joints (docs/model.md §5.3, Eqs. (S) and (L)). Writes data.dq, data.null_step,
// data.active, data.J_active.
template <class S>
void chain_ik_step(const ChainModel<S>& model, ChainIkData<S>& data,
                   const Eigen::Ref<const Eigen::VectorXd>& q, const typename S::Motion& e,
                   bool null_space, const ChainIkOptions& options) {
  using Square = Eigen::Matrix<double, S::kDim, S::kDim>;
  using Motion = typename S::Motion;
  const int n = model.nq();
  data.active.setOnes(n);
  for (int pass = 0; pass <= n; ++pass) {
    data.J_active = data.chain.J;
    for (int i = 0; i < n; ++i) {
      if (data.active[i] == 0.0) data.J_active.col(i).setZero();
    }
    if (n < S::kDim) {
      // Fewer joints than task dimensions: J_a# e in its joint-space form (J_aᵀJ_a + λ² I)⁻¹ J_aᵀ e
      JointMatrix B = data.J_active.transpose() * data.J_active;
      B.diagonal().array() += options.damping * options.damping;
      const Eigen::LLT<JointMatrix> llt_q(B);
      const JointVector Jte = data.J_active.transpose() * e;
      data.dq = llt_q.solve(Jte);
      data.null_step.setZero(n);
    } else {
      Square A = data.J_active * data.J_active.transpose();
      A.diagonal().array() += options.damping * options.damping;
      const Eigen::LLT<Square> llt(A);
      const Motion y = llt.solve(e);
      // J_a# e
      data.dq.noalias() = data.J_active.transpose() * y;
      if (null_space) {
        // (I − J_a# J_a) z
        data.z = options.objective_gain * data.gradient.cwiseProduct(data.active);
        const Motion Jz = data.J_active * data.z;
        const Motion u = llt.solve(Jz);
        data.null_step = data.z;
        data.null_step.noalias() -= data.J_active.transpose() * u;
        data.dq += data.null_step;
      } else {
        data.null_step.setZero(n);
      }
    }
    if (!options.respect_limits) return;
    // Eq. (L): hold a joint at a limit whose step leaves [lower, upper]
    bool held = false;
    for (int i = 0; i < n; ++i) {
      if (data.active[i] == 0.0) continue;
      const JointLimits& l = model.joints[static_cast<std::size_t>(i)].limits;
      if ((q[i] >= l.upper - kLimitSlack && data.dq[i] > 0.0) ||
          (q[i] <= l.lower + kLimitSlack && data.dq[i] < 0.0)) {
        data.active[i] = 0.0;
        held = true;
      }
    }
    if (!held) return;
  }
}

}  // namespace

template <class S>
ClikResult solve_chain_ik(const ChainModel<S>& model, ChainIkData<S>& data, const Pose<S>& X_ref,
                          Eigen::Ref<Eigen::VectorXd> q, const ChainIkOptions& options) noexcept {
  using Motion = typename S::Motion;
  ClikResult result;
  const bool null_space = uses_null_space(options, model.nq(), S::kDim);
  if (options.respect_limits) clamp_to_limits(model, q);
  double best_error = std::numeric_limits<double>::infinity();
  int stalled = 0;
  bool null_phase = false;  // the task has met the tolerance once: the null-space term is on
  bool restore = false;     // at the cap: back to the last iterate that met the tolerance
  double converged_error = 0.0;
  for (int it = 0; it <= options.max_iterations; ++it) {
    forward_kinematics(model, data.chain, q);
    compute_tip_jacobian(model, data.chain);
    // docs/model.md §5.3, Eq. (E): e = (p_ref − p, log(R_ref Rᵀ))
    const Motion e = pose_difference<S>(data.chain.X_W_tip, X_ref);
    result.iterations = it;
    result.error_norm = e.cwiseAbs().maxCoeff();
    if (!std::isfinite(result.error_norm)) {
      result.status = Status::kNoConvergence;
      break;
    }
    const bool task_converged = result.error_norm <= options.tolerance;
    if (task_converged) {
      if (!null_space) {
        result.status = Status::kOk;
        break;
      }
      null_phase = true;
      data.q_converged = q;
      converged_error = result.error_norm;
    }
    if (!null_phase) {
      // Stagnation above the tolerance: the least-squares minimum of an unreachable target.
      stalled = result.error_norm > 0.999 * best_error ? stalled + 1 : 0;
      if (stalled >= 20) {
        result.status = Status::kUnreachable;
        break;
      }
      best_error = std::min(best_error, result.error_norm);
    } else if (task_converged) {
      null_space_objective_gradient(model, data, q, options.objective);
    }
    chain_ik_step(model, data, q, e, null_phase && task_converged, options);
    // Eq. (C): |e|∞ ≤ tolerance and |α P ∇w|∞ ≤ null_space_tolerance
    if (task_converged && data.null_step.cwiseAbs().maxCoeff() <= options.null_space_tolerance) {
      result.status = Status::kOk;
      break;
    }
    if (it == options.max_iterations) {
      result.status = null_phase ? Status::kOk : Status::kNoConvergence;
      restore = null_phase && !task_converged;
      break;
    }
    // Eq. (S): Δq ← s Δq,  s = min(1, max_step / |Δq|∞, ½ r_i / |Δq_i|) over the free joints
    // moving toward a limit at a distance r_i (Eq. (L))
    const double step = data.dq.cwiseAbs().maxCoeff();
    double scale = step > options.max_step ? options.max_step / step : 1.0;
    if (options.respect_limits) {
      for (int i = 0; i < model.nq(); ++i) {
        const JointLimits& l = model.joints[static_cast<std::size_t>(i)].limits;
        const double room = data.dq[i] > 0.0 ? l.upper - q[i] : q[i] - l.lower;
        const double move = std::abs(data.dq[i]) * scale;
        if (move > kLimitApproach * room) scale *= kLimitApproach * room / move;
      }
    }
    data.dq *= scale;
    q += data.dq;
    if (options.respect_limits) clamp_to_limits(model, q);
  }
  if (restore) {
    q = data.q_converged;
    result.error_norm = converged_error;
    forward_kinematics(model, data.chain, q);
    compute_tip_jacobian(model, data.chain);
  }
  result.min_singular_value = smallest_singular_value(data.chain.J);
  return result;
}

#define COOP_INSTANTIATE_CHAIN_IK(S)                                                           \
  template struct ChainIkData<S>;                                                              \
  template double null_space_objective<S>(const ChainModel<S>&, ChainIkData<S>&,               \
                                          const Eigen::Ref<const Eigen::VectorXd>&,            \
                                          NullSpaceObjective) noexcept;                        \
  template const JointVector& null_space_objective_gradient<S>(                                \
      const ChainModel<S>&, ChainIkData<S>&, const Eigen::Ref<const Eigen::VectorXd>&,         \
      NullSpaceObjective) noexcept;                                                            \
  template Status chain_inverse_velocity<S>(                                                   \
      const ChainModel<S>&, ChainIkData<S>&, const Eigen::Ref<const Eigen::VectorXd>&,         \
      const S::Motion&, Eigen::Ref<Eigen::VectorXd>, const ChainIkOptions&, double*) noexcept; \
  template ClikResult solve_chain_ik<S>(const ChainModel<S>&, ChainIkData<S>&, const Pose<S>&, \
                                        Eigen::Ref<Eigen::VectorXd>,                           \
                                        const ChainIkOptions&) noexcept;

COOP_INSTANTIATE_CHAIN_IK(Planar)
COOP_INSTANTIATE_CHAIN_IK(Spatial)

#undef COOP_INSTANTIATE_CHAIN_IK

}  // namespace coop
