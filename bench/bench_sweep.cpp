// `coop sweep` (issue 11): the overhead of the sweep machinery per point against the point's own
// simulation, and the thread pool's speed-up. Names pair in bench/ratios.py style:
//   BM_SweepPoint/simulate        one simulate() of the paper's joint-space run (Radau, 4 s),
//                                 recording every column (what `coop run` does)
//   BM_SweepPoint/simulate_metrics the same, recording only the metrics' columns, as a sweep
//                                 point without --keep-runs does: the point's own simulation
//   BM_SweepPoint/load            the point's scenario read with its override (from the
//                                 thread's ScenarioDocument) and simulation_setup()
//   BM_SweepPoint/evaluate_point  the same run as a sweep point: scenario read with the point's
//                                 override, reference check, simulate(), metrics
//   BM_SweepPoint/overhead        both alternating: counter overhead_pct, the point's time over its
//                                 simulation's, minus 100 %
//   BM_SweepJobs/jobs:1, jobs:2   run_sweep() of 16 object lengths x joint_space into a fresh
//                                 folder (records, fsync, sweep.csv), 1 and 2 threads
// MPI (mpirun -np 2) cannot run inside this binary: docs/sweep.md gives the command that times it.

#include <atomic>
#include <chrono>
#include <filesystem>
#include <string>

#include "coop/io/scenario.hpp"
#include "coop/sim/simulator.hpp"
#include "coop/sweep/sweep_runner.hpp"
#include "coop/sweep/sweep_spec.hpp"
#include "fixture.hpp"

namespace coop::bench {
namespace {

const std::string kScenarioDir = std::string(COOP_ROBOTS_DIR) + "/../scenarios";

SweepSpec joint_space_sweep(int points) {
  std::string text = "scenario: " + kScenarioDir + "/paper.yaml\nruns: [joint_space]\n";
  text += "grid:\n  object.length:\n    from: 0.199\n    to: 0.203\n    num: " +
          std::to_string(points) + "\n";
  return parse_sweep(text, "bench_sweep.yaml");
}

void sweep_point_simulate(benchmark::State& st) {
  const Scenario sc = load_scenario(kScenarioDir + "/paper.yaml", {"object.length=0.201"});
  const SimulationSetup setup = sc.simulation_setup();
  const ControllerParams& params = sc.runs[1].controller;  // joint_space
  for (auto _ : st) {
    const Recording rec = simulate(setup, params);
    benchmark::DoNotOptimize(rec.values.data());
  }
}

void sweep_point_simulate_metrics(benchmark::State& st) {
  const Scenario sc = load_scenario(kScenarioDir + "/paper.yaml", {"object.length=0.201"});
  SimulationSetup setup = sc.simulation_setup();
  setup.options.recording = RecordingContent::kMetrics;
  setup.options.time_integration = false;                  // as a sweep point
  const ControllerParams& params = sc.runs[1].controller;  // joint_space
  for (auto _ : st) {
    const Recording rec = simulate(setup, params);
    benchmark::DoNotOptimize(rec.values.data());
  }
}

void sweep_point_load(benchmark::State& st) {
  const SweepSpec spec = joint_space_sweep(5);
  const SweepPoint point = sweep_point(spec, 2);
  const ScenarioDocument document(spec.scenario_text, spec.scenario_path);
  for (auto _ : st) {
    const Scenario sc = document.read(point.overrides, false);
    const SimulationSetup setup = sc.simulation_setup();
    benchmark::DoNotOptimize(&setup);
  }
}

void sweep_point_evaluate(benchmark::State& st) {
  const SweepSpec spec = joint_space_sweep(5);  // point 2: object.length = 0.201
  const ScenarioDocument document(spec.scenario_text, spec.scenario_path);  // one per thread
  for (auto _ : st) {
    const std::vector<PointResult> r = evaluate_point(spec, document, 2);
    benchmark::DoNotOptimize(r.data());
  }
}

// The point's overhead as a ratio measured on a shared machine: evaluate_point() and the point's
// own simulate() alternate within each iteration, so that a change of the machine's speed hits
// both alike; overhead_pct = (Σ t_point − Σ t_simulate) / Σ t_simulate · 100.
void sweep_point_overhead(benchmark::State& st) {
  using Clock = std::chrono::steady_clock;
  const SweepSpec spec = joint_space_sweep(5);  // point 2: object.length = 0.201
  const ScenarioDocument document(spec.scenario_text, spec.scenario_path);
  const Scenario sc = load_scenario(kScenarioDir + "/paper.yaml", {"object.length=0.201"});
  SimulationSetup setup = sc.simulation_setup();
  setup.options.recording = RecordingContent::kMetrics;
  setup.options.time_integration = false;                  // as a sweep point
  const ControllerParams& params = sc.runs[1].controller;  // joint_space
  double point_s = 0.0;
  double simulate_s = 0.0;
  for (auto _ : st) {
    // Alternating which runs first cancels what one leaves in the caches for the other.
    const bool point_first = (st.iterations() % 2) == 0;
    const Clock::time_point t0 = Clock::now();
    const std::vector<PointResult> r0 =
        point_first ? evaluate_point(spec, document, 2) : std::vector<PointResult>{};
    const Clock::time_point t1 = Clock::now();
    const Recording rec = simulate(setup, params);
    const Clock::time_point t2 = Clock::now();
    const std::vector<PointResult> r1 =
        point_first ? std::vector<PointResult>{} : evaluate_point(spec, document, 2);
    const Clock::time_point t3 = Clock::now();
    benchmark::DoNotOptimize(r0.data());
    benchmark::DoNotOptimize(r1.data());
    benchmark::DoNotOptimize(rec.values.data());
    point_s += std::chrono::duration<double>((t1 - t0) + (t3 - t2)).count();
    simulate_s += std::chrono::duration<double>(t2 - t1).count();
  }
  st.counters["overhead_pct"] = 100.0 * (point_s - simulate_s) / simulate_s;
}

void sweep_jobs(benchmark::State& st) {
  const SweepSpec spec = joint_space_sweep(16);
  SweepOptions options;
  options.jobs = static_cast<int>(st.range(0));
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("coop_bench_sweep_" + std::to_string(options.jobs));
  for (auto _ : st) {
    st.PauseTiming();
    std::filesystem::remove_all(dir);
    st.ResumeTiming();
    const SweepOutcome out = run_sweep(spec, dir, options);
    benchmark::DoNotOptimize(out.ran);
  }
  std::filesystem::remove_all(dir);
  st.counters["points"] = 16;
}

}  // namespace

BENCHMARK(sweep_point_simulate)->Name("BM_SweepPoint/simulate")->Unit(benchmark::kMillisecond);
BENCHMARK(sweep_point_simulate_metrics)
    ->Name("BM_SweepPoint/simulate_metrics")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(sweep_point_load)->Name("BM_SweepPoint/load")->Unit(benchmark::kMillisecond);
BENCHMARK(sweep_point_evaluate)
    ->Name("BM_SweepPoint/evaluate_point")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(sweep_point_overhead)
    ->Name("BM_SweepPoint/overhead")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(200);
BENCHMARK(sweep_jobs)
    ->Name("BM_SweepJobs")
    ->ArgName("jobs")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

}  // namespace coop::bench
