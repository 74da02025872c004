// coop: the command line over coop::load_scenario(), coop::simulate() and the analyses; one file
// per command (apps/coop/*.cpp, cli.hpp). Exit codes: cli.hpp.

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <exception>
#include <string>
#include <vector>

#include "cli.hpp"
#include "coop/arm/urdf.hpp"
#include "coop/io/scenario.hpp"

int main(int argc, char** argv) {
  using namespace coop::cli;
  CLI::App app{"coop: simulation and control of cooperative multi-arm robot systems"};
  app.set_version_flag("--version", std::string("coop ") + COOP_VERSION);
  app.require_subcommand(1);
  const std::vector<Command> commands = {add_run(app),      add_plot(app),    add_view(app),
                                         add_validate(app), add_inspect(app), add_complete(app),
                                         add_sweep(app),    add_analyze(app)};
  if (argc > 1 && argv[1][0] != '-') {
    std::vector<std::string> known;
    for (const Command& c : commands) known.push_back(c.app->get_name());
    if (std::find(known.begin(), known.end(), argv[1]) == known.end()) {
      fmt::print(stderr, "coop: unknown command '{}'; commands: {} (coop --help)\n", argv[1],
                 fmt::join(known, ", "));
      return kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  try {
    for (const Command& c : commands) {
      if (*c.app) return c.run();
    }
    return kExitBadInput;  // require_subcommand(1) makes this unreachable
  } catch (const coop::ScenarioError& e) {
    fmt::print(stderr, "coop: {}\n", e.what());
    return kExitBadInput;
  } catch (const coop::UrdfError& e) {
    fmt::print(stderr, "coop: {}\n", e.what());
    return kExitBadInput;
  } catch (const BadInput& e) {
    fmt::print(stderr, "coop: {}\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "coop: error: {}\n", e.what());
    return kExitOther;
  }
}
