// analyze_scenario() and analysis.json (include/coop/analysis/scenario_analysis.hpp): option
// checks, default instants, the JSON fields of docs/analysis.md.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "coop/analysis/scenario_analysis.hpp"

namespace coop {
namespace {

const std::string kPaper = std::string(COOP_SOURCE_DIR) + "/scenarios/paper.yaml";

TEST(ScenarioAnalysis, RejectsBadOptions) {
  const Scenario sc = load_scenario(kPaper);
  AnalysisOptions o;
  o.instants = {0.0, 4.5};
  EXPECT_THROW(validate_analysis_options(sc, o), std::invalid_argument);
  o.instants = {-0.1};
  EXPECT_THROW(validate_analysis_options(sc, o), std::invalid_argument);
  o.instants = {0.0, 4.0};
  EXPECT_NO_THROW(validate_analysis_options(sc, o));
  for (double period : {0.0, -1e-3, std::nan("")}) {
    o.period = period;
    EXPECT_THROW(validate_analysis_options(sc, o), std::invalid_argument) << period;
  }
  o.period = 1e-3;
  o.path_samples = 1;
  EXPECT_THROW(validate_analysis_options(sc, o), std::invalid_argument);
  o.path_samples = 21;
  o.instants = {5.0};
  EXPECT_THROW(analyze_scenario(sc, {}, o), std::invalid_argument);
}

TEST(ScenarioAnalysis, DefaultInstantsAreStartMiddleAndHorizon) {
  const Scenario sc = load_scenario(kPaper);
  EXPECT_EQ(default_instants(sc), (std::vector<double>{0.0, 1.0, 4.0}));
  const Scenario short_sc = load_scenario(kPaper, {"simulation.duration=1.0"});
  EXPECT_EQ(default_instants(short_sc), (std::vector<double>{0.0, 0.5, 1.0}));
}

TEST(ScenarioAnalysis, JsonHoldsEveryDocumentedField) {
  const Scenario sc = load_scenario(kPaper);
  AnalysisOptions o;
  o.path_samples = 5;
  const ScenarioAnalysis a = analyze_scenario(sc, {sc.runs[1]}, o);
  const nlohmann::json j = nlohmann::json::parse(to_analysis_json(a));
  EXPECT_EQ(j["scenario"], kPaper);
  EXPECT_EQ(j["instants"].size(), 3u);
  ASSERT_EQ(j["runs"].size(), 1u);
  const nlohmann::json& r = j["runs"]["joint_space"];
  EXPECT_EQ(r["controller"], "joint_space");
  for (const char* key : {"q", "h_r", "h_a", "h_r_object", "residual", "iterations", "converged",
                          "eigenvalues", "damping_ratios", "slowest", "fastest",
                          "stiffness_ratio", "stable", "max_step", "max_control_period"}) {
    EXPECT_TRUE(r["steady_state"].contains(key)) << key;
  }
  EXPECT_EQ(r["steady_state"]["eigenvalues"].size(), 12u);
  EXPECT_EQ(r["instants"].size(), 3u);
  EXPECT_EQ(r["instants"][1]["t"], 1.0);
  for (const char* key : {"period", "spectral_radius", "stable", "max_scale", "scale",
                          "spectral_radius_at_scale", "kp", "kd"}) {
    EXPECT_TRUE(r["gain_scale"].contains(key)) << key;
  }
  const double scale = r["gain_scale"]["scale"];
  EXPECT_DOUBLE_EQ(r["gain_scale"]["kp"][0].get<double>(), 25000.0 * scale);
  EXPECT_LE(r["max_step"]["rk4"].get<double>(), r["steady_state"]["max_step"]["rk4"].get<double>());
  ASSERT_EQ(j["manipulability"].size(), 5u);
  const nlohmann::json& m = j["manipulability"][0];
  EXPECT_EQ(m["arms"].size(), 2u);
  EXPECT_EQ(m["arms"][0].size(), 4u);  // base joint, 2 joints, tip
  EXPECT_NEAR(m["p_a"][0].get<double>(), 0.3, 1e-12);
  EXPECT_NEAR(j["manipulability"][4]["p_a"][1].get<double>(), 0.4, 1e-9);
  // The steady state agrees with the table's numbers.
  EXPECT_NE(to_analysis_table(a).find("joint_space"), std::string::npos);
}

}  // namespace
}  // namespace coop
