#pragma once
/// @file
/// The `--set` path language (internal to the scenario loader): "key.path=value" written into a
/// YAML tree before the schema reads it. Key paths are `a.b[2].c` or `a.b.2.c`; `arms.<name>`
/// addresses an arm by its name; missing intermediate keys become maps.

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <vector>

namespace coop::internal {

/// The file name of errors about a `--set` override (line and column 0).
inline constexpr const char* kOverrideSource = "--set";

/// A value written over the file's: the canonical key path it wrote and, for a `--set`, its
/// text; for a key of a run's `model:` (docs/scenario.md), where that key stands instead.
struct AppliedOverride {
  std::string path;
  std::string text;
  std::string origin;      ///< e.g. runs.heavy.model.arms.left.mass_scale; empty for a --set
  YAML::Mark origin_mark;  ///< the origin's place in the file
};

/// One segment of a key path.
struct PathSegment {
  std::string text;
  bool bracket = false;  ///< written as [i]
};

/// Splits `a.b[2].c` / `a.b.2.c` into segments.
/// @throws ScenarioError (file "--set") on a malformed path.
std::vector<PathSegment> split_path(const std::string& path);

/// The top-level key that the override `text` writes below (its key path's first segment);
/// nullopt when the text is malformed or the path starts with an index.
std::optional<std::string> override_section(const std::string& text);
/// Applies one `path=value` to the tree; returns the canonical key path it wrote (indexes in
/// brackets, arms by index) and the trimmed text.
/// @throws ScenarioError (file "--set") on a malformed override or a path the tree cannot take.
AppliedOverride apply_override(YAML::Node& root, const std::string& text);

}  // namespace coop::internal
