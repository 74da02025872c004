#include "coop/cooperative/system_model.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/arm/planar_chain.hpp"
#include "coop/cooperative/grasp.hpp"

namespace coop {

void SystemModel::finalize() {
  if (arms.empty() || n_arms() > kMaxArms) {
    throw std::invalid_argument(
        fmt::format("a cooperative system needs 1 to {} arms, got {}", kMaxArms, n_arms()));
  }
  for (const ChainModel<Planar>& arm : arms) arm.validate();
  object.validate();
  if (object.type == ObjectType::kElastic && n_arms() != 2) {
    throw std::invalid_argument("the elastic object is held by exactly two arms");
  }
  if (!gravity.allFinite()) throw std::invalid_argument("gravity must be finite");
  // docs/model.md §4: s_i = (L/2, 0) in hand frame i, for every hand.
  if (sticks.empty()) sticks.assign(arms.size(), Vector2(0.5 * object.length, 0.0));
  if (sticks.size() != arms.size()) {
    throw std::invalid_argument(fmt::format("one virtual stick per arm is required: {} arms, {} "
                                            "sticks",
                                            arms.size(), sticks.size()));
  }
  for (const Vector2& s : sticks) {
    if (!s.allFinite()) throw std::invalid_argument("virtual sticks must be finite");
  }
  q_offsets.clear();
  tip_angle_offsets.clear();
  nq_total = 0;
  for (const ChainModel<Planar>& arm : arms) {
    q_offsets.push_back(nq_total);
    tip_angle_offsets.push_back(tip_angle_offset(arm));
    nq_total += arm.nq();
  }
  U = decomposition_matrix(n_arms());
}

SystemData::SystemData(const SystemModel& model) {
  if (model.q_offsets.size() != model.arms.size()) {
    throw std::invalid_argument("SystemData needs a finalize()d SystemModel");
  }
  arms.reserve(model.arms.size());
  for (const ChainModel<Planar>& arm : model.arms) {
    arms.emplace_back(arm);
    J_s.emplace_back(PlanarJacobian::Zero(3, arm.nq()));
  }
  x_tip.assign(model.arms.size(), Vector3::Zero());
  const int m = kPlanarTaskDim * model.n_arms();
  x_s.setZero(m);
  x_o.setZero(m);
  v_s.setZero(m);
  h_s.setZero(m);
  h_o.setZero(m);
}

void compute_tip_kinematics(const SystemModel& model, SystemData& data,
                            const Eigen::Ref<const Eigen::VectorXd>& q) {
  for (int i = 0; i < model.n_arms(); ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const ChainModel<Planar>& arm = model.arms[iu];
    ChainData<Planar>& ad = data.arms[iu];
    const auto q_i = q.segment(model.q_offsets[iu], arm.nq());
    forward_kinematics(arm, ad, q_i);
    data.x_tip[iu] = tip_pose(arm, ad, model.tip_angle_offsets[iu], q_i);
  }
}

void compute_contact_wrenches(const SystemModel& model, SystemData& data) {
  data.wrenches = model.object.type == ObjectType::kElastic
                      ? compute_object_wrenches(model.object, data.x_tip[0], data.x_tip[1])
                      : ObjectWrenches{};
}

void compute_stick_kinematics(const SystemModel& model, SystemData& data,
                              const Eigen::Ref<const Eigen::VectorXd>& q) {
  compute_tip_kinematics(model, data, q);
  for (int i = 0; i < model.n_arms(); ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const Vector3& x = data.x_tip[iu];
    const PlanarJacobian& J = compute_tip_jacobian(model.arms[iu], data.arms[iu]);
    const Vector2& s = model.sticks[iu];
    // docs/model.md §4: x_is = (p_i + R(φ_i) s_i, φ_i), J_is = [J_pi + R'(φ_i) s_i J_φi ; J_φi]
    data.x_s.segment<2>(3 * i) = x.head<2>() + rotation(x.z()) * s;
    data.x_s[3 * i + 2] = x.z();
    PlanarJacobian& J_s = data.J_s[iu];
    J_s = J;
    J_s.topRows<2>().noalias() += (rotation_derivative(x.z()) * s) * J.row(2);
  }
}

const StackedTaskVector& compute_object_variables(const SystemModel& model, SystemData& data) {
  const int n = model.n_arms();
  // Eq. (6): x_a = (1/N) Σ x_is
  Vector3 x_a = Vector3::Zero();
  for (int i = 0; i < n; ++i) x_a += data.x_s.segment<3>(3 * i);
  data.x_o.head<3>() = x_a / static_cast<double>(n);
  // Eq. (7): x_r,k = x_{k+1,s} − x_{1,s}
  for (int k = 0; k + 1 < n; ++k) {
    data.x_o.segment<3>(3 * (k + 1)) = data.x_s.segment<3>(3 * (k + 1)) - data.x_s.head<3>();
  }
  return data.x_o;
}

void object_error(const SystemModel& model, const StackedTaskVector& x_s_ref,
                  const StackedTaskVector& x_s, StackedTaskVector& e_o) {
  // Each measured stick angle φ_is taken as its 2π-equivalent nearest φ̄_is (unchanged when it
  // already is), so that x̄_s − x_s has wrapped angles: x̄_s ⊖ x_s.
  StackedTaskVector x_s_near = x_s;
  for (int i = 0; i < model.n_arms(); ++i) {
    const double turns = std::round((x_s_ref[3 * i + 2] - x_s[3 * i + 2]) / (2.0 * kPi));
    if (turns != 0.0) x_s_near[3 * i + 2] += 2.0 * kPi * turns;
  }
  // x̄_o − x_o = Uᵀ x̄_s − Uᵀ x_s: Eqs. (6), (7) are the linear map Uᵀ of the stick tips (Eq. 4)
  e_o = model.U.transpose() * x_s_ref - model.U.transpose() * x_s_near;
}

void joint_error(const SystemModel& model, const Eigen::Ref<const Eigen::VectorXd>& q_ref,
                 const Eigen::Ref<const Eigen::VectorXd>& q, StackedJointVector& e) {
  e = q_ref - q;
  for (int i = 0; i < model.n_arms(); ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const ChainModel<Planar>& arm = model.arms[iu];
    for (int k = 0; k < arm.nq(); ++k) {
      if (arm.joints[static_cast<std::size_t>(k)].type == JointType::kPrismatic) continue;
      const int index = model.q_offsets[iu] + k;
      e[index] = wrap_angle(e[index]);
    }
  }
}

void stick_velocities(const SystemModel& model, const SystemData& data,
                      const Eigen::Ref<const Eigen::VectorXd>& dq, StackedTaskVector& v_s) {
  v_s.resize(3 * model.n_arms());
  for (int i = 0; i < model.n_arms(); ++i) {
    const auto iu = static_cast<std::size_t>(i);
    v_s.segment<3>(3 * i).noalias() =
        data.J_s[iu] * dq.segment(model.q_offsets[iu], model.arms[iu].nq());
  }
}

void add_stick_wrench_torques(const SystemModel& model, const SystemData& data,
                              const StackedTaskVector& h_s, Eigen::Ref<Eigen::VectorXd> tau) {
  for (int i = 0; i < model.n_arms(); ++i) {
    const auto iu = static_cast<std::size_t>(i);
    tau.segment(model.q_offsets[iu], model.arms[iu].nq()).noalias() +=
        data.J_s[iu].transpose() * h_s.segment<3>(3 * i);
  }
}

}  // namespace coop
