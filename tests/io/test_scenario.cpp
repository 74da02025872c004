// Scenario files: loading paper.yaml, every rejection class, --set overrides.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/io/results.hpp"
#include "coop/io/scenario.hpp"
#include "coop/sim/simulator.hpp"
#include "planar_arm/arm_data.hpp"

namespace coop {
namespace {

// Link k of a scenario arm, read back through the reference link description.
Link link_of(const ChainModel<Planar>& arm, std::size_t k) { return to_arm_model(arm).links[k]; }

const std::string kSourceDir = COOP_SOURCE_DIR;
const std::string kPaperPath = kSourceDir + "/scenarios/paper.yaml";

// A valid scenario (the paper's), block style so that every value has its own line.
const std::string kBase = R"(# test scenario
gravity: [0.0, -9.81]
arms:
  - name: arm1
    base: [0.0, 0.0, 0.0]
    elbow: negative
    links:
      - {length: 0.4, com: 0.2, mass: 15, inertia: 0.228, damping: 1.5}
      - {length: 0.3, com: 0.15, mass: 10, inertia: 0.080, damping: 1.5}
      - {length: 0.2, com: 0.1, mass: 5, inertia: 0.019, damping: 1.5}
  - name: arm2
    base: [0.6, 0.0, 0.0]
    elbow: positive
    links:
      - {length: 0.4, com: 0.2, mass: 15, inertia: 0.228, damping: 1.5}
      - {length: 0.3, com: 0.15, mass: 10, inertia: 0.080, damping: 1.5}
      - {length: 0.2, com: 0.1, mass: 5, inertia: 0.019, damping: 1.5}
object:
  type: elastic
  stiffness: [1.0e5, 1.0e5, 1.0e5]
  length: 0.201
  model_length: 0.200
task:
  absolute_position:
    start: [0.3, 0.5]
    goal: [0.2, 0.4]
    duration: 2.0
  absolute_orientation: 0.0
  relative_distance: 0.2
  grasp_angles: [0.0, 0.0]
  inversion: closed_form
simulation:
  duration: 4.0
  integrator: adaptive
  step: 1.0e-5
  tolerance: 1.0e-8
  output_step: 0.001
  control_period: 0.0
runs:
  object_space:
    controller: object_space
    kp: [20000, 20000, 2000, 0, 0, 0]
    kd: [15000, 15000, 1500, 5000, 5000, 1250]
  joint_space:
    controller: joint_space
    kp: [25000, 25000, 25000, 25000, 25000, 25000]
    kd: [500, 500, 500, 500, 500, 500]
  gravity_only:
    controller: gravity
)";

struct Pos {
  int line = 0;
  int column = 0;
};

// 1-based position of the first `needle` in `text`, plus `offset` characters.
Pos locate(const std::string& text, const std::string& needle, int offset = 0) {
  const auto at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << "'" << needle << "' not in the text";
  if (at == std::string::npos) return {};
  Pos p;
  p.line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
  const auto line_start = text.rfind('\n', at);
  p.column = 1 + static_cast<int>(at - (line_start == std::string::npos ? 0 : line_start + 1));
  p.column += offset;
  return p;
}

// `text` with the first occurrence of `from` (arm1's, for link values) replaced by `to`.
std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in the text";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The ScenarioError that parsing `text` throws (a test failure if none).
ScenarioError error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parse_scenario(text, "test.yaml", overrides);
  } catch (const ScenarioError& e) {
    return e;
  }
  ADD_FAILURE() << "no ScenarioError was thrown";
  return ScenarioError("", -1, -1, "", "");
}

void expect_error(const ScenarioError& e, Pos pos, const std::string& key,
                  const std::string& message_part, const std::string& file = "test.yaml") {
  EXPECT_EQ(e.file(), file) << e.what();
  EXPECT_EQ(e.line(), pos.line) << e.what();
  EXPECT_EQ(e.column(), pos.column) << e.what();
  EXPECT_EQ(e.key(), key) << e.what();
  EXPECT_NE(e.message().find(message_part), std::string::npos)
      << "message '" << e.message() << "' lacks '" << message_part << "'";
}

// --- loading -------------------------------------------------------------------------------

TEST(Scenario, BaseTextLoads) {
  const Scenario sc = parse_scenario(kBase, "test.yaml");
  EXPECT_EQ(sc.runs.size(), 3u);
}

TEST(Scenario, PaperYamlHasTheSpecValues) {
  const Scenario sc = load_scenario(kPaperPath);
  EXPECT_EQ(sc.source, kPaperPath);

  // docs/model.md §1–§2: gravity, bases, links.
  EXPECT_EQ(sc.plant.gravity, Vector2(0.0, -9.81));
  ASSERT_EQ(sc.plant.arms.size(), 2u);
  EXPECT_EQ(sc.plant.arms[0].name, "arm1");
  EXPECT_EQ(sc.plant.arms[1].name, "arm2");
  EXPECT_EQ(to_arm_model(sc.plant.arms[0]).base, Vector3(0.0, 0.0, 0.0));
  EXPECT_EQ(to_arm_model(sc.plant.arms[1]).base, Vector3(0.6, 0.0, 0.0));
  const double table[3][5] = {
      {0.4, 0.2, 15, 0.228, 1.5}, {0.3, 0.15, 10, 0.080, 1.5}, {0.2, 0.1, 5, 0.019, 1.5}};
  for (const ArmModel& arm : to_arm_models(sc.plant.arms)) {
    ASSERT_EQ(arm.links.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(arm.links[k].length, table[k][0]) << arm.name << " link " << k;
      EXPECT_EQ(arm.links[k].com, table[k][1]) << arm.name << " link " << k;
      EXPECT_EQ(arm.links[k].mass, table[k][2]) << arm.name << " link " << k;
      EXPECT_EQ(arm.links[k].inertia, table[k][3]) << arm.name << " link " << k;
      EXPECT_EQ(arm.links[k].damping, table[k][4]) << arm.name << " link " << k;
    }
  }

  // docs/model.md §3: the actual and the modelled object.
  EXPECT_EQ(sc.plant.object.type, ObjectType::kElastic);
  EXPECT_EQ(sc.plant.object.stiffness, Vector3(1e5, 1e5, 1e5));
  EXPECT_EQ(sc.plant.object.length, 0.201);
  EXPECT_EQ(sc.plant.object.rest_angle, kPi);
  EXPECT_EQ(sc.model.object.length, 0.200);

  // docs/model.md §5: task and elbows.
  const TaskReference& task = sc.reference.task;
  EXPECT_EQ(task.absolute_position.start, Vector2(0.3, 0.5));
  EXPECT_EQ(task.absolute_position.goal, Vector2(0.2, 0.4));
  EXPECT_EQ(task.absolute_position.duration, 2.0);
  EXPECT_EQ(task.absolute_orientation, 0.0);
  EXPECT_EQ(task.relative_distance, 0.2);
  EXPECT_EQ(task.grasp_angles, Vector2(0.0, 0.0));
  EXPECT_EQ(task.inversion, InversionMethod::kClosedForm);
  ASSERT_EQ(sc.reference.elbows.size(), 2u);
  EXPECT_EQ(sc.reference.elbows[0], Elbow::kNegative);
  EXPECT_EQ(sc.reference.elbows[1], Elbow::kPositive);
  const ClikOptions clik_defaults;
  EXPECT_EQ(sc.reference.clik.max_iterations, clik_defaults.max_iterations);
  EXPECT_EQ(sc.reference.clik.tolerance, clik_defaults.tolerance);

  // docs/model.md §7: q(0) = q̄(0), q̇(0) = 0 is left to the simulator (no `initial` key).
  EXPECT_EQ(sc.initial.q.size(), 0);
  EXPECT_EQ(sc.initial.dq.size(), 0);

  // Times.
  EXPECT_EQ(sc.simulation.duration, 4.0);
  EXPECT_EQ(sc.simulation.integrator, IntegratorType::kRadau);
  EXPECT_EQ(sc.simulation.step, 1e-5);
  EXPECT_EQ(sc.simulation.tolerance, 1e-8);
  EXPECT_EQ(sc.simulation.output_step, 0.001);
  EXPECT_EQ(sc.simulation.control_period, 0.0);
  const SimulationOptions sim_defaults;
  EXPECT_EQ(sc.simulation.min_step, sim_defaults.min_step);
  EXPECT_EQ(sc.simulation.max_joint_speed, sim_defaults.max_joint_speed);

  // docs/model.md §6: the three schemes and their gains, in file order.
  ASSERT_EQ(sc.runs.size(), 3u);
  EXPECT_EQ(sc.runs[0].name, "object_space");
  EXPECT_EQ(sc.runs[1].name, "joint_space");
  EXPECT_EQ(sc.runs[2].name, "object_space_task_spec");
  using V6 = Eigen::Matrix<double, 6, 1>;
  auto v6 = [](double a, double b, double c, double d, double e, double f) {
    V6 v;
    v << a, b, c, d, e, f;
    return Eigen::VectorXd(v);
  };
  EXPECT_EQ(sc.runs[0].controller.type, ControllerType::kObjectSpace);
  EXPECT_EQ(sc.runs[0].controller.kp, v6(20000, 20000, 2000, 0, 0, 0));
  EXPECT_EQ(sc.runs[0].controller.kd, v6(15000, 15000, 1500, 5000, 5000, 1250));
  EXPECT_EQ(sc.runs[1].controller.type, ControllerType::kJointSpace);
  EXPECT_EQ(sc.runs[1].controller.kp, Eigen::VectorXd::Constant(6, 25000.0));
  EXPECT_EQ(sc.runs[1].controller.kd, Eigen::VectorXd::Constant(6, 500.0));
  EXPECT_EQ(sc.runs[2].controller.type, ControllerType::kObjectSpaceTaskSpec);
  EXPECT_EQ(sc.runs[2].controller.kp, v6(360000, 360000, 36000, 0, 0, 0));
  EXPECT_EQ(sc.runs[2].controller.kd, v6(5000, 5000, 500, 2500, 2500, 625));
}

TEST(Scenario, ControllersModelUsesModelledSticks) {
  const Scenario sc = load_scenario(kPaperPath);
  const SystemModel& model = sc.model;
  ASSERT_EQ(model.n_arms(), 2);
  // docs/model.md §4: s_i = (L_model/2, 0) = (0.1, 0) in both hand frames, stick 2 a half turn.
  for (const Pose<Planar>& s : model.sticks) EXPECT_EQ(s.p, Vector2(0.1, 0.0));
  EXPECT_EQ(model.sticks[0].R, Matrix2::Identity());
  EXPECT_NEAR(Planar::rotation_log(model.sticks[1].R)[0], kPi, 1e-15);
  EXPECT_EQ(model.gravity, Vector2(0.0, -9.81));
  EXPECT_EQ(model.U.rows(), 6);
  EXPECT_EQ(to_arm_model(model.arms[1]).base, Vector3(0.6, 0.0, 0.0));
  const ControllerSetup setup = sc.controller_setup();
  EXPECT_EQ(setup.model.sticks[0].p, Vector2(0.1, 0.0));
  EXPECT_EQ(setup.reference.elbows, sc.reference.elbows);
  EXPECT_EQ(setup.reference.task.relative_distance, 0.2);
}

// g(q) of `arm` at q with gravity g.
JointVector gravity_torques(const ChainModel<Planar>& arm, const JointVector& q, const Vector2& g) {
  ChainData<Planar> data(arm);
  forward_kinematics(arm, data, q);
  return compute_gravity(arm, data, g);
}

// arms[i].model: the controllers' arms differ from the plant's where it says, and only there;
// the controllers' setup carries them (their gravity compensation is g of the model arm).
TEST(Scenario, ArmModelGivesTheControllersOtherInertias) {
  const Scenario nominal = load_scenario(kPaperPath);
  const Scenario sc = load_scenario(
      kPaperPath, {"arms[0].model.mass_scale=1.1",
                   "arms[1].model.links=[{mass: 12}, {}, {com: 0.15, inertia: 0.02}]"});
  for (std::size_t i = 0; i < 2; ++i) {
    for (std::size_t k = 0; k < 3; ++k) {
      const Inertia<Planar>& plant = sc.plant.arms[i].bodies[k];
      const Inertia<Planar>& as_given = nominal.plant.arms[i].bodies[k];
      EXPECT_EQ(plant.mass, as_given.mass);
      EXPECT_EQ(plant.com, as_given.com);
      EXPECT_EQ(plant.I_c, as_given.I_c);
      const Inertia<Planar>& model = sc.model.arms[i].bodies[k];
      if (i == 0) {
        EXPECT_EQ(model.mass, 1.1 * plant.mass);
        EXPECT_EQ(model.I_c(0, 0), 1.1 * plant.I_c(0, 0));
        EXPECT_EQ(model.com, plant.com);
      }
    }
  }
  const std::vector<Inertia<Planar>>& arm2 = sc.model.arms[1].bodies;
  EXPECT_EQ(arm2[0].mass, 12.0);
  EXPECT_EQ(arm2[0].com, sc.plant.arms[1].bodies[0].com);
  EXPECT_EQ(arm2[1].mass, sc.plant.arms[1].bodies[1].mass);
  EXPECT_EQ(arm2[1].I_c, sc.plant.arms[1].bodies[1].I_c);
  EXPECT_EQ(arm2[2].com, Vector2(0.15, 0.0));
  EXPECT_EQ(arm2[2].I_c(0, 0), 0.02);
  EXPECT_EQ(arm2[2].mass, sc.plant.arms[1].bodies[2].mass);
  // The kinematics stay the plant's.
  for (std::size_t i = 0; i < 2; ++i) {
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(sc.model.arms[i].joints[k].placement.p, sc.plant.arms[i].joints[k].placement.p);
    }
  }
  // g(q) is linear in the masses at fixed centres of mass: the controllers' g of arm 1 is
  // 1.1 times the plant's, through the setup the controllers are configured with.
  const ControllerSetup setup = sc.controller_setup();
  const JointVector q = (JointVector(3) << 0.3, -0.7, 1.1).finished();
  const JointVector g_model = gravity_torques(setup.model.arms[0], q, setup.model.gravity);
  const JointVector g_plant = gravity_torques(sc.plant.arms[0], q, sc.plant.gravity);
  EXPECT_LT((g_model - 1.1 * g_plant).norm(), 1e-13 * g_plant.norm());
  EXPECT_GT((g_model - g_plant).norm(), 0.09 * g_plant.norm());
}

TEST(ScenarioReject, ArmModelOutOfRange) {
  const auto key_of = [](const std::string& override_text) {
    return error_of(kBase, {override_text});
  };
  ScenarioError e = key_of("arms[0].model.mass_scale=0");
  EXPECT_EQ(e.key(), "arms[0].model.mass_scale");
  EXPECT_NE(e.message().find("expected a number > 0"), std::string::npos) << e.what();
  e = key_of("arms[1].model.links=[{mass: 1}, {mass: 2}]");
  EXPECT_EQ(e.key(), "arms[1].model.links");
  EXPECT_NE(e.message().find("expected 3 maps"), std::string::npos) << e.what();
  e = key_of("arms[1].model.links=[{}, {}, {com: 0.25}]");
  EXPECT_EQ(e.key(), "arms[1].model.links[2].com");
  EXPECT_NE(e.message().find("[0, length] = [0, 0.2]"), std::string::npos) << e.what();
  e = key_of("arms[0].model.links=[{}, {masss: 2}, {}]");
  EXPECT_EQ(e.key(), "arms[0].model.links[1].masss");
  e = key_of("arms[0].model.mass=2");
  EXPECT_EQ(e.key(), "arms[0].model.mass");
}

TEST(Scenario, InitialDefaultsToTheJointReference) {
  // An `initial` key fills q from q̄(0) for arms (or q's) not given and dq with zeros.
  const Scenario sc = load_scenario(kPaperPath, {"initial.arm2.dq=[0.1, 0.2, 0.3]"});
  ASSERT_EQ(sc.initial.q.size(), 6);
  ASSERT_EQ(sc.initial.dq.size(), 6);
  // docs/model.md §5: q̄_1(0) = (2.2143, −π/2, −0.6435), q̄_2(0) = (0.9273, π/2, 0.6435).
  const double expected[6] = {2.2143, -kPi / 2, -0.6435, 0.9273, kPi / 2, 0.6435};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(sc.initial.q(i), expected[i], 1e-4) << i;
  EXPECT_NEAR(sc.initial.q(3), std::atan2(4.0, 3.0), 1e-9);
  const double dq[6] = {0, 0, 0, 0.1, 0.2, 0.3};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(sc.initial.dq(i), dq[i]) << i;

  const Scenario given = parse_scenario(
      kBase + "initial:\n  arm1: {q: [2.2, -1.5, -0.6]}\n  arm2: {q: [0.9, 1.6, 0.6]}\n", "t");
  EXPECT_EQ(given.initial.q(0), 2.2);
  EXPECT_EQ(given.initial.q(5), 0.6);
  EXPECT_EQ(given.initial.dq, Eigen::VectorXd::Zero(6));
}

TEST(Scenario, OptionalKeysTakeTheStructDefaults) {
  std::string text = replace(kBase, "gravity: [0.0, -9.81]\n", "");
  text = replace(text, "    base: [0.6, 0.0, 0.0]\n    elbow: positive\n",
                 "    base: [0.6, 0.0, 0.0]\n");
  text = replace(text,
                 "      - {length: 0.2, com: 0.1, mass: 5, inertia: 0.019, damping: 1.5}\n"
                 "object:",
                 "      - {length: 0.2, com: 0.1, mass: 5, inertia: 0.019}\nobject:");
  text = replace(text, "  model_length: 0.200\n", "");
  const std::string sim =
      text.substr(text.find("simulation:"), text.find("runs:") - text.find("simulation:"));
  text = replace(text, sim, "");
  const Scenario sc = parse_scenario(text, "t");
  EXPECT_EQ(sc.plant.gravity, Vector2(0.0, -9.81));
  EXPECT_EQ(sc.reference.elbows[1], Elbow::kPositive);
  EXPECT_EQ(link_of(sc.plant.arms[1], 2).damping, 0.0);
  EXPECT_EQ(sc.model.object.length, 0.201);
  const SimulationOptions d;
  EXPECT_EQ(sc.simulation.duration, d.duration);
  EXPECT_EQ(sc.simulation.integrator, d.integrator);
  EXPECT_EQ(sc.simulation.step, d.step);
  EXPECT_EQ(sc.simulation.output_step, d.output_step);
}

TEST(Scenario, EveryFileInScenariosLoads) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSourceDir + "/scenarios")) {
    const auto ext = entry.path().extension();
    if (ext != ".yaml" && ext != ".yml") continue;
    ++count;
    try {
      const Scenario sc = load_scenario(entry.path().string());
      EXPECT_FALSE(sc.runs.empty()) << entry.path();
    } catch (const ScenarioError& e) {
      ADD_FAILURE() << e.what();
    }
  }
  EXPECT_GE(count, 1);
}

TEST(Scenario, NumbersInEveryYamlForm) {
  const Scenario sc = parse_scenario(kBase, "t",
                                     {"object.stiffness=[1e5, 1.0e-5, 100000]", "gravity=[+0, -9]",
                                      "simulation.step=.5e-5", "task.clik.max_iterations=50"});
  EXPECT_EQ(sc.plant.object.stiffness, Vector3(1e5, 1e-5, 1e5));
  EXPECT_EQ(sc.plant.gravity, Vector2(0.0, -9.0));
  EXPECT_EQ(sc.simulation.step, 0.5e-5);
  EXPECT_EQ(sc.reference.clik.max_iterations, 50);
}

// --- rejections ----------------------------------------------------------------------------

TEST(ScenarioError, WhatIsFileLineColumnKeyMessage) {
  const ScenarioError e("a.yaml", 3, 7, "arms[0].name", "expected a name");
  EXPECT_STREQ(e.what(), "a.yaml:3:7: arms[0].name: expected a name");
  EXPECT_STREQ(ScenarioError("a.yaml", 0, 0, "", "no such file").what(), "a.yaml: no such file");
}

TEST(ScenarioReject, MissingFile) {
  const std::string path = kSourceDir + "/scenarios/does_not_exist.yaml";
  try {
    load_scenario(path);
    ADD_FAILURE() << "no ScenarioError";
  } catch (const ScenarioError& e) {
    expect_error(e, {0, 0}, "", "cannot open the scenario file: no such file", path);
  }
  try {
    load_scenario(kSourceDir + "/scenarios");
    ADD_FAILURE() << "no ScenarioError";
  } catch (const ScenarioError& e) {
    expect_error(e, {0, 0}, "", "directory", kSourceDir + "/scenarios");
  }
}

TEST(ScenarioReject, YamlSyntaxError) {
  // "key: a: b" is an illegal map value, reported at the second ':'.
  const std::string bad = replace(kBase, "  integrator: adaptive", "  integrator: adaptive: rk4");
  expect_error(error_of(bad), locate(bad, "integrator: adaptive: rk4", 20), "",
               "YAML syntax error: illegal map value");
  // A tab in the indentation, reported at the tab.
  const std::string tab = replace(kBase, "  step: 1.0e-5", "\tstep: 1.0e-5");
  expect_error(error_of(tab), locate(tab, "\tstep"), "", "YAML syntax error");
  // An unclosed flow sequence.
  const ScenarioError e = error_of(replace(kBase, "  tolerance: 1.0e-8", "  tolerance: [1.0e-8"));
  EXPECT_NE(e.message().find("YAML syntax error"), std::string::npos) << e.what();
  EXPECT_GT(e.line(), 0) << e.what();
  EXPECT_EQ(e.key(), "") << e.what();
}

TEST(ScenarioReject, UnknownKey) {
  {
    const std::string text =
        replace(kBase, "mass: 10, inertia: 0.080", "masss: 10, inertia: 0.080");
    const Pos p = locate(text, "masss");  // first occurrence: arms[0].links[1]
    expect_error(error_of(text), p, "arms[0].links[1].masss",
                 "unknown key 'masss'; allowed keys: length, com, mass, inertia, damping");
  }
  {
    const std::string text = replace(kBase, "simulation:\n", "simulation:\n  steps: 3\n");
    expect_error(error_of(text), locate(text, "steps: 3"), "simulation.steps",
                 "unknown key 'steps'; allowed keys: duration, integrator, step, tolerance, "
                 "min_step, output_step, control_period, max_joint_speed, max_force, max_step");
  }
  {
    const std::string text = kBase + "extra: 1\n";
    expect_error(error_of(text), locate(text, "extra"), "extra",
                 "allowed keys: space, gravity, arms, object, task, simulation, runs, initial");
  }
}

TEST(ScenarioReject, DuplicateKey) {
  const std::string text = replace(kBase, "  step: 1.0e-5\n", "  step: 1.0e-5\n  step: 2.0e-5\n");
  expect_error(error_of(text), locate(text, "step: 2.0e-5"), "simulation.step",
               "duplicate key 'step'");
}

TEST(ScenarioReject, WrongType) {
  {
    const std::string text = replace(kBase, "mass: 10,", "mass: [10],");
    expect_error(error_of(text), locate(text, "[10]"), "arms[0].links[1].mass",
                 "expected a number > 0, got a sequence of 1 item");
  }
  {
    const std::string text = replace(kBase, "  length: 0.201", "  length: 1.0abc");
    expect_error(error_of(text), locate(text, "1.0abc"), "object.length",
                 "expected a number > 0, got 1.0abc");
  }
  {
    const std::string text = replace(kBase, "  duration: 4.0", "  duration: '4.0'");
    expect_error(error_of(text), locate(text, "'4.0'"), "simulation.duration",
                 "expected a number > 0, got the string \"4.0\"");
  }
  {
    const std::string text = replace(kBase, "  base: [0.6, 0.0, 0.0]", "  base: right");
    expect_error(error_of(text), locate(text, "right"), "arms[1].base",
                 "expected a sequence of 3 values (x [m], y [m], angle [rad]), got right");
  }
  {
    const std::string text =
        replace(kBase, "  stiffness: [1.0e5, 1.0e5, 1.0e5]", "  stiffness: {k: 1}");
    expect_error(error_of(text), locate(text, "{k: 1}"), "object.stiffness",
                 "expected a sequence of 3 values");
  }
  {
    const std::string text =
        replace(kBase, "  absolute_orientation: 0.0", "  absolute_orientation:");
    expect_error(error_of(text), locate(text, "absolute_orientation"), "task.absolute_orientation",
                 "expected a number, got nothing (null)");
  }
  {
    const std::string text =
        replace(kBase, "  relative_distance: 0.2", "  relative_distance: true");
    expect_error(error_of(text), locate(text, "true"), "task.relative_distance",
                 "expected a number > 0, got true");
  }
}

TEST(ScenarioReject, WrongVectorSize) {
  {
    const std::string text = replace(kBase, "[0.6, 0.0, 0.0]", "[0.6, 0.0]");
    expect_error(error_of(text), locate(text, "[0.6, 0.0]"), "arms[1].base",
                 "expected 3 values (x [m], y [m], angle [rad]), got 2");
  }
  {
    const std::string text =
        replace(kBase, "[20000, 20000, 2000, 0, 0, 0]", "[20000, 20000, 2000, 0, 0]");
    expect_error(error_of(text), locate(text, "[20000, 20000, 2000, 0, 0]"), "runs.object_space.kp",
                 "expected 6 values (3 per arm), got 5");
  }
  {
    const std::string text = replace(kBase, "[500, 500, 500, 500, 500, 500]", "[500, 500, 500]");
    expect_error(error_of(text), locate(text, "[500, 500, 500]"), "runs.joint_space.kd",
                 "expected 6 values (one per joint), got 3");
  }
  {
    // 2 numbers (the plane) or 3 (space, tests/io/test_scenario_urdf.cpp); not 4.
    const std::string text =
        replace(kBase, "gravity: [0.0, -9.81]", "gravity: [0.0, -9.81, 0.0, 1.0]");
    expect_error(error_of(text), locate(text, "[0.0, -9.81, 0.0, 1.0]"), "gravity",
                 "expected 2 values (g_x, g_y) or 3 values (g_x, g_y, g_z) [m/s^2], got 4");
  }
  {
    const std::string text = replace(kBase, "goal: [0.2, 0.4]", "goal: [0.2]");
    expect_error(error_of(text), locate(text, "[0.2]"), "task.absolute_position.goal",
                 "expected 2 values (x [m], y [m]), got 1");
  }
  {
    const std::string text = replace(kBase, "[1.0e5, 1.0e5, 1.0e5]", "[1.0e5, 1.0e5]");
    expect_error(error_of(text), locate(text, "[1.0e5, 1.0e5]"), "object.stiffness",
                 "expected 3 values (k_x [N/m], k_y [N/m], k_phi [N m/rad]), got 2");
  }
  {
    const std::string text = kBase + "initial:\n  arm2: {q: [0.9, 1.6]}\n";
    expect_error(error_of(text), locate(text, "[0.9, 1.6]"), "initial.arm2.q",
                 "expected 3 values (one per joint of arm2), got 2");
  }
}

TEST(ScenarioReject, NonFiniteNumber) {
  {
    const std::string text = replace(kBase, "inertia: 0.080", "inertia: .nan");
    expect_error(error_of(text), locate(text, ".nan"), "arms[0].links[1].inertia",
                 "expected a finite number > 0, got .nan");
  }
  {
    const std::string text = replace(kBase, "gravity: [0.0, -9.81]", "gravity: [0.0, -.inf]");
    expect_error(error_of(text), locate(text, "-.inf"), "gravity[1]",
                 "expected a finite number, got -.inf");
  }
  {
    const std::string text =
        replace(kBase, "  absolute_orientation: 0.0", "  absolute_orientation: 1e999");
    expect_error(error_of(text), locate(text, "1e999"), "task.absolute_orientation",
                 "expected a finite number, got 1e999");
  }
}

TEST(ScenarioReject, OutOfRange) {
  {
    const std::string text = replace(kBase, "mass: 10,", "mass: -1,");
    expect_error(error_of(text), locate(text, "-1,"), "arms[0].links[1].mass",
                 "expected a number > 0, got -1");
  }
  {
    const std::string text = replace(kBase, "com: 0.15,", "com: 0.35,");
    expect_error(error_of(text), locate(text, "0.35"), "arms[0].links[1].com",
                 "expected a number in [0, length] = [0, 0.3], got 0.35");
  }
  {
    const std::string text = replace(kBase, "  output_step: 0.001", "  output_step: 5");
    expect_error(error_of(text), locate(text, "output_step: 5", 13), "simulation.output_step",
                 "expected a number <= simulation.duration = 4, got 5");
  }
  {
    const std::string text = replace(kBase, "  control_period: 0.0", "  control_period: -0.001");
    expect_error(error_of(text), locate(text, "-0.001"), "simulation.control_period",
                 "expected a number >= 0, got -0.001");
  }
  {
    const std::string text = replace(kBase, "    duration: 2.0", "    duration: 0");
    expect_error(error_of(text), locate(text, "duration: 0", 10), "task.absolute_position.duration",
                 "expected a number > 0, got 0");
  }
  {
    const std::string text =
        replace(kBase, "kd: [500, 500, 500, 500, 500, 500]", "kd: [500, 500, 500, 500, -500, 500]");
    expect_error(error_of(text), locate(text, "-500"), "runs.joint_space.kd[4]",
                 "expected a number >= 0, got -500");
  }
}

TEST(ScenarioReject, BadEnumValue) {
  {
    const std::string text = replace(kBase, "elbow: negative", "elbow: up");
    expect_error(error_of(text), locate(text, "elbow: up", 7), "arms[0].elbow",
                 "expected one of positive, negative; got up");
  }
  {
    const std::string text = replace(kBase, "integrator: adaptive", "integrator: euler");
    expect_error(error_of(text), locate(text, "euler"), "simulation.integrator",
                 "expected one of rk4, dopri5, adaptive, radau; got euler");
  }
  {
    const std::string text = replace(kBase, "controller: gravity", "controller: pid");
    expect_error(error_of(text), locate(text, "pid"), "runs.gravity_only.controller",
                 "expected one of none, gravity, object_space, joint_space, "
                 "object_space_task_spec; got pid");
  }
  {
    const std::string text = replace(kBase, "type: elastic", "type: rigid");
    expect_error(error_of(text), locate(text, "rigid"), "object.type",
                 "expected one of elastic, none; got rigid");
  }
  {
    const std::string text = replace(kBase, "inversion: closed_form", "inversion: newton");
    expect_error(error_of(text), locate(text, "newton"), "task.inversion",
                 "expected one of closed_form, clik; got newton");
  }
}

TEST(ScenarioReject, MissingRequiredKey) {
  {
    const std::string text = replace(kBase, "{length: 0.3, com: 0.15, mass: 10, inertia: 0.080",
                                     "{length: 0.3, com: 0.15, inertia: 0.080");
    expect_error(error_of(text), locate(text, "{length: 0.3, com: 0.15, inertia"),
                 "arms[0].links[1].mass", "missing required key 'mass'");
  }
  {
    const std::string text = kBase.substr(0, kBase.find("runs:"));
    expect_error(error_of(text), locate(text, "gravity:"), "runs", "missing required key 'runs'");
  }
  expect_error(error_of(""), {0, 0}, "arms", "missing required key 'arms'");
  {
    const std::string text = replace(kBase, "  length: 0.201\n", "");
    expect_error(error_of(text), locate(text, "type: elastic"), "object.length",
                 "missing required key 'length'");
  }
  {
    const std::string text = replace(kBase, "    controller: joint_space\n", "");
    expect_error(error_of(text), locate(text, "kp: [25000"), "runs.joint_space.controller",
                 "missing required key 'controller'");
  }
}

TEST(ScenarioReject, ClosedFormNeedsThreeLinks) {
  const std::string text = replace(
      kBase, "      - {length: 0.2, com: 0.1, mass: 5, inertia: 0.019, damping: 1.5}\n", "");
  expect_error(error_of(text), locate(text, "- {length: 0.4"), "arms[0].links",
               "expected 3 joints (task.inversion closed_form is for 3R arms; use clik otherwise), "
               "got 2");
}

TEST(ScenarioReject, BadOrDuplicateNames) {
  {
    const std::string text = replace(kBase, "name: arm2", "name: arm1");
    expect_error(error_of(text), locate(text, "arm1\n    base: [0.6", 0), "arms[1].name",
                 "duplicate arm name 'arm1' (also arms[0])");
  }
  {
    const std::string text = replace(kBase, "name: arm2", "name: arm-2");
    expect_error(error_of(text), locate(text, "arm-2"), "arms[1].name",
                 "expected a name of letters, digits and underscores ([A-Za-z0-9_]+), got 'arm-2'");
  }
  {
    const std::string text = replace(kBase, "  gravity_only:", "  gravity only:");
    expect_error(error_of(text), locate(text, "gravity only"), "runs.gravity only",
                 "got 'gravity only'");
  }
  {
    const std::string text = kBase + "initial:\n  arm3: {dq: [0, 0, 0]}\n";
    expect_error(error_of(text), locate(text, "arm3"), "initial.arm3",
                 "unknown arm 'arm3'; arms are: arm1, arm2");
  }
}

TEST(ScenarioReject, WrongNumberOfArms) {
  const std::string arm2 = kBase.substr(kBase.find("  - name: arm2"),
                                        kBase.find("object:") - kBase.find("  - name: arm2"));
  const std::string text = replace(kBase, arm2, "");
  expect_error(error_of(text), locate(text, "- name: arm1"), "arms",
               "expected exactly 2 arms (the task of Eqs. (10)-(14) is defined for two arms; for N "
               "arms give "
               "the task in object space, task.object, docs/scenario.md), got 1");
}

TEST(ScenarioReject, GainsOnAControllerWithout) {
  const std::string text = replace(kBase, "    controller: gravity\n",
                                   "    controller: gravity\n    kp: [1, 1, 1, 1, 1, 1]\n");
  expect_error(error_of(text), locate(text, "[1, 1, 1, 1, 1, 1]"), "runs.gravity_only.kp",
               "controller gravity takes no gains");
}

TEST(ScenarioReject, ObjectSpaceRunNeedsModelLength) {
  std::string text = replace(kBase,
                             "  type: elastic\n  stiffness: [1.0e5, 1.0e5, 1.0e5]\n"
                             "  length: 0.201\n  model_length: 0.200\n",
                             "  type: none\n");
  expect_error(error_of(text), locate(text, "type: none"), "object.model_length",
               "expected a number > 0: run 'object_space' (controller object_space) needs the "
               "modelled object length, got 0");
  // Without object-space runs, the none object needs nothing else.
  const auto runs = text.find("  object_space:");
  text = text.substr(0, runs) + text.substr(text.find("  joint_space:"));
  const Scenario sc = parse_scenario(text, "t");
  EXPECT_EQ(sc.plant.object.type, ObjectType::kNone);
  EXPECT_EQ(sc.model.object.length, 0.0);
}

TEST(ScenarioReject, UnreachableTaskReference) {
  // The goal lies beyond both arms' reach (|p| ≤ 0.9 m): reached during the motion. The message
  // names the first arm that cannot follow, the time, the tip target and the arm's reach.
  const std::string text = replace(kBase, "goal: [0.2, 0.4]", "goal: [0.3, 1.5]");
  const ScenarioError e = error_of(text);
  expect_error(e, locate(text, "absolute_position:\n    start"), "task",
               "arm 'arm1' cannot reach its target at t = ");
  EXPECT_NE(e.message().find("the arm's reach is 0.9 m"), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("from its base (0, 0)"), std::string::npos) << e.what();
  EXPECT_EQ(e.message().find("t = 0 s"), std::string::npos) << e.what();

  // Unreachable from the start: the tip target of arm 1 is p̄_a − ½ p̄_r (1, 0) = (0.2, 2.0),
  // |(0.2, 2.0)| = 2.00998 m from its base.
  const std::string far = replace(kBase, "start: [0.3, 0.5]", "start: [0.3, 2.0]");
  const ScenarioError e_far = error_of(far);
  expect_error(e_far, locate(far, "absolute_position:\n    start"), "task",
               "arm 'arm1' cannot reach its target at t = 0 s: tip (x, y, angle) = (0.2, 2, 0) "
               "is 2.00998 m from its base (0, 0); the arm's reach is 0.9 m");

  // Only arm 2 too far: its base moved away.
  const std::string moved = replace(kBase, "base: [0.6, 0.0, 0.0]", "base: [3.0, 0.0, 0.0]");
  expect_error(error_of(moved), locate(moved, "absolute_position:\n    start"), "task",
               "arm 'arm2' cannot reach its target at t = 0 s: tip (x, y, angle) = (0.4, 0.5, "
               "3.14159) is 2.64764 m from its base (3, 0); the arm's reach is 0.9 m");
}

TEST(ScenarioReject, CrossFieldChecksPointToTheOverrideThatCausedThem) {
  // The default output_step (0.001) exceeds an overridden duration: the error is the override's.
  ScenarioError e = error_of(kBase, {"simulation.duration=0.0005"});
  expect_error(e, {}, "simulation.duration",
               "expected a number <= simulation.duration = 0.0005, got 0.001", "--set");
  EXPECT_NE(e.message().find("(from --set simulation.duration=0.0005)"), std::string::npos);
  // An overridden base makes the task unreachable: reported at the override, not at `task`.
  e = error_of(kBase, {"arms.arm2.base=[3, 0, 0]"});
  expect_error(e, {}, "arms[1].base", "arm 'arm2' cannot reach its target", "--set");
  e = error_of(kBase, {"task.relative_distance=1.5"});
  expect_error(e, {}, "task.relative_distance", "cannot reach its target", "--set");
  // Without an override the same defect points into the file.
  const std::string text = replace(kBase, "duration: 4.0", "duration: 0.0005");
  e = error_of(text);
  EXPECT_EQ(e.file(), "test.yaml") << e.what();
}

TEST(ScenarioReject, ControlPeriodLongerThanTheHorizon) {
  const std::string text = replace(kBase, "control_period: 0.0", "control_period: 5.0");
  expect_error(error_of(text), locate(text, "5.0"), "simulation.control_period",
               "expected a number <= simulation.duration = 4 (0 for continuous control), got 5.0");
  // Equal to the horizon is allowed.
  EXPECT_NO_THROW(parse_scenario(kBase, "t", {"simulation.control_period=4"}));
}

TEST(ScenarioReject, RecordingAboveTheSizeLimit) {
  // 2 arms × 3 joints: 1 + 3·6 + 18 = 37 columns. 100 s every 1e-4 s: 1e6 + 1 rows,
  // 3.7e7 values > the default 2e7.
  const std::vector<std::string> big = {"simulation.duration=100", "simulation.output_step=1e-4"};
  const ScenarioError e = error_of(kBase, big);
  EXPECT_EQ(e.file(), "--set") << e.what();
  EXPECT_NE(e.message().find("1000001 rows × 37 columns = 3.7e+07 values"), std::string::npos)
      << e.what();
  EXPECT_NE(e.message().find("raise max_recorded_values"), std::string::npos) << e.what();
  // Raising the limit accepts it; the limit itself is bounded.
  std::vector<std::string> raised = big;
  raised.emplace_back("simulation.max_recorded_values=4e7");
  EXPECT_NO_THROW(parse_scenario(kBase, "t", raised));
  expect_error(error_of(kBase, {"simulation.max_recorded_values=1e10"}), {},
               "simulation.max_recorded_values", "expected a number in (0, 1e+09]", "--set");
  // Just below the limit: 2e7 / 37 values → 540 540 rows.
  EXPECT_NO_THROW(
      parse_scenario(kBase, "t", {"simulation.duration=540.539", "simulation.output_step=1e-3"}));
  EXPECT_THROW(
      parse_scenario(kBase, "t", {"simulation.duration=540.541", "simulation.output_step=1e-3"}),
      ScenarioError);
}

TEST(ScenarioReject, BinaryFileIsNotEchoed) {
  std::string binary =
      "\x7f"
      "ELF\x02\x01\x01";
  binary += std::string(3, '\0');
  binary += "\xff\xfe garbage";
  const ScenarioError e = error_of(binary);
  EXPECT_NE(e.message().find("not a text YAML file: byte 1 is 0x7f"), std::string::npos)
      << e.what();
  EXPECT_EQ(std::string(e.what()).find("ELF"), std::string::npos) << e.what();
  // A malformed UTF-8 sequence after valid text, and a NUL in the middle of a valid scenario.
  EXPECT_NE(error_of("gravity: [0, -9.81]\n\xc3(").message().find("byte 21 is 0xc3"),
            std::string::npos);
  std::string with_nul = kBase;
  with_nul[10] = '\0';
  EXPECT_NE(error_of(with_nul).message().find("byte 11 is 0x00"), std::string::npos);
  // Valid UTF-8 (the comments of scenarios/paper.yaml use it) is text.
  EXPECT_NO_THROW(parse_scenario("# θ̃ = π, ½, ×\n" + kBase, "t"));
}

TEST(Scenario, DopriIsTheAdaptiveIntegrator) {
  const Scenario a = parse_scenario(kBase, "t", {"simulation.integrator=dopri5"});
  EXPECT_EQ(a.simulation.integrator, IntegratorType::kAdaptive);
}

TEST(Scenario, ClikSeedsAndBranches) {
  const std::string clik = replace(kBase, "inversion: closed_form", "inversion: clik");
  // Elbow seeds: the branches are reported, and q̄(0) equals the closed form on those branches.
  const Scenario sc = parse_scenario(clik, "t");
  ASSERT_EQ(sc.branches.size(), 2u);
  EXPECT_EQ(sc.branches[0].requested, Elbow::kNegative);
  EXPECT_EQ(sc.branches[0].at_start, Elbow::kNegative);
  EXPECT_EQ(sc.branches[1].at_start, Elbow::kPositive);
  EXPECT_TRUE(std::isnan(sc.branches[0].changes_at));
  EXPECT_FALSE(sc.branches[0].seeded);
  // Arm 1 on the other elbow: its reference follows.
  const Scenario flipped = parse_scenario(clik, "t", {"arms.arm1.elbow=positive"});
  EXPECT_EQ(flipped.branches[0].at_start, Elbow::kPositive);
  // An explicit seed near the elbow-up solution of arm 1 wins over the elbow.
  const Scenario seeded = parse_scenario(clik, "t", {"arms.arm1.seed=[0.93, 1.57, -2.5]"});
  EXPECT_TRUE(seeded.branches[0].seeded);
  EXPECT_EQ(seeded.branches[0].at_start, Elbow::kPositive);
  // A seed has the arm's size and needs CLIK.
  expect_error(error_of(clik, {"arms.arm1.seed=[0, 1]"}), {}, "arms[0].seed",
               "expected 3 values (one per joint of arm1), got 2", "--set");
  expect_error(error_of(kBase, {"arms.arm1.seed=[0.4, 1.5, 0.9]"}), {}, "arms[0].seed",
               "a CLIK seed needs task.inversion: clik", "--set");
}

// --- --set ---------------------------------------------------------------------------------

TEST(ScenarioOverride, Scalars) {
  const Scenario sc =
      parse_scenario(kBase, "t",
                     {"object.length=0.203", "simulation.integrator=rk4", "simulation.duration=3",
                      "task.inversion=clik", "simulation.min_step=1e-10"});
  EXPECT_EQ(sc.plant.object.length, 0.203);
  EXPECT_EQ(sc.model.object.length, 0.200);
  EXPECT_EQ(sc.simulation.integrator, IntegratorType::kRk4);
  EXPECT_EQ(sc.simulation.duration, 3.0);
  EXPECT_EQ(sc.reference.task.inversion, InversionMethod::kClik);
  EXPECT_EQ(sc.simulation.min_step, 1e-10);
}

TEST(ScenarioOverride, Vectors) {
  const Scenario sc = parse_scenario(
      kBase, "t", {"gravity=[0, 0]", "object.stiffness=[1, 2, 3]", "task.grasp_angles=[0.01, 0]"});
  EXPECT_EQ(sc.plant.gravity, Vector2(0.0, 0.0));
  EXPECT_EQ(sc.plant.object.stiffness, Vector3(1.0, 2.0, 3.0));
  EXPECT_EQ(sc.reference.task.grasp_angles, Vector2(0.01, 0.0));
}

TEST(ScenarioOverride, IndexedSequenceEntries) {
  const Scenario sc =
      parse_scenario(kBase, "t",
                     {"arms.0.links.1.mass=12", "arms[1].links[2].damping=0",
                      "arms.arm2.links.0.inertia=0.3", "gravity.1=-9.80665", "arms[0].base[2]=0"});
  EXPECT_EQ(link_of(sc.plant.arms[0], 1).mass, 12.0);
  EXPECT_EQ(link_of(sc.plant.arms[1], 2).damping, 0.0);
  EXPECT_EQ(link_of(sc.plant.arms[1], 0).inertia, 0.3);
  EXPECT_EQ(sc.plant.gravity, Vector2(0.0, -9.80665));
  EXPECT_EQ(link_of(sc.plant.arms[0], 0).mass, 15.0);
}

TEST(ScenarioOverride, RunGains) {
  const Scenario sc = parse_scenario(kBase, "t",
                                     {"runs.joint_space.kp=[1, 2, 3, 4, 5, 6]",
                                      "runs.object_space.kd.2=7", "runs.extra.controller=none"});
  Eigen::VectorXd kp(6);
  kp << 1, 2, 3, 4, 5, 6;
  EXPECT_EQ(sc.runs[1].controller.kp, kp);
  EXPECT_EQ(sc.runs[0].controller.kd(2), 7.0);
  EXPECT_EQ(sc.runs[0].controller.kd(1), 15000.0);
  ASSERT_EQ(sc.runs.size(), 4u);
  EXPECT_EQ(sc.runs[3].name, "extra");
  EXPECT_EQ(sc.runs[3].controller.type, ControllerType::kNone);
}

TEST(ScenarioOverride, MalformedOverride) {
  expect_error(error_of(kBase, {"simulation.duration"}), {0, 0}, "simulation.duration",
               "expected key.path=value", "--set");
  expect_error(error_of(kBase, {"=3"}), {0, 0}, "", "empty key path", "--set");
  expect_error(error_of(kBase, {"arms.2.name=x"}), {0, 0}, "arms.2.name",
               "index 2 is out of range: 'arms' has 2 items", "--set");
  expect_error(error_of(kBase, {"simulation[0]=1"}), {0, 0}, "simulation[0]",
               "'simulation' is not a sequence", "--set");
  expect_error(error_of(kBase, {"simulation.step.x=1"}), {0, 0}, "simulation.step.x",
               "'simulation.step' is a scalar", "--set");
  expect_error(error_of(kBase, {"arms.arm7.base=[0, 0, 0]"}), {0, 0}, "arms.arm7.base",
               "no arm is named 'arm7'", "--set");
  expect_error(error_of(kBase, {"simulation..step=1"}), {0, 0}, "simulation..step", "empty segment",
               "--set");
  expect_error(error_of(kBase, {"gravity=[0, "}), {0, 0}, "gravity", "cannot parse the value",
               "--set");
}

TEST(ScenarioOverride, ErrorsInOverriddenValuesNameTheKey) {
  expect_error(error_of(kBase, {"simulation.step=-1"}), {0, 0}, "simulation.step",
               "expected a number > 0, got -1 (from --set simulation.step=-1)", "--set");
  expect_error(error_of(kBase, {"arms.arm2.links.1.com=0.5"}), {0, 0}, "arms[1].links[1].com",
               "expected a number in [0, length] = [0, 0.3], got 0.5", "--set");
  expect_error(error_of(kBase, {"simulation.stepp=1"}), {0, 0}, "simulation.stepp",
               "unknown key 'stepp'", "--set");
  expect_error(error_of(kBase, {"object={type: elastic, length: 0.2}"}), {0, 0}, "object.stiffness",
               "missing required key 'stiffness'", "--set");
  // An error elsewhere in the file still points into the file.
  const std::string text = replace(kBase, "mass: 10,", "mass: 0,");
  expect_error(error_of(text, {"simulation.step=1e-4"}), locate(text, "0, inertia: 0.080"),
               "arms[0].links[1].mass", "expected a number > 0, got 0");
}

}  // namespace
}  // namespace coop

namespace coop {
namespace {

TEST(ScenarioText, EffectiveYamlReloadsToTheSameScenario) {
  const std::string paper = std::string(COOP_SOURCE_DIR) + "/scenarios/paper.yaml";
  const Scenario plain = load_scenario(paper);
  std::ifstream in(paper);
  std::stringstream file_text;
  file_text << in.rdbuf();
  EXPECT_EQ(plain.text, file_text.str());  // no override: the file, comments and all

  const Scenario overridden =
      load_scenario(paper, {"object.length=0.203", "runs.joint_space.kp=[1, 2, 3, 4, 5, 6]"});
  EXPECT_EQ(overridden.text.rfind("# ", 0), 0u);
  const Scenario again = parse_scenario(overridden.text, "again");
  EXPECT_DOUBLE_EQ(again.plant.object.length, 0.203);
  ASSERT_EQ(again.runs.size(), 3u);
  EXPECT_EQ(again.runs[1].name, "joint_space");
  EXPECT_DOUBLE_EQ(again.runs[1].controller.kp[5], 6.0);
  EXPECT_DOUBLE_EQ(again.model.object.length, plain.model.object.length);
  EXPECT_EQ(link_of(again.plant.arms[1], 2).inertia, link_of(plain.plant.arms[1], 2).inertia);
}

}  // namespace
}  // namespace coop

namespace coop {
namespace {

// --- ScenarioDocument: the text parsed once, read with many sets of overrides --------------

// What reading `text` with `overrides` gives: the effective text, or the error's what().
std::string outcome_of_parse(const std::string& text, const std::vector<std::string>& overrides) {
  try {
    return parse_scenario(text, "test.yaml", overrides).text;
  } catch (const ScenarioError& e) {
    return std::string("error: ") + e.what();
  }
}

std::string outcome_of_document(const ScenarioDocument& document,
                                const std::vector<std::string>& overrides) {
  try {
    return document.read(overrides).text;
  } catch (const ScenarioError& e) {
    return std::string("error: ") + e.what();
  }
}

TEST(ScenarioDocument, ReadsWhatParseScenarioReadsErrorsAtTheSameLine) {
  // Valid and invalid override sets on the valid file; read in turn from one document, so a
  // read that left its overrides in the document's tree would show in the next one.
  const std::vector<std::vector<std::string>> override_sets = {
      {},
      {"object.length=0.203"},
      {"object.length=0.203", "runs.joint_space.kp=[1, 2, 3, 4, 5, 6]"},
      {"arms.arm2.base=[3, 0, 0]"},  // unreachable: reported at the override
      {"simulation.duration=0.0005"},
      {"object.length=0.199"},
      {},
  };
  const ScenarioDocument document(kBase, "test.yaml");
  for (const auto& overrides : override_sets) {
    EXPECT_EQ(outcome_of_document(document, overrides), outcome_of_parse(kBase, overrides));
  }
  const Scenario a = document.read({"object.length=0.203"});
  EXPECT_DOUBLE_EQ(a.plant.object.length, 0.203);
  const Scenario b = document.read({});
  EXPECT_DOUBLE_EQ(b.plant.object.length, 0.201);
  EXPECT_TRUE(document.read({"object.length=0.203"}, false).text.empty());
  EXPECT_EQ(document.read({}, false).text, kBase);  // no override: the file's text

  // Files whose own defects point to a line of the file, read with an unrelated override: the
  // errors name the same line and column as parse_scenario's (a tree copied without yaml-cpp's
  // marks would give line 0).
  const std::vector<std::string> broken = {
      replace(kBase, "goal: [0.2, 0.4]", "goal: [0.3, 1.5]"),  // unreachable task
      replace(kBase, "  tolerance: 1.0e-8", "  tolerance: 1.0e-8\n  tolerence: 1"),  // key
      replace(kBase, "mass: 10,", "mass: ten,"),                                     // wrong type
      replace(kBase, "elbow: positive", "elbow: sideways"),                          // bad choice
  };
  for (const std::string& text : broken) {
    const ScenarioDocument doc(text, "test.yaml");
    for (const std::vector<std::string>& overrides :
         {std::vector<std::string>{}, std::vector<std::string>{"simulation.step=2.0e-5"}}) {
      const std::string expected = outcome_of_parse(text, overrides);
      EXPECT_EQ(expected.rfind("error: test.yaml:", 0), 0u) << expected;
      EXPECT_EQ(outcome_of_document(doc, overrides), expected);
    }
  }
  // The text's own defects throw from the constructor, as parse_scenario does.
  EXPECT_THROW(ScenarioDocument("a: [1, 2", "test.yaml"), ScenarioError);
}

// Everything a simulation reads from a scenario, as text: each run's first 20 ms recorded as
// CSV, with the run names and elbow branches; or the error's what().
std::string simulated(const std::function<Scenario()>& read, double horizon = 0.02) {
  try {
    const Scenario sc = read();
    SimulationSetup setup = sc.simulation_setup();
    setup.options.duration = std::min(setup.options.duration, horizon);
    std::string out;
    for (const RunSpec& run : sc.runs)
      out += run.name + "\n" + to_csv(simulate(setup, run.controller));
    for (const ReferenceBranch& b : sc.branches) {
      out += fmt::format("{} {} {}\n", b.arm, to_string(b.at_start), b.changes_at);
    }
    return out;
  } catch (const ScenarioError& e) {
    return std::string("error: ") + e.what();
  } catch (const SimulationError& e) {
    return std::string("diverged: ") + e.what();
  }
}

/// The first line where a and b differ, or "" if they are equal.
std::string first_difference(const std::string& a, const std::string& b) {
  std::istringstream sa(a);
  std::istringstream sb(b);
  std::string la;
  std::string lb;
  for (int line = 1; std::getline(sa, la) && std::getline(sb, lb); ++line) {
    if (la != lb) return fmt::format("line {}: {} | {}", line, la, lb);
  }
  return a == b ? "" : "one is longer";
}

TEST(ScenarioDocument, ReadsOverriddenSectionsAndSharesTheOthersAsParseScenario) {
  // read(o, false) copies only the top-level sections that o writes and reads the others in
  // the document's own tree: each set below, read in turn from one document, gives what
  // parse_scenario gives. Sets that fail between valid ones would show a tree left changed by a
  // read; the repeated sets, results kept from an earlier read (reference check included).
  const std::vector<std::vector<std::string>> override_sets = {
      {"object.length=0.203"},
      {"runs.joint_space.kp=[1, 2, 3, 4, 5, 6]", "object.length=0.199"},
      {"arms.arm2.links[1].mass=11", "arms[0].links[0].inertia=0.3"},
      {"arms.arm2.base=[3, 0, 0]"},  // unreachable: an error
      {"arms[0].links[0].mass=-1"},  // invalid mass: an error
      {"object.length=0.203"},
      {"task.absolute_position.goal=[0.25, 0.45]"},
      {"simulation.control_period=1.0e-3", " object.length = 0.2015 "},
      {"initial.arm1.dq=[0.1, 0, 0]"},  // a section the file lacks
      {"runs.gravity_only.kp=[1, 2]"},  // a key that run does not take: an error
      {"runs.joint_space=~"},           // a run replaced by null: an error
      {"nonsense.key=1"},               // an unknown section: an error
      {"object.length"},                // no value: an error
      {"[0].length=1"},                 // starts with an index: an error
      {"simulation.duration=0.5"},
      {},
      {"object.length=0.203"},
  };
  const ScenarioDocument document(kBase, "test.yaml");
  int errors = 0;
  for (const auto& overrides : override_sets) {
    const std::string expected =
        simulated([&] { return parse_scenario(kBase, "test.yaml", overrides); });
    EXPECT_EQ(
        first_difference(simulated([&] { return document.read(overrides, false); }), expected), "")
        << ::testing::PrintToString(overrides);
    errors += expected.rfind("error: ", 0) == 0 ? 1 : 0;
  }
  EXPECT_EQ(errors, 7);  // the sets marked as errors above are errors
}

TEST(ScenarioDocument, RandomOverrideSetsReadAsParseScenarioReadsThem) {
  // 100 sets of 1 to 3 overrides drawn from valid and invalid ones over every section, read in
  // turn from one document: each gives what parse_scenario gives (2 ms of every run simulated,
  // or the same error), whatever the sets before it changed or failed on.
  const std::vector<std::string> pool = {
      "object.length=0.203",
      "object.length=0.199",
      "object.model_length=0.201",
      "object.stiffness=[2.0e5, 1.0e5, 1.0e5]",
      "object.length=-1",
      "object=~",
      "arms.arm1.links[2].mass=6",
      "arms[1].links[0].damping=3",
      "arms.arm2.elbow=negative",
      "arms[0].base=[0.01, 0, 0]",
      "arms[5].base=[0, 0, 0]",
      "arms.arm1.links=[]",
      "task.relative_distance=0.21",
      "task.absolute_position.duration=1.5",
      "task.inversion=clik",
      "task.nonsense=1",
      "simulation.duration=0.5",
      "simulation.integrator=dopri5",
      "simulation.control_period=1.0e-4",
      "simulation.tolerance=0",
      "runs.joint_space.kp=[1, 2, 3, 4, 5, 6]",
      "runs.object_space.kd=[1, 2, 3]",
      "runs.gravity_only.controller=joint_space",
      "runs.extra.controller=gravity",
      "gravity=[0, -9.7]",
      "initial.arm2.dq=[0, 0.1, 0]",
      "initial.arm3.q=[0, 0, 0]",
      "space=spatial",
  };
  std::mt19937 rng(20261221);
  std::uniform_int_distribution<std::size_t> pick(0, pool.size() - 1);
  std::uniform_int_distribution<int> count(1, 3);
  const ScenarioDocument document(kBase, "test.yaml");
  // Read without overrides after each set: the document itself must be left as it was.
  const std::vector<std::string> none;
  const std::string pristine =
      simulated([&] { return parse_scenario(kBase, "test.yaml", none); }, 0.002);
  int errors = 0;
  for (int k = 0; k < 100; ++k) {
    std::vector<std::string> overrides;
    for (int j = count(rng); j > 0; --j) overrides.push_back(pool[pick(rng)]);
    const std::string expected =
        simulated([&] { return parse_scenario(kBase, "test.yaml", overrides); }, 0.002);
    ASSERT_EQ(first_difference(simulated([&] { return document.read(overrides, false); }, 0.002),
                               expected),
              "")
        << "set " << k << ": " << ::testing::PrintToString(overrides);
    ASSERT_EQ(
        first_difference(simulated([&] { return document.read(none, false); }, 0.002), pristine),
        "")
        << "after set " << k << ": " << ::testing::PrintToString(overrides);
    errors += expected.rfind("error: ", 0) == 0 ? 1 : 0;
  }
  // Both kinds were drawn often.
  EXPECT_GT(errors, 20);
  EXPECT_LT(errors, 80);
}

}  // namespace
}  // namespace coop
