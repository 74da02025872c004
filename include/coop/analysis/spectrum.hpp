#pragma once
/// @file
/// The modes of a linearized closed loop ẋ = A x and the largest steps with which explicit
/// integrators keep them stable (docs/analysis.md §2–§3).
///
/// A mode λ has the damping ratio ζ = −Re λ / |λ| (1 for a decaying real mode, negative when it
/// grows), the natural frequency ω_n = |λ| and the time constant 1 / |Re λ|. The stiffness ratio
/// is max |Re λ| / min |Re λ| over the decaying modes.
///
/// An explicit one-step method applied to ẏ = λ y multiplies y by R(hλ) per step, R its stability
/// polynomial [Hairer & Wanner 1996, §IV.2]:
///   explicit Euler   R(z) = 1 + z
///   classical RK4    R(z) = 1 + z + z²/2 + z³/6 + z⁴/24
/// The step is stable for the mode when |R(hλ)| ≤ 1. Along the ray hλ, h > 0, the largest stable
/// step is the first exit from that region (Euler: h = −2 Re λ / |λ|², closed form); the bound of
/// a system is the minimum over its modes.

#include <complex>
#include <limits>
#include <vector>

#include <Eigen/Core>

namespace coop {

struct Mode {
  std::complex<double> eigenvalue;
  double damping_ratio = 0.0;      ///< ζ = −Re λ / |λ|
  double natural_frequency = 0.0;  ///< ω_n = |λ| [rad/s]
  double time_constant = 0.0;      ///< 1 / |Re λ| [s] (infinite for Re λ = 0)
};

Mode make_mode(std::complex<double> eigenvalue);

struct Spectrum {
  std::vector<std::complex<double>> eigenvalues;  ///< by decreasing real part (slowest first)
  Mode slowest;   ///< the mode with the largest real part (the slowest to decay)
  Mode fastest;   ///< the mode of largest |λ|
  double stiffness_ratio = 0.0;  ///< max |Re λ| / min |Re λ| over the modes with Re λ < 0
  bool stable = false;           ///< every Re λ < 0
};

/// Eigenvalues of A (Eigen's real Schur based EigenSolver) and the quantities above.
Spectrum compute_spectrum(const Eigen::MatrixXd& A);

enum class ExplicitMethod { kEuler, kRk4 };

const char* to_string(ExplicitMethod method);

/// R(z) of the method (above).
std::complex<double> stability_polynomial(ExplicitMethod method, std::complex<double> z);

/// The largest h with |R(s λ)| ≤ 1 for all s ∈ [0, h]: +∞ for λ = 0, 0 when no step is stable
/// (Re λ > 0, or Re λ = 0 for Euler). RK4: scanned along the ray in steps of 10⁻³ in |hλ|, then
/// bisected to a relative 10⁻¹².
double largest_stable_step(ExplicitMethod method, std::complex<double> lambda);

/// The minimum of largest_stable_step() over the eigenvalues.
double largest_stable_step(ExplicitMethod method,
                           const std::vector<std::complex<double>>& eigenvalues);

}  // namespace coop
