#pragma once
/// @file
/// Cooperative controllers behind one interface.
///
/// Lifecycle (as ros2_control): configure() validates the parameters, sizes every buffer and may
/// allocate and throw; update() is the real-time path: no allocation, no throw, no parameter
/// lookup. Stacked vectors follow SystemModel: q = (q_1; …; q_N).

#include <memory>
#include <string_view>
#include <vector>

#include "coop/core/status.hpp"
#include "coop/cooperative/system_model.hpp"
#include "coop/planning/kinematic_inversion.hpp"

namespace coop {

enum class ControllerType {
  kNone,                 ///< τ = 0
  kGravity,              ///< τ = g(q)
  kObjectSpace,          ///< scheme 1, Eqs. (6)–(9)
  kJointSpace,           ///< scheme 2, Eq. (15)
  kObjectSpaceTaskSpec,  ///< scheme 3, Eq. (16)
};

std::string_view to_string(ControllerType type);

/// Gains: schemes 1 and 3 take 3N-vectors (diagonals of K_P, K_D on x_o = (x_a, x_r)), scheme 2
/// nq-vectors (joint space); `none` and `gravity` take none.
struct ControllerParams {
  ControllerType type = ControllerType::kGravity;
  Eigen::VectorXd kp;
  Eigen::VectorXd kd;
};

/// Everything a controller knows about the system: the system as the controllers believe it is,
/// the task and how to invert it.
struct ControllerSetup {
  SystemModel model;                ///< arms, modelled object and sticks, gravity
  JointReferenceModel reference;    ///< task reference, elbows, CLIK options
};

class Controller {
 public:
  virtual ~Controller() = default;

  /// Validates `params` against `setup` and allocates all workspaces.
  /// @throws std::invalid_argument naming the wrong parameter.
  virtual void configure(const ControllerSetup& setup, const ControllerParams& params) = 0;

  /// Joint torques at time t for the state (q, q̇).
  /// @param[out] tau size nq
  /// @return kOk, or the status of a failed kinematic inversion (tau then holds g(q)).
  /// @note Real-time safe: no allocation, no throw.
  virtual Status update(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& dq,
                        Eigen::Ref<Eigen::VectorXd> tau) noexcept = 0;

  virtual ControllerType type() const = 0;
};

/// A new, unconfigured controller of the given type.
std::unique_ptr<Controller> make_controller(ControllerType type);

/// make_controller() followed by configure().
std::unique_ptr<Controller> make_configured_controller(const ControllerSetup& setup,
                                                       const ControllerParams& params);

}  // namespace coop
