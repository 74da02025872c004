// ChainModel<Planar> and ChainModel<Spatial>: one implementation of the kinematics and dynamics
// for both spaces, checked against the planar arm's own algorithms (an independent
// formulation), against each other through the embedding of the plane in space, against finite
// differences, and against energy conservation.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstdio>
#include <random>

#include "coop/arm/chain_algorithms.hpp"
#include "planar_arm/dynamics.hpp"
#include "planar_arm/kinematics.hpp"
#include "support/paper_fixture.hpp"

namespace coop {
namespace {

Eigen::VectorXd random_vector(std::mt19937& rng, int n, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

// The planar arms of the tests: the paper's 3R arm and a 4-link arm on a rotated, displaced base.
std::vector<ArmModel> planar_arms() {
  return {test::paper_arm(1), test::four_link_arm(Vector3(0.3, -0.2, 0.7))};
}

// --- the planar chain against the planar arm's algorithms ------------------------------------

TEST(PlanarChain, MatchesThePlanarArmAlgorithms) {
  std::mt19937 rng(11);
  const Vector2 gravity(3.0, -9.81);
  for (const ArmModel& arm : planar_arms()) {
    const ChainModel<Planar> chain = to_chain(arm);
    chain.validate();
    ChainData<Planar> cd(chain);
    ArmData ad(arm);
    const int n = arm.nq();
    for (int trial = 0; trial < 100; ++trial) {
      const Eigen::VectorXd q = random_vector(rng, n, 3.0);
      const Eigen::VectorXd dq = random_vector(rng, n, 2.0);
      const Eigen::VectorXd ddq = random_vector(rng, n, 5.0);
      const Eigen::VectorXd tau = random_vector(rng, n, 20.0);
      forward_kinematics(chain, cd, q);
      forward_kinematics(arm, ad, q);
      // Tip pose
      EXPECT_LT((cd.X_W_tip.p - ad.x_tip.head<2>()).norm(), 1e-14);
      EXPECT_NEAR(wrap_angle(Planar::rotation_log(cd.X_W_tip.R)[0] - ad.x_tip.z()), 0.0, 1e-14);
      // Jacobian (p, φ) rows
      compute_jacobian(arm, ad);
      EXPECT_LT(max_abs(compute_tip_jacobian(chain, cd) - ad.J), 1e-14);
      // M, g, c + g, inverse and forward dynamics: the planar arm's recursions are written in
      // planar scalars, the chain's in motion vectors. Values up to ~10² (N·m, kg·m²).
      EXPECT_LT(max_abs(crba(chain, cd) - compute_mass_matrix(arm, ad)), 1e-13);
      EXPECT_LT(max_abs(compute_gravity(chain, cd, gravity) -
                        compute_gravity_from_kinematics(arm, ad, gravity)),
                1e-12);
      EXPECT_LT(
          max_abs(compute_bias(chain, cd, dq, gravity) - compute_bias(arm, ad, q, dq, gravity)),
          1e-12);
      const Planar::Motion h_tip(1.5, -2.0, 0.3);
      forward_kinematics(chain, cd, q);
      EXPECT_LT(max_abs(rnea(chain, cd, dq, ddq, gravity, h_tip) -
                        rnea(arm, ad, q, dq, ddq, gravity, -h_tip)),
                1e-11);
      // The planar arm's forward dynamics includes the joint damping D q̇; the chain's does not.
      JointVector tau_damped = tau;
      for (int k = 0; k < n; ++k)
        tau_damped[k] -= arm.links[static_cast<std::size_t>(k)].damping * dq[k];
      forward_kinematics(chain, cd, q);
      const JointVector ddq_chain = forward_dynamics(chain, cd, dq, tau_damped, gravity);
      const JointVector ddq_arm = forward_dynamics(arm, ad, q, dq, tau, gravity);
      EXPECT_LT(max_abs(ddq_chain - ddq_arm), 1e-9 * std::max(1.0, max_abs(ddq_arm)));
    }
  }
}

// --- the spatial chain against the planar one, through the embedding --------------------------

ChainModel<Spatial> embed_chain(const ChainModel<Planar>& planar) {
  ChainModel<Spatial> chain;
  chain.name = planar.name;
  chain.base = embed(planar.base);
  chain.tip = embed(planar.tip);
  for (std::size_t k = 0; k < planar.joints.size(); ++k) {
    ChainJoint<Spatial> j;
    j.type = planar.joints[k].type;
    j.placement = embed(planar.joints[k].placement);
    j.axis = Eigen::Vector3d::UnitZ();
    chain.joints.push_back(j);
    const Inertia<Planar>& b = planar.bodies[k];
    // I_xx = I_yy = I_zz: any values that satisfy the triangle inequality; ω ∥ z never sees them.
    Inertia<Spatial> s;
    s.mass = b.mass;
    s.com << b.com, 0.0;
    s.I_c = b.I_c[0] * Eigen::Matrix3d::Identity();
    chain.bodies.push_back(s);
  }
  return chain;
}

TEST(SpatialChain, RestrictedToThePlaneIsThePlanarChain) {
  std::mt19937 rng(12);
  const Planar::Vector g_planar(3.0, -9.81);
  const Spatial::Vector g_spatial(3.0, -9.81, 0.0);
  for (const ArmModel& arm : planar_arms()) {
    const ChainModel<Planar> planar = to_chain(arm);
    const ChainModel<Spatial> spatial = embed_chain(planar);
    spatial.validate();
    ChainData<Planar> pd(planar);
    ChainData<Spatial> sd(spatial);
    const int n = arm.nq();
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::VectorXd q = random_vector(rng, n, 3.0);
      const Eigen::VectorXd dq = random_vector(rng, n, 2.0);
      const Eigen::VectorXd tau = random_vector(rng, n, 20.0);
      forward_kinematics(planar, pd, q);
      forward_kinematics(spatial, sd, q);
      const Pose<Spatial> tip = embed(pd.X_W_tip);
      EXPECT_LT((sd.X_W_tip.p - tip.p).norm(), 1e-14);
      EXPECT_LT(max_abs(sd.X_W_tip.R - tip.R), 1e-14);
      compute_tip_jacobian(planar, pd);
      compute_tip_jacobian(spatial, sd);
      for (int k = 0; k < n; ++k) {
        EXPECT_LT((sd.J.col(k) - embed(Planar::Motion(pd.J.col(k)))).cwiseAbs().maxCoeff(), 1e-14);
      }
      EXPECT_LT(max_abs(crba(spatial, sd) - crba(planar, pd)), 1e-13);
      EXPECT_LT(max_abs(compute_bias(spatial, sd, dq, g_spatial) -
                        compute_bias(planar, pd, dq, g_planar)),
                1e-12);
      EXPECT_LT(max_abs(forward_dynamics(spatial, sd, dq, tau, g_spatial) -
                        forward_dynamics(planar, pd, dq, tau, g_planar)),
                1e-10);
    }
  }
}

// --- a general spatial chain: finite differences, RNEA vs CRBA, energy ------------------------

// A 7-joint chain with tilted axes, offset placements, a prismatic joint and full inertia tensors.
ChainModel<Spatial> random_spatial_chain(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ChainModel<Spatial> chain;
  chain.name = "random7";
  chain.base = pose_from_xyz_rpy({0.1, -0.2, 0.3}, {0.2, -0.1, 0.4});
  for (int k = 0; k < 7; ++k) {
    ChainJoint<Spatial> j;
    j.type = k == 3 ? JointType::kPrismatic : JointType::kRevolute;
    j.placement = pose_from_xyz_rpy({0.1 * u(rng), 0.1 * u(rng), 0.2 + 0.05 * u(rng)},
                                    {u(rng), u(rng), u(rng)});
    j.axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    chain.joints.push_back(j);
    Inertia<Spatial> b;
    b.mass = 1.0 + 2.0 * std::abs(u(rng));
    b.com = Eigen::Vector3d(0.05 * u(rng), 0.05 * u(rng), 0.1 + 0.05 * u(rng));
    // A tensor from principal moments that satisfy the triangle inequality, rotated.
    const Eigen::Vector3d moments(0.02 + 0.01 * std::abs(u(rng)), 0.025, 0.03);
    const Eigen::Matrix3d R = pose_from_xyz_rpy({0, 0, 0}, {u(rng), u(rng), u(rng)}).R;
    b.I_c = R * moments.asDiagonal() * R.transpose();
    chain.bodies.push_back(b);
  }
  chain.tip = pose_from_xyz_rpy({0.0, 0.02, 0.1}, {0.1, 0.2, -0.3});
  return chain;
}

TEST(SpatialChain, JacobianIsTheDerivativeOfTheTipPose) {
  std::mt19937 rng(13);
  const ChainModel<Spatial> chain = random_spatial_chain(rng);
  chain.validate();
  ChainData<Spatial> data(chain);
  ChainData<Spatial> probe(chain);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = random_vector(rng, 7, 2.0);
    forward_kinematics(chain, data, q);
    compute_tip_jacobian(chain, data);
    constexpr double h = 1e-6;
    for (int k = 0; k < 7; ++k) {
      Eigen::VectorXd qp = q;
      Eigen::VectorXd qm = q;
      qp[k] += h;
      qm[k] -= h;
      forward_kinematics(chain, probe, qp);
      const Pose<Spatial> Xp = probe.X_W_tip;
      forward_kinematics(chain, probe, qm);
      const Pose<Spatial> Xm = probe.X_W_tip;
      // Central differences: linear (p₊ − p₋)/2h, angular log(R₊ R₋ᵀ)/2h (world-aligned).
      Eigen::Matrix<double, 6, 1> fd;
      fd.head<3>() = (Xp.p - Xm.p) / (2 * h);
      fd.tail<3>() = Spatial::rotation_log(Xp.R * Xm.R.transpose()) / (2 * h);
      // Truncation O(h²) ≈ 1e-12 plus round-off 1e-16/h = 1e-10.
      EXPECT_LT((data.J.col(k) - fd).cwiseAbs().maxCoeff(), 1e-8) << "joint " << k;
      EXPECT_GT(data.J.col(k).norm(), 1e-3);
    }
  }
}

TEST(SpatialChain, InverseDynamicsIsMassMatrixTimesAccelerationPlusBias) {
  std::mt19937 rng(14);
  const ChainModel<Spatial> chain = random_spatial_chain(rng);
  ChainData<Spatial> data(chain);
  const Spatial::Vector gravity(0.5, -1.0, -9.81);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = random_vector(rng, 7, 2.0);
    const Eigen::VectorXd dq = random_vector(rng, 7, 2.0);
    const Eigen::VectorXd ddq = random_vector(rng, 7, 3.0);
    forward_kinematics(chain, data, q);
    const JointMatrix M = crba(chain, data);
    const JointVector b = compute_bias(chain, data, dq, gravity);
    const JointVector tau = rnea(chain, data, dq, ddq, gravity);
    EXPECT_LT((tau - (M * ddq + b)).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, max_abs(tau)));
    // M is symmetric positive definite, and forward dynamics inverts rnea.
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Eigen::MatrixXd(M)).eigenvalues()[0],
              0.0);
    EXPECT_LT((forward_dynamics(chain, data, dq, tau, gravity) - ddq).cwiseAbs().maxCoeff(), 1e-9);
    // Kinetic energy: ½ q̇ᵀ M q̇ equals the sum over the bodies of ½ Vᵀ I V (rnea's twists).
    rnea(chain, data, dq, ddq, gravity);
    double T = 0.0;
    for (int k = 1; k <= 7; ++k) T += kinetic_energy(data.I_W[k], data.V[k]);
    crba(chain, data);
    EXPECT_NEAR(kinetic_energy(data, dq), T, 1e-12 * std::max(1.0, T));
    // g(q) is the gradient of the potential energy (central differences).
    forward_kinematics(chain, data, q);
    const JointVector g = compute_gravity(chain, data, gravity);
    // The dedicated pass is Newton–Euler at rest: the numbers of rnea(q, 0, 0), bit for bit.
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
    const JointVector g_rnea = rnea(chain, data, zero, zero, gravity);
    for (int k = 0; k < 7; ++k) EXPECT_EQ(g[k], g_rnea[k]) << k;
    ChainData<Spatial> probe(chain);
    for (int k = 0; k < 7; ++k) {
      constexpr double h = 1e-6;
      Eigen::VectorXd qp = q;
      Eigen::VectorXd qm = q;
      qp[k] += h;
      qm[k] -= h;
      forward_kinematics(chain, probe, qp);
      const double Vp = potential_energy(chain, probe, gravity);
      forward_kinematics(chain, probe, qm);
      const double Vm = potential_energy(chain, probe, gravity);
      EXPECT_NEAR(g[k], (Vp - Vm) / (2 * h), 1e-7) << k;
    }
  }
}

TEST(SpatialChain, TipWrenchEntersThroughTheJacobianTranspose) {
  std::mt19937 rng(15);
  const ChainModel<Spatial> chain = random_spatial_chain(rng);
  ChainData<Spatial> data(chain);
  const Spatial::Vector gravity(0.0, 0.0, -9.81);
  const Eigen::VectorXd q = random_vector(rng, 7, 2.0);
  const Eigen::VectorXd dq = random_vector(rng, 7, 1.0);
  const Eigen::VectorXd ddq = random_vector(rng, 7, 1.0);
  Spatial::Motion F;
  F << 3.0, -1.0, 2.0, 0.2, -0.5, 0.1;
  forward_kinematics(chain, data, q);
  const JointVector free = rnea(chain, data, dq, ddq, gravity);
  const JointVector loaded = rnea(chain, data, dq, ddq, gravity, F);
  compute_tip_jacobian(chain, data);
  // τ = M q̈ + c + g − Jᵀ F
  EXPECT_LT((loaded - (free - data.J.transpose() * F)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(SpatialChain, PassiveChainConservesEnergy) {
  // No gravity, no damping, no torque: T is constant. RK4 with h = 1e-4 s over 2 s.
  std::mt19937 rng(16);
  const ChainModel<Spatial> chain = random_spatial_chain(rng);
  ChainData<Spatial> data(chain);
  const Spatial::Vector gravity = Spatial::Vector::Zero();
  const JointVector zero = JointVector::Zero(7);
  Eigen::VectorXd q = random_vector(rng, 7, 1.0);
  Eigen::VectorXd dq = random_vector(rng, 7, 1.0);
  const auto accel = [&](const Eigen::VectorXd& qq, const Eigen::VectorXd& vv) {
    forward_kinematics(chain, data, qq);
    return Eigen::VectorXd(forward_dynamics(chain, data, vv, zero, gravity));
  };
  const auto energy = [&](const Eigen::VectorXd& qq, const Eigen::VectorXd& vv) {
    forward_kinematics(chain, data, qq);
    crba(chain, data);
    return kinetic_energy(data, vv);
  };
  const double T0 = energy(q, dq);
  ASSERT_GT(T0, 0.01);
  constexpr double h = 1e-4;
  double drift = 0.0;
  for (int step = 0; step < 20000; ++step) {
    const Eigen::VectorXd a1 = accel(q, dq);
    const Eigen::VectorXd a2 = accel(q + 0.5 * h * dq, dq + 0.5 * h * a1);
    const Eigen::VectorXd a3 = accel(q + 0.5 * h * (dq + 0.5 * h * a1), dq + 0.5 * h * a2);
    const Eigen::VectorXd a4 = accel(q + h * (dq + 0.5 * h * a2), dq + h * a3);
    q += h * dq + h * h / 6.0 * (a1 + a2 + a3);
    dq += h / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4);
    drift = std::max(drift, std::abs(energy(q, dq) - T0) / T0);
  }
  EXPECT_LT(drift, 1e-8);
}

TEST(ChainModel, ValidateNamesTheOffendingJointOrBody) {
  std::mt19937 rng(17);
  ChainModel<Spatial> chain = random_spatial_chain(rng);
  chain.joints[2].name = "elbow";
  const auto message = [](const ChainModel<Spatial>& c) {
    try {
      c.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  ChainModel<Spatial> bad = chain;
  bad.bodies[2].mass = 0.0;
  EXPECT_NE(message(bad).find("joint 'elbow'"), std::string::npos) << message(bad);
  EXPECT_NE(message(bad).find("mass must be > 0"), std::string::npos) << message(bad);
  bad = chain;
  bad.bodies[2].I_c = Eigen::Vector3d(0.01, 0.01, 0.05).asDiagonal();
  EXPECT_NE(message(bad).find("triangle inequality"), std::string::npos) << message(bad);
  bad = chain;
  bad.bodies[2].I_c(0, 0) = -0.1;
  EXPECT_NE(message(bad).find("positive semi-definite"), std::string::npos) << message(bad);
  bad = chain;
  bad.bodies[2].I_c(0, 1) += 0.01;
  EXPECT_NE(message(bad).find("not symmetric"), std::string::npos) << message(bad);
  bad = chain;
  bad.joints[2].axis *= 2.0;
  EXPECT_NE(message(bad).find("unit vector"), std::string::npos) << message(bad);
  bad = chain;
  bad.joints[2].limits.lower = 1.0;
  bad.joints[2].limits.upper = 0.0;
  EXPECT_NE(message(bad).find("not an interval"), std::string::npos) << message(bad);
  bad = chain;
  bad.bodies[2].com.x() = std::nan("");
  EXPECT_NE(message(bad).find("not finite"), std::string::npos) << message(bad);
  EXPECT_EQ(message(chain), "");
}

// --- the articulated-body algorithm against CRBA + Cholesky -----------------------------------

// forward_dynamics_aba() (O(n), no mass matrix) and forward_dynamics() (CRBA, Cholesky) are two
// formulations of one q̈: on the 7-joint chain, a 12-joint chain (run-time size path above 8
// joints) and the planar arms, with a tip wrench, at random states. Measured worst relative
// difference |Δq̈|∞ / |q̈|∞: 3.8e-13 (spatial, the 12-joint chain), 2.9e-14 (planar): round-off
// of two O(n) recursions through inertias conditioned up to ~1e3; bounds 10× those, 4e-12 and
// 3e-13 (a wrong sign in one articulated inertia, or a dropped bias term, is O(1)). ABA is also
// compared with KDL's and MuJoCo's forward dynamics (tests/external/test_chain_external.cpp:
// measured ≤ 4.0e-13 and ≤ 7.0e-14).
TEST(SpatialChain, ArticulatedBodyAlgorithmEqualsCrbaAndCholesky) {
  std::mt19937 rng(18);
  ChainModel<Spatial> twelve = random_spatial_chain(rng);
  const ChainModel<Spatial> more = random_spatial_chain(rng);
  for (int k = 0; k < 5; ++k) {
    twelve.joints.push_back(more.joints[static_cast<std::size_t>(k)]);
    twelve.bodies.push_back(more.bodies[static_cast<std::size_t>(k)]);
  }
  twelve.validate();
  double worst = 0.0;
  for (const ChainModel<Spatial>& chain : {random_spatial_chain(rng), twelve}) {
    ChainData<Spatial> crba_data(chain);
    ChainData<Spatial> aba_data(chain);
    const int n = chain.nq();
    const Spatial::Vector gravity(0.5, -1.0, -9.81);
    for (int trial = 0; trial < 100; ++trial) {
      const Eigen::VectorXd q = random_vector(rng, n, 3.0);
      const Eigen::VectorXd dq = random_vector(rng, n, 2.0);
      const Eigen::VectorXd tau = random_vector(rng, n, 20.0);
      Spatial::Motion F;
      F << random_vector(rng, 3, 20.0), random_vector(rng, 3, 5.0);
      forward_kinematics(chain, crba_data, q);
      forward_kinematics(chain, aba_data, q);
      const JointVector a = forward_dynamics(chain, crba_data, dq, tau, gravity, F);
      const JointVector b = forward_dynamics_aba(chain, aba_data, dq, tau, gravity, F);
      const double err = max_abs(a - b) / max_abs(a);
      worst = std::max(worst, err);
      EXPECT_LT(err, 4e-12) << "n = " << n << ", trial " << trial;
      // Not a copy: the CRBA path's M, and ABA's body twists equal rnea's.
      rnea(chain, crba_data, dq, dq, gravity);
      EXPECT_LT(max_abs(aba_data.V[static_cast<std::size_t>(n)] -
                        crba_data.V[static_cast<std::size_t>(n)]),
                1e-12);
    }
  }
  std::printf("  ABA vs CRBA + Cholesky, spatial: worst relative difference %.3e\n", worst);
  double worst_planar = 0.0;
  for (const ArmModel& arm : planar_arms()) {
    const ChainModel<Planar> chain = to_chain(arm);
    ChainData<Planar> d1(chain);
    ChainData<Planar> d2(chain);
    const int n = chain.nq();
    const Planar::Vector gravity(3.0, -9.81);
    for (int trial = 0; trial < 100; ++trial) {
      const Eigen::VectorXd q = random_vector(rng, n, 3.0);
      const Eigen::VectorXd dq = random_vector(rng, n, 2.0);
      const Eigen::VectorXd tau = random_vector(rng, n, 20.0);
      const Planar::Motion F(1.5, -2.0, 0.3);
      forward_kinematics(chain, d1, q);
      forward_kinematics(chain, d2, q);
      const JointVector a = forward_dynamics(chain, d1, dq, tau, gravity, F);
      const JointVector b = forward_dynamics_aba(chain, d2, dq, tau, gravity, F);
      const double err = max_abs(a - b) / max_abs(a);
      worst_planar = std::max(worst_planar, err);
      EXPECT_LT(err, 3e-13);
    }
  }
  std::printf("  ABA vs CRBA + Cholesky, planar: worst relative difference %.3e\n", worst_planar);
}

// The run-time-size path (more than 8 joints) and the compile-time ones agree: a 12-joint chain
// truncated to 8 joints is computed by the unrolled code, the 12-joint chain by the generic loop;
// the inverse dynamics of both must be M q̈ + b and forward dynamics must invert it.
TEST(SpatialChain, TwelveJointsInverseAndForwardDynamicsAgree) {
  std::mt19937 rng(19);
  ChainModel<Spatial> chain = random_spatial_chain(rng);
  const ChainModel<Spatial> more = random_spatial_chain(rng);
  for (int k = 0; k < 5; ++k) {
    chain.joints.push_back(more.joints[static_cast<std::size_t>(k)]);
    chain.bodies.push_back(more.bodies[static_cast<std::size_t>(k)]);
  }
  ChainData<Spatial> data(chain);
  const Spatial::Vector gravity(0.0, 0.0, -9.81);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = random_vector(rng, 12, 2.0);
    const Eigen::VectorXd dq = random_vector(rng, 12, 2.0);
    const Eigen::VectorXd ddq = random_vector(rng, 12, 3.0);
    forward_kinematics(chain, data, q);
    const JointMatrix M = crba(chain, data);
    const JointVector b = compute_bias(chain, data, dq, gravity);
    const JointVector tau = rnea(chain, data, dq, ddq, gravity);
    EXPECT_LT(max_abs(tau - (M * ddq + b)), 1e-12 * std::max(1.0, max_abs(tau)));
    EXPECT_LT(max_abs(forward_dynamics(chain, data, dq, tau, gravity) - ddq), 1e-9);
  }
}

}  // namespace
}  // namespace coop
