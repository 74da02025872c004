// summary.json recomputed from the CSV files next to it (docs/output.md): `coop run` on the
// paper's scenario, then every derived field of every run is recomputed here from the CSV columns,
// and the counters are compared with the same simulation run in this process.
//
// Which wrong code this catches: a summary taken from the wrong row (h_r_final from the row before
// the horizon, h_r_initial after the first step) or the wrong columns (h_a instead of h_r, p_a_ref
// against itself), a signed instead of absolute peak, an RMS over the wrong count or without the
// square root, rows counted with or without the header, counters of another run; and a CSV that
// does not read back to the doubles that were simulated.

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include "planar_arm/kinematics.hpp"
#include "coop/cooperative/task_space.hpp"
#include "coop/io/results.hpp"
#include "coop/io/scenario.hpp"
#include "coop/sim/simulator.hpp"

namespace coop {
namespace {

namespace fs = std::filesystem;

struct Csv {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  std::size_t col(const std::string& name) const {
    const auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end()) throw std::out_of_range("no column " + name);
    return static_cast<std::size_t>(it - columns.begin());
  }
  double at(std::size_t r, const std::string& name) const { return rows[r][col(name)]; }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) out.push_back(cell);
  return out;
}

Csv read_csv(const fs::path& path) {
  std::ifstream in(path);
  Csv csv;
  std::string line;
  if (!std::getline(in, line)) return csv;
  csv.columns = split(line);
  while (std::getline(in, line)) {
    std::vector<double> row;
    for (const std::string& cell : split(line)) {
      char* end = nullptr;
      row.push_back(std::strtod(cell.c_str(), &end));
      EXPECT_EQ(*end, '\0') << "not a number: '" << cell << "' in " << path;
    }
    EXPECT_EQ(row.size(), csv.columns.size()) << path;
    csv.rows.push_back(std::move(row));
  }
  return csv;
}

int run_cli(const std::string& args, std::string& output) {
  const std::string cmd = std::string(COOP_CLI) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  while (pipe != nullptr && fgets(buf.data(), buf.size(), pipe) != nullptr) output += buf.data();
  const int status = pipe != nullptr ? pclose(pipe) : -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// σ_min of the 6 × nq task Jacobian of Eqs. (10)–(14) at the recorded joint angles of one row, by
// a singular value decomposition (the recorder takes √λ_min(J Jᵀ) instead).
double task_sigma_min(const SystemModel& plant, const Csv& csv, std::size_t r) {
  Vector3 x[2];
  std::vector<ArmData> data;
  for (const ArmModel& arm : to_arm_models(plant.arms)) data.emplace_back(arm);
  for (int i = 0; i < 2; ++i) {
    const ArmModel arm = to_arm_model(plant.arms[static_cast<std::size_t>(i)]);
    Eigen::VectorXd q(arm.nq());
    for (int k = 0; k < arm.nq(); ++k) {
      q[k] = csv.at(r, "q_" + arm.name + "_" + std::to_string(k + 1));
    }
    x[i] = forward_kinematics(arm, data[static_cast<std::size_t>(i)], q);
    compute_jacobian(arm, data[static_cast<std::size_t>(i)]);
  }
  TaskJacobian J;
  task_jacobian(x[0], x[1], data[0].J, data[1].J, J);
  return Eigen::JacobiSVD<Eigen::MatrixXd>(Eigen::MatrixXd(J)).singularValues().minCoeff();
}

class SummaryFromCsv : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One folder per process: CTest may run the tests of this suite in parallel processes.
    dir_ = new fs::path(fs::temp_directory_path() /
                        ("coop_summary_from_csv_test_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    std::string out;
    const std::string scenario = std::string(COOP_SOURCE_DIR) + "/scenarios/paper.yaml";
    exit_code_ = run_cli("run " + scenario + " --out " + dir_->string(), out);
    output_ = new std::string(out);
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(*dir_, ec);
    delete dir_;
    delete output_;
  }
  void SetUp() override {
    ASSERT_EQ(exit_code_, 0) << *output_;
    std::ifstream in(*dir_ / "summary.json");
    ASSERT_TRUE(in) << "no summary.json";
    summary_ = nlohmann::ordered_json::parse(in);  // keeps the file order
    scenario_ = load_scenario((*dir_ / "scenario.yaml").string());
  }
  static fs::path* dir_;
  static std::string* output_;
  static int exit_code_;
  nlohmann::ordered_json summary_;
  Scenario scenario_;
};

fs::path* SummaryFromCsv::dir_ = nullptr;
std::string* SummaryFromCsv::output_ = nullptr;
int SummaryFromCsv::exit_code_ = -1;

Vector3 json_vec(const nlohmann::ordered_json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

TEST_F(SummaryFromCsv, EveryRunOfTheScenarioIsSummarised) {
  ASSERT_EQ(summary_["runs"].size(), scenario_.runs.size());
  std::size_t i = 0;
  for (const auto& [name, run] : summary_["runs"].items()) {
    // In the order of the scenario file, with its controller.
    ASSERT_LT(i, scenario_.runs.size());
    EXPECT_EQ(name, scenario_.runs[i].name);
    EXPECT_EQ(run["controller"].get<std::string>(),
              std::string(to_string(scenario_.runs[i].controller.type)));
    EXPECT_TRUE(fs::exists(*dir_ / (name + ".csv"))) << name;
    ++i;
  }
  EXPECT_FALSE(summary_.contains("failed"));
}

TEST_F(SummaryFromCsv, DerivedFieldsEqualTheirRecomputationFromTheCsv) {
  // For the row checks to catch an off-by-one row, some run must differ between neighbouring rows
  // at both ends (joint_space is at rest at T to all digits; object_space is not).
  bool ends_discriminate = false;
  for (const auto& [name, run] : summary_["runs"].items()) {
    SCOPED_TRACE(name);
    const Csv csv = read_csv(*dir_ / (name + ".csv"));
    ASSERT_FALSE(csv.rows.empty());
    const std::size_t n = csv.rows.size(), last = n - 1;

    // rows: the data lines, t = 0 … duration every output_step.
    EXPECT_EQ(run["rows"].get<std::size_t>(), n);
    const long expected_rows =
        std::lround(scenario_.simulation.duration / scenario_.simulation.output_step) + 1;
    EXPECT_EQ(static_cast<long>(n), expected_rows);
    EXPECT_EQ(csv.at(0, "t"), 0.0);
    EXPECT_EQ(csv.at(last, "t"), scenario_.simulation.duration);

    // h_r at t = 0 and t = T, and the per-component peak of |h_r|. The CSV holds the shortest
    // round-trip form of each double and nlohmann::json prints round-trip doubles: equal exactly.
    const Vector3 h0(csv.at(0, "h_r_fx"), csv.at(0, "h_r_fy"), csv.at(0, "h_r_m"));
    const Vector3 hT(csv.at(last, "h_r_fx"), csv.at(last, "h_r_fy"), csv.at(last, "h_r_m"));
    Vector3 peak = Vector3::Zero();
    double sum_sq = 0.0, max_err = 0.0;
    for (std::size_t r = 0; r < n; ++r) {
      peak = peak.cwiseMax(Vector3(std::abs(csv.at(r, "h_r_fx")), std::abs(csv.at(r, "h_r_fy")),
                                   std::abs(csv.at(r, "h_r_m"))));
      const double ex = csv.at(r, "p_a_ref_x") - csv.at(r, "p_a_x");
      const double ey = csv.at(r, "p_a_ref_y") - csv.at(r, "p_a_y");
      sum_sq += ex * ex + ey * ey;
      max_err = std::max(max_err, std::sqrt(ex * ex + ey * ey));
    }
    const Vector3 h1(csv.at(1, "h_r_fx"), csv.at(1, "h_r_fy"), csv.at(1, "h_r_m"));
    const Vector3 hT1(csv.at(last - 1, "h_r_fx"), csv.at(last - 1, "h_r_fy"),
                      csv.at(last - 1, "h_r_m"));
    ends_discriminate = ends_discriminate || (h1 != h0 && hT1 != hT);
    EXPECT_EQ(json_vec(run["h_r_initial"]), h0);
    EXPECT_EQ(json_vec(run["h_r_final"]), hT);
    EXPECT_EQ(json_vec(run["h_r_peak_abs"]), peak);
    // |(h_r_fx, h_r_fy)| at T; a sum of two squares and a square root: equal to within an ulp.
    EXPECT_DOUBLE_EQ(run["h_r_final_force_norm"].get<double>(), std::hypot(hT.x(), hT.y()));
    // RMS over all n samples of |p̄_a − p_a| and its maximum. The sum runs in the same order as
    // the summary's; 4 ulps cover a different but equally ordered rounding.
    EXPECT_DOUBLE_EQ(run["tracking_error_rms"].get<double>(),
                     std::sqrt(sum_sq / static_cast<double>(n)));
    EXPECT_DOUBLE_EQ(run["tracking_error_max"].get<double>(), max_err);

    // Sanity of the recomputation itself: the paper's numbers (README.md): 100 N of compression at
    // the start, sub-millimetre tracking.
    EXPECT_NEAR(h0.x(), -100.0, 1e-9);
    EXPECT_LT(max_err, 1e-3);
    EXPECT_GT(max_err, 1e-6);

    // σ_min of the task Jacobian over the samples, recomputed by SVD from the q columns. The
    // recorder's √λ_min(J Jᵀ) loses accuracy as eps·σ_max²/σ_min² (relative); measured
    // relative difference ≤ 3.2e-13 (σ_min = 0.1336 on all three runs), bound 1e-12.
    double sigma = std::numeric_limits<double>::infinity();
    for (std::size_t r = 0; r < n; ++r) {
      sigma = std::min(sigma, task_sigma_min(scenario_.plant, csv, r));
    }
    const double sigma_json = run["min_task_singular_value"].get<double>();
    EXPECT_NEAR(sigma_json, sigma, 1e-12 * sigma);

    // elbow_at_start: for these 3R arms, the sign of q_<arm>_2 at t = 0 (q(0) = q̄(0)).
    for (const ArmModel& arm : to_arm_models(scenario_.plant.arms)) {
      const double q2 = csv.at(0, "q_" + arm.name + "_2");
      EXPECT_EQ(summary_["reference"][arm.name]["elbow_at_start"].get<std::string>(),
                q2 < 0.0 ? "negative" : "positive")
          << arm.name;
    }
  }
  EXPECT_TRUE(ends_discriminate);
}

TEST_F(SummaryFromCsv, CsvAndCountersEqualTheSameSimulationInThisProcess) {
  for (const RunSpec& spec : scenario_.runs) {
    SCOPED_TRACE(spec.name);
    const nlohmann::ordered_json& run = summary_["runs"][spec.name];
    SimulationSetup setup{scenario_.plant, scenario_.controller_setup(), scenario_.simulation,
                          scenario_.initial.q, scenario_.initial.dq};
    SimulationStats stats;
    const Recording rec = simulate(setup, spec.controller, &stats);
    // The simulation is deterministic: the same counts as the CLI's run.
    EXPECT_EQ(run["steps"].get<long>(), stats.steps);
    EXPECT_EQ(run["rejected_steps"].get<long>(), stats.rejected_steps);
    EXPECT_EQ(run["rhs_evaluations"].get<long>(), stats.rhs_evaluations);
    EXPECT_EQ(run["jacobians"].get<long>(), stats.jacobians);
    EXPECT_EQ(run["decompositions"].get<long>(), stats.decompositions);
    EXPECT_GT(stats.steps, 0);
    // wall_time is measured, so only plausible: positive and below the test's own budget.
    EXPECT_GT(run["wall_time"].get<double>(), 0.0);
    EXPECT_LT(run["wall_time"].get<double>(), 60.0);
    // Every CSV value reads back to the double that was simulated.
    const Csv csv = read_csv(*dir_ / (spec.name + ".csv"));
    ASSERT_EQ(csv.columns, rec.columns);
    ASSERT_EQ(csv.rows.size(), rec.rows());
    std::size_t mismatches = 0;
    for (std::size_t r = 0; r < rec.rows(); ++r) {
      for (std::size_t c = 0; c < rec.columns.size(); ++c) {
        if (csv.rows[r][c] != rec.at(r, c)) ++mismatches;
      }
    }
    EXPECT_EQ(mismatches, 0u);
    // And summarize() of the in-process recording gives the numbers in the file.
    const RunSummary s = summarize(spec.name, std::string(to_string(spec.controller.type)), rec,
                                   stats);
    EXPECT_EQ(json_vec(run["h_r_final"]), s.h_r_final);
    EXPECT_EQ(run["tracking_error_rms"].get<double>(), s.tracking_rms);
    EXPECT_EQ(run["rows"].get<std::size_t>(), s.rows);
  }
}

}  // namespace
}  // namespace coop
