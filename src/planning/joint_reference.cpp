#include "coop/planning/joint_reference.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "coop/spatial/motion.hpp"

namespace coop {

template <class S>
void ObjectJointReferenceModel<S>::validate(const SystemModelTpl<S>& model) const {
  if (static_cast<int>(seeds.size()) != model.n_arms()) {
    throw std::invalid_argument(fmt::format(
        "joint reference: {} seed postures for {} arms; give one per arm (the start of the "
        "inverse kinematics)",
        seeds.size(), model.n_arms()));
  }
  for (int i = 0; i < model.n_arms(); ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const int n = model.arms[iu].nq();
    if (seeds[iu].size() != n || !seeds[iu].allFinite()) {
      throw std::invalid_argument(fmt::format(
          "joint reference: arm {} ({}): the seed posture needs {} finite values, got {}", i + 1,
          model.arms[iu].name, n, seeds[iu].size()));
    }
  }
}

template <class S>
ObjectJointReferenceData<S>::ObjectJointReferenceData(const SystemModelTpl<S>& model)
    : X_s_ref(static_cast<std::size_t>(model.n_arms()), Pose<S>::identity()),
      V_s_ref(static_cast<std::size_t>(model.n_arms()), S::Motion::Zero()),
      q_bar(StackedJointVector::Zero(model.nq())),
      dq_bar(StackedJointVector::Zero(model.nq())),
      q_warm(StackedJointVector::Zero(model.nq())),
      cache(model.nq()) {
  arms.reserve(model.arms.size());
  for (const ChainModel<S>& arm : model.arms) arms.emplace_back(arm);
}

namespace {

/// Arm i's hand reference from its stick tip's (data.X_s_ref, data.V_s_ref):
/// X̄_i = X̄_is stick_i⁻¹, V̄_i = v̄_is shifted to p̄_i.
template <class S>
std::pair<Pose<S>, typename S::Motion> hand_reference(const SystemModelTpl<S>& model,
                                                      const ObjectJointReferenceData<S>& data,
                                                      std::size_t i) noexcept {
  const Pose<S> X_i = data.X_s_ref[i] * model.sticks[i].inverse();
  return {X_i, shift_twist<S>(data.V_s_ref[i], X_i.p - data.X_s_ref[i].p)};
}

template <class S>
Status solve(const SystemModelTpl<S>& model, const ObjectTask<S>& task,
             const ObjectJointReferenceModel<S>& reference, ObjectJointReferenceData<S>& data,
             double t) noexcept {
  if (!data.warm) {
    for (int i = 0; i < model.n_arms(); ++i) {
      data.q_warm.segment(model.joint_offset(i), model.arms[static_cast<std::size_t>(i)].nq()) =
          reference.seeds[static_cast<std::size_t>(i)];
    }
  }
  stick_tip_references<S>(task, t, data.X_s_ref, data.V_s_ref);
  Status status = Status::kOk;
  data.last = ClikResult{Status::kOk, 0, 0.0, 0.0};
  data.q_bar = data.q_warm;
  for (int i = 0; i < model.n_arms(); ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const ChainModel<S>& arm = model.arms[iu];
    const int offset = model.joint_offset(i);
    const int n = arm.nq();
    const auto [X_i, V_i] = hand_reference(model, data, iu);
    const ClikResult r =
        solve_chain_ik(arm, data.arms[iu], X_i, data.q_bar.segment(offset, n), reference.ik);
    if (r.error_norm >= data.last.error_norm) data.last = r;
    if (!ok(r.status)) {
      data.last = r;
      return r.status;
    }
    // q̄̇_i = J_i# V̄_i, the task-consistent rate
    ChainIkOptions velocity = reference.ik;
    velocity.objective = NullSpaceObjective::kNone;
    const Status sv = chain_inverse_velocity(arm, data.arms[iu], data.q_bar.segment(offset, n), V_i,
                                             data.dq_bar.segment(offset, n), velocity);
    if (!ok(sv)) return sv;
    if (sv == Status::kDamped) status = Status::kDamped;
  }
  data.q_warm = data.q_bar;
  data.warm = true;
  return status;
}

/// Cubic Hermite interpolation of the planned knots at t (held outside [0, T]).
template <class S>
void interpolate_knots(ObjectJointReferenceData<S>& data, double t) noexcept {
  const Eigen::Index last = data.knots_q.cols() - 1;
  const double T = static_cast<double>(last) * data.knot_step;
  if (last == 0 || !(t > 0.0) || t >= T) {
    data.q_bar = data.knots_q.col(t >= T ? last : 0);
    data.dq_bar.setZero();
    return;
  }
  const double h = data.knot_step;
  const auto k = std::min<Eigen::Index>(static_cast<Eigen::Index>(t / h), last - 1);
  const double s = t / h - static_cast<double>(k);
  const double s2 = s * s;
  const double s3 = s2 * s;
  // q(s) = h00 q_k + h10 h q̇_k + h01 q_k+1 + h11 h q̇_k+1, and its derivative in t.
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2,
               h11 = s3 - s2;
  const double d00 = (6 * s2 - 6 * s) / h, d10 = 3 * s2 - 4 * s + 1, d01 = -d00,
               d11 = 3 * s2 - 2 * s;
  data.q_bar = h00 * data.knots_q.col(k) + (h10 * h) * data.knots_dq.col(k) +
               h01 * data.knots_q.col(k + 1) + (h11 * h) * data.knots_dq.col(k + 1);
  data.dq_bar = d00 * data.knots_q.col(k) + d10 * data.knots_dq.col(k) +
                d01 * data.knots_q.col(k + 1) + d11 * data.knots_dq.col(k + 1);
}

template <class S>
bool has_redundant_arm(const SystemModelTpl<S>& model) {
  bool redundant = false;
  for (const ChainModel<S>& arm : model.arms) redundant = redundant || arm.nq() > S::kDim;
  return redundant;
}

// q̄(0) of a planned reference: the objective's optimum on the self-motion manifold of X̄(0)
// nearest the seed (the solver's ascent, repeated while it runs out of iterations before it
// converges), so that the reference starts at rest there; without an objective, the solution
// from the seed.
template <class S>
void start_planned(const SystemModelTpl<S>& model, const ObjectTask<S>& task,
                   const ObjectJointReferenceModel<S>& reference,
                   ObjectJointReferenceData<S>& data) {
  data.warm = false;
  constexpr int kMaxStartSolves = 100;
  for (int repeat = 0; repeat < kMaxStartSolves; ++repeat) {
    const StackedJointVector before = data.q_warm;
    const Status status = solve(model, task, reference, data, 0.0);
    if (!ok(status)) {
      throw std::invalid_argument(fmt::format(
          "joint reference: the task cannot be inverted at t = 0 s: {}", to_string(status)));
    }
    if (repeat > 0 && (data.q_bar - before).cwiseAbs().maxCoeff() <= 1e-12) break;
  }
}

}  // namespace

template <class S>
void start_object_joint_reference(const SystemModelTpl<S>& model, const ObjectTask<S>& task,
                                  const ObjectJointReferenceModel<S>& reference,
                                  ObjectJointReferenceData<S>& data) {
  if (has_redundant_arm(model)) {
    start_planned(model, task, reference, data);
    data.warm = false;
    return;
  }
  const Status status = compute_object_joint_reference(model, task, reference, data, 0.0);
  if (!ok(status)) {
    throw std::invalid_argument(fmt::format(
        "joint reference: the task cannot be inverted at t = 0 s: {}", to_string(status)));
  }
}

template <class S>
void plan_object_joint_reference(const SystemModelTpl<S>& model, const ObjectTask<S>& task,
                                 const ObjectJointReferenceModel<S>& reference,
                                 ObjectJointReferenceData<S>& data) {
  data.knots_q.resize(0, 0);
  data.knots_dq.resize(0, 0);
  if (!has_redundant_arm(model)) return;
  const double T = std::max(task.trajectory.duration(), 0.0);
  constexpr double kKnotStep = 1e-3;
  const int K = T > 0.0 ? std::min(kMaxReferenceKnots - 1,
                                   std::max(1, static_cast<int>(std::ceil(T / kKnotStep))))
                        : 0;
  const double h = K > 0 ? T / K : 0.0;
  // The knots solve the task alone; the objective enters through the rates.
  ObjectJointReferenceModel<S> task_only = reference;
  task_only.ik.objective = NullSpaceObjective::kNone;
  Eigen::MatrixXd q(model.nq(), K + 1);
  Eigen::MatrixXd dq(model.nq(), K + 1);
  start_planned(model, task, reference, data);
  for (int k = 0; k <= K; ++k) {
    const double t = h * k;
    Status status = solve(model, task, task_only, data, t);
    for (int i = 0; i < model.n_arms() && ok(status); ++i) {
      const auto iu = static_cast<std::size_t>(i);
      const int offset = model.joint_offset(i);
      const int n = model.arms[iu].nq();
      // Eq. (V) with the null-space term: q̄̇_i = J_i# V̄_i + (I − J_i# J_i) k ∇w_i.
      const typename S::Motion V_i = hand_reference(model, data, iu).second;
      status = chain_inverse_velocity(model.arms[iu], data.arms[iu], data.q_bar.segment(offset, n),
                                      V_i, data.dq_bar.segment(offset, n), reference.ik);
    }
    if (!ok(status)) {
      throw std::invalid_argument(fmt::format(
          "joint reference: the task cannot be inverted at t = {:g} s: {}", t, to_string(status)));
    }
    q.col(k) = data.q_bar;
    dq.col(k) = data.dq_bar;
    // The next knot's warm start: one explicit Euler step of q̄̇; its Newton correction then
    // restores the task (a closed-loop inverse kinematics with an infinite gain on e).
    data.q_warm = data.q_bar + h * data.dq_bar;
  }
  // Held after the task: the ascent stops with the object.
  if (K > 0) dq.col(K).setZero();
  data.knots_q = std::move(q);
  data.knots_dq = std::move(dq);
  data.knot_step = h;
  data.warm = false;
  data.cache = ReferenceCache(model.nq());
}

template <class S>
Status compute_object_joint_reference(const SystemModelTpl<S>& model, const ObjectTask<S>& task,
                                      const ObjectJointReferenceModel<S>& reference,
                                      ObjectJointReferenceData<S>& data, double t) noexcept {
  if (const ReferenceCache::Entry* e = data.cache.find(t)) {
    data.q_bar = e->q_bar;
    data.dq_bar = e->dq_bar;
    return e->status;
  }
  if (data.knots_q.size() > 0) {
    interpolate_knots(data, t);
    return Status::kOk;
  }
  const Status status = solve(model, task, reference, data, t);
  data.cache.store(t, data.q_bar, data.dq_bar, status);
  return status;
}

template struct ObjectJointReferenceModel<Planar>;
template struct ObjectJointReferenceModel<Spatial>;
template struct ObjectJointReferenceData<Planar>;
template struct ObjectJointReferenceData<Spatial>;
template void plan_object_joint_reference<Planar>(const SystemModelTpl<Planar>&,
                                                  const ObjectTask<Planar>&,
                                                  const ObjectJointReferenceModel<Planar>&,
                                                  ObjectJointReferenceData<Planar>&);
template void plan_object_joint_reference<Spatial>(const SystemModelTpl<Spatial>&,
                                                   const ObjectTask<Spatial>&,
                                                   const ObjectJointReferenceModel<Spatial>&,
                                                   ObjectJointReferenceData<Spatial>&);
template void start_object_joint_reference<Planar>(const SystemModelTpl<Planar>&,
                                                   const ObjectTask<Planar>&,
                                                   const ObjectJointReferenceModel<Planar>&,
                                                   ObjectJointReferenceData<Planar>&);
template void start_object_joint_reference<Spatial>(const SystemModelTpl<Spatial>&,
                                                    const ObjectTask<Spatial>&,
                                                    const ObjectJointReferenceModel<Spatial>&,
                                                    ObjectJointReferenceData<Spatial>&);
template Status compute_object_joint_reference<Planar>(const SystemModelTpl<Planar>&,
                                                       const ObjectTask<Planar>&,
                                                       const ObjectJointReferenceModel<Planar>&,
                                                       ObjectJointReferenceData<Planar>&,
                                                       double) noexcept;
template Status compute_object_joint_reference<Spatial>(const SystemModelTpl<Spatial>&,
                                                        const ObjectTask<Spatial>&,
                                                        const ObjectJointReferenceModel<Spatial>&,
                                                        ObjectJointReferenceData<Spatial>&,
                                                        double) noexcept;

}  // namespace coop
