#include "coop/cooperative/object_variables.hpp"

#include <Eigen/SVD>

namespace coop {

namespace {

// The rotation nearest Σ R_i in the Frobenius norm (the chordal mean): U diag(1, …, det(U Vᵀ)) Vᵀ
// of the SVD Σ R_i = U Σ Vᵀ. A symmetric function of the R_i, so the Karcher iteration that
// starts from it does not depend on the order of the arms.
template <class S>
typename S::Rotation chordal_mean(std::span<const Pose<S>> X) {
  using Rotation = typename S::Rotation;
  Rotation sum = Rotation::Zero();
  for (const Pose<S>& x : X) sum += x.R;
  const Eigen::JacobiSVD<Rotation> svd(sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Rotation D = Rotation::Identity();
  D(D.rows() - 1, D.cols() - 1) = (svd.matrixU() * svd.matrixV().transpose()).determinant();
  // exp(log(·)) restores orthonormality to round-off (the SVD's factors are orthogonal only to
  // ~5e-15), which the Karcher steps R exp(δ) then keep.
  return S::rotation_exp(S::rotation_log(svd.matrixU() * D * svd.matrixV().transpose()));
}

}  // namespace

template <class S>
typename S::Rotation mean_rotation(std::span<const Pose<S>> X) {
  using Angular = typename S::Angular;
  using Rotation = typename S::Rotation;
  const std::size_t n = X.size();
  if (n == 1) return X[0].R;
  if (n == 2) {
    // R_1 exp(½ log(R_1ᵀ R_2))
    const Angular half = 0.5 * S::rotation_log(X[0].R.transpose() * X[1].R);
    return X[0].R * S::rotation_exp(half);
  }
  // Karcher mean: R ← R exp((1/N) Σ log(Rᵀ R_i)) until Σ log(Rᵀ R_i) = 0.
  Rotation R = chordal_mean<S>(X);
  for (int iteration = 0; iteration < 32; ++iteration) {
    Angular step = Angular::Zero();
    for (const Pose<S>& x : X) step += S::rotation_log(R.transpose() * x.R);
    step /= static_cast<double>(n);
    R = R * S::rotation_exp(step);
    if (step.norm() < 1e-15) break;
  }
  return R;
}

template <class S>
Pose<S> absolute_pose(std::span<const Pose<S>> X_s) {
  Pose<S> X_a;
  X_a.p.setZero();
  for (const Pose<S>& x : X_s) X_a.p += x.p;
  X_a.p /= static_cast<double>(X_s.size());  // Eq. (6)
  X_a.R = mean_rotation<S>(X_s);
  return X_a;
}

template <class S>
Pose<S> relative_pose(const Pose<S>& X_1s, const Pose<S>& X_ks) {
  return {X_ks.R * X_1s.R.transpose(), X_ks.p - X_1s.p};  // Eq. (7)
}

template <class S>
void object_pose_error(std::span<const Pose<S>> X_s_ref, std::span<const Pose<S>> X_s,
                       StackedMotion<S>& e_o) {
  constexpr int m = S::kDim;
  const int n = static_cast<int>(X_s.size());
  e_o.resize(m * n);
  e_o.template head<m>() = pose_difference<S>(absolute_pose<S>(X_s), absolute_pose<S>(X_s_ref));
  for (int k = 1; k < n; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    e_o.template segment<m>(m * k) = pose_difference<S>(relative_pose<S>(X_s[0], X_s[ku]),
                                                        relative_pose<S>(X_s_ref[0], X_s_ref[ku]));
  }
}

#define COOP_INSTANTIATE_OBJECT_VARIABLES(S)                                                 \
  template S::Rotation mean_rotation<S>(std::span<const Pose<S>>);                          \
  template Pose<S> absolute_pose<S>(std::span<const Pose<S>>);                              \
  template Pose<S> relative_pose<S>(const Pose<S>&, const Pose<S>&);                        \
  template void object_pose_error<S>(std::span<const Pose<S>>, std::span<const Pose<S>>,    \
                                     StackedMotion<S>&);
COOP_INSTANTIATE_OBJECT_VARIABLES(Planar)
COOP_INSTANTIATE_OBJECT_VARIABLES(Spatial)
#undef COOP_INSTANTIATE_OBJECT_VARIABLES

}  // namespace coop
