// Sweep files: the Cartesian grid, spaced values, scale axes, Monte Carlo draws that depend only
// on (seed, sample, key), and every refused file at its file:line:column.

#include "coop/sweep/sweep_spec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "coop/io/scenario.hpp"
#include "sweep/sweep_fixture.hpp"

namespace coop {
namespace {

SweepSpec parse(const std::string& body) {
  return parse_sweep("scenario: " + test::kPaperScenario + "\n" + body, "s.yaml");
}

// "s.yaml:<line>:<column>: <key>: <message>" of the error parse() throws.
std::string error_of(const std::string& body) {
  try {
    parse(body);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SweepSpec, GridIsACartesianProductWithTheLastAxisFastest) {
  const SweepSpec s = parse(
      "runs: [joint_space]\n"
      "grid:\n"
      "  object.length: [0.199, 0.201, 0.202]\n"
      "  simulation.integrator: [radau, dopri5]\n");
  ASSERT_EQ(s.point_count(), 6u);
  EXPECT_EQ(s.runs, (std::vector<std::string>{"joint_space"}));
  EXPECT_EQ(s.parameter_names(),
            (std::vector<std::string>{"object.length", "simulation.integrator"}));
  const SweepPoint p = sweep_point(s, 3);
  EXPECT_EQ(p.values, (std::vector<std::string>{"0.201", "dopri5"}));
  EXPECT_EQ(p.overrides, (std::vector<std::string>{"object.length=0.201",
                                                   "simulation.integrator=dopri5"}));
  EXPECT_EQ(sweep_point(s, 4).values[0], "0.202");
  EXPECT_THROW(sweep_point(s, 6), std::out_of_range);
}

TEST(SweepSpec, SpacedValuesHitBothEndsAndReadAsWritten) {
  const SweepSpec s = parse("grid:\n  object.length: {from: 0.197, to: 0.203, num: 13}\n");
  ASSERT_EQ(s.grid[0].values.size(), 13u);
  EXPECT_EQ(s.grid[0].values.front(), "0.197");
  EXPECT_EQ(s.grid[0].values[1], "0.1975");
  EXPECT_EQ(s.grid[0].values[6], "0.2");
  EXPECT_EQ(s.grid[0].values.back(), "0.203");
  EXPECT_EQ(s.runs.size(), 3u);  // every run of the scenario by default
  const SweepSpec g = parse("grid:\n  simulation.tolerance: {from: 1e-10, to: 1e-6, num: 5, "
                            "spacing: log}\n");
  EXPECT_EQ(g.grid[0].values, (std::vector<std::string>{"1e-10", "1e-09", "1e-08", "1e-07",
                                                        "1e-06"}));
  EXPECT_EQ(parse("grid:\n  object.length: {from: 0.2, to: 0.3, num: 1}\n").grid[0].values,
            (std::vector<std::string>{"0.2"}));
}

TEST(SweepSpec, ScaleAxisMultipliesEveryBaseVector) {
  const SweepSpec s = parse(
      "grid:\n"
      "  kp_scale:\n"
      "    values: [0.5, 2]\n"
      "    scale: {runs.joint_space.kp: [2, 2, 2, 2, 2, 4], object.length: 0.1}\n");
  ASSERT_EQ(s.point_count(), 2u);
  EXPECT_EQ(s.parameter_names(), (std::vector<std::string>{"kp_scale"}));
  const SweepPoint p = sweep_point(s, 1);
  EXPECT_EQ(p.values, (std::vector<std::string>{"2"}));
  EXPECT_EQ(p.overrides, (std::vector<std::string>{"runs.joint_space.kp=[4, 4, 4, 4, 4, 8]",
                                                   "object.length=0.2"}));
}

TEST(SweepSpec, MonteCarloDrawsDependOnlyOnSeedSampleAndKey) {
  const SweepSpec s = parse(
      "grid:\n  object.length: [0.199, 0.201]\n"
      "monte_carlo:\n  samples: 3\n  seed: 7\n  parameters:\n"
      "    object.stiffness.0: {distribution: uniform, low: 9.0e4, high: 1.1e5}\n"
      "    arms[0].links[0].mass: {distribution: normal, mean: 15, sigma: 0.5}\n");
  ASSERT_EQ(s.point_count(), 6u);
  // Point 4 is grid point 1 with sample 1, the same draws as point 1 (grid point 0, sample 1).
  const SweepPoint p1 = sweep_point(s, 1);
  const SweepPoint p4 = sweep_point(s, 4);
  EXPECT_EQ(p4.values[0], "0.201");
  EXPECT_EQ(p1.values[1], p4.values[1]);
  EXPECT_EQ(p1.values[2], p4.values[2]);
  EXPECT_NE(sweep_point(s, 0).values[1], p1.values[1]);
  EXPECT_EQ(p1.overrides.back(), "arms[0].links[0].mass=" + p1.values[2]);
  // The same parameter in another file (other keys around it) draws the same numbers.
  const SweepSpec t = parse(
      "monte_carlo:\n  samples: 3\n  seed: 7\n  parameters:\n"
      "    arms[0].links[0].mass: {distribution: normal, mean: 15, sigma: 0.5}\n");
  EXPECT_EQ(sweep_point(t, 1).values[0], p1.values[2]);
}

TEST(SweepSpec, MonteCarloDistributionsHaveTheirMoments) {
  constexpr int kN = 20000;
  const RandomParameter u{"k", Distribution::kUniform, 2.0, 5.0};
  const RandomParameter n{"k", Distribution::kNormal, 1.0, 0.25};
  const RandomParameter l{"k", Distribution::kLogUniform, 1e-3, 1e3};
  double su = 0.0, sn = 0.0, sn2 = 0.0, sl = 0.0;
  for (int i = 0; i < kN; ++i) {
    const double x = monte_carlo_draw(u, 3, static_cast<std::size_t>(i));
    ASSERT_GE(x, 2.0);
    ASSERT_LE(x, 5.0);
    su += x;
    const double y = monte_carlo_draw(n, 3, static_cast<std::size_t>(i));
    sn += y;
    sn2 += (y - 1.0) * (y - 1.0);
    const double z = monte_carlo_draw(l, 3, static_cast<std::size_t>(i));
    ASSERT_GE(z, 1e-3);
    ASSERT_LE(z, 1e3);
    sl += std::log10(z);
  }
  // 5 standard errors: uniform σ = 3/√12, normal σ = 0.25, log10 uniform on [−3, 3] σ = 6/√12.
  const double se = 5.0 / std::sqrt(double{kN});
  EXPECT_NEAR(su / kN, 3.5, se * 3.0 / std::sqrt(12.0));
  EXPECT_NEAR(sn / kN, 1.0, se * 0.25);
  EXPECT_NEAR(std::sqrt(sn2 / kN), 0.25, 0.25 * 0.02);
  EXPECT_NEAR(sl / kN, 0.0, se * 6.0 / std::sqrt(12.0));
  EXPECT_EQ(monte_carlo_draw(n, 3, 17), monte_carlo_draw(n, 3, 17));
  EXPECT_NE(monte_carlo_draw(n, 3, 17), monte_carlo_draw(n, 4, 17));
}

TEST(SweepSpec, BadFilesAreRefusedAtTheirLocation) {
  EXPECT_EQ(error_of("grid:\n  object.lenght: [0.2]\n").rfind("s.yaml:3:3: grid.object.lenght: "
                                                             "'object.lenght' is not a scenario "
                                                             "key: unknown key 'lenght'", 0),
            0u)
      << error_of("grid:\n  object.lenght: [0.2]\n");
  EXPECT_EQ(error_of("grid:\n  object.length: []\n"),
            "s.yaml:3:18: grid.object.length: empty grid: expected at least one value");
  EXPECT_EQ(error_of("grid:\n  object.length: {from: 0.1, to: 0.2, num: 0}\n"),
            "s.yaml:3:44: grid.object.length.num: expected an integer in [1, 1000000], got 0");
  EXPECT_EQ(error_of("monte_carlo:\n  samples: 2\n  parameters:\n"
                     "    object.length: {distribution: normal, mean: 0.2, sigma: -1}\n"),
            "s.yaml:5:61: monte_carlo.parameters.object.length.sigma: expected sigma >= 0, got -1");
  EXPECT_EQ(error_of("grid:\n  object.length: {from: 0.1, to: 0.2, num: 1000}\n"
                     "  simulation.duration: {from: 1, to: 2, num: 1001}\n"),
            "s.yaml:4:24: grid.simulation.duration: the sweep would have more than 1000000 "
            "points");
  EXPECT_EQ(error_of("runs: [joint]\ngrid:\n  object.length: [0.2]\n").rfind(
                "s.yaml:2:8: runs[0]: no run named 'joint'", 0),
            0u);
  EXPECT_EQ(error_of("gird:\n  object.length: [0.2]\n").rfind("s.yaml:2:1: gird: unknown key", 0),
            0u);
  EXPECT_EQ(error_of("runs: [joint_space]\n"),
            "s.yaml:1:1: a sweep needs a grid, a monte_carlo section, or both");
  EXPECT_EQ(error_of("grid:\n  arms.arm3.base: [[0, 0, 0]]\n").rfind(
                "s.yaml:3:3: grid.arms.arm3.base: 'arms.arm3.base' is not a key --set accepts", 0),
            0u);
  // A value the scenario refuses is a point to record as invalid, not a bad sweep file.
  EXPECT_EQ(parse("grid:\n  object.length: [-0.1, 0.2]\n").point_count(), 2u);
}

TEST(SweepSpec, ShardSpecs) {
  EXPECT_EQ(parse_shard("1/2").index, 1);
  EXPECT_EQ(parse_shard("0/1").count, 1);
  EXPECT_THROW(parse_shard("3/2"), std::invalid_argument);
  EXPECT_THROW(parse_shard("2/2"), std::invalid_argument);
  EXPECT_THROW(parse_shard("-1/2"), std::invalid_argument);
  EXPECT_THROW(parse_shard("1/0"), std::invalid_argument);
  EXPECT_THROW(parse_shard("1"), std::invalid_argument);
  EXPECT_THROW(parse_shard("a/b"), std::invalid_argument);
}

TEST(SweepSpec, ScenarioPathIsRelativeToTheSweepFile) {
  const std::string shipped = std::string(COOP_SOURCE_DIR) + "/scenarios/sweeps/object_error.yaml";
  const SweepSpec s = load_sweep(shipped);
  EXPECT_EQ(s.scenario_path, std::string(COOP_SOURCE_DIR) + "/scenarios/paper.yaml");
  EXPECT_EQ(s.point_count(), 13u);
  EXPECT_NE(s.hash(), 0u);
  EXPECT_NO_THROW(load_sweep(std::string(COOP_SOURCE_DIR) + "/scenarios/sweeps/gains.yaml"));
  EXPECT_EQ(load_sweep(std::string(COOP_SOURCE_DIR) + "/scenarios/sweeps/masses_mc.yaml")
                .point_count(),
            200u);
  // 5 control periods x 3 gain scales.
  EXPECT_EQ(load_sweep(std::string(COOP_SOURCE_DIR) + "/scenarios/sweeps/sampling.yaml")
                .point_count(),
            15u);
}

}  // namespace
}  // namespace coop
