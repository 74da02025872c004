// The paper's task on two redundant 4-link arms (scenarios/redundant_4link.yaml), through CLIK:
// issue 8 (b). The object must not see a twist, and every scheme must track.

#include <gtest/gtest.h>

#include <cmath>

#include "coop/io/results.hpp"
#include "coop/io/scenario.hpp"
#include "coop/sim/simulator.hpp"

namespace coop {
namespace {

const std::string kFourLink = std::string(COOP_SOURCE_DIR) + "/scenarios/redundant_4link.yaml";

SimulationSetup setup_of(const Scenario& sc) {
  SimulationSetup setup;
  setup.plant = sc.plant;
  setup.controller = sc.controller_setup();
  setup.options = sc.simulation;
  return setup;
}

TEST(RedundantArms, EverySchemeStartsAtTheModellingErrorAndTracks) {
  const Scenario sc = load_scenario(kFourLink);
  const SimulationSetup setup = setup_of(sc);
  // Tracking max measured (4 s, radau 1e-8): 0.276 mm, 0.080 mm, 0.030 mm for schemes 1–3;
  // bounds 2× those. Before the angle wrap the object spun and errors were 16–56 cm.
  const double bound[] = {0.55e-3, 0.16e-3, 0.06e-3};
  ASSERT_EQ(sc.runs.size(), 3u);
  for (std::size_t i = 0; i < sc.runs.size(); ++i) {
    SimulationStats stats;
    const Recording rec = simulate(setup, sc.runs[i].controller, &stats);
    const RunSummary s = summarize(sc.runs[i].name, "", rec, stats);
    // 1 mm of modelling error on k = 1e5 N/m: 100 N of compression, to the inversion's accuracy.
    EXPECT_NEAR(s.h_r_initial.x(), -100.0, 1e-6) << sc.runs[i].name;
    EXPECT_NEAR(s.h_r_initial.head<2>().norm(), 100.0, 1e-6) << sc.runs[i].name;
    EXPECT_LT(s.tracking_max, bound[i]) << sc.runs[i].name;
    EXPECT_LT(s.tracking_max, 1e-3) << sc.runs[i].name;
  }
}

TEST(RedundantArms, ElbowSeedsChooseTheBranchAndChangeTheResult) {
  const Scenario down = load_scenario(kFourLink);
  const Scenario up = load_scenario(kFourLink, {"arms.arm1.elbow=positive"});
  EXPECT_EQ(down.branches[0].at_start, Elbow::kNegative);
  EXPECT_EQ(up.branches[0].at_start, Elbow::kPositive);
  const Eigen::VectorXd q_down = initial_state(setup_of(down));
  const Eigen::VectorXd q_up = initial_state(setup_of(up));
  // Arm 1's reference differs (by the elbow), arm 2's is the same.
  EXPECT_GT((q_down.head(4) - q_up.head(4)).cwiseAbs().maxCoeff(), 0.5);
  EXPECT_LT((q_down.segment(4, 4) - q_up.segment(4, 4)).cwiseAbs().maxCoeff(), 1e-12);
  // Both are solutions: the object starts at the modelling error either way.
  for (const Scenario* sc : {&down, &up}) {
    const SimulationSetup setup = setup_of(*sc);
    SystemData data(setup.plant);
    plant_kinematics(setup.plant, data, initial_state(setup));
    EXPECT_NEAR(data.wrenches.h_1.head<2>().norm(), 100.0, 1e-6);
    EXPECT_NEAR(data.wrenches.h_2.head<2>().norm(), 100.0, 1e-6);
  }
}

}  // namespace
}  // namespace coop
