#include "coop/sim/simulator.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <type_traits>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/cooperative/task_space.hpp"
#include "coop/object/elastic_object.hpp"
#include "coop/sim/radau5.hpp"
#include "object_space_recorder.hpp"

namespace coop {

namespace odeint = boost::numeric::odeint;
using OdeState = std::vector<double>;

template <class S>
struct SimulatorTpl<S>::Impl final : OdeSystem {
  using Rk4 = odeint::runge_kutta4<OdeState>;
  using Dopri5 = odeint::runge_kutta_dopri5<OdeState>;
  using Controlled = odeint::controlled_runge_kutta<Dopri5>;

  Impl(SimulatorTpl<S>& owner, const SystemModelTpl<S>& plant_model, ControllerTpl<S>& control,
       const SimulationOptions& options)
      : sim(owner),
        plant(plant_model),
        controller(control),
        data(plant_model),
        sensed(plant_model),
        controlled(Controlled::error_checker_type(options.tolerance, options.tolerance)),
        // x = (q, q̇, object): ẋ_q = q̇ exactly (plant_dynamics()), the first nq rows of ẋ
        radau(plant_model.state_size(), {options.tolerance, options.tolerance, options.step,
                                         options.min_step, options.max_step, plant_model.nq()}),
        x(static_cast<std::size_t>(plant_model.state_size()), 0.0),
        x_kinematics(plant_model.state_size()),
        q_kinematics(plant_model.nq()),
        tau(plant_model.nq()),
        continuous(options.control_period <= 0.0) {}

  // ẋ = f(x, τ(t, x)) with τ from the controller (continuous) or the held sample.
  void rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& xm,
           Eigen::Ref<Eigen::VectorXd> dxm) noexcept override {
    ++evaluations;
    const Eigen::Index nq = tau.size();
    if (continuous) {
      const Status s = sim.control(t, xm, tau);
      if (!ok(s)) controller_status = s;
      if (torque_limits) sim.saturate(t, tau, false);
    }
    if (kinematics_at_x && (xm.array() == x_kinematics.array()).all()) {
      // f(t, x) at the state whose kinematics check_state() has just computed (the first
      // evaluation of a step after an output instant): the same numbers, computed once.
      plant_dynamics(plant, data, xm, tau, dxm);
    } else {
      // plant_derivative(), with the forward kinematics of each arm whose joints are those of
      // the last evaluation kept (a finite-difference Jacobian moves one entry of x at a time).
      const auto q = xm.head(nq);
      for (int i = 0; i < plant.n_arms(); ++i) {
        if (!have_q_kinematics || !same_arm_joints(plant, q, q_kinematics, i)) {
          compute_tip_kinematics(plant, data, q, i);
        }
      }
      q_kinematics = q;
      have_q_kinematics = true;
      plant_wrenches(plant, data, xm);
      plant_dynamics(plant, data, xm, tau, dxm);
    }
    kinematics_at_x = false;
  }

  // plant_kinematics() at x, remembered for the next evaluation (rhs above).
  void compute_kinematics(const Eigen::VectorXd& xk) noexcept {
    plant_kinematics(plant, data, xk);
    x_kinematics = xk;
    q_kinematics = xk.head(tau.size());
    have_q_kinematics = true;
    kinematics_at_x = true;
  }

  void rhs(const OdeState& xs, OdeState& dxs, double t) noexcept {
    const Eigen::Map<const Eigen::VectorXd> xm(xs.data(), static_cast<Eigen::Index>(xs.size()));
    Eigen::Map<Eigen::VectorXd> dxm(dxs.data(), static_cast<Eigen::Index>(dxs.size()));
    rhs(t, xm, dxm);
  }

  SimulatorTpl<S>& sim;
  const SystemModelTpl<S>& plant;
  ControllerTpl<S>& controller;
  SystemDataTpl<S> data;
  SystemDataTpl<S> sensed;  ///< plant_kinematics() at the state of a sensing controller's update
  Rk4 rk4;
  Controlled controlled;
  Radau5 radau;
  OdeState x;
  /// The state at which data holds plant_kinematics(), while kinematics_at_x (set by
  /// compute_kinematics(), cleared by every evaluation).
  Eigen::VectorXd x_kinematics;
  bool kinematics_at_x = false;
  /// The joints at which data holds each arm's forward kinematics, while have_q_kinematics (set
  /// by every evaluation and by compute_kinematics()).
  Eigen::VectorXd q_kinematics;
  bool have_q_kinematics = false;
  Eigen::VectorXd tau;
  bool continuous;
  bool torque_limits = false;
  double dt_adaptive = 0.0;
  long evaluations = 0;
  Status controller_status = Status::kOk;
};

template <class S>
SimulatorTpl<S>::SimulatorTpl(const SystemModelTpl<S>& plant, ControllerTpl<S>& controller,
                              const SimulationOptions& options)
    : plant_(plant),
      controller_(controller),
      options_(options),
      impl_(std::make_unique<Impl>(*this, plant, controller, options)),
      x_(Eigen::VectorXd::Zero(plant.state_size())),
      tau_(Eigen::VectorXd::Zero(plant.nq())),
      effort_(Eigen::VectorXd::Constant(plant.nq(), std::numeric_limits<double>::infinity())),
      saturation_(static_cast<std::size_t>(plant.nq())),
      position_limits_(static_cast<std::size_t>(plant.nq())),
      velocity_limits_(static_cast<std::size_t>(plant.nq())),
      limits_(static_cast<std::size_t>(plant.nq())),
      step_tau_(Eigen::VectorXd::Zero(plant.nq())),
      chatter_(static_cast<std::size_t>(plant.nq())),
      tau_1_(Eigen::VectorXd::Zero(plant.nq())),
      tau_2_(Eigen::VectorXd::Zero(plant.nq())),
      d_1_(Eigen::VectorXd::Zero(plant.nq())),
      chatter_run_(static_cast<std::size_t>(plant.nq()), 0) {
  impl_->torque_limits = options.torque_limits;
  for (int i = 0; i < plant.n_arms(); ++i) {
    const ChainModel<S>& arm = plant.arms[static_cast<std::size_t>(i)];
    for (int k = 0; k < arm.nq(); ++k) {
      const JointLimits& l = arm.joints[static_cast<std::size_t>(k)].limits;
      effort_[plant.joint_offset(i) + k] = l.effort;
      limits_[static_cast<std::size_t>(plant.joint_offset(i) + k)] = l;
    }
  }
  // Size the steppers' internal buffers now, so that stepping never allocates.
  impl_->rk4.adjust_size(impl_->x);
  impl_->controlled.adjust_size(impl_->x);
  impl_->controlled.stepper().adjust_size(impl_->x);
}

template <class S>
SimulatorTpl<S>::~SimulatorTpl() = default;

template <class S>
Status SimulatorTpl<S>::control(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                Eigen::Ref<Eigen::VectorXd> tau) noexcept {
  const Eigen::Index nq = tau.size();
  if (controller_.senses_wrenches()) {
    plant_kinematics(plant_, impl_->sensed, x);
    controller_.sense(impl_->sensed.hand_wrenches);
  }
  return controller_.update(t, x.head(nq), x.segment(nq, nq), tau);
}

template <class S>
void SimulatorTpl<S>::reset(double t, const Eigen::Ref<const Eigen::VectorXd>& x) noexcept {
  t_ = t;
  x_ = x;
  std::copy(x.data(), x.data() + x.size(), impl_->x.begin());
  impl_->dt_adaptive = options_.step;
  impl_->controlled.reset();
  impl_->radau.reset(t, x);
  impl_->controller_status = Status::kOk;
  controller_status_ = Status::kOk;
  failed_index_ = -1;
  failure_ = StepStatus::kOk;
  stats_ = {};
  for (TorqueSaturation& z : saturation_) z = TorqueSaturation{};
  for (LimitExcursion& z : position_limits_) z = LimitExcursion{};
  for (LimitExcursion& z : velocity_limits_) z = LimitExcursion{};
  for (SampledChatter& z : chatter_) z = SampledChatter{};
  std::fill(chatter_run_.begin(), chatter_run_.end(), 0L);
  samples_ = 0;
  impl_->evaluations = 0;
  impl_->compute_kinematics(x_);
  sample_index_ = 0;
  sample_origin_ = t;
  next_sample_ = t;
  if (!impl_->continuous) {
    // First zero-order-hold sample at t.
    controller_status_ = control(t, x_, impl_->tau);
    count_chatter(t, impl_->tau);
    saturate(t, impl_->tau, true);
    sample_index_ = 1;
    next_sample_ = t + options_.control_period;
  }
}

template <class S>
const SystemDataTpl<S>& SimulatorTpl<S>::plant_data() const noexcept {
  return impl_->data;
}

template <class S>
const Eigen::VectorXd& SimulatorTpl<S>::torque() noexcept {
  if (impl_->continuous) {
    // counted at the accepted steps (check_step()), not here
    control(t_, x_, tau_);
    saturate(t_, tau_, false);
  } else {
    tau_ = impl_->tau;
  }
  return tau_;
}

template <class S>
void SimulatorTpl<S>::saturate(double t, Eigen::Ref<Eigen::VectorXd> tau, bool count) noexcept {
  if (!options_.torque_limits) return;
  for (Eigen::Index k = 0; k < tau.size(); ++k) {
    const double limit = effort_[k];
    const bool beyond = std::abs(tau[k]) > limit;
    if (count) {
      TorqueSaturation& z = saturation_[static_cast<std::size_t>(k)];
      z.peak_ratio = std::max(z.peak_ratio, std::abs(tau[k]) / limit);
      if (beyond) {
        if (z.instants == 0) z.first_time = t;
        ++z.instants;
      }
    }
    if (beyond) tau[k] = std::copysign(limit, tau[k]);
  }
}

template <class S>
void SimulatorTpl<S>::count_chatter(double t, const Eigen::VectorXd& tau) noexcept {
  if (samples_ >= 2) {
    for (Eigen::Index k = 0; k < tau.size(); ++k) {
      const auto ku = static_cast<std::size_t>(k);
      // d_k = τ_k − 2 τ_{k−1} + τ_{k−2}; a period-two cycle of amplitude a gives |d_k| = 4a
      const double d = tau[k] - 2.0 * tau_1_[k] + tau_2_[k];
      const bool alternating =
          std::abs(d) > 4.0 * options_.chatter_amplitude && (samples_ < 3 || d * d_1_[k] < 0.0);
      long& run = chatter_run_[ku];
      run = alternating ? run + 1 : 0;
      SampledChatter& z = chatter_[ku];
      z.longest = std::max(z.longest, run);
      if (run >= kChatterSamples) {
        if (std::isnan(z.first_time)) z.first_time = t;
        z.amplitude = std::max(z.amplitude, 0.25 * std::abs(d));
      }
      d_1_[k] = d;
    }
  }
  tau_2_ = tau_1_;
  tau_1_ = tau;
  ++samples_;
}

template <class S>
int SimulatorTpl<S>::divergent_entry(const Eigen::Ref<const Eigen::VectorXd>& x) const noexcept {
  const Eigen::Index nq = tau_.size();
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double v = x[i];
    // docs/model.md §3.2: entries after the joint rates are the object's state
    const bool joint_rate = i >= nq && i < 2 * nq;
    if (!std::isfinite(v) || (joint_rate && std::abs(v) > options_.max_joint_speed)) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

template <class S>
StepStatus SimulatorTpl<S>::check_state() noexcept {
  failed_index_ = divergent_entry(x_);
  if (failed_index_ >= 0) return StepStatus::kDiverged;
  if (!ok(impl_->controller_status)) {
    controller_status_ = impl_->controller_status;
    return StepStatus::kControllerFailed;
  }
  impl_->compute_kinematics(x_);
  contact_force_ = 0.0;
  for (const typename S::Motion& h : impl_->data.hand_wrenches) {
    contact_force_ = std::max(contact_force_, h.template head<S::kLinear>().norm());
  }
  if (!(contact_force_ <= options_.max_force)) {
    failed_index_ = kForceIndex;
    return StepStatus::kDiverged;
  }
  return StepStatus::kOk;
}

namespace {

void count_excursion(LimitExcursion& z, double t, double amount) noexcept {
  if (z.instants == 0) z.first_time = t;
  ++z.instants;
  z.peak = std::max(z.peak, amount);
}

}  // namespace

template <class S>
StepStatus SimulatorTpl<S>::check_step(double t,
                                       const Eigen::Ref<const Eigen::VectorXd>& x) noexcept {
  const Eigen::Index nq = tau_.size();
  const int failed = divergent_entry(x);
  if (failed >= 0) {
    t_ = t;
    x_ = x;
    failed_index_ = failed;
    return StepStatus::kDiverged;
  }
  if (options_.count_joint_limits) {
    for (Eigen::Index k = 0; k < nq; ++k) {
      const JointLimits& l = limits_[static_cast<std::size_t>(k)];
      const double beyond = beyond_limits(l, x[k]);
      if (beyond > 0.0) count_excursion(position_limits_[static_cast<std::size_t>(k)], t, beyond);
      const double rate = std::abs(x[nq + k]);
      if (rate > l.velocity) {
        count_excursion(velocity_limits_[static_cast<std::size_t>(k)], t, rate / l.velocity);
      }
    }
  }
  if (options_.torque_limits && impl_->continuous) {
    // the demand at the step's end (SimulationStats::torque_saturation)
    const Status s = control(t, x, step_tau_);
    if (ok(s)) saturate(t, step_tau_, true);
  }
  return StepStatus::kOk;
}

template <class S>
StepStatus SimulatorTpl<S>::integrate_segment(double t_end) noexcept {
  Impl& im = *impl_;
  auto system = [&im](const OdeState& xs, OdeState& dxs, double t) { im.rhs(xs, dxs, t); };
  const double length = t_end - t_;
  if (length <= 0.0) return StepStatus::kOk;
  // An interval no step can take, below min_step or within a few ulps of t_end (an output
  // instant k Δt_out, or a loop's t += Δt, just past the sample j T taken): the state holds.
  if (length <=
      std::max(options_.min_step, 4.0 * std::numeric_limits<double>::epsilon() * std::abs(t_end))) {
    t_ = t_end;
    return StepStatus::kOk;
  }
  if (options_.integrator == IntegratorType::kRadau) {
    // Steps run ahead of t_end (up to the horizon, or to the next control sample, where the
    // right-hand side jumps); x(t_end) comes from the collocation polynomial.
    const double t_limit =
        im.continuous ? std::max(t_end, options_.duration) : std::min(t_end, next_sample_);
    while (im.radau.time() < t_end) {
      const double t_before = im.radau.time();
      const Radau5Status r = im.radau.step(im, t_limit);
      stats_.steps = im.radau.stats().steps;
      stats_.rejected_steps = im.radau.stats().rejected;
      stats_.jacobians = im.radau.stats().jacobians;
      stats_.decompositions = im.radau.stats().decompositions;
      if (r == Radau5Status::kStepTooSmall) {
        t_ = im.radau.time();
        x_ = im.radau.state();
        return StepStatus::kStepTooSmall;
      }
      if (r == Radau5Status::kNotFinite) {
        t_ = im.radau.time();
        x_ = im.radau.state();
        const StepStatus s = check_state();
        return s == StepStatus::kOk ? StepStatus::kDiverged : s;
      }
      if (!(im.radau.time() > t_before)) {  // no progress: never loop
        t_ = im.radau.time();
        x_ = im.radau.state();
        return StepStatus::kStepTooSmall;
      }
      const StepStatus s = check_step(im.radau.time(), im.radau.state());
      if (s != StepStatus::kOk) return s;
    }
    im.radau.interpolate(t_end, x_);
    t_ = t_end;
    return check_state();
  }
  if (options_.integrator == IntegratorType::kRk4) {
    // Whole number of equal steps no longer than options.step.
    const long n = std::max(1L, static_cast<long>(std::ceil(length / options_.step - 1e-9)));
    const double h = length / static_cast<double>(n);
    const double t_0 = t_;
    for (long k = 0; k < n; ++k) {
      const double t = t_0 + static_cast<double>(k) * h;
      im.rk4.do_step(system, im.x, t, h);
      ++stats_.steps;
      const StepStatus s = check_step(
          k + 1 == n ? t_end : t + h,
          Eigen::Map<const Eigen::VectorXd>(im.x.data(), static_cast<Eigen::Index>(im.x.size())));
      if (s != StepStatus::kOk) return s;
    }
    t_ = t_end;
  } else {
    double t = t_;
    while (t < t_end) {
      const double remaining = t_end - t;
      const bool clamped = im.dt_adaptive >= remaining;
      double dt = clamped ? remaining : im.dt_adaptive;
      const double dt_tried = dt;
      const odeint::controlled_step_result r = im.controlled.try_step(system, im.x, t, dt);
      if (r == odeint::success) {
        ++stats_.steps;
        if (clamped) t = t_end;  // land exactly on the boundary
        // Keep the proposal of an unclamped step; a clamped one must not shrink it.
        im.dt_adaptive = clamped ? std::max(im.dt_adaptive, dt) : dt;
        x_ = Eigen::Map<const Eigen::VectorXd>(im.x.data(), x_.size());
        StepStatus s = check_step(t, x_);
        if (s == StepStatus::kOk) s = check_state();
        if (s != StepStatus::kOk) {
          t_ = t;
          return s;
        }
      } else {
        ++stats_.rejected_steps;
        im.dt_adaptive = dt;
        if (dt < options_.min_step || dt >= dt_tried) {
          t_ = t;
          return StepStatus::kStepTooSmall;
        }
      }
    }
    t_ = t_end;
  }
  x_ = Eigen::Map<const Eigen::VectorXd>(im.x.data(), x_.size());
  return check_state();
}

template <class S>
StepStatus SimulatorTpl<S>::advance_to(double t_end) noexcept {
  // A failed state (NaN, beyond the bounds) is not integrated further: the failure stands
  // until reset().
  if (failure_ != StepStatus::kOk) return failure_;
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = options_.time_integration ? Clock::now() : Clock::time_point{};
  StepStatus status = StepStatus::kOk;
  while (status == StepStatus::kOk && t_ < t_end) {
    if (impl_->continuous) {
      status = integrate_segment(t_end);
      break;
    }
    // Output and sample instants are computed independently (k Δt_out, j T): treat instants
    // within round-off of each other as one.
    const double slack = 1e-12 * std::max(1.0, std::abs(t_end));
    const bool sample_due = next_sample_ <= t_end + slack;
    status = integrate_segment(sample_due ? std::min(t_end, next_sample_) : t_end);
    if (status == StepStatus::kOk && sample_due && t_ >= next_sample_ - slack) {
      // Zero-order hold: sample the controller at t_k = t_0 + k T, hold until t_{k+1}.
      const Status s = control(t_, x_, impl_->tau);
      count_chatter(t_, impl_->tau);
      saturate(t_, impl_->tau, true);
      if (!ok(s)) {
        controller_status_ = s;
        status = StepStatus::kControllerFailed;
      }
      ++sample_index_;
      next_sample_ = sample_origin_ + static_cast<double>(sample_index_) * options_.control_period;
      impl_->controlled.reset();  // the right-hand side jumps: no FSAL reuse across samples
      impl_->radau.restart(t_, x_);
    }
  }
  stats_.rhs_evaluations = impl_->evaluations;
  if (options_.time_integration) {
    stats_.wall_time_s += std::chrono::duration<double>(Clock::now() - start).count();
  }
  failure_ = status;
  return status;
}

std::size_t Recording::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return i;
  }
  throw std::out_of_range("no column '" + name + "'");
}

std::vector<double> Recording::column_values(const std::string& name) const {
  const std::size_t c = column(name);
  std::vector<double> out(rows());
  for (std::size_t r = 0; r < rows(); ++r) out[r] = at(r, c);
  return out;
}

template <class S>
bool records_task_variables(const SimulationSetupTpl<S>& setup) {
  if constexpr (std::is_same_v<S, Planar>) {
    return setup.plant.n_arms() <= 2 && !setup.plant.object_has_state() &&
           !setup.controller.task.has_value();
  } else {
    return false;
  }
}

template <class S>
std::vector<std::string> recording_columns(const SimulationSetupTpl<S>& setup) {
  if constexpr (std::is_same_v<S, Planar>) {
    if (records_task_variables(setup)) {
      return recording_columns(setup.plant, setup.options.recording);
    }
  }
  if (setup.options.recording == RecordingContent::kMetrics) {
    throw std::invalid_argument(
        "the metrics-only recording is the paper's two-arm form; this system is recorded in the "
        "object-space form (docs/output.md)");
  }
  return internal::object_space_columns(setup.plant);
}

namespace {

// docs/model.md §7: the rigid object's pose at which its grasps carry it, F_O(X_O) = 0 with
// the hands where x puts them, the joints and the object at rest (gravity included). Newton's
// method on a world perturbation δ = (δp, δθ), p ← p + δp, R ← exp(δθ) R, from the pose in x, with
// a central-difference Jacobian; |F_O| below 1e-10 of the weight (and of 1 N).
// @throws std::invalid_argument when the grasps cannot carry the object (a singular Jacobian:
// no stiffness along some direction) or Newton does not converge.
template <class S>
void settle_object(const SystemModelTpl<S>& plant, Eigen::VectorXd& x_out) {
  using Matrix = Eigen::Matrix<double, S::kDim, S::kDim>;
  using Motion = typename S::Motion;
  const int o = plant.object_state_offset();
  // the springs carry the object: joint rates (the dampers' share) do not enter the balance
  Eigen::VectorXd x = x_out;
  x.segment(plant.nq(), plant.nq()).setZero();
  SystemDataTpl<S> data(plant);
  const Pose<S> start = pose_from_coordinates<S>(x.segment(o, kPoseCoordinates<S>));
  auto moved = [](const Pose<S>& X, const Motion& d) {
    Pose<S> Y = X;
    Y.p += d.template head<S::kLinear>();
    Y.R = S::rotation_exp(typename S::Angular(d.template tail<S::kAngular>())) * X.R;
    return Y;
  };
  // F_O in world coordinates at the object origin
  auto wrench = [&](const Pose<S>& X) {
    pose_to_coordinates<S>(X, x.segment(o, kPoseCoordinates<S>));
    plant_kinematics(plant, data, x);
    Motion F;
    F.template head<S::kLinear>() = X.R * data.F_O.template head<S::kLinear>();
    F.template tail<S::kAngular>() =
        S::rotate(X.R, typename S::Angular(data.F_O.template tail<S::kAngular>()));
    return F;
  };
  const double scale = std::max(1.0, plant.rigid_object.inertia.mass * plant.gravity.norm());
  Pose<S> X = start;
  for (int iteration = 0; iteration < 50; ++iteration) {
    const Motion F = wrench(X);
    if (F.norm() <= 1e-10 * scale) {
      pose_to_coordinates<S>(X, x_out.segment(o, kPoseCoordinates<S>));
      return;
    }
    Matrix J;
    constexpr double h = 1e-6;  // [m], [rad]
    for (int k = 0; k < S::kDim; ++k) {
      const Motion d = Motion::Unit(k) * h;
      J.col(k) = (wrench(moved(X, d)) - wrench(moved(X, -d))) / (2.0 * h);
    }
    const Eigen::FullPivLU<Matrix> lu(J);
    if (lu.rank() < S::kDim) {
      throw std::invalid_argument(
          "the held object has no static start: its grasps have no stiffness along some "
          "direction (object.start: relaxed starts it where the hands hold it)");
    }
    X = moved(X, Motion(-lu.solve(F)));
  }
  throw std::invalid_argument(
      "the held object has no static start: Newton's method did not balance its weight on the "
      "grasps in 50 iterations (object.start: relaxed starts it where the hands hold it)");
}

}  // namespace

template <class S>
Eigen::VectorXd initial_state(const SimulationSetupTpl<S>& setup) {
  const SystemModelTpl<S>& plant = setup.plant;
  const int nq = plant.nq();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(plant.state_size());
  if (setup.q0.size() == nq) {
    x.head(nq) = setup.q0;
  } else if (setup.controller.task) {
    const ControllerSetupTpl<S>& c = setup.controller;
    c.task->validate(c.model.n_arms());
    c.inversion.validate(c.model);
    ObjectJointReferenceData<S> ref(c.model);
    // q̄(0) as the controllers' reference has it (docs/model.md §5.4).
    start_object_joint_reference(c.model, *c.task, c.inversion, ref);
    x.head(nq) = ref.q_bar;
  } else if constexpr (std::is_same_v<S, Planar>) {
    JointReferenceData ref(setup.controller.model);
    const Status s =
        compute_joint_reference(setup.controller.model, setup.controller.reference, ref, 0.0);
    if (!ok(s)) {
      throw std::invalid_argument(
          fmt::format("the task reference cannot be inverted at t = 0: {}", to_string(s)));
    }
    x.head(nq) = ref.q_bar;
  } else {
    throw std::invalid_argument("a spatial setup needs q0 or an object-space task");
  }
  if (setup.dq0.size() == nq) x.segment(nq, nq) = setup.dq0;
  if (plant.object_has_state()) {
    // The body where the hands hold it: the mean of X_i X_OG,i⁻¹, at rest.
    SystemDataTpl<S> data(plant);
    compute_tip_kinematics(plant, data, x.head(nq));
    std::vector<Pose<S>> X(static_cast<std::size_t>(plant.n_arms()));
    for (std::size_t i = 0; i < X.size(); ++i) {
      X[i] = data.arms[i].X_W_tip * plant.rigid_object.grasps[i].inverse();
    }
    pose_to_coordinates<S>(absolute_pose<S>(X),
                           x.segment(plant.object_state_offset(), kPoseCoordinates<S>));
    if (setup.object_start == ObjectStart::kStatic) settle_object(plant, x);
  }
  return x;
}

std::vector<std::string> recording_columns(const SystemModel& plant, RecordingContent content) {
  const bool metrics = content == RecordingContent::kMetrics;
  std::vector<std::string> columns{"t"};
  for (const char* prefix : {"q", "dq", "tau"}) {
    if (metrics && prefix[0] != 'd') continue;  // the metrics read q̇ only
    for (const ChainModel<Planar>& arm : plant.arms) {
      for (int k = 1; k <= arm.nq(); ++k) {
        columns.push_back(fmt::format("{}_{}_{}", prefix, arm.name, k));
      }
    }
  }
  if (metrics) {
    for (const char* c : {"p_a_x", "p_a_y", "p_a_ref_x", "p_a_ref_y", "h_r_fx", "h_r_fy", "h_r_m",
                          "h_a_fx", "h_a_fy", "h_a_m"}) {
      columns.emplace_back(c);
    }
    return columns;
  }
  for (const char* c : {"p_a_x", "p_a_y", "phi_a", "p_r", "phi_r1", "phi_r2", "p_a_ref_x",
                        "p_a_ref_y", "h_r_fx", "h_r_fy", "h_r_m", "h_a_fx", "h_a_fy", "h_a_m",
                        "energy", "h_r_obj_fx", "h_r_obj_fy", "h_r_obj_m"}) {
    columns.emplace_back(c);
  }
  return columns;
}

namespace {

// Signals of one output row.
class Recorder {
 public:
  Recorder(const SimulationSetup& setup, Recording& rec)
      : setup_(setup), rec_(rec), data_(setup.plant) {
    rec.columns = recording_columns(setup.plant, setup.options.recording);
  }

  /// @param at_x the plant's kinematics at x (SimulatorTpl::plant_data()).
  void record(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& tau,
              const SystemData& at_x) {
    if (setup_.options.recording == RecordingContent::kMetrics) {
      record_metrics(t, x, at_x);
      return;
    }
    const SystemModel& plant = setup_.plant;
    const Eigen::Index nq = tau.size();
    rec_.values.push_back(t);
    rec_.values.insert(rec_.values.end(), x.data(), x.data() + x.size());
    rec_.values.insert(rec_.values.end(), tau.data(), tau.data() + nq);
    const double energy = plant_energy(plant, data_, x, false);  // also runs plant_kinematics
    const Vector3& x_1 = data_.x_tip[0];
    const Vector3& x_2 = data_.x_tip[plant.n_arms() > 1 ? 1 : 0];
    const TaskVector task = task_variables(x_1, x_2);
    if (plant.n_arms() == 2) {
      task_jacobian(x_1, x_2, compute_tip_jacobian(plant.arms[0], data_.arms[0]),
                    compute_tip_jacobian(plant.arms[1], data_.arms[1]), J_task_);
      const Eigen::Matrix<double, 6, 6> JJt = J_task_ * J_task_.transpose();
      const double lambda_min =
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(JJt, Eigen::EigenvaluesOnly)
              .eigenvalues()[0];
      rec_.min_task_singular_value =
          std::min(rec_.min_task_singular_value, std::sqrt(std::max(0.0, lambda_min)));
    }
    rec_.values.insert(rec_.values.end(), task.data(), task.data() + 6);
    push_reference(t);
    Vector3 h_a;
    const Vector3 h_r = internal_wrench(data_, h_a);
    rec_.values.insert(rec_.values.end(), h_r.data(), h_r.data() + 3);
    rec_.values.insert(rec_.values.end(), h_a.data(), h_a.data() + 3);
    rec_.values.push_back(energy);
    // h_r in the object frame: (R(φ_o)ᵀ f_r, m_r), so that tension is positive along the axis
    const double phi_o = object_orientation(plant.object, x_1, x_2);
    const Vector2 f_r_object = rotation(phi_o).transpose() * h_r.head<2>();
    rec_.values.push_back(f_r_object.x());
    rec_.values.push_back(f_r_object.y());
    rec_.values.push_back(h_r.z());
  }

 private:
  // The metrics subset: the same arithmetic as the full row, without q, τ, energy, the other
  // task variables and the singular-value diagnostic.
  void record_metrics(double t, const Eigen::VectorXd& x, const SystemData& at_x) {
    const TaskVector task = task_variables(at_x.x_tip[0], at_x.x_tip[tip_2()]);
    const Eigen::Index nq = setup_.plant.nq();
    rec_.values.push_back(t);
    rec_.values.insert(rec_.values.end(), x.data() + nq, x.data() + 2 * nq);  // q̇
    rec_.values.push_back(task[0]);
    rec_.values.push_back(task[1]);
    push_reference(t);
    Vector3 h_a;
    const Vector3 h_r = internal_wrench(at_x, h_a);
    rec_.values.insert(rec_.values.end(), h_r.data(), h_r.data() + 3);
    rec_.values.insert(rec_.values.end(), h_a.data(), h_a.data() + 3);
  }

  std::size_t tip_2() const { return setup_.plant.n_arms() > 1 ? 1 : 0; }

  void push_reference(double t) {
    TaskVector x_ref;
    TaskVector dx_ref;
    evaluate_task_reference(setup_.controller.reference.task, t, x_ref, dx_ref);
    rec_.values.push_back(x_ref[0]);
    rec_.values.push_back(x_ref[1]);
  }

  // docs/model.md §8: contact wrenches moved to the actual object centre, the plant's sticks
  // (L/2, 0) in each hand; h_r = ½(h_2s − h_1s) (tension positive), h_a = h_1s + h_2s.
  // @pre d holds plant_kinematics() at the recorded state.
  Vector3 internal_wrench(const SystemData& d, Vector3& h_a) const {
    const SystemModel& plant = setup_.plant;
    const Vector3 h_1s = shift_wrench(d.wrenches.h_1, d.x_tip[0], plant.sticks[0].p);
    const Vector3 h_2s = shift_wrench(d.wrenches.h_2, d.x_tip[tip_2()], plant.sticks[tip_2()].p);
    h_a = h_1s + h_2s;
    return 0.5 * (h_2s - h_1s);
  }

  const SimulationSetup& setup_;
  Recording& rec_;
  SystemData data_;
  TaskJacobian J_task_;
};

template <class S>
std::string describe_divergence(const SimulatorTpl<S>& sim, const std::vector<std::string>& columns,
                                int nq, const SimulationOptions& options) {
  const int i = sim.failed_index();
  if (i == SimulatorTpl<S>::kForceIndex) {
    return fmt::format(
        "simulation diverged at t = {:.6g} s: contact force |f| = {:.6g} N exceeds "
        "max_force = {} N",
        sim.time(), sim.contact_force(), options.max_force);
  }
  // Columns 1 … 2nq of the full recording are q then dq, as x; the object's state is not a
  // column by that index (its pose is recorded as p_o and a unit quaternion).
  const int nq2 = 2 * nq;
  const std::string signal = i >= 0 && i < nq2 && static_cast<std::size_t>(i + 1) < columns.size()
                                 ? columns[static_cast<std::size_t>(i + 1)]
                                 : fmt::format("the object's state x[{}]", i);
  const double v = sim.state()[i];
  if (!std::isfinite(v)) {
    return fmt::format("simulation diverged at t = {:.6g} s: {} is {}", sim.time(), signal, v);
  }
  return fmt::format(
      "simulation diverged at t = {:.6g} s: |{}| = {:.6g} rad/s exceeds max_joint_speed = {}",
      sim.time(), signal, std::abs(v), options.max_joint_speed);
}

template <class S>
std::string describe_failure(const SimulatorTpl<S>& sim, const std::vector<std::string>& columns,
                             int nq, StepStatus status, const SimulationOptions& options) {
  switch (status) {
    case StepStatus::kDiverged: {
      std::string what = describe_divergence(sim, columns, nq, options);
      // The earliest joint clamped at its effort limit: the arms could not give the torque
      // asked of them, which the control period does not explain.
      int clamped = -1;
      if (options.torque_limits) {
        const std::vector<TorqueSaturation>& z = sim.torque_saturation();
        for (std::size_t k = 0; k < z.size(); ++k) {
          if (z[k].instants > 0 &&
              (clamped < 0 || z[k].first_time < z[static_cast<std::size_t>(clamped)].first_time)) {
            clamped = static_cast<int>(k);
          }
        }
      }
      if (clamped >= 0) {
        const TorqueSaturation& z = sim.torque_saturation()[static_cast<std::size_t>(clamped)];
        const std::size_t column = static_cast<std::size_t>(clamped) + 1;  // q_<arm>_<k>
        const std::string joint =
            column < columns.size() ? columns[column].substr(2) : fmt::format("{}", clamped);
        what += fmt::format(
            "; the joint torques were clamped at their effort limits from t = {:.4g} s (joint "
            "{} first, demand up to {:.3g} times its limit): the arms could not give the "
            "torque the task asks for (a lighter object, a slower motion or lower gains; "
            "simulation.torque_limits: false shows the demand)",
            z.first_time, joint, z.peak_ratio);
      } else if (options.control_period > 0.0) {
        what += fmt::format(
            "; with zero-order-hold control, the control period {:g} s is likely above the "
            "closed loop's stable bound: shorten it or lower the gains (docs/scenario.md, "
            "\"Sampled control\")",
            options.control_period);
      }
      return what;
    }
    case StepStatus::kStepTooSmall:
      return fmt::format(
          "{} integrator cannot meet tolerance {} at t = {:.9g} s: step below min_step = {} s",
          options.integrator == IntegratorType::kRadau ? "radau" : "dopri5", options.tolerance,
          sim.time(), options.min_step);
    case StepStatus::kControllerFailed:
      return fmt::format("controller failed at t = {:.6g} s: kinematic inversion {}", sim.time(),
                         to_string(sim.controller_status()));
    case StepStatus::kOk: break;
  }
  return "ok";
}

}  // namespace

template class SimulatorTpl<Planar>;
template class SimulatorTpl<Spatial>;

template <class S>
Recording simulate(const SimulationSetupTpl<S>& setup, const ControllerParams& params,
                   SimulationStats* stats, const std::atomic<bool>* stop,
                   std::atomic<double>* reached) {
  const std::unique_ptr<ControllerTpl<S>> controller =
      make_configured_controller<S>(setup.controller, params);
  return simulate(setup, *controller, stats, stop, reached);
}

template <class S>
Recording simulate(const SimulationSetupTpl<S>& setup, ControllerTpl<S>& controller,
                   SimulationStats* stats, const std::atomic<bool>* stop,
                   std::atomic<double>* reached) {
  const SimulationOptions& opt = setup.options;
  SimulatorTpl<S> sim(setup.plant, controller, opt);
  sim.reset(0.0, initial_state(setup));

  Recording rec;
  // The paper's two-arm form or the object-space form (recording_columns(setup)).
  std::function<void(double, const Eigen::VectorXd&, const Eigen::VectorXd&)> record;
  std::optional<Recorder> task_recorder;
  std::optional<internal::ObjectSpaceRecorder<S>> object_recorder;
  if constexpr (std::is_same_v<S, Planar>) {
    if (records_task_variables(setup)) {
      task_recorder.emplace(setup, rec);
      record = [&](double t, const Eigen::VectorXd& x, const Eigen::VectorXd& tau) {
        task_recorder->record(t, x, tau, sim.plant_data());
      };
    }
  }
  if (!record) {
    recording_columns(setup);  // refuses what the object-space form does not record
    object_recorder.emplace(setup, rec, controller.last_joint_reference());
    record = [&](double t, const Eigen::VectorXd& x, const Eigen::VectorXd& tau) {
      object_recorder->record(t, x, tau);
    };
  }
  // The full recording's columns name the state entry that diverged.
  std::vector<std::string> columns = rec.columns;
  if constexpr (std::is_same_v<S, Planar>) {
    if (task_recorder) columns = recording_columns(setup.plant);
  }
  const long n_out = std::lround(opt.duration / opt.output_step);
  rec.values.reserve(static_cast<std::size_t>(n_out + 1) * rec.columns.size());
  const auto final_stats = [&sim, &opt] {
    SimulationStats s = sim.stats();
    if (opt.torque_limits) s.torque_saturation = sim.torque_saturation();
    if (opt.count_joint_limits) {
      s.position_limits = sim.position_limits();
      s.velocity_limits = sim.velocity_limits();
    }
    if (opt.control_period > 0.0) s.chatter = sim.chatter();
    return s;
  };
  // The metrics' columns hold no torque: the controller is not evaluated at the output instants.
  const bool records_torque = opt.recording != RecordingContent::kMetrics;
  const Eigen::VectorXd no_torque;
  const auto torque = [&]() -> const Eigen::VectorXd& {
    return records_torque ? sim.torque() : no_torque;
  };
  record(0.0, sim.state(), torque());
  for (long k = 1; k <= n_out; ++k) {
    // Output instants t_k = k Δt_out (no accumulated round-off); the last one is the horizon.
    const double t_k = k == n_out ? opt.duration : static_cast<double>(k) * opt.output_step;
    if (stop != nullptr && stop->load()) {
      if (stats != nullptr) *stats = final_stats();
      throw SimulationInterrupted(fmt::format("interrupted at t = {:.6g} s", sim.time()),
                                  sim.time(), std::move(rec), final_stats());
    }
    const StepStatus status = sim.advance_to(t_k);
    if (status != StepStatus::kOk) {
      if (stats != nullptr) *stats = final_stats();
      const std::string what = describe_failure(sim, columns, setup.plant.nq(), status, opt);
      throw SimulationError(what, sim.time(), std::move(rec), final_stats());
    }
    record(t_k, sim.state(), torque());
    if (reached != nullptr) reached->store(t_k, std::memory_order_relaxed);
  }
  if (stats != nullptr) *stats = final_stats();
  return rec;
}

#define COOP_INSTANTIATE_SIMULATE(S)                                                    \
  template bool records_task_variables<S>(const SimulationSetupTpl<S>&);                \
  template std::vector<std::string> recording_columns<S>(const SimulationSetupTpl<S>&); \
  template Eigen::VectorXd initial_state<S>(const SimulationSetupTpl<S>&);              \
  template Recording simulate<S>(const SimulationSetupTpl<S>&, const ControllerParams&, \
                                 SimulationStats*, const std::atomic<bool>*,            \
                                 std::atomic<double>*);                                 \
  template Recording simulate<S>(const SimulationSetupTpl<S>&, ControllerTpl<S>&,       \
                                 SimulationStats*, const std::atomic<bool>*,            \
                                 std::atomic<double>*);
COOP_INSTANTIATE_SIMULATE(Planar)
COOP_INSTANTIATE_SIMULATE(Spatial)
#undef COOP_INSTANTIATE_SIMULATE

}  // namespace coop
