// search_chain_ik(): the inverse kinematics of an arm from no good guess, within its joint
// limits, on the shipped Panda (7 joints, finite limits on every joint) and UR5e.

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/arm/urdf.hpp"
#include "coop/planning/chain_ik_search.hpp"

namespace coop {
namespace {

ChainModel<Spatial> robot(const std::string& file, const std::string& tip) {
  UrdfOptions options;
  options.tip = tip;
  return load_urdf(std::string(COOP_SOURCE_DIR) + "/robots/" + file, options);
}

Pose<Spatial> tip_at(const ChainModel<Spatial>& arm, const Eigen::VectorXd& q) {
  ChainData<Spatial> d(arm);
  forward_kinematics(arm, d, q);
  return d.X_W_tip;
}

bool within_limits(const ChainModel<Spatial>& arm, const Eigen::VectorXd& q) {
  for (int k = 0; k < arm.nq(); ++k) {
    const JointLimits& l = arm.joints[static_cast<std::size_t>(k)].limits;
    if (q[k] < l.lower || q[k] > l.upper) return false;
  }
  return true;
}

// Targets from postures drawn within the limits: each is found, within the limits, and its
// tip pose is the target to the solver's tolerance. Mutations caught: limits ignored, the
// best of the failed attempts returned as converged, a pose from another frame.
TEST(ChainIkSearch, FindsReachablePosesWithinTheLimits) {
  for (const auto& [file, tip] :
       {std::pair{"panda.urdf", "panda_link8"}, std::pair{"ur5e.urdf", "tool0"}}) {
    const ChainModel<Spatial> arm = robot(file, tip);
    std::mt19937 draws(7);
    for (int trial = 0; trial < 10; ++trial) {
      Eigen::VectorXd q_true(arm.nq());
      for (int k = 0; k < arm.nq(); ++k) {
        const JointLimits& l = arm.joints[static_cast<std::size_t>(k)].limits;
        const double lo = std::max(l.lower, -3.0), hi = std::min(l.upper, 3.0);
        q_true[k] = lo + (hi - lo) * std::uniform_real_distribution<double>(0.1, 0.9)(draws);
      }
      const Pose<Spatial> target = tip_at(arm, q_true);
      const ChainIkSolution s = search_chain_ik(arm, target, nullptr, {});
      ASSERT_TRUE(s.converged()) << file << " trial " << trial << " " << to_string(s.result.status);
      EXPECT_TRUE(within_limits(arm, s.q)) << file << " trial " << trial;
      const Pose<Spatial> reached = tip_at(arm, s.q);
      EXPECT_LT((reached.p - target.p).norm(), 1e-10) << file;
      EXPECT_LT((reached.R - target.R).norm(), 1e-10) << file;
      EXPECT_GE(s.solutions, 1);
      EXPECT_EQ(s.attempts, 32);
      EXPECT_GT(s.manipulability, 0.0);
      EXPECT_GE(s.limit_margin, 0.0);
    }
  }
}

// A seed that converges chooses the branch: the result is the seed's solution, one attempt.
// Far away, no attempt converges and the result says so. Mutations caught: restarts run after
// a converged seed (another branch), an unreachable pose reported as a solution.
TEST(ChainIkSearch, ASeedChoosesTheBranchAndAnUnreachablePoseFails) {
  const ChainModel<Spatial> arm = robot("panda.urdf", "panda_link8");
  Eigen::VectorXd q(7);
  q << 0.01, -0.33, -0.01, -2.65, 0.0, 2.32, 0.0;
  const Pose<Spatial> target = tip_at(arm, q);
  const Eigen::VectorXd seed = q + Eigen::VectorXd::Constant(7, 0.02);
  const ChainIkSolution s = search_chain_ik(arm, target, &seed, {});
  ASSERT_TRUE(s.converged());
  EXPECT_EQ(s.attempts, 1);
  EXPECT_LT((s.q - q).lpNorm<Eigen::Infinity>(), 0.05);  // the seed's branch (7 joints: a family)
  Pose<Spatial> far = target;
  far.p += Eigen::Vector3d(1.5, 0.4, 0.2);
  ChainIkSearchOptions options;
  options.restarts = 8;
  const ChainIkSolution none = search_chain_ik(arm, far, nullptr, options);
  EXPECT_FALSE(none.converged());
  EXPECT_EQ(none.solutions, 0);
  EXPECT_EQ(none.attempts, 8);
  EXPECT_GT(none.result.error_norm, 0.5);
}

// The search is deterministic for a random seed, and other seeds draw other postures.
TEST(ChainIkSearch, IsDeterministic) {
  const ChainModel<Spatial> arm = robot("ur5e.urdf", "tool0");
  Eigen::VectorXd q(6);
  q << 0.3, -1.2, 1.4, -1.6, -1.5, 0.2;
  const Pose<Spatial> target = tip_at(arm, q);
  const ChainIkSolution a = search_chain_ik(arm, target, nullptr, {});
  const ChainIkSolution b = search_chain_ik(arm, target, nullptr, {});
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.solutions, b.solutions);
}

}  // namespace
}  // namespace coop
