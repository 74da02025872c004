#pragma once
/// @file
/// Grasp matrix and symmetric absolute/relative decomposition for N arms with virtual sticks
/// (Eqs. (1)–(4) of [Chiacchio et al. 1992]), written once for the plane (m = 3) and for space
/// (m = 6), m = S::kDim the dimension of a twist or wrench:
///
///   W  = (I … I)                         m × mN,   h_a = W h_s                     Eq. (1)
///   W† = (1/N)(I; …; I)                  mN × m,   W W† = I
///   V  : mN × m(N−1), column block k = −I on arm 1, +I on arm k+1,   W V = 0
///   U  = (W†  V),  h_s = U h_o,  v_o = Uᵀ v_s                                 Eqs. (2)–(4)
/// Every stick tip is at the object centre (docs/model.md §4), so W carries no moment arms and
/// is the same in SE(2) and SE(3).
/// For N = 2: V = (−I; I), so h_1s = ½h_a − h_r, h_2s = ½h_a + h_r, v_a = ½(v_1s + v_2s),
/// v_r = v_2s − v_1s.
/// Deviation (docs/model.md §4): the paper prints V = (I; −I) in Eq. (2)
/// but x_r = x_2s − x_1s in Eq. (7); we take V = (−I; I) so that v_r = ẋ_r.

#include "coop/core/types.hpp"
#include "coop/spatial/space.hpp"

namespace coop {

/// Stacked twists or wrenches of all arms (size S::kDim · n_arms), stored inline.
template <class S>
using StackedMotion = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, S::kDim * kMaxArms, 1>;
/// Stacked motion-space matrix (at most S::kDim · kMaxArms square), stored inline.
template <class S>
using StackedMotionMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0,
                                          S::kDim * kMaxArms, S::kDim * kMaxArms>;

/// W (m × mN). @throws std::invalid_argument unless 1 ≤ n_arms ≤ kMaxArms
template <class S = Planar>
StackedMotionMatrix<S> grasp_matrix(int n_arms);
/// W† (mN × m).
template <class S = Planar>
StackedMotionMatrix<S> grasp_pseudoinverse(int n_arms);
/// V (mN × m(N−1)).
template <class S = Planar>
StackedMotionMatrix<S> internal_basis(int n_arms);
/// U = (W† V) (mN × mN).
template <class S = Planar>
StackedMotionMatrix<S> decomposition_matrix(int n_arms);

}  // namespace coop
