#include "coop/planning/chain_ik_search.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <utility>

namespace coop {

template <class S>
std::pair<int, double> nearest_joint_limit(const ChainModel<S>& model,
                                           const Eigen::Ref<const Eigen::VectorXd>& q) {
  int joint = -1;
  double margin = std::numeric_limits<double>::infinity();
  for (int k = 0; k < model.nq(); ++k) {
    const JointLimits& l = model.joints[static_cast<std::size_t>(k)].limits;
    const double d = std::min(q[k] - l.lower, l.upper - q[k]);  // +inf without limits
    if (d < margin) {
      margin = d;
      joint = k;
    }
  }
  return {joint, margin};
}

template <class S>
ChainIkSolution search_chain_ik(const ChainModel<S>& model, const Pose<S>& X_ref,
                                const Eigen::VectorXd* seed, const ChainIkSearchOptions& options) {
  const int n = model.nq();
  ChainIkData<S> data(model);
  ChainIkSolution best;
  bool have = false;
  Eigen::VectorXd q(n);
  const auto attempt = [&](const Eigen::VectorXd& start, bool from_seed) {
    q = start;
    const ClikResult r = solve_chain_ik(model, data, X_ref, q, options.ik);
    ++best.attempts;
    const bool converged = ok(r.status);
    if (converged) ++best.solutions;
    const double w =
        converged ? null_space_objective(model, data, q, NullSpaceObjective::kManipulability) : 0.0;
    const bool better = !have || (converged && !best.converged()) ||
                        (converged && best.converged() && w > best.manipulability) ||
                        (!converged && !best.converged() && r.error_norm < best.result.error_norm);
    if (better) {
      best.q = q;
      best.result = r;
      best.manipulability = w;
      have = true;
    }
    return converged && from_seed;
  };
  bool done = seed != nullptr && attempt(*seed, true);
  std::mt19937 draws(options.random_seed);
  Eigen::VectorXd start(n);
  for (int k = 0; !done && k < options.restarts; ++k) {
    for (int j = 0; j < n; ++j) {
      const ChainJoint<S>& joint = model.joints[static_cast<std::size_t>(j)];
      // u in (0, 1) from 32 bits, the same on every platform
      const double u = (static_cast<double>(draws()) + 0.5) / 4294967296.0;
      double lo = joint.limits.lower, hi = joint.limits.upper;
      if (!std::isfinite(lo) || !std::isfinite(hi)) {
        const double half = joint.type == JointType::kPrismatic ? 1.0 : kPi;
        lo = -half;
        hi = half;
      }
      start[j] = lo + u * (hi - lo);
    }
    attempt(start, false);
  }
  const auto [joint, margin] = nearest_joint_limit(model, best.q);
  best.limit_joint = joint;
  best.limit_margin = margin;
  return best;
}

template ChainIkSolution search_chain_ik<Planar>(const ChainModel<Planar>&, const Pose<Planar>&,
                                                 const Eigen::VectorXd*,
                                                 const ChainIkSearchOptions&);
template ChainIkSolution search_chain_ik<Spatial>(const ChainModel<Spatial>&, const Pose<Spatial>&,
                                                  const Eigen::VectorXd*,
                                                  const ChainIkSearchOptions&);
template std::pair<int, double> nearest_joint_limit<Planar>(
    const ChainModel<Planar>&, const Eigen::Ref<const Eigen::VectorXd>&);
template std::pair<int, double> nearest_joint_limit<Spatial>(
    const ChainModel<Spatial>&, const Eigen::Ref<const Eigen::VectorXd>&);

}  // namespace coop
