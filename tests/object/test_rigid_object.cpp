// The rigid object with mass (include/coop/object/rigid_object.hpp, docs/model.md §3.2): its
// Newton–Euler equations against Euler's equations at the centre of mass, the quaternion rate
// against differences of the pose, the grasp damper's power, and what finalize() refuses.

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <string>

#include "coop/object/rigid_object.hpp"
#include "coop/spatial/motion.hpp"
#include "support/compare.hpp"

namespace coop {
namespace {

Eigen::Vector3d random_vector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

// A body with an asymmetric inertia whose principal axes are not the object frame's, its centre
// of mass off the origin.
SpatialRigidObjectModel tumbling_body() {
  SpatialRigidObjectModel b;
  b.inertia.mass = 2.5;
  b.inertia.com = Spatial::Vector(0.05, -0.03, 0.08);
  const Eigen::Matrix3d Q = Spatial::rotation_exp(Spatial::Angular(0.3, -0.5, 0.7));
  b.inertia.I_c = Q * Eigen::Vector3d(0.02, 0.05, 0.06).asDiagonal() * Q.transpose();
  b.grasps = {Pose<Spatial>::identity(), Pose<Spatial>::identity()};
  b.finalize(2);
  return b;
}

TEST(RigidObject, NewtonEulerAtTheOriginIsEulersEquationsAtTheCentreOfMass) {
  // Independent formulation: at the centre of mass c, with ω, v the body twist's parts,
  //   I_c ω̇ + ω × I_c ω = n_c,   n_c = n_O − c × f,
  //   m (v̇ + ω × v + ω̇ × c + ω × (ω × c)) = f        (the acceleration of c, object frame).
  // A wrong sign in the cross product or a force_cross in place of motion_cross breaks it.
  const SpatialRigidObjectModel b = tumbling_body();
  std::mt19937 rng(7);
  for (int trial = 0; trial < 100; ++trial) {
    Spatial::Motion V, F;
    V << random_vector(rng, 1.0), random_vector(rng, 5.0);
    F << random_vector(rng, 30.0), random_vector(rng, 3.0);
    const Spatial::Motion a = rigid_body_acceleration(b, V, F);
    const Eigen::Vector3d v = V.head<3>(), w = V.tail<3>(), dv = a.head<3>(), dw = a.tail<3>();
    const Eigen::Vector3d c = b.inertia.com;
    const Eigen::Vector3d f = F.head<3>();
    const Eigen::Vector3d n_c = F.tail<3>() - c.cross(f);
    const Eigen::Matrix3d& I = b.inertia.I_c;
    EXPECT_MATRIX_NEAR(I * dw + w.cross(I * w), n_c, 1e-12 * (1.0 + n_c.norm()));
    const Eigen::Vector3d a_c = dv + w.cross(v) + dw.cross(c) + w.cross(w.cross(c));
    EXPECT_MATRIX_NEAR(b.inertia.mass * a_c, f, 1e-12 * (1.0 + f.norm()));
  }
}

TEST(RigidObject, PlanarNewtonEulerIsTheSpatialOneInThePlane) {
  RigidObjectModel p;
  p.inertia.mass = 2.5;
  p.inertia.com = Planar::Vector(0.05, -0.03);
  p.inertia.I_c(0, 0) = 0.04;
  p.grasps = {Pose<Planar>::identity()};
  p.finalize(1);
  SpatialRigidObjectModel s;
  s.inertia.mass = 2.5;
  s.inertia.com = Spatial::Vector(0.05, -0.03, 0.0);
  s.inertia.I_c = Eigen::Vector3d(0.01, 0.03, 0.04).asDiagonal();
  s.grasps = {Pose<Spatial>::identity()};
  s.finalize(1);
  const Planar::Motion V(0.3, -0.7, 2.0), F(4.0, -30.0, 0.5);
  const Spatial::Motion a_s = rigid_body_acceleration(s, embed(V), embed(F));
  EXPECT_MATRIX_NEAR(a_s, embed(rigid_body_acceleration(p, V, F)), 1e-13);
}

TEST(RigidObject, QuaternionRateIsTheDerivativeOfThePose) {
  // c(t) = coordinates of X exp(t [ω]×) moving at p + t R v: ċ(0) by central differences
  // (step 1e-6: error ~1e-12 from truncation, ~1e-10 from round-off).
  std::mt19937 rng(8);
  for (int trial = 0; trial < 20; ++trial) {
    Pose<Spatial> X{Spatial::rotation_exp(random_vector(rng, 1.5)), random_vector(rng, 1.0)};
    Spatial::Motion V;
    V << random_vector(rng, 1.0), random_vector(rng, 2.0);
    Eigen::VectorXd c(7), dc(7), c_plus(7), c_minus(7);
    pose_to_coordinates(X, c);
    EXPECT_NEAR(c.tail<4>().norm(), 1.0, 1e-15);
    pose_coordinates_rate<Spatial>(c, pose_from_coordinates<Spatial>(c).R, V, dc);
    const double h = 1e-6;
    auto at = [&](double t, Eigen::VectorXd& out) {
      const Pose<Spatial> Xt{X.R * Spatial::rotation_exp(Spatial::Angular(t * V.tail<3>())),
                             X.p + t * X.R * V.head<3>()};
      pose_to_coordinates(Xt, out);
    };
    at(h, c_plus);
    at(-h, c_minus);
    EXPECT_MATRIX_NEAR(dc, (c_plus - c_minus) / (2.0 * h), 1e-8);
    // The coordinates give back the pose.
    const Pose<Spatial> Y = pose_from_coordinates<Spatial>(c);
    EXPECT_MATRIX_NEAR(Y.R, X.R, 1e-15);
    EXPECT_MATRIX_NEAR(Y.p, X.p, 0.0);
  }
}

// A grasp spring's six stiffnesses, each on its own axis of the grasp frame, against the energy
// by hand: the grasp frame X_G at the hand X_i moved by δ along the hand's axis k (V = ½ k_k δ²)
// or turned about it by α (V = ½ k_ωk α², the moment k_ωk α about that axis), with the hand
// turned by a rotation Q that is not about any axis, so that a stiffness applied in the world
// frame fails too. Six different stiffnesses: swapping two of them fails.
TEST(RigidObject, GraspStiffnessActsAxisByAxisInTheHandFrame) {
  SpatialRigidObjectModel b = tumbling_body();
  b.grasp_stiffness << 1e3, 2e3, 4e3, 10.0, 25.0, 60.0;
  b.finalize(2);
  const Eigen::Matrix3d Q = Spatial::rotation_exp(Spatial::Angular(0.4, -0.9, 0.3));
  const Pose<Spatial> X_i{Q, Spatial::Vector(0.3, -0.2, 0.5)};
  const Spatial::Motion zero = Spatial::Motion::Zero();
  const double delta = 1e-3, alpha = 0.05;
  for (int k = 0; k < 3; ++k) {
    const Spatial::Vector e = Q * Spatial::Vector::Unit(k);  // the hand's axis k, world
    double energy = -1.0;
    const Pose<Spatial> shifted{Q, X_i.p + delta * e};
    const Spatial::Motion f = grasp_wrench(b, X_i, zero, shifted, zero, energy);
    EXPECT_NEAR(energy, 0.5 * b.grasp_stiffness[k] * delta * delta, 1e-12) << "axis " << k;
    EXPECT_NEAR(f.head<3>().norm(), b.grasp_stiffness[k] * delta, 1e-9) << "axis " << k;
    const Pose<Spatial> turned{Spatial::rotation_exp(Spatial::Angular(alpha * e)) * Q, X_i.p};
    const Spatial::Motion m = grasp_wrench(b, X_i, zero, turned, zero, energy);
    const double k_w = b.grasp_stiffness[3 + k];
    EXPECT_NEAR(energy, 0.5 * k_w * alpha * alpha, 1e-12) << "axis " << k;
    EXPECT_NEAR(std::abs(m.tail<3>().dot(e)), k_w * alpha, 1e-9) << "axis " << k;
    EXPECT_NEAR(m.tail<3>().norm(), k_w * alpha, 1e-9) << "axis " << k;
  }
}

TEST(RigidObject, GraspDamperDissipatesItsQuadraticForm) {
  // With K = 0 the wrench is −D_W ΔV, D diagonal in the grasp frame: its power on the relative
  // twist is −Σ_k d_k (R_Gᵀ ΔV)_k², which a damper expressed in the world frame would miss.
  SpatialRigidObjectModel b = tumbling_body();
  b.grasp_damping << 10.0, 20.0, 40.0, 0.5, 1.0, 2.0;
  b.finalize(2);
  std::mt19937 rng(9);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose<Spatial> X_G{Spatial::rotation_exp(random_vector(rng, 2.0)),
                            random_vector(rng, 1.0)};
    Spatial::Motion V_X, V_G;
    V_X << random_vector(rng, 1.0), random_vector(rng, 1.0);
    V_G << random_vector(rng, 1.0), random_vector(rng, 1.0);
    double energy = -1.0;
    const Spatial::Motion h = grasp_wrench(b, X_G, V_X, X_G, V_G, energy);
    EXPECT_EQ(energy, 0.0);
    const Spatial::Motion dV = V_G - V_X;
    Spatial::Motion dV_G;
    dV_G << X_G.R.transpose() * dV.head<3>(), X_G.R.transpose() * dV.tail<3>();
    const double expected = -dV_G.cwiseProduct(dV_G).dot(b.grasp_damping);
    EXPECT_NEAR(h.dot(dV), expected, 1e-12 * std::abs(expected));
    // and the damper wrench itself, frame by frame
    Spatial::Motion h_G;
    h_G << X_G.R.transpose() * h.head<3>(), X_G.R.transpose() * h.tail<3>();
    EXPECT_MATRIX_NEAR(h_G, -b.grasp_damping.cwiseProduct(dV_G), 1e-12);
  }
}

TEST(RigidObject, FinalizeRefusesNonPhysicalBodiesAndMismatchedGrasps) {
  auto message_of = [](SpatialRigidObjectModel b, int n_arms) {
    try {
      b.finalize(n_arms);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const SpatialRigidObjectModel good = tumbling_body();
  EXPECT_EQ(message_of(good, 2), "no error");
  SpatialRigidObjectModel b = good;
  b.inertia.mass = 0.0;
  EXPECT_NE(message_of(b, 2).find("mass must be > 0"), std::string::npos);
  b = good;
  b.inertia.I_c = Eigen::Vector3d(0.01, 0.01, 0.05).asDiagonal();  // 0.05 > 0.01 + 0.01
  EXPECT_NE(message_of(b, 2).find("triangle inequality"), std::string::npos);
  b = good;
  b.inertia.I_c = Eigen::Vector3d(0.01, -0.01, 0.01).asDiagonal();
  EXPECT_NE(message_of(b, 2).find("positive definite"), std::string::npos);
  b = good;
  b.inertia.I_c(0, 1) += 1e-3;
  EXPECT_NE(message_of(b, 2).find("symmetric"), std::string::npos);
  EXPECT_NE(message_of(good, 3).find("3 arms, 2 grasps"), std::string::npos);
  b = good;
  b.grasps[1].R(0, 0) = 2.0;
  EXPECT_NE(message_of(b, 2).find("grasp 2 must be a finite rigid transform"), std::string::npos);
  b = good;
  b.grasp_stiffness[4] = -1.0;
  EXPECT_NE(message_of(b, 2).find("stiffness"), std::string::npos);
  b = good;
  b.grasp_damping[0] = std::nan("");
  EXPECT_NE(message_of(b, 2).find("damping"), std::string::npos);
  RigidObjectModel p;
  p.inertia.mass = 1.0;
  p.grasps = {Pose<Planar>::identity()};
  try {
    p.finalize(1);
    ADD_FAILURE() << "a planar body without inertia about z was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("inertia about z"), std::string::npos);
  }
}

}  // namespace
}  // namespace coop
