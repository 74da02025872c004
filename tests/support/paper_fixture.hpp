#pragma once
// The paper's case study built directly in C++ from docs/model.md,
// independently of scenarios/paper.yaml (so tests can check the loader against it).

#include <vector>

#include "coop/arm/arm_model.hpp"
#include "coop/control/controller.hpp"
#include "coop/sim/plant.hpp"
#include "coop/sim/simulator.hpp"

namespace coop::test {

// docs/model.md §2 link table.
inline std::vector<Link> paper_links() {
  return {{0.4, 0.2, 15.0, 0.228, 1.5}, {0.3, 0.15, 10.0, 0.080, 1.5}, {0.2, 0.1, 5.0, 0.019, 1.5}};
}

inline ArmModel paper_arm(int i) {
  ArmModel arm;
  arm.name = i == 0 ? "arm1" : "arm2";
  arm.base = i == 0 ? Vector3(0.0, 0.0, 0.0) : Vector3(0.6, 0.0, 0.0);
  arm.links = paper_links();
  return arm;
}

// A redundant 4R arm (not in the paper) for tests of general chains.
inline ArmModel four_link_arm(const Vector3& base) {
  ArmModel arm;
  arm.name = "four";
  arm.base = base;
  arm.links = {{0.3, 0.15, 3.0, 0.05, 0.1},
               {0.25, 0.1, 2.0, 0.03, 0.1},
               {0.2, 0.1, 1.5, 0.02, 0.1},
               {0.15, 0.05, 1.0, 0.01, 0.1}};
  return arm;
}

// The paper's system (docs/model.md §2–§4) with an object of rest length `length`; sticks
// (length/2, 0).
inline SystemModel paper_system(double length) {
  SystemModel p;
  p.arms = {to_chain(paper_arm(0)), to_chain(paper_arm(1))};
  p.object.type = ObjectType::kElastic;
  p.object.stiffness = Vector3(1e5, 1e5, 1e5);
  p.object.length = length;
  p.gravity = Vector2(0.0, -9.81);
  p.finalize();
  return p;
}

// The system as it is: the object 0.201 m long.
inline SystemModel paper_plant() { return paper_system(0.201); }

inline TaskReference paper_task() {
  TaskReference t;
  t.absolute_position = {Vector2(0.3, 0.5), Vector2(0.2, 0.4), 2.0};
  t.absolute_orientation = 0.0;
  t.relative_distance = 0.2;
  t.grasp_angles = Vector2::Zero();
  return t;
}

// The system as the controllers believe it: the object model_length long.
inline SystemModel paper_cooperative_model(double model_length = 0.200) {
  return paper_system(model_length);
}

inline ControllerSetup paper_controller_setup() {
  ControllerSetup s;
  s.model = paper_cooperative_model();
  s.reference.task = paper_task();
  s.reference.elbows = {Elbow::kNegative, Elbow::kPositive};
  return s;
}

inline Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

// docs/model.md §6 gains.
inline ControllerParams paper_params(ControllerType type) {
  ControllerParams p;
  p.type = type;
  switch (type) {
    case ControllerType::kObjectSpace:
      p.kp = vec({20000, 20000, 2000, 0, 0, 0});
      p.kd = vec({15000, 15000, 1500, 5000, 5000, 1250});
      break;
    case ControllerType::kJointSpace:
      p.kp = Eigen::VectorXd::Constant(6, 25000);
      p.kd = Eigen::VectorXd::Constant(6, 500);
      break;
    case ControllerType::kObjectSpaceTaskSpec:
      p.kp = vec({360000, 360000, 36000, 0, 0, 0});
      p.kd = vec({5000, 5000, 500, 2500, 2500, 625});
      break;
    default: break;
  }
  return p;
}

inline SimulationSetup paper_setup() {
  SimulationSetup s;
  s.plant = paper_plant();
  s.controller = paper_controller_setup();
  s.options.duration = 4.0;
  s.options.output_step = 1e-3;
  return s;
}

// q̄(0) of docs/model.md §5.
inline Eigen::VectorXd paper_q0() {
  constexpr double a = 0.64350110879328438680;  // atan2(3, 4)
  return vec({kPi / 2 + a, -kPi / 2, -a, kPi / 2 - a, kPi / 2, a});
}

}  // namespace coop::test
