#include "coop/control/controller.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "../planning/damped_least_squares.hpp"
#include "coop/arm/chain_algorithms.hpp"
#include "coop/cooperative/object_variables.hpp"

namespace coop {

std::string_view to_string(ControllerType type) {
  switch (type) {
    case ControllerType::kNone: return "none";
    case ControllerType::kGravity: return "gravity";
    case ControllerType::kObjectSpace: return "object_space";
    case ControllerType::kJointSpace: return "joint_space";
    case ControllerType::kObjectSpaceTaskSpec: return "object_space_task_spec";
  }
  return "unknown";
}

namespace {

void check_gains(const Eigen::VectorXd& k, Eigen::Index size, const char* name,
                 ControllerType type) {
  if (k.size() != size) {
    throw std::invalid_argument(std::string(to_string(type)) + ": " + name + " needs " +
                                std::to_string(size) + " values, got " + std::to_string(k.size()));
  }
  if (!k.allFinite() || (k.array() < 0.0).any()) {
    throw std::invalid_argument(std::string(to_string(type)) + ": " + name +
                                " must be finite and >= 0");
  }
}

}  // namespace

bool accepts_null_space(ControllerType type) {
  return type == ControllerType::kObjectSpace || type == ControllerType::kObjectSpaceTaskSpec;
}

namespace {

// Common part of every controller: the modelled system, its workspace, the object task and
// gravity compensation.
template <class S>
class ControllerBase : public ControllerTpl<S> {
 public:
  explicit ControllerBase(ControllerType type) : type_(type) {}

  void configure(const ControllerSetupTpl<S>& setup, const ControllerParams& params) override {
    if (params.type != type_) throw std::invalid_argument("controller type mismatch");
    const bool null_space = params.null_space_kp != 0.0 || params.null_space_kd != 0.0;
    if (null_space && !accepts_null_space(type_)) {
      throw std::invalid_argument(std::string(to_string(type_)) +
                                  ": null_space_kp and null_space_kd are gains of object_space "
                                  "and object_space_task_spec");
    }
    setup_ = setup;
    setup_.model.finalize();
    task_from_reference_ = !setup_.task.has_value();
    if (!setup_.task) {
      if constexpr (std::is_same_v<S, Planar>) {
        if (setup_.model.n_arms() == 2)
          setup_.task = object_task_from(setup_.reference.task, setup_.model);
      }
    }
    if (setup_.task) setup_.task->validate(setup_.model.n_arms());
    data_.emplace(setup_.model);
    weight_feedforward_ = params.weight_feedforward;
    if (weight_feedforward_ && setup_.model.object.type != ObjectType::kRigid) {
      throw std::invalid_argument(std::string(to_string(type_)) +
                                  ": weight_feedforward needs the object's mass: a rigid object "
                                  "in the controllers' model");
    }
    h_o_weight_.setZero(S::kDim * setup_.model.n_arms());
    h_s_weight_.setZero(S::kDim * setup_.model.n_arms());
    configure_gains(params);
    stick_kinematics_ = weight_feedforward_ || uses_stick_kinematics();
    q_at_data_.setZero(setup_.model.nq());
    g_.setZero(setup_.model.nq());
    have_kinematics_ = false;
  }

  Status update(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                const Eigen::Ref<const Eigen::VectorXd>& dq,
                Eigen::Ref<Eigen::VectorXd> tau) noexcept final {
    const SystemModelTpl<S>& model = setup_.model;
    // Per arm, the terms of q alone: kinematics (stick tips and their Jacobians when the scheme
    // uses them) and g(q), exact arm model (docs/model.md §6). An arm whose joints are bit for bit
    // those of the last update keeps them (a finite-difference Jacobian of the closed loop moves
    // one entry of the state at a time).
    for (int i = 0; i < model.n_arms(); ++i) {
      const auto iu = static_cast<std::size_t>(i);
      const int offset = model.q_offsets[iu];
      const int n = model.arms[iu].nq();
      if (have_kinematics_ && same_arm_joints(model, q, q_at_data_, i)) continue;
      if (stick_kinematics_) {
        compute_stick_kinematics(model, *data_, q, i);
      } else {
        compute_tip_kinematics(model, *data_, q, i);
      }
      g_.segment(offset, n) = compute_gravity(model.arms[iu], data_->arms[iu], model.gravity);
      q_at_data_.segment(offset, n) = q.segment(offset, n);
    }
    have_kinematics_ = true;
    tau = g_;
    if (weight_feedforward_) add_weight_feedforward(tau);
    return add_control(t, q, dq, tau);
  }

  ControllerType type() const final { return type_; }

 protected:
  virtual void configure_gains(const ControllerParams& params) = 0;
  /// Whether add_control() reads the stick tips and their Jacobians (data_->X_s, J_s).
  virtual bool uses_stick_kinematics() const { return true; }
  /// Adds the control action to tau, which holds g(q); data_ holds the kinematics at q (with
  /// the stick tips and their Jacobians when uses_stick_kinematics()).
  virtual Status add_control(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                             const Eigen::Ref<const Eigen::VectorXd>& dq,
                             Eigen::Ref<Eigen::VectorXd> tau) noexcept = 0;

  // docs/model.md §6.1: k_n, d_n ≥ 0; the term is on when some arm is redundant (nq_i > kDim)
  // and k_n or d_n is positive.
  void configure_null_space(const ControllerParams& p) {
    const SystemModelTpl<S>& model = setup_.model;
    for (double k : {p.null_space_kp, p.null_space_kd}) {
      if (!std::isfinite(k) || k < 0.0) {
        throw std::invalid_argument(std::string(to_string(type_)) +
                                    ": null_space_kp and null_space_kd must be finite and >= 0");
      }
    }
    kn_ = p.null_space_kp;
    dn_ = p.null_space_kd;
    bool redundant = false;
    for (const ChainModel<S>& arm : model.arms) redundant = redundant || arm.nq() > S::kDim;
    null_space_ = redundant && (kn_ > 0.0 || dn_ > 0.0);
  }

  /// docs/model.md §6.1: per redundant arm, τ_i += N_iᵀ τ_0,i with τ_0,i = k_n e_i + d_n ė_i and
  /// N_iᵀ = I − J_isᵀ (J_is J_isᵀ)⁻¹ J_is, e and ė stacked joint errors (the posture error and
  /// −q̇ for scheme 1, q̄ − q and q̄̇ − q̇ for scheme 3). Reads data_'s stick Jacobians at q.
  void add_null_space_torques(const Eigen::Ref<const Eigen::VectorXd>& e,
                              const Eigen::Ref<const Eigen::VectorXd>& de,
                              Eigen::Ref<Eigen::VectorXd> tau) noexcept {
    if (!null_space_) return;
    const SystemModelTpl<S>& model = setup_.model;
    for (int i = 0; i < model.n_arms(); ++i) {
      const auto iu = static_cast<std::size_t>(i);
      const int n = model.arms[iu].nq();
      if (n <= S::kDim) continue;
      const int o = model.q_offsets[iu];
      const auto& J = data_->J_s[iu];
      const JointVector tau_0 = kn_ * e.segment(o, n) + dn_ * de.segment(o, n);
      // (J Jᵀ)⁻¹, damped near singularities as the inverse kinematics is (docs/model.md §5.3)
      normal_.compute(J, setup_.inversion.ik.velocity, nullptr);
      const typename S::Motion y = normal_.ldlt.solve(J * tau_0);
      tau.segment(o, n) += tau_0 - J.transpose() * y;
    }
  }

  bool null_space_on() const { return null_space_; }
  double null_space_kp() const { return kn_; }

  ControllerType type_;
  ControllerSetupTpl<S> setup_;
  bool task_from_reference_ = false;  ///< the task is the paper's of setup_.reference
  std::optional<SystemDataTpl<S>> data_;

 private:
  // docs/model.md §6.2: τ += J_sᵀ U (−w_a; 0), w_a = (m g, (R_a c) × m g) at p_a.
  void add_weight_feedforward(Eigen::Ref<Eigen::VectorXd> tau) noexcept {
    const SystemModelTpl<S>& model = setup_.model;
    const Inertia<S>& I = model.rigid_object.inertia;
    const Pose<S> X_a = absolute_pose<S>(data_->X_s);
    const typename S::Vector w = I.mass * model.gravity;
    h_o_weight_.template head<S::kLinear>() = -w;
    h_o_weight_.template segment<S::kAngular>(S::kLinear) =
        -S::cross(typename S::Vector(X_a.R * I.com), w);
    h_s_weight_.noalias() = model.U * h_o_weight_;
    add_stick_wrench_torques(model, *data_, h_s_weight_, tau);
  }

  bool null_space_ = false;
  double kn_ = 0.0, dn_ = 0.0;
  detail::DampedNormalMatrix<S::kDim> normal_;
  bool weight_feedforward_ = false;
  StackedMotion<S> h_o_weight_, h_s_weight_;  ///< (−w_a; 0) and U (−w_a; 0)
  bool stick_kinematics_ = true;  ///< update() computes the stick tips (else the tips only)
  bool have_kinematics_ = false;  ///< data_ and g_ hold the terms of q at q_at_data_
  StackedJointVector q_at_data_;
  StackedJointVector g_;  ///< g(q_at_data_)
};

template <class S>
class NoneController final : public ControllerBase<S> {
 public:
  NoneController() : ControllerBase<S>(ControllerType::kNone) {}

 protected:
  bool uses_stick_kinematics() const override { return false; }
  void configure_gains(const ControllerParams& p) override {
    if (p.kp.size() != 0 || p.kd.size() != 0) {
      throw std::invalid_argument("none: takes no gains");
    }
  }
  Status add_control(double, const Eigen::Ref<const Eigen::VectorXd>&,
                     const Eigen::Ref<const Eigen::VectorXd>&,
                     Eigen::Ref<Eigen::VectorXd> tau) noexcept override {
    tau.setZero();
    return Status::kOk;
  }
};

template <class S>
class GravityController final : public ControllerBase<S> {
 public:
  GravityController() : ControllerBase<S>(ControllerType::kGravity) {}

 protected:
  bool uses_stick_kinematics() const override { return false; }
  void configure_gains(const ControllerParams& p) override {
    if (p.kp.size() != 0 || p.kd.size() != 0) {
      throw std::invalid_argument("gravity: takes no gains");
    }
  }
  Status add_control(double, const Eigen::Ref<const Eigen::VectorXd>&,
                     const Eigen::Ref<const Eigen::VectorXd>&,
                     Eigen::Ref<Eigen::VectorXd>) noexcept override {
    return Status::kOk;
  }
};

// Scheme 1, Eqs. (6)–(9): h_o = K_P(x̄_o − x_o) + K_D(ẋ̄_o − ẋ_o), h_s = U h_o, τ = J_sᵀ h_s + g.
template <class S>
class ObjectSpaceController final : public ControllerBase<S> {
  using Base = ControllerBase<S>;

 public:
  ObjectSpaceController() : Base(ControllerType::kObjectSpace) {}

 protected:
  void configure_gains(const ControllerParams& p) override {
    const int n = this->setup_.model.n_arms();
    const Eigen::Index m = S::kDim * n;
    check_gains(p.kp, m, "kp", this->type_);
    check_gains(p.kd, m, "kd", this->type_);
    if (!this->setup_.task) {
      throw std::invalid_argument("object_space: needs the task in object space");
    }
    kp_ = p.kp;
    kd_ = p.kd;
    configure_posture(p);
    X_s_ref_.assign(static_cast<std::size_t>(n), Pose<S>::identity());
    V_s_ref_.assign(static_cast<std::size_t>(n), S::Motion::Zero());
    v_s_ref_.setZero(m);
    e_o_.setZero(m);
    dx_o_ref_.setZero(m);
    dx_o_.setZero(m);
  }

  Status add_control(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& dq,
                     Eigen::Ref<Eigen::VectorXd> tau) noexcept override {
    const SystemModelTpl<S>& model = this->setup_.model;
    SystemDataTpl<S>& d = *this->data_;
    // x̄_o, ẋ̄_o: the reference stick tips X̄_is = X̄_o G_i and their twists (docs/model.md
    // §5.2); ẋ̄_o = Uᵀ ẋ̄_s
    stick_tip_references<S>(*this->setup_.task, t, X_s_ref_, V_s_ref_);
    for (std::size_t i = 0; i < V_s_ref_.size(); ++i) {
      v_s_ref_.template segment<S::kDim>(S::kDim * static_cast<Eigen::Index>(i)) = V_s_ref_[i];
    }
    // x̄_o − x_o: absolute and relative pose errors (Eqs. (6), (7), docs/model.md §4.1)
    object_pose_error<S>(X_s_ref_, d.X_s, e_o_);
    dx_o_ref_.noalias() = model.U.transpose() * v_s_ref_;
    // ẋ_o = Uᵀ J_s q̇ (Eq. (4))
    stick_velocities(model, d, dq, d.v_s);
    dx_o_.noalias() = model.U.transpose() * d.v_s;
    // Eq. (8): h_o = K_P(x̄_o − x_o) + K_D(ẋ̄_o − ẋ_o)
    d.h_o = kp_.cwiseProduct(e_o_) + kd_.cwiseProduct(dx_o_ref_ - dx_o_);
    // Eq. (3): h_s = U h_o ; Eq. (9): τ = J_sᵀ h_s + g(q)
    d.h_s.noalias() = model.U * d.h_o;
    add_stick_wrench_torques(model, d, d.h_s, tau);
    if (this->null_space_on()) {
      // docs/model.md §6.1: τ_0 = k_n (q_n − q) − d_n q̇
      joint_error(model, posture_, q, e_q_);
      dq_neg_ = -dq;
      this->add_null_space_torques(e_q_, dq_neg_, tau);
    }
    return Status::kOk;
  }

 private:
  // docs/model.md §6.1: the posture q_n from the inversion seeds when k_n > 0.
  void configure_posture(const ControllerParams& p) {
    const SystemModelTpl<S>& model = this->setup_.model;
    this->configure_null_space(p);
    posture_.setZero(model.nq());
    e_q_.setZero(model.nq());
    dq_neg_.setZero(model.nq());
    if (!this->null_space_on() || this->null_space_kp() == 0.0) return;
    const auto& seeds = this->setup_.inversion.seeds;
    if constexpr (std::is_same_v<S, Planar>) {
      if (seeds.empty() && this->task_from_reference_) {
        // the paper's task without seeds: the posture is its joint reference at t = 0
        JointReferenceData reference(model);
        const Status s = compute_joint_reference(model, this->setup_.reference, reference, 0.0);
        if (!ok(s)) {
          throw std::invalid_argument(
              "object_space: null_space_kp needs the posture, and the task reference cannot be "
              "inverted at t = 0: " +
              std::string(to_string(s)));
        }
        posture_ = reference.q_bar;
        return;
      }
    }
    if (seeds.size() != model.arms.size()) {
      throw std::invalid_argument(
          "object_space: null_space_kp needs the posture, one inversion seed per arm");
    }
    for (int i = 0; i < model.n_arms(); ++i) {
      const auto iu = static_cast<std::size_t>(i);
      if (seeds[iu].size() != model.arms[iu].nq() || !seeds[iu].allFinite()) {
        throw std::invalid_argument("object_space: the posture of arm " + std::to_string(i + 1) +
                                    " needs " + std::to_string(model.arms[iu].nq()) +
                                    " finite values");
      }
      posture_.segment(model.q_offsets[iu], model.arms[iu].nq()) = seeds[iu];
    }
  }

  StackedJointVector posture_, e_q_, dq_neg_;
  std::vector<Pose<S>> X_s_ref_;
  std::vector<typename S::Motion> V_s_ref_;
  StackedMotion<S> v_s_ref_, e_o_, dx_o_ref_, dx_o_;
  StackedMotion<S> kp_, kd_;
};

// Joint references from the kinematic inversion, shared by schemes 2 and 3: the paper's
// two-arm task of Eqs. (10)–(14) by its closed form or CLIK (docs/model.md §5), or the object
// task arm by arm (§5.4).
template <class S>
class JointReferenceController : public ControllerBase<S> {
 public:
  using ControllerBase<S>::ControllerBase;

 protected:
  void configure_reference() {
    const std::string name(to_string(this->type_));
    if constexpr (std::is_same_v<S, Planar>) {
      if (this->task_from_reference_) {
        if (this->setup_.model.n_arms() != 2) {
          throw std::invalid_argument(name + ": the task reference needs two arms");
        }
        if (this->setup_.reference.elbows.size() != 2) {
          throw std::invalid_argument(name + ": one elbow per arm needed");
        }
        reference_.emplace(this->setup_.model);
        return;
      }
    }
    if (!this->setup_.task) {
      throw std::invalid_argument(name + ": needs the task in object space");
    }
    try {
      this->setup_.inversion.validate(this->setup_.model);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(name + ": " + e.what());
    }
    object_reference_.emplace(this->setup_.model);
    try {
      plan_object_joint_reference(this->setup_.model, *this->setup_.task, this->setup_.inversion,
                                  *object_reference_);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(name + ": " + e.what());
    }
  }

  /// q̄(t), q̄̇(t) into q_bar(), dq_bar().
  Status joint_reference(double t) noexcept {
    if constexpr (std::is_same_v<S, Planar>) {
      if (reference_) {
        return compute_joint_reference(this->setup_.model, this->setup_.reference, *reference_, t);
      }
    }
    return compute_object_joint_reference(this->setup_.model, *this->setup_.task,
                                          this->setup_.inversion, *object_reference_, t);
  }
  const StackedJointVector& q_bar() const {
    return reference_ ? reference_->q_bar : object_reference_->q_bar;
  }
  const StackedJointVector* last_joint_reference() const noexcept override { return &q_bar(); }
  const StackedJointVector& dq_bar() const {
    return reference_ ? reference_->dq_bar : object_reference_->dq_bar;
  }

  std::optional<JointReferenceData> reference_;
  std::optional<ObjectJointReferenceData<S>> object_reference_;
};

// Scheme 2, Eq. (15): τ = K_P(q̄ − q) + K_D(q̄̇ − q̇) + g(q).
template <class S>
class JointSpaceController final : public JointReferenceController<S> {
 public:
  JointSpaceController() : JointReferenceController<S>(ControllerType::kJointSpace) {}

 protected:
  bool uses_stick_kinematics() const override { return false; }
  void configure_gains(const ControllerParams& p) override {
    this->configure_reference();
    check_gains(p.kp, this->setup_.model.nq(), "kp", this->type_);
    check_gains(p.kd, this->setup_.model.nq(), "kd", this->type_);
    kp_ = p.kp;
    kd_ = p.kd;
  }

  Status add_control(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& dq,
                     Eigen::Ref<Eigen::VectorXd> tau) noexcept override {
    const Status s = this->joint_reference(t);
    if (!ok(s)) return s;
    // Eq. (15), with q̄ − q wrapped per joint (q and q + 2π are one pose)
    joint_error(this->setup_.model, this->q_bar(), q, e_);
    tau += kp_.cwiseProduct(e_) + kd_.cwiseProduct(this->dq_bar() - dq);
    return s;
  }

 private:
  StackedJointVector kp_, kd_;
  StackedJointVector e_;
};

// Scheme 3, Eq. (16): h_o = K_P Uᵀ J_s(q)(q̄ − q) + K_D Uᵀ J_s(q)(q̄̇ − q̇), h_s = U h_o,
// τ = J_sᵀ h_s + g(q).
template <class S>
class ObjectSpaceTaskSpecController final : public JointReferenceController<S> {
 public:
  ObjectSpaceTaskSpecController()
      : JointReferenceController<S>(ControllerType::kObjectSpaceTaskSpec) {}

 protected:
  void configure_gains(const ControllerParams& p) override {
    this->configure_reference();
    const Eigen::Index m = S::kDim * this->setup_.model.n_arms();
    check_gains(p.kp, m, "kp", this->type_);
    check_gains(p.kd, m, "kd", this->type_);
    kp_ = p.kp;
    kd_ = p.kd;
    this->configure_null_space(p);
    e_o_.setZero(m);
    de_o_.setZero(m);
  }

  Status add_control(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& dq,
                     Eigen::Ref<Eigen::VectorXd> tau) noexcept override {
    const SystemModelTpl<S>& model = this->setup_.model;
    SystemDataTpl<S>& d = *this->data_;
    const Status s = this->joint_reference(t);
    if (!ok(s)) return s;
    // Uᵀ J_s (q̄ − q) and Uᵀ J_s (q̄̇ − q̇), q̄ − q wrapped per joint
    joint_error(model, this->q_bar(), q, e_);
    de_ = this->dq_bar() - dq;
    stick_velocities(model, d, e_, d.v_s);
    e_o_.noalias() = model.U.transpose() * d.v_s;
    stick_velocities(model, d, de_, d.v_s);
    de_o_.noalias() = model.U.transpose() * d.v_s;
    // Eq. (16)
    d.h_o = kp_.cwiseProduct(e_o_) + kd_.cwiseProduct(de_o_);
    // Eq. (3), Eq. (9)
    d.h_s.noalias() = model.U * d.h_o;
    add_stick_wrench_torques(model, d, d.h_s, tau);
    // docs/model.md §6.1: the self-motion part of q̄ − q, which Uᵀ J_s cannot see
    this->add_null_space_torques(e_, de_, tau);
    return s;
  }

 private:
  StackedMotion<S> kp_, kd_, e_o_, de_o_;
  StackedJointVector e_, de_;
};

}  // namespace

template <class S>
std::unique_ptr<ControllerTpl<S>> make_controller(ControllerType type) {
  switch (type) {
    case ControllerType::kNone: return std::make_unique<NoneController<S>>();
    case ControllerType::kGravity: return std::make_unique<GravityController<S>>();
    case ControllerType::kObjectSpace: return std::make_unique<ObjectSpaceController<S>>();
    case ControllerType::kJointSpace: return std::make_unique<JointSpaceController<S>>();
    case ControllerType::kObjectSpaceTaskSpec:
      return std::make_unique<ObjectSpaceTaskSpecController<S>>();
  }
  throw std::invalid_argument("unknown controller type");
}

template <class S>
std::unique_ptr<ControllerTpl<S>> make_configured_controller(const ControllerSetupTpl<S>& setup,
                                                             const ControllerParams& params) {
  std::unique_ptr<ControllerTpl<S>> c = make_controller<S>(params.type);
  c->configure(setup, params);
  return c;
}

template std::unique_ptr<ControllerTpl<Planar>> make_controller<Planar>(ControllerType);
template std::unique_ptr<ControllerTpl<Spatial>> make_controller<Spatial>(ControllerType);
template std::unique_ptr<ControllerTpl<Planar>> make_configured_controller<Planar>(
    const ControllerSetupTpl<Planar>&, const ControllerParams&);
template std::unique_ptr<ControllerTpl<Spatial>> make_configured_controller<Spatial>(
    const ControllerSetupTpl<Spatial>&, const ControllerParams&);

}  // namespace coop
