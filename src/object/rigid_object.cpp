#include "coop/object/rigid_object.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <type_traits>

#include "coop/spatial/motion.hpp"

namespace coop {

namespace {

template <class S>
constexpr bool kPlanar = std::is_same_v<S, Planar>;

template <class S>
void check_inertia(const Inertia<S>& I) {
  if (!std::isfinite(I.mass) || I.mass <= 0.0) {
    throw std::invalid_argument(fmt::format("the object's mass must be > 0, got {}", I.mass));
  }
  if (!I.com.allFinite()) throw std::invalid_argument("the object's centre of mass must be finite");
  if (!I.I_c.allFinite()) throw std::invalid_argument("the object's inertia must be finite");
  if constexpr (kPlanar<S>) {
    if (I.I_c(0, 0) <= 0.0) {
      throw std::invalid_argument(
          fmt::format("the object's inertia about z must be > 0, got {}", I.I_c(0, 0)));
    }
  } else {
    const double scale = I.I_c.cwiseAbs().maxCoeff();
    if ((I.I_c - I.I_c.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) {
      throw std::invalid_argument("the object's inertia tensor must be symmetric");
    }
    const Eigen::Vector3d J = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I.I_c).eigenvalues();
    if (J[0] <= 0.0) {
      throw std::invalid_argument(fmt::format(
          "the object's inertia tensor must be positive definite, principal moments ({}, {}, {})",
          J[0], J[1], J[2]));
    }
    // A physical body: each principal moment is at most the sum of the other two (J sorted).
    if (J[2] > (J[0] + J[1]) * (1.0 + 1e-12)) {
      throw std::invalid_argument(
          fmt::format("the object's principal moments ({}, {}, {}) violate the triangle inequality "
                      "J_3 <= J_1 + J_2: no rigid body has them",
                      J[0], J[1], J[2]));
    }
  }
}

}  // namespace

template <class S>
void RigidObjectModelTpl<S>::finalize(int n_arms) {
  check_inertia(inertia);
  if (static_cast<int>(grasps.size()) != n_arms) {
    throw std::invalid_argument(
        fmt::format("the rigid object needs one grasp frame per arm: {} arms, {} grasps", n_arms,
                    grasps.size()));
  }
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    if (!is_rigid_transform(grasps[i])) {
      throw std::invalid_argument(fmt::format("grasp {} must be a finite rigid transform", i + 1));
    }
  }
  const auto nonnegative = [](const typename S::Motion& v) {
    return v.allFinite() && (v.array() >= 0.0).all();
  };
  if (!nonnegative(grasp_stiffness)) {
    throw std::invalid_argument("grasp stiffness must be finite and >= 0");
  }
  if (!nonnegative(grasp_damping)) {
    throw std::invalid_argument("grasp damping must be finite and >= 0");
  }
  M_O = inertia.matrix();
  M_O_inv = M_O.inverse();
  // §3.2: each grasp spring is the elastic object of §3.1 with rest pose the identity.
  grasp_spring = {ObjectType::kElastic, grasp_stiffness, 1.0, 0.0, Pose<S>::identity()};
}

template <class S>
Pose<S> pose_from_coordinates(const Eigen::Ref<const Eigen::VectorXd>& c) {
  Pose<S> X;
  X.p = c.template head<S::kLinear>();
  if constexpr (kPlanar<S>) {
    X.R = Planar::rotation_exp(Planar::Angular(c[2]));
  } else {
    X.R = Eigen::Quaterniond(c[3], c[4], c[5], c[6]).normalized().toRotationMatrix();
  }
  return X;
}

template <class S>
void pose_to_coordinates(const Pose<S>& X, Eigen::Ref<Eigen::VectorXd> c) {
  c.template head<S::kLinear>() = X.p;
  if constexpr (kPlanar<S>) {
    c[2] = Planar::rotation_log(X.R)[0];
  } else {
    Eigen::Quaterniond q(X.R);
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();
    c.template tail<4>() << q.w(), q.x(), q.y(), q.z();
  }
}

template <class S>
void pose_coordinates_rate(const Eigen::Ref<const Eigen::VectorXd>& c,
                           const typename S::Rotation& R, const typename S::Motion& V,
                           Eigen::Ref<Eigen::VectorXd> dc) {
  dc.template head<S::kLinear>() = R * V.template head<S::kLinear>();
  if constexpr (kPlanar<S>) {
    dc[2] = V[2];
  } else {
    // q̇ = ½ q ⊗ (0, ω) = ½ (−u·ω, w ω + u × ω), q = (w, u) as stored
    const double w = c[3];
    const Eigen::Vector3d u = c.template segment<3>(4);
    const Eigen::Vector3d omega = V.template tail<3>();
    dc[3] = -0.5 * u.dot(omega);
    dc.template segment<3>(4) = 0.5 * (w * omega + u.cross(omega));
  }
}

template <class S>
typename S::Motion grasp_wrench(const RigidObjectModelTpl<S>& model, const Pose<S>& X_contact,
                                const typename S::Motion& V_contact, const Pose<S>& X_grasp,
                                const typename S::Motion& V_grasp, double& energy) {
  // §3.2: the spring's ∂V/∂X_i (the elastic object of §3.1 between X_i and G_i, rest I)
  const ObjectWrenchesTpl<S> spring = elastic_wrenches(model.grasp_spring, X_contact, X_grasp);
  energy = spring.energy;
  typename S::Motion h = spring.h_1;
  // − D_W (V_G − V_X), D in the grasp frame
  using Vec = typename S::Vector;
  using Ang = typename S::Angular;
  const typename S::Motion dV = V_grasp - V_contact;
  const typename S::Rotation& R = X_grasp.R;
  const Vec dv_G = R.transpose() * dV.template head<S::kLinear>();
  const Ang dw_G = S::rotate(R.transpose(), Ang(dV.template tail<S::kAngular>()));
  h.template head<S::kLinear>() -=
      R * Vec(model.grasp_damping.template head<S::kLinear>().cwiseProduct(dv_G));
  h.template tail<S::kAngular>() -=
      S::rotate(R, Ang(model.grasp_damping.template tail<S::kAngular>().cwiseProduct(dw_G)));
  return h;
}

template <class S>
typename S::Motion rigid_body_acceleration(const RigidObjectModelTpl<S>& model,
                                           const typename S::Motion& V_O,
                                           const typename S::Motion& F_O) {
  const typename S::Motion momentum = model.M_O * V_O;
  return model.M_O_inv * (F_O - force_cross<S>(V_O, momentum));
}

#define COOP_INSTANTIATE_RIGID_OBJECT(S)                                                           \
  template struct RigidObjectModelTpl<S>;                                                          \
  template Pose<S> pose_from_coordinates<S>(const Eigen::Ref<const Eigen::VectorXd>&);             \
  template void pose_to_coordinates<S>(const Pose<S>&, Eigen::Ref<Eigen::VectorXd>);               \
  template void pose_coordinates_rate<S>(const Eigen::Ref<const Eigen::VectorXd>&,                 \
                                         const S::Rotation&, const S::Motion&,                     \
                                         Eigen::Ref<Eigen::VectorXd>);                             \
  template S::Motion grasp_wrench<S>(const RigidObjectModelTpl<S>&, const Pose<S>&,                \
                                     const S::Motion&, const Pose<S>&, const S::Motion&, double&); \
  template S::Motion rigid_body_acceleration<S>(const RigidObjectModelTpl<S>&, const S::Motion&,   \
                                                const S::Motion&);

COOP_INSTANTIATE_RIGID_OBJECT(Planar)
COOP_INSTANTIATE_RIGID_OBJECT(Spatial)

#undef COOP_INSTANTIATE_RIGID_OBJECT

}  // namespace coop
