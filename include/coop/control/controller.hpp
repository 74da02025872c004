#pragma once
/// @file
/// Cooperative controllers behind one interface.
///
/// Lifecycle (as ros2_control): configure() validates the parameters, sizes every buffer and may
/// allocate and throw; update() is the real-time path: no allocation, no throw, no parameter
/// lookup. Stacked vectors follow SystemModel: q = (q_1; …; q_N). Written once for the plane
/// and for space (S = Planar, Spatial); schemes 2 and 3 are planar until the spatial kinematic
/// inversion lands (docs/design.md).

#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "coop/cooperative/system_model.hpp"
#include "coop/core/status.hpp"
#include "coop/planning/joint_reference.hpp"
#include "coop/planning/kinematic_inversion.hpp"
#include "coop/planning/object_task.hpp"

namespace coop {

enum class ControllerType {
  kNone,                 ///< τ = 0
  kGravity,              ///< τ = g(q)
  kObjectSpace,          ///< scheme 1, Eqs. (6)–(9)
  kJointSpace,           ///< scheme 2, Eq. (15)
  kObjectSpaceTaskSpec,  ///< scheme 3, Eq. (16)
};

std::string_view to_string(ControllerType type);

/// Whether a scheme takes the null-space term of ControllerParams (docs/model.md §6.1): schemes
/// 1 and 3, whose task-space action leaves a redundant arm's self-motion free.
bool accepts_null_space(ControllerType type);

/// Gains: schemes 1 and 3 take (kDim·N)-vectors (diagonals of K_P, K_D on the object-space
/// error and twist: 3N planar, 6N spatial), scheme 2 nq-vectors (joint space); `none` and
/// `gravity` take none.
struct ControllerParams {
  ControllerType type = ControllerType::kGravity;
  Eigen::VectorXd kp;
  Eigen::VectorXd kd;
  /// Schemes 1 and 3 on redundant arms (nq_i > kDim), docs/model.md §6.1: the null-space term
  /// τ_i += N_iᵀ τ_0,i, N_iᵀ = I − J_isᵀ (J_is J_isᵀ)⁻¹ J_is, which holds and damps the
  /// self-motion without a wrench at the stick tip. Scheme 1: τ_0 = k_n (q_n − q) − d_n q̇ with
  /// the posture q_n the setup's inversion.seeds; scheme 3: τ_0 = k_n (q̄ − q) + d_n (q̄̇ − q̇).
  /// 0 (off) by default; arms without redundancy never get it; scheme 2 refuses it.
  double null_space_kp = 0.0;  ///< k_n [N·m/rad]
  double null_space_kd = 0.0;  ///< d_n [N·m·s/rad]
  /// Every scheme, docs/model.md §6.2: τ += J_sᵀ U (−w_a; 0), the modelled object's weight
  /// w_a = (m g, (R_a c) × m g) at the absolute frame carried by the arms as U shares it. Needs
  /// a rigid object (mass) in the controllers' model; off by default (the paper has none).
  bool weight_feedforward = false;
};

/// Everything a controller knows about the system: the system as the controllers believe it is,
/// the task and how to invert it.
template <class S>
struct ControllerSetupTpl {
  SystemModelTpl<S> model;  ///< arms, modelled object and sticks, gravity
  /// The task in object space (docs/model.md §5.2). Planar two-arm systems may leave it empty
  /// and give the paper's task of Eqs. (10)–(14) in `reference.task` instead; configure() then
  /// converts it (object_task_from()).
  std::optional<ObjectTask<S>> task;
  /// Planar two arms without `task`: the task of Eqs. (10)–(14), elbows and CLIK options, the
  /// joint reference of schemes 2 and 3 (docs/model.md §5).
  JointReferenceModel reference;
  /// With `task`: the per-arm inverse kinematics of schemes 2 and 3 (seed postures, solver,
  /// null-space objective, joint limits; docs/model.md §5.4).
  ObjectJointReferenceModel<S> inversion;
};

using ControllerSetup = ControllerSetupTpl<Planar>;
using SpatialControllerSetup = ControllerSetupTpl<Spatial>;

template <class S>
class ControllerTpl {
 public:
  virtual ~ControllerTpl() = default;

  /// Validates `params` against `setup` and allocates all workspaces.
  /// @throws std::invalid_argument naming the wrong parameter.
  virtual void configure(const ControllerSetupTpl<S>& setup, const ControllerParams& params) = 0;

  /// Joint torques at time t for the state (q, q̇).
  /// @param[out] tau size nq
  /// @return kOk, or the status of a failed kinematic inversion (tau then holds g(q)).
  /// @note Real-time safe: no allocation, no throw.
  virtual Status update(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& dq,
                        Eigen::Ref<Eigen::VectorXd> tau) noexcept = 0;

  virtual ControllerType type() const = 0;

  /// q̄, the joint reference of the last update(), for a scheme that tracks one (schemes 2 and
  /// 3), else null: what the object-space recording's qbar_<arm>_<k> columns hold. Valid while
  /// the controller lives.
  virtual const StackedJointVector* last_joint_reference() const noexcept { return nullptr; }

  /// Whether update() reads the wrist wrenches: the simulator then calls sense() before every
  /// update(), at the same state. The built-in schemes do not (false).
  virtual bool senses_wrenches() const noexcept { return false; }
  /// The wrist force/torque sensors at the state of the next update(): h_i, the wrench hand i
  /// exerts on the object, world-aligned at its tip (the hand frame's origin), force first
  /// (SystemDataTpl::hand_wrenches; the columns h_<arm>_… of docs/output.md).
  /// @note Real-time safe: no allocation, no throw.
  virtual void sense(const std::vector<typename S::Motion>& hand_wrenches) noexcept {
    static_cast<void>(hand_wrenches);
  }
};

using Controller = ControllerTpl<Planar>;
using SpatialController = ControllerTpl<Spatial>;

/// A new, unconfigured controller of the given type (planar by default).
template <class S = Planar>
std::unique_ptr<ControllerTpl<S>> make_controller(ControllerType type);

/// make_controller() followed by configure().
template <class S>
std::unique_ptr<ControllerTpl<S>> make_configured_controller(const ControllerSetupTpl<S>& setup,
                                                             const ControllerParams& params);

}  // namespace coop
