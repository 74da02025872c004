// Loads the paper's scenario, simulates the joint-space scheme and prints its steady-state
// internal wrench. Build against an installed coop with find_package(coop) (see
// tests/install/CMakeLists.txt).

#include <cstdio>

#include <coop/io/scenario.hpp>
#include <coop/sim/simulator.hpp>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SCENARIO\n", argv[0]);
    return 2;
  }
  const coop::Scenario sc = coop::load_scenario(argv[1], {"simulation.duration=4.0"});
  const coop::SimulationSetup setup = sc.simulation_setup();
  for (const coop::RunSpec& run : sc.runs) {
    const coop::Recording rec = coop::simulate(setup, run.controller);
    const std::size_t last = rec.rows() - 1;
    const std::size_t c = rec.column("h_r_fx");
    std::printf("%-24s h_r(T) = (%.4f, %.4f, %.4f)\n", run.name.c_str(), rec.at(last, c),
                rec.at(last, c + 1), rec.at(last, c + 2));
  }
  return 0;
}
