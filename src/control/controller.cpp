#include "coop/control/controller.hpp"

#include <optional>
#include <stdexcept>
#include <string>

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

// Common part of every controller: the modelled system, its workspace and gravity compensation.
class ControllerBase : public Controller {
 public:
  explicit ControllerBase(ControllerType type) : type_(type) {}

  void configure(const ControllerSetup& setup, const ControllerParams& params) override {
    if (params.type != type_) throw std::invalid_argument("controller type mismatch");
    setup_ = setup;
    setup_.model.finalize();
    data_.emplace(setup_.model);
    configure_gains(params);
  }

  Status update(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                const Eigen::Ref<const Eigen::VectorXd>& dq,
                Eigen::Ref<Eigen::VectorXd> tau) noexcept final {
    const SystemModel& model = setup_.model;
    // Kinematics, stick tips and their Jacobians at q, shared by g(q) and the schemes.
    compute_stick_kinematics(model, *data_, q);
    // g(q), exact arm model (docs/model.md §6)
    for (int i = 0; i < model.n_arms(); ++i) {
      const auto iu = static_cast<std::size_t>(i);
      tau.segment(model.q_offsets[iu], model.arms[iu].nq()) =
          compute_gravity(model.arms[iu], data_->arms[iu], model.gravity);
    }
    return add_control(t, q, dq, tau);
  }

  ControllerType type() const final { return type_; }

 protected:
  virtual void configure_gains(const ControllerParams& params) = 0;
  /// Adds the control action to tau, which holds g(q); data_ holds the stick kinematics at q.
  virtual Status add_control(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                             const Eigen::Ref<const Eigen::VectorXd>& dq,
                             Eigen::Ref<Eigen::VectorXd> tau) noexcept = 0;

  ControllerType type_;
  ControllerSetup setup_;
  std::optional<SystemData> data_;
};

class NoneController final : public ControllerBase {
 public:
  NoneController() : ControllerBase(ControllerType::kNone) {}

 protected:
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

class GravityController final : public ControllerBase {
 public:
  GravityController() : ControllerBase(ControllerType::kGravity) {}

 protected:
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
class ObjectSpaceController final : public ControllerBase {
 public:
  ObjectSpaceController() : ControllerBase(ControllerType::kObjectSpace) {}

 protected:
  void configure_gains(const ControllerParams& p) override {
    const Eigen::Index m = 3 * setup_.model.n_arms();
    check_gains(p.kp, m, "kp", type_);
    check_gains(p.kd, m, "kd", type_);
    if (setup_.model.n_arms() != 2) {
      throw std::invalid_argument("object_space: the task reference needs two arms");
    }
    kp_ = p.kp;
    kd_ = p.kd;
    X_s_ref_.assign(2, Pose<Planar>::identity());
    v_s_ref_.setZero(m);
    e_o_.setZero(m);
  }

  Status add_control(double t, const Eigen::Ref<const Eigen::VectorXd>& /*q*/,
                     const Eigen::Ref<const Eigen::VectorXd>& dq,
                     Eigen::Ref<Eigen::VectorXd> tau) noexcept override {
    const SystemModel& model = setup_.model;
    SystemData& d = *data_;
    // x̄_o, ẋ̄_o: the reference tip poses of the task (Eqs. (10)–(14) inverted), carried to the
    // stick tips (docs/model.md §6).
    TaskVector x_task;
    TaskVector dx_task;
    evaluate_task_reference(setup_.reference.task, t, x_task, dx_task);
    Vector3 x_tip[2];
    Vector3 dx_tip[2];
    tip_poses_from_task(x_task, dx_task, x_tip[0], dx_tip[0], x_tip[1], dx_tip[1]);
    for (int i = 0; i < 2; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      // X̄_is = X̄_i stick_i, v̄_is = v̄_i + ω̄_i × (p̄_is − p̄_i)
      Planar::Motion v_s_ref;
      stick_tip_motion<Planar>(planar_pose(x_tip[i].x(), x_tip[i].y(), x_tip[i].z()), dx_tip[i],
                               model.sticks[iu], X_s_ref_[iu], v_s_ref);
      v_s_ref_.segment<3>(3 * i) = v_s_ref;
    }
    // x̄_o − x_o: absolute and relative pose errors (Eqs. (6), (7), docs/model.md §4.1);
    // ẋ̄_o = Uᵀ ẋ̄_s
    object_pose_error<Planar>(X_s_ref_, d.X_s, e_o_);
    const StackedTaskVector dx_o_ref = model.U.transpose() * v_s_ref_;
    // ẋ_o = Uᵀ J_s q̇ (Eq. (4))
    stick_velocities(model, d, dq, d.v_s);
    const StackedTaskVector dx_o = model.U.transpose() * d.v_s;
    // Eq. (8): h_o = K_P(x̄_o − x_o) + K_D(ẋ̄_o − ẋ_o)
    d.h_o = kp_.cwiseProduct(e_o_) + kd_.cwiseProduct(dx_o_ref - dx_o);
    // Eq. (3): h_s = U h_o ; Eq. (9): τ = J_sᵀ h_s + g(q)
    d.h_s.noalias() = model.U * d.h_o;
    add_stick_wrench_torques(model, d, d.h_s, tau);
    return Status::kOk;
  }

 private:
  std::vector<Pose<Planar>> X_s_ref_;
  StackedTaskVector v_s_ref_, e_o_;
  StackedTaskVector kp_, kd_;
};

// Joint references from the kinematic inversion, shared by schemes 2 and 3.
class JointReferenceController : public ControllerBase {
 public:
  using ControllerBase::ControllerBase;

 protected:
  void configure_reference() {
    if (setup_.model.n_arms() != 2) {
      throw std::invalid_argument(std::string(to_string(type_)) +
                                  ": the task reference needs two arms");
    }
    if (setup_.reference.elbows.size() != 2) {
      throw std::invalid_argument(std::string(to_string(type_)) + ": one elbow per arm needed");
    }
    reference_.emplace(setup_.model);
  }
  std::optional<JointReferenceData> reference_;
};

// Scheme 2, Eq. (15): τ = K_P(q̄ − q) + K_D(q̄̇ − q̇) + g(q).
class JointSpaceController final : public JointReferenceController {
 public:
  JointSpaceController() : JointReferenceController(ControllerType::kJointSpace) {}

 protected:
  void configure_gains(const ControllerParams& p) override {
    configure_reference();
    check_gains(p.kp, setup_.model.nq(), "kp", type_);
    check_gains(p.kd, setup_.model.nq(), "kd", type_);
    kp_ = p.kp;
    kd_ = p.kd;
  }

  Status add_control(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& dq,
                     Eigen::Ref<Eigen::VectorXd> tau) noexcept override {
    JointReferenceData& r = *reference_;
    const Status s = compute_joint_reference(setup_.model, setup_.reference, r, t);
    if (!ok(s)) return s;
    // Eq. (15), with q̄ − q wrapped per joint (q and q + 2π are one pose)
    joint_error(setup_.model, r.q_bar, q, e_);
    tau += kp_.cwiseProduct(e_) + kd_.cwiseProduct(r.dq_bar - dq);
    return s;
  }

 private:
  StackedJointVector kp_, kd_;
  StackedJointVector e_;
};

// Scheme 3, Eq. (16): h_o = K_P Uᵀ J_s(q)(q̄ − q) + K_D Uᵀ J_s(q)(q̄̇ − q̇), h_s = U h_o,
// τ = J_sᵀ h_s + g(q).
class ObjectSpaceTaskSpecController final : public JointReferenceController {
 public:
  ObjectSpaceTaskSpecController() : JointReferenceController(ControllerType::kObjectSpaceTaskSpec) {}

 protected:
  void configure_gains(const ControllerParams& p) override {
    configure_reference();
    const Eigen::Index m = 3 * setup_.model.n_arms();
    check_gains(p.kp, m, "kp", type_);
    check_gains(p.kd, m, "kd", type_);
    kp_ = p.kp;
    kd_ = p.kd;
  }

  Status add_control(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& dq,
                     Eigen::Ref<Eigen::VectorXd> tau) noexcept override {
    const SystemModel& model = setup_.model;
    SystemData& d = *data_;
    JointReferenceData& r = *reference_;
    const Status s = compute_joint_reference(model, setup_.reference, r, t);
    if (!ok(s)) return s;
    // Uᵀ J_s (q̄ − q) and Uᵀ J_s (q̄̇ − q̇), q̄ − q wrapped per joint
    StackedJointVector e;
    joint_error(setup_.model, r.q_bar, q, e);
    const StackedJointVector de = r.dq_bar - dq;
    stick_velocities(model, d, e, d.v_s);
    const StackedTaskVector e_o = model.U.transpose() * d.v_s;
    stick_velocities(model, d, de, d.v_s);
    const StackedTaskVector de_o = model.U.transpose() * d.v_s;
    // Eq. (16)
    d.h_o = kp_.cwiseProduct(e_o) + kd_.cwiseProduct(de_o);
    // Eq. (3), Eq. (9)
    d.h_s.noalias() = model.U * d.h_o;
    add_stick_wrench_torques(model, d, d.h_s, tau);
    return s;
  }

 private:
  StackedTaskVector kp_, kd_;
};

}  // namespace

std::unique_ptr<Controller> make_controller(ControllerType type) {
  switch (type) {
    case ControllerType::kNone: return std::make_unique<NoneController>();
    case ControllerType::kGravity: return std::make_unique<GravityController>();
    case ControllerType::kObjectSpace: return std::make_unique<ObjectSpaceController>();
    case ControllerType::kJointSpace: return std::make_unique<JointSpaceController>();
    case ControllerType::kObjectSpaceTaskSpec:
      return std::make_unique<ObjectSpaceTaskSpecController>();
  }
  throw std::invalid_argument("unknown controller type");
}

std::unique_ptr<Controller> make_configured_controller(const ControllerSetup& setup,
                                                       const ControllerParams& params) {
  std::unique_ptr<Controller> c = make_controller(params.type);
  c->configure(setup, params);
  return c;
}

}  // namespace coop
