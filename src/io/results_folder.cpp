#include "coop/io/results_folder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "coop/io/scenario.hpp"

namespace coop {

ResultsFolder::ResultsFolder(std::filesystem::path folder, const Scenario* scenario)
    : folder_(std::move(folder)), scenario_(scenario) {
  std::error_code ec;
  std::filesystem::create_directories(folder_, ec);
  if (ec || !std::filesystem::is_directory(folder_)) {
    throw std::invalid_argument(fmt::format("{}: cannot create the results folder: {}",
                                            folder_.string(),
                                            ec ? ec.message() : "not a directory"));
  }
  if (scenario_ != nullptr) health_ = health_inputs(*scenario_);
}

const RunSummary& ResultsFolder::add(const std::string& name, const std::string& controller,
                                     const Recording& recording, const SimulationStats& stats) {
  const std::filesystem::path csv = folder_ / (name + ".csv");
  write_file_atomically(csv, to_csv(recording));
  written_.push_back(csv);
  RunSummary& s = summaries_.emplace_back(summarize(name, controller, recording, stats));
  if (!health_) return s;
  // the model error of the model this run's controllers believe (a run's own model:)
  const auto run = std::find_if(scenario_->runs.begin(), scenario_->runs.end(),
                                [&name](const RunSpec& r) { return r.name == name; });
  const bool own_model = run != scenario_->runs.end() && run->model;
  if (own_model) s.model = run->model_keys;
  s.health =
      assess_health(recording, stats, own_model ? health_inputs(*scenario_, *run) : *health_);
  return s;
}

std::filesystem::path ResultsFolder::add_failure(const std::string& name,
                                                 const std::string& message,
                                                 const Recording& partial) {
  const std::filesystem::path csv = folder_ / (name + ".partial.csv");
  write_file_atomically(csv, to_csv(partial));
  written_.push_back(csv);
  failures_.emplace_back(name, message);
  return csv;
}

void ResultsFolder::finish(const std::string& interrupted) {
  if (scenario_ != nullptr) {
    write_file_atomically(folder_ / "scenario.yaml", relocated_text(*scenario_, folder_));
    written_.push_back(folder_ / "scenario.yaml");
  }
  write_file_atomically(folder_ / "summary.json",
                        scenario_ != nullptr
                            ? to_summary_json(scenario_->source, summaries_, failures_, interrupted,
                                              scenario_->branches)
                            : to_summary_json("", summaries_, failures_, interrupted));
  written_.push_back(folder_ / "summary.json");
}

}  // namespace coop
