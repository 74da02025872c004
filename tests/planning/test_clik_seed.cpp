// CLIK seeds from the elbow (elbow_seed) and the elbow branch of a configuration (elbow_branch).

#include <gtest/gtest.h>

#include <random>

#include "planar_arm/kinematics.hpp"
#include "coop/planning/kinematic_inversion.hpp"
#include "support/paper_fixture.hpp"

namespace coop {
namespace {

TEST(ClikSeed, ThreeLinkSeedIsTheClosedForm) {
  const ArmModel arm = test::paper_arm(1);
  ArmData data(arm);
  ChainData<Planar> chain_data(to_chain(arm));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    JointVector q(3);
    q << u(rng), u(rng), u(rng);
    forward_kinematics(arm, data, q);
    const Vector3 x = data.x_tip;
    for (const Elbow e : {Elbow::kPositive, Elbow::kNegative}) {
      JointVector closed(3);
      JointVector seed(3);
      ASSERT_TRUE(ok(inverse_kinematics_3r(arm, x, e, closed)));
      ASSERT_TRUE(ok(elbow_seed(arm, x, e, seed)));
      EXPECT_EQ(seed, closed);
      // elbow_branch of a 3R arm is the sign of q_2 (away from q_2 = 0, π).
      if (std::abs(std::sin(closed[1])) > 1e-6) {
        EXPECT_EQ(elbow_branch(arm, chain_data, closed), e);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 300);
}

TEST(ClikSeed, FourLinkSeedReachesTheTipOnTheRequestedBranch) {
  const ArmModel arm = test::four_link_arm(Vector3(0.6, 0.1, 0.3));
  ArmData data(arm);
  ChainData<Planar> chain_data(to_chain(arm));
  // Tip poses within reach of the virtual 3R arm (0.3, 0.45, 0.15).
  const Vector3 targets[] = {{0.9, 0.5, 1.0}, {0.2, 0.6, 2.5}, {0.7, 0.6, -0.4}};
  for (const Vector3& x : targets) {
    for (const Elbow e : {Elbow::kPositive, Elbow::kNegative}) {
      JointVector q(4);
      ASSERT_TRUE(ok(elbow_seed(arm, x, e, q)));
      EXPECT_EQ(q[2], 0.0);  // the middle links straight
      forward_kinematics(arm, data, q);
      EXPECT_LT((data.x_tip.head<2>() - x.head<2>()).norm(), 1e-12);
      EXPECT_NEAR(wrap_angle(data.x_tip.z() - x.z()), 0.0, 1e-12);
      EXPECT_EQ(elbow_branch(arm, chain_data, q), e);
    }
  }
  // Out of reach of the virtual arm; and a 2-link arm has no seed.
  JointVector q(4);
  EXPECT_EQ(elbow_seed(arm, Vector3(5.0, 0.0, 0.0), Elbow::kPositive, q), Status::kUnreachable);
  ArmModel two = arm;
  two.links.resize(2);
  EXPECT_EQ(elbow_seed(two, Vector3(0.7, 0.3, 0.0), Elbow::kPositive, q), Status::kSingular);
}

}  // namespace
}  // namespace coop
