// The massless elastic object of docs/model.md §3 (include/coop/object/elastic_object.hpp).

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <utility>

#include "coop/object/elastic_object.hpp"
#include "support/compare.hpp"
#include "support/paper_fixture.hpp"

namespace coop {
namespace {

constexpr double kFdStep = 1e-6;

ElasticObjectModel isotropic(double L = 0.201, double k = 1e5) {
  ElasticObjectModel m;
  m.type = ObjectType::kElastic;
  m.stiffness = Vector3(k, k, k);
  m.length = L;
  return m;
}

ElasticObjectModel anisotropic() {
  ElasticObjectModel m;
  m.type = ObjectType::kElastic;
  m.stiffness = Vector3(1e5, 3e4, 2e3);
  m.length = 0.25;
  return m;
}

// A pair of contact poses near (but not at) the rest geometry: deformations of a few cm and
// ~0.1 rad, so V ~ 1e2 J and the FD round-off stays small; the placement itself is arbitrary.
void random_contacts(std::mt19937& rng, double L, Vector3& x1, Vector3& x2) {
  std::uniform_real_distribution<double> pos(-1.0, 1.0), ang(-kPi, kPi), dp(-0.04, 0.04),
      dphi(-0.15, 0.15);
  const double phi1 = ang(rng);
  x1 = Vector3(pos(rng), pos(rng), phi1);
  const double phi2 = phi1 + kPi + dphi(rng);
  const double phi_o = 0.5 * (phi1 + phi2 - kPi);
  const Vector2 p2 = x1.head<2>() + rotation(phi_o) * Vector2(L, 0.0) + Vector2(dp(rng), dp(rng));
  x2 = Vector3(p2.x(), p2.y(), phi2);
}

double energy(const ElasticObjectModel& m, const Vector3& x1, const Vector3& x2) {
  return compute_object_wrenches(m, x1, x2).energy;
}

void expect_wrenches_are_energy_gradient(const ElasticObjectModel& model, int seed) {
  std::mt19937 rng(static_cast<unsigned>(seed));
  for (int trial = 0; trial < 50; ++trial) {
    Vector3 x1, x2;
    random_contacts(rng, model.length, x1, x2);
    const ObjectWrenches w = compute_object_wrenches(model, x1, x2);
    Vector3 g1, g2;
    for (int k = 0; k < 3; ++k) {
      const Vector3 e = Vector3::Unit(k) * kFdStep;
      g1[k] = (energy(model, x1 + e, x2) - energy(model, x1 - e, x2)) / (2.0 * kFdStep);
      g2[k] = (energy(model, x1, x2 + e) - energy(model, x1, x2 - e)) / (2.0 * kFdStep);
    }
    // V ≲ 2e2 J: round-off eps·V/h ~ 4e-8; truncation h²/6·|V'''| with |V'''| ~ k·L ~ 1e4
    // gives ~2e-9. The wrenches are O(1e3), so 1e-5 is a relative 1e-8 check.
    EXPECT_MATRIX_NEAR(w.h_1, g1, 1e-5) << "trial " << trial;
    EXPECT_MATRIX_NEAR(w.h_2, g2, 1e-5) << "trial " << trial;
    EXPECT_GT(w.h_1.cwiseAbs().maxCoeff(), 1.0);  // a real deformation was exercised
  }
}

TEST(ElasticObject, IsotropicWrenchesAreGradientOfEnergy) {
  expect_wrenches_are_energy_gradient(isotropic(), 1);
}

TEST(ElasticObject, AnisotropicWrenchesAreGradientOfEnergy) {
  expect_wrenches_are_energy_gradient(anisotropic(), 2);
}

TEST(ElasticObject, IsotropicWrenchesMatchSpecFormulas) {
  // docs/model.md §3: e = R(φ_o) r̃ − (p_2 − p_1), e_φ = θ̃ − (φ_2 − φ_1),
  //   f_1 = k e, m_1 = k e_φ + ½ k eᵀ R'(φ_o) r̃, f_2 = −k e, m_2 = −k e_φ + ½ k eᵀ R'(φ_o) r̃,
  // and the shared term equals ½ (p_2 − p_1) × f_1.
  const double k = 1e5, L = 0.201;
  const ElasticObjectModel model = isotropic(L, k);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    Vector3 x1, x2;
    random_contacts(rng, L, x1, x2);
    const double phi_o = 0.5 * (x1.z() + x2.z() - kPi);
    const Vector2 r(L, 0.0);
    const Vector2 w = x2.head<2>() - x1.head<2>();
    const Vector2 e = rotation(phi_o) * r - w;
    const double e_phi = kPi - (x2.z() - x1.z());
    const double lever = 0.5 * k * e.dot(rotation_derivative(phi_o) * r);
    EXPECT_NEAR(lever, 0.5 * cross2(w, k * e), 1e-9);
    const ObjectWrenches out = compute_object_wrenches(model, x1, x2);
    // Same formula, different association of the products: round-off only (|h| ~ 1e3).
    EXPECT_MATRIX_NEAR(out.h_1, Vector3(k * e.x(), k * e.y(), k * e_phi + lever), 1e-9);
    EXPECT_MATRIX_NEAR(out.h_2, Vector3(-k * e.x(), -k * e.y(), -k * e_phi + lever), 1e-9);
    EXPECT_NEAR(out.energy, 0.5 * k * e.squaredNorm() + 0.5 * k * e_phi * e_phi, 1e-10);
  }
}

TEST(ElasticObject, ZeroWrenchAndEnergyAtRestGeometryForAnyRigidPlacement) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> pos(-2.0, 2.0), ang(-3.0 * kPi, 3.0 * kPi);
  for (const ElasticObjectModel& model : {isotropic(), anisotropic()}) {
    for (int trial = 0; trial < 50; ++trial) {
      // Contact 2 sits at r̃ = (L, 0) in the object frame with relative angle θ̃ = π.
      const double phi1 = ang(rng);
      const Vector3 x1(pos(rng), pos(rng), phi1);
      const Vector2 p2 = x1.head<2>() + rotation(phi1) * Vector2(model.length, 0.0);
      const Vector3 x2(p2.x(), p2.y(), phi1 + kPi);
      const ObjectWrenches w = compute_object_wrenches(model, x1, x2);
      // Round-off in |p| ~ 2 times k ~ 1e5: forces ≲ 1e5·1e-15 ~ 1e-10.
      EXPECT_MATRIX_NEAR(w.h_1, Vector3::Zero(), 1e-9);
      EXPECT_MATRIX_NEAR(w.h_2, Vector3::Zero(), 1e-9);
      EXPECT_NEAR(w.energy, 0.0, 1e-20);
    }
  }
}

TEST(ElasticObject, PaperInitialCompressionGivesHundredNewtons) {
  // docs/model.md §3/§7: contacts (0.2, 0.5, 0) and (0.4, 0.5, π), L = 0.201, k = 1e5:
  // 1 mm compression.
  const ObjectWrenches w = compute_object_wrenches(isotropic(0.201, 1e5), Vector3(0.2, 0.5, 0.0),
                                                   Vector3(0.4, 0.5, kPi));
  // 0.201 − 0.2 carries ~1e-18 representation error; times k → 1e-13 N.
  EXPECT_MATRIX_NEAR(w.h_1, Vector3(100.0, 0.0, 0.0), 1e-9);
  EXPECT_MATRIX_NEAR(w.h_2, Vector3(-100.0, 0.0, 0.0), 1e-9);
  EXPECT_NEAR(w.energy, 0.5 * 1e5 * 1e-3 * 1e-3, 1e-12);
}

TEST(ElasticObject, ForceAndMomentBalanceAboutWorldOrigin) {
  // Massless object: Σ f = 0 and Σ (m_i + p_i × f_i) = 0 about any point (docs/model.md §3
  // lever term).
  std::mt19937 rng(5);
  for (const ElasticObjectModel& model : {isotropic(), anisotropic()}) {
    for (int trial = 0; trial < 50; ++trial) {
      Vector3 x1, x2;
      random_contacts(rng, model.length, x1, x2);
      const ObjectWrenches w = compute_object_wrenches(model, x1, x2);
      EXPECT_MATRIX_NEAR(Vector2(w.h_1.head<2>() + w.h_2.head<2>()), Vector2::Zero(), 1e-10);
      const double moment = w.h_1.z() + w.h_2.z() + cross2(x1.head<2>(), w.h_1.head<2>()) +
                            cross2(x2.head<2>(), w.h_2.head<2>());
      // |p| ≲ 1.2 m, |f| ~ 4e3 N: products ~5e3, round-off ~1e-12.
      EXPECT_NEAR(moment, 0.0, 1e-9) << "trial " << trial;
    }
  }
}

TEST(ElasticObject, EnergyAndWrenchesCovariantUnderRigidMotionOfBothContacts) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> ang(-kPi, kPi), pos(-1.0, 1.0);
  for (const ElasticObjectModel& model : {isotropic(), anisotropic()}) {
    for (int trial = 0; trial < 50; ++trial) {
      Vector3 x1, x2;
      random_contacts(rng, model.length, x1, x2);
      const double alpha = ang(rng);
      const Vector2 t(pos(rng), pos(rng));
      const Matrix2 R = rotation(alpha);
      const Vector2 p1 = R * x1.head<2>() + t;
      const Vector2 p2 = R * x2.head<2>() + t;
      const Vector3 y1(p1.x(), p1.y(), x1.z() + alpha);
      const Vector3 y2(p2.x(), p2.y(), x2.z() + alpha);
      const ObjectWrenches a = compute_object_wrenches(model, x1, x2);
      const ObjectWrenches b = compute_object_wrenches(model, y1, y2);
      EXPECT_NEAR(b.energy, a.energy, 1e-9 * (1.0 + a.energy));
      // Forces rotate with the motion; moments about the contact points are unchanged.
      EXPECT_MATRIX_NEAR(b.h_1.head<2>(), R * a.h_1.head<2>(), 1e-8);
      EXPECT_MATRIX_NEAR(b.h_2.head<2>(), R * a.h_2.head<2>(), 1e-8);
      EXPECT_NEAR(b.h_1.z(), a.h_1.z(), 1e-8);
      EXPECT_NEAR(b.h_2.z(), a.h_2.z(), 1e-8);
    }
  }
}

TEST(ElasticObject, AnisotropicStiffnessActsInObjectFrame) {
  // Object axis rotated to φ_o = π/2 (contact 2 straight above contact 1): an axial
  // compression δ is resisted by k_x, a lateral offset ε by k_y.
  const ElasticObjectModel model = anisotropic();  // k = (1e5, 3e4, 2e3), L = 0.25
  const double delta = 0.01, eps = 0.004;
  const Vector3 x1(0.0, 0.0, kPi / 2);
  // w = (−ε, L − δ): in the object frame (R(π/2)ᵀ w) = (L − δ, ε), so e_o = (δ, −ε).
  const Vector3 x2(-eps, model.length - delta, kPi / 2 + kPi);
  const ObjectWrenches out = compute_object_wrenches(model, x1, x2);
  // f_1 = R(π/2) diag(k_x, k_y) e_o = R(π/2)(1e5·δ, −3e4·ε) = (3e4·ε, 1e5·δ)
  EXPECT_NEAR(out.h_1.x(), 3e4 * eps, 1e-9);
  EXPECT_NEAR(out.h_1.y(), 1e5 * delta, 1e-9);
  EXPECT_NEAR(out.energy, 0.5 * (1e5 * delta * delta + 3e4 * eps * eps), 1e-12);
}

TEST(ElasticObject, NoneObjectGivesZeroWrenchesAndEnergy) {
  ElasticObjectModel model = isotropic();
  model.type = ObjectType::kNone;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 10; ++trial) {
    Vector3 x1, x2;
    random_contacts(rng, 0.5, x1, x2);
    const ObjectWrenches w = compute_object_wrenches(model, x1, x2);
    EXPECT_MATRIX_NEAR(w.h_1, Vector3::Zero(), 0.0);
    EXPECT_MATRIX_NEAR(w.h_2, Vector3::Zero(), 0.0);
    EXPECT_EQ(w.energy, 0.0);
  }
  ElasticObjectModel none;
  none.type = ObjectType::kNone;
  EXPECT_NO_THROW(none.validate());  // length/stiffness are irrelevant for kNone
}

TEST(ElasticObject, ValidateRejectsNegativeStiffnessAndNonPositiveLength) {
  EXPECT_NO_THROW(isotropic().validate());
  ElasticObjectModel m = isotropic();
  m.stiffness.y() = -1.0;
  EXPECT_THROW(m.validate(), std::invalid_argument);
  m = isotropic();
  m.length = 0.0;
  EXPECT_THROW(m.validate(), std::invalid_argument);
}

TEST(ElasticObject, ShiftWrenchMatchesExplicitMomentTransfer) {
  // A force f with moment m at the contact point p is equivalent, at c = p + R(φ) s, to f with
  // moment m + (p − c) × f. Written out component-wise here.
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0), ang(-kPi, kPi);
  for (int trial = 0; trial < 50; ++trial) {
    const Vector3 h(100.0 * u(rng), 100.0 * u(rng), 10.0 * u(rng));
    const Vector3 x(u(rng), u(rng), ang(rng));
    const Vector2 s(0.2 * u(rng), 0.2 * u(rng));
    const double c = std::cos(x.z()), sn = std::sin(x.z());
    const double cx = x.x() + c * s.x() - sn * s.y();
    const double cy = x.y() + sn * s.x() + c * s.y();
    const double dx = x.x() - cx, dy = x.y() - cy;
    const double m_expected = h.z() + (dx * h.y() - dy * h.x());
    EXPECT_MATRIX_NEAR(shift_wrench(h, x, s), Vector3(h.x(), h.y(), m_expected), 1e-12);
  }
  // Hand-computed: f = (3, 4), m = 1, φ = π/2, s = (0.1, 0): R s = (0, 0.1),
  // (R s) × f = 0·4 − 0.1·3 = −0.3 → m_s = 1.3.
  EXPECT_MATRIX_NEAR(
      shift_wrench(Vector3(3.0, 4.0, 1.0), Vector3(5.0, -2.0, kPi / 2), Vector2(0.1, 0.0)),
      Vector3(3.0, 4.0, 1.3), 1e-15);
}

TEST(ElasticObject, PaperInitialInternalWrenchIsHundredNewtonsCompression) {
  // docs/model.md §8: h_is = shift of h_i to the actual object centre (stick (L/2, 0), L = 0.201),
  // h_r = ½(h_2s − h_1s) = (−100, 0, 0) (compression negative), h_a = h_1s + h_2s ≈ 0.
  const Vector3 x1(0.2, 0.5, 0.0), x2(0.4, 0.5, kPi);
  const ObjectWrenches w = compute_object_wrenches(isotropic(0.201, 1e5), x1, x2);
  const Vector2 s(0.5 * 0.201, 0.0);
  const Vector3 h1s = shift_wrench(w.h_1, x1, s);
  const Vector3 h2s = shift_wrench(w.h_2, x2, s);
  EXPECT_MATRIX_NEAR(Vector3(0.5 * (h2s - h1s)), Vector3(-100.0, 0.0, 0.0), 1e-9);
  EXPECT_MATRIX_NEAR(Vector3(h1s + h2s), Vector3::Zero(), 1e-9);
}

TEST(ElasticObject, ShiftedWrenchesBalanceAtObjectCentreAtRandomPoses) {
  // Both contact wrenches moved to a common point: total force and moment there vanish.
  std::mt19937 rng(9);
  const ElasticObjectModel model = isotropic(0.2, 1e5);
  for (int trial = 0; trial < 50; ++trial) {
    Vector3 x1, x2;
    random_contacts(rng, model.length, x1, x2);
    const ObjectWrenches w = compute_object_wrenches(model, x1, x2);
    // Offsets from each contact to the world origin, expressed in the hand frames.
    const Vector2 s1 = rotation(x1.z()).transpose() * (-x1.head<2>());
    const Vector2 s2 = rotation(x2.z()).transpose() * (-x2.head<2>());
    const Vector3 total = shift_wrench(w.h_1, x1, s1) + shift_wrench(w.h_2, x2, s2);
    EXPECT_MATRIX_NEAR(total, Vector3::Zero(), 1e-9);
  }
}

// --- the form on SE(n), elastic_wrenches() (docs/model.md §3.1) -------------------------------

// The planar contact poses as SE(2) elements.
Pose<Planar> as_pose(const Vector3& x) { return planar_pose(x.x(), x.y(), x.z()); }

// A 6-D object with different stiffness along every axis, L = 0.25.
SpatialElasticObjectModel spatial_object() {
  SpatialElasticObjectModel m;
  m.stiffness << 1e5, 3e4, 5e4, 2e3, 800.0, 1.5e3;
  m.length = 0.25;
  return m;
}

Pose<Spatial> random_pose(std::mt19937& rng, double pos, double ang) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Spatial::Angular w(u(rng), u(rng), u(rng));
  return {Spatial::rotation_exp(Spatial::Angular(ang * w)),
          Spatial::Vector(pos * u(rng), pos * u(rng), pos * u(rng))};
}

// A pair of contact frames near the rest shape (a few cm, up to 0.35 rad), placed anywhere.
void random_spatial_contacts(std::mt19937& rng, const SpatialElasticObjectModel& m,
                             Pose<Spatial>& X_1, Pose<Spatial>& X_2) {
  X_1 = random_pose(rng, 1.0, kPi);
  X_2 = X_1 * m.rest_pose() * random_pose(rng, 0.04, 0.2);
}

// A world-aligned twist d = (dv, dw) applied to a frame for unit time: p + dv, exp([dw]×) R.
Pose<Spatial> moved(const Pose<Spatial>& X, const Spatial::Motion& d) {
  return {Spatial::rotation_exp(Spatial::Angular(d.tail<3>())) * X.R,
          Spatial::Vector(X.p + d.head<3>())};
}

TEST(ElasticObject, GenericFormEqualsThePlanarFormulasInThePlane) {
  // elastic_wrenches<Planar> is a second derivation of compute_object_wrenches(): the same V,
  // f and m to round-off.
  for (const ElasticObjectModel& model : {isotropic(), anisotropic()}) {
    std::mt19937 rng(21);
    for (int trial = 0; trial < 200; ++trial) {
      Vector3 x1, x2;
      random_contacts(rng, model.length, x1, x2);
      const ObjectWrenches a = compute_object_wrenches(model, x1, x2);
      const ObjectWrenches b = elastic_wrenches(model, as_pose(x1), as_pose(x2));
      const double scale = a.h_1.cwiseAbs().maxCoeff();
      EXPECT_MATRIX_NEAR(b.h_1, a.h_1, 1e-13 * scale) << "trial " << trial;
      EXPECT_MATRIX_NEAR(b.h_2, a.h_2, 1e-13 * scale) << "trial " << trial;
      EXPECT_NEAR(b.energy, a.energy, 1e-13 * a.energy) << "trial " << trial;
    }
  }
}

TEST(ElasticObject, SpatialWrenchesAreGradientOfEnergy) {
  // h_i · d = dV for a world-aligned twist d of contact i at its origin, by central differences
  // along the 6 axes at h = 1e-6: round-off eps·V/h ~ 4e-8 for V ~ 2e2 J, truncation h²/6·V'''
  // ~ 1e-8. Against wrenches of 1e2–1e4, 2e-6 is a relative check of 1e-8.
  const SpatialElasticObjectModel model = spatial_object();
  std::mt19937 rng(22);
  auto V = [&](const Pose<Spatial>& a, const Pose<Spatial>& b) {
    return elastic_wrenches(model, a, b).energy;
  };
  for (int trial = 0; trial < 100; ++trial) {
    Pose<Spatial> X_1, X_2;
    random_spatial_contacts(rng, model, X_1, X_2);
    const ObjectWrenchesTpl<Spatial> w = elastic_wrenches(model, X_1, X_2);
    Spatial::Motion g_1, g_2;
    for (int k = 0; k < 6; ++k) {
      const Spatial::Motion d = Spatial::Motion::Unit(k) * kFdStep;
      g_1[k] = (V(moved(X_1, d), X_2) - V(moved(X_1, -d), X_2)) / (2.0 * kFdStep);
      g_2[k] = (V(X_1, moved(X_2, d)) - V(X_1, moved(X_2, -d))) / (2.0 * kFdStep);
    }
    EXPECT_MATRIX_NEAR(w.h_1, g_1, 2e-6) << "trial " << trial;
    EXPECT_MATRIX_NEAR(w.h_2, g_2, 2e-6) << "trial " << trial;
    EXPECT_GT(w.h_2.tail<3>().cwiseAbs().maxCoeff(), 1.0);  // the moments were exercised
  }
}

// Each of the six stiffnesses on its own axis, against the energy written by hand: contact 2
// moved from its rest pose X̃ by δ along axis k (V = ½ k_k δ², |f_2| = k_k δ along e_k), or
// turned about axis k by α with the stick turned by α/2 so that e_p = 0 (V = ½ k_ωk α², m_2 =
// k_ωk α e_k). spatial_object() has six different values, so swapping two of them (the audit's
// k_ωx ↔ k_ωy mutation passed the gradient tests, which a consistent swap keeps) fails here.
TEST(ElasticObject, SpatialStiffnessActsAxisByAxis) {
  const SpatialElasticObjectModel model = spatial_object();
  const Pose<Spatial> rest = model.rest_pose();
  const double delta = 1e-3, alpha = 0.05;
  for (int k = 0; k < 3; ++k) {
    const Spatial::Vector e = Spatial::Vector::Unit(k);
    const Pose<Spatial> moved_2{rest.R, rest.p + delta * e};
    const ObjectWrenchesTpl<Spatial> t =
        elastic_wrenches(model, Pose<Spatial>::identity(), moved_2);
    EXPECT_NEAR(t.energy, 0.5 * model.stiffness[k] * delta * delta, 1e-12) << "axis " << k;
    EXPECT_NEAR(std::abs(t.h_2.head<3>().dot(e)), model.stiffness[k] * delta, 1e-9) << k;
    EXPECT_NEAR(t.h_2.head<3>().norm(), model.stiffness[k] * delta, 1e-9) << k;
    const Pose<Spatial> turned_2{Spatial::rotation_exp(Spatial::Angular(alpha * e)) * rest.R,
                                 Spatial::rotation_exp(Spatial::Angular(0.5 * alpha * e)) * rest.p};
    const ObjectWrenchesTpl<Spatial> r =
        elastic_wrenches(model, Pose<Spatial>::identity(), turned_2);
    const double k_w = model.stiffness[3 + k];
    EXPECT_NEAR(r.energy, 0.5 * k_w * alpha * alpha, 1e-12) << "axis " << k;
    EXPECT_MATRIX_NEAR(r.h_2.tail<3>(), Spatial::Vector(k_w * alpha * e), 1e-9);
    EXPECT_LT(r.h_2.head<3>().norm(), 1e-9);
  }
}

TEST(ElasticObject, SpatialObjectInThePlaneIsThePlanarObject) {
  // The planar contact poses embedded in space (rotations about z, z = 0): (f_x, f_y, m_z) and
  // V equal the planar object's, the out-of-plane components vanish; k_z, k_ωx and k_ωy act on
  // nothing.
  for (const ElasticObjectModel& planar : {isotropic(), anisotropic()}) {
    SpatialElasticObjectModel model;
    model.stiffness << planar.stiffness.head<2>(), 7e4, 900.0, 600.0, planar.stiffness.z();
    model.length = planar.length;
    std::mt19937 rng(23);
    for (int trial = 0; trial < 100; ++trial) {
      Vector3 x1, x2;
      random_contacts(rng, planar.length, x1, x2);
      const ObjectWrenches a = compute_object_wrenches(planar, x1, x2);
      const ObjectWrenchesTpl<Spatial> b =
          elastic_wrenches(model, embed(as_pose(x1)), embed(as_pose(x2)));
      const double scale = a.h_1.cwiseAbs().maxCoeff();
      const std::pair<Spatial::Motion, Vector3> pairs[] = {{b.h_1, a.h_1}, {b.h_2, a.h_2}};
      for (const auto& [h_s, h_p] : pairs) {
        EXPECT_MATRIX_NEAR(Vector3(h_s[0], h_s[1], h_s[5]), h_p, 1e-13 * scale);
        EXPECT_MATRIX_NEAR(Vector3(h_s[2], h_s[3], h_s[4]), Vector3::Zero(), 1e-13 * scale);
      }
      EXPECT_NEAR(b.energy, a.energy, 1e-13 * a.energy);
    }
  }
}

TEST(ElasticObject, SpatialWrenchesFollowARigidMotionOfTheWorld) {
  // V depends on X_1⁻¹ X_2 only: moving both contacts by one rigid transform T = (R, t) keeps V
  // and turns the wrenches by R (forces, and moments about the moved contact origins). Catches
  // a gradient taken in the wrong frame.
  const SpatialElasticObjectModel model = spatial_object();
  std::mt19937 rng(24);
  for (int trial = 0; trial < 100; ++trial) {
    Pose<Spatial> X_1, X_2;
    random_spatial_contacts(rng, model, X_1, X_2);
    const Pose<Spatial> T = random_pose(rng, 2.0, kPi);
    const ObjectWrenchesTpl<Spatial> a = elastic_wrenches(model, X_1, X_2);
    const ObjectWrenchesTpl<Spatial> b = elastic_wrenches(model, T * X_1, T * X_2);
    const double scale = a.h_1.cwiseAbs().maxCoeff();
    EXPECT_NEAR(b.energy, a.energy, 1e-12 * a.energy);
    const std::pair<Spatial::Motion, Spatial::Motion> pairs[] = {{b.h_1, a.h_1}, {b.h_2, a.h_2}};
    for (const auto& [h_b, h_a] : pairs) {
      EXPECT_MATRIX_NEAR(Spatial::Vector(h_b.head<3>()), Spatial::Vector(T.R * h_a.head<3>()),
                         1e-12 * scale);
      EXPECT_MATRIX_NEAR(Spatial::Vector(h_b.tail<3>()), Spatial::Vector(T.R * h_a.tail<3>()),
                         1e-12 * scale);
    }
  }
}

TEST(ElasticObject, SpatialRestShapeAndValidation) {
  SpatialElasticObjectModel model = spatial_object();
  std::mt19937 rng(25);
  const Pose<Spatial> X_1 = random_pose(rng, 1.0, kPi);
  const ObjectWrenchesTpl<Spatial> w = elastic_wrenches(model, X_1, X_1 * model.rest_pose());
  EXPECT_LT(w.h_1.cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT(w.h_2.cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT(w.energy, 1e-20);
  // A rest pose of any geometry, and what validate() refuses.
  model.rest = random_pose(rng, 0.3, 1.0);
  EXPECT_NO_THROW(model.validate());
  const ObjectWrenchesTpl<Spatial> r = elastic_wrenches(model, X_1, X_1 * *model.rest);
  EXPECT_LT(r.h_2.cwiseAbs().maxCoeff(), 1e-10);
  model.rest->R(0, 0) += 1e-3;
  EXPECT_THROW(model.validate(), std::invalid_argument);
  model.rest.reset();
  model.stiffness[4] = -1.0;
  EXPECT_THROW(model.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace coop
