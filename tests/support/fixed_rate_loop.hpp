#pragma once
/// @file
/// A fixed-rate loop around a simulator, as a robot's loop drives it: advance_to(t) with t built
/// by repeated addition, t += Δt, whose ends fall a few ulps off the zero-order-hold samples.

#include <gtest/gtest.h>

#include <cmath>

#include "coop/sim/simulator.hpp"

namespace coop::test {

/// From the simulator's time t0, n calls advance_to(t += dt): each must succeed and end at t.
/// Returns how many ends fell strictly past the sample j·period nearest to them.
template <class S>
int run_fixed_rate_loop(SimulatorTpl<S>& sim, double t0, double dt, int n, double period) {
  double t = t0;
  int past = 0;
  for (int k = 0; k < n; ++k) {
    t += dt;
    past += t > std::round(t / period) * period ? 1 : 0;
    const StepStatus s = sim.advance_to(t);
    EXPECT_EQ(s, StepStatus::kOk) << "t = " << t;
    if (s != StepStatus::kOk) break;
    EXPECT_EQ(sim.time(), t);
  }
  return past;
}

}  // namespace coop::test
