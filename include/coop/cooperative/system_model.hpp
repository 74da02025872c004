#pragma once
/// @file
/// N arms holding one object through virtual sticks: the one description of a cooperative
/// system (Section 2 of [Chiacchio et al. 1992]), written once for the plane (S = Planar) and for
/// space (S = Spatial). The plant and the controllers use the same type: "what the plant is" and
/// "what the controllers believe" are two parameter sets of it (docs/design.md), e.g. the
/// paper's object is 0.201 m long in the first and 0.200 m in the second.
///
/// Stacked joint vectors are q = (q_1; …; q_N), arm i's joints starting at joint_offset(i);
/// stacked twists and wrenches are (v_1s; …; v_Ns), S::kDim entries per arm, linear first.
/// Stick i is a fixed transform X_is = X_i · stick_i from arm i's tip (grasp) frame to the
/// object frame as modelled, so that in the nominal grasp every stick-tip frame is the object
/// frame (docs/model.md §4, §4.1).

#include <cstring>
#include <type_traits>
#include <vector>

#include "coop/arm/chain_model.hpp"
#include "coop/cooperative/grasp.hpp"
#include "coop/object/elastic_object.hpp"
#include "coop/object/rigid_object.hpp"
#include "coop/spatial/pose.hpp"

namespace coop {

/// Gravity by default: −9.81 m/s² along y in the plane (the paper's vertical), along z in space.
template <class S>
typename S::Vector default_gravity() {
  typename S::Vector g = S::Vector::Zero();
  g[S::kLinear - 1] = -9.81;
  return g;
}

/// The joints' position limits as hard stops (docs/model.md §2.1): beyond a finite limit, by
/// δ > 0, the joint meets a unilateral Hunt–Crossley spring–damper, τ_stop = ∓max(0, k δ (1 +
/// c δ̇)), which pushes back and never pulls, is zero at contact (no jump in the torque) and
/// only removes energy (its potential ½ k δ² counted). The plant's; the controllers ignore it.
struct JointStops {
  bool enabled = false;
  double stiffness = 1e4;  ///< k [N·m/rad] (revolute) or [N/m] (prismatic)
  double damping = 1.0;    ///< c [s/rad] or [s/m]
};

template <class S>
struct SystemModelTpl {
  std::vector<ChainModel<S>> arms;
  JointStops joint_stops;  ///< the plant's stops at the arms' position limits (off by default)
  typename S::Vector gravity = default_gravity<S>();  ///< [m/s²], world frame
  /// The object: object.type says which (none by default); for kElastic (two arms) `object`
  /// holds its parameters, for kRigid `rigid_object` does.
  ElasticObjectModelTpl<S> object = {ObjectType::kNone, S::Motion::Zero(), 0.0, kPi, std::nullopt};
  /// The rigid object with mass (object.type == ObjectType::kRigid, docs/model.md §3.2).
  RigidObjectModelTpl<S> rigid_object;
  /// stick_i: the object frame in arm i's tip frame (docs/model.md §4). Empty: finalize()
  /// applies the rule of docs/model.md §4 — for the rigid object stick_i = X_OG,i⁻¹ (its grasp
  /// frames); otherwise, for a bar held at its ends, stick_i = (R_i, (L/2, 0…)) with L the
  /// object's length, R_1 = I and R_i a half turn about z for i ≥ 2 (the other hands face
  /// hand 1).
  std::vector<Pose<S>> sticks;

  // --- derived by finalize() ---
  std::vector<int> q_offsets;             ///< arm i's first joint in stacked joint vectors
  std::vector<double> tip_angle_offsets;  ///< planar: θ_0 of each arm [rad]; empty in space
  StackedMotionMatrix<S> U;               ///< U = (W† V), kDim·N square (Eq. (3))
  int nq_total = 0;                       ///< Σ nq_i

  int n_arms() const { return static_cast<int>(arms.size()); }
  /// Total number of joints Σ nq_i. @pre finalize()
  int nq() const { return nq_total; }
  /// Index of arm i's first joint in stacked joint vectors. @pre finalize()
  int joint_offset(int arm) const { return q_offsets[static_cast<std::size_t>(arm)]; }
  /// Whether the object has a state of its own (the rigid object).
  bool object_has_state() const { return object.type == ObjectType::kRigid; }
  /// The plant's state x = (q; q̇; c_O; V_O): joints, joint rates, and for the rigid object its
  /// pose coordinates c_O (kPoseCoordinates<S>) and body twist V_O (kDim), docs/model.md §3.2.
  /// Size of x. @pre finalize()
  int state_size() const {
    return 2 * nq_total + (object_has_state() ? kPoseCoordinates<S> + S::kDim : 0);
  }
  /// Index of c_O in x (= 2 nq); V_O follows at object_state_offset() + kPoseCoordinates<S>.
  int object_state_offset() const { return 2 * nq_total; }

  /// Validates the arms, the object, gravity and the sticks, and computes the derived fields.
  /// @throws std::invalid_argument naming what is inconsistent.
  void finalize();
};

/// The planar system of the paper's case study.
using SystemModel = SystemModelTpl<Planar>;
using SpatialSystemModel = SystemModelTpl<Spatial>;

/// Workspace of the system's algorithms, sized from a finalize()d model. Every field names the
/// function that writes it.
template <class S>
struct SystemDataTpl {
  using MotionColumns = typename ChainData<S>::MotionColumns;
  explicit SystemDataTpl(const SystemModelTpl<S>& model);

  std::vector<ChainData<S>> arms;
  // --- compute_tip_kinematics() ---
  /// Planar: the tip poses (p, φ), φ unwrapped (θ_0 + Σ q, docs/model.md §1), world frame;
  /// empty in space (the tip frames are arms[i].X_W_tip).
  std::vector<Vector3> x_tip;
  // --- compute_contact_wrenches() (elastic object), plant_kinematics() (every object) ---
  ObjectWrenchesTpl<S> wrenches;  ///< the elastic object's contact wrenches and energy
  /// h_i: the wrench hand i exerts on the object, world-aligned at its contact (tip) origin
  std::vector<typename S::Motion> hand_wrenches;
  // --- plant_kinematics(), rigid object only ---
  Pose<S> X_WO;               ///< the object's pose
  typename S::Motion V_O;     ///< its body twist (object frame, at the object origin)
  typename S::Motion F_O;     ///< the total wrench on it, gravity included (same frame)
  double grasp_energy = 0.0;  ///< Σ of the grasp springs' energies [J]
  // --- compute_stick_kinematics() ---
  std::vector<Pose<S>> X_s;        ///< stick-tip frames X_is = X_i stick_i, world
  std::vector<MotionColumns> J_s;  ///< J_is: kDim × nq_i, world-aligned, at the stick tip
  // scratch of the controllers
  StackedMotion<S> v_s, h_s, h_o;
};

using SystemData = SystemDataTpl<Planar>;
using SpatialSystemData = SystemDataTpl<Spatial>;

/// Forward kinematics of every arm (data.arms[i]) and, planar, the tip poses x_i = (p_i, φ_i)
/// (data.x_tip). @param[in] q stacked joints, size model.nq()
/// @note Real-time safe.
template <class S>
void compute_tip_kinematics(const SystemModelTpl<S>& model, SystemDataTpl<S>& data,
                            const Eigen::Ref<const Eigen::VectorXd>& q);

/// Whether arm i's joints are bit for bit the same in q and q_ref (so that its kinematics at
/// q_ref stand for q; -0.0 and 0.0 differ, one NaN equals itself). Both of size model.nq().
template <class S>
bool same_arm_joints(const SystemModelTpl<S>& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& q_ref, int i) noexcept {
  const auto iu = static_cast<std::size_t>(i);
  const int offset = model.q_offsets[iu];
  return std::memcmp(q.data() + offset, q_ref.data() + offset,
                     sizeof(double) * static_cast<std::size_t>(model.arms[iu].nq())) == 0;
}

/// compute_tip_kinematics() of arm i alone (data.arms[i], planar data.x_tip[i]); the other arms'
/// entries are left as they are. @param[in] q stacked joints, size model.nq()
/// @note Real-time safe.
template <class S>
void compute_tip_kinematics(const SystemModelTpl<S>& model, SystemDataTpl<S>& data,
                            const Eigen::Ref<const Eigen::VectorXd>& q, int i);

/// The hands' wrenches on the elastic object at the tip poses of the last
/// compute_tip_kinematics() (data.wrenches, data.hand_wrenches; zero for the other objects: the
/// rigid object's grasp wrenches need its state, plant_kinematics()). @note Real-time safe.
template <class S>
void compute_contact_wrenches(const SystemModelTpl<S>& model, SystemDataTpl<S>& data);

/// compute_tip_kinematics() and the tip Jacobians (data.arms[i].J), then the stick tips
/// X_is = X_i stick_i and their Jacobians, the tip Jacobian referred to the stick tip:
/// J_is = [J_pi + J_ωi × r_i ; J_ωi] column by column, r_i = p_is − p_i (docs/model.md §4).
/// @note Real-time safe.
template <class S>
void compute_stick_kinematics(const SystemModelTpl<S>& model, SystemDataTpl<S>& data,
                              const Eigen::Ref<const Eigen::VectorXd>& q);

/// compute_stick_kinematics() of arm i alone (data.arms[i], X_s[i], J_s[i]).
/// @note Real-time safe.
template <class S>
void compute_stick_kinematics(const SystemModelTpl<S>& model, SystemDataTpl<S>& data,
                              const Eigen::Ref<const Eigen::VectorXd>& q, int i);

/// The stick-tip frame and twist of a tip frame X moving with twist V (world-aligned, at the
/// tip): (X stick, V shifted to the stick tip, v + ω × (R s)). The reference stick tips of the
/// controllers come from the reference tip poses this way.
template <class S>
void stick_tip_motion(const Pose<S>& X, const typename S::Motion& V, const Pose<S>& stick,
                      Pose<S>& X_s, typename S::Motion& V_s);

/// Joint error q̄ − q, the revolute joints' entries wrapped to (−π, π] (q and q + 2π are one
/// pose), the prismatic joints' as they are. @note Real-time safe.
template <class S>
void joint_error(const SystemModelTpl<S>& model, const Eigen::Ref<const Eigen::VectorXd>& q_ref,
                 const Eigen::Ref<const Eigen::VectorXd>& q, StackedJointVector& e);

/// v_s = J_s q̇ stacked (J_s = diag(J_1s, …, J_Ns)). @pre compute_stick_kinematics().
template <class S>
void stick_velocities(const SystemModelTpl<S>& model, const SystemDataTpl<S>& data,
                      const Eigen::Ref<const Eigen::VectorXd>& dq, StackedMotion<S>& v_s);

/// τ += J_sᵀ h_s (Eq. (9) without gravity). @pre compute_stick_kinematics().
template <class S>
void add_stick_wrench_torques(const SystemModelTpl<S>& model, const SystemDataTpl<S>& data,
                              const StackedMotion<S>& h_s, Eigen::Ref<Eigen::VectorXd> tau);

}  // namespace coop
