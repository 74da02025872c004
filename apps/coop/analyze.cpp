// coop analyze: steady state, stability, stable steps and periods of a scenario's runs.

#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "cli.hpp"
#include "coop/analysis/scenario_analysis.hpp"
#include "coop/io/results.hpp"
#include "coop/io/scenario.hpp"

namespace coop::cli {

namespace {

int analyze_command(const std::string& file, const std::vector<std::string>& run_names,
                    const std::string& at, double period, const std::string& out_dir,
                    const std::vector<std::string>& overrides) {
  const coop::Scenario sc = coop::load_scenario(file, overrides);
  try {
    coop::check_analysis_form(sc);
  } catch (const std::invalid_argument& e) {
    throw BadInput(e.what());
  }
  std::vector<coop::RunSpec> runs;
  for (const coop::RunSpec* r : select_runs(sc, run_names)) runs.push_back(*r);
  coop::AnalysisOptions options;
  if (!at.empty()) options.instants = parse_numbers(at, "--at", "times in seconds");
  options.period = period;
  try {
    coop::validate_analysis_options(sc, options);
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    throw BadInput(fmt::format("{}: {}: {}", sc.source,
                               what.rfind("period", 0) == 0 ? "--period" : "--at", what));
  }
  const std::filesystem::path dir(out_dir);
  std::error_code ec;
  if (std::filesystem::equivalent(file, dir / "analysis.json", ec)) {
    throw BadInput(
        fmt::format("{}: --out: writing analysis.json would overwrite the scenario "
                    "file being read; choose another output folder",
                    out_dir));
  }
  const coop::ScenarioAnalysis analysis = coop::analyze_scenario(sc, runs, options);
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw BadInput(fmt::format("{}: --out: cannot create output folder: {}", out_dir,
                               ec ? ec.message() : "not a directory"));
  }
  coop::write_file_atomically(dir / "analysis.json", coop::to_analysis_json(analysis));
  fmt::print("{}", coop::to_analysis_table(analysis));
  fmt::print("wrote analysis.json to {} ({:.3f} s)\n", dir.string(), analysis.wall_time_s);
  return kExitOk;
}

}  // namespace

Command add_analyze(CLI::App& app) {
  struct Args {
    std::string file, at, out;
    std::vector<std::string> runs, overrides;
    double period = 1e-3;
    bool plot = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* analyze = app.add_subcommand(
      "analyze", "predict steady state, stability, stable steps and periods (docs/analysis.md)");
  analyze->add_option("scenario", a->file, "scenario file (YAML)")->required();
  analyze->add_option("--run", a->runs, "run to analyse (repeatable; default: all)");
  analyze->add_option("--at", a->at,
                      "linearization instants t1,t2,... [s] (default: 0, mid-motion, horizon)");
  analyze->add_option("--period", a->period,
                      "zero-order-hold period to find gains for [s] (default: 1e-3)");
  analyze->add_option("--out", a->out, "output folder (default: results/<scenario name>)");
  analyze->add_option("--set", a->overrides, "override a value: key.path=value (repeatable)");
  analyze->add_flag("--plot", a->plot, "also draw the analysis figures (Python)");
  return {analyze, [a] {
            const std::string out =
                a->out.empty() ? "results/" + std::filesystem::path(a->file).stem().string()
                               : a->out;
            const int code = analyze_command(a->file, a->runs, a->at, a->period, out, a->overrides);
            if (a->plot && code == kExitOk) {
              const int plot_code = python_command("analysis_figures", out, {});
              if (plot_code != 0) return python_exit(plot_code);
            }
            return code;
          }};
}

}  // namespace coop::cli
