#include "coop/analysis/linearization.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "coop/sim/plant.hpp"

namespace coop {

namespace {

double step_for(double value, const LinearizationOptions& options) {
  return options.relative_step * std::max(1.0, std::abs(value));
}

// Central differences of g: ℝⁿ → ℝᵐ at v, column j with the step δ_j of (L1).
template <typename G>
Eigen::MatrixXd central_jacobian(G&& g, const Eigen::VectorXd& v, Eigen::Index rows,
                                 const LinearizationOptions& options) {
  Eigen::MatrixXd J(rows, v.size());
  Eigen::VectorXd vp = v;
  Eigen::VectorXd vm = v;
  Eigen::VectorXd gp(rows);
  Eigen::VectorXd gm(rows);
  for (Eigen::Index j = 0; j < v.size(); ++j) {
    const double h = step_for(v[j], options);
    vp[j] = v[j] + h;
    vm[j] = v[j] - h;
    g(vp, gp);
    g(vm, gm);
    // J_j = (g(v + δ_j e_j) − g(v − δ_j e_j)) / (x_j⁺ − x_j⁻)
    J.col(j) = (gp - gm) / (vp[j] - vm[j]);
    vp[j] = v[j];
    vm[j] = v[j];
  }
  return J;
}

// The analysis covers x = (q; q̇): no object with a state of its own (docs/model.md §3.2).
void require_joint_state(const SystemModel& plant, const char* what) {
  if (plant.object_has_state()) {
    throw std::invalid_argument(fmt::format(
        "{}: the plant's object has a state of its own (the rigid object); the analysis covers "
        "x = (q; q̇) only",
        what));
  }
}

}  // namespace

Eigen::VectorXd closed_loop_derivative(const SystemModel& plant, SystemData& data,
                                       Controller& controller, double t,
                                       const Eigen::VectorXd& x) {
  require_joint_state(plant, "closed_loop_derivative");
  const int nq = plant.nq();
  Eigen::VectorXd tau(nq);
  controller.update(t, x.head(nq), x.tail(nq), tau);
  Eigen::VectorXd dx(2 * nq);
  plant_derivative(plant, data, x, tau, dx);
  return dx;
}

Eigen::MatrixXd controller_jacobian(Controller& controller, int nq, double t,
                                    const Eigen::VectorXd& x,
                                    const LinearizationOptions& options) {
  if (x.size() != 2 * nq) {
    throw std::invalid_argument(
        fmt::format("controller_jacobian: x has size {}, expected 2·nq = {}", x.size(), 2 * nq));
  }
  auto tau_of = [&](const Eigen::VectorXd& xv, Eigen::VectorXd& tau) {
    controller.update(t, xv.head(nq), xv.tail(nq), tau);
  };
  return central_jacobian(tau_of, x, nq, options);
}

Linearization linearize(const SystemModel& plant, Controller& controller, double t,
                        const Eigen::VectorXd& x, const LinearizationOptions& options) {
  require_joint_state(plant, "linearize");
  const int nq = plant.nq();
  if (x.size() != 2 * nq) {
    throw std::invalid_argument(
        fmt::format("linearize: x has size {}, expected 2·nq = {}", x.size(), 2 * nq));
  }
  Linearization lin;
  lin.t = t;
  lin.x = x;
  lin.tau.resize(nq);
  controller.update(t, x.head(nq), x.tail(nq), lin.tau);
  SystemData data(plant);
  const Eigen::VectorXd tau = lin.tau;
  auto plant_of_x = [&](const Eigen::VectorXd& xv, Eigen::VectorXd& dx) {
    plant_derivative(plant, data, xv, tau, dx);
  };
  lin.A_p = central_jacobian(plant_of_x, x, 2 * nq, options);
  auto plant_of_tau = [&](const Eigen::VectorXd& tv, Eigen::VectorXd& dx) {
    plant_derivative(plant, data, x, tv, dx);
  };
  // f_p is affine in τ: any step gives B up to round-off; 1 N·m (or |τ_j|) keeps it small.
  LinearizationOptions torque_step;
  torque_step.relative_step = 1.0;
  lin.B = central_jacobian(plant_of_tau, tau, 2 * nq, torque_step);
  lin.K = controller_jacobian(controller, nq, t, x, options);
  // (L1): A = A_p + B K
  lin.A = lin.A_p + lin.B * lin.K;
  return lin;
}

}  // namespace coop
