// A run's own model (docs/scenario.md, "A run's own model"): `runs.<name>.model` sets, for that
// run only, what its controllers believe, exactly as the file's model keys would; the plant and
// the other runs stay the file's; its errors point at the run's keys.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "coop/io/health.hpp"
#include "coop/io/results.hpp"
#include "coop/io/scenario.hpp"
#include "support/text.hpp"

namespace coop {
namespace {

const std::string kScenarios = std::string(COOP_SOURCE_DIR) + "/scenarios/";

std::string read_text(const std::string& path) { return test::file_text(path); }

const RunSpec& run_named(const Scenario& sc, const std::string& name) {
  for (const RunSpec& r : sc.runs) {
    if (r.name == name) return r;
  }
  ADD_FAILURE() << "no run " << name;
  return sc.runs.front();
}

// The shipped `file` with one more run, `believed: {controller: gravity, model: <model>}`, last.
Scenario with_run(const std::string& file, const std::string& model,
                  const std::vector<std::string>& overrides = {}) {
  const std::string path = kScenarios + file;
  return parse_scenario(
      read_text(path) + "  believed: {controller: gravity, model: " + model + "}\n", path,
      overrides);
}

Scenario paper_with(const std::string& model) { return with_run("paper.yaml", model); }

// The bodies' masses of every arm of a planar model, stacked.
std::vector<double> masses(const SystemModel& model) {
  std::vector<double> out;
  for (const auto& arm : model.arms) {
    for (const auto& body : arm.bodies) out.push_back(body.mass);
  }
  return out;
}

// Catches: a run key written to another arm (the index), to the plant, or into the file's tree
// (the other runs would see it); the run's start not following its model.
TEST(RunModel, PaperFormEqualsTheFilesOwnModelKeys) {
  const Scenario sc = paper_with("{object: {length: 0.201}, arms: {arm2: {mass_scale: 1.1}}}");
  const Scenario file = load_scenario(
      kScenarios + "paper.yaml", {"object.model_length=0.201", "arms[1].model.mass_scale=1.1"});
  const RunSpec& run = run_named(sc, "believed");
  ASSERT_TRUE(run.model);
  EXPECT_EQ(run.model_keys, (std::vector<std::string>{"arms[1].model.mass_scale=1.1",
                                                      "object.model_length=0.201"}));
  const SimulationSetup own = sc.simulation_setup(run);
  const SimulationSetup expected = file.simulation_setup();
  EXPECT_EQ(own.controller.model.object.length, 0.201);
  EXPECT_EQ(masses(own.controller.model), masses(expected.controller.model));
  EXPECT_NE(masses(own.controller.model), masses(sc.model));  // arm2's, not arm1's
  // q̄(0) (the paper's task is at the hands: the same start), bit for bit
  EXPECT_EQ(initial_state(own), initial_state(expected));
  // the plant and the other runs keep the file's
  EXPECT_EQ(own.plant.object.length, 0.201);
  EXPECT_EQ(masses(own.plant), masses(sc.plant));
  EXPECT_EQ(sc.model.object.length, 0.200);
  const RunSpec& other = run_named(sc, "object_space");
  EXPECT_FALSE(other.model);
  EXPECT_EQ(sc.simulation_setup(other).controller.model.object.length, 0.200);
  EXPECT_EQ(masses(sc.simulation_setup(other).controller.model), masses(sc.model));
}

// Catches: the recording, or the health verdict's model error, taken from the file's model for a
// run with its own.
TEST(RunModel, SpatialRunRecordsAsTheFileWithItsKeys) {
  const std::string path = kScenarios + "dual_arm_box.yaml";
  const std::vector<std::string> short_run = {"simulation.duration=0.2"};
  std::vector<std::string> with_run = short_run;
  with_run.push_back(
      "runs.joint_space_ff.model={object: {mass: 3.6, grasps: [{xyz: [-0.098, 0.001, 0.05], rpy: "
      "[3.141592653589793, 0, 0]}, {xyz: [0.1, 0, 0.05], rpy: [3.141592653589793, 0, "
      "3.141592653589793]}]}, arms: {right: {mass_scale: 0.9}}}");
  std::vector<std::string> at_file = short_run;
  for (const char* o :
       {"object.model.mass=3.6",
        "object.model.grasps=[{xyz: [-0.098, 0.001, 0.05], rpy: [3.141592653589793, 0, 0]}, {xyz: "
        "[0.1, 0, 0.05], rpy: [3.141592653589793, 0, 3.141592653589793]}]",
        "arms.right.model.mass_scale=0.9"}) {
    at_file.emplace_back(o);
  }
  const Scenario sc = load_scenario(path, with_run);
  const Scenario file = load_scenario(path, at_file);
  const RunSpec& run = run_named(sc, "joint_space_ff");
  ASSERT_TRUE(run.model);
  const Recording own = simulate(sc.spatial_simulation_setup(run), run.controller);
  const Recording expected =
      simulate(file.spatial_simulation_setup(), run_named(file, "joint_space_ff").controller);
  EXPECT_EQ(to_csv(own), to_csv(expected));
  EXPECT_NE(to_csv(own), to_csv(simulate(sc.spatial_simulation_setup(), run.controller)));
  // the grasp error 2 mm → 2.2 mm (x and y): 5000 N/m × 2.236e-3 m
  const double f_own = health_inputs(sc, run).model_error_force;
  EXPECT_EQ(f_own, health_inputs(file).model_error_force);
  EXPECT_NEAR(f_own, 5000.0 * std::hypot(2e-3, 1e-3), 1e-9);
  EXPECT_NEAR(health_inputs(sc).model_error_force, 5000.0 * 2e-3, 1e-9);
}

// Catches: a sweep's point (ScenarioDocument, its section-wise read) losing the run's model.
TEST(RunModel, ADocumentReadsTheRunModelAsTheLoaderDoes) {
  const std::string path = kScenarios + "paper.yaml";
  const ScenarioDocument doc(read_text(path), path);
  for (const bool text : {true, false}) {
    const Scenario sc = doc.read({"runs.joint_space.model.object.length=0.2005"}, text);
    const RunSpec& run = run_named(sc, "joint_space");
    ASSERT_TRUE(run.model);
    EXPECT_EQ(sc.simulation_setup(run).controller.model.object.length, 0.2005);
    EXPECT_EQ(sc.model.object.length, 0.200);
  }
}

void expect_error_at(const std::string& file, const std::string& model, const std::string& key,
                     const std::string& part) {
  const std::string text = read_text(kScenarios + file);
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  try {
    with_run(file, model);
    ADD_FAILURE() << "loaded: " << model;
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(e.message().find(part), std::string::npos) << e.what();
  }
}

// Catches: errors of the run's keys reported at the file's key they stand for (or at no line).
TEST(RunModel, ErrorsNameTheRunsKeyAndLine) {
  expect_error_at("paper.yaml", "{arms: {arm2: {mass_scale: -1}}}",
                  "runs.believed.model.arms.arm2.mass_scale", "expected a number > 0");
  expect_error_at("paper.yaml", "{arms: {arm3: {mass_scale: 1}}}", "runs.believed.model.arms.arm3",
                  "unknown arm 'arm3'; arms are: arm1, arm2");
  expect_error_at("paper.yaml", "{arms: {arm1: {stick: [0.1, 0, 0]}}}",
                  "runs.believed.model.arms.arm1.stick", "object-space form");
  expect_error_at("paper.yaml", "{object: {mass: 2}}", "runs.believed.model.object.mass",
                  "does not belong to an elastic object");
  expect_error_at("paper.yaml", "{joints: 1}", "runs.believed.model.joints", "joints");
  expect_error_at("dual_arm_box.yaml", "{object: {length: 0.3}}",
                  "runs.believed.model.object.length", "does not belong to a rigid object");
  // grasps the arms cannot reach: the task's reach check, at the run's key
  expect_error_at("dual_arm_box.yaml",
                  "{object: {grasps: [{xyz: [-2.0, 0, 0.05]}, {xyz: [2.0, 0, 0.05]}]}}",
                  "runs.believed.model.object.grasps", "cannot reach");
}

}  // namespace
}  // namespace coop
