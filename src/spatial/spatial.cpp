#include "coop/spatial/inertia.hpp"
#include "coop/spatial/motion.hpp"
#include "coop/spatial/pose.hpp"

#include <Eigen/Geometry>

#include <algorithm>

namespace coop {

Spatial::Rotation Spatial::rotation_exp(const Angular& theta) {
  const double angle = theta.norm();
  const Eigen::Matrix3d K = skew(theta);
  // exp([θ]×) = I + (sin θ/θ) [θ]× + ((1 − cos θ)/θ²) [θ]×², series below 1e-4 rad
  double a = 0.0;
  double b = 0.0;
  if (angle < 1e-4) {
    const double t2 = angle * angle;
    a = 1.0 - t2 / 6.0 + t2 * t2 / 120.0;
    b = 0.5 - t2 / 24.0 + t2 * t2 / 720.0;
  } else {
    a = std::sin(angle) / angle;
    b = (1.0 - std::cos(angle)) / (angle * angle);
  }
  return Eigen::Matrix3d::Identity() + a * K + b * K * K;
}

Spatial::Angular Spatial::rotation_log(const Rotation& R) {
  // Eigen's quaternion conversion is accurate for every angle, including near π; the rotation
  // vector is 2 atan2(|v|, w) v/|v| with w ≥ 0 (angle in [0, π]).
  Eigen::Quaterniond q(R);
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  if (s < 1e-12) return 2.0 * q.vec();  // angle ≈ 2 s, axis q.vec()/s
  return 2.0 * std::atan2(s, q.w()) / s * q.vec();
}

Eigen::Matrix3d rotation_left_jacobian(const Eigen::Vector3d& theta) {
  const double t = theta.norm();
  const Eigen::Matrix3d K = skew(theta);
  // b = (1 − cos t)/t² = ½ (sin(t/2)/(t/2))², c = (t − sin t)/t³; below t = 1e-2 their series
  // to t⁴ (truncation < 3e-17), which avoids the cancellation in 1 − cos t and t − sin t.
  const double t2 = t * t;
  double b = 0.0;
  double c = 0.0;
  if (t < 1e-2) {
    b = 0.5 - t2 / 24.0 + t2 * t2 / 720.0;
    c = 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0;
  } else {
    const double s = std::sin(0.5 * t) / (0.5 * t);
    b = 0.5 * s * s;
    c = (t - std::sin(t)) / (t2 * t);
  }
  return Eigen::Matrix3d::Identity() + b * K + c * K * K;
}

Eigen::Matrix3d rotation_left_jacobian_inverse(const Eigen::Vector3d& theta) {
  const double t = theta.norm();
  const Eigen::Matrix3d K = skew(theta);
  // J_l⁻¹ = I − ½ [θ]× + (1/t² − cot(t/2) / (2t)) [θ]×²
  double c = 0.0;
  if (t < 1e-2) {
    c = 1.0 / 12.0 + t * t / 720.0 + t * t * t * t / 30240.0;
  } else {
    c = 1.0 / (t * t) - std::cos(0.5 * t) / (2.0 * t * std::sin(0.5 * t));
  }
  return Eigen::Matrix3d::Identity() - 0.5 * K + c * K * K;
}

namespace {

// V(θ) of SE(n): p = V(θ) ρ.
Eigen::Matrix2d left_jacobian(const Planar::Angular& theta) {
  const double t = theta[0];
  double a = 0.0;  // sin t / t
  double b = 0.0;  // (1 − cos t) / t
  if (std::abs(t) < 1e-4) {
    a = 1.0 - t * t / 6.0;
    b = t / 2.0 - t * t * t / 24.0;
  } else {
    a = std::sin(t) / t;
    b = (1.0 - std::cos(t)) / t;
  }
  Eigen::Matrix2d V;
  V << a, -b, b, a;
  return V;
}

Eigen::Matrix3d left_jacobian(const Spatial::Angular& theta) {
  return rotation_left_jacobian(theta);
}

}  // namespace

template <class S>
Pose<S> pose_exp(const typename S::Motion& xi) {
  const typename S::Angular theta = xi.template tail<S::kAngular>();
  Pose<S> X;
  X.R = S::rotation_exp(theta);
  X.p = left_jacobian(theta) * typename S::Vector(xi.template head<S::kLinear>());
  return X;
}

template <class S>
typename S::Motion pose_log(const Pose<S>& X) {
  const typename S::Angular theta = S::rotation_log(X.R);
  typename S::Motion xi;
  xi.template tail<S::kAngular>() = theta;
  xi.template head<S::kLinear>() = left_jacobian(theta).inverse() * X.p;
  return xi;
}

template Pose<Planar> pose_exp<Planar>(const Planar::Motion&);
template Pose<Spatial> pose_exp<Spatial>(const Spatial::Motion&);
template Planar::Motion pose_log<Planar>(const Pose<Planar>&);
template Spatial::Motion pose_log<Spatial>(const Pose<Spatial>&);

Pose<Spatial> pose_from_xyz_rpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  // R = R_z(yaw) R_y(pitch) R_x(roll)
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  return {R, xyz};
}

Pose<Spatial> embed(const Pose<Planar>& X) {
  Pose<Spatial> out;
  out.R.topLeftCorner<2, 2>() = X.R;
  out.p.head<2>() = X.p;
  return out;
}

Eigen::Matrix<double, 6, 1> embed(const Eigen::Matrix<double, 3, 1>& m) {
  Eigen::Matrix<double, 6, 1> out = Eigen::Matrix<double, 6, 1>::Zero();
  out.head<2>() = m.head<2>();
  out[5] = m[2];
  return out;
}

template <class S>
Inertia<S> Inertia<S>::operator+(const Inertia<S>& b) const {
  Inertia<S> out;
  out.mass = mass + b.mass;
  if (!(out.mass > 0.0)) return out;
  out.com = (mass * com + b.mass * b.com) / out.mass;
  // I_c = Σ I_c,k + m_k (|d_k|² I − d_k d_kᵀ), d_k = c_k − c
  out.I_c = I_c + S::parallel_axis(mass, com - out.com) + b.I_c +
            S::parallel_axis(b.mass, b.com - out.com);
  return out;
}

template struct Inertia<Planar>;
template struct Inertia<Spatial>;

}  // namespace coop
