#pragma once
/// @file
/// Check of a task reference over a horizon: the joint reference q̄(t) is computed at sampled
/// instants, the first instant where the kinematic inversion fails is diagnosed (which arm
/// cannot reach its tip target, or what the inversion returned), and the elbow branch that each
/// arm's q̄_i(t) follows is recorded.

#include <cstddef>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

#include "coop/cooperative/system_model.hpp"
#include "coop/core/status.hpp"
#include "coop/planning/kinematic_inversion.hpp"
#include "coop/planning/task_reference.hpp"

namespace coop {

/// The elbow branch the kinematic inversion followed for one arm (elbow_branch() of q̄_i(t) at
/// the instants check_reference() samples).
struct ReferenceBranch {
  std::string arm;
  Elbow requested = Elbow::kPositive;  ///< arms[i].elbow
  bool seeded = false;                 ///< arms[i].seed was given (CLIK)
  Elbow at_start = Elbow::kPositive;   ///< branch of q̄_i(0)
  /// First checked instant whose branch differs from at_start; NaN if none.
  double changes_at = std::numeric_limits<double>::quiet_NaN();
};

/// Result of check_reference().
struct ReferenceCheck {
  /// compute_joint_reference() succeeded with a finite q̄ at every sampled instant.
  bool ok = true;
  /// First sampled instant at which it failed [s]; NaN if ok.
  double time = std::numeric_limits<double>::quiet_NaN();
  /// What compute_joint_reference() returned at `time`: a failed status, or a usable one
  /// (kOk, kDamped) with a non-finite q̄. kOk if ok.
  Status status = Status::kOk;
  /// Index of the arm whose tip target at `time` lies outside its reach (or, for the 3R closed
  /// form, whose wrist lies outside its annulus); -1 if ok or if the cause is not geometric.
  int arm = -1;
  /// Why the check failed, naming the arm, the time, the tip target and the arm's reach when the
  /// cause is geometric, else the time and the status (and the CLIK residual); empty if ok.
  std::string message;
  /// q̄(0), stacked (size model.nq()); empty if the check failed at t = 0.
  Eigen::VectorXd q0;
  /// One per arm; changes_at only covers the instants before `time`.
  std::vector<ReferenceBranch> branches;
};

/// Checks that the kinematic inversion can follow the task reference over [0, horizon]: runs
/// compute_joint_reference() (one JointReferenceData, so CLIK is warm-started from instant to
/// instant) at 200 instants evenly spaced over [0, horizon] and at the end of the motion
/// (reference.task.absolute_position.duration), in increasing order, and stops at the first one
/// where it fails or returns a non-finite q̄. With the closed-form inversion the instants after
/// the end of the motion are skipped: x̄ is constant there, so they repeat the end's result.
/// @pre model.n_arms() == 2, reference.elbows has one entry per arm
ReferenceCheck check_reference(const SystemModel& model, const JointReferenceModel& reference,
                               double horizon);

/// check_reference() keeping its results by their inputs, for the points of a sweep that vary
/// only what the check does not read (the plant, the gains, the sampling): a call whose inputs
/// equal, bit for bit, an earlier call's returns that call's result without inverting again.
/// The inputs are those check_reference() reads: of `model`, each arm's name, base, tip and
/// joints (name, type, placement, axis, limits; not their damping and friction, nor the bodies'
/// inertias, which only the dynamics read), the object, the sticks and the gravity; every field
/// of `reference`; `horizon`. At most kCapacity results are kept. Not safe for concurrent use.
class ReferenceCheckCache {
 public:
  static constexpr std::size_t kCapacity = 64;

  /// check_reference(model, reference, horizon), or the result kept for equal inputs.
  ReferenceCheck check(const SystemModel& model, const JointReferenceModel& reference,
                       double horizon);
  /// Calls answered from the results kept.
  std::size_t hits() const { return hits_; }

 private:
  std::unordered_map<std::string, ReferenceCheck> results_;
  std::size_t hits_ = 0;
};

}  // namespace coop
