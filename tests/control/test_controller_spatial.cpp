// The controllers over SE(3) and N arms (include/coop/control/controller.hpp): scheme 1 on
// spatial arms against the planar controller and against an independent formulation.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/QR>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <utility>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/arm/urdf.hpp"
#include "coop/control/controller.hpp"
#include "coop/sim/plant.hpp"
#include "support/compare.hpp"
#include "support/paper_fixture.hpp"
#include "support/spatial_fixture.hpp"

namespace coop {
namespace {

// The paper's system through the spatial path: the 3R arms from robots/paper_3r.urdf (revolute
// z joints), the planar sticks and task embedded in space, gravity (0, −9.81, 0).
SpatialControllerSetup paper_in_space(const ControllerSetup& planar) {
  SpatialControllerSetup s;
  UrdfOptions second;
  second.placement = Pose<Spatial>::translation(Spatial::Vector(0.6, 0.0, 0.0));
  s.model.arms = {load_urdf(test::robots_dir() + "paper_3r.urdf", {}),
                  load_urdf(test::robots_dir() + "paper_3r.urdf", second)};
  s.model.gravity = Spatial::Vector(0.0, -9.81, 0.0);
  SystemModel m = planar.model;
  m.finalize();
  for (const Pose<Planar>& stick : m.sticks) s.model.sticks.push_back(embed(stick));
  const ObjectTask<Planar> task = object_task_from(planar.reference.task, m);
  ObjectTask<Spatial> spatial;
  spatial.trajectory.start = embed(task.trajectory.start);
  for (const PoseWaypoint<Planar>& w : task.trajectory.waypoints) {
    spatial.trajectory.waypoints.push_back({embed(w.pose), w.duration});
  }
  for (const Pose<Planar>& G : task.grasps) spatial.grasps.push_back(embed(G));
  s.task = spatial;
  // Seeds of the inverse kinematics: q̄(0) of the closed form (the paper's elbows).
  const Eigen::VectorXd q0 = test::paper_q0();
  s.inversion.seeds = {q0.head<3>(), q0.tail<3>()};
  return s;
}

// Planar gains (k_x, k_y, k_θ) per block → spatial (k_x, k_y, k_z, k_ωx, k_ωy, k_ωz), the
// out-of-plane entries large so that any out-of-plane error they saw would show in τ.
Eigen::VectorXd embed_gains(const Eigen::VectorXd& k) {
  Eigen::VectorXd out(12);
  for (int b = 0; b < 2; ++b) {
    out.segment<6>(6 * b) << k[3 * b], k[3 * b + 1], 1e5, 1e5, 1e5, k[3 * b + 2];
  }
  return out;
}

// Catches any frame, sign or ordering error of the spatial path that the plane cannot hide:
// the spatial U, the log-map errors, the stick Jacobians, the SE(3) task and gravity.
TEST(SpatialController, PlanarArmsInSpaceGiveThePlanarTorques) {
  const ControllerSetup planar = test::paper_controller_setup();
  const SpatialControllerSetup spatial = paper_in_space(planar);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (ControllerType type :
       {ControllerType::kNone, ControllerType::kGravity, ControllerType::kObjectSpace,
        ControllerType::kJointSpace, ControllerType::kObjectSpaceTaskSpec}) {
    ControllerParams p = test::paper_params(type);
    ControllerParams ps = p;
    if (type == ControllerType::kObjectSpace || type == ControllerType::kObjectSpaceTaskSpec) {
      ps.kp = embed_gains(p.kp);
      ps.kd = embed_gains(p.kd);
    }
    auto c = make_configured_controller(planar, p);
    auto cs = make_configured_controller(spatial, ps);
    double worst = 0.0;
    double worst_abs = 0.0;
    for (int k = 0; k < 200; ++k) {
      Eigen::VectorXd q = test::paper_q0();
      Eigen::VectorXd dq(6);
      for (int j = 0; j < 6; ++j) {
        q[j] += 0.2 * u(rng);
        dq[j] = u(rng);
      }
      const double t = 1.5 * (u(rng) + 1.0);
      Eigen::VectorXd tau(6);
      Eigen::VectorXd tau_s(6);
      ASSERT_EQ(c->update(t, q, dq, tau), Status::kOk);
      ASSERT_EQ(cs->update(t, q, dq, tau_s), Status::kOk);
      worst = std::max(worst, (tau_s - tau).cwiseAbs().maxCoeff() / (1.0 + tau.norm()));
      worst_abs = std::max(worst_abs, (tau_s - tau).cwiseAbs().maxCoeff());
    }
    if (type == ControllerType::kJointSpace || type == ControllerType::kObjectSpaceTaskSpec) {
      // q̄ from the spatial inverse kinematics against the planar closed form: equal to the
      // solver's tolerance on the pose, 1e-12, times |J⁻¹| ≤ 10 on these postures, which K_P
      // turns into ≤ K_P · 1e-11. Measured 9.6e-8 N·m (joint_space, bound 2.5e-7) and 8.1e-8
      // (object_space_task_spec); a wrong stick or branch is O(10) N·m.
      EXPECT_LT(worst_abs, p.kp.maxCoeff() * 1e-11) << to_string(type);
    } else {
      // Measured: 0 (none, gravity) and 1.9e-16 relative (object_space: round-off of the log
      // maps and 6-D products); a wrong sign or frame anywhere is O(1).
      EXPECT_LT(worst, 1e-14) << to_string(type);
    }
  }
}

// Independent formulation of scheme 1 for two spatial arms (docs/model.md §4.1, §6), written
// with Eigen's AngleAxis and finite differences instead of coop's U, log map and Jacobians:
//   R_a = R_1 exp(½ log(R_1ᵀ R_2)), p_a = ½(p_1 + p_2);  X_r = (p_2 − p_1, R_2 R_1ᵀ)
//   e = (p̄ − p, log(R̄ Rᵀ)) for a and r;  v_a = ½(v_1 + v_2), v_r = v_2 − v_1
//   h_o = K_P e + K_D (v̄_o − v_o);  h_1s = ½ h_a − h_r, h_2s = ½ h_a + h_r  (h_s = U h_o)
//   τ_i = J_isᵀ h_is + g_i, with J_is δq the twist of X_is(q + ε δq).
Eigen::Vector3d log3(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

struct StickTips {
  Pose<Spatial> X[2];
};

StickTips stick_tips(const SpatialSystemModel& m, const Eigen::VectorXd& q) {
  StickTips out;
  for (int i = 0; i < 2; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    ChainData<Spatial> d(m.arms[iu]);
    forward_kinematics(m.arms[iu], d, q.segment(7 * i, 7));
    out.X[i] = d.X_W_tip * m.sticks[iu];
  }
  return out;
}

// The twist (v, ω) of the stick tips when q moves along dq: central differences, h = 1e-6.
Eigen::Matrix<double, 12, 1> stick_twists(const SpatialSystemModel& m, const Eigen::VectorXd& q,
                                          const Eigen::VectorXd& dq) {
  const double h = 1e-6;
  const StickTips p = stick_tips(m, q + h * dq);
  const StickTips n = stick_tips(m, q - h * dq);
  const StickTips c = stick_tips(m, q);
  Eigen::Matrix<double, 12, 1> V;
  for (int i = 0; i < 2; ++i) {
    V.segment<3>(6 * i) = (p.X[i].p - n.X[i].p) / (2 * h);
    const Eigen::Matrix3d W = (p.X[i].R - n.X[i].R) / (2 * h) * c.X[i].R.transpose();
    V.segment<3>(6 * i + 3) =
        0.5 * Eigen::Vector3d(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1));
  }
  return V;
}

Eigen::VectorXd independent_scheme_1(const SpatialControllerSetup& s, const ControllerParams& p,
                                     double t, const Eigen::VectorXd& q,
                                     const Eigen::VectorXd& dq) {
  const SpatialSystemModel& m = s.model;
  const StickTips X = stick_tips(m, q);
  const ObjectSample<Spatial> o = evaluate(s.task->trajectory, t);
  // Identity grasps: both reference stick tips are X̄_o, so X̄_a = X̄_o, X̄_r = identity, and
  // both reference twists are (v̄_o, ω̄_o) at p̄_o: v̄_a = V̄_o, v̄_r = 0.
  const Eigen::Matrix3d R_a =
      X.X[0].R * Eigen::AngleAxisd(0.5 * Eigen::AngleAxisd(X.X[0].R.transpose() * X.X[1].R).angle(),
                                   Eigen::AngleAxisd(X.X[0].R.transpose() * X.X[1].R).axis())
                     .toRotationMatrix();
  const Eigen::Vector3d p_a = 0.5 * (X.X[0].p + X.X[1].p);
  Eigen::Matrix<double, 12, 1> e;
  e << o.X.p - p_a, log3(o.X.R * R_a.transpose()), -(X.X[1].p - X.X[0].p),
      log3((X.X[1].R * X.X[0].R.transpose()).transpose());
  const Eigen::Matrix<double, 12, 1> v_s = stick_twists(m, q, dq);
  Eigen::Matrix<double, 12, 1> v_o;
  v_o << 0.5 * (v_s.head<6>() + v_s.tail<6>()), v_s.tail<6>() - v_s.head<6>();
  Eigen::Matrix<double, 12, 1> v_o_ref;
  v_o_ref << o.V, Eigen::Matrix<double, 6, 1>::Zero();
  const Eigen::Matrix<double, 12, 1> h_o = p.kp.cwiseProduct(e) + p.kd.cwiseProduct(v_o_ref - v_o);
  Eigen::Matrix<double, 12, 1> h_s;
  h_s << 0.5 * h_o.head<6>() - h_o.tail<6>(), 0.5 * h_o.head<6>() + h_o.tail<6>();
  Eigen::VectorXd tau(14);
  for (int j = 0; j < 14; ++j) {
    tau[j] = h_s.dot(stick_twists(m, q, Eigen::VectorXd::Unit(14, j)));
  }
  for (int i = 0; i < 2; ++i) {
    ChainData<Spatial> d(m.arms[static_cast<std::size_t>(i)]);
    forward_kinematics(m.arms[static_cast<std::size_t>(i)], d, q.segment(7 * i, 7));
    tau.segment(7 * i, 7) += compute_gravity(m.arms[static_cast<std::size_t>(i)], d, m.gravity);
  }
  return tau;
}

TEST(SpatialController, TwoPandasMatchAnIndependentFormulation) {
  const SpatialControllerSetup s = test::two_pandas_setup();
  const test::TwoPandas pandas = test::two_pandas();
  const ControllerParams p = test::spatial_object_space_params();
  auto c = make_configured_controller(s, p);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  for (int k = 0; k < 50; ++k) {
    Eigen::VectorXd q = pandas.q_nominal;
    Eigen::VectorXd dq(14);
    for (int j = 0; j < 14; ++j) {
      q[j] += 0.15 * u(rng);
      dq[j] = 0.5 * u(rng);
    }
    const double t = 1.25 * (u(rng) + 1.0);
    Eigen::VectorXd tau(14);
    ASSERT_EQ(c->update(t, q, dq, tau), Status::kOk);
    const Eigen::VectorXd expected = independent_scheme_1(s, p, t, q, dq);
    worst = std::max(worst, (tau - expected).cwiseAbs().maxCoeff());
  }
  // The finite-difference twists are accurate to ~1e-10 (h = 1e-6, round-off eps/h), times
  // wrenches of O(10³) N: ~1e-7 N·m; measured 6.8e-8 N·m. A transposed rotation or a wrong U
  // block is O(1) N·m.
  EXPECT_LT(worst, 5e-7);
}

// At the nominal grasp, at rest on the start of the task, the error and the twists vanish and
// scheme 1 commands exactly g(q), for two spatial arms and for three planar arms.
TEST(SpatialController, NominalGraspAtRestCommandsGravityOnly) {
  const SpatialControllerSetup s = test::two_pandas_setup();
  const test::TwoPandas pandas = test::two_pandas();
  auto c = make_configured_controller(s, test::spatial_object_space_params());
  auto g = make_configured_controller(s, ControllerParams{ControllerType::kGravity, {}, {}});
  Eigen::VectorXd tau(14);
  Eigen::VectorXd tau_g(14);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(14);
  ASSERT_EQ(c->update(0.0, pandas.q_nominal, zero, tau), Status::kOk);
  ASSERT_EQ(g->update(0.0, pandas.q_nominal, zero, tau_g), Status::kOk);
  // Error of the stick construction X_tip⁻¹ X_o composed back: ~1e-16 m and rad, times gains
  // ≤ 3000: ~1e-12 N·m.
  EXPECT_MATRIX_NEAR(tau, tau_g, 1e-10);
  // … and a displaced object (t = 2 s, the goal) pulls: τ ≠ g.
  ASSERT_EQ(c->update(2.0, pandas.q_nominal, zero, tau), Status::kOk);
  EXPECT_GT((tau - tau_g).norm(), 10.0);

  // Three planar arms (N = 3 takes the Karcher mean of the stick-tip rotations).
  ControllerSetup planar;
  planar.model.arms = {test::paper_arm(0), test::paper_arm(1),
                       test::four_link_arm(Vector3(0.3, 1.2, -kPi / 2))};
  planar.model.sticks = {planar_pose(0.1, 0.0, 0.0), planar_pose(0.1, 0.02, kPi),
                         planar_pose(-0.05, 0.08, 1.0)};
  planar.model.finalize();
  Eigen::VectorXd q(10);
  q << test::paper_q0(), 0.2, 0.5, -0.3, 0.4;
  SystemData d(planar.model);
  compute_stick_kinematics(planar.model, d, q);
  ObjectTask<Planar> task;
  task.trajectory.start = d.X_s[0];  // any object frame; the grasps place the stick tips
  for (const Pose<Planar>& X : d.X_s) task.grasps.push_back(d.X_s[0].inverse() * X);
  planar.task = task;
  ControllerParams p;
  p.type = ControllerType::kObjectSpace;
  p.kp = Eigen::VectorXd::Constant(9, 2000.0);
  p.kd = Eigen::VectorXd::Constant(9, 100.0);
  auto c3 = make_configured_controller(planar, p);
  auto g3 = make_configured_controller(planar, ControllerParams{ControllerType::kGravity, {}, {}});
  Eigen::VectorXd tau3(10);
  Eigen::VectorXd tau3_g(10);
  ASSERT_EQ(c3->update(0.0, q, Eigen::VectorXd::Zero(10), tau3), Status::kOk);
  ASSERT_EQ(g3->update(0.0, q, Eigen::VectorXd::Zero(10), tau3_g), Status::kOk);
  EXPECT_MATRIX_NEAR(tau3, tau3_g, 1e-10);
  q[7] += 0.01;  // arm 3 moves off the grasp: the controller resists
  ASSERT_EQ(c3->update(0.0, q, Eigen::VectorXd::Zero(10), tau3), Status::kOk);
  ASSERT_EQ(g3->update(0.0, q, Eigen::VectorXd::Zero(10), tau3_g), Status::kOk);
  EXPECT_LT((tau3 - tau3_g)[7], -1.0);
}

TEST(SpatialController, BadSetupsSayWhatIsExpected) {
  SpatialControllerSetup s = test::two_pandas_setup();
  ControllerParams p = test::spatial_object_space_params();
  p.kp.resize(6);
  try {
    make_configured_controller(s, p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("kp needs 12 values, got 6"), std::string::npos)
        << e.what();
  }
  p = test::spatial_object_space_params();
  s.task.reset();
  EXPECT_THROW(make_configured_controller(s, p), std::invalid_argument);
  s = test::two_pandas_setup();
  s.task->grasps.resize(3);
  EXPECT_THROW(make_configured_controller(s, p), std::invalid_argument);
  s = test::two_pandas_setup();
  for (ControllerType type : {ControllerType::kJointSpace, ControllerType::kObjectSpaceTaskSpec}) {
    ControllerParams j;
    j.type = type;
    j.kp = Eigen::VectorXd::Constant(type == ControllerType::kJointSpace ? 14 : 12, 1.0);
    j.kd = j.kp;
    s.inversion.seeds.clear();
    try {
      make_configured_controller(s, j);  // no seed postures
      FAIL() << to_string(type);
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("0 seed postures for 2 arms"), std::string::npos)
          << e.what();
    }
    SpatialControllerSetup seeded = s;
    seeded.inversion.seeds = {test::panda_posture(), JointVector::Zero(6)};
    try {
      make_configured_controller(seeded, j);
      FAIL() << to_string(type);
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("arm 2"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("needs 7 finite values, got 6"), std::string::npos)
          << e.what();
    }
  }
}

// --- scheme 1's null-space posture term on redundant arms (docs/model.md §6.1) ----------------

ControllerParams null_space_params(double kn, double dn) {
  ControllerParams p = test::spatial_object_space_params();
  p.null_space_kp = kn;
  p.null_space_kd = dn;
  return p;
}

TEST(SpatialController, NullSpaceTermIsTheProjectedPostureTorque) {
  // Δτ_i = τ(k_n, d_n) − τ(0, 0) equals Nᵢᵀ τ_0 with N_i = I − J_is⁺ J_is from Eigen's
  // complete orthogonal decomposition (an independent pseudo-inverse), τ_0 = k_n (q_n − q) −
  // d_n q̇; and J_is Δτ_i = 0: no wrench at the stick tip, so scheme 1's wrenches are untouched.
  const SpatialControllerSetup s = test::two_pandas_setup();
  auto plain = make_configured_controller(s, null_space_params(0.0, 0.0));
  auto with = make_configured_controller(s, null_space_params(30.0, 4.0));
  SpatialSystemModel m = s.model;
  m.finalize();
  SpatialSystemData d(m);
  std::mt19937 rng(51);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::VectorXd q_n = test::two_pandas().q_nominal;  // = the seeds
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd q = q_n, dq(14), tau(14), tau_n(14);
    for (int k = 0; k < 14; ++k) {
      q[k] += 0.2 * u(rng);
      dq[k] = u(rng);
    }
    const double t = 0.04 * trial;
    ASSERT_EQ(plain->update(t, q, dq, tau), Status::kOk);
    ASSERT_EQ(with->update(t, q, dq, tau_n), Status::kOk);
    compute_stick_kinematics(m, d, q);
    for (int i = 0; i < 2; ++i) {
      const Eigen::MatrixXd J = d.J_s[static_cast<std::size_t>(i)];
      const Eigen::VectorXd tau_0 = 30.0 * (q_n - q).segment(7 * i, 7) - 4.0 * dq.segment(7 * i, 7);
      const Eigen::MatrixXd N =
          Eigen::MatrixXd::Identity(7, 7) -
          Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(J).pseudoInverse() * J;
      const Eigen::VectorXd expected = N.transpose() * tau_0;
      const Eigen::VectorXd delta = (tau_n - tau).segment(7 * i, 7);
      ASSERT_GT(delta.norm(), 1e-3);  // one-dimensional null space: often small
      EXPECT_MATRIX_NEAR(delta, expected, 1e-12 * tau_0.norm()) << "trial " << trial;
      EXPECT_MATRIX_NEAR(Eigen::VectorXd(J * delta), Eigen::VectorXd::Zero(6),
                         1e-12 * tau_0.norm() * J.norm());
    }
  }
}

TEST(SpatialController, NullSpaceTermLeavesArmsWithoutRedundancyAlone) {
  // The paper's 3R arms in the plane (nq = kDim = 3) have no self-motion: the gains change
  // nothing, bit for bit.
  ControllerSetup s = test::paper_controller_setup();
  const Eigen::VectorXd q0 = test::paper_q0();
  s.inversion.seeds = {q0.head<3>(), q0.tail<3>()};
  ControllerParams p = test::paper_params(ControllerType::kObjectSpace);
  auto plain = make_configured_controller(s, p);
  p.null_space_kp = 30.0;
  p.null_space_kd = 4.0;
  auto with = make_configured_controller(s, p);
  const Eigen::VectorXd dq = Eigen::VectorXd::Constant(6, 0.3);
  Eigen::VectorXd a(6), b(6);
  ASSERT_EQ(plain->update(0.5, q0, dq, a), Status::kOk);
  ASSERT_EQ(with->update(0.5, q0, dq, b), Status::kOk);
  EXPECT_EQ(a, b);
}

TEST(SpatialController, NullSpaceGainsAreChecked) {
  SpatialControllerSetup s = test::two_pandas_setup();
  EXPECT_THROW(make_configured_controller(s, null_space_params(-1.0, 0.0)), std::invalid_argument);
  ControllerParams j = test::spatial_joint_space_params();
  j.null_space_kd = 1.0;  // scheme 2 holds every joint already
  EXPECT_THROW(make_configured_controller(s, j), std::invalid_argument);
  ControllerParams three = test::spatial_task_spec_params();
  three.null_space_kp = 10.0;
  three.null_space_kd = -1.0;
  EXPECT_THROW(make_configured_controller(s, three), std::invalid_argument);
  three.null_space_kd = 1.0;
  EXPECT_NO_THROW(make_configured_controller(s, three));
  s.inversion.seeds.clear();  // k_n needs the posture
  EXPECT_THROW(make_configured_controller(s, null_space_params(10.0, 1.0)), std::invalid_argument);
  EXPECT_NO_THROW(make_configured_controller(s, null_space_params(0.0, 1.0)));  // damping only
}

TEST(SpatialController, SchemeThreeNullSpaceTermIsTheProjectedJointError) {
  // Scheme 3 (docs/model.md §6.1): Δτ_i = τ(k_n, d_n) − τ(0, 0) equals N_iᵀ (k_n (q̄ − q) +
  // d_n (q̄̇ − q̇)), N_i from Eigen's complete orthogonal decomposition. q̄ − q and q̄̇ − q̇ are read
  // from scheme 2 with unit gains (τ_2 − g = q̄ − q for K_P = I, K_D = 0, and q̄̇ − q̇ for K_P = 0,
  // K_D = I), the same joint reference by another controller. Catches the rate term's sign, the
  // posture of scheme 1 (seeds) used instead of q̄, and a missing projection.
  const SpatialControllerSetup s = test::two_pandas_setup();
  ControllerParams p = test::spatial_task_spec_params();
  auto plain = make_configured_controller(s, p);
  p.null_space_kp = 30.0;
  p.null_space_kd = 4.0;
  auto with = make_configured_controller(s, p);
  ControllerParams gravity;
  gravity.type = ControllerType::kGravity;
  auto g = make_configured_controller(s, gravity);
  ControllerParams unit_p = test::spatial_joint_space_params();
  unit_p.kp.setOnes();
  unit_p.kd.setZero();
  ControllerParams unit_d = unit_p;
  unit_d.kp.setZero();
  unit_d.kd.setOnes();
  auto e_of = make_configured_controller(s, unit_p);
  auto de_of = make_configured_controller(s, unit_d);
  SpatialSystemModel m = s.model;
  m.finalize();
  SpatialSystemData d(m);
  std::mt19937 rng(53);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::VectorXd q_n = test::two_pandas().q_nominal;
  for (int trial = 0; trial < 30; ++trial) {
    Eigen::VectorXd q = q_n, dq(14), tau(14), tau_n(14), tau_g(14), tau_e(14), tau_de(14);
    for (int k = 0; k < 14; ++k) {
      q[k] += 0.2 * u(rng);
      dq[k] = u(rng);
    }
    const double t = 0.05 * trial;
    ASSERT_EQ(plain->update(t, q, dq, tau), Status::kOk);
    ASSERT_EQ(with->update(t, q, dq, tau_n), Status::kOk);
    ASSERT_EQ(g->update(t, q, dq, tau_g), Status::kOk);
    ASSERT_EQ(e_of->update(t, q, dq, tau_e), Status::kOk);
    ASSERT_EQ(de_of->update(t, q, dq, tau_de), Status::kOk);
    const Eigen::VectorXd e = tau_e - tau_g, de = tau_de - tau_g;
    compute_stick_kinematics(m, d, q);
    for (int i = 0; i < 2; ++i) {
      const Eigen::MatrixXd J = d.J_s[static_cast<std::size_t>(i)];
      const Eigen::VectorXd tau_0 = 30.0 * e.segment(7 * i, 7) + 4.0 * de.segment(7 * i, 7);
      const Eigen::MatrixXd N =
          Eigen::MatrixXd::Identity(7, 7) -
          Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(J).pseudoInverse() * J;
      const Eigen::VectorXd expected = N.transpose() * tau_0;
      const Eigen::VectorXd delta = (tau_n - tau).segment(7 * i, 7);
      ASSERT_GT(delta.norm(), 1e-3);
      // e and ė read back from scheme 2 carry the round-off of τ_2 − g, ≈ ε |g| each, times
      // k_n + d_n = 34 in τ_0
      EXPECT_MATRIX_NEAR(delta, expected, 1e-12 * tau_0.norm() + 1e-14 * 34.0 * tau_g.norm())
          << "trial " << trial;
      EXPECT_MATRIX_NEAR(Eigen::VectorXd(J * delta), Eigen::VectorXd::Zero(6),
                         1e-12 * tau_0.norm() * J.norm());
    }
  }
}

// Σ_i ‖N_i q̇_i‖ (self-motion speed) after `duration` s of scheme 1 on two Pandas holding an
// elastic object still, from the nominal grasp with a self-motion of 0.5 rad/s per arm.
// Joint friction off, classical RK4 at 1e-4 s. Returns (initial, final).
std::pair<double, double> self_motion(double kn, double dn, double duration) {
  const test::TwoPandas pandas = test::two_pandas();
  const SpatialSystemModel plant = test::passive_pandas_holding_elastic_object(500.0, 15.0);
  SpatialSystemData pd(plant);
  SpatialControllerSetup s = test::two_pandas_setup();
  s.model = plant;
  s.model.object = {};
  s.model.object.type = ObjectType::kNone;
  s.task->trajectory.waypoints = {{pandas.X_o, 1.0}};  // hold the object where it is
  // Gains an explicit step of 1e-4 s resolves on the Panda's light wrist (link 7: ≈ 1e-3
  // kg·m²): angular K_D of 1 N·m·s/rad, not the 40 of spatial_object_space_params().
  ControllerParams p = null_space_params(kn, dn);
  p.kp << 1000, 1000, 1000, 20, 20, 20, 500, 500, 500, 10, 10, 10;
  p.kd << 100, 100, 100, 1, 1, 1, 50, 50, 50, 0.5, 0.5, 0.5;
  auto c = make_configured_controller(s, p);
  auto speed = [&](const Eigen::VectorXd& x) {
    compute_stick_kinematics(plant, pd, x.head(14));
    double v = 0.0;
    for (int i = 0; i < 2; ++i) {
      const Eigen::MatrixXd J = pd.J_s[static_cast<std::size_t>(i)];
      const Eigen::MatrixXd N =
          Eigen::MatrixXd::Identity(7, 7) -
          Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(J).pseudoInverse() * J;
      v += (N * x.segment(14 + 7 * i, 7)).norm();
    }
    return v;
  };
  Eigen::VectorXd x(28);
  x.head(14) = pandas.q_nominal;
  compute_stick_kinematics(plant, pd, pandas.q_nominal);
  for (int i = 0; i < 2; ++i) {
    const Eigen::MatrixXd J = pd.J_s[static_cast<std::size_t>(i)];
    Eigen::FullPivLU<Eigen::MatrixXd> lu(J);
    x.segment(14 + 7 * i, 7) = 0.5 * lu.kernel().col(0).normalized();
  }
  Eigen::VectorXd tau(14);
  double t = 0.0;
  auto f = [&](double time, const Eigen::VectorXd& y) {
    EXPECT_EQ(c->update(time, y.head(14), y.tail(14), tau), Status::kOk);
    Eigen::VectorXd dy(28);
    plant_derivative(plant, pd, y, tau, dy);
    return dy;
  };
  const double v0 = speed(x);
  const double h = 1e-4;
  const int steps = static_cast<int>(std::lround(duration / h));
  for (int k = 0; k < steps; ++k) {
    const Eigen::VectorXd k1 = f(t, x);
    const Eigen::VectorXd k2 = f(t + 0.5 * h, x + 0.5 * h * k1);
    const Eigen::VectorXd k3 = f(t + 0.5 * h, x + 0.5 * h * k2);
    const Eigen::VectorXd k4 = f(t + h, x + h * k3);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    t += h;
  }
  return {v0, speed(x)};
}

TEST(SpatialController, NullSpaceTermDampsTheSelfMotion) {
  // Scheme 1 alone acts on the stick tips only: a Panda pair's self-motion (one dimension per
  // arm) is left undamped, 97 % of it remains after 1 s. With the posture term (k_n = 20,
  // d_n = 5) 0.06 % remains (measured).
  const auto [v0, v_plain] = self_motion(0.0, 0.0, 1.0);
  const auto [w0, v_damped] = self_motion(20.0, 5.0, 1.0);
  RecordProperty("self_motion_plain", std::to_string(v_plain / v0));
  RecordProperty("self_motion_damped", std::to_string(v_damped / w0));
  std::printf("self-motion after 1 s: %.3g (plain), %.3g (null-space term) of %.3g rad/s\n",
              v_plain, v_damped, v0);
  EXPECT_GT(v_plain, 0.9 * v0);
  EXPECT_LT(v_damped, 2e-3 * w0);
}

}  // namespace
}  // namespace coop
