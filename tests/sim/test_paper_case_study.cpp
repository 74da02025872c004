// The paper's case study (spec §7–§9): initial internal force, tracking, recovery of schemes 1
// and 3, and the scheme-2 bias against an independent static-equilibrium solve.

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <map>

#include "coop/arm/kinematics.hpp"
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
    // Spec §7–§8: 1 mm × 1e5 N/m, compression negative. The moment is zero up to round-off.
    EXPECT_MATRIX_NEAR(h_r0, Vector3(-100.0, 0.0, 0.0), 1e-9) << to_string(type);
  }
}

TEST(PaperCaseStudy, AllSchemesTrackTheAbsolutePosition) {
  for (ControllerType type : kSchemes) {
    const Recording& rec = paper_run(type).rec;
    const std::size_t px = rec.column("p_a_x");
    const std::size_t rx = rec.column("p_a_ref_x");
    double max_err = 0.0;
    for (std::size_t r = 0; r < rec.rows(); ++r) {
      max_err = std::max(max_err, std::hypot(rec.at(r, rx) - rec.at(r, px),
                                             rec.at(r, rx + 1) - rec.at(r, px + 1)));
    }
    // The path is 141 mm long; "satisfactory tracking" (paper §4): within 2 mm all along.
    EXPECT_LT(max_err, 2e-3) << to_string(type);
    // At rest at the goal by t = 4 s.
    const std::size_t last = rec.rows() - 1;
    EXPECT_NEAR(rec.at(last, px), 0.2, 5e-4) << to_string(type);
    EXPECT_NEAR(rec.at(last, px + 1), 0.4, 5e-4) << to_string(type);
  }
}

TEST(PaperCaseStudy, ObjectSpaceSchemesRecoverFromTheModellingError) {
  for (ControllerType type : {ControllerType::kObjectSpace, ControllerType::kObjectSpaceTaskSpec}) {
    const Recording& rec = paper_run(type).rec;
    const Vector3 h_end = h_r_at(rec, rec.rows() - 1);
    // Spec §9 / issue: |h_r| below 1 % of its initial 100 N by t = 4 s.
    EXPECT_LT(h_end.norm(), 1.0) << to_string(type) << ": h_r(4) = " << h_end.transpose();
  }
}

// Spec §9: at rest, K_P(q̄ − q) = J(q)ᵀ h(q) for each arm (gravity is compensated exactly and
// friction and damping vanish). Newton on q, independent of the simulator.
Eigen::VectorXd joint_space_equilibrium(const PlantModel& plant, const Eigen::VectorXd& q_bar,
                                        double kp) {
  std::vector<ArmData> data;
  for (const ArmModel& arm : plant.arms) data.emplace_back(arm);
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

  // h_r at the equilibrium (spec §8).
  std::vector<ArmData> data;
  for (const ArmModel& arm : setup.plant.arms) data.emplace_back(arm);
  const Vector3 x1 = forward_kinematics(setup.plant.arms[0], data[0], q_eq.head(3));
  const Vector3 x2 = forward_kinematics(setup.plant.arms[1], data[1], q_eq.tail(3));
  const ObjectWrenches w = compute_object_wrenches(setup.plant.object, x1, x2);
  const Vector2 s(0.5 * setup.plant.object.length, 0.0);
  const Vector3 h_r_eq = 0.5 * (shift_wrench(w.h_2, x2, s) - shift_wrench(w.h_1, x1, s));

  const Recording& rec = paper_run(ControllerType::kJointSpace).rec;
  const Vector3 h_r_sim = h_r_at(rec, rec.rows() - 1);
  // A real bias: the joint-space scheme does not recover (paper §4, Fig. 6).
  EXPECT_GT(std::abs(h_r_eq.x()), 5.0);
  // Simulated steady state within 1 % of the static prediction (issue #2, spec §9).
  EXPECT_LT((h_r_sim - h_r_eq).norm(), 0.01 * h_r_eq.norm())
      << "sim " << h_r_sim.transpose() << " vs equilibrium " << h_r_eq.transpose();
}

TEST(PaperCaseStudy, AbsoluteWrenchVanishesForTheMasslessObject) {
  for (ControllerType type : kSchemes) {
    const Recording& rec = paper_run(type).rec;
    const std::size_t c = rec.column("h_a_fx");
    double worst = 0.0;
    for (std::size_t r = 0; r < rec.rows(); ++r) {
      worst = std::max({worst, std::abs(rec.at(r, c)), std::abs(rec.at(r, c + 1)),
                        std::abs(rec.at(r, c + 2))});
    }
    // f_1 + f_2 = 0 exactly; the moments balance about the object centre (spec §3).
    EXPECT_LT(worst, 1e-8) << to_string(type);
  }
}

}  // namespace
}  // namespace coop
