#pragma once
/// @file
/// Completing a scenario in the object-space form from its object start pose and grasps: a seed
/// posture for every arm that has none (the inverse kinematics of its hand's start pose, searched
/// within the joint limits with restarts, the best-conditioned solution kept), and for every arm
/// the reach margin and the joint nearest its limit along the task (docs/own-robot.md,
/// `coop complete`).

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "coop/io/scenario.hpp"
#include "coop/planning/chain_ik_search.hpp"

namespace coop {

/// What the completion found for one arm.
struct ArmCompletion {
  std::string arm;
  bool searched = false;            ///< the file had no seed: it was searched for
  Eigen::VectorXd seed;             ///< the seed posture (the file's, or the one found) [rad or m]
  int attempts = 0, solutions = 0;  ///< of the search (searched only)
  double manipulability = 0.0;      ///< √det(J Jᵀ) at the seed (searched only)
  /// Along the task, at the instants the loader checks (its kReachSamples + 1): the smallest
  /// reach margin, chain_reach() − |p_hand − p_joint 1| [m], and when; the smallest distance of
  /// a joint to its limit [rad or m], which joint (empty when none has limits) and when.
  double reach = 0.0;
  double reach_margin = std::numeric_limits<double>::infinity();
  double reach_margin_time = 0.0;
  double limit_margin = std::numeric_limits<double>::infinity();
  std::string limit_joint;
  double limit_time = 0.0;
  /// Where `seed:` goes in the file's text (searched only): the byte offset of the arm's map
  /// (its first key, or `{` of a flow map).
  std::size_t insert_at = 0;
  bool flow = false;
};

struct ScenarioCompletion {
  Scenario scenario;  ///< loaded with the seeds found; scenario.text: the completed file
  std::vector<ArmCompletion> arms;
};

/// Reads a scenario file in the object-space form whose arms may omit `seed:`, finds each
/// missing seed (search_chain_ik() on the hand's reference at t = 0, with `search`), and returns
/// the scenario with the file's text completed by a `seed:` entry per such arm (the rest byte for
/// byte). An arm's search that finds no solution within the limits is reported as a
/// ScenarioError at the arm. @throws ScenarioError as load_scenario().
ScenarioCompletion complete_scenario(const std::string& path,
                                     const ChainIkSearchOptions& search = {});

}  // namespace coop
