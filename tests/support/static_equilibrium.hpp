#pragma once
// The static equilibrium of a spatial plant holding a rigid object under a controller, by
// Newton's method on the joint and object equilibrium: unknowns q and the object's pose
// X exp(δ) (δ a twist about the guess X), residual (q̈, V̇_O) of plant_derivative() at zero
// velocity with τ the controller's at (t, q, 0). Independent of any integrator; Jacobian by
// central differences. Used to check settled simulations.

#include <gtest/gtest.h>

#include "coop/control/controller.hpp"
#include "coop/sim/plant.hpp"

namespace coop::test {

/// @param x_guess a state near the equilibrium (its velocities are ignored)
/// @return the equilibrium state (zero velocities); a test failure if the residual stays
///         above 1e-9
inline Eigen::VectorXd static_equilibrium(const SpatialSystemModel& m,
                                          SpatialController& controller, double t,
                                          const Eigen::VectorXd& x_guess) {
  const int n = m.nq();
  const int o = m.object_state_offset();
  const Pose<Spatial> X_guess = pose_from_coordinates<Spatial>(x_guess.segment(o, 7));
  SpatialSystemData d(m);
  auto state_of = [&](const Eigen::VectorXd& y) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(m.state_size());
    x.head(n) = y.head(n);
    pose_to_coordinates(X_guess * pose_exp<Spatial>(Spatial::Motion(y.tail<6>())), x.segment(o, 7));
    return x;
  };
  auto residual = [&](const Eigen::VectorXd& y) {
    const Eigen::VectorXd x = state_of(y);
    Eigen::VectorXd tau(n), dx(m.state_size());
    EXPECT_EQ(controller.update(t, x.head(n), Eigen::VectorXd::Zero(n), tau), Status::kOk);
    plant_derivative(m, d, x, tau, dx);
    Eigen::VectorXd r(n + 6);
    r << dx.segment(n, n), dx.segment<6>(o + 7);
    return r;
  };
  Eigen::VectorXd y = Eigen::VectorXd::Zero(n + 6);
  y.head(n) = x_guess.head(n);
  for (int iteration = 0; iteration < 30; ++iteration) {
    const Eigen::VectorXd r = residual(y);
    if (r.norm() < 1e-10) break;
    Eigen::MatrixXd J(n + 6, n + 6);
    for (int k = 0; k < n + 6; ++k) {
      Eigen::VectorXd yp = y, ym = y;
      yp[k] += 1e-7;
      ym[k] -= 1e-7;
      J.col(k) = (residual(yp) - residual(ym)) / 2e-7;
    }
    y -= J.fullPivLu().solve(r);
  }
  EXPECT_LT(residual(y).norm(), 1e-9);
  return state_of(y);
}

}  // namespace coop::test
