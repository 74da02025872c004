#pragma once
/// @file
/// Inverse kinematics of one arm from no good guess: solve_chain_ik() from a warm start and from
/// restarts spread over the joint ranges, keeping the best-conditioned solution within the joint
/// limits (docs/model.md §5.3). Setup-time: it allocates, and its cost is that of up to
/// 1 + restarts solves. Used by `coop complete` (a scenario's seed postures) and Python's
/// coop.Arm.inverse_kinematics().

#include <Eigen/Core>

#include "coop/planning/chain_inverse_kinematics.hpp"

namespace coop {

struct ChainIkSearchOptions {
  ChainIkOptions ik;         ///< of every solve (respect_limits: solutions within the limits)
  int restarts = 32;         ///< postures drawn over the joint ranges, besides the warm start
  unsigned random_seed = 0;  ///< of the draws (std::mt19937): the search is deterministic
};

struct ChainIkSolution {
  Eigen::VectorXd q;  ///< the solution, or the attempt of smallest error when none converged
  ClikResult result;  ///< the solve that gave q
  double manipulability = 0.0;  ///< w = √det(J Jᵀ) at q
  /// Smallest distance of a joint with finite limits to its nearer limit at q [rad or m]
  /// (+∞ when no joint has limits), and that joint (−1 when none).
  double limit_margin = 0.0;
  int limit_joint = -1;
  int attempts = 0;   ///< solves run
  int solutions = 0;  ///< solves that converged
  bool converged() const { return ok(result.status); }
};

/// The search: solve_chain_ik() from `seed` (if not null) and from `options.restarts` postures
/// q_k = lower + u (upper − lower) per joint, u uniform in (0, 1) from the draws; a joint
/// without finite limits draws in [−π, π] (revolute) or [−1, 1] m (prismatic). A converged
/// solve from the seed is the result (the seed chooses the branch); otherwise the converged
/// solution of largest manipulability; if none converged, the attempt of smallest |e|∞.
/// @param seed size model.nq(), or null
template <class S>
ChainIkSolution search_chain_ik(const ChainModel<S>& model, const Pose<S>& X_ref,
                                const Eigen::VectorXd* seed, const ChainIkSearchOptions& options);

/// Smallest distance of q to a finite joint limit and its joint (−1 and +∞ when none).
template <class S>
std::pair<int, double> nearest_joint_limit(const ChainModel<S>& model,
                                           const Eigen::Ref<const Eigen::VectorXd>& q);

}  // namespace coop
