#include "coop/planning/kinematic_inversion.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/arm/planar_chain.hpp"
#include "damped_least_squares.hpp"

namespace coop {

namespace {

// 3R closed form for link lengths (ℓ_1, ℓ_2, ℓ_3); writes (q_1, q_2, q_3).
Status solve_3r(double l1, double l2, double l3, const Vector3& base, const Vector3& x_tip,
                Elbow elbow, double& q1, double& q2, double& q3) {
  const double theta_b = base.z();
  const double phi = x_tip.z();
  // Wrist position relative to the base: w = p − ℓ_3 (cos φ, sin φ) − base
  const Vector2 w = x_tip.head<2>() - l3 * Vector2(std::cos(phi), std::sin(phi)) - base.head<2>();
  // c_2 = (|w|² − ℓ_1² − ℓ_2²) / (2 ℓ_1 ℓ_2)
  const double c2 = (w.squaredNorm() - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  constexpr double kSlack = 1e-12;
  if (!std::isfinite(c2) || c2 > 1.0 + kSlack || c2 < -1.0 - kSlack) return Status::kUnreachable;
  const double c2c = std::clamp(c2, -1.0, 1.0);
  const double s2 = (elbow == Elbow::kPositive ? 1.0 : -1.0) * std::sqrt(1.0 - c2c * c2c);
  q2 = std::atan2(s2, c2c);
  q1 = std::atan2(w.y(), w.x()) - theta_b - std::atan2(l2 * s2, l1 + l2 * c2c);
  q3 = phi - theta_b - q1 - q2;
  return Status::kOk;
}

}  // namespace

Status inverse_kinematics_3r(const ChainModel<Planar>& model, const Vector3& x_tip, Elbow elbow,
                             JointVector& q, const JointVector* q_near) {
  if (model.nq() != 3) return Status::kSingular;
  const std::optional<StraightLinks> links = straight_links(model);
  if (!links) return Status::kSingular;
  double q1 = 0.0;
  double q2 = 0.0;
  double q3 = 0.0;
  const Status s = solve_3r(links->lengths[0], links->lengths[1], links->lengths[2], links->base,
                            x_tip, elbow, q1, q2, q3);
  if (!ok(s)) return s;
  if (q_near != nullptr) {
    const double shift = 2.0 * kPi * std::round(((*q_near)[0] - q1) / (2.0 * kPi));
    q1 += shift;
    q3 -= shift;
  }
  q.resize(3);
  q << q1, q2, q3;
  return Status::kOk;
}

Status elbow_seed(const ChainModel<Planar>& model, const Vector3& x_tip, Elbow elbow,
                  JointVector& q) {
  const int n = model.nq();
  if (n < 3) return Status::kSingular;
  const std::optional<StraightLinks> links = straight_links(model);
  if (!links) return Status::kSingular;
  // Virtual 3R arm: link 1, the middle links 2 … n−1 straight, link n.
  double l_middle = 0.0;
  for (int k = 1; k + 1 < n; ++k) l_middle += links->lengths[k];
  double q1 = 0.0;
  double q2 = 0.0;
  double q3 = 0.0;
  const Status s = solve_3r(links->lengths[0], l_middle, links->lengths[n - 1], links->base, x_tip,
                            elbow, q1, q2, q3);
  if (!ok(s)) return s;
  q.setZero(n);
  q[0] = q1;
  q[1] = q2;
  q[n - 1] = q3;
  return Status::kOk;
}

Elbow elbow_branch(const ChainModel<Planar>& model, ChainData<Planar>& data,
                   const Eigen::Ref<const Eigen::VectorXd>& q) {
  forward_kinematics(model, data, q);
  const int n = model.nq();
  // Joint k's origin o_{k−1} is data.X_W[k].p; the tip is data.X_W_tip.p.
  const auto origin = [&](int j) -> Vector2 {
    return j < n ? Vector2(data.X_W[static_cast<std::size_t>(j + 1)].p) : Vector2(data.X_W_tip.p);
  };
  const Vector2 o_0 = origin(0);
  // Elbow o_1 (joint 2) against the base-to-wrist line o_0 → o_{n−1}
  const Vector2 elbow = origin(std::min(1, n)) - o_0;
  const Vector2 wrist = origin(std::max(n - 1, 0)) - o_0;
  return cross2(wrist, elbow) < 0.0 ? Elbow::kPositive : Elbow::kNegative;
}

namespace {

// q̇ = Jᵀ (J Jᵀ + λ² I)⁻¹ ẋ with variable damping (damped_least_squares.hpp).
// Returns kOk (undamped, exact), kDamped, or kSingular (not finite).
template <int Rows, typename Jacobian, typename Out>
Status damped_inverse(const Jacobian& J, const Eigen::Matrix<double, Rows, 1>& dx,
                      const VelocityInversionOptions& opt, Out&& dq, double* sigma_min) {
  detail::DampedNormalMatrix<Rows> normal;
  const Status status = normal.compute(J, opt, sigma_min);
  const Eigen::LDLT<typename detail::DampedNormalMatrix<Rows>::Square>& ldlt = normal.ldlt;
  dq.noalias() = J.transpose() * ldlt.solve(dx);
  if (ldlt.info() != Eigen::Success || !dq.allFinite()) return Status::kSingular;
  return status;
}

}  // namespace

Status inverse_velocity(const ChainModel<Planar>& model, ChainData<Planar>& data,
                        const Eigen::Ref<const Eigen::VectorXd>& q, const Vector3& dx,
                        JointVector& dq, const VelocityInversionOptions& options,
                        double* sigma_min) {
  forward_kinematics(model, data, q);
  const PlanarJacobian& J = compute_tip_jacobian(model, data);
  dq.resize(model.nq());
  return damped_inverse<3>(J, dx, options, dq, sigma_min);
}

ClikData::ClikData(const SystemModel& model) : system(model) {
  J.setZero(6, model.nq());
  dq.setZero(model.nq());
}

namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;

// x(q) and J(q) of the task variables for the stacked q.
TaskVector task_kinematics(const SystemModel& model, ClikData& data,
                           const Eigen::Ref<const Eigen::VectorXd>& q) {
  SystemData& d = data.system;
  compute_tip_kinematics(model, d, q);
  const PlanarJacobian& J_1 = compute_tip_jacobian(model.arms[0], d.arms[0]);
  const PlanarJacobian& J_2 = compute_tip_jacobian(model.arms[1], d.arms[1]);
  task_jacobian(d.x_tip[0], d.x_tip[1], J_1, J_2, data.J);
  return task_variables(d.x_tip[0], d.x_tip[1]);
}

double min_singular_value(const TaskJacobian& J) {
  const Matrix6 JJt = J * J.transpose();
  const Eigen::SelfAdjointEigenSolver<Matrix6> eig(JJt, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, eig.eigenvalues()[0]));
}

}  // namespace

ClikResult clik_solve(const SystemModel& model, ClikData& data, const TaskVector& x_ref,
                      Eigen::Ref<Eigen::VectorXd> q, const ClikOptions& options) {
  ClikResult result;
  if (model.n_arms() != 2) {
    result.status = Status::kSingular;
    return result;
  }
  double previous_error = std::numeric_limits<double>::infinity();
  int stalled = 0;
  for (int it = 0; it <= options.max_iterations; ++it) {
    const TaskVector x = task_kinematics(model, data, q);
    const TaskVector e = task_error(x_ref, x);
    result.iterations = it;
    result.error_norm = e.cwiseAbs().maxCoeff();
    if (!std::isfinite(result.error_norm)) {
      result.status = Status::kNoConvergence;
      break;
    }
    if (result.error_norm <= options.tolerance) {
      result.status = Status::kOk;
      break;
    }
    // Stagnation above tolerance: the target is not reachable (least-squares minimum).
    stalled = result.error_norm > 0.999 * previous_error ? stalled + 1 : 0;
    if (stalled >= 20) {
      result.status = Status::kUnreachable;
      break;
    }
    previous_error = result.error_norm;
    if (it == options.max_iterations) {
      result.status = Status::kNoConvergence;
      break;
    }
    // Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ e
    Matrix6 A = data.J * data.J.transpose();
    A.diagonal().array() += options.damping * options.damping;
    const Eigen::LLT<Matrix6> llt(A);
    data.dq.noalias() = data.J.transpose() * llt.solve(e);
    const double step = data.dq.cwiseAbs().maxCoeff();
    if (step > options.max_step) data.dq *= options.max_step / step;
    q += data.dq;
  }
  result.min_singular_value = min_singular_value(data.J);
  return result;
}

Status clik_velocity(const SystemModel& model, ClikData& data,
                     const Eigen::Ref<const Eigen::VectorXd>& q, const TaskVector& dx_ref,
                     Eigen::Ref<Eigen::VectorXd> dq, const VelocityInversionOptions& options,
                     double* sigma_min) {
  if (model.n_arms() != 2) return Status::kSingular;
  task_kinematics(model, data, q);
  // q̇ = Jᵀ (J Jᵀ + λ² I)⁻¹ ẋ̄, undamped away from singularities
  return damped_inverse<6>(data.J, dx_ref, options, dq, sigma_min);
}

JointReferenceData::JointReferenceData(const SystemModel& model)
    : clik(model),
      q_bar(StackedJointVector::Zero(model.nq())),
      dq_bar(StackedJointVector::Zero(model.nq())),
      q_warm(StackedJointVector::Zero(model.nq())),
      cache(model.nq()) {}

namespace {

// Closed form, arm by arm. q_near (optional) keeps q_1 continuous.
Status closed_form_reference(const SystemModel& model, const JointReferenceModel& ref,
                             JointReferenceData& data, const TaskVector& x, const TaskVector& dx,
                             const StackedJointVector* q_near) {
  Status status = Status::kOk;
  Vector3 x_tip[2];
  Vector3 dx_tip[2];
  tip_poses_from_task(x, dx, x_tip[0], dx_tip[0], x_tip[1], dx_tip[1]);
  int offset = 0;
  for (int i = 0; i < 2; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const ChainModel<Planar>& arm = model.arms[iu];
    JointVector q_i(arm.nq());
    JointVector near_i;
    if (q_near != nullptr) near_i = q_near->segment(offset, arm.nq());
    Status s = inverse_kinematics_3r(arm, x_tip[i], ref.elbows[iu], q_i,
                                     q_near != nullptr ? &near_i : nullptr);
    if (!ok(s)) return s;
    JointVector dq_i(arm.nq());
    const Status sv =
        inverse_velocity(arm, data.clik.system.arms[iu], q_i, dx_tip[i], dq_i, ref.velocity);
    if (!ok(sv)) return sv;
    if (sv == Status::kDamped) status = Status::kDamped;
    data.q_bar.segment(offset, arm.nq()) = q_i;
    data.dq_bar.segment(offset, arm.nq()) = dq_i;
    offset += arm.nq();
  }
  return status;
}

}  // namespace

Status seed_clik(const SystemModel& model, const JointReferenceModel& ref, JointReferenceData& data,
                 const TaskVector& x, const TaskVector& dx) {
  if (model.n_arms() != 2) return Status::kSingular;  // the task of Eqs. (10)–(14) is two-arm
  Vector3 x_tip[2];
  Vector3 dx_tip[2];
  tip_poses_from_task(x, dx, x_tip[0], dx_tip[0], x_tip[1], dx_tip[1]);
  Status status = Status::kOk;
  int offset = 0;
  for (int i = 0; i < model.n_arms(); ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const ChainModel<Planar>& arm = model.arms[iu];
    const int n = arm.nq();
    JointVector q_i(n);
    if (iu < ref.seeds.size() && ref.seeds[iu].size() == n) {
      q_i = ref.seeds[iu];
    } else {
      const Elbow elbow = iu < ref.elbows.size() ? ref.elbows[iu] : Elbow::kPositive;
      if (!ok(elbow_seed(arm, x_tip[i], elbow, q_i))) {
        q_i.setZero(n);
        status = Status::kUnreachable;
      }
    }
    data.q_bar.segment(offset, n) = q_i;
    offset += n;
  }
  return status;
}

Status compute_joint_reference(const SystemModel& model, const JointReferenceModel& ref,
                               JointReferenceData& data, double t) {
  if (const ReferenceCache::Entry* e = data.cache.find(t)) {
    data.q_bar = e->q_bar;
    data.dq_bar = e->dq_bar;
    return e->status;
  }
  const Status status = compute_joint_reference_uncached(model, ref, data, t);
  data.cache.store(t, data.q_bar, data.dq_bar, status);
  return status;
}

Status compute_joint_reference_uncached(const SystemModel& model, const JointReferenceModel& ref,
                                        JointReferenceData& data, double t) {
  if (model.n_arms() != 2) return Status::kSingular;
  TaskVector x;
  TaskVector dx;
  evaluate_task_reference(ref.task, t, x, dx);
  if (ref.task.inversion == InversionMethod::kClosedForm) {
    return closed_form_reference(model, ref, data, x, dx, nullptr);
  }
  if (!data.warm) {
    seed_clik(model, ref, data, x, dx);
    data.q_warm = data.q_bar;
  }
  data.q_bar = data.q_warm;
  data.last = clik_solve(model, data.clik, x, data.q_bar, ref.clik);
  if (!ok(data.last.status)) return data.last.status;
  data.q_warm = data.q_bar;
  data.warm = true;
  return clik_velocity(model, data.clik, data.q_bar, dx, data.dq_bar, ref.velocity);
}

}  // namespace coop
