#pragma once
// The coop command line (internal): what its commands share, and one add_<command>() per
// command file, which registers the command's options and returns what runs it.
// Exit codes: 0 success, 2 bad input or usage, 3 simulation failure, 4 (coop run --strict) a
// health finding, 130 interrupted, 1 anything else.

#include <CLI/CLI.hpp>
#include <atomic>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "coop/io/scenario.hpp"

namespace coop::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitOther = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitSimulation = 3;
inline constexpr int kExitUnhealthy = 4;
inline constexpr int kExitInterrupted = 130;

/// Set by SIGINT/SIGTERM; simulate() polls it at every output step.
extern std::atomic<bool> g_stop;
void install_signal_handlers();

/// A usage or input error the user can fix: exit code 2.
struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The runs named by --run (each once, in the order given), or every run.
/// @throws BadInput naming the runs there are
std::vector<const RunSpec*> select_runs(const Scenario& sc, const std::vector<std::string>& names);

/// "0,1.5,4" -> {0, 1.5, 4}; `option` and `what` name the option and its numbers in the error.
std::vector<double> parse_numbers(const std::string& text, std::string_view option,
                                  std::string_view what);

/// Runs `python3 -m coop.<module> DIR <options...>` and returns its exit code.
int python_command(const std::string& module, const std::string& dir,
                   const std::vector<std::string>& options);
/// coop.plot on a results or sweep folder.
int plot_command(const std::string& dir, bool animation, const std::string& metrics = "");
/// A Python module's exit code as coop's: 0, 2 (bad input) or 1.
inline int python_exit(int code) {
  return code == 0 ? kExitOk : (code == 2 ? kExitBadInput : kExitOther);
}

/// A command: its subcommand of the CLI11 app, and what runs it once parsed.
struct Command {
  CLI::App* app;
  std::function<int()> run;
};

Command add_run(CLI::App& app);       // run.cpp
Command add_validate(CLI::App& app);  // run.cpp
Command add_plot(CLI::App& app);      // plot.cpp
Command add_view(CLI::App& app);      // plot.cpp
Command add_inspect(CLI::App& app);   // inspect.cpp
Command add_complete(CLI::App& app);  // complete.cpp
Command add_sweep(CLI::App& app);     // sweep.cpp
Command add_analyze(CLI::App& app);   // analyze.cpp

}  // namespace coop::cli
