#include "coop/planning/joint_reference.hpp"

#include <fmt/format.h>

#include <stdexcept>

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
    // X̄_i = X̄_is stick_i⁻¹ ; V̄_i = v̄_is shifted to p̄_i
    const Pose<S> X_i = data.X_s_ref[iu] * model.sticks[iu].inverse();
    const typename S::Motion V_i = shift_twist<S>(data.V_s_ref[iu], X_i.p - data.X_s_ref[iu].p);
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

}  // namespace

template <class S>
Status compute_object_joint_reference(const SystemModelTpl<S>& model, const ObjectTask<S>& task,
                                      const ObjectJointReferenceModel<S>& reference,
                                      ObjectJointReferenceData<S>& data, double t) noexcept {
  if (const ReferenceCache::Entry* e = data.cache.find(t)) {
    data.q_bar = e->q_bar;
    data.dq_bar = e->dq_bar;
    return e->status;
  }
  const Status status = solve(model, task, reference, data, t);
  data.cache.store(t, data.q_bar, data.dq_bar, status);
  return status;
}

template struct ObjectJointReferenceModel<Planar>;
template struct ObjectJointReferenceModel<Spatial>;
template struct ObjectJointReferenceData<Planar>;
template struct ObjectJointReferenceData<Spatial>;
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
