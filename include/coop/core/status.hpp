#pragma once
/// @file
/// Status codes of numerical routines on the real-time path (KDL convention: negative = failed,
/// zero = success, positive = degraded but usable).

#include <string_view>

namespace coop {

enum class Status : int {
  kOk = 0,
  kDamped = 1,          ///< Converged, but the damping of a least-squares solve was active.
  kNoConvergence = -1,  ///< An iterative solver ran out of iterations.
  kUnreachable = -2,    ///< The target lies outside the workspace.
  kSingular = -3,       ///< A matrix that must be invertible is (numerically) singular.
};

constexpr bool ok(Status s) { return static_cast<int>(s) >= 0; }

constexpr std::string_view to_string(Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kDamped: return "damped";
    case Status::kNoConvergence: return "no convergence";
    case Status::kUnreachable: return "unreachable";
    case Status::kSingular: return "singular";
  }
  return "unknown";
}

}  // namespace coop
