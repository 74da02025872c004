// The paper's case study (docs/model.md §7–§9): initial internal force, tracking, recovery of
// schemes 1 and 3, and the scheme-2 bias against an independent static-equilibrium solve.

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "planar_arm/kinematics.hpp"
#include "coop/object/elastic_object.hpp"
#include "coop/planning/kinematic_inversion.hpp"
#include "coop/sim/simulator.hpp"
#include "support/compare.hpp"
#include "support/finite_difference.hpp"
#include "support/paper_fixture.hpp"

namespace coop {
namespace {

struct Run {
  Recording rec;
  SimulationStats stats;
};

// Simulated once per scheme and shared by the tests below.
const Run& paper_run(ControllerType type) {
  static std::map<ControllerType, Run> cache;
  auto it = cache.find(type);
  if (it == cache.end()) {
    Run r;
    r.rec = simulate(test::paper_setup(), test::paper_params(type), &r.stats);
    it = cache.emplace(type, std::move(r)).first;
  }
  return it->second;
}

Vector3 h_r_at(const Recording& rec, std::size_t row) {
  const std::size_t c = rec.column("h_r_fx");
  return {rec.at(row, c), rec.at(row, c + 1), rec.at(row, c + 2)};
}

constexpr ControllerType kSchemes[] = {ControllerType::kObjectSpace, ControllerType::kJointSpace,
                                       ControllerType::kObjectSpaceTaskSpec};

TEST(PaperCaseStudy, RecordsEveryMillisecondOverFourSeconds) {
  const Recording& rec = paper_run(ControllerType::kObjectSpace).rec;
  ASSERT_EQ(rec.rows(), 4001u);
  EXPECT_DOUBLE_EQ(rec.at(0, 0), 0.0);
  EXPECT_DOUBLE_EQ(rec.at(4000, 0), 4.0);
  EXPECT_NEAR(rec.at(1234, 0), 1.234, 1e-15);
}

TEST(PaperCaseStudy, InitialInternalForceIsHundredNewtonsOfCompression) {
  for (ControllerType type : kSchemes) {
    const Vector3 h_r0 = h_r_at(paper_run(type).rec, 0);
    // docs/model.md §7–§8: 1 mm × 1e5 N/m, compression negative. The moment is zero up to
    // round-off. Measured max error 1.9e-11 N (the 1 mm is a difference of ~0.5 m positions:
    // k·eps·0.5 m ≈ 1e-11 N); bound 1e-10 N, 5× that.
    EXPECT_MATRIX_NEAR(h_r0, Vector3(-100.0, 0.0, 0.0), 1e-10) << to_string(type);
  }
}

// Per scheme: the largest tracking error |p̄_a − p_a| over the run, and the offset from the goal at
// t = 4 s, as measured (Radau IIA at tolerance 1e-8, whose own position error is ~1e-8 m, far
// below these): scheme 1 0.293 mm / (−3.2, 3.6) µm, scheme 2 0.0296 mm / (0.04, −21.9) µm,
// scheme 3 0.0283 mm / (0.07, 0.32) µm. Bounds: 2× the measured maximum, and ~2.5–3× the
// measured final offset. The path is 141 mm long; the paper asks for "satisfactory tracking".
struct TrackingBound {
  ControllerType type;
  double max_error;     // [m]
  double final_offset;  // [m], per coordinate
};
constexpr TrackingBound kTracking[] = {{ControllerType::kObjectSpace, 0.6e-3, 1e-5},
                                       {ControllerType::kJointSpace, 0.06e-3, 5e-5},
                                       {ControllerType::kObjectSpaceTaskSpec, 0.06e-3, 1e-6}};

TEST(PaperCaseStudy, AllSchemesTrackTheAbsolutePosition) {
  for (const TrackingBound& bound : kTracking) {
    const Recording& rec = paper_run(bound.type).rec;
    const std::size_t px = rec.column("p_a_x");
    const std::size_t rx = rec.column("p_a_ref_x");
    double max_err = 0.0;
    for (std::size_t r = 0; r < rec.rows(); ++r) {
      max_err = std::max(max_err, std::hypot(rec.at(r, rx) - rec.at(r, px),
                                             rec.at(r, rx + 1) - rec.at(r, px + 1)));
    }
    EXPECT_LT(max_err, bound.max_error) << to_string(bound.type);
    // At rest at the goal by t = 4 s.
    const std::size_t last = rec.rows() - 1;
    EXPECT_NEAR(rec.at(last, px), 0.2, bound.final_offset) << to_string(bound.type);
    EXPECT_NEAR(rec.at(last, px + 1), 0.4, bound.final_offset) << to_string(bound.type);
  }
}

TEST(PaperCaseStudy, ObjectSpaceSchemesRecoverFromTheModellingError) {
  // |h_r(4 s)| measured: scheme 1 4.5e-4 N (still decaying), scheme 3 1.1e-11 N (at rest: h_r = 0
  // up to the round-off floor k·eps·|p| ≈ 1e-11 N). Bounds 1e-3 N (2.2×) and 5e-11 N (4.5×, and
  // 5× the floor). The "below 1 % of 100 N" is 1 N.
  for (const auto& [type, bound] : {std::pair{ControllerType::kObjectSpace, 1e-3},
                                    std::pair{ControllerType::kObjectSpaceTaskSpec, 5e-11}}) {
    const Recording& rec = paper_run(type).rec;
    const Vector3 h_end = h_r_at(rec, rec.rows() - 1);
    EXPECT_LT(h_end.norm(), bound) << to_string(type) << ": h_r(4) = " << h_end.transpose();
  }
}

// README.md / docs/reproduction.md: "the compression falls below 1 % of its initial 100 N within
// 0.27 s (scheme 1) and 0.11 s (scheme 3)", defined in scripts/reproduction_numbers.py as the first
// sample with |h_r_fx| < 1 % of |h_r_fx(0)|. The recording resolves it to one 1 ms sample: measured
// at t = 0.265 s (h_r_fx = −1.0056 N at 0.264 s, −0.9978 N at 0.265 s) and t = 0.111 s (−1.0247,
// −0.9959 N). The margins to 1 N (≥ 2.2e-3 N) exceed the Radau results' distance to a tight
// Dormand–Prince reference (6.4e-4 N, README) by 3.4×, so the crossing sample is not an accident
// of the integrator. (Scheme 3 crosses at 0.111 s: the README's "within 0.11 s" is rounded.)
TEST(PaperCaseStudy, CompressionFallsBelowOnePercentAtTheDocumentedTimes) {
  for (const auto& [type, t_cross] : {std::pair{ControllerType::kObjectSpace, 0.265},
                                      std::pair{ControllerType::kObjectSpaceTaskSpec, 0.111}}) {
    const Recording& rec = paper_run(type).rec;
    const std::size_t fx = rec.column("h_r_fx");
    const double threshold = 0.01 * std::abs(rec.at(0, fx));
    ASSERT_NEAR(threshold, 1.0, 1e-9);
    std::size_t first = rec.rows();
    for (std::size_t r = 0; r < rec.rows() && first == rec.rows(); ++r) {
      if (std::abs(rec.at(r, fx)) < threshold) first = r;
    }
    ASSERT_LT(first, rec.rows()) << to_string(type) << " never recovers";
    // On the sample of the documented time (half an output step either side).
    EXPECT_NEAR(rec.at(first, 0), t_cross, 0.5e-3) << to_string(type);
    // And it stays recovered: |h_r_fx| < 1 N on every later sample (measured max 0.998 N, the
    // crossing sample itself; the internal force during the motion is in h_r_fy and h_r_m).
    double later = 0.0;
    for (std::size_t r = first; r < rec.rows(); ++r)
      later = std::max(later, std::abs(rec.at(r, fx)));
    EXPECT_LT(later, threshold) << to_string(type);
  }
  // The joint-space scheme never gets there (its bias is −57.6 N).
  const Recording& js = paper_run(ControllerType::kJointSpace).rec;
  EXPECT_GT(std::abs(js.at(js.rows() - 1, js.column("h_r_fx"))), 50.0);
}

// docs/model.md §9: at rest, K_P(q̄ − q) = J(q)ᵀ h(q) for each arm (gravity is compensated exactly
// and friction and damping vanish). Newton on q, independent of the simulator.
Eigen::VectorXd joint_space_equilibrium(const SystemModel& plant, const Eigen::VectorXd& q_bar,
                                        double kp) {
  std::vector<ArmData> data;
  for (const ArmModel& arm : to_arm_models(plant.arms)) data.emplace_back(arm);
  auto residual = [&](const Eigen::VectorXd& q) {
    const Vector3 x1 = forward_kinematics(plant.arms[0], data[0], q.head(3));
    const Vector3 x2 = forward_kinematics(plant.arms[1], data[1], q.tail(3));
    compute_jacobian(plant.arms[0], data[0]);
    compute_jacobian(plant.arms[1], data[1]);
    const ObjectWrenches w = compute_object_wrenches(plant.object, x1, x2);
    Eigen::VectorXd r(6);
    r.head(3) = kp * (q_bar.head(3) - q.head(3)) - data[0].J.transpose() * w.h_1;
    r.tail(3) = kp * (q_bar.tail(3) - q.tail(3)) - data[1].J.transpose() * w.h_2;
    return r;
  };
  Eigen::VectorXd q = q_bar;
  for (int it = 0; it < 50; ++it) {
    const Eigen::VectorXd r = residual(q);
    if (r.norm() < 1e-10) break;
    const Eigen::MatrixXd Jr = test::central_difference(residual, q, 1e-7);
    q -= Jr.partialPivLu().solve(r);
  }
  EXPECT_LT(residual(q).norm(), 1e-8);
  return q;
}

TEST(PaperCaseStudy, JointSpaceBiasMatchesStaticEquilibrium) {
  const SimulationSetup setup = test::paper_setup();
  JointReferenceData ref(setup.controller.model);
  ASSERT_EQ(compute_joint_reference(setup.controller.model, setup.controller.reference, ref, 4.0),
            Status::kOk);
  const Eigen::VectorXd q_eq = joint_space_equilibrium(setup.plant, ref.q_bar, 25000.0);

  // h_r at the equilibrium (docs/model.md §8).
  std::vector<ArmData> data;
  for (const ArmModel& arm : to_arm_models(setup.plant.arms)) data.emplace_back(arm);
  const Vector3 x1 = forward_kinematics(setup.plant.arms[0], data[0], q_eq.head(3));
  const Vector3 x2 = forward_kinematics(setup.plant.arms[1], data[1], q_eq.tail(3));
  const ObjectWrenches w = compute_object_wrenches(setup.plant.object, x1, x2);
  const Vector2 s(0.5 * setup.plant.object.length, 0.0);
  const Vector3 h_r_eq = 0.5 * (shift_wrench(w.h_2, x2, s) - shift_wrench(w.h_1, x1, s));

  const Recording& rec = paper_run(ControllerType::kJointSpace).rec;
  const Vector3 h_r_sim = h_r_at(rec, rec.rows() - 1);
  // A real bias: the joint-space scheme does not recover (paper §4, Fig. 6).
  EXPECT_GT(std::abs(h_r_eq.x()), 5.0);
  // Simulated steady state against the static prediction (issue #2, docs/model.md §9). Measured
  // |Δh_r| = 4.2e-11 N (7.2e-13 of |h_r_eq| = 58.4 N). The reference's own accuracy: its Newton
  // residual (2.9e-11 N·m) over the joint stiffness K_P = 2.5e4 N·m/rad is ~1e-15 rad, i.e.
  // ~1e5 N/m × 0.5 m × 1e-15 ≈ 6e-11 N of h_r. Bound 2e-10 N: 5× the measured difference, 3× the
  // reference's accuracy (the README's "7e-11 %" is this test's number).
  EXPECT_LT((h_r_sim - h_r_eq).norm(), 2e-10)
      << "sim " << h_r_sim.transpose() << " vs equilibrium " << h_r_eq.transpose();
}

// Gravitational potential −Σ m_k gᵀ c_k of all links from the recorded joint angles, written out
// here (link angles θ_k = θ_b + Σ_{j≤k} q_j, centres c_k = o_k + ℓ_ck u(θ_k)).
double gravitational_energy(const SystemModel& plant, const Recording& rec, std::size_t row) {
  std::size_t col = rec.column("q_" + plant.arms[0].name + "_1");
  double V = 0.0;
  for (const ArmModel& arm : to_arm_models(plant.arms)) {
    Vector2 o(arm.base.x(), arm.base.y());
    double theta = arm.base.z();
    for (const Link& l : arm.links) {
      theta += rec.at(row, col++);
      const Vector2 u(std::cos(theta), std::sin(theta));
      V -= l.mass * plant.gravity.dot(o + l.com * u);
      o += l.length * u;
    }
  }
  return V;
}

struct EnergyBalance {
  double residual = 0.0;      // max_k |E(t_k) − E(0) − ∫₀^t_k P dt|
  double work_tau = 0.0;      // ∫ τᵀ q̇ dt
  double work_friction = 0.0; // ∫ q̇ᵀ D q̇ dt
  double delta_gravity = 0.0; // V_g(T) − V_g(0)
  double delta_elastic_kinetic = 0.0;  // energy column: E(T) − E(0)
};

// d/dt (T + V_elastic + V_g) = τᵀ q̇ − q̇ᵀ D q̇ for the closed chain (docs/model.md §2–§3: the
// object's wrenches are ∂V/∂x_i, gravity is conservative, friction is viscous). Integrated with
// the trapezoid rule on the recorded samples.
EnergyBalance energy_balance(const SystemModel& plant, const Recording& rec) {
  const std::size_t nq = static_cast<std::size_t>(plant.nq());
  const std::size_t q0 = rec.column("q_" + plant.arms[0].name + "_1");
  const std::size_t dq0 = q0 + nq, tau0 = q0 + 2 * nq;
  const std::size_t e = rec.column("energy");
  std::vector<double> d;
  for (const ArmModel& arm : to_arm_models(plant.arms)) {
    for (const Link& l : arm.links) d.push_back(l.damping);
  }
  auto powers = [&](std::size_t r, double& p_tau, double& p_fric) {
    p_tau = p_fric = 0.0;
    for (std::size_t j = 0; j < nq; ++j) {
      const double v = rec.at(r, dq0 + j);
      p_tau += rec.at(r, tau0 + j) * v;
      p_fric += d[j] * v * v;
    }
  };
  EnergyBalance b;
  const double E0 = rec.at(0, e) + gravitational_energy(plant, rec, 0);
  double pt_prev, pf_prev;
  powers(0, pt_prev, pf_prev);
  for (std::size_t r = 1; r < rec.rows(); ++r) {
    double pt, pf;
    powers(r, pt, pf);
    const double dt = rec.at(r, 0) - rec.at(r - 1, 0);
    b.work_tau += 0.5 * dt * (pt + pt_prev);
    b.work_friction += 0.5 * dt * (pf + pf_prev);
    pt_prev = pt;
    pf_prev = pf;
    const double E = rec.at(r, e) + gravitational_energy(plant, rec, r);
    b.residual = std::max(b.residual, std::abs(E - E0 - (b.work_tau - b.work_friction)));
  }
  const std::size_t last = rec.rows() - 1;
  b.delta_gravity = gravitational_energy(plant, rec, last) - gravitational_energy(plant, rec, 0);
  b.delta_elastic_kinetic = rec.at(last, e) - rec.at(0, e);
  return b;
}

// Energy balance of the simulated closed chain, integrated over each 4 s run against the recorded
// energy column (kinetic + elastic) plus the gravitational energy recomputed above:
//   E(t) − E(0) = ∫₀ᵗ (τᵀ q̇ − q̇ᵀ D q̇) dt   at every sample.
// This replaces a check of h_a = 0, which holds by construction of the massless object whatever the
// plant does. The balance fails for a plant with a sign slip: applying +Jᵀh instead of −Jᵀh adds
// 2(V_elastic(t) − V_elastic(0)) (0.05 J of elastic energy is released on these runs), flipping
// gravity adds 2ΔV_g (ΔV_g = −28.9 J), flipping friction adds 2∫q̇ᵀDq̇ (0.65 J); a mass matrix that
// differs from the one in the kinetic energy, or torques recorded other than applied, break it too.
// Measured residual (trapezoid on 1 ms samples, its error ∝ Δt²: 7e-6 J on 0.1 ms samples):
// 7.4e-5 J (scheme 1), 7.8e-5 J (2), 7.5e-5 J (3). Bound 2e-4 J: 2.6× the largest, 250× below
// the smallest sign slip above.
TEST(PaperCaseStudy, EnergyBalanceOfThePlantHoldsOnEveryRun) {
  const SystemModel plant = test::paper_plant();
  for (ControllerType type : kSchemes) {
    const EnergyBalance b = energy_balance(plant, paper_run(type).rec);
    EXPECT_LT(b.residual, 2e-4) << to_string(type);
    // The terms being balanced are each far larger than the bound.
    EXPECT_GT(std::abs(b.work_tau), 20.0) << to_string(type);
    EXPECT_GT(std::abs(b.delta_gravity), 20.0) << to_string(type);
    EXPECT_GT(b.work_friction, 0.5) << to_string(type);
  }
  // The check fails for plants that are not the modelled one: simulated with a horizontal gravity
  // component of 0.5 m/s² or with twice the joint friction, and checked with the paper's plant
  // (measured residuals over 0.5 s: 0.18 J and 0.035 J, ≥ 170× the bound).
  for (int mutation = 0; mutation < 2; ++mutation) {
    SimulationSetup s = test::paper_setup();
    s.options.duration = 0.5;
    if (mutation == 0) s.plant.gravity.x() = 0.5;
    if (mutation == 1) {
      for (ChainModel<Planar>& arm : s.plant.arms) {
        for (ChainJoint<Planar>& j : arm.joints) j.damping *= 2.0;
      }
    }
    const Recording wrong = simulate(s, test::paper_params(ControllerType::kObjectSpace));
    const double residual = energy_balance(plant, wrong).residual;
    EXPECT_GT(residual, 50 * 2e-4) << (mutation == 0 ? "gravity" : "friction");
  }
  // The elastic energy released on the way: ½ k (1 mm)² = 0.05 J at the start.
  SystemData data(plant);
  const Recording& rec = paper_run(ControllerType::kObjectSpace).rec;
  Eigen::VectorXd x0(12);
  for (std::size_t j = 0; j < 12; ++j) x0[static_cast<Eigen::Index>(j)] = rec.at(0, 1 + j);
  plant_kinematics(plant, data, x0);
  EXPECT_NEAR(data.wrenches.energy, 0.05, 1e-10);
}

}  // namespace
}  // namespace coop
