#include "coop/cooperative/system_model.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/arm/planar_chain.hpp"

namespace coop {

namespace {

template <class S>
constexpr bool kPlanar = std::is_same_v<S, Planar>;

// A half turn about z.
template <class S>
typename S::Rotation half_turn() {
  typename S::Angular theta = S::Angular::Zero();
  theta[S::kAngular - 1] = kPi;
  return S::rotation_exp(theta);
}

}  // namespace

template <class S>
void SystemModelTpl<S>::finalize() {
  if (arms.empty() || n_arms() > kMaxArms) {
    throw std::invalid_argument(
        fmt::format("a cooperative system needs 1 to {} arms, got {}", kMaxArms, n_arms()));
  }
  for (const ChainModel<S>& arm : arms) arm.validate();
  object.validate();
  if (object.type == ObjectType::kElastic && n_arms() != 2) {
    throw std::invalid_argument("the elastic object is held by exactly two arms");
  }
  if (object.type == ObjectType::kRigid) rigid_object.finalize(n_arms());
  if (!gravity.allFinite()) throw std::invalid_argument("gravity must be finite");
  // docs/model.md §4: stick_i = (R_i, (L/2, 0…)), R_1 = I, R_i a half turn for i ≥ 2.
  if (sticks.empty() && object.type == ObjectType::kRigid) {
    for (const Pose<S>& g : rigid_object.grasps) sticks.push_back(g.inverse());
  }
  if (sticks.empty()) {
    typename S::Vector s = S::Vector::Zero();
    s[0] = 0.5 * object.length;
    for (int i = 0; i < n_arms(); ++i) {
      sticks.push_back({i == 0 ? S::Rotation::Identity() : half_turn<S>(), s});
    }
  }
  if (sticks.size() != arms.size()) {
    throw std::invalid_argument(
        fmt::format("one virtual stick per arm is required: {} arms, {} "
                    "sticks",
                    arms.size(), sticks.size()));
  }
  for (const Pose<S>& s : sticks) {
    if (!is_rigid_transform(s)) {
      throw std::invalid_argument("virtual sticks must be finite rigid transforms");
    }
  }
  q_offsets.clear();
  tip_angle_offsets.clear();
  nq_total = 0;
  for (const ChainModel<S>& arm : arms) {
    q_offsets.push_back(nq_total);
    if constexpr (kPlanar<S>) tip_angle_offsets.push_back(tip_angle_offset(arm));
    nq_total += arm.nq();
  }
  U = decomposition_matrix<S>(n_arms());
}

template <class S>
SystemDataTpl<S>::SystemDataTpl(const SystemModelTpl<S>& model) {
  if (model.q_offsets.size() != model.arms.size()) {
    throw std::invalid_argument("SystemData needs a finalize()d SystemModel");
  }
  arms.reserve(model.arms.size());
  for (const ChainModel<S>& arm : model.arms) {
    arms.emplace_back(arm);
    J_s.emplace_back(MotionColumns::Zero(S::kDim, arm.nq()));
  }
  if constexpr (kPlanar<S>) x_tip.assign(model.arms.size(), Vector3::Zero());
  X_s.assign(model.arms.size(), Pose<S>::identity());
  hand_wrenches.assign(model.arms.size(), S::Motion::Zero());
  V_O.setZero();
  F_O.setZero();
  const int m = S::kDim * model.n_arms();
  v_s.setZero(m);
  h_s.setZero(m);
  h_o.setZero(m);
}

template <class S>
void compute_tip_kinematics(const SystemModelTpl<S>& model, SystemDataTpl<S>& data,
                            const Eigen::Ref<const Eigen::VectorXd>& q, int i) {
  const auto iu = static_cast<std::size_t>(i);
  const ChainModel<S>& arm = model.arms[iu];
  ChainData<S>& ad = data.arms[iu];
  const auto q_i = q.segment(model.q_offsets[iu], arm.nq());
  forward_kinematics(arm, ad, q_i);
  if constexpr (kPlanar<S>) data.x_tip[iu] = tip_pose(arm, ad, model.tip_angle_offsets[iu], q_i);
}

template <class S>
void compute_tip_kinematics(const SystemModelTpl<S>& model, SystemDataTpl<S>& data,
                            const Eigen::Ref<const Eigen::VectorXd>& q) {
  for (int i = 0; i < model.n_arms(); ++i) compute_tip_kinematics(model, data, q, i);
}

template <class S>
void compute_contact_wrenches(const SystemModelTpl<S>& model, SystemDataTpl<S>& data) {
  if constexpr (kPlanar<S>) {
    data.wrenches = model.object.type == ObjectType::kElastic
                        ? compute_object_wrenches(model.object, data.x_tip[0], data.x_tip[1])
                        : ObjectWrenches{};
  } else if (model.object.type == ObjectType::kElastic) {
    // docs/model.md §3.1: the contacts are the two tip frames
    data.wrenches = elastic_wrenches(model.object, data.arms[0].X_W_tip, data.arms[1].X_W_tip);
  } else {
    data.wrenches = ObjectWrenchesTpl<S>{};
  }
  if (model.object.type == ObjectType::kElastic) {
    data.hand_wrenches[0] = data.wrenches.h_1;
    data.hand_wrenches[1] = data.wrenches.h_2;
  } else {
    for (auto& h : data.hand_wrenches) h.setZero();
  }
}

template <class S>
void compute_stick_kinematics(const SystemModelTpl<S>& model, SystemDataTpl<S>& data,
                              const Eigen::Ref<const Eigen::VectorXd>& q, int i) {
  compute_tip_kinematics(model, data, q, i);
  const auto iu = static_cast<std::size_t>(i);
  const ChainData<S>& ad = data.arms[iu];
  const auto& J = compute_tip_jacobian(model.arms[iu], data.arms[iu]);
  // docs/model.md §4: X_is = X_i stick_i; J_is = J_i referred to p_is (v + ω × r per column)
  data.X_s[iu] = ad.X_W_tip * model.sticks[iu];
  const typename S::Vector r = data.X_s[iu].p - ad.X_W_tip.p;
  auto& J_s = data.J_s[iu];
  for (int k = 0; k < J.cols(); ++k) J_s.col(k) = shift_twist<S>(J.col(k), r);
}

template <class S>
void compute_stick_kinematics(const SystemModelTpl<S>& model, SystemDataTpl<S>& data,
                              const Eigen::Ref<const Eigen::VectorXd>& q) {
  for (int i = 0; i < model.n_arms(); ++i) compute_stick_kinematics(model, data, q, i);
}

template <class S>
void stick_tip_motion(const Pose<S>& X, const typename S::Motion& V, const Pose<S>& stick,
                      Pose<S>& X_s, typename S::Motion& V_s) {
  X_s = X * stick;
  V_s = shift_twist<S>(V, X_s.p - X.p);
}

template <class S>
void joint_error(const SystemModelTpl<S>& model, const Eigen::Ref<const Eigen::VectorXd>& q_ref,
                 const Eigen::Ref<const Eigen::VectorXd>& q, StackedJointVector& e) {
  e = q_ref - q;
  for (int i = 0; i < model.n_arms(); ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const ChainModel<S>& arm = model.arms[iu];
    for (int k = 0; k < arm.nq(); ++k) {
      if (arm.joints[static_cast<std::size_t>(k)].type == JointType::kPrismatic) continue;
      const int index = model.q_offsets[iu] + k;
      e[index] = wrap_angle(e[index]);
    }
  }
}

template <class S>
void stick_velocities(const SystemModelTpl<S>& model, const SystemDataTpl<S>& data,
                      const Eigen::Ref<const Eigen::VectorXd>& dq, StackedMotion<S>& v_s) {
  constexpr int m = S::kDim;
  v_s.resize(m * model.n_arms());
  for (int i = 0; i < model.n_arms(); ++i) {
    const auto iu = static_cast<std::size_t>(i);
    v_s.template segment<m>(m * i).noalias() =
        data.J_s[iu] * dq.segment(model.q_offsets[iu], model.arms[iu].nq());
  }
}

template <class S>
void add_stick_wrench_torques(const SystemModelTpl<S>& model, const SystemDataTpl<S>& data,
                              const StackedMotion<S>& h_s, Eigen::Ref<Eigen::VectorXd> tau) {
  constexpr int m = S::kDim;
  for (int i = 0; i < model.n_arms(); ++i) {
    const auto iu = static_cast<std::size_t>(i);
    tau.segment(model.q_offsets[iu], model.arms[iu].nq()).noalias() +=
        data.J_s[iu].transpose() * h_s.template segment<m>(m * i);
  }
}

#define COOP_INSTANTIATE_SYSTEM(S)                                                                 \
  template struct SystemModelTpl<S>;                                                               \
  template struct SystemDataTpl<S>;                                                                \
  template void compute_tip_kinematics<S>(const SystemModelTpl<S>&, SystemDataTpl<S>&,             \
                                          const Eigen::Ref<const Eigen::VectorXd>&);               \
  template void compute_tip_kinematics<S>(const SystemModelTpl<S>&, SystemDataTpl<S>&,             \
                                          const Eigen::Ref<const Eigen::VectorXd>&, int);          \
  template void compute_contact_wrenches<S>(const SystemModelTpl<S>&, SystemDataTpl<S>&);          \
  template void compute_stick_kinematics<S>(const SystemModelTpl<S>&, SystemDataTpl<S>&,           \
                                            const Eigen::Ref<const Eigen::VectorXd>&);             \
  template void compute_stick_kinematics<S>(const SystemModelTpl<S>&, SystemDataTpl<S>&,           \
                                            const Eigen::Ref<const Eigen::VectorXd>&, int);        \
  template void stick_tip_motion<S>(const Pose<S>&, const S::Motion&, const Pose<S>&, Pose<S>&,    \
                                    S::Motion&);                                                   \
  template void joint_error<S>(const SystemModelTpl<S>&, const Eigen::Ref<const Eigen::VectorXd>&, \
                               const Eigen::Ref<const Eigen::VectorXd>&, StackedJointVector&);     \
  template void stick_velocities<S>(const SystemModelTpl<S>&, const SystemDataTpl<S>&,             \
                                    const Eigen::Ref<const Eigen::VectorXd>&, StackedMotion<S>&);  \
  template void add_stick_wrench_torques<S>(const SystemModelTpl<S>&, const SystemDataTpl<S>&,     \
                                            const StackedMotion<S>&, Eigen::Ref<Eigen::VectorXd>);
COOP_INSTANTIATE_SYSTEM(Planar)
COOP_INSTANTIATE_SYSTEM(Spatial)
#undef COOP_INSTANTIATE_SYSTEM

}  // namespace coop
