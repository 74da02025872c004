// The thread-pool engine: results independent of --jobs, the records file (torn lines, another
// sweep's records), resume, and evaluate_point's statuses.

#include "coop/sweep/sweep_runner.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "coop/io/scenario.hpp"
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
  const Scenario sc = load_scenario(test::kPaperScenario,
                                    {"simulation.duration=0.2", "object.length=0.201"});
  const Recording rec = simulate(sc.simulation_setup(), sc.runs[1].controller);
  EXPECT_EQ(good[0].metrics.h_r_final.x(), rec.column_values("h_r_fx").back());
  std::atomic<bool> stop{true};
  EXPECT_THROW(evaluate_point(spec, 1, &stop), SimulationInterrupted);
}

}  // namespace
}  // namespace coop
