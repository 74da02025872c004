// Object-space manipulability (include/coop/analysis/manipulability.hpp) against an independent
// construction through the inverse of the square task Jacobian, the duality of the two
// ellipses, and a stretched, nearly singular posture.

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstdio>

#include "coop/analysis/manipulability.hpp"
#include "coop/cooperative/task_space.hpp"
#include "planar_arm/kinematics.hpp"
#include "support/compare.hpp"
#include "support/finite_difference.hpp"
#include "support/paper_fixture.hpp"

namespace coop {
namespace {

// With 6 joints the task Jacobian J (Eqs. (10)–(14)) is square: the joint velocity that moves
// the object by v_a with the grasp held (v_r = 0) is q̇ = J⁻¹ (v_a; 0), so |q̇| ≤ 1 is
// v_aᵀ G v_a ≤ 1 with G the absolute block of J⁻ᵀ J⁻¹, and the velocity ellipsoid's matrix
// J_c J_cᵀ must be G⁻¹. J here is a central difference of the task variables of coop 0.1's
// planar kinematics (tests/support/planar_arm), independent of task_jacobian().
Eigen::Matrix3d independent_ellipsoid(const Eigen::VectorXd& q) {
  std::vector<ArmData> data;
  const ArmModel arms[2] = {test::paper_arm(0), test::paper_arm(1)};
  data.emplace_back(arms[0]);
  data.emplace_back(arms[1]);
  auto task = [&](const Eigen::VectorXd& qv) {
    const Vector3 x1 = forward_kinematics(arms[0], data[0], qv.head(3));
    const Vector3 x2 = forward_kinematics(arms[1], data[1], qv.tail(3));
    return Eigen::VectorXd(task_variables(x1, x2));
  };
  const Eigen::MatrixXd J = test::central_difference(task, q, 1e-6);
  const Eigen::MatrixXd J_inv = J.inverse();
  const Eigen::MatrixXd G = (J_inv.transpose() * J_inv).topLeftCorner(3, 3);
  return G.inverse();
}

TEST(Manipulability, MatchesTheInverseOfTheSquareTaskJacobian) {
  const SystemModel model = test::paper_cooperative_model();
  SystemData data(model);
  Eigen::VectorXd q = test::paper_q0();
  for (const double shift : {0.0, 0.1, -0.2}) {
    q[0] += shift;  // off the path too
    const Manipulability m = compute_manipulability(model, data, q);
    Eigen::Matrix3d JJt = m.axes * m.singular_values.cwiseAbs2().asDiagonal() * m.axes.transpose();
    const Eigen::Matrix3d expected = independent_ellipsoid(q);
    // The central difference (h = 1e-6) is accurate to ~1e-10: measured max deviation
    // ≤ 2.4e-10 of max |J_c J_cᵀ|; bound 2e-9. Using J_a alone (no grasp constraint) is off by
    // O(1).
    EXPECT_MATRIX_NEAR(JJt, expected, 2e-9 * expected.cwiseAbs().maxCoeff()) << "shift " << shift;
    EXPECT_NEAR(m.sigma_min, m.singular_values[2], 0.0);
    EXPECT_NEAR(m.condition, m.singular_values[0] / m.singular_values[2], 1e-12 * m.condition);
    // Duality: the force ellipse's axes are the inverses of the velocity ellipse's.
    EXPECT_NEAR(m.velocity.major * m.force.minor, 1.0, 1e-12);
    EXPECT_NEAR(m.velocity.minor * m.force.major, 1.0, 1e-12);
    EXPECT_NEAR(std::abs(std::cos(m.velocity.angle - m.force.angle)), 0.0, 1e-9)
        << "major axes perpendicular";
  }
}

TEST(Manipulability, PositionEllipseIsTheProjectedEllipsoid) {
  const SystemModel model = test::paper_cooperative_model();
  SystemData data(model);
  const Manipulability m = compute_manipulability(model, data, test::paper_q0());
  const Eigen::Matrix3d JJt =
      m.axes * m.singular_values.cwiseAbs2().asDiagonal() * m.axes.transpose();
  const Eigen::Matrix2d E = JJt.topLeftCorner<2, 2>();
  const Eigen::Vector2d u(std::cos(m.velocity.angle), std::sin(m.velocity.angle));
  EXPECT_NEAR(u.dot(E * u), m.velocity.major * m.velocity.major, 1e-12);
  EXPECT_NEAR(E.determinant(), std::pow(m.velocity.major * m.velocity.minor, 2), 1e-12);
  EXPECT_NEAR(m.p_a.x(), 0.3, 1e-12);
  EXPECT_NEAR(m.p_a.y(), 0.5, 1e-12);
}

TEST(Manipulability, DropsTowardsAStretchedPosture) {
  // Straightening arm 1's elbow (q_12 → 0) approaches its boundary singularity: σ_min falls
  // (measured from 0.137 to 1.3e-5 at q_12 = −1e-4, condition number 3.6e4).
  const SystemModel model = test::paper_cooperative_model();
  SystemData data(model);
  Eigen::VectorXd q = test::paper_q0();
  const double start = compute_manipulability(model, data, q).sigma_min;
  q[1] = -1e-4;
  const Manipulability m = compute_manipulability(model, data, q);
  EXPECT_LT(m.sigma_min, 1e-3 * start);
  EXPECT_GT(m.condition, 1e3);
  SystemModel one;
  one.arms = {to_chain(test::paper_arm(0))};
  one.finalize();
  SystemData one_data(one);
  EXPECT_THROW(compute_manipulability(one, one_data, Eigen::VectorXd::Zero(3)),
               std::invalid_argument);
}

}  // namespace
}  // namespace coop
