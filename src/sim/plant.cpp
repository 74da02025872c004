#include "coop/sim/plant.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>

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
JointVector joint_stop_torque(const ChainModel<S>& arm, const JointStops& stops,
                              const Eigen::Ref<const Eigen::VectorXd>& q,
                              const Eigen::Ref<const Eigen::VectorXd>& dq) {
  JointVector tau = JointVector::Zero(arm.nq());
  if (!stops.enabled) return tau;
  for (int k = 0; k < arm.nq(); ++k) {
    const JointLimits& l = arm.joints[static_cast<std::size_t>(k)].limits;
    const double delta = beyond_limits(l, q[k]);
    if (delta <= 0.0) continue;
    // σ, the sign of the stop's push: −1 at the upper limit, +1 at the lower; δ̇ = −σ q̇;
    // Hunt–Crossley k δ (1 + c δ̇), never pulling
    const double sigma = q[k] > l.upper ? -1.0 : 1.0;
    tau[k] = sigma * std::max(0.0, stops.stiffness * delta * (1.0 - sigma * stops.damping * dq[k]));
  }
  return tau;
}

template <class S>
double joint_stop_energy(const ChainModel<S>& arm, const JointStops& stops,
                         const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (!stops.enabled) return 0.0;
  double E = 0.0;
  for (int k = 0; k < arm.nq(); ++k) {
    const double delta = beyond_limits(arm.joints[static_cast<std::size_t>(k)].limits, q[k]);
    E += 0.5 * stops.stiffness * delta * delta;
  }
  return E;
}

namespace {

// docs/model.md §3.2: the grasp wrenches h_i of the rigid object at state x, and the total
// wrench F_O on it (object frame, at its origin), gravity included.
template <class S>
void compute_grasp_wrenches(const SystemModelTpl<S>& model, SystemDataTpl<S>& data,
                            const Eigen::Ref<const Eigen::VectorXd>& x) {
  using Motion = typename S::Motion;
  using Vec = typename S::Vector;
  const RigidObjectModelTpl<S>& body = model.rigid_object;
  const int nq = model.nq();
  const int o = model.object_state_offset();
  data.X_WO = pose_from_coordinates<S>(x.segment(o, kPoseCoordinates<S>));
  data.V_O = x.template segment<S::kDim>(o + kPoseCoordinates<S>);
  const Pose<S>& X_WO = data.X_WO;
  // the body twist world-aligned at the object origin
  Motion V_W;
  V_W.template head<S::kLinear>() = X_WO.R * data.V_O.template head<S::kLinear>();
  V_W.template tail<S::kAngular>() =
      S::rotate(X_WO.R, typename S::Angular(data.V_O.template tail<S::kAngular>()));
  // gravity: m g at the centre of mass, referred to the object origin
  const Vec f_g = body.inertia.mass * model.gravity;
  Motion F_W;
  F_W.template head<S::kLinear>() = f_g;
  F_W.template tail<S::kAngular>() = S::cross(Vec(X_WO.R * body.inertia.com), f_g);
  data.grasp_energy = 0.0;
  for (int i = 0; i < model.n_arms(); ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const ChainData<S>& ad = data.arms[iu];
    const Pose<S>& X_i = ad.X_W_tip;
    const auto dq = x.segment(nq + model.q_offsets[iu], model.arms[iu].nq());
    // V_X: the tip twist (S_W q̇, referred to the world origin) moved to p_i
    const Motion V_X = shift_twist<S>(ad.S_W * dq, X_i.p);
    const Motion V_G = shift_twist<S>(V_W, Vec(X_i.p - X_WO.p));
    double energy = 0.0;
    data.hand_wrenches[iu] = grasp_wrench(body, X_i, V_X, X_WO * body.grasps[iu], V_G, energy);
    data.grasp_energy += energy;
    F_W += shift_wrench<S>(data.hand_wrenches[iu], Vec(X_WO.p - X_i.p));
  }
  data.F_O.template head<S::kLinear>() = X_WO.R.transpose() * F_W.template head<S::kLinear>();
  data.F_O.template tail<S::kAngular>() =
      S::rotate(X_WO.R.transpose(), typename S::Angular(F_W.template tail<S::kAngular>()));
}

}  // namespace

template <class S>
void plant_wrenches(const SystemModelTpl<S>& model, SystemDataTpl<S>& data,
                    const Eigen::Ref<const Eigen::VectorXd>& x) {
  compute_contact_wrenches(model, data);
  if (model.object.type == ObjectType::kRigid) compute_grasp_wrenches(model, data, x);
}

template <class S>
void plant_kinematics(const SystemModelTpl<S>& model, SystemDataTpl<S>& data,
                      const Eigen::Ref<const Eigen::VectorXd>& x) {
  compute_tip_kinematics(model, data, x.head(model.nq()));
  plant_wrenches(model, data, x);
}

template <class S>
void plant_derivative(const SystemModelTpl<S>& model, SystemDataTpl<S>& data,
                      const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& tau,
                      Eigen::Ref<Eigen::VectorXd> dx) {
  plant_kinematics(model, data, x);
  plant_dynamics(model, data, x, tau, dx);
}

template <class S>
void plant_dynamics(const SystemModelTpl<S>& model, SystemDataTpl<S>& data,
                    const Eigen::Ref<const Eigen::VectorXd>& x,
                    const Eigen::Ref<const Eigen::VectorXd>& tau, Eigen::Ref<Eigen::VectorXd> dx) {
  const int nq = model.nq();
  for (int i = 0; i < model.n_arms(); ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const ChainModel<S>& arm = model.arms[iu];
    const int offset = model.q_offsets[iu];
    const int n = arm.nq();
    const typename S::Motion& h = data.hand_wrenches[iu];
    const auto dq = x.segment(nq + offset, n);
    JointVector tau_net = tau.segment(offset, n) - joint_friction(arm, dq);
    if (model.joint_stops.enabled) {
      tau_net += joint_stop_torque(arm, model.joint_stops, x.segment(offset, n), dq);
    }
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
  if (model.object.type == ObjectType::kRigid) {
    // docs/model.md §3.2: ċ_O from V_O; M_O V̇_O = F_O − V_O ×_f (M_O V_O)
    const int o = model.object_state_offset();
    pose_coordinates_rate<S>(x.segment(o, kPoseCoordinates<S>), data.X_WO.R, data.V_O,
                             dx.segment(o, kPoseCoordinates<S>));
    dx.template segment<S::kDim>(o + kPoseCoordinates<S>) =
        rigid_body_acceleration(model.rigid_object, data.V_O, data.F_O);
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
    E += joint_stop_energy(arm, model.joint_stops, x.segment(model.q_offsets[iu], arm.nq()));
    if (include_gravity) E += potential_energy(arm, data.arms[iu], model.gravity);
  }
  if (model.object.type == ObjectType::kRigid) {
    // docs/model.md §3.2: Σ V_i + ½ V_Oᵀ M_O V_O − m gᵀ (p_O + R c)
    const RigidObjectModelTpl<S>& body = model.rigid_object;
    E += data.grasp_energy + 0.5 * data.V_O.dot(body.M_O * data.V_O);
    if (include_gravity) {
      E -= body.inertia.mass * model.gravity.dot(data.X_WO.act(body.inertia.com));
    }
  }
  return E;
}

#define COOP_INSTANTIATE_PLANT(S)                                                            \
  template JointVector joint_friction<S>(const ChainModel<S>&,                               \
                                         const Eigen::Ref<const Eigen::VectorXd>&);          \
  template JointVector joint_stop_torque<S>(const ChainModel<S>&, const JointStops&,         \
                                            const Eigen::Ref<const Eigen::VectorXd>&,        \
                                            const Eigen::Ref<const Eigen::VectorXd>&);       \
  template double joint_stop_energy<S>(const ChainModel<S>&, const JointStops&,              \
                                       const Eigen::Ref<const Eigen::VectorXd>&);            \
  template void plant_derivative<S>(                                                         \
      const SystemModelTpl<S>&, SystemDataTpl<S>&, const Eigen::Ref<const Eigen::VectorXd>&, \
      const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd>);                \
  template void plant_dynamics<S>(                                                           \
      const SystemModelTpl<S>&, SystemDataTpl<S>&, const Eigen::Ref<const Eigen::VectorXd>&, \
      const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd>);                \
  template void plant_kinematics<S>(const SystemModelTpl<S>&, SystemDataTpl<S>&,             \
                                    const Eigen::Ref<const Eigen::VectorXd>&);               \
  template void plant_wrenches<S>(const SystemModelTpl<S>&, SystemDataTpl<S>&,               \
                                  const Eigen::Ref<const Eigen::VectorXd>&);                 \
  template double plant_energy<S>(const SystemModelTpl<S>&, SystemDataTpl<S>&,               \
                                  const Eigen::Ref<const Eigen::VectorXd>&, bool);

COOP_INSTANTIATE_PLANT(Planar)
COOP_INSTANTIATE_PLANT(Spatial)

#undef COOP_INSTANTIATE_PLANT

}  // namespace coop
