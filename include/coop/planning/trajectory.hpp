#pragma once
/// @file
/// Quintic point-to-point time law on a straight segment, held at the goal afterwards
/// (docs/model.md §5):
///   s(τ) = 10τ³ − 15τ⁴ + 6τ⁵,  τ = t / t_f,  p(t) = p_0 + s(τ)(p_f − p_0),
/// zero velocity and acceleration at both ends; p(t) = p_0 for t < 0, p_f for t > t_f.

#include "coop/core/types.hpp"

namespace coop {

/// The time law s(t) ∈ [0, 1] and its derivatives ṡ, s̈ for a motion of duration t_f > 0.
struct QuinticLaw {
  double s, ds, dds;
};
/// @note Real-time safe.
QuinticLaw quintic_law(double t, double duration);

struct QuinticSegment {
  Vector2 start = Vector2::Zero();  ///< p_0 [m]
  Vector2 goal = Vector2::Zero();   ///< p_f [m]
  double duration = 1.0;            ///< t_f > 0 [s]
};

/// Position, velocity and acceleration of a QuinticSegment at time t.
struct SegmentSample {
  Vector2 p, dp, ddp;
};

/// @note Real-time safe.
SegmentSample evaluate(const QuinticSegment& segment, double t);

}  // namespace coop
