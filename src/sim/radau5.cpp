#include "coop/sim/radau5.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>

namespace coop {

namespace {

// Radau IIA, s = 3 [Hairer & Wanner 1996, Table IV.5.6]
const double kSq6 = std::sqrt(6.0);
const double kC1 = (4.0 - kSq6) / 10.0;
const double kC2 = (4.0 + kSq6) / 10.0;
const double kA[3][3] = {
    {(88.0 - 7.0 * kSq6) / 360.0, (296.0 - 169.0 * kSq6) / 1800.0, (-2.0 + 3.0 * kSq6) / 225.0},
    {(296.0 + 169.0 * kSq6) / 1800.0, (88.0 + 7.0 * kSq6) / 360.0, (-2.0 - 3.0 * kSq6) / 225.0},
    {(16.0 - kSq6) / 36.0, (16.0 + kSq6) / 36.0, 1.0 / 9.0}};
const double kC[3] = {kC1, kC2, 1.0};
// Embedded error estimate of RADAU5: err = (γ₀/h I − J)⁻¹ (f(x₀) + Σ dᵢ Zᵢ / h)
const double kD1 = -(13.0 + 7.0 * kSq6) / 3.0;
const double kD2 = (-13.0 + 7.0 * kSq6) / 3.0;
const double kD3 = -1.0 / 3.0;
const double kGamma0 = 30.0 / (6.0 + std::cbrt(81.0) - std::cbrt(9.0));  // real eigenvalue of A⁻¹

constexpr int kMaxNewton = 7;
constexpr double kSafe = 0.9;
constexpr double kFacMin = 1.0 / 8.0;  // quot ≥ 1/8: growth at most 8×
constexpr double kFacMax = 5.0;        // quot ≤ 5: shrink at most 5×
constexpr double kThetaReuse = 1e-3;   // reuse J when the Newton contraction was below this
constexpr double kUround = std::numeric_limits<double>::epsilon();

// The eigenbasis of A⁻¹ [Hairer & Wanner 1996, §IV.8]: T = (v₁, Re v₂, Im v₂) with A⁻¹ v₁ = γ v₁
// and A⁻¹ v₂ = (α + iβ) v₂, so that Λ = T⁻¹ A⁻¹ T = diag(γ, [α β; −β α]).
struct StageBasis {
  double T[3][3];      // ΔZ_i = Σ_j T_ij ΔW_j
  double Ti[3][3];     // T⁻¹
  double P[3][3];      // T⁻¹ A⁻¹
  double Ti1[3];       // T⁻¹ (1, 1, 1)ᵀ
  double alpha, beta;  // the complex eigenvalues α ± iβ of A⁻¹
};

StageBasis make_stage_basis() {
  Eigen::Matrix3d A;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) A(i, j) = kA[i][j];
  }
  const Eigen::Matrix3d Ainv = A.inverse();
  const Eigen::EigenSolver<Eigen::Matrix3d> es(Ainv);
  int real = 0, pair = 0;
  for (int k = 0; k < 3; ++k) {
    const std::complex<double> l = es.eigenvalues()[k];
    if (l.imag() == 0.0) real = k;
    if (l.imag() > 0.0) pair = k;
  }
  Eigen::Matrix3d T;
  T.col(0) = es.eigenvectors().col(real).real();
  T.col(1) = es.eigenvectors().col(pair).real();
  T.col(2) = es.eigenvectors().col(pair).imag();
  const Eigen::Matrix3d Ti = T.inverse();
  const Eigen::Matrix3d P = Ti * Ainv;
  const Eigen::Vector3d Ti1 = Ti * Eigen::Vector3d::Ones();
  StageBasis b{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      b.T[i][j] = T(i, j);
      b.Ti[i][j] = Ti(i, j);
      b.P[i][j] = P(i, j);
    }
    b.Ti1[i] = Ti1[i];
  }
  b.alpha = es.eigenvalues()[pair].real();
  b.beta = es.eigenvalues()[pair].imag();
  return b;
}

const StageBasis& stage_basis() {
  static const StageBasis basis = make_stage_basis();
  return basis;
}

// inv = (P⁻¹ L U)⁻¹ in place, without the temporaries of PartialPivLU::inverse().
void invert(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu, Eigen::MatrixXd& inv) {
  inv.setZero();
  const auto& p = lu.permutationP().indices();
  for (Eigen::Index j = 0; j < inv.cols(); ++j) inv(p[j], j) = 1.0;
  lu.matrixLU().triangularView<Eigen::UnitLower>().solveInPlace(inv);
  lu.matrixLU().triangularView<Eigen::Upper>().solveInPlace(inv);
}

// Lagrange basis of the collocation polynomial through θ = 0, c₁, c₂, 1 (values 0, Z₁, Z₂, Z₃).
void lagrange(double th, double w[3]) {
  // u(θ) = Σ Zᵢ ℓᵢ(θ), ℓᵢ vanishing at 0 and at the two other nodes.
  w[0] = th * (th - kC2) * (th - 1.0) / (kC1 * (kC1 - kC2) * (kC1 - 1.0));
  w[1] = th * (th - kC1) * (th - 1.0) / (kC2 * (kC2 - kC1) * (kC2 - 1.0));
  w[2] = th * (th - kC1) * (th - kC2) / (1.0 * (1.0 - kC1) * (1.0 - kC2));
}

// out = μ v for complex μ and v = v_re + i v_im, as real and imaginary parts (no aliasing).
template <class In, class Out>
void complex_scale(double mu_re, double mu_im, const In& v_re, const In& v_im, Out out_re,
                   Out out_im) {
  out_re = mu_re * v_re - mu_im * v_im;
  out_im = mu_im * v_re + mu_re * v_im;
}

int checked_second_order(int n, const Radau5Options& options) {
  if (n < 1 || options.second_order < 0 || 2 * options.second_order > n) {
    throw std::invalid_argument(
        "Radau5: need n >= 1 and 0 <= 2 second_order <= n (n = " + std::to_string(n) +
        ", second_order = " + std::to_string(options.second_order) + ")");
  }
  return options.second_order;
}

}  // namespace

Radau5::Radau5(int n, const Radau5Options& options)
    : n_(n),
      m_(checked_second_order(n, options)),
      r_(n - m_),
      options_(options),
      x_(Eigen::VectorXd::Zero(n)),
      x_old_(Eigen::VectorXd::Zero(n)),
      f0_(Eigen::VectorXd::Zero(n)),
      scal_(Eigen::VectorXd::Ones(n)),
      Z_(Eigen::VectorXd::Zero(3 * n)),
      dZ_(Eigen::VectorXd::Zero(3 * n)),
      dW_(Eigen::VectorXd::Zero(3 * n)),
      F_(Eigen::VectorXd::Zero(3 * n)),
      rhs3_(Eigen::VectorXd::Zero(3 * n)),
      xs_(Eigen::VectorXd::Zero(n)),
      fs_(Eigen::VectorXd::Zero(n)),
      err_(Eigen::VectorXd::Zero(n)),
      x_pert_(Eigen::VectorXd::Zero(n)),
      f_pert_(Eigen::VectorXd::Zero(n)),
      cont_(Eigen::VectorXd::Zero(3 * n)),
      J_(Eigen::MatrixXd::Zero(n, n)),
      J_rq_(Eigen::MatrixXd::Zero(r_, m_)),
      E_(Eigen::MatrixXd::Identity(r_, r_)),
      E_inv_(Eigen::MatrixXd::Identity(r_, r_)),
      C_(Eigen::MatrixXd::Identity(2 * r_, 2 * r_)),
      C_inv_(Eigen::MatrixXd::Identity(2 * r_, 2 * r_)),
      rho_(Eigen::VectorXd::Zero(2 * r_)),
      w_(Eigen::VectorXd::Zero(2 * r_)),
      gq_(Eigen::VectorXd::Zero(2 * m_)),
      lu_E_(r_),
      lu_C_(2 * r_) {
  stage_basis();
  // RADAU5's tolerance transformation: rtol' = 0.1 rtol^(2/3), atol' = rtol' atol / rtol.
  rtol_ = 0.1 * std::pow(options.rtol, 2.0 / 3.0);
  atol_ = rtol_ * options.atol / options.rtol;
  lu_E_.compute(E_);
  lu_C_.compute(C_);
}

void Radau5::reset(double t, const Eigen::Ref<const Eigen::VectorXd>& x) noexcept {
  t_ = t_old_ = t;
  x_ = x;
  x_old_ = x;
  h_ = options_.h_initial;
  h_old_ = 0.0;
  jacobian_fresh_ = false;
  jacobian_valid_ = false;
  have_decomposition_ = false;
  f0_current_ = false;
  first_ = true;
  jump_ = false;
  last_rejected_ = false;
  faccon_ = 1.0;
  theta_ = 1.0;
  accepted_ = 0;
  err_acc_ = 1e-2;
  cont_.setZero();
  stats_ = {};
}

void Radau5::restart(double t, const Eigen::Ref<const Eigen::VectorXd>& x) noexcept {
  // Continuing from the end of the last step: the solution is continuous across the jump of
  // its derivative, so the last collocation polynomial still gives the Newton starting values.
  const bool continues = t == t_ && x == x_ && h_old_ > 0.0;
  jump_ = continues;
  if (!continues) {
    t_old_ = t;
    x_old_ = x;
    h_old_ = 0.0;
    cont_.setZero();
  }
  t_ = t;
  x_ = x;
  jacobian_fresh_ = false;
  f0_current_ = false;
  first_ = true;
  last_rejected_ = false;
}

void Radau5::evaluate(OdeSystem& system, double t, const Eigen::VectorXd& x,
                      Eigen::VectorXd& dx) noexcept {
  ++stats_.evaluations;
  system.rhs(t, x, dx);
}

void Radau5::compute_jacobian(OdeSystem& system) noexcept {
  // Forward differences, δ_j = √(ε max(10⁻⁵, |x_j|)) as in RADAU5; f0_ = f(t, x) is current.
  x_pert_ = x_;
  for (int j = 0; j < n_; ++j) {
    const double delta = std::sqrt(kUround * std::max(1e-5, std::abs(x_[j])));
    x_pert_[j] = x_[j] + delta;
    evaluate(system, t_, x_pert_, f_pert_);
    J_.col(j) = (f_pert_ - f0_) / delta;
    x_pert_[j] = x_[j];
  }
  ++stats_.jacobians;
  jacobian_fresh_ = true;
  jacobian_valid_ = true;
  have_decomposition_ = false;
}

void Radau5::decompose(double h) noexcept {
  // Each block λ I − J of the stage system, λ = γ/h and λ = (α − iβ)/h. With q̇ = v (m > 0) the
  // rows of q give w_q = (g_q + w_v)/λ, and the other rows the reduced system
  //   (λ I − J_rr − K/λ) w_r = g_r + J_rq g_q/λ,   K = [J_rq 0] (K w_r = J_rq w_v).
  const StageBasis& b = stage_basis();
  const auto J_rr = J_.bottomRightCorner(r_, r_);
  J_rq_ = J_.bottomLeftCorner(r_, m_);
  lambda_ = kGamma0 / h;
  E_ = -J_rr;
  E_.diagonal().array() += lambda_;
  E_.leftCols(m_) -= J_rq_ / lambda_;
  // S = A + iB for λ = (α − iβ)/h, in the real form C = [A −B; B A] acting on (Re w; Im w)
  const std::complex<double> lambda_c(b.alpha / h, -b.beta / h);
  const std::complex<double> mu = 1.0 / lambda_c;
  mu_re_ = mu.real();
  mu_im_ = mu.imag();
  auto A = C_.topLeftCorner(r_, r_);
  auto B = C_.bottomLeftCorner(r_, r_);
  A = -J_rr;
  A.diagonal().array() += lambda_c.real();
  A.leftCols(m_) -= mu_re_ * J_rq_;
  B.setZero();
  B.diagonal().setConstant(lambda_c.imag());
  B.leftCols(m_) -= mu_im_ * J_rq_;
  C_.bottomRightCorner(r_, r_) = A;
  C_.topRightCorner(r_, r_) = -B;
  lu_E_.compute(E_);
  lu_C_.compute(C_);
  invert(lu_E_, E_inv_);
  invert(lu_C_, C_inv_);
  ++stats_.decompositions;
  have_decomposition_ = true;
}

void Radau5::solve_real(const Eigen::Ref<const Eigen::VectorXd>& g,
                        Eigen::Ref<Eigen::VectorXd> w) noexcept {
  auto rho = rho_.head(r_);
  rho = g.tail(r_);
  rho.noalias() += (1.0 / lambda_) * (J_rq_ * g.head(m_));
  w.tail(r_).noalias() = E_inv_ * rho;
  w.head(m_) = (g.head(m_) + w.segment(m_, m_)) / lambda_;
}

void Radau5::solve_stages() noexcept {
  // ((Λ/h)⊗I − I⊗J) ΔW = G: ΔW₁ = (γ/h − J)⁻¹ G₁, ΔW₂ + iΔW₃ = ((α − iβ)/h − J)⁻¹ (G₂ + iG₃);
  // then ΔZ = (T⊗I) ΔW.
  solve_real(rhs3_.head(n_), dW_.head(n_));
  const auto g2 = rhs3_.segment(n_, n_);
  const auto g3 = rhs3_.segment(2 * n_, n_);
  auto w2 = dW_.segment(n_, n_);
  auto w3 = dW_.segment(2 * n_, n_);
  // ρ = g_r + J_rq g_q/λ, g_q/λ = μ (g2_q + i g3_q)
  auto a = gq_.head(m_);
  auto c = gq_.tail(m_);
  complex_scale(mu_re_, mu_im_, g2.head(m_), g3.head(m_), a, c);
  rho_.head(r_) = g2.tail(r_);
  rho_.head(r_).noalias() += J_rq_ * a;
  rho_.tail(r_) = g3.tail(r_);
  rho_.tail(r_).noalias() += J_rq_ * c;
  w_.noalias() = C_inv_ * rho_;
  w2.tail(r_) = w_.head(r_);
  w3.tail(r_) = w_.tail(r_);
  // w_q = (g_q + w_v)/λ
  a = g2.head(m_) + w_.head(m_);
  c = g3.head(m_) + w_.segment(r_, m_);
  complex_scale(mu_re_, mu_im_, a, c, w2.head(m_), w3.head(m_));
  transform_stages();
}

void Radau5::transform_stages() noexcept {
  // ΔZ = (T⊗I) ΔW
  const StageBasis& b = stage_basis();
  for (int i = 0; i < 3; ++i) {
    dZ_.segment(i * n_, n_) = b.T[i][0] * dW_.head(n_) + b.T[i][1] * dW_.segment(n_, n_) +
                              b.T[i][2] * dW_.segment(2 * n_, n_);
  }
}

void Radau5::solve_jump(const Eigen::VectorXd& df) noexcept {
  // solve_stages() for G = (T⁻¹ 1)⊗Δf, with Δf's first m rows taken as zero: there Δf = q̇(x) −
  // F₃,q is the last Newton correction of q̇ = v, within the Newton tolerance, and Δf only moves
  // the starting values. Each block's right-hand side is then a multiple of f = Δf_r: ΔW₁ =
  // (T⁻¹1)₁ E⁻¹ f, and with C⁻¹ = [P −Q; Q P], the real form of S⁻¹ = P + iQ,
  // ΔW₂ + iΔW₃ = ((T⁻¹1)₂ + i(T⁻¹1)₃)(P f + i Q f); the rows of q follow as w_q = w_v/λ.
  const StageBasis& b = stage_basis();
  const auto f = df.tail(r_);
  auto Ef = rho_.head(r_);
  auto Pf = w_.head(r_);
  auto Qf = w_.tail(r_);
  Ef.noalias() = E_inv_ * f;
  Pf.noalias() = C_inv_.topLeftCorner(r_, r_) * f;
  Qf.noalias() = C_inv_.bottomLeftCorner(r_, r_) * f;
  auto w1 = dW_.head(n_);
  auto w2 = dW_.segment(n_, n_);
  auto w3 = dW_.segment(2 * n_, n_);
  w1.tail(r_) = b.Ti1[0] * Ef;
  w2.tail(r_) = b.Ti1[1] * Pf - b.Ti1[2] * Qf;
  w3.tail(r_) = b.Ti1[2] * Pf + b.Ti1[1] * Qf;
  // the rows of q: w_q = w_v/λ
  w1.head(m_) = w1.segment(m_, m_) / lambda_;
  complex_scale(mu_re_, mu_im_, w2.segment(m_, m_), w3.segment(m_, m_), w2.head(m_), w3.head(m_));
  transform_stages();
}

double Radau5::scaled_norm(const Eigen::VectorXd& v, int blocks) const noexcept {
  double s = 0.0;
  for (int b = 0; b < blocks; ++b) {
    s += (v.segment(b * n_, n_).array() / scal_.array()).square().sum();
  }
  return std::sqrt(s / static_cast<double>(blocks * n_));
}

Radau5Status Radau5::step(OdeSystem& system, double t_limit) noexcept {
  const double fnewt = std::max(10.0 * kUround / rtol_, std::min(0.03, std::sqrt(rtol_)));
  const StageBasis& b = stage_basis();
  if (!f0_current_) {
    evaluate(system, t_, x_, f0_);
    if (!f0_.allFinite()) return Radau5Status::kNotFinite;
    f0_current_ = true;
  }
  while (true) {
    const double remaining = t_limit - t_;
    double h = std::min({h_, options_.h_max, remaining});
    // Avoid a sliver of a step just before t_limit.
    if (h < remaining && remaining < 1.05 * h) h = remaining;
    if (h < options_.h_min && h < remaining) return Radau5Status::kStepTooSmall;
    if (!jacobian_valid_) compute_jacobian(system);
    // A step that differs from the factorized one by round-off only (sample instants are
    // t₀ + k T, so T − (t_k − t) wobbles in the last bits) keeps the simplified-Newton matrix.
    if (!have_decomposition_ || std::abs(h - h_old_decomposed_) > 1e-10 * h_old_decomposed_) {
      decompose(h);
      h_old_decomposed_ = h;
    }
    scal_ = (atol_ + rtol_ * x_.array().abs()).matrix();

    // Starting values: the previous collocation polynomial extrapolated, or zero.
    if (h_old_ <= 0.0) {
      Z_.setZero();
    } else {
      for (int i = 0; i < 3; ++i) {
        double w[3];
        lagrange(1.0 + kC[i] * h / h_old_, w);
        Z_.segment(i * n_, n_) = w[0] * cont_.segment(0, n_) + w[1] * cont_.segment(n_, n_) +
                                 w[2] * cont_.segment(2 * n_, n_) - cont_.segment(2 * n_, n_);
      }
      if (jump_) {
        // ẋ jumped by Δf = f(t, x) − F₃ (the last stage of the last step, before the jump): the
        // Newton step for it, (I − h A⊗J) δZ = h (A⊗I)(1⊗Δf), i.e. G = (T⁻¹ 1)⊗Δf.
        fs_ = f0_ - F_.segment(2 * n_, n_);
        solve_jump(fs_);
        Z_ += dZ_;
      }
    }
    jump_ = false;

    // Simplified Newton on (I − h A⊗J) ΔZ = −Z + h (A⊗I) F(Z).
    faccon_ = std::pow(std::max(faccon_, kUround), 0.8);
    theta_ = kThetaReuse;  // a first-iteration convergence counts as fast contraction
    double dyno_old = 0.0, thq_old = 0.0;
    bool converged = false;
    int newt = 0;
    while (true) {
      ++newt;
      if (newt > kMaxNewton) {
        break;
      }
      for (int i = 0; i < 3; ++i) {
        xs_ = x_ + Z_.segment(i * n_, n_);
        evaluate(system, t_ + kC[i] * h, xs_, fs_);
        F_.segment(i * n_, n_) = fs_;
      }
      if (!F_.allFinite()) {
        break;
      }
      // G = (T⁻¹⊗I)(F − ((h A)⁻¹⊗I) Z), the residual −Z + h (A⊗I) F in the eigenbasis.
      for (int k = 0; k < 3; ++k) {
        auto g = rhs3_.segment(k * n_, n_);
        g.setZero();
        for (int j = 0; j < 3; ++j) {
          g += b.Ti[k][j] * F_.segment(j * n_, n_) - (b.P[k][j] / h) * Z_.segment(j * n_, n_);
        }
      }
      solve_stages();
      const double dyno = scaled_norm(dZ_, 3);
      if (newt > 1) {
        const double thq = dyno / dyno_old;
        theta_ = newt == 2 ? thq : std::sqrt(thq * thq_old);
        thq_old = thq;
        if (theta_ < 0.99) {
          faccon_ = theta_ / (1.0 - theta_);
          const double dyth = faccon_ * dyno * std::pow(theta_, kMaxNewton - 1 - newt) / fnewt;
          if (dyth >= 1.0) {
            // Too slow to converge within the iteration budget: a smaller step.
            const double qnewt = std::max(1e-4, std::min(20.0, dyth));
            h_ = 0.8 * std::pow(qnewt, -1.0 / (4.0 + kMaxNewton - 1 - newt)) * h;
            break;
          }
        } else {
          break;
        }
      }
      dyno_old = std::max(dyno, kUround);
      Z_ += dZ_;
      if (faccon_ * dyno <= fnewt) {
        converged = true;
        break;
      }
    }
    if (!converged) {
      ++stats_.rejected;
      last_rejected_ = true;
      if (h_ >= h) h_ = 0.5 * h;
      // Retry with a Jacobian evaluated at the step's start.
      if (!jacobian_fresh_) compute_jacobian(system);
      if (h_ < options_.h_min) return Radau5Status::kStepTooSmall;
      continue;
    }

    // Error estimate.
    for (int k = 0; k < n_; ++k) {
      fs_[k] = (kD1 * Z_[k] + kD2 * Z_[n_ + k] + kD3 * Z_[2 * n_ + k]) / h;
    }
    xs_ = f0_ + fs_;
    solve_real(xs_, err_);
    double err = std::max(scaled_norm(err_, 1), 1e-10);
    if (err >= 1.0 && (first_ || last_rejected_)) {
      xs_ = x_ + err_;
      evaluate(system, t_, xs_, f_pert_);
      xs_ = f_pert_ + fs_;
      solve_real(xs_, err_);
      err = std::max(scaled_norm(err_, 1), 1e-10);
    }
    // h_new = h / quot, with a safety factor that accounts for the Newton effort.
    const double fac =
        std::min(kSafe, kSafe * (1.0 + 2.0 * kMaxNewton) / (newt + 2.0 * kMaxNewton));
    double quot = std::max(kFacMin, std::min(kFacMax, std::pow(err, 0.25) / fac));
    double h_new = h / quot;
    if (err < 1.0) {
      // Accepted. Predictive step-size control of Gustafsson.
      first_ = false;
      ++accepted_;
      ++stats_.steps;
      if (accepted_ > 1) {
        double facgus = (h_acc_ / h) * std::pow(err * err / err_acc_, 0.25) / kSafe;
        facgus = std::max(kFacMin, std::min(kFacMax, facgus));
        quot = std::max(quot, facgus);
        h_new = h / quot;
      }
      h_acc_ = h;
      err_acc_ = std::max(1e-2, err);
      x_old_ = x_;
      t_old_ = t_;
      x_ += Z_.segment(2 * n_, n_);
      t_ += h;
      if (t_limit - t_ <= 1e-14 * std::max(1.0, std::abs(t_limit))) t_ = t_limit;
      cont_ = Z_;
      h_old_ = h;
      // f(t, x) at the new point is evaluated by the next step, after a restart() if the
      // right-hand side jumps here.
      f0_current_ = false;
      if (!x_.allFinite()) return Radau5Status::kNotFinite;
      if (last_rejected_) h_new = std::min(h_new, h);
      last_rejected_ = false;
      // Keep h (and the factorization) when the change would be small.
      const double qt = h_new / h;
      jacobian_fresh_ = false;
      jacobian_valid_ = theta_ <= kThetaReuse;  // fast contraction: reuse J at the new point
      h_ = jacobian_valid_ && qt >= 1.0 && qt <= 1.2 ? h : h_new;
      return Radau5Status::kOk;
    }
    // Rejected by the error test.
    ++stats_.rejected;
    last_rejected_ = true;
    h_ = first_ ? 0.1 * h : h_new;
    if (h_ < options_.h_min) return Radau5Status::kStepTooSmall;
  }
}

void Radau5::interpolate(double t, Eigen::Ref<Eigen::VectorXd> x) const noexcept {
  if (h_old_ <= 0.0 || t >= t_) {
    x = x_;
    return;
  }
  // θ on the last step [t_old, t]; u(θ) = x_old + Σ Zᵢ ℓᵢ(θ)
  double w[3];
  lagrange((t - t_old_) / h_old_, w);
  x = x_old_ + w[0] * cont_.segment(0, n_) + w[1] * cont_.segment(n_, n_) +
      w[2] * cont_.segment(2 * n_, n_);
}

}  // namespace coop
