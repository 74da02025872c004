#include "coop/cooperative/grasp.hpp"

#include <stdexcept>
#include <string>

namespace coop {

namespace {
constexpr int m = kPlanarTaskDim;

void check_arms(int n_arms) {
  if (n_arms < 1 || n_arms > kMaxArms) {
    throw std::invalid_argument("number of arms must be in [1, " + std::to_string(kMaxArms) +
                                "], got " + std::to_string(n_arms));
  }
}
}  // namespace

StackedTaskMatrix grasp_matrix(int n_arms) {
  check_arms(n_arms);
  StackedTaskMatrix W = StackedTaskMatrix::Zero(m, m * n_arms);
  for (int i = 0; i < n_arms; ++i) W.block<m, m>(0, m * i).setIdentity();
  return W;
}

StackedTaskMatrix grasp_pseudoinverse(int n_arms) {
  StackedTaskMatrix W_pinv = grasp_matrix(n_arms).transpose();
  W_pinv /= static_cast<double>(n_arms);
  return W_pinv;
}

StackedTaskMatrix internal_basis(int n_arms) {
  check_arms(n_arms);
  StackedTaskMatrix V = StackedTaskMatrix::Zero(m * n_arms, m * (n_arms - 1));
  for (int k = 0; k + 1 < n_arms; ++k) {
    V.block<m, m>(0, m * k) = -Matrix3::Identity();
    V.block<m, m>(m * (k + 1), m * k) = Matrix3::Identity();
  }
  return V;
}

StackedTaskMatrix decomposition_matrix(int n_arms) {
  check_arms(n_arms);  // before sizing U: its storage holds at most kMaxArms arms
  StackedTaskMatrix U(m * n_arms, m * n_arms);
  U << grasp_pseudoinverse(n_arms), internal_basis(n_arms);
  return U;
}

}  // namespace coop
