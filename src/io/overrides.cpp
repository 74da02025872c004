#include "overrides.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <string_view>
#include <system_error>

#include "coop/io/scenario.hpp"
#include "limits.hpp"
#include "yaml_reader.hpp"

namespace coop::internal {

namespace {

/// [0-9]+
bool is_index(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

/// `s` without its leading and trailing spaces and tabs.
std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return std::string(s.substr(first, last - first + 1));
}

/// Rejects a `--set` about key `path` (file "--set", line 0).
[[noreturn]] void fail_override(const std::string& path, const std::string& message) {
  throw ScenarioError(kOverrideSource, 0, 0, path, message);
}

}  // namespace

std::vector<PathSegment> split_path(const std::string& path) {
  std::vector<PathSegment> segments;
  std::size_t i = 0;
  bool expect_segment = true;  // after '.' or at the start
  while (i < path.size()) {
    if (path[i] == '[') {
      const auto close = path.find(']', i);
      if (close == std::string::npos) fail_override(path, "unclosed '[' in the key path");
      const std::string index = path.substr(i + 1, close - i - 1);
      if (!is_index(index)) {
        fail_override(path,
                      fmt::format("expected a non-negative index inside [], got '{}'", index));
      }
      if (segments.empty()) fail_override(path, "a key path cannot start with an index");
      segments.push_back({index, true});
      i = close + 1;
      expect_segment = false;
      if (i < path.size() && path[i] != '.' && path[i] != '[') {
        fail_override(path, "expected '.' or '[' after ']'");
      }
      continue;
    }
    if (path[i] == '.') {
      if (expect_segment) fail_override(path, "empty segment in the key path");
      expect_segment = true;
      ++i;
      continue;
    }
    const auto end = path.find_first_of(".[", i);
    const std::string text = path.substr(i, end == std::string::npos ? std::string::npos : end - i);
    if (!expect_segment) fail_override(path, "expected '.' before a key");
    segments.push_back({text, false});
    expect_segment = false;
    i = end == std::string::npos ? path.size() : end;
  }
  if (expect_segment) fail_override(path, "empty segment in the key path");
  return segments;
}

std::optional<std::string> override_section(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) return std::nullopt;
  try {
    const std::vector<PathSegment> segments =
        split_path(trim(std::string_view(text).substr(0, eq)));
    if (segments.empty() || segments.front().bracket) return std::nullopt;
    return segments.front().text;
  } catch (const ScenarioError&) {
    return std::nullopt;
  }
}

AppliedOverride apply_override(YAML::Node& root, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) {
    fail_override(trim(text), fmt::format("expected key.path=value, got '{}'", text));
  }
  const std::string path = trim(std::string_view(text).substr(0, eq));
  if (path.empty()) fail_override(path, fmt::format("empty key path in '{}'", text));
  const std::string value_text = text.substr(eq + 1);
  if (find_excess_nesting(value_text)) {
    fail_override(path, fmt::format("the value '{}' is nested deeper than {} levels", value_text,
                                    kMaxNestingDepth));
  }
  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::Exception& e) {
    fail_override(path, fmt::format("cannot parse the value '{}' as YAML: {}", value_text, e.msg));
  }

  const std::vector<PathSegment> segments = split_path(path);
  if (segments.size() > static_cast<std::size_t>(kMaxNestingDepth)) {
    fail_override(path, fmt::format("the key path has {} segments; at most {} are allowed",
                                    segments.size(), kMaxNestingDepth));
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  YAML::Node current;
  current.reset(root);
  std::string canonical;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const PathSegment& seg = segments[s];
    const bool last = s + 1 == segments.size();
    const std::string here = canonical.empty() ? "the top level" : fmt::format("'{}'", canonical);
    YAML::Node next;
    if (current.IsSequence()) {
      std::size_t index = 0;
      if (is_index(seg.text)) {
        // Not std::stoul, which throws std::out_of_range on a huge index (fuzz regression).
        const char* const digits = seg.text.data();
        const char* const digits_end = digits + seg.text.size();
        const auto [end, ec] = std::from_chars(digits, digits_end, index);
        if (ec != std::errc() || end != digits_end || index >= current.size()) {
          fail_override(path, fmt::format("index {} is out of range: {} has {} item{}", seg.text,
                                          here, current.size(), current.size() == 1 ? "" : "s"));
        }
      } else if (canonical == "arms") {
        // arms.<name> addresses an arm by its name.
        bool found = false;
        for (std::size_t i = 0; i < current.size() && !found; ++i) {
          const YAML::Node arm = current[i];
          if (arm.IsMap() && arm["name"] && arm["name"].IsScalar() &&
              arm["name"].Scalar() == seg.text) {
            index = i;
            found = true;
          }
        }
        if (!found) fail_override(path, fmt::format("no arm is named '{}'", seg.text));
      } else {
        fail_override(path,
                      fmt::format("{} is a sequence: expected an index, got '{}'", here, seg.text));
      }
      canonical = index_path(canonical, index);
      if (last) {
        current[index] = value;
      } else {
        next.reset(current[index]);
      }
    } else if (current.IsMap() || current.IsNull()) {
      if (seg.bracket) {
        fail_override(path, fmt::format("{} is not a sequence: cannot index it", here));
      }
      canonical = child_path(canonical, seg.text);
      if (last) {
        current[seg.text] = value;
      } else {
        // A missing (or null) intermediate key becomes an empty map.
        const YAML::Node child = current[seg.text];
        if (!child.IsDefined() || child.IsNull()) {
          current[seg.text] = YAML::Node(YAML::NodeType::Map);
        }
        next.reset(current[seg.text]);
      }
    } else {
      fail_override(path, fmt::format("{} is a scalar: cannot index it with '{}'", here, seg.text));
    }
    if (!last) current.reset(next);
  }
  return {canonical, trim(text), {}, YAML::Mark::null_mark()};
}

}  // namespace coop::internal
