#pragma once
// Damped least squares with damping that switches on near singularities [Chiaverini 1997]
// (docs/model.md §5, §5.3 Eq. (V)), shared by the velocity inversions of kinematic_inversion.cpp
// and chain_inverse_kinematics.cpp:
//   q̇ = Jᵀ (J Jᵀ + λ² I)⁻¹ ẋ,   λ² = (1 − (σ_min/ε)²) λ_max² if σ_min < ε, else 0.

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "coop/core/status.hpp"
#include "coop/planning/kinematic_inversion.hpp"

namespace coop::detail {

/// J Jᵀ + λ² I factored (LDLT), with λ² as above.
template <int Rows>
struct DampedNormalMatrix {
  using Square = Eigen::Matrix<double, Rows, Rows>;
  Eigen::LDLT<Square> ldlt;

  /// Factors J Jᵀ (+ λ² I). @param[out] sigma_min if not null, σ_min(J)
  /// @return kOk (undamped), kDamped.
  template <class Jacobian>
  Status compute(const Jacobian& J, const VelocityInversionOptions& opt, double* sigma_min) {
    Square A = J * J.transpose();
    ldlt.compute(A);
    // σ_min² = λ_min(J Jᵀ) ≥ det / trace^(m−1), and ≥ 1 / trace((J Jᵀ)⁻¹) (within a factor m of
    // it): when either bound clears ε², no eigenvalue solve.
    const double det = ldlt.vectorD().prod();
    const double trace = A.trace();
    const double eps2 = opt.singular_threshold * opt.singular_threshold;
    bool clearly_regular = det >= eps2 * std::pow(trace, Rows - 1);
    if (!clearly_regular && det > 0.0) {
      const double trace_inverse = ldlt.solve(Square::Identity()).trace();
      clearly_regular = trace_inverse > 0.0 && 1.0 / trace_inverse >= eps2;
    }
    double sigma = opt.singular_threshold;
    if (!clearly_regular || sigma_min != nullptr) {
      const Eigen::SelfAdjointEigenSolver<Square> eig(A, Eigen::EigenvaluesOnly);
      sigma = std::sqrt(std::max(0.0, eig.eigenvalues()[0]));
      if (sigma_min != nullptr) *sigma_min = sigma;
    }
    if (!clearly_regular && sigma < opt.singular_threshold) {
      const double r = sigma / opt.singular_threshold;
      A.diagonal().array() += (1.0 - r * r) * opt.max_damping * opt.max_damping;
      ldlt.compute(A);
      return Status::kDamped;
    }
    return Status::kOk;
  }
};

}  // namespace coop::detail
