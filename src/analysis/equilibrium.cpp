#include "coop/analysis/equilibrium.hpp"

#include <Eigen/LU>
#include <cmath>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/object/elastic_object.hpp"
#include "coop/sim/plant.hpp"

namespace coop {

ObjectWrenchReport object_wrench_report(const SystemModel& plant, SystemData& data,
                                        const Eigen::VectorXd& q) {
  ObjectWrenchReport out;
  if (plant.n_arms() != 2 || plant.object.type != ObjectType::kElastic) return out;
  compute_tip_kinematics(plant, data, q);
  compute_contact_wrenches(plant, data);
  const Vector3& x_1 = data.x_tip[0];
  const Vector3& x_2 = data.x_tip[1];
  // docs/model.md §8: h_is = the contact wrench moved along the plant's stick (L/2, 0);
  // h_r = ½(h_2s − h_1s), h_a = h_1s + h_2s.
  const Vector3 h_1s = shift_wrench(data.wrenches.h_1, x_1, plant.sticks[0].p);
  const Vector3 h_2s = shift_wrench(data.wrenches.h_2, x_2, plant.sticks[1].p);
  out.h_r = 0.5 * (h_2s - h_1s);
  out.h_a = h_1s + h_2s;
  const double phi_o = object_orientation(plant.object, x_1, x_2);
  out.h_r_object.head<2>() = rotation(phi_o).transpose() * out.h_r.head<2>();
  out.h_r_object.z() = out.h_r.z();
  return out;
}

namespace {

// q̈(q, 0) of the closed loop.
Eigen::VectorXd rest_acceleration(const SystemModel& plant, SystemData& data,
                                  Controller& controller, double t, const Eigen::VectorXd& q) {
  const int nq = plant.nq();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * nq);
  x.head(nq) = q;
  return closed_loop_derivative(plant, data, controller, t, x).tail(nq);
}

}  // namespace

Eigen::VectorXd equilibrium_residual(const SystemModel& plant, SystemData& data,
                                     Controller& controller, double t, const Eigen::VectorXd& q) {
  const Eigen::VectorXd ddq = rest_acceleration(plant, data, controller, t, q);
  Eigen::VectorXd r(plant.nq());
  // (E1): r = M(q) q̈(q, 0), arm by arm (crba after the forward kinematics of the plant call)
  for (int i = 0; i < plant.n_arms(); ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const int o = plant.q_offsets[iu];
    const int n = plant.arms[iu].nq();
    const JointMatrix& M = crba(plant.arms[iu], data.arms[iu]);
    r.segment(o, n) = M * ddq.segment(o, n);
  }
  return r;
}

Equilibrium solve_equilibrium(const SystemModel& plant, Controller& controller, double t,
                              const Eigen::VectorXd& q_start, const EquilibriumOptions& options) {
  const int nq = plant.nq();
  SystemData data(plant);
  Equilibrium eq;
  eq.q = q_start;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * nq);
  for (eq.iterations = 0; eq.iterations < options.max_iterations;) {
    x.head(nq) = eq.q;
    const Eigen::VectorXd ddq = rest_acceleration(plant, data, controller, t, eq.q);
    if (!ddq.allFinite()) break;
    const Linearization lin = linearize(plant, controller, t, x, options.linearization);
    // Newton: ∂q̈/∂q Δq = −q̈(q, 0), ∂q̈/∂q = A_{21}
    const Eigen::VectorXd dq = -lin.A.bottomLeftCorner(nq, nq).partialPivLu().solve(ddq);
    if (!dq.allFinite()) break;
    eq.q += dq;
    ++eq.iterations;
    eq.step = dq.lpNorm<Eigen::Infinity>();
    if (eq.step <= options.step_tolerance) {
      eq.converged = true;
      break;
    }
  }
  const Eigen::VectorXd r = equilibrium_residual(plant, data, controller, t, eq.q);
  eq.residual = r.lpNorm<Eigen::Infinity>();
  eq.tau.resize(nq);
  controller.update(t, eq.q, Eigen::VectorXd::Zero(nq), eq.tau);
  eq.wrenches = object_wrench_report(plant, data, eq.q);
  return eq;
}

}  // namespace coop
