#pragma once
/// @file
/// Sweep files (YAML, docs/sweep.md): the scenario a sweep varies, which of its runs, and the
/// parameters: grid axes combined as a Cartesian product and Monte Carlo samples. A point's
/// parameters depend only on (sweep file, index).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "coop/sweep/sweep_metrics.hpp"

namespace coop {

/// Most points a sweep may have (grid points × Monte Carlo samples); a larger sweep is refused.
inline constexpr std::size_t kMaxSweepPoints = 1'000'000;

/// One grid axis: a `--set` key (or the label of a scale axis) and its values.
struct GridAxis {
  std::string name;                 ///< the sweep.csv column: the key, or the scale label
  std::vector<std::string> values;  ///< each value as sweep.csv prints it
  /// Per value, the `--set` strings it applies (one for a key, one per key of a scale axis).
  std::vector<std::vector<std::string>> overrides;
};

enum class Distribution { kUniform, kNormal, kLogUniform };

/// One Monte Carlo parameter: uniform on [a, b], normal N(a, b²), or log-uniform on [a, b].
struct RandomParameter {
  std::string key;  ///< `--set` key
  Distribution distribution = Distribution::kUniform;
  double a = 0.0;  ///< low (uniform, log-uniform) or mean (normal)
  double b = 0.0;  ///< high (uniform, log-uniform) or sigma (normal)
};

struct MonteCarlo {
  std::size_t samples = 0;  ///< 0: no Monte Carlo
  std::uint64_t seed = 0;
  std::vector<RandomParameter> parameters;
};

/// A parsed and checked sweep file.
struct SweepSpec {
  std::string source;                       ///< the sweep file as given
  std::string text;                         ///< its text
  std::string scenario;                     ///< the `scenario:` value as written
  std::string scenario_path;                ///< resolved against the sweep file's folder
  std::string scenario_text;                ///< the scenario file's text
  std::vector<std::string> runs;            ///< selected runs, in scenario order
  std::vector<std::string> base_overrides;  ///< `set:`, applied before every point's own
  std::vector<GridAxis> grid;               ///< first axis varies slowest
  MonteCarlo monte_carlo;
  /// What each run's metrics measure (sweep.csv's metric columns): from the scenario's
  /// recording with the base overrides.
  MetricSchema metrics;

  std::size_t grid_size() const;    ///< Π over the axes of their sizes (1 without a grid)
  std::size_t point_count() const;  ///< grid_size() × max(1, samples)
  /// sweep.csv parameter columns: the grid axes, then the Monte Carlo keys.
  std::vector<std::string> parameter_names() const;
  /// FNV-1a 64 of the sweep text and the scenario text: the identity a resume checks.
  std::uint64_t hash() const;
};

/// One point: its parameter values (as sweep.csv prints them) and the overrides that make it.
struct SweepPoint {
  std::size_t index = 0;
  std::vector<std::string> values;     ///< one per parameter_names()
  std::vector<std::string> overrides;  ///< base overrides, then the point's
};

/// Reads and checks a sweep file and its scenario.
/// @throws ScenarioError at file:line:column of the defect (unknown key, empty grid, num < 1,
///         negative sigma, more than kMaxSweepPoints points, …) or of the scenario's own.
SweepSpec load_sweep(const std::string& path);

/// As load_sweep() for YAML text; `source` names it in errors and its folder resolves the
/// scenario path; `scenario_text`, if given, is used instead of reading the scenario file.
SweepSpec parse_sweep(const std::string& text, const std::string& source,
                      const std::optional<std::string>& scenario_text = std::nullopt);

/// The point `index` (< point_count()): grid index ⌊index / S⌋ (row-major, first axis
/// slowest) and sample index mod S, S = max(1, samples).
SweepPoint sweep_point(const SweepSpec& spec, std::size_t index);

/// The draw of `parameter` for Monte Carlo sample `sample`: a function of (seed, sample, key)
/// only (SplitMix64 seeded by their hash; Box–Muller for the normal).
double monte_carlo_draw(const RandomParameter& parameter, std::uint64_t seed, std::size_t sample);

/// FNV-1a 64-bit hash.
std::uint64_t fnv1a64(const std::string& text, std::uint64_t h = 14695981039346656037ull);

/// `--shard K/N`: the K-th of N slices (0 ≤ K < N); point i belongs to slice i mod N.
struct ShardSpec {
  int index = 0;
  int count = 1;
};
/// @throws std::invalid_argument naming what is wrong with "K/N".
ShardSpec parse_shard(const std::string& text);

}  // namespace coop
