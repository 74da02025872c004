// The thread-pool engine: results independent of --jobs, the records file (torn lines, another
// sweep's records), resume, and evaluate_point's statuses.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>

#include "coop/io/health.hpp"
#include "coop/io/results.hpp"
#include "coop/io/scenario.hpp"
#include "coop/sweep/sweep_runner.hpp"
#include "sweep/sweep_fixture.hpp"

namespace coop {
namespace {

namespace fs = std::filesystem;

SweepSpec small(const fs::path& dir, const std::string& extra = "") {
  return load_sweep(test::write_sweep(dir, "s.yaml",
                                      "runs: [joint_space, object_space_task_spec]\n"
                                      "set: [simulation.duration=0.3]\n"
                                      "grid:\n  object.length: [0.199, 0.2, 0.201, 0.202]\n" +
                                          extra)
                        .string());
}

TEST(SweepRunner, ResultsDoNotDependOnTheNumberOfThreads) {
  const fs::path d = test::fresh_dir("runner_jobs");
  const SweepSpec spec = small(d);
  SweepOptions one;
  one.jobs = 1;
  std::size_t calls = 0;
  one.progress = [&](std::size_t done, std::size_t total, std::size_t) {
    EXPECT_LE(done, total);
    ++calls;
  };
  const SweepOutcome a = run_sweep(spec, d / "a", one);
  EXPECT_EQ(a.total, 4u);
  EXPECT_EQ(a.ran, 4u);
  EXPECT_TRUE(a.assembled);
  EXPECT_EQ(calls, 5u);  // the start, then each point
  SweepOptions three;
  three.jobs = 3;
  run_sweep(spec, d / "b", three);
  EXPECT_EQ(test::read_text(d / "a" / "sweep.csv"), test::read_text(d / "b" / "sweep.csv"));
  EXPECT_THROW(run_sweep(spec, d / "a", one), SweepFolderError);  // records exist, no resume
}

// sweep.csv's health column is the verdict `coop run` gives the same run: bounds tightened by
// the grid provoke tracking_error (read from the metrics-only recording's p_a, p̄_a) and
// initial_force (from its h_r at t = 0; the paper's h_a(0) is zero), and the verdict over the
// metrics-only recording equals the one over the full recording (assess_health on simulate()).
// Catches a sweep that drops the verdict, or judges with default bounds instead of the
// scenario's (tried: health_inputs() left out, this test fails).
TEST(SweepRunner, HealthColumnIsTheVerdictOfTheSameRun) {
  const fs::path d = test::fresh_dir("runner_health");
  const SweepSpec spec = load_sweep(test::write_sweep(d, "h.yaml",
                                                      "runs: [joint_space, object_space]\n"
                                                      "set: [simulation.duration=0.3]\n"
                                                      "grid:\n  health.tracking_error: [1e-9, 1]\n"
                                                      "  health.initial_force: [1e-6, 10]\n")
                                        .string());
  run_sweep(spec, d / "out", SweepOptions{});
  const std::string csv = test::read_text(d / "out" / "sweep.csv");
  EXPECT_NE(csv.find(",run,status,health,failed_at,"), std::string::npos);
  std::set<std::string> seen;
  for (std::size_t i = 0; i < spec.point_count(); ++i) {
    const std::vector<PointResult> p = evaluate_point(spec, i);
    const SweepPoint point = sweep_point(spec, i);
    const Scenario sc = load_scenario(test::kPaperScenario, point.overrides);
    for (std::size_t k = 0; k < p.size(); ++k) {
      ASSERT_EQ(p[k].status, PointStatus::kOk) << p[k].reason;
      const auto run = std::find_if(sc.runs.begin(), sc.runs.end(),
                                    [&](const RunSpec& r) { return r.name == p[k].run; });
      SimulationStats stats;
      const Recording full = simulate(sc.simulation_setup(), run->controller, &stats);
      EXPECT_EQ(p[k].health, finding_codes(assess_health(full, stats, health_inputs(sc))))
          << "point " << i << " " << p[k].run;
      EXPECT_NE(csv.find(fmt::format("\n{},", i)), std::string::npos);
      seen.insert(p[k].health);
    }
  }
  // Every combination appears: both findings, each alone, none.
  EXPECT_EQ(seen, (std::set<std::string>{"tracking_error initial_force", "tracking_error",
                                         "initial_force", "ok"}));
  EXPECT_EQ(read_sweep_counts(d / "out").ok_with_findings, 6u);
  EXPECT_EQ(read_sweep_counts(d / "out").ok, 8u);
}

TEST(SweepRunner, ResumeDiscardsATornOrCorruptRecordAndRunsOnlyTheMissingPoints) {
  const fs::path d = test::fresh_dir("runner_resume");
  const SweepSpec spec = small(d);
  run_sweep(spec, d / "ref", SweepOptions{});
  const std::string ref = test::read_text(d / "ref" / "sweep.csv");
  // Keep the header and point 0's two lines, corrupt point 1's first line, tear the next.
  const std::string records = test::read_text(d / "ref" / "records" / "main.csv");
  std::vector<std::string> lines;
  std::size_t pos = 0;
  while (pos < records.size()) {
    const std::size_t end = records.find('\n', pos);
    lines.push_back(records.substr(pos, end + 1 - pos));
    pos = end + 1;
  }
  ASSERT_EQ(lines.size(), 1u + 8u);
  fs::create_directories(d / "out" / "records");
  std::string corrupt = lines[3];
  corrupt[corrupt.find(",ok,") + 1] = 'k';  // the checksum no longer matches
  test::write_text(d / "out" / "records" / "main.csv",
                   lines[0] + lines[1] + lines[2] + corrupt + lines[4].substr(0, 20));
  SweepOptions resume;
  resume.resume = true;
  const SweepOutcome o = run_sweep(spec, d / "out", resume);
  EXPECT_EQ(o.resumed, 1u);
  EXPECT_EQ(o.ran, 3u);
  EXPECT_EQ(test::read_text(d / "out" / "sweep.csv"), ref);
  // The torn tail was cut before appending: every line of the file is whole.
  const std::string after = test::read_text(d / "out" / "records" / "main.csv");
  EXPECT_EQ(after.find(lines[4].substr(0, 20) + lines[4].substr(0, 5)), std::string::npos);
}

TEST(SweepRunner, RecordsOfAnotherSweepAreRefused) {
  const fs::path d = test::fresh_dir("runner_other");
  run_sweep(small(d), d / "out", SweepOptions{});
  SweepOptions resume;
  resume.resume = true;
  const SweepSpec other = small(d, "  simulation.tolerance: [1.0e-8]\n");
  EXPECT_THROW(run_sweep(other, d / "out", resume), SweepFolderError);
}

TEST(SweepRunner, MergeNeedsEveryShard) {
  const fs::path d = test::fresh_dir("runner_merge");
  const SweepSpec spec = small(d);
  SweepOptions s0;
  s0.shard = {0, 2};
  const SweepOutcome o = run_sweep(spec, d / "out", s0);
  EXPECT_EQ(o.total, 2u);
  EXPECT_FALSE(o.assembled);
  EXPECT_THROW(merge_sweep(d / "out"), SweepFolderError);
  SweepOptions s1;
  s1.shard = {1, 2};
  run_sweep(spec, d / "out", s1);
  const SweepSpec merged = merge_sweep(d / "out");
  EXPECT_EQ(merged.point_count(), 4u);
  run_sweep(spec, d / "ref", SweepOptions{});
  EXPECT_EQ(test::read_text(d / "out" / "sweep.csv"), test::read_text(d / "ref" / "sweep.csv"));
}

TEST(SweepRunner, EvaluatePointStatuses) {
  const fs::path d = test::fresh_dir("runner_eval");
  const SweepSpec spec = load_sweep(test::write_sweep(d, "e.yaml",
                                                      "runs: [joint_space]\n"
                                                      "set: [simulation.duration=0.2]\n"
                                                      "grid:\n  object.length: [0, 0.201]\n")
                                        .string());
  const std::vector<PointResult> bad = evaluate_point(spec, 0);
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_EQ(bad[0].status, PointStatus::kInvalid);
  EXPECT_NE(bad[0].reason.find("(from --set object.length=0)"), std::string::npos) << bad[0].reason;
  const std::vector<PointResult> good = evaluate_point(spec, 1);
  EXPECT_EQ(good[0].status, PointStatus::kOk);
  EXPECT_EQ(good[0].run, "joint_space");
  EXPECT_GT(good[0].metrics.steps, 0);
  EXPECT_GT(good[0].wall_time_s, 0.0);
  // The same point with the same overrides as a plain scenario load gives the same h_r(T).
  const Scenario sc =
      load_scenario(test::kPaperScenario, {"simulation.duration=0.2", "object.length=0.201"});
  const Recording rec = simulate(sc.simulation_setup(), sc.runs[1].controller);
  EXPECT_EQ(good[0].metrics.final[0], rec.column_values("h_r_fx").back());
  std::atomic<bool> stop{true};
  EXPECT_THROW(evaluate_point(spec, 1, &stop), SimulationInterrupted);
}

// Object-space files sweep as the paper's form does, with the metric columns of their internal
// wrenches: the spatial case study (paper_spatial.yaml) and a planar file in the object-space
// form (redundant_planar.yaml).
TEST(SweepRunner, ObjectSpaceScenariosSweepWithTheirOwnInternalWrenchColumns) {
  const fs::path d = test::fresh_dir("runner_object_space");
  const std::string scenarios = std::string(COOP_SOURCE_DIR) + "/scenarios/";
  const auto write = [&](const std::string& name, const std::string& text) {
    test::write_text(d / name, text);
    return load_sweep((d / name).string());
  };
  const SweepSpec spatial = write("spatial.yaml", "scenario: " + scenarios +
                                                      "paper_spatial.yaml\n"
                                                      "runs: [joint_space]\n"
                                                      "grid:\n  object.length: [0.2, 0.201]\n");
  // Two spatial arms: one internal wrench of six components, in the world and the object frame.
  EXPECT_EQ(spatial.metrics.components,
            (std::vector<std::string>{"h_r_fx", "h_r_fy", "h_r_fz", "h_r_mx", "h_r_my", "h_r_mz",
                                      "h_r_obj_fx", "h_r_obj_fy", "h_r_obj_fz", "h_r_obj_mx",
                                      "h_r_obj_my", "h_r_obj_mz"}));
  SweepOptions one;
  one.jobs = 1;
  run_sweep(spatial, d / "a", one);
  SweepOptions two;
  two.jobs = 2;
  run_sweep(spatial, d / "b", two);
  const std::string csv = test::read_text(d / "a" / "sweep.csv");
  EXPECT_EQ(csv, test::read_text(d / "b" / "sweep.csv"));
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "index,object.length,run,status,health,failed_at,reason,h_r_fx_T,h_r_fy_T,h_r_fz_T,"
            "h_r_mx_T,h_r_my_T,h_r_mz_T,h_r_obj_fx_T,h_r_obj_fy_T,h_r_obj_fz_T,h_r_obj_mx_T,"
            "h_r_obj_my_T,h_r_obj_mz_T,h_r_fx_peak,h_r_fy_peak,h_r_fz_peak,h_r_mx_peak,"
            "h_r_my_peak,h_r_mz_peak,h_r_obj_fx_peak,h_r_obj_fy_peak,h_r_obj_fz_peak,"
            "h_r_obj_mx_peak,h_r_obj_my_peak,h_r_obj_mz_peak,h_r_fx_rms_last,h_r_fy_rms_last,"
            "h_r_fz_rms_last,h_r_mx_rms_last,h_r_my_rms_last,h_r_mz_rms_last,h_r_obj_fx_rms_last,"
            "h_r_obj_fy_rms_last,h_r_obj_fz_rms_last,h_r_obj_mx_rms_last,h_r_obj_my_rms_last,"
            "h_r_obj_mz_rms_last,h_r_f_T,h_int_arm1_f_T,h_int_arm2_f_T,h_r_f_peak,"
            "h_int_arm1_f_peak,h_int_arm2_f_peak,h_r_f_rms_last,h_int_arm1_f_rms_last,"
            "h_int_arm2_f_rms_last,squeeze_arm1_T,squeeze_arm2_T,squeeze_arm1_min,"
            "squeeze_arm2_min,squeeze_arm1_max,squeeze_arm2_max,tracking_rms,tracking_max,"
            "settling_time,steps,rhs_evaluations");
  // Point 1 (the paper's 1 mm error) measures what the same run, loaded with the same override
  // and simulated on its own, records; and its internal force is the planar case study's to
  // 1e-6 N (docs/model.md: the spatial path reduces to the paper's).
  const std::vector<PointResult> p = evaluate_point(spatial, 1);
  ASSERT_EQ(p.size(), 1u);
  ASSERT_EQ(p[0].status, PointStatus::kOk) << p[0].reason;
  const Scenario sc = load_scenario(scenarios + "paper_spatial.yaml", {"object.length=0.201"});
  const Recording rec =
      simulate(sc.spatial_simulation_setup(), sc.runs[1].controller);  // joint_space
  ASSERT_EQ(sc.runs[1].name, "joint_space");
  EXPECT_EQ(p[0].metrics.final[0], rec.column_values("h_r_fx").back());
  EXPECT_EQ(p[0].metrics.final[5], rec.column_values("h_r_mz").back());
  EXPECT_EQ(p[0].metrics.final[6 + 2], rec.column_values("h_r_obj_fz").back());
  // arm2's internal force magnitude at T, from its own columns (the norms are h_r, arm1, arm2)
  ASSERT_EQ(p[0].metrics.norm_final.size(), 3u);
  EXPECT_EQ(p[0].metrics.norm_final[2],
            std::sqrt(std::pow(rec.column_values("h_int_arm2_fx").back(), 2) +
                      std::pow(rec.column_values("h_int_arm2_fy").back(), 2) +
                      std::pow(rec.column_values("h_int_arm2_fz").back(), 2)));
  // Each arm's squeeze, read from the run's own column (arm2's, so that arm order is checked).
  const std::vector<double> sq2 = rec.column_values("squeeze_arm2");
  ASSERT_EQ(p[0].metrics.squeeze_final.size(), 2u);
  EXPECT_EQ(p[0].metrics.squeeze_final[1], sq2.back());
  EXPECT_EQ(p[0].metrics.squeeze_min[1], *std::min_element(sq2.begin(), sq2.end()));
  EXPECT_EQ(p[0].metrics.squeeze_max[1], *std::max_element(sq2.begin(), sq2.end()));
  EXPECT_NE(p[0].metrics.squeeze_min[1], p[0].metrics.squeeze_max[1]);
  EXPECT_NE(p[0].metrics.squeeze_final[0], p[0].metrics.squeeze_final[1]);
  EXPECT_EQ(p[0].metrics.tracking_max, summarize("", "", rec, SimulationStats{}).tracking_max);
  const Scenario paper = load_scenario(test::kPaperScenario);
  const Recording planar = simulate(paper.simulation_setup(), paper.runs[1].controller);
  EXPECT_NEAR(p[0].metrics.final[0], planar.column_values("h_r_fx").back(), 1e-6);
  EXPECT_NEAR(p[0].metrics.final[1], planar.column_values("h_r_fy").back(), 1e-6);
  EXPECT_NEAR(p[0].metrics.final[5], planar.column_values("h_r_m").back(), 1e-6);

  // A planar file in the object-space form: the plane's components, tracking by e_p_o.
  const SweepSpec planar_os =
      write("planar.yaml", "scenario: " + scenarios +
                               "redundant_planar.yaml\n"
                               "set: [simulation.duration=0.2]\n"
                               "grid:\n  simulation.control_period: [0.0]\n");
  EXPECT_EQ(planar_os.metrics.components,
            (std::vector<std::string>{"h_r_fx", "h_r_fy", "h_r_m", "h_r_obj_fx", "h_r_obj_fy",
                                      "h_r_obj_m"}));
  EXPECT_FALSE(planar_os.metrics.paper_form);
  const std::vector<PointResult> q = evaluate_point(planar_os, 0);
  const Scenario rp =
      load_scenario(scenarios + "redundant_planar.yaml", {"simulation.duration=0.2"});
  ASSERT_EQ(q.size(), rp.runs.size());
  for (std::size_t k = 0; k < q.size(); ++k) {
    ASSERT_EQ(q[k].status, PointStatus::kOk) << q[k].reason;
    const Recording r = simulate(rp.simulation_setup(), rp.runs[k].controller);
    EXPECT_EQ(q[k].metrics.final[0], r.column_values("h_r_fx").back()) << rp.runs[k].name;
    const std::vector<double> e = r.column_values("e_p_o");
    EXPECT_EQ(q[k].metrics.tracking_max, *std::max_element(e.begin(), e.end()));
  }
}

}  // namespace
}  // namespace coop
