#include "coop/cooperative/grasp.hpp"

#include <stdexcept>
#include <string>

namespace coop {

namespace {
void check_arms(int n_arms) {
  if (n_arms < 1 || n_arms > kMaxArms) {
    throw std::invalid_argument("number of arms must be in [1, " + std::to_string(kMaxArms) +
                                "], got " + std::to_string(n_arms));
  }
}
}  // namespace

template <class S>
StackedMotionMatrix<S> grasp_matrix(int n_arms) {
  constexpr int m = S::kDim;
  check_arms(n_arms);
  StackedMotionMatrix<S> W = StackedMotionMatrix<S>::Zero(m, m * n_arms);
  for (int i = 0; i < n_arms; ++i) W.template block<m, m>(0, m * i).setIdentity();
  return W;
}

template <class S>
StackedMotionMatrix<S> grasp_pseudoinverse(int n_arms) {
  StackedMotionMatrix<S> W_pinv = grasp_matrix<S>(n_arms).transpose();
  W_pinv /= static_cast<double>(n_arms);
  return W_pinv;
}

template <class S>
StackedMotionMatrix<S> internal_basis(int n_arms) {
  constexpr int m = S::kDim;
  check_arms(n_arms);
  StackedMotionMatrix<S> V = StackedMotionMatrix<S>::Zero(m * n_arms, m * (n_arms - 1));
  for (int k = 0; k + 1 < n_arms; ++k) {
    V.template block<m, m>(0, m * k) = -S::MotionMatrix::Identity();
    V.template block<m, m>(m * (k + 1), m * k) = S::MotionMatrix::Identity();
  }
  return V;
}

template <class S>
StackedMotionMatrix<S> decomposition_matrix(int n_arms) {
  constexpr int m = S::kDim;
  check_arms(n_arms);  // before sizing U: its storage holds at most kMaxArms arms
  StackedMotionMatrix<S> U(m * n_arms, m * n_arms);
  U << grasp_pseudoinverse<S>(n_arms), internal_basis<S>(n_arms);
  return U;
}

#define COOP_INSTANTIATE_GRASP(S)                                  \
  template StackedMotionMatrix<S> grasp_matrix<S>(int);            \
  template StackedMotionMatrix<S> grasp_pseudoinverse<S>(int);     \
  template StackedMotionMatrix<S> internal_basis<S>(int);          \
  template StackedMotionMatrix<S> decomposition_matrix<S>(int);
COOP_INSTANTIATE_GRASP(Planar)
COOP_INSTANTIATE_GRASP(Spatial)
#undef COOP_INSTANTIATE_GRASP

}  // namespace coop
