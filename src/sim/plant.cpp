#include "coop/sim/plant.hpp"

#include <cmath>
#include <type_traits>

#include "coop/arm/chain_algorithms.hpp"

namespace coop {

template <class S>
JointVector joint_friction(const ChainModel<S>& arm, const Eigen::Ref<const Eigen::VectorXd>& dq) {
  JointVector tau_f(arm.nq());
  for (int k = 0; k < arm.nq(); ++k) {
    const ChainJoint<S>& j = arm.joints[static_cast<std::size_t>(k)];
    tau_f[k] = j.damping * dq[k];
    if (j.friction != 0.0) tau_f[k] += j.friction * std::tanh(dq[k] / kCoulombSpeed);
  }
  return tau_f;
}

template <class S>
void plant_kinematics(const SystemModelTpl<S>& model, SystemDataTpl<S>& data,
                      const Eigen::Ref<const Eigen::VectorXd>& x) {
  compute_tip_kinematics(model, data, x.head(model.nq()));
  compute_contact_wrenches(model, data);
}

template <class S>
void plant_derivative(const SystemModelTpl<S>& model, SystemDataTpl<S>& data,
                      const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& tau,
                      Eigen::Ref<Eigen::VectorXd> dx) {
  const int nq = model.nq();
  plant_kinematics(model, data, x);
  for (int i = 0; i < model.n_arms(); ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const ChainModel<S>& arm = model.arms[iu];
    const int offset = model.q_offsets[iu];
    const int n = arm.nq();
    typename S::Motion h = S::Motion::Zero();
    if (model.object.type == ObjectType::kElastic) {
      h = i == 0 ? data.wrenches.h_1 : data.wrenches.h_2;
    }
    const auto dq = x.segment(nq + offset, n);
    const JointVector tau_net = tau.segment(offset, n) - joint_friction(arm, dq);
    // docs/model.md §2: M q̈ + c + g = τ − τ_f − J_tipᵀ h; the environment's wrench on the tip
    // is −h.
    dx.segment(offset, n) = dq;
    if constexpr (std::is_same_v<S, Planar>) {
      dx.segment(nq + offset, n) =
          forward_dynamics(arm, data.arms[iu], dq, tau_net, model.gravity, -h);
    } else {
      dx.segment(nq + offset, n) =
          forward_dynamics_aba(arm, data.arms[iu], dq, tau_net, model.gravity, -h);
    }
  }
}

template <class S>
double plant_energy(const SystemModelTpl<S>& model, SystemDataTpl<S>& data,
                    const Eigen::Ref<const Eigen::VectorXd>& x, bool include_gravity) {
  const int nq = model.nq();
  plant_kinematics(model, data, x);
  double E = data.wrenches.energy;
  for (int i = 0; i < model.n_arms(); ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const ChainModel<S>& arm = model.arms[iu];
    crba(arm, data.arms[iu]);
    E += kinetic_energy<S>(data.arms[iu], x.segment(nq + model.q_offsets[iu], arm.nq()));
    if (include_gravity) E += potential_energy(arm, data.arms[iu], model.gravity);
  }
  return E;
}

#define COOP_INSTANTIATE_PLANT(S)                                                             \
  template JointVector joint_friction<S>(const ChainModel<S>&,                                \
                                         const Eigen::Ref<const Eigen::VectorXd>&);           \
  template void plant_derivative<S>(const SystemModelTpl<S>&, SystemDataTpl<S>&,              \
                                    const Eigen::Ref<const Eigen::VectorXd>&,                 \
                                    const Eigen::Ref<const Eigen::VectorXd>&,                 \
                                    Eigen::Ref<Eigen::VectorXd>);                             \
  template void plant_kinematics<S>(const SystemModelTpl<S>&, SystemDataTpl<S>&,              \
                                    const Eigen::Ref<const Eigen::VectorXd>&);                \
  template double plant_energy<S>(const SystemModelTpl<S>&, SystemDataTpl<S>&,               \
                                  const Eigen::Ref<const Eigen::VectorXd>&, bool);

COOP_INSTANTIATE_PLANT(Planar)
COOP_INSTANTIATE_PLANT(Spatial)

#undef COOP_INSTANTIATE_PLANT

}  // namespace coop
