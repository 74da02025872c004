// The paper's case study end to end: coop::simulate() of the three schemes over 4 s
// (paper_setup(): default tolerances and steps), recording every millisecond, with the
// error-controlled Dormand–Prince 5(4) and the Radau IIA integrators. Wall time per run
// (including recording), plus the simulator's own counters of the last run.

#include "coop/sim/simulator.hpp"
#include "fixture.hpp"

namespace coop::bench {
namespace {

const char* integrator_name(IntegratorType t) {
  switch (t) {
    case IntegratorType::kRk4: return "rk4";
    case IntegratorType::kAdaptive: return "dopri5";
    case IntegratorType::kRadau: return "radau5";
  }
  return "?";
}

void case_study(benchmark::State& st) {
  const auto type = static_cast<ControllerType>(st.range(0));
  const auto integrator = static_cast<IntegratorType>(st.range(1));
  SimulationSetup setup = test::paper_setup();
  setup.options.integrator = integrator;
  const ControllerParams params = test::paper_params(type);
  SimulationStats stats;
  std::size_t rows = 0;
  for (auto _ : st) {
    const Recording rec = simulate(setup, params, &stats);
    rows = rec.rows();
    benchmark::DoNotOptimize(rec.values.data());
  }
  st.counters["steps"] = static_cast<double>(stats.steps);
  st.counters["rejected_steps"] = static_cast<double>(stats.rejected_steps);
  st.counters["rhs_evaluations"] = static_cast<double>(stats.rhs_evaluations);
  st.counters["integration_s"] = stats.wall_time_s;  // excludes recording
  st.counters["ns_per_rhs"] =
      stats.rhs_evaluations > 0 ? 1e9 * stats.wall_time_s / static_cast<double>(stats.rhs_evaluations)
                                : 0.0;
  st.counters["rows"] = static_cast<double>(rows);
  st.SetLabel(std::string(to_string(type)) + "/" + integrator_name(integrator));
}

BENCHMARK(case_study)
    ->Name("BM_CaseStudy")
    ->ArgNames({"type", "integrator"})
    ->ArgsProduct({{static_cast<int>(ControllerType::kObjectSpace),
                    static_cast<int>(ControllerType::kJointSpace),
                    static_cast<int>(ControllerType::kObjectSpaceTaskSpec)},
                   {static_cast<int>(IntegratorType::kAdaptive),
                    static_cast<int>(IntegratorType::kRadau)}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2)
    ->Repetitions(3)
    ->UseRealTime();

}  // namespace
}  // namespace coop::bench
