#pragma once
/// @file
/// Radau IIA of order 5 (three stages, stiffly accurate, L-stable) with error control, simplified
/// Newton iterations, Jacobian reuse and continuous output, following the step-size, Newton and
/// error-estimation strategy of [Hairer & Wanner 1996, §IV.8] (their RADAU5 code). The stage
/// system (I − h A⊗J) ΔZ = −Z + h (A⊗I) F(Z) is solved, as in RADAU5, in the eigenbasis of A⁻¹:
/// with T⁻¹ A⁻¹ T = diag(γ, [α β; −β α]) it splits into an n × n system (γ/h I − J) and the
/// 2n × 2n real form of the complex n × n system ((α − iβ)/h I − J), instead of one 3n × 3n
/// system. The two matrices are factorized rarely and applied at every Newton iteration, so their
/// inverses are formed at each factorization and applied as matrix–vector products. J is a
/// forward-difference Jacobian of the right-hand side. A second-order system (ẋ_i = x_(m+i) for
/// i < m: q̇ = v) is declared by Radau5Options::second_order = m; the stage systems then shrink
/// by m rows each (RADAU5's M1 = M2 = m option), see solve_real(). Built for the closed loop of
/// coop, whose fastest modes are real and around −10⁴…−10⁵ s⁻¹: explicit methods are
/// stability-bound there.
///
/// Construction allocates; reset(), step() and interpolate() do not, and never throw.

#include <Eigen/Core>
#include <Eigen/LU>

namespace coop {

/// A right-hand side ẋ = f(t, x).
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual void rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                   Eigen::Ref<Eigen::VectorXd> dx) noexcept = 0;
};

struct Radau5Options {
  double rtol = 1e-6;  ///< relative tolerance (user scale; transformed as in RADAU5)
  double atol = 1e-6;  ///< absolute tolerance
  double h_initial = 1e-4;
  double h_min = 1e-12;  ///< a step below this is a failure
  double h_max = 0.1;
  /// m: ẋ_i = x_(m+i) exactly for i < m (positions then velocities, as the plant's x = (q, q̇,
  /// …)), 0 ≤ 2m ≤ n. The Newton matrix then assumes those rows of J are exact, and each stage
  /// system is solved for the last n − m unknowns only (RADAU5's M1 = M2 = m [Hairer & Wanner
  /// 1996, §IV.8]). 0: no structure.
  int second_order = 0;
};

enum class Radau5Status : int {
  kOk = 0,
  kStepTooSmall = -1,  ///< the step fell below h_min (error test or Newton failures)
  kNotFinite = -2,     ///< the right-hand side returned NaN or Inf
};

struct Radau5Stats {
  long steps = 0;           ///< accepted steps
  long rejected = 0;        ///< rejected steps (error test or Newton failure)
  long jacobians = 0;       ///< finite-difference Jacobians
  long decompositions = 0;  ///< factorizations of the stage systems (r × r and 2r × 2r, r = n − m)
  long evaluations = 0;     ///< right-hand-side evaluations, Jacobians included
};

class Radau5 {
 public:
  /// @throws std::invalid_argument unless n ≥ 1 and 0 ≤ 2 options.second_order ≤ n.
  Radau5(int n, const Radau5Options& options);

  /// Starts at (t, x); forgets the Jacobian and the step history.
  void reset(double t, const Eigen::Ref<const Eigen::VectorXd>& x) noexcept;

  /// Continues from (t, x) after a jump of the right-hand side (a new zero-order-hold sample):
  /// keeps the statistics, the step size, the Jacobian and its factorization (as the Newton
  /// matrix) and, when (t, x) is the end of the last step, that step's collocation polynomial
  /// for the Newton starting values (x is continuous across the jump; ẋ is not). f(t, x) is
  /// evaluated again.
  void restart(double t, const Eigen::Ref<const Eigen::VectorXd>& x) noexcept;

  /// One accepted step from time() towards, but not beyond, t_limit (possibly after rejected
  /// attempts). After it, the solution on [previous time(), time()] is available by
  /// interpolate().
  Radau5Status step(OdeSystem& system, double t_limit) noexcept;

  /// The collocation polynomial of the last accepted step at t ∈ [t_previous(), time()].
  void interpolate(double t, Eigen::Ref<Eigen::VectorXd> x) const noexcept;

  double time() const { return t_; }
  double t_previous() const { return t_old_; }
  const Eigen::VectorXd& state() const { return x_; }
  const Radau5Stats& stats() const { return stats_; }

 private:
  void evaluate(OdeSystem& system, double t, const Eigen::VectorXd& x,
                Eigen::VectorXd& dx) noexcept;
  void compute_jacobian(OdeSystem& system) noexcept;
  void decompose(double h) noexcept;
  /// w = (λ I − J)⁻¹ g for the real eigenvalue λ = γ/h of the factorized step: the n × n block of
  /// the stage system, and the error estimate's matrix.
  void solve_real(const Eigen::Ref<const Eigen::VectorXd>& g,
                  Eigen::Ref<Eigen::VectorXd> w) noexcept;
  /// ΔZ = (I − h A⊗J)⁻¹ ((h A)⁻¹⊗I)⁻¹ G for G = ((h A)⁻¹⊗I) r given in the eigenbasis of A⁻¹,
  /// i.e. G_W = (T⁻¹⊗I) G in rhs3_; the result in dZ_.
  void solve_stages() noexcept;
  /// solve_stages() for the starting values' correction after a jump Δf of ẋ (G = (T⁻¹1)⊗Δf).
  void solve_jump(const Eigen::VectorXd& df) noexcept;
  /// dZ_ = (T⊗I) dW_.
  void transform_stages() noexcept;
  double scaled_norm(const Eigen::VectorXd& v, int blocks) const noexcept;

  int n_;
  int m_;  // options.second_order
  int r_;  // n − m: the unknowns of each reduced stage system
  Radau5Options options_;
  double rtol_, atol_;  // transformed tolerances
  double t_ = 0.0, t_old_ = 0.0, h_ = 0.0, h_old_ = 0.0, h_old_decomposed_ = 0.0;
  Eigen::VectorXd x_, x_old_, f0_, scal_;
  Eigen::VectorXd Z_, dZ_, dW_, F_, rhs3_, xs_, fs_, err_, x_pert_, f_pert_;
  Eigen::VectorXd cont_;  // (Z_1, Z_2, Z_3) of the last accepted step, for interpolate()
  Eigen::MatrixXd J_;
  Eigen::MatrixXd J_rq_;  // J's last r rows, first m columns (∂v̇/∂q …), when m > 0
  // E = λ I − J_rr − K/λ, λ = γ/h: the real eigenvalue's block, reduced (J_rr the last r rows and
  // columns of J, K = [J_rq 0]; m = 0: E = γ/h I − J), and the error estimate's.
  Eigen::MatrixXd E_, E_inv_;
  // C: the 2r × 2r real form [A −B; B A] of the complex pair's block S = A + iB, reduced as E with
  // λ = (α − iβ)/h (m = 0: C = [α/h I − J, β/h I; −β/h I, α/h I − J]).
  Eigen::MatrixXd C_, C_inv_;
  double lambda_ = 0.0;               // γ/h of the factorization
  double mu_re_ = 0.0, mu_im_ = 0.0;  // 1/λ of the complex pair, λ = (α − iβ)/h
  Eigen::VectorXd rho_, w_;           // the reduced right-hand sides and solutions (2r)
  Eigen::VectorXd gq_;                // the complex pair's rows of q, real and imaginary parts (2m)
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_E_, lu_C_;
  bool jacobian_fresh_ = false;  // J evaluated at the current x_
  bool jacobian_valid_ = false;  // J may be used (fresh, or reused after a fast Newton)
  bool have_decomposition_ = false;
  bool f0_current_ = false;  // f0_ = f(t_, x_)
  bool first_ = true;
  bool jump_ = false;  // restart() continued across a jump of ẋ: correct the start values
  bool last_rejected_ = false;
  double faccon_ = 1.0;
  double theta_ = 1.0;
  double h_acc_ = 0.0, err_acc_ = 1e-2;
  long accepted_ = 0;
  Radau5Stats stats_;
};

}  // namespace coop
