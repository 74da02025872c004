// check_reference(): the kinematic inversion of a task reference at the sampled instants, the
// diagnosis of the first failure and the elbow branches of q̄_i(t).

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "coop/cooperative/task_space.hpp"
#include "coop/planning/reference_check.hpp"
#include "planar_arm/arm_data.hpp"
#include "support/paper_fixture.hpp"

namespace coop {
namespace {

constexpr double kHorizon = 4.0;  // simulation.duration of scenarios/paper.yaml [s]

JointReferenceModel paper_reference() { return test::paper_controller_setup().reference; }

// The instants check_reference() samples: 200 evenly spaced over [0, horizon] and the end of
// the motion, in increasing order.
std::vector<double> sampled_instants(double horizon, double motion_end) {
  std::vector<double> times;
  for (int k = 0; k < 200; ++k) times.push_back(horizon * k / 199);
  times.push_back(motion_end);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

// Distance of arm i's wrist (the tip minus the last link along the tip angle) from its base at
// t; the 3R closed form reaches it when it is at most ℓ_1 + ℓ_2.
double wrist_distance(const SystemModel& model, const TaskReference& task, int i, double t) {
  TaskVector x;
  TaskVector dx;
  evaluate_task_reference(task, t, x, dx);
  Vector3 tip[2];
  Vector3 dtip[2];
  tip_poses_from_task(x, dx, tip[0], dtip[0], tip[1], dtip[1]);
  const ArmModel arm = to_arm_model(model.arms[static_cast<std::size_t>(i)]);
  const double last = arm.links.back().length;
  const Vector2 wrist =
      tip[i].head<2>() - last * Vector2(std::cos(tip[i].z()), std::sin(tip[i].z()));
  return (wrist - arm.base.head<2>()).norm();
}

TEST(ReferenceCheck, PaperTaskIsFollowedFromTheDocumentedStart) {
  const ReferenceCheck check =
      check_reference(test::paper_cooperative_model(), paper_reference(), kHorizon);
  EXPECT_TRUE(check.ok) << check.message;
  EXPECT_TRUE(check.message.empty());
  EXPECT_TRUE(std::isnan(check.time));
  EXPECT_EQ(check.status, Status::kOk);
  EXPECT_EQ(check.arm, -1);
  // docs/model.md §5: q̄_1(0) = (2.2143, −π/2, −0.6435), q̄_2(0) = (0.9273, π/2, 0.6435).
  ASSERT_EQ(check.q0.size(), 6);
  const double expected[6] = {2.2143, -kPi / 2, -0.6435, 0.9273, kPi / 2, 0.6435};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(check.q0(i), expected[i], 1e-4) << i;

  ASSERT_EQ(check.branches.size(), 2u);
  EXPECT_EQ(check.branches[0].arm, "arm1");
  EXPECT_EQ(check.branches[1].arm, "arm2");
  EXPECT_EQ(check.branches[0].requested, Elbow::kNegative);
  EXPECT_EQ(check.branches[1].requested, Elbow::kPositive);
  EXPECT_EQ(check.branches[0].at_start, Elbow::kNegative);
  EXPECT_EQ(check.branches[1].at_start, Elbow::kPositive);
  for (const ReferenceBranch& b : check.branches) {
    EXPECT_FALSE(b.seeded) << b.arm;
    EXPECT_TRUE(std::isnan(b.changes_at)) << b.arm;
  }
}

TEST(ReferenceCheck, BranchesReportTheRequestAndTheSeed) {
  JointReferenceModel reference = paper_reference();
  reference.elbows = {Elbow::kPositive, Elbow::kPositive};
  const ReferenceCheck flipped =
      check_reference(test::paper_cooperative_model(), reference, kHorizon);
  ASSERT_TRUE(flipped.ok) << flipped.message;
  EXPECT_EQ(flipped.branches[0].requested, Elbow::kPositive);
  EXPECT_EQ(flipped.branches[0].at_start, Elbow::kPositive);
  EXPECT_GT(flipped.q0(1), 0.0);

  // A CLIK seed on the positive branch for arm 1, while the elbow asks for the negative one.
  reference = paper_reference();
  reference.task.inversion = InversionMethod::kClik;
  reference.seeds = {JointVector(), JointVector()};
  reference.seeds[0] = flipped.q0.head(3);
  const ReferenceCheck seeded =
      check_reference(test::paper_cooperative_model(), reference, kHorizon);
  ASSERT_TRUE(seeded.ok) << seeded.message;
  EXPECT_TRUE(seeded.branches[0].seeded);
  EXPECT_FALSE(seeded.branches[1].seeded);
  EXPECT_EQ(seeded.branches[0].requested, Elbow::kNegative);
  EXPECT_EQ(seeded.branches[0].at_start, Elbow::kPositive);
}

TEST(ReferenceCheck, GoalOutOfReachFailsAtTheFirstSampledInstantBeyondIt) {
  // The goal (0.3, 1.5) takes arm 1's wrist beyond ℓ_1 + ℓ_2 = 0.7 m during the motion.
  const SystemModel model = test::paper_cooperative_model();
  JointReferenceModel reference = paper_reference();
  reference.task.absolute_position.goal = Vector2(0.3, 1.5);
  double first_beyond = std::nan("");
  for (const double t : sampled_instants(kHorizon, 2.0)) {
    if (wrist_distance(model, reference.task, 0, t) > 0.7 ||
        wrist_distance(model, reference.task, 1, t) > 0.7) {
      first_beyond = t;
      break;
    }
  }
  ASSERT_GT(first_beyond, 0.0);

  const ReferenceCheck check = check_reference(model, reference, kHorizon);
  EXPECT_FALSE(check.ok);
  EXPECT_EQ(check.time, first_beyond);
  EXPECT_EQ(check.status, Status::kUnreachable);
  EXPECT_EQ(check.arm, 0);
  EXPECT_EQ(check.message.rfind("arm 'arm1' cannot reach its target at t = 0.663317 s: ", 0), 0u)
      << check.message;
  EXPECT_NE(check.message.find("from its base (0, 0); the arm's reach is 0.9 m (with this tip "
                               "angle the wrist is out of range)"),
            std::string::npos)
      << check.message;
  // The start was reachable: q̄(0) and the branches up to the failure are kept.
  ASSERT_EQ(check.q0.size(), 6);
  EXPECT_NEAR(check.q0(0), 2.2143, 1e-4);
  EXPECT_EQ(check.branches[0].at_start, Elbow::kNegative);
}

TEST(ReferenceCheck, TargetBeyondTheArmsReachAtTheStartNamesTheArm) {
  JointReferenceModel reference = paper_reference();
  reference.task.absolute_position.start = Vector2(0.3, 2.0);
  const ReferenceCheck check =
      check_reference(test::paper_cooperative_model(), reference, kHorizon);
  EXPECT_FALSE(check.ok);
  EXPECT_EQ(check.time, 0.0);
  EXPECT_EQ(check.arm, 0);
  // Arm 1's tip target is p̄_a − ½ p̄_r (1, 0) = (0.2, 2.0), |(0.2, 2.0)| = 2.00998 m.
  EXPECT_EQ(check.message,
            "arm 'arm1' cannot reach its target at t = 0 s: tip (x, y, angle) = (0.2, 2, 0) is "
            "2.00998 m from its base (0, 0); the arm's reach is 0.9 m");
  EXPECT_EQ(check.q0.size(), 0);
}

TEST(ReferenceCheck, MovedBaseNamesArmTwo) {
  SystemModel model = test::paper_cooperative_model();
  model.arms[1].base = planar_pose(3.0, 0.0, 0.0);
  model.finalize();
  const ReferenceCheck check = check_reference(model, paper_reference(), kHorizon);
  EXPECT_FALSE(check.ok);
  EXPECT_EQ(check.time, 0.0);
  EXPECT_EQ(check.arm, 1);
  EXPECT_EQ(check.message,
            "arm 'arm2' cannot reach its target at t = 0 s: tip (x, y, angle) = (0.4, 0.5, "
            "3.14159) is 2.64764 m from its base (3, 0); the arm's reach is 0.9 m");
}

TEST(ReferenceCheck, InversionFailureWithinReachReportsTheStatus) {
  // One CLIK iteration cannot follow the moving reference: no arm is out of reach.
  JointReferenceModel reference = paper_reference();
  reference.task.inversion = InversionMethod::kClik;
  reference.clik.max_iterations = 1;
  const ReferenceCheck check =
      check_reference(test::paper_cooperative_model(), reference, kHorizon);
  EXPECT_FALSE(check.ok);
  EXPECT_GT(check.time, 0.0);
  EXPECT_EQ(check.status, Status::kNoConvergence);
  EXPECT_EQ(check.arm, -1);
  EXPECT_EQ(check.message.rfind("the task reference cannot be inverted at t = ", 0), 0u)
      << check.message;
  EXPECT_NE(check.message.find("compute_joint_reference returned 'no convergence' (CLIK residual "),
            std::string::npos)
      << check.message;
  EXPECT_NE(check.message.find(" after 1 iterations)"), std::string::npos) << check.message;
}

}  // namespace
}  // namespace coop

namespace coop {
namespace {

// A check's result as text, to compare two results entirely.
std::string result_text(const ReferenceCheck& c) {
  std::string out =
      fmt::format("{} {} {} {} {}\n", c.ok, c.time, static_cast<int>(c.status), c.arm, c.message);
  for (Eigen::Index k = 0; k < c.q0.size(); ++k) out += fmt::format("{} ", c.q0[k]);
  for (const ReferenceBranch& b : c.branches) {
    out += fmt::format("\n{} {} {} {} {}", b.arm, static_cast<int>(b.requested), b.seeded,
                       static_cast<int>(b.at_start), b.changes_at);
  }
  return out;
}

TEST(ReferenceCheckCache, AnswersFromKeptResultsOnlyWhenWhatTheCheckReadsIsEqual) {
  const SystemModel paper = test::paper_cooperative_model();
  const JointReferenceModel reference = paper_reference();
  // Inputs the check does not read (the bodies' inertias, joint damping) are not in the key:
  // a hit. Each input it reads is (the joint limits too): a miss, with the fresh result.
  SystemModel heavier = paper;
  heavier.arms[1].bodies[0].mass *= 1.05;
  heavier.arms[0].joints[2].damping = 3.0;
  SystemModel moved = paper;
  moved.arms[1].base.p.x() += 1.0;  // out of reach
  SystemModel shorter_object = paper;
  shorter_object.object.length = 0.19;
  shorter_object.finalize();
  SystemModel limited = paper;
  limited.arms[0].joints[0].limits.upper = 1.0;
  JointReferenceModel other_goal = reference;
  other_goal.task.absolute_position.goal.x() += 0.01;
  JointReferenceModel other_elbow = reference;
  other_elbow.elbows[0] = Elbow::kPositive;
  JointReferenceModel clik = reference;
  clik.task.inversion = InversionMethod::kClik;

  struct Case {
    const SystemModel* model;
    const JointReferenceModel* reference;
    double horizon;
    bool hit;  // answered from a kept result
  };
  const std::vector<Case> cases = {
      {&paper, &reference, kHorizon, false},   {&heavier, &reference, kHorizon, true},
      {&moved, &reference, kHorizon, false},   {&shorter_object, &reference, kHorizon, false},
      {&limited, &reference, kHorizon, false}, {&paper, &other_goal, kHorizon, false},
      {&paper, &other_elbow, kHorizon, false}, {&paper, &clik, kHorizon, false},
      {&paper, &reference, 3.0, false},        {&moved, &reference, kHorizon, true},
      {&paper, &reference, kHorizon, true},    {&paper, &other_goal, kHorizon, true},
  };
  ReferenceCheckCache cache;
  std::size_t hits = 0;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    const ReferenceCheck kept = cache.check(*c.model, *c.reference, c.horizon);
    EXPECT_EQ(result_text(kept), result_text(check_reference(*c.model, *c.reference, c.horizon)))
        << "case " << k;
    hits += c.hit ? 1 : 0;
    EXPECT_EQ(cache.hits(), hits) << "case " << k;
  }
  EXPECT_FALSE(cache.check(moved, reference, kHorizon).ok);  // a kept failure stays a failure
}

}  // namespace
}  // namespace coop
