#include "coop/arm/chain_algorithms.hpp"

#include <array>
#include <cmath>
#include <type_traits>

// Hot loops: every call inside is inlined (GCC/Clang `flatten`), the small spatial-algebra
// templates (cross products, momenta, pose products) included. Not under AddressSanitizer:
// the instrumented, flattened passes for 1 … 8 joints took GCC 13 minutes and 4.5 GB to compile
// (points-to analysis and register allocation are super-linear in a function's size), the
// longest step of scripts/sanitize; the code is the same, only less inlined.
#if defined(__GNUC__) && !defined(__SANITIZE_ADDRESS__)
#define COOP_FLATTEN __attribute__((flatten))
#else
#define COOP_FLATTEN
#endif

namespace coop {

namespace {

// --- kinematics helpers -------------------------------------------------------------------------

// T ← T · X_J(q) for joint j: a rotation about the unit axis (revolute) or a translation along it
// (prismatic). Spatial: an axis ±e_x, ±e_y or ±e_z (most URDF joints) turns two columns of T.R
// (R_z(θ) = [c −s 0; s c 0; 0 0 1], so T.R R_z has columns c r₀ + s r₁, −s r₀ + c r₁, r₂);
// any other axis goes through Rodrigues R_J = c I + s [a]× + (1 − c) a aᵀ (|a| = 1).
inline void apply_joint(const ChainJoint<Spatial>& j, double q, Pose<Spatial>& T) {
  const Eigen::Vector3d& a = j.axis;
  if (j.type == JointType::kPrismatic) {
    T.p.noalias() += T.R * (a * q);
    return;
  }
  const double c = std::cos(q);
  const double s0 = std::sin(q);
  int axis = -1;  // 0, 1, 2: a = ±e_axis exactly
  if (a.y() == 0.0 && a.z() == 0.0 && std::abs(a.x()) == 1.0) axis = 0;
  if (a.x() == 0.0 && a.z() == 0.0 && std::abs(a.y()) == 1.0) axis = 1;
  if (a.x() == 0.0 && a.y() == 0.0 && std::abs(a.z()) == 1.0) axis = 2;
  if (axis >= 0) {
    // Rotation about e_axis by ±q: columns u = (axis+1) mod 3, w = (axis+2) mod 3 turn.
    const double s = s0 * a[axis];
    const int u = (axis + 1) % 3;
    const int w = (axis + 2) % 3;
    const Eigen::Vector3d ru = T.R.col(u);
    const Eigen::Vector3d rw = T.R.col(w);
    T.R.col(u) = c * ru + s * rw;
    T.R.col(w) = c * rw - s * ru;
    return;
  }
  const double t = 1.0 - c;
  Eigen::Matrix3d RJ;
  RJ << c + t * a.x() * a.x(), t * a.x() * a.y() - s0 * a.z(), t * a.x() * a.z() + s0 * a.y(),
      t * a.x() * a.y() + s0 * a.z(), c + t * a.y() * a.y(), t * a.y() * a.z() - s0 * a.x(),
      t * a.x() * a.z() - s0 * a.y(), t * a.y() * a.z() + s0 * a.x(), c + t * a.z() * a.z();
  T.R = (T.R * RJ).eval();
}

inline void apply_joint(const ChainJoint<Planar>& j, double q, Pose<Planar>& T) {
  if (j.type == JointType::kPrismatic) {
    T.p.noalias() += T.R * (j.axis * q);
    return;
  }
  const double c = std::cos(q);
  const double s = std::sin(q);
  const Eigen::Vector2d r0 = T.R.col(0);
  const Eigen::Vector2d r1 = T.R.col(1);
  T.R.col(0) = c * r0 + s * r1;
  T.R.col(1) = c * r1 - s * r0;
}

// The joint axis in world coordinates (angular part of a revolute subspace).
inline Planar::Angular world_axis(const ChainJoint<Planar>&, const Pose<Planar>&) {
  return Planar::Angular(1.0);
}

inline Spatial::Angular world_axis(const ChainJoint<Spatial>& j, const Pose<Spatial>& X) {
  return X.R * j.axis;
}

// --- inertias in world coordinates, referred to the world origin --------------------------------

// A body's inertia as (m, h = m c, I_O = I_c + m (|c|² − c cᵀ)), all about the world origin:
// composite inertias are plain sums in this form, and the momentum of a twist V = (v, ω) is
//   p = m v + ω × h,   n = I_O ω + h × v.
// No default member initialisers: the passes below keep arrays of these on the stack and write
// every entry they read.
template <class S>
struct OriginInertia {
  double m;
  typename S::Vector h;
  typename S::AngularInertia I;

  typename S::Motion momentum(const typename S::Motion& V) const {
    const typename S::Vector v = V.template head<S::kLinear>();
    const typename S::Angular w = V.template tail<S::kAngular>();
    typename S::Motion out;
    out.template head<S::kLinear>() = m * v + S::cross(w, h);
    out.template tail<S::kAngular>() = I * w + S::cross(h, v);
    return out;
  }
  void operator+=(const OriginInertia& b) {
    m += b.m;
    h += b.h;
    I += b.I;
  }
};

// The kDim × kDim matrix of momentum(): [m 1, −[h]×; [h]×, I_O] (planar: [m 1₂, (−h_y, h_x)ᵀ;
// (−h_y, h_x), I_O]).
inline Spatial::MotionMatrix matrix(const OriginInertia<Spatial>& I) {
  Spatial::MotionMatrix A;
  const Eigen::Matrix3d H = skew(I.h);
  A.topLeftCorner<3, 3>() = I.m * Eigen::Matrix3d::Identity();
  A.topRightCorner<3, 3>() = -H;
  A.bottomLeftCorner<3, 3>() = H;
  A.bottomRightCorner<3, 3>() = I.I;
  return A;
}
inline Planar::MotionMatrix matrix(const OriginInertia<Planar>& I) {
  Planar::MotionMatrix A;
  A << I.m, 0.0, -I.h.y(), 0.0, I.m, I.h.x(), -I.h.y(), I.h.x(), I.I(0, 0);
  return A;
}

// R I Rᵀ of a symmetric I: T = R I, then the upper triangle of T Rᵀ mirrored.
inline Eigen::Matrix3d rotate_symmetric(const Eigen::Matrix3d& R, const Eigen::Matrix3d& I) {
  const Eigen::Matrix3d T = R * I;
  Eigen::Matrix3d out;
  for (int i = 0; i < 3; ++i) {
    for (int j = i; j < 3; ++j) {
      out(i, j) = T.row(i).dot(R.row(j));
      out(j, i) = out(i, j);
    }
  }
  return out;
}
inline Planar::AngularInertia rotate_symmetric(const Planar::Rotation&,
                                               const Planar::AngularInertia& I) {
  return I;
}

template <class S>
using OriginInertias = std::array<OriginInertia<S>, kMaxJoints>;

// --- the passes, for a number of joints N known at compile time (N = 0: model.nq()) -------------

template <int N, class S>
inline int joints(const ChainModel<S>& model) {
  return N > 0 ? N : model.nq();
}

template <int N, class S>
COOP_FLATTEN void forward_kinematics_n(const ChainModel<S>& model, ChainData<S>& data,
                                       const Eigen::Ref<const Eigen::VectorXd>& q) {
  const int n = joints<N>(model);
  Pose<S> X = model.base;
  data.X_W[0] = X;
  for (int k = 0; k < n; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const ChainJoint<S>& joint = model.joints[ku];
    // X_W,k = X_W,k−1 · placement_k · X_J(q_k)
    X = X * joint.placement;
    apply_joint(joint, q[k], X);
    data.X_W[ku + 1] = X;
    if (joint.type == JointType::kPrismatic) {
      // S_k = (R a_k, 0)
      data.S_W.col(k).template head<S::kLinear>() = X.R * joint.axis;
      data.S_W.col(k).template tail<S::kAngular>().setZero();
    } else {
      // S_k = (o_k × â_k, â_k), the rotation about the axis through o_k seen at the origin
      const typename S::Angular a = world_axis(joint, X);
      data.S_W.col(k).template head<S::kLinear>() = -S::cross(a, X.p);
      data.S_W.col(k).template tail<S::kAngular>() = a;
    }
  }
  data.X_W_tip = X * model.tip;
}

// Every body's inertia in world coordinates: data.I_W (centre-of-mass form) and `out` (origin
// form). @pre forward_kinematics().
template <int N, class S>
COOP_FLATTEN void world_inertias(const ChainModel<S>& model, ChainData<S>& data,
                                 OriginInertias<S>& out) {
  const int n = joints<N>(model);
  for (int k = 0; k < n; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const Inertia<S>& b = model.bodies[ku];
    const Pose<S>& X = data.X_W[ku + 1];
    Inertia<S>& I = data.I_W[ku + 1];
    I.mass = b.mass;
    I.com = X.act(b.com);
    I.I_c = rotate_symmetric(X.R, b.I_c);
    OriginInertia<S>& o = out[ku];
    o.m = b.mass;
    o.h = b.mass * I.com;
    o.I = I.I_c + S::parallel_axis(b.mass, I.com);
  }
}

// Newton–Euler with the world inertias ready: V, A, F and data.tau = M q̈ + c + g − J_tipᵀ F_tip
// (q̈ = 0 when ddq is null). Linear and angular parts are kept apart (S::Vector, S::Angular) for
// the cross products:
//   V_k = V_k−1 + S_k q̇_k,  A_k = A_k−1 + S_k q̈_k + V_k ×ₘ S_k q̇_k,
//   F_k = I_k A_k + V_k ×_f I_k V_k,  then backwards τ_k = S_kᵀ F_k, F_k−1 += F_k.
template <int N, class S>
COOP_FLATTEN void rnea_pass(const ChainModel<S>& model, ChainData<S>& data,
                            const OriginInertias<S>& I, const Eigen::Ref<const Eigen::VectorXd>& dq,
                            const double* ddq, const Gravity<S>& gravity,
                            const typename S::Motion& F_tip) {
  using Vec = typename S::Vector;
  using Ang = typename S::Angular;
  const int n = joints<N>(model);
  // Base: at rest, accelerating upward against gravity, A_0 = (−g, 0)
  Vec v = Vec::Zero();
  Ang w = Ang::Zero();
  Vec av = -gravity;
  Ang aw = Ang::Zero();
  data.V[0].setZero();
  data.A[0].template head<S::kLinear>() = av;
  data.A[0].template tail<S::kAngular>().setZero();
  for (int k = 0; k < n; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const Vec sv = data.S_W.col(k).template head<S::kLinear>();
    const Ang sw = data.S_W.col(k).template tail<S::kAngular>();
    const Vec jv = sv * dq[k];
    const Ang jw = sw * dq[k];
    v += jv;
    w += jw;
    // V_k ×ₘ (jv, jw) = (ω × jv + v × jw, ω × jw)
    av += S::cross(w, jv) - S::cross(jw, v);
    aw += S::cross(w, jw);
    if (ddq != nullptr) {
      av += sv * ddq[k];
      aw += sw * ddq[k];
    }
    const OriginInertia<S>& Ik = I[ku];
    // Momenta of V_k and A_k: p = m v + ω × h, L = I_O ω + h × v
    const Vec p = Ik.m * v + S::cross(w, Ik.h);
    const Ang L = Ik.I * w + S::cross(Ik.h, v);
    // F_k = I A + V ×_f (p, L) = I A + (ω × p, ω × L + v × p)
    typename S::Motion& F = data.F[ku + 1];
    F.template head<S::kLinear>() = Ik.m * av + S::cross(aw, Ik.h) + S::cross(w, p);
    F.template tail<S::kAngular>() =
        Ik.I * aw + S::cross(Ik.h, av) + S::cross(w, L) + S::cross(v, p);
    data.V[ku + 1].template head<S::kLinear>() = v;
    data.V[ku + 1].template tail<S::kAngular>() = w;
    data.A[ku + 1].template head<S::kLinear>() = av;
    data.A[ku + 1].template tail<S::kAngular>() = aw;
  }
  // The environment's wrench on the tip, referred to the world origin: n_O = n_tip + p × f.
  data.F[static_cast<std::size_t>(n)] -= shift_wrench<S>(F_tip, -data.X_W_tip.p);
  for (int k = n - 1; k >= 0; --k) {
    const auto ku = static_cast<std::size_t>(k);
    data.tau[k] = data.S_W.col(k).dot(data.F[ku + 1]);
    if (k > 0) data.F[ku] += data.F[ku + 1];
  }
}

// g(q): Newton–Euler at rest (q̇ = q̈ = 0, A_0 = (−g, 0)), which leaves of each body's wrench
// only F_k = (−m_k g, h_k × (−g)), h_k = m_k c_k (world origin); τ_k = S_kᵀ Σ_{j ≥ k} F_j. The
// same numbers as rnea_pass() with zero rates, without the rotated inertias and the rates.
template <int N, class S>
COOP_FLATTEN void gravity_pass(const ChainModel<S>& model, ChainData<S>& data,
                               const Gravity<S>& gravity) {
  using Vec = typename S::Vector;
  const int n = joints<N>(model);
  const Vec av = -gravity;
  typename S::Motion F = S::Motion::Zero();
  for (int k = n - 1; k >= 0; --k) {
    const auto ku = static_cast<std::size_t>(k);
    const Inertia<S>& b = model.bodies[ku];
    const Vec h = b.mass * data.X_W[ku + 1].act(b.com);
    typename S::Motion F_k;
    F_k.template head<S::kLinear>() = b.mass * av;
    F_k.template tail<S::kAngular>() = S::cross(h, av);
    F = F_k + F;
    data.g[k] = data.S_W.col(k).dot(F);
  }
}

// CRBA with the world inertias ready: composites I^c_j = Σ_{k ≥ j} I_k (origin form, summed in
// `I` in place), M_ij = S_iᵀ I^c_j S_j for i ≤ j. Writes data.I_composite when asked.
template <int N, class S>
COOP_FLATTEN void crba_pass(const ChainModel<S>& model, ChainData<S>& data, OriginInertias<S>& I,
                            bool write_composite) {
  const int n = joints<N>(model);
  double* M = data.M.data();  // column-major, leading dimension n
  for (int j = n - 1; j >= 0; --j) {
    const auto ju = static_cast<std::size_t>(j);
    if (j < n - 1) I[ju] += I[ju + 1];
    const typename S::Motion F = I[ju].momentum(typename S::Motion(data.S_W.col(j)));
    for (int i = 0; i <= j; ++i) {
      const double Mij = data.S_W.col(i).dot(F);
      M[i + j * n] = Mij;
      M[j + i * n] = Mij;
    }
    if (write_composite) {
      // Back to the centre-of-mass form: c = h/m, I_c = I_O − m (|c|² − c cᵀ).
      Inertia<S>& out = data.I_composite[ju + 1];
      out.mass = I[ju].m;
      out.com = I[ju].h / I[ju].m;
      out.I_c = I[ju].I - S::parallel_axis(I[ju].m, out.com);
    }
  }
}

// L Lᵀ = M (lower triangle of data.L), then data.ddq ← M⁻¹ data.ddq by the two triangular
// solves (the storage of an n × n JointMatrix is column-major with leading dimension n).
template <int N, class S>
COOP_FLATTEN void cholesky_solve(const ChainModel<S>& model, ChainData<S>& data) {
  const int n = joints<N>(model);
  const double* M = data.M.data();
  double* L = data.L.data();
  double* x = data.ddq.data();
  auto at = [n](int i, int j) { return i + j * n; };
  for (int j = 0; j < n; ++j) {
    double d = M[at(j, j)];
    for (int k = 0; k < j; ++k) d -= L[at(j, k)] * L[at(j, k)];
    const double l_jj = std::sqrt(d);
    L[at(j, j)] = l_jj;
    const double inv = 1.0 / l_jj;
    for (int i = j + 1; i < n; ++i) {
      double s = M[at(i, j)];
      for (int k = 0; k < j; ++k) s -= L[at(i, k)] * L[at(j, k)];
      L[at(i, j)] = s * inv;
    }
  }
  for (int i = 0; i < n; ++i) {
    double s = x[i];
    for (int k = 0; k < i; ++k) s -= L[at(i, k)] * x[k];
    x[i] = s / L[at(i, i)];
  }
  for (int i = n - 1; i >= 0; --i) {
    double s = x[i];
    for (int k = i + 1; k < n; ++k) s -= L[at(k, i)] * x[k];
    x[i] = s / L[at(i, i)];
  }
}

template <int N, class S>
COOP_FLATTEN void forward_dynamics_n(const ChainModel<S>& model, ChainData<S>& data,
                                     const Eigen::Ref<const Eigen::VectorXd>& dq,
                                     const Eigen::Ref<const Eigen::VectorXd>& tau,
                                     const Gravity<S>& gravity, const typename S::Motion& F_tip) {
  const int n = joints<N>(model);
  // The world inertias once for both passes; crba_pass sums them into composites in place, so
  // the Newton–Euler pass (c + g − J_tipᵀ F_tip) goes first.
  OriginInertias<S> I;
  world_inertias<N>(model, data, I);
  rnea_pass<N>(model, data, I, dq, nullptr, gravity, F_tip);
  crba_pass<N>(model, data, I, false);
  // M = L Lᵀ, then L Lᵀ q̈ = τ − c − g + Jᵀ F
  for (int k = 0; k < n; ++k) data.ddq[k] = tau[k] - data.tau[k];
  cholesky_solve<N>(model, data);
}

// Articulated-body algorithm in world coordinates (Featherstone, RBDA Table 7.1, with every
// spatial transform the identity because all quantities are referred to the world origin):
//   pass 1: V_k = V_k−1 + S_k q̇_k, c_k = V_k ×ₘ S_k q̇_k, I^A_k = I_k, p^A_k = V_k ×_f I_k V_k
//           (minus the tip wrench on the last body);
//   pass 2 (k = n … 1): U = I^A_k S_k, D = S_kᵀ U, u = τ_k − S_kᵀ p^A_k,
//           I^A_k−1 += I^A_k − U Uᵀ/D, p^A_k−1 += p^A_k + (I^A_k − U Uᵀ/D) c_k + U u/D;
//   pass 3: A'_k = A_k−1 + c_k, q̈_k = (u − Uᵀ A'_k)/D, A_k = A'_k + S_k q̈_k, A_0 = (−g, 0).
template <int N, class S>
COOP_FLATTEN void forward_dynamics_aba_n(const ChainModel<S>& model, ChainData<S>& data,
                                         const Eigen::Ref<const Eigen::VectorXd>& dq,
                                         const Eigen::Ref<const Eigen::VectorXd>& tau,
                                         const Gravity<S>& gravity,
                                         const typename S::Motion& F_tip) {
  using Motion = typename S::Motion;
  const int n = joints<N>(model);
  OriginInertias<S> I;
  world_inertias<N>(model, data, I);
  std::array<typename S::MotionMatrix, kMaxJoints> IA;
  std::array<Motion, kMaxJoints> pA, c, U;
  std::array<double, kMaxJoints> D, u;
  data.V[0].setZero();
  for (int k = 0; k < n; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const Motion vJ = data.S_W.col(k) * dq[k];
    data.V[ku + 1] = data.V[ku] + vJ;
    c[ku] = motion_cross<S>(data.V[ku + 1], vJ);
    IA[ku] = matrix(I[ku]);
    pA[ku] = force_cross<S>(data.V[ku + 1], I[ku].momentum(data.V[ku + 1]));
  }
  pA[static_cast<std::size_t>(n - 1)] -= shift_wrench<S>(F_tip, -data.X_W_tip.p);
  for (int k = n - 1; k >= 0; --k) {
    const auto ku = static_cast<std::size_t>(k);
    const Motion s = data.S_W.col(k);
    U[ku] = IA[ku] * s;
    D[ku] = s.dot(U[ku]);
    u[ku] = tau[k] - s.dot(pA[ku]);
    if (k > 0) {
      const typename S::MotionMatrix Ia = IA[ku] - (U[ku] / D[ku]) * U[ku].transpose();
      IA[ku - 1] += Ia;
      pA[ku - 1] += pA[ku] + Ia * c[ku] + U[ku] * (u[ku] / D[ku]);
    }
  }
  Motion a = Motion::Zero();
  a.template head<S::kLinear>() = -gravity;
  data.A[0] = a;
  for (int k = 0; k < n; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    a += c[ku];
    const double ddq = (u[ku] - U[ku].dot(a)) / D[ku];
    data.ddq[k] = ddq;
    a += data.S_W.col(k) * ddq;
    data.A[ku + 1] = a;
  }
}

// Calls f(std::integral_constant<int, N>) with N = n for n ≤ 8 (loops unrolled at compile time)
// and N = 0 (run-time size) above.
template <class F>
void with_size(int n, F&& f) {
  switch (n) {
    case 1: return f(std::integral_constant<int, 1>{});
    case 2: return f(std::integral_constant<int, 2>{});
    case 3: return f(std::integral_constant<int, 3>{});
    case 4: return f(std::integral_constant<int, 4>{});
    case 5: return f(std::integral_constant<int, 5>{});
    case 6: return f(std::integral_constant<int, 6>{});
    case 7: return f(std::integral_constant<int, 7>{});
    case 8: return f(std::integral_constant<int, 8>{});
    default: return f(std::integral_constant<int, 0>{});
  }
}

}  // namespace

template <class S>
void forward_kinematics(const ChainModel<S>& model, ChainData<S>& data,
                        const Eigen::Ref<const Eigen::VectorXd>& q) {
  with_size(model.nq(), [&](auto N) { forward_kinematics_n<decltype(N)::value>(model, data, q); });
}

template <class S>
const typename ChainData<S>::MotionColumns& compute_tip_jacobian(const ChainModel<S>& model,
                                                                 ChainData<S>& data) {
  for (int k = 0; k < model.nq(); ++k) {
    data.J.col(k) = shift_twist<S>(data.S_W.col(k), data.X_W_tip.p);
  }
  return data.J;
}

template <class S>
void compute_point_jacobian(const ChainModel<S>& model, const ChainData<S>& data, int body,
                            const typename S::Vector& p_W,
                            Eigen::Ref<Eigen::Matrix<double, S::kDim, Eigen::Dynamic>> J) {
  for (int k = 0; k < model.nq(); ++k) {
    if (k < body) {
      J.col(k) = shift_twist<S>(data.S_W.col(k), p_W);
    } else {
      J.col(k).setZero();
    }
  }
}

template <class S>
const JointVector& rnea(const ChainModel<S>& model, ChainData<S>& data,
                        const Eigen::Ref<const Eigen::VectorXd>& dq,
                        const Eigen::Ref<const Eigen::VectorXd>& ddq, const Gravity<S>& gravity,
                        const typename S::Motion& F_tip) {
  with_size(model.nq(), [&](auto N) {
    OriginInertias<S> I;
    world_inertias<decltype(N)::value>(model, data, I);
    rnea_pass<decltype(N)::value>(model, data, I, dq, ddq.data(), gravity, F_tip);
  });
  return data.tau;
}

template <class S>
const JointVector& compute_gravity(const ChainModel<S>& model, ChainData<S>& data,
                                   const Gravity<S>& gravity) {
  with_size(model.nq(), [&](auto N) { gravity_pass<decltype(N)::value>(model, data, gravity); });
  return data.g;
}

template <class S>
const JointVector& compute_bias(const ChainModel<S>& model, ChainData<S>& data,
                                const Eigen::Ref<const Eigen::VectorXd>& dq,
                                const Gravity<S>& gravity) {
  with_size(model.nq(), [&](auto N) {
    OriginInertias<S> I;
    world_inertias<decltype(N)::value>(model, data, I);
    rnea_pass<decltype(N)::value>(model, data, I, dq, nullptr, gravity, S::Motion::Zero());
  });
  data.b = data.tau;
  return data.b;
}

template <class S>
const JointMatrix& crba(const ChainModel<S>& model, ChainData<S>& data) {
  with_size(model.nq(), [&](auto N) {
    OriginInertias<S> I;
    world_inertias<decltype(N)::value>(model, data, I);
    crba_pass<decltype(N)::value>(model, data, I, true);
  });
  return data.M;
}

template <class S>
const JointVector& forward_dynamics(const ChainModel<S>& model, ChainData<S>& data,
                                    const Eigen::Ref<const Eigen::VectorXd>& dq,
                                    const Eigen::Ref<const Eigen::VectorXd>& tau,
                                    const Gravity<S>& gravity, const typename S::Motion& F_tip) {
  with_size(model.nq(), [&](auto N) {
    forward_dynamics_n<decltype(N)::value>(model, data, dq, tau, gravity, F_tip);
  });
  return data.ddq;
}

template <class S>
const JointVector& forward_dynamics_aba(const ChainModel<S>& model, ChainData<S>& data,
                                        const Eigen::Ref<const Eigen::VectorXd>& dq,
                                        const Eigen::Ref<const Eigen::VectorXd>& tau,
                                        const Gravity<S>& gravity,
                                        const typename S::Motion& F_tip) {
  with_size(model.nq(), [&](auto N) {
    forward_dynamics_aba_n<decltype(N)::value>(model, data, dq, tau, gravity, F_tip);
  });
  return data.ddq;
}

template <class S>
double kinetic_energy(const ChainData<S>& data, const Eigen::Ref<const Eigen::VectorXd>& dq) {
  return 0.5 * dq.dot(data.M * dq);
}

template <class S>
double potential_energy(const ChainModel<S>& model, const ChainData<S>& data,
                        const Gravity<S>& gravity) {
  double V = 0.0;
  for (int k = 0; k < model.nq(); ++k) {
    const auto ku = static_cast<std::size_t>(k);
    V -= model.bodies[ku].mass * gravity.dot(data.X_W[ku + 1].act(model.bodies[ku].com));
  }
  return V;
}

template <class S>
double total_mass(const ChainModel<S>& model) {
  double m = 0.0;
  for (const Inertia<S>& b : model.bodies) m += b.mass;
  return m;
}

#define COOP_INSTANTIATE_CHAIN_ALGORITHMS(S)                                                \
  template void forward_kinematics<S>(const ChainModel<S>&, ChainData<S>&,                  \
                                      const Eigen::Ref<const Eigen::VectorXd>&);            \
  template const ChainData<S>::MotionColumns& compute_tip_jacobian<S>(const ChainModel<S>&, \
                                                                      ChainData<S>&);       \
  template void compute_point_jacobian<S>(                                                  \
      const ChainModel<S>&, const ChainData<S>&, int, const S::Vector&,                     \
      Eigen::Ref<Eigen::Matrix<double, S::kDim, Eigen::Dynamic>>);                          \
  template const JointVector& rnea<S>(                                                      \
      const ChainModel<S>&, ChainData<S>&, const Eigen::Ref<const Eigen::VectorXd>&,        \
      const Eigen::Ref<const Eigen::VectorXd>&, const Gravity<S>&, const S::Motion&);       \
  template const JointVector& compute_gravity<S>(const ChainModel<S>&, ChainData<S>&,       \
                                                 const Gravity<S>&);                        \
  template const JointVector& compute_bias<S>(const ChainModel<S>&, ChainData<S>&,          \
                                              const Eigen::Ref<const Eigen::VectorXd>&,     \
                                              const Gravity<S>&);                           \
  template const JointMatrix& crba<S>(const ChainModel<S>&, ChainData<S>&);                 \
  template const JointVector& forward_dynamics<S>(                                          \
      const ChainModel<S>&, ChainData<S>&, const Eigen::Ref<const Eigen::VectorXd>&,        \
      const Eigen::Ref<const Eigen::VectorXd>&, const Gravity<S>&, const S::Motion&);       \
  template const JointVector& forward_dynamics_aba<S>(                                      \
      const ChainModel<S>&, ChainData<S>&, const Eigen::Ref<const Eigen::VectorXd>&,        \
      const Eigen::Ref<const Eigen::VectorXd>&, const Gravity<S>&, const S::Motion&);       \
  template double kinetic_energy<S>(const ChainData<S>&,                                    \
                                    const Eigen::Ref<const Eigen::VectorXd>&);              \
  template double potential_energy<S>(const ChainModel<S>&, const ChainData<S>&,            \
                                      const Gravity<S>&);                                   \
  template double total_mass<S>(const ChainModel<S>&);

COOP_INSTANTIATE_CHAIN_ALGORITHMS(Planar)
COOP_INSTANTIATE_CHAIN_ALGORITHMS(Spatial)

#undef COOP_INSTANTIATE_CHAIN_ALGORITHMS

}  // namespace coop
