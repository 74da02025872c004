// The health verdict (include/coop/io/health.hpp, docs/robustness.md "The health verdict"):
// every shipped scenario is findings-free, and each finding is provoked by a run that fails
// that way, in both recording forms. Each test asserts the finding it provokes (so a check
// that is missing, or reads the wrong column, fails it) and, on the shipped scenarios, that
// there is none (so a bound that is too tight fails).

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "coop/io/health.hpp"
#include "coop/io/results.hpp"
#include "coop/io/scenario.hpp"

namespace coop {
namespace {

namespace fs = std::filesystem;

const std::string kScenarios = std::string(COOP_SOURCE_DIR) + "/scenarios/";

/// The verdict of one run of a scenario file with overrides.
HealthVerdict verdict(const std::string& file, const std::string& run,
                      const std::vector<std::string>& overrides) {
  const Scenario sc = load_scenario(kScenarios + file, overrides);
  const RunSpec* spec = nullptr;
  for (const RunSpec& r : sc.runs) {
    if (r.name == run) spec = &r;
  }
  EXPECT_NE(spec, nullptr) << run;
  if (spec == nullptr) return {};
  SimulationStats stats;
  const Recording rec = sc.is_spatial()
                            ? simulate(sc.spatial_simulation_setup(), spec->controller, &stats)
                            : simulate(sc.simulation_setup(), spec->controller, &stats);
  return assess_health(rec, stats, health_inputs(sc));
}

const HealthFinding* find(const HealthVerdict& v, const std::string& code) {
  for (const HealthFinding& f : v.findings) {
    if (f.code == code) return &f;
  }
  return nullptr;
}

std::string codes(const HealthVerdict& v) {
  std::string out;
  for (const HealthFinding& f : v.findings) out += f.code + ": " + f.what + "\n";
  return out;
}

// Every run of every shipped scenario (scenarios/*.yaml) completes without a finding. Catches
// a default bound too tight for a good run (the tracking bound is a quarter of the object's
// size: dual_arm_box's largest error of 14.7 mm against 55.9 mm), and a check that misreads a
// form (the paper's, planar object-space, spatial, three arms).
TEST(Health, EveryShippedScenarioIsFindingsFree) {
  int runs = 0;
  for (const auto& entry : fs::directory_iterator(kScenarios)) {
    if (entry.path().extension() != ".yaml") continue;
    const Scenario sc = load_scenario(entry.path().string());
    for (const RunSpec& run : sc.runs) {
      const HealthVerdict v = verdict(entry.path().filename().string(), run.name, {});
      EXPECT_TRUE(v.ok()) << entry.path().filename() << " " << run.name << ":\n" << codes(v);
      ++runs;
    }
  }
  EXPECT_GE(runs, 20);
}

// The 3 kg box held by grasps without stiffness or damping falls freely: the hands carry none
// of its weight (object_not_held from t = 0), it falls below its reference by more than its size
// (object_falling), and its position error exceeds the tracking bound (tracking_error).
TEST(Health, AFreeFallingObjectIsNotHeldAndFalls) {
  const HealthVerdict v =
      verdict("dual_arm_box.yaml", "object_space",
              {"object.grasp_stiffness=[0, 0, 0, 0, 0, 0]",
               "object.grasp_damping=[0, 0, 0, 0, 0, 0]", "object.start=relaxed"});
  const HealthFinding* held = find(v, "object_not_held");
  ASSERT_NE(held, nullptr) << codes(v);
  EXPECT_EQ(held->time, 0.0);
  EXPECT_LT(std::abs(held->value), 1e-9);  // the hands carry nothing
  const HealthFinding* fall = find(v, "object_falling");
  ASSERT_NE(fall, nullptr) << codes(v);
  // free fall: ½ g t² passes the 0.224 m bound at t = √(2 · 0.224 / 9.81) = 0.21 s
  EXPECT_NEAR(fall->time, 0.214, 0.01);
  EXPECT_GT(fall->value, 100.0);  // ½ g 5² = 123 m
  EXPECT_NE(find(v, "tracking_error"), nullptr) << codes(v);
}

// A grasp turned 90° about the hand's z axis: the box starts turned and flips
// (orientation_error from t = 0).
TEST(Health, ARotatedGraspTurnsTheObject) {
  const HealthVerdict v = verdict(
      "dual_arm_box.yaml", "object_space",
      {"object.grasps[0]={xyz: [-0.1, 0.0, 0.05], rpy: [3.141592653589793, 0.0, 1.5707963]}"});
  const HealthFinding* o = find(v, "orientation_error");
  ASSERT_NE(o, nullptr) << codes(v);
  EXPECT_GT(o->value, 0.35);
  EXPECT_EQ(o->bound, 0.35);
}

// The right arm starts 0.2 rad off on its first joint, its hand about 10 cm from where the box is
// held: a hand force at t = 0 (169 N measured, the box settled between the hands) far beyond
// the 10 N of the grasp-frame model error (2 mm on a 5,000 N/m spring). In the paper's form the
// same for arm 2 (its 100 N of model error, k_x |L − L_model|).
TEST(Health, AStartFarFromTheHeldObjectIsAnInitialForce) {
  const HealthVerdict spatial =
      verdict("dual_arm_box.yaml", "joint_space",
              {"initial.right.q=[0.21, -0.33, -0.01, -2.65, 0.0, 2.32, 0.0]"});
  const HealthFinding* f = find(spatial, "initial_force");
  ASSERT_NE(f, nullptr) << codes(spatial);
  EXPECT_EQ(f->time, 0.0);
  EXPECT_NEAR(f->bound, 100.0, 1e-9);  // 10 × 5,000 N/m × 2 mm
  EXPECT_GT(f->value, f->bound);
  // The paper's q̄_2(0) is (0.4623, 1.4877, 1.1916) rad (docs/model.md §5); 0.05 rad more on its
  // first joint moves the hand by about 3 cm against the object's 1e5 N/m.
  const Scenario paper = load_scenario(kScenarios + "paper.yaml");
  SimulationSetup setup = paper.simulation_setup();
  Eigen::VectorXd q0 = initial_state(setup).head(6);
  q0[3] += 0.05;
  setup.q0 = q0;
  SimulationStats stats;
  const Recording rec = simulate(setup, paper.runs[1].controller, &stats);
  const HealthVerdict planar = assess_health(rec, stats, health_inputs(paper));
  const HealthFinding* p = find(planar, "initial_force");
  ASSERT_NE(p, nullptr) << codes(planar);
  EXPECT_NEAR(p->bound, 1000.0, 1e-6);  // 10 × 1e5 N/m × 1 mm
  EXPECT_GT(p->value, 1000.0);
}

// Scheme 2 sampled every 4 ms instead of 1 ms: the light wrists' loop is unstable at that
// period and settles into a period-two cycle of hundreds of N·m (limit_cycle), its demand far
// beyond the effort limits (torque_demand), faster than the velocity limits
// (velocity_limits), still moving at the end (not_settled).
TEST(Health, ASampledLoopAboveItsStableBoundIsALimitCycle) {
  const HealthVerdict v =
      verdict("dual_arm_box.yaml", "joint_space", {"simulation.control_period=0.004"});
  const HealthFinding* c = find(v, "limit_cycle");
  ASSERT_NE(c, nullptr) << codes(v);
  EXPECT_GT(c->value, 100.0);
  EXPECT_NE(find(v, "torque_demand"), nullptr) << codes(v);
  EXPECT_NE(find(v, "velocity_limits"), nullptr) << codes(v);
  EXPECT_NE(find(v, "not_settled"), nullptr) << codes(v);
}

// A 100 kg box on the Pandas: the shoulders saturate (torque_demand), the arms sag onto their
// joint-2 stops (position_limits, the stop's penetration of about 0.025 rad) and the box drops
// (object_falling, tracking_error).
TEST(Health, AnObjectTooHeavyForTheArmsHitsTheirLimits) {
  const HealthVerdict v = verdict("dual_arm_box.yaml", "joint_space", {"object.mass=100"});
  const HealthFinding* p = find(v, "position_limits");
  ASSERT_NE(p, nullptr) << codes(v);
  EXPECT_GT(p->value, 0.01);
  EXPECT_LT(p->value, 0.05);
  EXPECT_NE(p->what.find("left_2"), std::string::npos) << p->what;
  EXPECT_NE(find(v, "torque_demand"), nullptr) << codes(v);
  EXPECT_NE(find(v, "object_falling"), nullptr) << codes(v);
  EXPECT_NE(find(v, "tracking_error"), nullptr) << codes(v);
}

// Scheme 3 without its null-space term, held 12 s: the Pandas' self-motion drifts (0.08 rad/s
// at the end): not_settled. With the term (as shipped) the same run is findings-free.
TEST(Health, ASelfMotionLeftFreeIsNotSettled) {
  const HealthVerdict free_motion =
      verdict("dual_arm_box.yaml", "object_space_task_spec",
              {"simulation.duration=12", "runs.object_space_task_spec.null_space_kp=0",
               "runs.object_space_task_spec.null_space_kd=0"});
  const HealthFinding* s = find(free_motion, "not_settled");
  ASSERT_NE(s, nullptr) << codes(free_motion);
  EXPECT_GT(s->value, 0.01);
  EXPECT_GT(s->time, 10.0);
  const HealthVerdict held =
      verdict("dual_arm_box.yaml", "object_space_task_spec", {"simulation.duration=12"});
  EXPECT_TRUE(held.ok()) << codes(held);
}

// `health:` keys override the bounds: a tracking bound below the paper's 0.29 mm makes its
// scheme 1 run a tracking_error, in the paper's form (|p̄_a − p_a|).
TEST(Health, HealthKeysOverrideTheBounds) {
  const HealthVerdict v = verdict("paper.yaml", "object_space", {"health.tracking_error=1e-4"});
  const HealthFinding* t = find(v, "tracking_error");
  ASSERT_NE(t, nullptr) << codes(v);
  EXPECT_EQ(t->bound, 1e-4);
  EXPECT_NEAR(t->value, 2.93e-4, 0.05e-4);  // README: 0.293 mm
  EXPECT_THROW(load_scenario(kScenarios + "paper.yaml", {"health.tracking_eror=1"}), ScenarioError);
  EXPECT_THROW(load_scenario(kScenarios + "paper.yaml", {"health.tracking_error=-1"}),
               ScenarioError);
}

}  // namespace
}  // namespace coop
