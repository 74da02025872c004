#include "coop/planning/trajectory.hpp"

#include <algorithm>

namespace coop {

QuinticLaw quintic_law(double t, double duration) {
  const double tf = duration;
  const double tau = std::clamp(t / tf, 0.0, 1.0);
  const bool moving = t > 0.0 && t < tf;
  const double tau2 = tau * tau;
  // s = 10τ³ − 15τ⁴ + 6τ⁵, ds/dτ = 30τ² − 60τ³ + 30τ⁴, d²s/dτ² = 60τ − 180τ² + 120τ³
  const double s = tau2 * tau * (10.0 - 15.0 * tau + 6.0 * tau2);
  const double ds = moving ? 30.0 * tau2 * (1.0 - 2.0 * tau + tau2) / tf : 0.0;
  const double dds = moving ? 60.0 * tau * (1.0 - 3.0 * tau + 2.0 * tau2) / (tf * tf) : 0.0;
  return {s, ds, dds};
}

SegmentSample evaluate(const QuinticSegment& segment, double t) {
  const QuinticLaw law = quintic_law(t, segment.duration);
  const Vector2 delta = segment.goal - segment.start;
  return {segment.start + law.s * delta, law.ds * delta, law.dds * delta};
}

}  // namespace coop
