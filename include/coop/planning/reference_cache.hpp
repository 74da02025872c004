#pragma once
/// @file
/// The last few joint references by time. Integrators evaluate the right-hand side several times
/// at the same t (stages, finite-difference Jacobians), and a joint reference depends on t only.

#include <limits>

#include "coop/core/status.hpp"
#include "coop/core/types.hpp"

namespace coop {

struct ReferenceCache {
  static constexpr int kSize = 4;
  struct Entry {
    double t = std::numeric_limits<double>::quiet_NaN();
    StackedJointVector q_bar, dq_bar;
    Status status = Status::kOk;
  };

  /// Sizes every entry to nq joints (allocates nothing: the vectors are inline).
  explicit ReferenceCache(int nq = 0) {
    for (Entry& e : entries) {
      e.q_bar.setZero(nq);
      e.dq_bar.setZero(nq);
    }
  }

  /// The entry for t, or nullptr. Counts the hits. @note Real-time safe.
  const Entry* find(double t) noexcept {
    for (const Entry& e : entries) {
      if (e.t == t) {
        ++hits;
        return &e;
      }
    }
    return nullptr;
  }

  /// Stores (t, q̄, q̄̇, status) over the oldest entry. @note Real-time safe.
  void store(double t, const StackedJointVector& q_bar, const StackedJointVector& dq_bar,
             Status status) noexcept {
    Entry& e = entries[next];
    next = (next + 1) % kSize;
    e.t = t;
    e.q_bar = q_bar;
    e.dq_bar = dq_bar;
    e.status = status;
  }

  Entry entries[kSize];
  int next = 0;
  long hits = 0;
};

}  // namespace coop
