// End-to-end tests of `coop analyze`: the table, analysis.json, and bad input (exit 2, no file).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kPaper = std::string(COOP_SOURCE_DIR) + "/scenarios/paper.yaml";

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("coop_analyze_test_" + name);
  fs::remove_all(d);
  return d;
}

TEST(AnalyzeCli, WritesAnalysisJsonAndPrintsTheTable) {
  const fs::path dir = fresh_dir("paper");
  const auto r = coop::test::run_cli("analyze " + kPaper + " --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* name : {"object_space", "joint_space", "object_space_task_spec", "wrote"}) {
    EXPECT_NE(r.out.find(name), std::string::npos) << name << "\n" << r.out;
  }
  std::ifstream in(dir / "analysis.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["runs"].size(), 3u);
  EXPECT_EQ(j["instants"], (std::vector<double>{0.0, 1.0, 4.0}));
  EXPECT_EQ(j["period"], 1e-3);
  // No temporary left behind.
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename(), "analysis.json");
  }
}

TEST(AnalyzeCli, SelectsRunsInstantsAndPeriod) {
  const fs::path dir = fresh_dir("select");
  const auto r = coop::test::run_cli("analyze " + kPaper + " --run joint_space --at 0,0.5 "
                                     "--period 2e-5 --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(dir / "analysis.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_EQ(j["runs"].size(), 1u);
  EXPECT_EQ(j["instants"], (std::vector<double>{0.0, 0.5}));
  EXPECT_EQ(j["runs"]["joint_space"]["gain_scale"]["period"], 2e-5);
}

TEST(AnalyzeCli, BadInputExitsTwoNamingTheOptionAndWritesNothing) {
  const fs::path dir = fresh_dir("bad");
  struct Case {
    std::string args;
    std::string expected;
  };
  for (const Case& c : {Case{"--at 0,5", "--at"}, Case{"--at -1", "--at"},
                        Case{"--at 0,abc", "--at"}, Case{"--period 0", "--period"},
                        Case{"--period=-1e-3", "--period"}, Case{"--run nope", "--run"}}) {
    const auto r =
        coop::test::run_cli("analyze " + kPaper + " " + c.args + " --out " + dir.string());
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.expected), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_FALSE(fs::exists(dir / "analysis.json")) << c.args;
  }
  const auto missing = coop::test::run_cli("analyze /nonexistent.yaml --out " + dir.string());
  EXPECT_EQ(missing.code, 2) << missing.out;
}

}  // namespace
