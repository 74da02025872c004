#include "yaml_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string_view>
#include <system_error>
#include <unordered_map>

#include "coop/io/scenario.hpp"
#include "limits.hpp"

namespace coop {

namespace {

std::string format_what(const std::string& file, int line, int column, const std::string& key,
                        const std::string& message) {
  // "file:line:column: key: message"; an unknown (0) line or column and an empty key are omitted.
  std::string where = file;
  if (line > 0) {
    where += fmt::format(":{}", line);
    if (column > 0) where += fmt::format(":{}", column);
  }
  if (key.empty()) return fmt::format("{}: {}", where, message);
  return fmt::format("{}: {}: {}", where, key, message);
}

}  // namespace

ScenarioError::ScenarioError(std::string file, int line, int column, std::string key,
                             std::string message)
    : std::runtime_error(format_what(file, line, column, key, message)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      key_(std::move(key)),
      message_(std::move(message)) {}

namespace internal {

namespace {

/// True if `path` is `prefix` or lies below it.
bool is_within(const std::string& path, const std::string& prefix) {
  if (path.size() < prefix.size() || path.compare(0, prefix.size(), prefix) != 0) return false;
  return path.size() == prefix.size() || path[prefix.size()] == '.' || path[prefix.size()] == '[';
}

/// A scalar written as a string: quoted ('…', "…") or tagged !!str.
bool is_string_scalar(const YAML::Node& node) {
  const std::string& tag = node.Tag();
  return tag == "!" || tag == "tag:yaml.org,2002:str";
}

// The scalar classifiers below are hand-written rather than std::regex: libstdc++'s regex executor
// recurses once per character, so matching a long scalar (tens of kB of digits) overflows the
// stack: a 30 000-digit number or name crashed the loader (SIGSEGV; fuzz regression).

bool is_digit(char c) { return c >= '0' && c <= '9'; }

/// Skips [0-9]* from i; returns the number of digits skipped.
std::size_t skip_digits(const std::string& s, std::size_t& i) {
  const std::size_t start = i;
  while (i < s.size() && is_digit(s[i])) ++i;
  return i - start;
}

/// YAML 1.2 core-schema float or int: [-+]? ( .d+ | d+ ( .d* )? ) ( [eE] [-+]? d+ )?
bool looks_like_number(const std::string& s) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '-' || s[i] == '+')) ++i;
  if (i < s.size() && s[i] == '.') {
    ++i;
    if (skip_digits(s, i) == 0) return false;
  } else {
    if (skip_digits(s, i) == 0) return false;
    if (i < s.size() && s[i] == '.') {
      ++i;
      skip_digits(s, i);
    }
  }
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '-' || s[i] == '+')) ++i;
    if (skip_digits(s, i) == 0) return false;
  }
  return i == s.size();
}

/// YAML's .inf, -.inf, .nan (all case variants of the core schema).
bool is_yaml_special(const std::string& s) {
  std::string_view v = s;
  if (v == ".nan" || v == ".NaN" || v == ".NAN") return true;
  if (!v.empty() && (v.front() == '-' || v.front() == '+')) v.remove_prefix(1);
  return v == ".inf" || v == ".Inf" || v == ".INF";
}

bool looks_like_integer(const std::string& s) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '-' || s[i] == '+')) ++i;
  return skip_digits(s, i) > 0 && i == s.size();
}

/// [A-Za-z0-9_]+
bool is_name(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || is_digit(c) || c == '_';
  });
}

std::string_view sign_text(Sign sign) {
  switch (sign) {
    case Sign::kAny: return "";
    case Sign::kPositive: return " > 0";
    case Sign::kNonNegative: return " >= 0";
  }
  return "";
}

}  // namespace

std::string child_path(const std::string& parent, std::string_view key) {
  if (parent.empty()) return std::string(key);
  std::string path;
  path.reserve(parent.size() + 1 + key.size());
  return path.append(parent).append(1, '.').append(key);
}

std::string index_path(const std::string& parent, std::size_t i) {
  return parent + '[' + std::to_string(i) + ']';
}

std::string join(const std::vector<std::string_view>& items, std::string_view sep) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += sep;
    out += items[i];
  }
  return out;
}

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null: return "nothing (null)";
    case YAML::NodeType::Sequence:
      return fmt::format("a sequence of {} item{}", node.size(), node.size() == 1 ? "" : "s");
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Scalar:
      if (is_string_scalar(node)) return fmt::format("the string \"{}\"", node.Scalar());
      return node.Scalar();
  }
  return "an unknown node";
}

void Reader::fail(const YAML::Mark& mark, const std::string& path,
                  const std::string& message) const {
  for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it) {
    if (is_within(path, it->path) && !it->origin.empty()) {
      // at the run's model key that wrote it (which a --set may have written in turn)
      fail(it->origin_mark, it->origin + path.substr(it->path.size()), message);
    }
    if (is_within(path, it->path)) {
      throw ScenarioError(kOverrideSource, 0, 0, path,
                          fmt::format("{} (from --set {})", message, it->text));
    }
  }
  const int line = mark.is_null() ? 0 : mark.line + 1;
  const int column = mark.is_null() ? 0 : mark.column + 1;
  throw ScenarioError(file_, line, column, path, message);
}

void Reader::fail_involving(const YAML::Mark& mark, const std::string& path,
                            std::initializer_list<std::string_view> involved,
                            const std::string& message) const {
  for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it) {
    for (const std::string_view p : involved) {
      const std::string key(p);
      if (is_within(it->path, key) || is_within(key, it->path)) {
        if (!it->origin.empty()) {
          fail(it->origin_mark, it->origin,
               is_within(path, it->path) ? message : fmt::format("{}: {}", path, message));
        }
        // Name the checked key too when the override wrote another one.
        const std::string what =
            is_within(path, it->path) ? message : fmt::format("{}: {}", path, message);
        throw ScenarioError(kOverrideSource, 0, 0, it->path,
                            fmt::format("{} (from --set {})", what, it->text));
      }
    }
  }
  fail(mark, path, message);
}

/// Keys of a map looked up by a scan before entries() switches to a hash map.
constexpr std::size_t kScanned = 16;

std::vector<Entry> Reader::entries(const Field& field, std::string_view expected) const {
  std::vector<Entry> out;
  std::unordered_map<std::string, std::size_t> seen;  // key -> index in out, past kScanned keys
  if (field.node.IsNull()) return out;
  if (!field.node.IsMap()) {
    fail(field, fmt::format("expected {}, got {}", expected, describe(field.node)));
  }
  out.reserve(field.node.size());
  for (auto it = field.node.begin(); it != field.node.end(); ++it) {
    const auto pair = *it;  // one dereference: each makes three YAML::Node handles
    const YAML::Node& key = pair.first;
    const YAML::Node& value = pair.second;
    if (!key.IsScalar()) {
      fail(key.Mark(), field.path, fmt::format("expected a key name, got {}", describe(key)));
    }
    const std::string& name = key.Scalar();
    const std::string path = child_path(field.path, name);
    // A scan of `out` for the first kScanned keys, a hash map beyond: a map with 10^5 keys
    // took O(n^2) time with the scan alone (a hang; tests/fuzz/scenario/regress_many_keys.yaml).
    std::size_t first = out.size();
    if (out.size() < kScanned) {
      for (std::size_t k = 0; k < out.size() && first == out.size(); ++k) {
        if (out[k].key == name) first = k;
      }
    } else {
      if (seen.empty()) {
        for (std::size_t k = 0; k < out.size(); ++k) seen.emplace(out[k].key, k);
      }
      const auto [at, inserted] = seen.emplace(name, out.size());
      if (!inserted) first = at->second;
    }
    if (first != out.size()) {
      fail(
          key.Mark(), path,
          fmt::format("duplicate key '{}' (first at line {})", name, out[first].key_mark.line + 1));
    }
    const YAML::Mark mark = value.IsNull() ? key.Mark() : value.Mark();
    out.push_back(Entry{name, key.Mark(), Field{value, path, mark}});
  }
  return out;
}

std::string Reader::scalar(const Field& field, std::string_view expected) const {
  if (!field.node.IsScalar()) {
    fail(field, fmt::format("expected {}, got {}", expected, describe(field.node)));
  }
  return field.node.Scalar();
}

double Reader::number(const Field& field, Sign sign) const {
  // Built only for an error: numbers are read by the hundred per sweep point.
  const auto expected = [sign] { return fmt::format("a number{}", sign_text(sign)); };
  if (!field.node.IsScalar() || is_string_scalar(field.node)) {
    fail(field, fmt::format("expected {}, got {}", expected(), describe(field.node)));
  }
  const std::string& text = field.node.Scalar();
  if (is_yaml_special(text)) {
    fail(field, fmt::format("expected a finite number{}, got {}", sign_text(sign), text));
  }
  if (!looks_like_number(text)) fail(field, fmt::format("expected {}, got {}", expected(), text));
  const char* first = text.data() + (text.front() == '+' ? 1 : 0);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(first, text.data() + text.size(), value);
  if (ec == std::errc::result_out_of_range || !std::isfinite(value)) {
    fail(field,
         fmt::format("expected a finite number{}, got {} (out of range)", sign_text(sign), text));
  }
  if (ec != std::errc() || end != text.data() + text.size()) {
    fail(field, fmt::format("expected {}, got {}", expected(), text));
  }
  if ((sign == Sign::kPositive && !(value > 0.0)) ||
      (sign == Sign::kNonNegative && !(value >= 0.0))) {
    fail(field, fmt::format("expected {}, got {}", expected(), text));
  }
  return value;
}

int Reader::integer(const Field& field, int min_value, int max_value) const {
  const auto expected = [min_value, max_value] {
    return max_value == std::numeric_limits<int>::max()
               ? fmt::format("an integer >= {}", min_value)
               : fmt::format("an integer in [{}, {}]", min_value, max_value);
  };
  if (!field.node.IsScalar() || is_string_scalar(field.node)) {
    fail(field, fmt::format("expected {}, got {}", expected(), describe(field.node)));
  }
  const std::string& text = field.node.Scalar();
  if (!looks_like_integer(text)) fail(field, fmt::format("expected {}, got {}", expected(), text));
  const char* first = text.data() + (text.front() == '+' ? 1 : 0);
  long long value = 0;
  const auto [end, ec] = std::from_chars(first, text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || value < min_value ||
      value > max_value) {
    fail(field, fmt::format("expected {}, got {}", expected(), text));
  }
  return static_cast<int>(value);
}

Eigen::VectorXd Reader::vector(const Field& field, std::size_t n, Sign sign,
                               std::string_view what) const {
  if (!field.node.IsSequence()) {
    fail(field, fmt::format("expected a sequence of {}, got {}", what, describe(field.node)));
  }
  if (field.node.size() != n) {
    fail(field, fmt::format("expected {}, got {}", what, field.node.size()));
  }
  Eigen::VectorXd v(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const YAML::Node element = field.node[i];
    const YAML::Mark mark = element.IsNull() ? field.mark : element.Mark();
    v(static_cast<Eigen::Index>(i)) = number(Field{element, index_path(field.path, i), mark}, sign);
  }
  return v;
}

std::string Reader::name(const YAML::Mark& mark, const std::string& path,
                         const YAML::Node& node) const {
  constexpr std::string_view expected = "a name of letters, digits and underscores ([A-Za-z0-9_]+)";
  if (!node.IsScalar()) {
    fail(mark, path, fmt::format("expected {}, got {}", expected, describe(node)));
  }
  const std::string& text = node.Scalar();
  if (!is_name(text)) {
    fail(mark, path, fmt::format("expected {}, got '{}'", expected, text));
  }
  return text;
}

MapView::MapView(const Reader& reader, Field field, std::vector<std::string_view> allowed)
    : reader_(reader), field_(std::move(field)) {
  // The expected form is only quoted when the node is not a map (or null).
  const bool map = field_.node.IsNull() || field_.node.IsMap();
  entries_ =
      reader_.entries(field_, map ? "" : fmt::format("a map with keys {}", join(allowed, ", ")));
  check_keys(allowed);
}

MapView::MapView(const Reader& reader, Field field, std::vector<Entry> entries,
                 const std::vector<std::string_view>& allowed)
    : reader_(reader), field_(std::move(field)), entries_(std::move(entries)) {
  check_keys(allowed);
}

void MapView::check_keys(const std::vector<std::string_view>& allowed) const {
  for (const Entry& e : entries_) {
    if (std::find(allowed.begin(), allowed.end(), e.key) == allowed.end()) {
      reader_.fail(e.key_mark, e.value.path,
                   fmt::format("unknown key '{}'; allowed keys: {}", e.key, join(allowed, ", ")));
    }
  }
}

std::optional<Field> MapView::get(std::string_view key) const {
  for (const Entry& e : entries_) {
    if (e.key == key) return e.value;
  }
  return std::nullopt;
}

Field MapView::require(std::string_view key) const {
  if (auto f = get(key)) return *f;
  reader_.fail(field_.mark, child_path(field_.path, key),
               fmt::format("missing required key '{}'", key));
}

std::optional<TextPos> find_excess_nesting(std::string_view text) {
  std::vector<std::size_t> indents;  // open block collections, by indentation
  int flow = 0;                      // open flow collections
  char quote = 0;                    // '"' or '\'' inside a quoted scalar (may span lines)
  constexpr std::size_t kNone = std::string_view::npos;
  std::size_t block_scalar_parent = kNone;  // inside a block scalar: its parent's indentation
  const auto too_deep = [&] { return static_cast<int>(indents.size()) + flow > kMaxNestingDepth; };
  int line_number = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == kNone) eol = text.size();
    std::string_view line = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    std::size_t indent = 0;
    while (indent < line.size() && line[indent] == ' ') ++indent;
    const bool blank = indent == line.size() || line[indent] == '#';
    if (block_scalar_parent != kNone) {
      if (blank || indent > block_scalar_parent) continue;
      block_scalar_parent = kNone;
    }
    std::size_t i = 0;
    if (quote == 0 && flow == 0) {
      if (blank) continue;
      while (!indents.empty() && indents.back() >= indent) indents.pop_back();
      indents.push_back(indent);
      i = indent;
      // "- - - x" and "? x" open one more collection per indicator.
      while (i < line.size() && (line[i] == '-' || line[i] == '?') &&
             (i + 1 == line.size() || line[i + 1] == ' ')) {
        ++i;
        while (i < line.size() && line[i] == ' ') ++i;
        indents.push_back(i);
        if (too_deep()) return TextPos{line_number, static_cast<int>(i) + 1};
      }
      if (too_deep()) return TextPos{line_number, static_cast<int>(i) + 1};
    }
    std::size_t content_end = line.size();  // before a comment
    for (; i < line.size(); ++i) {
      const char c = line[i];
      if (quote == '"') {
        if (c == '\\') {
          ++i;
        } else if (c == '"') {
          quote = 0;
        }
        continue;
      }
      if (quote == '\'') {
        if (c == '\'') {
          if (i + 1 < line.size() && line[i + 1] == '\'') {
            ++i;
          } else {
            quote = 0;
          }
        }
        continue;
      }
      const bool token_start = i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t' ||
                               line[i - 1] == '[' || line[i - 1] == '{' || line[i - 1] == ',';
      if (c == '#' && (i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t')) {
        content_end = i;
        break;
      }
      if ((c == '"' || c == '\'') && token_start) {
        quote = c;
      } else if ((c == '[' || c == '{') && (token_start || flow > 0)) {
        ++flow;
        if (too_deep()) return TextPos{line_number, static_cast<int>(i) + 1};
      } else if ((c == ']' || c == '}') && flow > 0) {
        --flow;
      }
    }
    // A block scalar header ("key: |", "- >-", "|2") as the line's last token.
    if (quote == 0 && flow == 0) {
      std::string_view content = line.substr(0, content_end);
      while (!content.empty() && (content.back() == ' ' || content.back() == '\t')) {
        content.remove_suffix(1);
      }
      std::size_t h = content.size();
      while (h > 0 &&
             (is_digit(content[h - 1]) || content[h - 1] == '+' || content[h - 1] == '-')) {
        --h;
      }
      if (h > 0 && (content[h - 1] == '|' || content[h - 1] == '>') &&
          (h == 1 || content[h - 2] == ' ')) {
        block_scalar_parent = indent;
      }
    }
  }
  return std::nullopt;
}

std::optional<std::size_t> find_binary_byte(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f) return i;
      ++i;
      continue;
    }
    // Lead byte of a 2-, 3- or 4-byte sequence (no overlong 2-byte forms, nothing above U+10FFFF)
    const std::size_t length = c >= 0xc2 && c <= 0xdf   ? 2
                               : c >= 0xe0 && c <= 0xef ? 3
                               : c >= 0xf0 && c <= 0xf4 ? 4
                                                        : 0;
    if (length == 0 || i + length > text.size()) return i;
    for (std::size_t k = 1; k < length; ++k) {
      if ((static_cast<unsigned char>(text[i + k]) & 0xc0) != 0x80) return i;
    }
    i += length;
  }
  return std::nullopt;
}

}  // namespace internal

}  // namespace coop
