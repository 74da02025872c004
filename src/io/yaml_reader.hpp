#pragma once
/// @file
/// Typed reading of a YAML tree for the scenario loader (internal): numbers, integers, vectors,
/// choices, names and maps with a fixed set of keys, each defect thrown as a ScenarioError at
/// the offending node (or at the `--set` that wrote it); and the checks of the raw text that run
/// before yaml-cpp parses it (nesting depth, binary bytes).

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstddef>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "overrides.hpp"

namespace coop {
struct ArmCompletion;
struct ChainIkSearchOptions;
}  // namespace coop

namespace coop::internal {

/// complete_scenario()'s options and findings, filled by the object-space reader.
struct CompletionContext {
  const ChainIkSearchOptions* search = nullptr;
  std::vector<ArmCompletion>* arms = nullptr;
};

/// A YAML node, its key path and the place that errors about it point to (the key for a null
/// value, whose own mark yaml-cpp puts after the key).
struct Field {
  YAML::Node node;
  std::string path;
  YAML::Mark mark;

  Field() = default;
  Field(YAML::Node node_, std::string path_, YAML::Mark mark_)
      : node(std::move(node_)), path(std::move(path_)), mark(mark_) {}
  Field(const Field&) = default;
  Field(Field&&) = default;
  /// Rebinds `node` to the other field's node. (YAML::Node's own assignment writes the other
  /// node's content into the node this one refers to, which would change the tree read.)
  Field& operator=(const Field& other) {
    node.reset(other.node);
    path = other.path;
    mark = other.mark;
    return *this;
  }
  Field& operator=(Field&& other) noexcept { return *this = static_cast<const Field&>(other); }
  ~Field() = default;
};

/// One key of a map and its value.
struct Entry {
  std::string key;
  YAML::Mark key_mark;
  Field value;
};

/// The sign a number must have.
enum class Sign { kAny, kPositive, kNonNegative };

/// `parent.key`, or `key` at the top level.
std::string child_path(const std::string& parent, std::string_view key);

/// `parent[i]`.
std::string index_path(const std::string& parent, std::size_t i);

/// The items separated by `sep`.
std::string join(const std::vector<std::string_view>& items, std::string_view sep);

/// A node as error messages quote it: the scalar, "the string \"…\"" for a quoted scalar,
/// "a sequence of n items", "a map" or "nothing (null)".
std::string describe(const YAML::Node& node);

/// Reads a YAML tree, reporting defects as ScenarioError at the offending node. Errors about a
/// key path written by a `--set` are reported at file "--set", line 0, with the override quoted.
class Reader {
 public:
  Reader(std::string file, std::vector<AppliedOverride> overrides)
      : file_(std::move(file)), overrides_(std::move(overrides)) {}

  /// This reader with `more` written over the tree after its own overrides (a run's model);
  /// without the completion context.
  Reader with(std::vector<AppliedOverride> more) const {
    Reader out(file_, overrides_);
    out.overrides_.insert(out.overrides_.end(), more.begin(), more.end());
    return out;
  }

  /// Set by complete_scenario(): arms may omit `seed:` (searched for), and what the task asks of
  /// each arm is recorded there.
  CompletionContext* completion = nullptr;

  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& path,
                         const std::string& message) const;

  [[noreturn]] void fail(const Field& field, const std::string& message) const {
    fail(field.mark, field.path, message);
  }

  /// As fail(), for a check that also involves the values at `involved` (key paths): when one of
  /// them, or a value below or above it, was written by a `--set`, the error points to that
  /// override rather than to the file.
  [[noreturn]] void fail_involving(const YAML::Mark& mark, const std::string& path,
                                   std::initializer_list<std::string_view> involved,
                                   const std::string& message) const;

  /// The entries of a map (a null node is an empty map); rejects non-scalar and duplicate keys.
  std::vector<Entry> entries(const Field& field, std::string_view expected) const;

  /// The text of a scalar; `expected` describes it in the error otherwise.
  std::string scalar(const Field& field, std::string_view expected) const;

  /// A finite number of the given sign (not quoted, not .inf or .nan).
  double number(const Field& field, Sign sign = Sign::kAny) const;

  /// An integer in [min_value, max_value] (not quoted).
  int integer(const Field& field, int min_value,
              int max_value = std::numeric_limits<int>::max()) const;

  /// A sequence of exactly n numbers; `what` describes them, e.g. "3 values (x, y, angle)".
  Eigen::VectorXd vector(const Field& field, std::size_t n, Sign sign, std::string_view what) const;

  /// The value paired with the scalar's text among `options`.
  template <class E>
  E choice(const Field& field,
           std::initializer_list<std::pair<std::string_view, E>> options) const {
    std::vector<std::string_view> names;
    for (const auto& option : options) names.push_back(option.first);
    const std::string expected = fmt::format("one of {}", join(names, ", "));
    const std::string text = scalar(field, expected);
    for (const auto& option : options) {
      if (option.first == text) return option.second;
    }
    fail(field, fmt::format("expected {}; got {}", expected, text));
  }

  /// A name usable in file and CSV column names: [A-Za-z0-9_]+.
  std::string name(const YAML::Mark& mark, const std::string& path, const YAML::Node& node) const;

 private:
  std::string file_;
  std::vector<AppliedOverride> overrides_;
};

/// The entries of a map with a fixed set of keys; rejects unknown keys.
class MapView {
 public:
  MapView(const Reader& reader, Field field, std::vector<std::string_view> allowed);
  /// The same over entries already taken from `field` (Reader::entries()), some of whose values
  /// may come from another tree.
  MapView(const Reader& reader, Field field, std::vector<Entry> entries,
          const std::vector<std::string_view>& allowed);

  const Field& field() const { return field_; }
  const std::vector<Entry>& entries() const { return entries_; }

  std::optional<Field> get(std::string_view key) const;

  Field require(std::string_view key) const;

 private:
  /// Rejects the first entry whose key is not in `allowed`.
  void check_keys(const std::vector<std::string_view>& allowed) const;

  const Reader& reader_;
  Field field_;
  std::vector<Entry> entries_;
};

/// 1-based line and column.
struct TextPos {
  int line = 0;
  int column = 0;
};

/// A cheap, conservative estimate of the YAML nesting depth of `text`: block collections by
/// indentation (and `- ` / `? ` indicators), flow collections by `[` `{` outside quoted scalars
/// and comments, block scalars (`|`, `>`) skipped. Returns where the depth first exceeds
/// kMaxNestingDepth, if it does. It may miscount exotic YAML; yaml-cpp's own limit backs it up.
std::optional<TextPos> find_excess_nesting(std::string_view text);

/// Offset of the first byte that cannot be in a UTF-8 text file (a NUL or other C0 control
/// other than tab, LF and CR, DEL, or a malformed UTF-8 sequence), if any.
std::optional<std::size_t> find_binary_byte(std::string_view text);

}  // namespace coop::internal
