// Scenario arms given by a URDF (docs/scenario.md): `urdf:` relative to the scenario file,
// `tip:`, `tool:`, `base: {xyz, rpy}`; gravity with 2 or 3 numbers. The paper's arm as URDF
// (robots/paper_3r.urdf) must give the paper's numbers.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/arm/planar_chain.hpp"
#include "coop/io/scenario.hpp"
#include "coop/sim/simulator.hpp"

namespace coop {
namespace {

namespace fs = std::filesystem;

const std::string kPaper = std::string(COOP_SOURCE_DIR) + "/scenarios/paper.yaml";
const std::string kRobots = std::string(COOP_SOURCE_DIR) + "/robots";

std::string read(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// scenarios/paper.yaml with both arms' `base` + `links` replaced by `arm_yaml(i)`.
std::string paper_with(const std::string& arm1, const std::string& arm2) {
  std::string text = read(kPaper);
  const std::string links =
      "    links:                          # base to tip\n"
      "      - {length: 0.4, com: 0.2,  mass: 15, inertia: 0.228, damping: 1.5}\n"
      "      - {length: 0.3, com: 0.15, mass: 10, inertia: 0.080, damping: 1.5}\n"
      "      - {length: 0.2, com: 0.1,  mass: 5,  inertia: 0.019, damping: 1.5}\n";
  text = replace(text, "    base: [0.0, 0.0, 0.0]           # x [m], y [m], angle [rad]\n", "");
  text = replace(text, links, arm1);
  text = replace(text, "    base: [0.6, 0.0, 0.0]\n", "");
  text = replace(text, replace(links, "                          # base to tip", ""), arm2);
  return text;
}

// A folder holding the scenario text and a copy of the paper's URDF (so that `urdf:` is
// resolved relative to the scenario file, not to the working directory).
class UrdfScenario : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() /
        ("coop_urdf_scenario_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_ / "robots");
    fs::copy_file(kRobots + "/paper_3r.urdf", dir_ / "robots" / "paper_3r.urdf",
                  fs::copy_options::overwrite_existing);
    fs::copy_file(kRobots + "/ur5e.urdf", dir_ / "robots" / "ur5e.urdf",
                  fs::copy_options::overwrite_existing);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Scenario load(const std::string& text, const std::vector<std::string>& overrides = {}) {
    const fs::path file = dir_ / "scenario.yaml";
    std::ofstream(file) << text;
    return load_scenario(file.string(), overrides);
  }
  ScenarioError error(const std::string& text) {
    try {
      load(text);
    } catch (const ScenarioError& e) {
      return e;
    }
    ADD_FAILURE() << "no ScenarioError";
    return ScenarioError("", 0, 0, "", "");
  }

  fs::path dir_;
};

const std::string kUrdfArm1 =
    "    urdf: robots/paper_3r.urdf\n"
    "    tip: tip\n";
const std::string kUrdfArm2 =
    "    urdf: robots/paper_3r.urdf\n"
    "    tip: tip\n"
    "    base: {xyz: [0.6, 0.0, 0.0], rpy: [0.0, 0.0, 0.0]}\n";

TEST_F(UrdfScenario, PaperArmAsUrdfIsThePlanarArmTo1e12) {
  const Scenario links = load_scenario(kPaper);
  const Scenario urdf = load(paper_with(kUrdfArm1, kUrdfArm2));
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int i = 0; i < 2; ++i) {
    const ChainModel<Planar>& a = links.plant.arms[static_cast<std::size_t>(i)];
    const ChainModel<Planar>& b = urdf.plant.arms[static_cast<std::size_t>(i)];
    ASSERT_EQ(b.nq(), 3);
    EXPECT_EQ(b.name, a.name);
    ChainData<Planar> da(a), db(b);
    for (int trial = 0; trial < 100; ++trial) {
      Eigen::VectorXd q(3), dq(3), tau(3);
      for (int k = 0; k < 3; ++k) {
        q[k] = u(rng);
        dq[k] = u(rng);
        tau[k] = 10.0 * u(rng);
      }
      forward_kinematics(a, da, q);
      forward_kinematics(b, db, q);
      EXPECT_LE((da.X_W_tip.p - db.X_W_tip.p).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LE((crba(a, da) - crba(b, db)).cwiseAbs().maxCoeff(), 1e-12);
      const Vector2 g(0.0, -9.81);
      EXPECT_LE((compute_bias(a, da, dq, g) - compute_bias(b, db, dq, g)).cwiseAbs().maxCoeff(),
                1e-12);
      EXPECT_LE((forward_dynamics(a, da, dq, tau, g) - forward_dynamics(b, db, dq, tau, g))
                    .cwiseAbs()
                    .maxCoeff(),
                1e-12);
    }
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(b.joints[static_cast<std::size_t>(k)].damping, 1.5);
    }
  }
}

TEST_F(UrdfScenario, PaperArmAsUrdfGivesThePapersInternalForce) {
  // Fixed-step RK4 (no step-size decisions that round-off could flip): the whole h_r history of
  // each scheme from the URDF arms equals the links arms' to 1e-9 N.
  const std::vector<std::string> rk4 = {"simulation.integrator=rk4", "simulation.step=1e-5",
                                        "simulation.duration=0.3", "simulation.output_step=0.01"};
  const Scenario links = load_scenario(kPaper, rk4);
  const Scenario urdf = load(paper_with(kUrdfArm1, kUrdfArm2), rk4);
  for (std::size_t r = 0; r < links.runs.size(); ++r) {
    const Recording a = simulate(links.simulation_setup(), links.runs[r].controller);
    const Recording b = simulate(urdf.simulation_setup(), urdf.runs[r].controller);
    ASSERT_EQ(a.rows(), b.rows());
    double worst = 0.0;
    for (const char* c : {"h_r_fx", "h_r_fy", "h_r_m"}) {
      const std::vector<double> x = a.column_values(c);
      const std::vector<double> y = b.column_values(c);
      for (std::size_t k = 0; k < x.size(); ++k) worst = std::max(worst, std::abs(x[k] - y[k]));
    }
    EXPECT_LE(worst, 1e-9) << links.runs[r].name;
  }
}

TEST_F(UrdfScenario, Gravity3NumbersActsInThePlane) {
  const std::string text = paper_with(kUrdfArm1, kUrdfArm2);
  const Scenario in_plane =
      load(replace(text, "gravity: [0.0, -9.81]", "gravity: [0.0, -9.81, 0.0]"));
  EXPECT_EQ(in_plane.plant.gravity, Vector2(0.0, -9.81));
  EXPECT_EQ(in_plane.model.gravity, Vector2(0.0, -9.81));
  // Along z, across the plane of motion: no planar gravity.
  const Scenario across =
      load(replace(text, "gravity: [0.0, -9.81]", "gravity: [0.0, 0.0, -9.81]"));
  EXPECT_EQ(across.plant.gravity, Vector2(0.0, 0.0));
  const ScenarioError e = error(replace(text, "gravity: [0.0, -9.81]", "gravity: [1, 2, 3, 4]"));
  EXPECT_EQ(e.key(), "gravity");
  EXPECT_NE(e.message().find("2 values (g_x, g_y) or 3 values"), std::string::npos) << e.what();
}

TEST_F(UrdfScenario, BadUrdfArmsNameTheKeyAndTheFile) {
  {
    const ScenarioError e = error(paper_with("    urdf: robots/none.urdf\n", kUrdfArm2));
    EXPECT_EQ(e.key(), "arms[0].urdf") << e.what();
    EXPECT_NE(e.message().find("none.urdf"), std::string::npos) << e.what();
  }
  {
    // A spatial arm: its joints do not turn about z.
    const ScenarioError e =
        error(paper_with("    urdf: robots/ur5e.urdf\n    tip: tool0\n", kUrdfArm2));
    EXPECT_EQ(e.key(), "arms[0].urdf") << e.what();
    EXPECT_NE(e.message().find("x-y plane"), std::string::npos) << e.what();
    EXPECT_NE(e.message().find("ur5e.urdf"), std::string::npos) << e.what();
  }
  {
    const ScenarioError e = error(paper_with(
        kUrdfArm1 + "    links:\n      - {length: 0.4, com: 0.2, mass: 15, inertia: 0.2}\n",
        kUrdfArm2));
    EXPECT_EQ(e.key(), "arms[0].urdf") << e.what();
    EXPECT_NE(e.message().find("either links or urdf"), std::string::npos) << e.what();
  }
  {
    const ScenarioError e =
        error(paper_with("    urdf: robots/paper_3r.urdf\n    base: [0.1, 0.0, 0.0]\n", kUrdfArm2));
    EXPECT_EQ(e.key(), "arms[0].base") << e.what();
    EXPECT_NE(e.message().find("{xyz"), std::string::npos) << e.what();
  }
  {
    const ScenarioError e =
        error(paper_with("    urdf: robots/paper_3r.urdf\n    tip: link9\n", kUrdfArm2));
    EXPECT_EQ(e.key(), "arms[0].tip") << e.what();  // the key that names the missing link
    EXPECT_NE(e.message().find("link9"), std::string::npos) << e.what();
  }
}

TEST_F(UrdfScenario, ToolAndBaseRotationMoveTheTip) {
  // A tool 0.05 m further along the hand and the same arm: arm 1's reach grows by 0.05 m.
  const Scenario plain = load(paper_with(kUrdfArm1, kUrdfArm2));
  const Scenario tooled =
      load(paper_with(kUrdfArm1 + "    tool: {xyz: [0.05, 0.0, 0.0]}\n", kUrdfArm2),
           {"task.inversion=clik"});
  EXPECT_NEAR(chain_reach(tooled.plant.arms[0]) - chain_reach(plain.plant.arms[0]), 0.05, 1e-15);
  // A base turned about z by yaw: θ_0 = yaw.
  const Scenario turned = load(
      paper_with(kUrdfArm1, replace(kUrdfArm2, "rpy: [0.0, 0.0, 0.0]", "rpy: [0.0, 0.0, 0.25]")),
      {"task.inversion=clik"});
  EXPECT_NEAR(turned.plant.tip_angle_offsets[1], 0.25, 1e-15);
}

}  // namespace
}  // namespace coop

namespace coop {
namespace {

// A results folder's scenario.yaml must load from that folder: relocated_text() rewrites the
// relative urdf: paths (the shipped dual-arm scenario, whose arms are ../robots/panda.urdf) and
// keeps every other byte, comments included; a scenario without URDF arms is returned as is.
TEST(RelocatedText, ScenarioLoadsAgainFromAnotherFolder) {
  namespace fs = std::filesystem;
  const std::string path = std::string(COOP_SOURCE_DIR) + "/scenarios/dual_arm_box.yaml";
  const Scenario sc = load_scenario(path);
  const fs::path dir = fs::temp_directory_path() / "coop_relocated_text_test" / "deeper";
  fs::create_directories(dir);
  const std::string text = relocated_text(sc, dir);
  EXPECT_NE(text, sc.text);
  EXPECT_EQ(sc.text.find("urdf: ../robots/panda.urdf"), sc.text.find("urdf: "));
  EXPECT_EQ(text.find("../robots/panda.urdf"), std::string::npos);
  // Only the paths changed: the text outside them (here the first comment line) is kept.
  EXPECT_EQ(text.substr(0, text.find('\n')), sc.text.substr(0, sc.text.find('\n')));
  {
    std::ofstream out(dir / "scenario.yaml");
    out << text;
  }
  const Scenario again = load_scenario((dir / "scenario.yaml").string());
  ASSERT_TRUE(again.is_spatial());
  ASSERT_EQ(again.spatial->plant.n_arms(), sc.spatial->plant.n_arms());
  for (int i = 0; i < sc.spatial->plant.n_arms(); ++i) {
    const auto a = static_cast<std::size_t>(i);
    EXPECT_EQ(again.spatial->plant.arms[a].nq(), sc.spatial->plant.arms[a].nq());
    EXPECT_EQ(again.spatial->plant.arms[a].base.p, sc.spatial->plant.arms[a].base.p);
  }
  // Relocating the relocated text to its own folder changes nothing.
  EXPECT_EQ(relocated_text(again, dir), text);
  fs::remove_all(dir.parent_path());

  const Scenario paper = load_scenario(std::string(COOP_SOURCE_DIR) + "/scenarios/paper.yaml");
  EXPECT_EQ(relocated_text(paper, fs::temp_directory_path()), paper.text);
}

}  // namespace
}  // namespace coop
