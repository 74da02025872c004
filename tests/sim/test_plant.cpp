// The plant over SE(2) and SE(3) (include/coop/sim/plant.hpp): the paper's arms loaded as URDF
// with the spatial elastic object are the planar plant, and two passive Pandas holding a spatial
// elastic object conserve energy; the same for the rigid object with mass (docs/model.md §3.2),
// in space and, with two and three arms, in the plane, and its grasp dampers dissipate exactly
// their quadratic form.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "coop/arm/urdf.hpp"
#include "coop/sim/plant.hpp"
#include "support/compare.hpp"
#include "support/paper_fixture.hpp"
#include "support/spatial_fixture.hpp"

namespace coop {
namespace {

using test::sci;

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
  RecordProperty("worst_relative_difference", sci(worst));
}

// The Pandas' nominal posture perturbed by up to 0.05 rad, joint rates up to 0.5 rad/s; the rest
// of the state (the object's) zero.
Eigen::VectorXd perturbed_pandas_state(const SpatialSystemModel& m) {
  const int n = m.nq();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(m.state_size());
  std::mt19937 rng(32);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  x.head(n) = test::two_pandas().q_nominal;
  for (int k = 0; k < n; ++k) {
    x[k] += 0.05 * u(rng);
    x[n + k] = 0.5 * u(rng);
  }
  return x;
}

// Largest |E(t) − E(0)| over 1 s of classical RK4 at step h from a deformed, moving start (τ = 0),
// and the largest kinetic + elastic energy met (the scale of the drift).
struct Drift {
  double drift = 0.0;
  double scale = 0.0;
};

template <class S>
Drift energy_drift(const SystemModelTpl<S>& m, Eigen::VectorXd x, double h) {
  SystemDataTpl<S> d(m);
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(m.nq());
  auto f = [&](const Eigen::VectorXd& y) {
    Eigen::VectorXd dy(m.state_size());
    plant_derivative(m, d, y, tau, dy);
    return dy;
  };
  const double E0 = plant_energy(m, d, x, true);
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
  const Eigen::VectorXd x0 = perturbed_pandas_state(m);
  SpatialSystemData d(m);
  plant_kinematics(m, d, x0);
  EXPECT_GT(d.wrenches.energy, 1.0);  // the object starts deformed
  const Drift coarse = energy_drift(m, x0, 5e-5);
  const Drift fine = energy_drift(m, x0, 2.5e-5);
  RecordProperty("energy_drift_relative", sci(fine.drift / fine.scale));
  EXPECT_LT(fine.drift, 1e-8 * fine.scale) << "drift " << fine.drift << " J of " << fine.scale;
  EXPECT_GT(coarse.drift / fine.drift, 16.0) << coarse.drift << " J, then " << fine.drift;
}

// x0 for two Pandas holding the box: the Pandas' perturbed state, the box 1 cm and 0.05 rad off
// its rest pose X_o, moving.
Eigen::VectorXd perturbed_box_state(const test::PandasHoldingBox& p) {
  Eigen::VectorXd x = perturbed_pandas_state(p.model);
  const int o = p.model.object_state_offset();
  Pose<Spatial> X = p.X_o;
  X.p += Spatial::Vector(0.01, -0.006, 0.008);
  X.R = Spatial::rotation_exp(Spatial::Angular(0.03, -0.04, 0.02)) * X.R;
  pose_to_coordinates(X, x.segment(o, 7));
  x.segment<6>(o + 7) << 0.1, -0.2, 0.05, 0.3, -0.2, 0.4;
  return x;
}

TEST(Plant, PassivePandasHoldingARigidBoxConserveEnergy) {
  // docs/model.md §3.2 with undamped grasps: kinetic (arms and box) + grasp springs +
  // gravitational energy is constant. As above, RK4's truncation is all that is left: halving
  // h divides the drift by more than 16 (measured 31.6), and the residual is 1.4e-12 of the
  // energy at h = 2.5e-5 (bound 1e-11). A grasp wrench applied to the box at the wrong point, a
  // body twist in the wrong frame or a quaternion rate off by a sign leave a drift that does not
  // fall with h.
  const test::PandasHoldingBox p = test::passive_pandas_holding_rigid_box(2e3, 60.0);
  const Eigen::VectorXd x0 = perturbed_box_state(p);
  SpatialSystemData d(p.model);
  plant_kinematics(p.model, d, x0);
  EXPECT_GT(d.grasp_energy, 0.1);  // the grasps start deformed
  const Drift coarse = energy_drift(p.model, x0, 5e-5);
  const Drift fine = energy_drift(p.model, x0, 2.5e-5);
  RecordProperty("energy_drift_relative", sci(fine.drift / fine.scale));
  RecordProperty("drift_ratio", sci(coarse.drift / fine.drift));
  EXPECT_LT(fine.drift, 1e-11 * fine.scale) << "drift " << fine.drift << " J of " << fine.scale;
  EXPECT_GT(coarse.drift / fine.drift, 16.0) << coarse.drift << " J, then " << fine.drift;
}

// Two Pandas holding a rigid box (k = 0) and an elastic object (k = 1), each at a perturbed
// state, and torques on their joints.
struct HeldObjects {
  test::PandasHoldingBox box = test::passive_pandas_holding_rigid_box(2e3, 60.0, 40.0, 1.5);
  SpatialSystemModel elastic = test::passive_pandas_holding_elastic_object(2e3, 60.0);
  const SpatialSystemModel& model(int k) const { return k == 0 ? box.model : elastic; }
  Eigen::VectorXd state(int k) const {
    return k == 0 ? perturbed_box_state(box) : perturbed_pandas_state(elastic);
  }
  static Eigen::VectorXd torques(int n) {
    Eigen::VectorXd tau(n);
    for (int j = 0; j < n; ++j) tau[j] = 3.0 * std::sin(1.7 * j + 0.3);
    return tau;
  }
};

TEST(Plant, DynamicsFromComputedKinematicsAreTheDerivativeBitForBit) {
  // The simulator evaluates a step's f(t, x) from the kinematics its force check has just
  // computed at x (plant_dynamics). That must be plant_derivative's ẋ to the last bit, and the
  // dynamics must leave the kinematics they read as they were (a second call gives the same ẋ,
  // the tip poses and wrenches are unchanged): two Pandas holding a rigid box, then an elastic
  // object.
  const HeldObjects cases;
  for (int k = 0; k < 2; ++k) {
    const SpatialSystemModel& m = cases.model(k);
    const Eigen::VectorXd x = cases.state(k);
    const Eigen::VectorXd tau = HeldObjects::torques(m.nq());
    SpatialSystemData reference(m), d(m);
    Eigen::VectorXd dx_ref(m.state_size()), dx(m.state_size()), dx_again(m.state_size());
    plant_derivative(m, reference, x, tau, dx_ref);
    plant_kinematics(m, d, x);
    const std::vector<Spatial::Motion> hands = d.hand_wrenches;
    const Pose<Spatial> tip = d.arms[1].X_W_tip;
    plant_dynamics(m, d, x, tau, dx);
    EXPECT_TRUE((dx.array() == dx_ref.array()).all()) << "model " << k;
    EXPECT_GT(dx.tail(m.state_size() - m.nq()).cwiseAbs().maxCoeff(), 1.0);
    for (std::size_t i = 0; i < hands.size(); ++i) {
      EXPECT_TRUE((d.hand_wrenches[i].array() == hands[i].array()).all()) << "hand " << i;
    }
    EXPECT_TRUE((d.arms[1].X_W_tip.R.array() == tip.R.array()).all());
    EXPECT_TRUE((d.arms[1].X_W_tip.p.array() == tip.p.array()).all());
    plant_dynamics(m, d, x, tau, dx_again);
    EXPECT_TRUE((dx_again.array() == dx_ref.array()).all()) << "model " << k;
  }
}

TEST(Plant, OneArmsKinematicsThenTheWrenchesAreTheDerivativeBitForBit) {
  // The simulator keeps an arm's forward kinematics while its joints stay bit for bit the same
  // (compute_tip_kinematics() of the other arms, then plant_wrenches() and plant_dynamics()).
  // From data left at x_a, with only arm 2's joints, every rate and the object's state moved,
  // that must give plant_derivative()'s ẋ at x_b to the last bit: arm 1's entries untouched by
  // arm 2's kinematics, and every wrench (the grasp dampers read the rates) recomputed.
  const HeldObjects cases;
  for (int k = 0; k < 2; ++k) {
    const SpatialSystemModel& m = cases.model(k);
    const Eigen::VectorXd x_a = cases.state(k);
    const int n = m.nq();
    Eigen::VectorXd x_b = x_a;
    for (int j = 7; j < n; ++j) x_b[j] += 0.01 * std::cos(0.9 * j);           // arm 2's joints
    for (int j = n; j < x_b.size(); ++j) x_b[j] += 0.02 * std::sin(1.3 * j);  // rates, object
    if (m.object_has_state()) {
      const int o = m.object_state_offset();
      x_b.segment(o + 3, 4).normalize();  // the object's unit quaternion
    }
    const Eigen::VectorXd tau = HeldObjects::torques(n);
    SpatialSystemData reference(m), d(m);
    Eigen::VectorXd dx_ref(m.state_size()), dx_a(m.state_size()), dx(m.state_size());
    plant_derivative(m, reference, x_b, tau, dx_ref);
    plant_derivative(m, d, x_a, tau, dx_a);
    // arm 2's kinematics left at x_a would be O(0.1) off
    EXPECT_GT((dx_a - dx_ref).tail(m.state_size() - n).cwiseAbs().maxCoeff(), 0.1);
    ASSERT_TRUE(same_arm_joints(m, x_a.head(n), x_b.head(n), 0));
    ASSERT_FALSE(same_arm_joints(m, x_a.head(n), x_b.head(n), 1));
    compute_tip_kinematics(m, d, x_b.head(n), 1);
    plant_wrenches(m, d, x_b);
    plant_dynamics(m, d, x_b, tau, dx);
    EXPECT_TRUE((dx.array() == dx_ref.array()).all())
        << "model " << k << ": " << (dx - dx_ref).cwiseAbs().maxCoeff();
  }
}

TEST(Plant, GraspDampersDissipateExactlyTheirQuadraticForm) {
  // dE/dt along ẋ (τ = 0, no joint friction) = −Σ_i ΔV_iᵀ D_W,i ΔV_i, with ΔV_i the grasp
  // point's twist minus the tip's at the tip, the tip's from its Jacobian (J q̇, not the S_W
  // path of the plant) and D_W = R_G D R_Gᵀ per block. dE/dt by central differences of the
  // energy along ẋ: step 1e-7 on E ≈ 1e2 J leaves a round-off of ≈ 1e-7 W against |dE/dt| ≥
  // 0.1 W, hence the bound 1e-6 relative (measured 3.3e-8). A damper in the world frame instead
  // of the grasp frame, at another point, or of the wrong sign is off by O(1).
  const test::PandasHoldingBox p = test::passive_pandas_holding_rigid_box(2e3, 60.0, 40.0, 1.5);
  const SpatialSystemModel& m = p.model;
  SpatialSystemData d(m);
  const int n = m.nq();
  const int o = m.object_state_offset();
  std::mt19937 rng(33);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd x = perturbed_box_state(p);
    for (int k = 0; k < n; ++k) x[n + k] = 0.5 * u(rng);
    for (int k = 0; k < 6; ++k) x[o + 7 + k] = 0.3 * u(rng);
    Eigen::VectorXd dx(m.state_size());
    plant_derivative(m, d, x, Eigen::VectorXd::Zero(n), dx);
    const double eps = 1e-7;
    const double dE =
        (plant_energy(m, d, x + eps * dx, true) - plant_energy(m, d, x - eps * dx, true)) /
        (2.0 * eps);
    // independent: ΔV_i from the tip Jacobians and the box's world twist
    compute_tip_kinematics(m, d, x.head(n));
    const Pose<Spatial> X_WO = pose_from_coordinates<Spatial>(x.segment(o, 7));
    const Eigen::Vector3d v_o = X_WO.R * x.segment<3>(o + 7);
    const Eigen::Vector3d w_o = X_WO.R * x.segment<3>(o + 10);
    double expected = 0.0;
    for (int i = 0; i < 2; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      const auto& J = compute_tip_jacobian(m.arms[iu], d.arms[iu]);
      const Spatial::Motion V_X = J * x.segment(n + 7 * i, 7);
      const Eigen::Vector3d p_i = d.arms[iu].X_W_tip.p;
      Spatial::Motion V_G;
      V_G << v_o + w_o.cross(p_i - X_WO.p), w_o;
      const Spatial::Motion dV = V_G - V_X;
      const Eigen::Matrix3d R_G = (X_WO * m.rigid_object.grasps[iu]).R;
      Spatial::Motion dV_G;
      dV_G << R_G.transpose() * dV.head<3>(), R_G.transpose() * dV.tail<3>();
      expected -= dV_G.cwiseProduct(dV_G).dot(m.rigid_object.grasp_damping);
    }
    ASSERT_LT(expected, -0.1);
    EXPECT_NEAR(dE, expected, 1e-6 * std::abs(expected)) << "trial " << trial;
    worst = std::max(worst, std::abs(dE - expected) / std::abs(expected));
  }
  RecordProperty("worst_relative_difference", sci(worst));
}

// The paper's arms (planar, and as URDF in space) holding a 2 kg planar body through grasp
// springs at rest at q̄(0), the body's frame midway between the tips.
template <class S>
void hold_rigid_body(SystemModelTpl<S>& m, const Eigen::VectorXd& q) {
  SystemDataTpl<S> d(m);
  compute_tip_kinematics(m, d, q);
  Pose<S> X_o = d.arms[0].X_W_tip;
  X_o.p = 0.5 * (d.arms[0].X_W_tip.p + d.arms[1].X_W_tip.p);
  m.object.type = ObjectType::kRigid;
  m.rigid_object.inertia.mass = 2.0;
  m.rigid_object.grasps = {X_o.inverse() * d.arms[0].X_W_tip, X_o.inverse() * d.arms[1].X_W_tip};
  m.sticks.clear();
}

TEST(Plant, PaperArmsHoldingARigidBodyInSpaceAreThePlanarPlant) {
  // The generic rigid-object code, planar (x, y, φ) against spatial (p, quaternion), on the
  // same motion in the plane: ẋ of the arms, ṗ_O and V̇_O agree to round-off (measured 5.3e-15
  // of the largest entry, bound 1e-13).
  SystemModel planar = test::paper_plant();
  SpatialSystemModel spatial = paper_plant_in_space();
  hold_rigid_body(planar, test::paper_q0());
  hold_rigid_body(spatial, test::paper_q0());
  planar.rigid_object.inertia.com = Planar::Vector(0.01, 0.02);
  planar.rigid_object.inertia.I_c(0, 0) = 0.01;
  planar.rigid_object.grasp_stiffness << 3e3, 2e3, 40.0;
  planar.rigid_object.grasp_damping << 30.0, 20.0, 0.5;
  spatial.rigid_object.inertia.com = Spatial::Vector(0.01, 0.02, 0.0);
  spatial.rigid_object.inertia.I_c = Eigen::Vector3d(0.006, 0.007, 0.01).asDiagonal();
  spatial.rigid_object.grasp_stiffness << 3e3, 2e3, 1e3, 10.0, 20.0, 40.0;
  spatial.rigid_object.grasp_damping << 30.0, 20.0, 10.0, 0.1, 0.2, 0.5;
  planar.finalize();
  spatial.finalize();
  ASSERT_EQ(planar.state_size(), 18);
  ASSERT_EQ(spatial.state_size(), 25);
  SystemData pd(planar);
  SpatialSystemData sd(spatial);
  std::mt19937 rng(34);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    Eigen::VectorXd xp(18), xs(25), tau(6), dxp(18), dxs(25);
    xp.head<6>() = test::paper_q0();
    for (int k = 0; k < 6; ++k) {
      xp[k] += 0.02 * u(rng);
      xp[6 + k] = u(rng);
      tau[k] = 20.0 * u(rng);
    }
    SystemData tmp(planar);
    compute_tip_kinematics(planar, tmp, test::paper_q0());
    const Pose<Planar> X_rest = tmp.arms[0].X_W_tip * planar.rigid_object.grasps[0].inverse();
    const double phi = Planar::rotation_log(X_rest.R)[0] + 0.02 * u(rng);
    const Planar::Vector p_o = X_rest.p + Planar::Vector(0.003 * u(rng), 0.003 * u(rng));
    const Planar::Motion V_o(0.2 * u(rng), 0.2 * u(rng), u(rng));
    xp.segment<3>(12) << p_o, phi;
    xp.segment<3>(15) = V_o;
    xs.head<12>() = xp.head<12>();
    xs.segment<7>(12) << p_o, 0.0, std::cos(0.5 * phi), 0.0, 0.0, std::sin(0.5 * phi);
    xs.segment<6>(19) = embed(V_o);
    plant_derivative(planar, pd, xp, tau, dxp);
    plant_derivative(spatial, sd, xs, tau, dxs);
    const double scale = dxp.cwiseAbs().maxCoeff();
    ASSERT_GT(scale, 10.0);
    EXPECT_MATRIX_NEAR(dxs.head<12>(), dxp.head<12>(), 1e-13 * scale) << "trial " << trial;
    EXPECT_MATRIX_NEAR(dxs.segment<2>(12), dxp.segment<2>(12), 1e-13 * scale);
    EXPECT_MATRIX_NEAR(dxs.segment<6>(19), embed(Planar::Motion(dxp.segment<3>(15))),
                       1e-13 * scale);
    // the quaternion turns about z at φ̇
    EXPECT_NEAR(dxs[18], 0.5 * std::cos(0.5 * phi) * dxp[14], 1e-15 * scale);
    worst = std::max(worst, (dxs.head<12>() - dxp.head<12>()).cwiseAbs().maxCoeff() / scale);
    EXPECT_NEAR(sd.grasp_energy, pd.grasp_energy, 1e-12 * (1.0 + pd.grasp_energy));
  }
  RecordProperty("worst_relative_difference", sci(worst));
}

TEST(Plant, ThreePlanarArmsHoldingARigidPlateConserveEnergy) {
  // N = 3 in the plane: the paper's two arms and a third from above, no joint damping, holding
  // a 1.5 kg plate by undamped grasp springs. Same test as for the Pandas, at the larger steps
  // that the slower planar system allows (at 2.5e-5 the drift, 1e-11 J, is round-off): 2.9e-6,
  // 9.5e-8 J of 418 J at h = 5e-4, 2.5e-4 (ratio 30.5).
  SystemModel m;
  ArmModel third = test::paper_arm(0);
  third.base = Vector3(0.3, 1.0, -kPi / 2.0);
  m.arms = {to_chain(test::paper_arm(0)), to_chain(test::paper_arm(1)), to_chain(third)};
  for (ChainModel<Planar>& arm : m.arms) {
    for (ChainJoint<Planar>& j : arm.joints) j.damping = 0.0;
  }
  Eigen::VectorXd q(9);
  q << test::paper_q0(), 0.4, 0.8, 0.6;
  m.finalize();
  SystemData d(m);
  compute_tip_kinematics(m, d, q);
  Pose<Planar> X_o;
  X_o.p = (d.arms[0].X_W_tip.p + d.arms[1].X_W_tip.p + d.arms[2].X_W_tip.p) / 3.0;
  m.object.type = ObjectType::kRigid;
  m.rigid_object.inertia.mass = 1.5;
  m.rigid_object.inertia.com = Planar::Vector(0.01, -0.02);
  m.rigid_object.inertia.I_c(0, 0) = 0.02;
  for (int i = 0; i < 3; ++i) {
    m.rigid_object.grasps.push_back(X_o.inverse() * d.arms[static_cast<std::size_t>(i)].X_W_tip);
  }
  m.rigid_object.grasp_stiffness << 2e3, 2e3, 30.0;
  m.sticks.clear();
  m.finalize();
  ASSERT_EQ(m.state_size(), 24);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(24);
  x0.head<9>() = q;
  x0.segment<9>(9) << 0.3, -0.2, 0.5, -0.4, 0.1, 0.2, 0.6, -0.3, 0.1;
  x0.segment<3>(18) << X_o.p + Planar::Vector(0.004, -0.003), 0.02;
  x0.segment<3>(21) << 0.05, -0.1, 0.3;
  const Drift coarse = energy_drift(m, x0, 5e-4);
  const Drift fine = energy_drift(m, x0, 2.5e-4);
  RecordProperty("energy_drift_relative", sci(fine.drift / fine.scale));
  RecordProperty("drift_ratio", sci(coarse.drift / fine.drift));
  EXPECT_LT(fine.drift, 1e-9 * fine.scale) << "drift " << fine.drift << " J of " << fine.scale;
  EXPECT_GT(coarse.drift / fine.drift, 16.0) << coarse.drift << " J, then " << fine.drift;
}

}  // namespace
}  // namespace coop
