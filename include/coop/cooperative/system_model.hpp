#pragma once
/// @file
/// N arms holding one object through virtual sticks: the one description of a cooperative
/// system (Section 2 of [Chiacchio et al. 1992]). The plant and the controllers use the same
/// type: "what the plant is" and "what the controllers believe" are two parameter sets of it
/// (docs/design.md), e.g. the paper's object is 0.201 m long in the first and 0.200 m in the
/// second.
///
/// Stacked joint vectors are q = (q_1; …; q_N), arm i's joints starting at joint_offset(i);
/// stacked task vectors are (x_1s; …; x_Ns). Planar tip and stick poses are x = (p_x, p_y, φ)
/// with φ unwrapped: φ = θ_0 + Σ_k q_k over the revolute joints (docs/model.md §1), θ_0 the
/// constant angle of the base, the joint placements and the tip.

#include <vector>

#include "coop/arm/chain_model.hpp"
#include "coop/object/elastic_object.hpp"

namespace coop {

struct SystemModel {
  std::vector<ChainModel<Planar>> arms;
  Vector2 gravity = Vector2(0.0, -9.81);  ///< [m/s²], world frame
  /// The object (the elastic object needs two arms); none by default.
  ElasticObjectModel object = {ObjectType::kNone};
  /// s_i: stick from contact i to the object centre, in hand frame i [m] (docs/model.md §4).
  /// Empty: finalize() applies the rule of docs/model.md §4, s_i = (L/2, 0) with L the object's
  /// length.
  std::vector<Vector2> sticks;

  // --- derived by finalize() ---
  std::vector<int> q_offsets;           ///< arm i's first joint in stacked joint vectors
  std::vector<double> tip_angle_offsets;  ///< θ_0 of each arm [rad]
  StackedTaskMatrix U;                  ///< U = (W† V), 3N × 3N (Eq. (3))
  int nq_total = 0;                     ///< Σ nq_i

  int n_arms() const { return static_cast<int>(arms.size()); }
  /// Total number of joints Σ nq_i. @pre finalize()
  int nq() const { return nq_total; }
  /// Index of arm i's first joint in stacked joint vectors. @pre finalize()
  int joint_offset(int arm) const { return q_offsets[static_cast<std::size_t>(arm)]; }

  /// Validates the arms, the object, gravity and the sticks, and computes the derived fields.
  /// @throws std::invalid_argument naming what is inconsistent.
  void finalize();
};

/// Workspace of the system's algorithms, sized from a finalize()d model. Every field names the
/// function that writes it.
struct SystemData {
  explicit SystemData(const SystemModel& model);

  std::vector<ChainData<Planar>> arms;
  // --- compute_tip_kinematics() ---
  std::vector<Vector3> x_tip;  ///< tip poses (p, φ), world frame
  // --- compute_contact_wrenches() ---
  ObjectWrenches wrenches;     ///< the hands' wrenches on the object and its energy
  // --- compute_stick_kinematics() ---
  StackedTaskVector x_s;            ///< (x_1s; …; x_Ns), world frame
  std::vector<PlanarJacobian> J_s;  ///< J_is, 3 × nq_i each
  // --- compute_object_variables() ---
  StackedTaskVector x_o;            ///< (x_a; x_r)
  // scratch of the controllers
  StackedTaskVector v_s, h_s, h_o;
};

/// Forward kinematics of every arm (data.arms[i]) and its tip pose x_i = (p_i, φ_i)
/// (data.x_tip). @param[in] q stacked joints, size model.nq()
/// @note Real-time safe.
void compute_tip_kinematics(const SystemModel& model, SystemData& data,
                            const Eigen::Ref<const Eigen::VectorXd>& q);

/// The hands' wrenches on the object at the tip poses of the last compute_tip_kinematics()
/// (data.wrenches; zero without an elastic object). @note Real-time safe.
void compute_contact_wrenches(const SystemModel& model, SystemData& data);

/// compute_tip_kinematics() and the tip Jacobians (data.arms[i].J), then the stick tips x_is = (p_i + R(φ_i) s_i, φ_i) and their
/// Jacobians J_is = [J_pi + R'(φ_i) s_i J_φi ; J_φi] (docs/model.md §4).
/// @note Real-time safe.
void compute_stick_kinematics(const SystemModel& model, SystemData& data,
                              const Eigen::Ref<const Eigen::VectorXd>& q);

/// Absolute and relative object-space variables from the stick tips (Eqs. (6), (7), N arms):
///   x_a = (1/N) Σ x_is,   x_r,k = x_{k+1,s} − x_{1,s}   (k = 1 … N−1)
/// @pre compute_stick_kinematics() was called. @return data.x_o
const StackedTaskVector& compute_object_variables(const SystemModel& model, SystemData& data);

/// Object-space error x̄_o − x_o = Uᵀ (x̄_s ⊖ x_s) (Eqs. (6), (7) are linear in the stick tips):
/// x̄_s ⊖ x_s is the stacked stick-tip pose difference, positions subtracted and each measured
/// angle taken as its 2π-equivalent nearest the reference, so that hand angles differing by 2π
/// give the same error (docs/model.md §10).
/// @param[in] x_s_ref, x_s stacked stick-tip poses, size 3N
/// @param[out] e_o size 3N
/// @note Real-time safe.
void object_error(const SystemModel& model, const StackedTaskVector& x_s_ref,
                  const StackedTaskVector& x_s, StackedTaskVector& e_o);

/// Joint error q̄ − q, the revolute joints' entries wrapped to (−π, π] (q and q + 2π are one
/// pose), the prismatic joints' as they are. @note Real-time safe.
void joint_error(const SystemModel& model, const Eigen::Ref<const Eigen::VectorXd>& q_ref,
                 const Eigen::Ref<const Eigen::VectorXd>& q, StackedJointVector& e);

/// v_s = J_s q̇ stacked (J_s = diag(J_1s, …, J_Ns)). @pre compute_stick_kinematics().
void stick_velocities(const SystemModel& model, const SystemData& data,
                      const Eigen::Ref<const Eigen::VectorXd>& dq, StackedTaskVector& v_s);

/// τ += J_sᵀ h_s (Eq. (9) without gravity). @pre compute_stick_kinematics().
void add_stick_wrench_torques(const SystemModel& model, const SystemData& data,
                              const StackedTaskVector& h_s, Eigen::Ref<Eigen::VectorXd> tau);

}  // namespace coop
