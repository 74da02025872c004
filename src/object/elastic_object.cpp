#include "coop/object/elastic_object.hpp"

#include <cmath>
#include <stdexcept>

namespace coop {

template <class S>
void ElasticObjectModelTpl<S>::validate() const {
  if (type != ObjectType::kElastic) return;
  if (!stiffness.allFinite() || (stiffness.array() < 0.0).any()) {
    throw std::invalid_argument("object stiffness must be finite and >= 0");
  }
  if (!std::isfinite(length) || length <= 0.0) {
    throw std::invalid_argument("object length must be > 0");
  }
  if (rest && !is_rigid_transform(*rest)) {
    throw std::invalid_argument("the object's rest pose must be a finite rigid transform");
  }
}

template <class S>
Pose<S> ElasticObjectModelTpl<S>::rest_pose() const {
  if (rest) return *rest;
  typename S::Angular theta = S::Angular::Zero();
  theta[S::kAngular - 1] = rest_angle;
  typename S::Vector p = S::Vector::Zero();
  p[0] = length;
  return {S::rotation_exp(theta), p};
}

template struct ElasticObjectModelTpl<Planar>;
template struct ElasticObjectModelTpl<Spatial>;

namespace {

// φ_2 moved by the multiple of 2π that brings θ̃ − (φ_2 − φ_1) into [−π, π]: hand angles that
// differ by 2π are one pose. Exactly φ_2 when no shift is needed.
double unwrapped_phi_2(const ElasticObjectModel& model, const Vector3& x_1, const Vector3& x_2) {
  const double turns = std::round((model.rest_angle - (x_2.z() - x_1.z())) / (2.0 * kPi));
  return turns == 0.0 ? x_2.z() : x_2.z() + 2.0 * kPi * turns;
}

}  // namespace

double object_orientation(const ElasticObjectModel& model, const Vector3& x_1,
                          const Vector3& x_2) {
  // docs/model.md §3: φ_o = ½(φ_1 + φ_2 − θ̃), φ_2 taken within π of φ_1 + θ̃
  return 0.5 * (x_1.z() + unwrapped_phi_2(model, x_1, x_2) - model.rest_angle);
}

ObjectWrenches compute_object_wrenches(const ElasticObjectModel& model, const Vector3& x_1,
                                       const Vector3& x_2) {
  ObjectWrenches out;
  if (model.type != ObjectType::kElastic) return out;
  const Vector2 r_rest(model.length, 0.0);
  const Vector2 w = x_2.head<2>() - x_1.head<2>();
  // docs/model.md §3: φ_o = ½(φ_1 + φ_2 − θ̃), e_φ = θ̃ − (φ_2 − φ_1), with φ_2 within π of
  // φ_1 + θ̃ (docs/model.md §10), so that e_φ ∈ [−π, π]
  const double phi_2 = unwrapped_phi_2(model, x_1, x_2);
  const double phi_o = 0.5 * (x_1.z() + phi_2 - model.rest_angle);
  const double e_phi = model.rest_angle - (phi_2 - x_1.z());
  const Matrix2 R = rotation(phi_o);
  // e_o = R(φ_o)ᵀ e = r̃ − R(φ_o)ᵀ w
  const Vector2 e_o = r_rest - R.transpose() * w;
  const Vector2 Ke_o = model.stiffness.head<2>().cwiseProduct(e_o);
  // V = ½ e_oᵀ K e_o + ½ k_φ e_φ²
  out.energy = 0.5 * e_o.dot(Ke_o) + 0.5 * model.stiffness.z() * e_phi * e_phi;
  // f_1 = −f_2 = R K e_o  (= k_p e for isotropic K)
  const Vector2 f_1 = R * Ke_o;
  // ∂V/∂φ_o = −(K e_o)ᵀ R'ᵀ w  (= k_p eᵀ R' r̃ for isotropic K); docs/model.md §3 lever-arm term
  const double dV_dphi_o = -Ke_o.dot(rotation_derivative(phi_o).transpose() * w);
  const double m_elastic = model.stiffness.z() * e_phi;
  out.h_1 << f_1, m_elastic + 0.5 * dV_dphi_o;
  out.h_2 << -f_1, -m_elastic + 0.5 * dV_dphi_o;
  return out;
}

namespace {

// The two Jacobians of docs/model.md §3.1: J_l(θ)⁻ᵀ and J_l(½θ)ᵀ; 1 in the plane.
inline double left_jacobian_inverse_transpose(const Planar::Angular&, double x) { return x; }
inline double half_left_jacobian_transpose(const Planar::Angular&, double x) { return x; }
inline Eigen::Vector3d left_jacobian_inverse_transpose(const Spatial::Angular& theta,
                                                       const Eigen::Vector3d& x) {
  return rotation_left_jacobian_inverse(theta).transpose() * x;
}
inline Eigen::Vector3d half_left_jacobian_transpose(const Spatial::Angular& theta,
                                                    const Eigen::Vector3d& x) {
  return rotation_left_jacobian(0.5 * theta).transpose() * x;
}

}  // namespace

template <class S>
ObjectWrenchesTpl<S> elastic_wrenches(const ElasticObjectModelTpl<S>& model, const Pose<S>& X_1,
                                      const Pose<S>& X_2) {
  using Vec = typename S::Vector;
  using Ang = typename S::Angular;
  ObjectWrenchesTpl<S> out;
  if (model.type != ObjectType::kElastic) return out;
  const Pose<S> rest = model.rest_pose();
  // X_12 = X_1⁻¹ X_2 = (R, p), contact-1 coordinates
  const typename S::Rotation R = X_1.R.transpose() * X_2.R;
  const Vec p = X_1.R.transpose() * (X_2.p - X_1.p);
  // docs/model.md §3.1: θ = log(R R̃ᵀ), R_h = exp(½ θ), e_p = p̃ − R_hᵀ p
  const Ang theta = S::rotation_log(R * rest.R.transpose());
  const typename S::Rotation R_h = S::rotation_exp(Ang(0.5 * theta));
  const Vec e_p = rest.p - R_h.transpose() * p;
  const Vec Ke_p = model.stiffness.template head<S::kLinear>().cwiseProduct(e_p);
  const Ang K_theta = model.stiffness.template tail<S::kAngular>().cwiseProduct(theta);
  // V = ½ e_pᵀ K_p e_p + ½ θᵀ K_R θ
  out.energy = 0.5 * e_p.dot(Ke_p) + 0.5 * theta.dot(K_theta);
  // g = R_h K_p e_p; ∂V/∂v₂ = −g, ∂V/∂ω₂ = J_l(θ)⁻ᵀ (½ J_l(½θ)ᵀ (p × g) + K_R θ)
  const Vec g = R_h * Ke_p;
  Ang dV_dw;
  if constexpr (S::kAngular == 1) {
    dV_dw[0] = left_jacobian_inverse_transpose(
        theta, 0.5 * half_left_jacobian_transpose(theta, S::cross(p, g)[0]) + K_theta[0]);
  } else {
    dV_dw = left_jacobian_inverse_transpose(
        theta, Ang(0.5 * half_left_jacobian_transpose(theta, S::cross(p, g)) + K_theta));
  }
  const Vec f_2 = -(X_1.R * g);
  const Ang m_2 = S::rotate(X_1.R, dV_dw);
  // The massless object is in balance: f_1 = −f_2, m_1 = −m_2 − (p_2 − p_1) × f_2
  out.h_2 << f_2, m_2;
  out.h_1 << -f_2, -m_2 - S::cross(Vec(X_2.p - X_1.p), f_2);
  return out;
}

template ObjectWrenchesTpl<Planar> elastic_wrenches<Planar>(const ElasticObjectModelTpl<Planar>&,
                                                            const Pose<Planar>&,
                                                            const Pose<Planar>&);
template ObjectWrenchesTpl<Spatial> elastic_wrenches<Spatial>(
    const ElasticObjectModelTpl<Spatial>&, const Pose<Spatial>&, const Pose<Spatial>&);

Vector3 shift_wrench(const Vector3& h, const Vector3& x_i, const Vector2& s) {
  // docs/model.md §8: f_s = f, m_s = m − (R(φ_i) s) × f
  const Vector2 r = rotation(x_i.z()) * s;
  return {h.x(), h.y(), h.z() - cross2(r, h.head<2>())};
}

}  // namespace coop
