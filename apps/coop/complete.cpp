// coop complete: the seeds a scenario leaves out, and the margins along its task.

#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "cli.hpp"
#include "coop/io/results.hpp"
#include "coop/io/scenario.hpp"
#include "coop/io/scenario_completion.hpp"
#include "coop/planning/chain_ik_search.hpp"

namespace coop::cli {

namespace {

// Finds the seeds a scenario leaves out, prints what the task asks of each arm, writes the file.
int complete_command(const std::string& file, std::string out, int restarts) {
  coop::ChainIkSearchOptions search;
  search.restarts = restarts;
  coop::ScenarioCompletion c = coop::complete_scenario(file, search);
  int found = 0;
  for (const coop::ArmCompletion& a : c.arms) {
    std::vector<std::string> seed;
    for (Eigen::Index k = 0; k < a.seed.size(); ++k)
      seed.push_back(fmt::format("{:.6g}", a.seed[k]));
    if (a.searched) {
      ++found;
      fmt::print(
          "arm '{}': seed [{}] (searched: {} of {} solves within the joint limits "
          "converged; the best-conditioned kept, manipulability {:.4g})\n",
          a.arm, fmt::join(seed, ", "), a.solutions, a.attempts, a.manipulability);
    } else {
      fmt::print("arm '{}': seed [{}] (the file's)\n", a.arm, fmt::join(seed, ", "));
    }
    fmt::print(
        "  along the task: reach margin {:.4g} m at t = {:.4g} s (reach {:.4g} m from "
        "joint 1)",
        a.reach_margin, a.reach_margin_time, a.reach);
    if (a.limit_joint.empty()) {
      fmt::print("; no joint has position limits\n");
    } else {
      fmt::print("; nearest limit {} at {:.4g} from it at t = {:.4g} s\n", a.limit_joint,
                 a.limit_margin, a.limit_time);
    }
  }
  const double period = c.scenario.simulation.control_period;
  fmt::print(
      "gains: coop analyze does not take the object-space form yet, so no gains are predicted "
      "for {}; start from a shipped scenario's for similar arms and check them with "
      "scripts/sampled_gains.py (docs/own-robot.md)\n",
      period > 0.0 ? fmt::format("control_period = {:g} s", period)
                   : std::string("continuous control"));
  if (out.empty()) {
    const std::filesystem::path in(file);
    out = (in.parent_path() / (in.stem().string() + ".complete.yaml")).string();
  }
  const std::filesystem::path target(out);
  std::filesystem::path folder = target.parent_path();
  if (folder.empty()) folder = ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) {
    throw BadInput(fmt::format("{}: --out: no such folder {}", out, folder.string()));
  }
  // relative urdf: paths rewritten only for another folder: the same folder keeps every byte
  std::filesystem::path from = std::filesystem::path(file).parent_path();
  if (from.empty()) from = ".";
  const bool same_folder =
      std::filesystem::weakly_canonical(from, ec) == std::filesystem::weakly_canonical(folder, ec);
  const std::string text = same_folder ? c.scenario.text : coop::relocated_text(c.scenario, folder);
  coop::parse_scenario(text, out);  // the completed file loads as it is
  coop::write_file_atomically(target, text);
  fmt::print("wrote {} ({} seed{} found)\n", out, found, found == 1 ? "" : "s");
  return kExitOk;
}

}  // namespace

Command add_complete(CLI::App& app) {
  struct Args {
    std::string file, out;
    int restarts = 32;
  };
  auto a = std::make_shared<Args>();
  CLI::App* complete = app.add_subcommand(
      "complete",
      "find the seed postures a scenario leaves out and report the reach and joint-limit "
      "margins along its task (docs/own-robot.md)");
  complete->add_option("scenario", a->file, "scenario file (YAML), object-space form")->required();
  complete->add_option("--out", a->out,
                       "the completed file (default: SCENARIO's folder, <stem>.complete.yaml)");
  complete
      ->add_option("--restarts", a->restarts,
                   "inverse kinematics restarts per arm, besides none (default 32)")
      ->check(CLI::Range(1, 100000));
  return {complete, [a] { return complete_command(a->file, a->out, a->restarts); }};
}

}  // namespace coop::cli
