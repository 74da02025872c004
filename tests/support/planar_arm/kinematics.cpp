#include "planar_arm/kinematics.hpp"

namespace coop {

ArmData::ArmData(const ArmModel& model)
    : joint_positions(2, model.nq() + 1),
      link_angles(model.nq()),
      link_axes(2, model.nq()),
      J(3, model.nq()),
      M(model.nq(), model.nq()),
      tau(model.nq()),
      g(model.nq()),
      b(model.nq()),
      ddq(model.nq()),
      L(model.nq(), model.nq()),
      a_joint(2, model.nq() + 1),
      a_com(2, model.nq()),
      omega(model.nq()),
      alpha(model.nq()) {
  model.validate();
  joint_positions.setZero();
  link_angles.setZero();
  link_axes.setZero();
  x_tip.setZero();
  J.setZero();
  M.setIdentity();
  tau.setZero();
  g.setZero();
  b.setZero();
  ddq.setZero();
  L.setIdentity();
  a_joint.setZero();
  a_com.setZero();
  omega.setZero();
  alpha.setZero();
}


const Vector3& forward_kinematics(const ArmModel& model, ArmData& data,
                                  const Eigen::Ref<const Eigen::VectorXd>& q) {
  const int n = model.nq();
  double theta = model.base.z();
  data.joint_positions.col(0) = model.base.head<2>();
  for (int k = 0; k < n; ++k) {
    // θ_k = θ_base + Σ_{j≤k} q_j
    theta += q[k];
    data.link_angles[k] = theta;
    // o_{k+1} = o_k + ℓ_k (cos θ_k, sin θ_k)
    const double l = model.links[static_cast<std::size_t>(k)].length;
    data.link_axes.col(k) = Vector2(std::cos(theta), std::sin(theta));
    data.joint_positions.col(k + 1) = data.joint_positions.col(k) + l * data.link_axes.col(k);
  }
  data.x_tip.head<2>() = data.joint_positions.col(n);
  data.x_tip.z() = theta;
  return data.x_tip;
}

const PlanarJacobian& compute_jacobian(const ArmModel& model, ArmData& data) {
  const Vector2 p = data.x_tip.head<2>();
  for (int k = 0; k < model.nq(); ++k) {
    // J_k = (ẑ × (p − o_k), 1)
    const Vector2 r = p - data.joint_positions.col(k);
    data.J(0, k) = -r.y();
    data.J(1, k) = r.x();
    data.J(2, k) = 1.0;
  }
  return data.J;
}

Vector3 hand_point_pose(const ArmData& data, const Vector2& s) {
  // docs/model.md §4: x_s = (p + R(φ) s, φ)
  Vector3 x;
  x.head<2>() = data.x_tip.head<2>() + rotation(data.x_tip.z()) * s;
  x.z() = data.x_tip.z();
  return x;
}

void hand_point_jacobian(const ArmData& data, const Vector2& s, PlanarJacobian& J_s) {
  // docs/model.md §4: J_s = [J_p + R'(φ) s J_φ ; J_φ]
  const Vector2 dRs = rotation_derivative(data.x_tip.z()) * s;
  J_s.resize(3, data.J.cols());
  J_s.topRows<2>().noalias() = data.J.topRows<2>() + dRs * data.J.row(2);
  J_s.row(2) = data.J.row(2);
}

}  // namespace coop
