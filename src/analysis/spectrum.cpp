#include "coop/analysis/spectrum.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace coop {

Mode make_mode(std::complex<double> eigenvalue) {
  Mode m;
  m.eigenvalue = eigenvalue;
  m.natural_frequency = std::abs(eigenvalue);
  m.damping_ratio = m.natural_frequency > 0.0 ? -eigenvalue.real() / m.natural_frequency : 1.0;
  m.time_constant = eigenvalue.real() != 0.0 ? 1.0 / std::abs(eigenvalue.real())
                                             : std::numeric_limits<double>::infinity();
  return m;
}

Spectrum compute_spectrum(const Eigen::MatrixXd& A) {
  Spectrum s;
  if (A.size() == 0) return s;
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(A, false);
  const Eigen::VectorXcd& ev = solver.eigenvalues();
  s.eigenvalues.assign(ev.data(), ev.data() + ev.size());
  std::sort(s.eigenvalues.begin(), s.eigenvalues.end(),
            [](std::complex<double> a, std::complex<double> b) {
              return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag();
            });
  s.slowest = make_mode(s.eigenvalues.front());
  const auto fastest = std::max_element(
      s.eigenvalues.begin(), s.eigenvalues.end(),
      [](std::complex<double> a, std::complex<double> b) { return std::abs(a) < std::abs(b); });
  s.fastest = make_mode(*fastest);
  s.stable = s.eigenvalues.front().real() < 0.0;
  double lo = std::numeric_limits<double>::infinity();
  double hi = 0.0;
  for (const std::complex<double>& l : s.eigenvalues) {
    if (l.real() < 0.0) {
      lo = std::min(lo, -l.real());
      hi = std::max(hi, -l.real());
    }
  }
  s.stiffness_ratio = hi > 0.0 ? hi / lo : 0.0;
  return s;
}

const char* to_string(ExplicitMethod method) {
  return method == ExplicitMethod::kEuler ? "euler" : "rk4";
}

std::complex<double> stability_polynomial(ExplicitMethod method, std::complex<double> z) {
  if (method == ExplicitMethod::kEuler) return 1.0 + z;
  // R(z) = 1 + z + z²/2 + z³/6 + z⁴/24, by Horner
  return 1.0 + z * (1.0 + z * (0.5 + z * (1.0 / 6.0 + z / 24.0)));
}

double largest_stable_step(ExplicitMethod method, std::complex<double> lambda) {
  const double r = std::abs(lambda);
  if (r == 0.0) return std::numeric_limits<double>::infinity();
  if (method == ExplicitMethod::kEuler) {
    // |1 + hλ|² ≤ 1  ⇔  h ≤ −2 Re λ / |λ|²
    return lambda.real() < 0.0 ? -2.0 * lambda.real() / (r * r) : 0.0;
  }
  const std::complex<double> direction = lambda / r;
  auto unstable = [&](double rho) { return std::abs(stability_polynomial(method, rho * direction)) > 1.0; };
  // The RK4 region lies within |z| < 3 (it reaches −2.785 on the real axis and ±2.828 on the
  // imaginary axis); scan its ray to 4.
  constexpr double kScan = 1e-3;
  constexpr double kScanEnd = 4.0;
  double lo = 0.0;
  double hi = 0.0;
  for (double rho = kScan; rho <= kScanEnd; rho += kScan) {
    if (unstable(rho)) {
      hi = rho;
      break;
    }
    lo = rho;
  }
  if (hi == 0.0) return std::numeric_limits<double>::infinity();
  if (lo == 0.0 && unstable(1e-9)) return 0.0;
  while (hi - lo > 1e-12 * hi) {
    const double mid = 0.5 * (lo + hi);
    (unstable(mid) ? hi : lo) = mid;
  }
  return lo / r;
}

double largest_stable_step(ExplicitMethod method,
                           const std::vector<std::complex<double>>& eigenvalues) {
  double h = std::numeric_limits<double>::infinity();
  for (const std::complex<double>& l : eigenvalues) h = std::min(h, largest_stable_step(method, l));
  return h;
}

}  // namespace coop
