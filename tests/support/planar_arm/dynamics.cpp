#include "planar_arm/dynamics.hpp"

#include "planar_arm/kinematics.hpp"

namespace coop {

namespace {

// M = L Lᵀ, then L Lᵀ x = b in place. Plain loops: for the few joints of an arm this beats a
// general blocked factorization by a wide margin. M is SPD (mass matrix of a serial chain).
void cholesky_solve_in_place(const JointMatrix& M, JointMatrix& L, JointVector& b) {
  const Eigen::Index n = M.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    double d = M(j, j);
    for (Eigen::Index k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    const double l_jj = std::sqrt(d);
    L(j, j) = l_jj;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double s = M(i, j);
      for (Eigen::Index k = 0; k < j; ++k) s -= L(i, k) * L(j, k);
      L(i, j) = s / l_jj;
    }
  }
  // L y = b ; Lᵀ x = y
  for (Eigen::Index i = 0; i < n; ++i) {
    double s = b[i];
    for (Eigen::Index k = 0; k < i; ++k) s -= L(i, k) * b[k];
    b[i] = s / L(i, i);
  }
  for (Eigen::Index i = n - 1; i >= 0; --i) {
    double s = b[i];
    for (Eigen::Index k = i + 1; k < n; ++k) s -= L(k, i) * b[k];
    b[i] = s / L(i, i);
  }
}

}  // namespace

const JointVector& rnea(const ArmModel& model, ArmData& data,
                        const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& dq,
                        const Eigen::Ref<const Eigen::VectorXd>& ddq, const Vector2& gravity,
                        const Vector3& h_tip) {
  forward_kinematics(model, data, q);
  return rnea_from_kinematics(model, data, dq, ddq, gravity, h_tip);
}

const JointVector& rnea_from_kinematics(const ArmModel& model, ArmData& data,
                                        const Eigen::Ref<const Eigen::VectorXd>& dq,
                                        const Eigen::Ref<const Eigen::VectorXd>& ddq,
                                        const Vector2& gravity, const Vector3& h_tip) {
  const int n = model.nq();
  // Forward pass. The base accelerates at −g, which adds gravity to every link.
  data.a_joint.col(0) = -gravity;
  double omega = 0.0;
  double alpha = 0.0;
  for (int k = 0; k < n; ++k) {
    const Link& link = model.links[static_cast<std::size_t>(k)];
    omega += dq[k];
    alpha += ddq[k];
    data.omega[k] = omega;
    data.alpha[k] = alpha;
    const Vector2 u = data.link_axes.col(k);
    const Vector2 u_perp(-u.y(), u.x());
    // a(o_k + ℓ u) = a(o_k) + α ℓ ẑ×u − ω² ℓ u
    const Vector2 a_rel = alpha * u_perp - omega * omega * u;
    data.a_com.col(k) = data.a_joint.col(k) + link.com * a_rel;
    data.a_joint.col(k + 1) = data.a_joint.col(k) + link.length * a_rel;
  }
  // Backward pass: f, n are the force and moment link k−1 exerts on link k at joint k.
  Vector2 f = h_tip.head<2>();
  double m = h_tip.z();
  for (int k = n - 1; k >= 0; --k) {
    const Link& link = model.links[static_cast<std::size_t>(k)];
    const Vector2 r_link = data.joint_positions.col(k + 1) - data.joint_positions.col(k);
    const Vector2 r_com = link.com * data.link_axes.col(k);
    const Vector2 f_com = link.mass * data.a_com.col(k);
    // n_k = n_{k+1} + I α + r_c × m a_c + r_ℓ × f_{k+1};   f_k = m a_c + f_{k+1}
    m = m + link.inertia * data.alpha[k] + cross2(r_com, f_com) + cross2(r_link, f);
    f = f + f_com;
    data.tau[k] = m;
  }
  return data.tau;
}

const JointVector& compute_gravity(const ArmModel& model, ArmData& data,
                                   const Eigen::Ref<const Eigen::VectorXd>& q,
                                   const Vector2& gravity) {
  forward_kinematics(model, data, q);
  return compute_gravity_from_kinematics(model, data, gravity);
}

const JointVector& compute_gravity_from_kinematics(const ArmModel& model, ArmData& data,
                                                   const Vector2& gravity) {
  const int n = model.nq();
  // g_k = −Σ_{j≥k} m_j gᵀ ∂c_j/∂q_k = −(Σ_{j≥k} (c_j − o_k) × m_j g)
  Vector2 first_moment = Vector2::Zero();  // Σ_{j≥k} m_j c_j
  double mass = 0.0;                       // Σ_{j≥k} m_j
  for (int k = n - 1; k >= 0; --k) {
    const Link& link = model.links[static_cast<std::size_t>(k)];
    const Vector2 c = data.joint_positions.col(k) + link.com * data.link_axes.col(k);
    first_moment += link.mass * c;
    mass += link.mass;
    const Vector2 r = first_moment - mass * data.joint_positions.col(k);
    data.g[k] = -cross2(r, gravity);
  }
  return data.g;
}

const JointVector& compute_bias(const ArmModel& model, ArmData& data,
                                const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Eigen::Ref<const Eigen::VectorXd>& dq,
                                const Vector2& gravity) {
  const JointVector zero = JointVector::Zero(model.nq());
  data.b = rnea(model, data, q, dq, zero, gravity);
  return data.b;
}

const JointMatrix& compute_mass_matrix(const ArmModel& model, ArmData& data) {
  const int n = model.nq();
  // Composite body k…n about the world origin, I^c = [m 0 −h_y; 0 m h_x; −h_y h_x J], from its
  // mass m = Σ m_j, first moment h = Σ m_j c_j and polar inertia J = Σ (I_j + m_j |c_j|²).
  double m_c = 0.0;
  Vector2 h_c = Vector2::Zero();
  double J_c = 0.0;
  for (int k = n - 1; k >= 0; --k) {
    const Link& link = model.links[static_cast<std::size_t>(k)];
    const Vector2 c = data.joint_positions.col(k) + link.com * data.link_axes.col(k);
    // I^c_k = I^c_{k+1} + I_k
    m_c += link.mass;
    h_c += link.mass * c;
    J_c += link.inertia + link.mass * c.squaredNorm();
    // F = I^c_k S_k with S_k = (o_ky, −o_kx, 1)
    const Vector2 o = data.joint_positions.col(k);
    const double F_x = m_c * o.y() - h_c.y();
    const double F_y = h_c.x() - m_c * o.x();
    const double F_z = J_c - h_c.dot(o);
    // M_kj = S_jᵀ F for j ≤ k
    for (int j = k; j >= 0; --j) {
      const Vector2 oj = data.joint_positions.col(j);
      const double M_kj = oj.y() * F_x - oj.x() * F_y + F_z;
      data.M(k, j) = M_kj;
      data.M(j, k) = M_kj;
    }
  }
  return data.M;
}

const JointVector& forward_dynamics(const ArmModel& model, ArmData& data,
                                    const Eigen::Ref<const Eigen::VectorXd>& q,
                                    const Eigen::Ref<const Eigen::VectorXd>& dq,
                                    const Eigen::Ref<const Eigen::VectorXd>& tau,
                                    const Vector2& gravity, const Vector3& h_tip) {
  forward_kinematics(model, data, q);
  return forward_dynamics_from_kinematics(model, data, dq, tau, gravity, h_tip);
}

const JointVector& forward_dynamics_from_kinematics(const ArmModel& model, ArmData& data,
                                                    const Eigen::Ref<const Eigen::VectorXd>& dq,
                                                    const Eigen::Ref<const Eigen::VectorXd>& tau,
                                                    const Vector2& gravity,
                                                    const Vector3& h_tip) {
  const int n = model.nq();
  // c + g + Jᵀh in one Newton–Euler pass with q̈ = 0, into data.tau.
  const JointVector zero = JointVector::Zero(n);
  rnea_from_kinematics(model, data, dq, zero, gravity, h_tip);
  compute_mass_matrix(model, data);
  // M q̈ = τ − c − g − Jᵀh − D q̇
  for (int k = 0; k < n; ++k) {
    data.ddq[k] = tau[k] - data.tau[k] - model.links[static_cast<std::size_t>(k)].damping * dq[k];
  }
  cholesky_solve_in_place(data.M, data.L, data.ddq);
  return data.ddq;
}

double kinetic_energy(const ArmData& data, const Eigen::Ref<const Eigen::VectorXd>& dq) {
  return 0.5 * dq.dot(data.M * dq);
}

double potential_energy(const ArmModel& model, const ArmData& data, const Vector2& gravity) {
  double V = 0.0;
  for (int k = 0; k < model.nq(); ++k) {
    const Link& link = model.links[static_cast<std::size_t>(k)];
    const Vector2 c = data.joint_positions.col(k) + link.com * data.link_axes.col(k);
    V -= link.mass * gravity.dot(c);
  }
  return V;
}

}  // namespace coop
