#pragma once
// Spatial cooperative systems for tests: two Panda arms from robots/ facing each other across a
// table, holding an object frame between their hands (not a scenario shipped with coop).

#include <string>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/arm/urdf.hpp"
#include "coop/control/controller.hpp"

namespace coop::test {

inline std::string robots_dir() { return std::string(COOP_SOURCE_DIR) + "/robots/"; }

// A Panda configuration with the hand in front of the base, pointing down and forward.
inline JointVector panda_posture() {
  JointVector q(7);
  q << 0.1, 0.3, -0.1, -2.0, 0.05, 2.3, 0.7;
  return q;
}

// Two Pandas, bases 1 m apart along y, the second turned by π about z. The sticks put the
// object frame X_o (midway between the hands at the nominal posture, tilted) at both stick tips,
// so at q_nominal the grasp is nominal: every stick-tip frame is X_o.
struct TwoPandas {
  SpatialSystemModel model;
  Eigen::VectorXd q_nominal;
  Pose<Spatial> X_o;
};

inline TwoPandas two_pandas() {
  TwoPandas out;
  UrdfOptions a;
  a.tip = "panda_link8";
  UrdfOptions b = a;
  b.placement = pose_from_xyz_rpy({0.0, 1.0, 0.0}, {0.0, 0.0, kPi});
  out.model.arms = {load_urdf(robots_dir() + "panda.urdf", a),
                    load_urdf(robots_dir() + "panda.urdf", b)};
  out.model.gravity = Spatial::Vector(0.0, 0.0, -9.81);
  out.q_nominal.resize(14);
  out.q_nominal << panda_posture(), panda_posture();
  Pose<Spatial> tips[2];
  for (int i = 0; i < 2; ++i) {
    ChainData<Spatial> d(out.model.arms[static_cast<std::size_t>(i)]);
    forward_kinematics(out.model.arms[static_cast<std::size_t>(i)], d,
                       out.q_nominal.segment(7 * i, 7));
    tips[i] = d.X_W_tip;
  }
  out.X_o = pose_from_xyz_rpy(0.5 * (tips[0].p + tips[1].p), {0.2, -0.1, 0.3});
  out.model.sticks = {tips[0].inverse() * out.X_o, tips[1].inverse() * out.X_o};
  out.model.finalize();
  return out;
}

// The two Pandas as a plant without joint friction, holding a 6-D elastic object (stiffness
// `k_linear` on each axis, `k_angular` about each) whose rest shape is their tip frames at the
// nominal posture: at q_nominal it is undeformed.
inline SpatialSystemModel passive_pandas_holding_elastic_object(double k_linear, double k_angular) {
  const TwoPandas p = two_pandas();
  SpatialSystemModel m = p.model;
  for (ChainModel<Spatial>& arm : m.arms) {
    for (ChainJoint<Spatial>& j : arm.joints) j.damping = j.friction = 0.0;
  }
  SpatialSystemData d(m);
  compute_tip_kinematics(m, d, p.q_nominal);
  m.object.type = ObjectType::kElastic;
  m.object.stiffness << Spatial::Vector::Constant(k_linear), Spatial::Vector::Constant(k_angular);
  m.object.length = (d.arms[1].X_W_tip.p - d.arms[0].X_W_tip.p).norm();
  m.object.rest = d.arms[0].X_W_tip.inverse() * d.arms[1].X_W_tip;
  m.finalize();
  return m;
}

// A solid box of mass m and edges a, b, c (along the object frame's x, y, z), centre of mass at
// the object origin: I = m/12 diag(b² + c², a² + c², a² + b²).
inline Inertia<Spatial> box_inertia(double m, double a, double b, double c) {
  Inertia<Spatial> I;
  I.mass = m;
  I.I_c = (m / 12.0 * Eigen::Vector3d(b * b + c * c, a * a + c * c, a * a + b * b)).asDiagonal();
  return I;
}

// The two Pandas as a plant without joint friction, holding a 3 kg box (0.3 × 0.2 × 0.1 m, its
// centre of mass 2 cm off the object origin) at X_o through grasp springs (stiffness `k_linear`,
// `k_angular` on each axis, damping `d_linear`, `d_angular`) that are at rest at q_nominal.
struct PandasHoldingBox {
  SpatialSystemModel model;
  Eigen::VectorXd q_nominal;
  Pose<Spatial> X_o;
};

inline PandasHoldingBox passive_pandas_holding_rigid_box(double k_linear, double k_angular,
                                                         double d_linear = 0.0,
                                                         double d_angular = 0.0) {
  const TwoPandas p = two_pandas();
  PandasHoldingBox out{p.model, p.q_nominal, p.X_o};
  SpatialSystemModel& m = out.model;
  for (ChainModel<Spatial>& arm : m.arms) {
    for (ChainJoint<Spatial>& j : arm.joints) j.damping = j.friction = 0.0;
  }
  SpatialSystemData d(m);
  compute_tip_kinematics(m, d, p.q_nominal);
  m.object.type = ObjectType::kRigid;
  m.rigid_object.inertia = box_inertia(3.0, 0.3, 0.2, 0.1);
  m.rigid_object.inertia.com = Spatial::Vector(0.02, -0.01, 0.015);
  m.rigid_object.grasps = {p.X_o.inverse() * d.arms[0].X_W_tip,
                           p.X_o.inverse() * d.arms[1].X_W_tip};
  m.rigid_object.grasp_stiffness << Spatial::Vector::Constant(k_linear),
      Spatial::Vector::Constant(k_angular);
  m.rigid_object.grasp_damping << Spatial::Vector::Constant(d_linear),
      Spatial::Vector::Constant(d_angular);
  m.sticks.clear();
  m.finalize();
  return out;
}

// x(0) with the Pandas at q_nominal and the box at X_o, all at rest.
inline Eigen::VectorXd box_at_rest(const PandasHoldingBox& p) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(p.model.state_size());
  x.head(p.model.nq()) = p.q_nominal;
  pose_to_coordinates(p.X_o, x.segment(p.model.object_state_offset(), 7));
  return x;
}

// The controllers' view of the Pandas holding the box: the same model, the task to hold X_o (no
// waypoints), the inversion seeded at the nominal posture.
inline SpatialControllerSetup holding_setup(const PandasHoldingBox& p) {
  SpatialControllerSetup s;
  s.model = p.model;
  s.task = ObjectTask<Spatial>{};
  s.task->trajectory.start = p.X_o;
  s.inversion.seeds = {panda_posture(), panda_posture()};
  return s;
}

// The object task: from X_o, 0.1 m up and forward while turning 0.4 rad about a tilted axis in
// 2 s, then held.
inline ObjectTask<Spatial> two_pandas_task(const Pose<Spatial>& X_o) {
  ObjectTask<Spatial> task;
  task.trajectory.start = X_o;
  Pose<Spatial> goal = X_o;
  goal.p += Spatial::Vector(0.05, 0.0, 0.1);
  goal.R = Spatial::rotation_exp(Spatial::Angular(0.1, 0.3, 0.2).normalized() * 0.4) * X_o.R;
  task.trajectory.waypoints = {{goal, 2.0}};
  return task;
}

inline SpatialControllerSetup two_pandas_setup() {
  const TwoPandas p = two_pandas();
  SpatialControllerSetup s;
  s.model = p.model;
  s.task = two_pandas_task(p.X_o);
  s.inversion.seeds = {panda_posture(), panda_posture()};
  return s;
}

// Scheme 1 gains for two spatial arms, 6N = 12 entries: (f, n) of the absolute pose, then the
// relative one.
inline ControllerParams spatial_object_space_params() {
  ControllerParams p;
  p.type = ControllerType::kObjectSpace;
  p.kp.resize(12);
  p.kd.resize(12);
  p.kp << 3000, 3000, 3000, 300, 300, 300, 800, 800, 800, 80, 80, 80;
  p.kd << 400, 400, 400, 40, 40, 40, 100, 100, 100, 10, 10, 10;
  return p;
}

// Scheme 2 gains for two Pandas (14 joints) and scheme 3 gains (12 object-space entries).
inline ControllerParams spatial_joint_space_params() {
  ControllerParams p;
  p.type = ControllerType::kJointSpace;
  p.kp = Eigen::VectorXd::Constant(14, 400.0);
  p.kd = Eigen::VectorXd::Constant(14, 40.0);
  return p;
}
inline ControllerParams spatial_task_spec_params() {
  ControllerParams p = spatial_object_space_params();
  p.type = ControllerType::kObjectSpaceTaskSpec;
  return p;
}

}  // namespace coop::test
