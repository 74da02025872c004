#include "coop/analysis/manipulability.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/cooperative/task_space.hpp"

namespace coop {

namespace {

Ellipse ellipse_from(const Matrix2& E, bool inverse) {
  const Eigen::SelfAdjointEigenSolver<Matrix2> eig(E);
  const Vector2 l = eig.eigenvalues().cwiseMax(0.0);  // ascending
  Ellipse out;
  // Velocity: semi-axes √λ, major along the largest λ; force: 1/√λ, major along the smallest λ.
  const int major = inverse ? 0 : 1;
  const int minor = 1 - major;
  auto axis = [&](int k) {
    return inverse ? (l[k] > 0.0 ? 1.0 / std::sqrt(l[k]) : std::numeric_limits<double>::infinity())
                   : std::sqrt(l[k]);
  };
  out.major = axis(major);
  out.minor = axis(minor);
  const Vector2 u = eig.eigenvectors().col(major);
  out.angle = std::atan2(u.y(), u.x());
  if (out.angle > 0.5 * M_PI) out.angle -= M_PI;
  if (out.angle <= -0.5 * M_PI) out.angle += M_PI;
  return out;
}

}  // namespace

Manipulability compute_manipulability(const SystemModel& model, SystemData& data,
                                      const Eigen::VectorXd& q) {
  if (model.n_arms() != 2 || model.nq() < 4) {
    throw std::invalid_argument("compute_manipulability: needs two arms and at least 4 joints");
  }
  compute_tip_kinematics(model, data, q);
  const Vector3& x_1 = data.x_tip[0];
  const Vector3& x_2 = data.x_tip[1];
  TaskJacobian J;
  task_jacobian(x_1, x_2, compute_tip_jacobian(model.arms[0], data.arms[0]),
                compute_tip_jacobian(model.arms[1], data.arms[1]), J);
  Manipulability m;
  m.p_a = 0.5 * (x_1.head<2>() + x_2.head<2>());
  const Eigen::MatrixXd Jt = J;
  const Eigen::JacobiSVD<Eigen::MatrixXd> task_svd(Jt);
  const Eigen::VectorXd st = task_svd.singularValues();
  m.task_sigma_min = st[st.size() - 1];
  m.task_condition = m.task_sigma_min > 0.0 ? st[0] / m.task_sigma_min
                                            : std::numeric_limits<double>::infinity();
  // (M1): N = ker J_r (the last nq − 3 right singular vectors of J_r), J_c = J_a N
  const Eigen::MatrixXd J_r = Jt.bottomRows(3);
  const Eigen::JacobiSVD<Eigen::MatrixXd> rel_svd(J_r, Eigen::ComputeFullV);
  const Eigen::Index nq = Jt.cols();
  const Eigen::MatrixXd N = rel_svd.matrixV().rightCols(nq - 3);
  const Eigen::MatrixXd J_c = Jt.topRows(3) * N;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J_c, Eigen::ComputeFullU);
  const Eigen::VectorXd s = svd.singularValues();
  for (Eigen::Index k = 0; k < std::min<Eigen::Index>(3, s.size()); ++k) m.singular_values[k] = s[k];
  m.axes = svd.matrixU();
  m.sigma_min = m.singular_values[2];
  m.condition = m.sigma_min > 0.0 ? m.singular_values[0] / m.sigma_min
                                  : std::numeric_limits<double>::infinity();
  m.volume = m.singular_values.prod();
  const Matrix3 JJt = J_c * J_c.transpose();
  const Matrix2 E = JJt.topLeftCorner<2, 2>();
  m.velocity = ellipse_from(E, false);
  m.force = ellipse_from(E, true);
  return m;
}

}  // namespace coop
