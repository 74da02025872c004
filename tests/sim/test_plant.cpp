// The plant over SE(2) and SE(3) (include/coop/sim/plant.hpp): the paper's arms loaded as URDF
// with the spatial elastic object are the planar plant, and two passive Pandas holding a spatial
// elastic object conserve energy.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "coop/arm/urdf.hpp"
#include "coop/sim/plant.hpp"
#include "support/compare.hpp"
#include "support/paper_fixture.hpp"
#include "support/spatial_fixture.hpp"

namespace coop {
namespace {

// The paper's plant through the spatial path: robots/paper_3r.urdf (revolute z joints, the
// paper's damping), the second base 0.6 m along x, gravity along −y, the object 0.201 m long
// with k = 1e5 on every axis (the three out-of-plane ones act on nothing in the plane).
SpatialSystemModel paper_plant_in_space() {
  SpatialSystemModel m;
  UrdfOptions second;
  second.placement = Pose<Spatial>::translation(Spatial::Vector(0.6, 0.0, 0.0));
  m.arms = {load_urdf(test::robots_dir() + "paper_3r.urdf", {}),
            load_urdf(test::robots_dir() + "paper_3r.urdf", second)};
  m.gravity = Spatial::Vector(0.0, -9.81, 0.0);
  m.object.type = ObjectType::kElastic;
  m.object.stiffness = Spatial::Motion::Constant(1e5);
  m.object.length = 0.201;
  m.finalize();
  return m;
}

TEST(Plant, PaperArmsInSpaceAreThePlanarPlant) {
  // Same state, same torques: the spatial plant (ABA, elastic_wrenches<Spatial>) gives the
  // planar plant's ẋ (CRBA + Cholesky, the paper's object formulas). q̈ reaches 2e4 rad/s² here
  // (stiff object, light links); the two paths differ by round-off, below 1e-12 relative.
  const SystemModel planar = test::paper_plant();
  const SpatialSystemModel spatial = paper_plant_in_space();
  SystemData pd(planar);
  SpatialSystemData sd(spatial);
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> dq_dist(-1.0, 1.0), q_dist(-0.02, 0.02),
      tau_dist(-20.0, 20.0);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::VectorXd x(12), tau(6), dx_p(12), dx_s(12);
    x.head<6>() = test::paper_q0();
    for (int k = 0; k < 6; ++k) {
      x[k] += q_dist(rng);
      x[6 + k] = dq_dist(rng);
      tau[k] = tau_dist(rng);
    }
    plant_derivative(planar, pd, x, tau, dx_p);
    plant_derivative(spatial, sd, x, tau, dx_s);
    const double scale = dx_p.tail<6>().cwiseAbs().maxCoeff();
    ASSERT_GT(scale, 10.0);
    EXPECT_MATRIX_NEAR(dx_s, dx_p, 1e-12 * scale) << "trial " << trial;
    worst = std::max(worst, (dx_s - dx_p).cwiseAbs().maxCoeff() / scale);
    // The object's energy too.
    EXPECT_NEAR(sd.wrenches.energy, pd.wrenches.energy, 1e-12 * pd.wrenches.energy);
  }
  RecordProperty("worst_relative_difference", std::to_string(worst));
}

// Largest |E(t) − E(0)| over 1 s of classical RK4 at step h from a deformed, moving start (τ = 0),
// and the largest kinetic + elastic energy met (the scale of the drift).
struct Drift {
  double drift = 0.0;
  double scale = 0.0;
};

Drift energy_drift(const SpatialSystemModel& m, double h) {
  SpatialSystemData d(m);
  const int n = m.nq();
  Eigen::VectorXd x(2 * n);
  std::mt19937 rng(32);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  x.head(n) = test::two_pandas().q_nominal;
  for (int k = 0; k < n; ++k) {
    x[k] += 0.05 * u(rng);
    x[n + k] = 0.5 * u(rng);
  }
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(n);
  auto f = [&](const Eigen::VectorXd& y) {
    Eigen::VectorXd dy(2 * n);
    plant_derivative(m, d, y, tau, dy);
    return dy;
  };
  const double E0 = plant_energy(m, d, x, true);
  EXPECT_GT(d.wrenches.energy, 1.0);  // the object starts deformed
  Drift out;
  const int steps = static_cast<int>(std::lround(1.0 / h));
  for (int step = 0; step < steps; ++step) {
    const Eigen::VectorXd k1 = f(x);
    const Eigen::VectorXd k2 = f(x + 0.5 * h * k1);
    const Eigen::VectorXd k3 = f(x + 0.5 * h * k2);
    const Eigen::VectorXd k4 = f(x + h * k3);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    const double E = plant_energy(m, d, x, true);
    // kinetic + elastic: the energy without gravity
    out.scale = std::max(out.scale, plant_energy(m, d, x, false));
    out.drift = std::max(out.drift, std::abs(E - E0));
  }
  return out;
}

TEST(Plant, PassivePandasHoldingAnElasticObjectConserveEnergy) {
  // No friction, gravity on: kinetic + elastic + gravitational energy is constant, so what RK4
  // leaves is its truncation error, which falls as h⁵ per unit time here: halving h divides
  // the drift by ≈ 32 (measured 31.7; 7.4e-5, 2.3e-6, 7.4e-8 J at h = 1e-4, 5e-5, 2.5e-5 of
  // ≈ 130 J). A wrench that is not the energy's gradient would leave a drift that does not
  // fall with h: the ratio test catches it, the bound holds the residual to 1e-8 relative.
  // Two Pandas holding a 6-D elastic object, undeformed at the nominal posture.
  const SpatialSystemModel m = test::passive_pandas_holding_elastic_object(2e3, 60.0);
  const Drift coarse = energy_drift(m, 5e-5);
  const Drift fine = energy_drift(m, 2.5e-5);
  RecordProperty("energy_drift_relative", std::to_string(fine.drift / fine.scale));
  EXPECT_LT(fine.drift, 1e-8 * fine.scale) << "drift " << fine.drift << " J of " << fine.scale;
  EXPECT_GT(coarse.drift / fine.drift, 16.0) << coarse.drift << " J, then " << fine.drift;
}

}  // namespace
}  // namespace coop
