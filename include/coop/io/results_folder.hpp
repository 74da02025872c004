#pragma once
/// @file
/// A results folder as `coop run --out DIR` writes it (docs/output.md): `<run>.csv` per
/// completed run, `<run>.partial.csv` per run that stopped early, `scenario.yaml` and
/// `summary.json` with each run's summary and health verdict. The CLI, Python's
/// coop.write_results() and a program of one's own (docs/own-controller.md) write it here.

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "coop/io/health.hpp"
#include "coop/io/results.hpp"
#include "coop/sim/simulator.hpp"

namespace coop {

struct Scenario;

class ResultsFolder {
 public:
  /// Creates `folder` if needed. `scenario` (may be null) names the scenario in summary.json,
  /// gives the health verdict's bounds and is written as scenario.yaml; it must outlive this.
  /// @throws std::invalid_argument if the folder cannot be created.
  ResultsFolder(std::filesystem::path folder, const Scenario* scenario);

  /// Writes `<name>.csv` (atomically) and adds the run's summary (summarize()) with, when the
  /// scenario is known, its health verdict (assess_health()).
  /// @throws std::runtime_error naming the file if it cannot be written.
  const RunSummary& add(const std::string& name, const std::string& controller,
                        const Recording& recording, const SimulationStats& stats);
  /// Writes `<name>.partial.csv`, what a run that stopped early recorded, and its message.
  /// @return the file written
  std::filesystem::path add_failure(const std::string& name, const std::string& message,
                                    const Recording& partial);
  /// Writes scenario.yaml (when the scenario is known) and summary.json; `interrupted` names
  /// the run a stop request ended (empty if none).
  void finish(const std::string& interrupted = "");

  const std::filesystem::path& folder() const { return folder_; }
  /// Every file written so far, in order.
  const std::vector<std::filesystem::path>& written() const { return written_; }
  const std::vector<RunSummary>& summaries() const { return summaries_; }

 private:
  std::filesystem::path folder_;
  const Scenario* scenario_;
  std::optional<HealthInputs> health_;
  std::vector<RunSummary> summaries_;
  std::vector<std::pair<std::string, std::string>> failures_;
  std::vector<std::filesystem::path> written_;
};

}  // namespace coop
