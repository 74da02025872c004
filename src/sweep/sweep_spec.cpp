#include "coop/sweep/sweep_spec.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "../io/limits.hpp"
#include "../io/overrides.hpp"
#include "../io/yaml_reader.hpp"
#include "coop/io/scenario.hpp"

namespace coop {

namespace {

using internal::Entry;
using internal::Field;
using internal::MapView;
using internal::Reader;
using internal::Sign;

constexpr std::size_t kMaxSweepBytes = std::size_t{1} << 20;  // 1 MiB

/// Shortest round-trip text of x.
std::string shortest(double x) { return fmt::format("{}", x); }

/// x rounded to 13 significant digits: a grid value reads as written (0.1975, not
/// 0.19749999999999998; 1e-08, not 9.99999999999998e-09 from exp(log(…))).
double round13(double x) {
  const std::string text = fmt::format("{:.13g}", x);
  double y = x;
  std::from_chars(text.data(), text.data() + text.size(), y);
  return y;
}

/// A YAML value as an override's right-hand side and as sweep.csv prints it: numbers in
/// shortest round-trip form, other scalars as written, sequences in flow style.
std::string value_text(const Reader& reader, const Field& field) {
  if (field.node.IsScalar()) {
    const std::string& s = field.node.Scalar();
    double x = 0.0;
    const char* first = s.data() + (!s.empty() && s.front() == '+' ? 1 : 0);
    const auto [end, ec] = std::from_chars(first, s.data() + s.size(), x);
    if (!s.empty() && ec == std::errc() && end == s.data() + s.size() && field.node.Tag() != "!") {
      return shortest(reader.number(field));
    }
    return s;
  }
  if (field.node.IsSequence()) {
    YAML::Emitter emitter;
    emitter << YAML::Flow << field.node;
    return emitter.c_str();
  }
  reader.fail(field, fmt::format("expected a value (a scalar or a sequence), got {}",
                                 internal::describe(field.node)));
}

/// Values of a `{from, to, num[, spacing]}` axis.
std::vector<double> spaced_values(const Reader& reader, const MapView& map) {
  const Field from_field = map.require("from");
  const Field to_field = map.require("to");
  const double from = reader.number(from_field);
  const double to = reader.number(to_field);
  const Field num_field = map.require("num");
  const int num = reader.integer(num_field, 1, static_cast<int>(kMaxSweepPoints));
  bool log = false;
  if (const auto spacing = map.get("spacing")) {
    log = reader.choice<bool>(*spacing, {{"linear", false}, {"log", true}});
  }
  if (log && !(from > 0.0 && to > 0.0)) {
    reader.fail(from_field, "spacing: log needs from > 0 and to > 0");
  }
  std::vector<double> out;
  for (int i = 0; i < num; ++i) {
    if (i == 0) {
      out.push_back(from);
    } else if (i == num - 1) {
      out.push_back(to);
    } else {
      const double s = static_cast<double>(i) / static_cast<double>(num - 1);
      // (S1) linear: v_i = from + (to − from)·i/(num − 1); log: the same on log v.
      out.push_back(round13(log ? std::exp(std::log(from) + (std::log(to) - std::log(from)) * s)
                                : from + (to - from) * s));
    }
  }
  return out;
}

struct SweepReader {
  const Reader& reader;
  std::string scenario_path;
  std::string scenario_text;
  std::vector<std::string> base;

  /// Refuses a key that --set cannot write into the scenario, or that the schema does not
  /// know, at the key's place in the sweep file. A value the schema rejects is not a defect of
  /// the sweep: that point is recorded as invalid.
  void check_key(const YAML::Mark& mark, const std::string& path, const std::string& key,
                 const std::string& value) const {
    const std::string override_text = key + "=" + value;
    try {
      YAML::Node root = YAML::Load(scenario_text);
      for (const std::string& o : base) internal::apply_override(root, o);
      internal::apply_override(root, override_text);
    } catch (const ScenarioError& e) {
      reader.fail(mark, path, fmt::format("'{}' is not a key --set accepts: {}", key, e.message()));
    }
    std::vector<std::string> overrides = base;
    overrides.push_back(override_text);
    try {
      parse_scenario(scenario_text, scenario_path, overrides);
    } catch (const ScenarioError& e) {
      if (e.message().rfind("unknown key", 0) == 0) {
        reader.fail(mark, path, fmt::format("'{}' is not a scenario key: {}", key, e.message()));
      }
    }
  }

  GridAxis axis(const Entry& entry) const {
    GridAxis a;
    a.name = entry.key;
    const Field& f = entry.value;
    std::vector<std::string> texts;
    const Field* values_field = &f;
    std::optional<MapView> map;
    std::vector<std::pair<std::string, std::vector<double>>> scale;
    std::optional<Field> list;
    if (f.node.IsSequence()) {
      list = f;
    } else if (f.node.IsMap()) {
      map.emplace(reader, f,
                  std::vector<std::string_view>{"from", "to", "num", "spacing", "values", "scale"});
      if (const auto v = map->get("values")) {
        if (map->get("from") || map->get("to") || map->get("num")) {
          reader.fail(*v, "give either values or from/to/num, not both");
        }
        list = *v;
        if (!v->node.IsSequence()) {
          reader.fail(
              *v, fmt::format("expected a list of values, got {}", internal::describe(v->node)));
        }
      }
      if (const auto s = map->get("scale")) {
        for (const Entry& e : reader.entries(*s, "a map key -> base value(s)")) {
          std::vector<double> b;
          if (e.value.node.IsSequence()) {
            if (e.value.node.size() == 0) reader.fail(e.value, "expected base values, got none");
            const Eigen::VectorXd v =
                reader.vector(e.value, e.value.node.size(), Sign::kAny, "base values");
            b.assign(v.data(), v.data() + v.size());
          } else {
            b.push_back(reader.number(e.value));
          }
          scale.emplace_back(e.key, b);
        }
        if (scale.empty()) reader.fail(*s, "expected at least one key to scale");
        if (!is_label(entry.key)) {
          reader.fail(entry.key_mark, f.path,
                      "a scale axis is named by a label of letters, digits and underscores");
        }
      }
    } else {
      reader.fail(f, fmt::format("expected a list of values or a map {{from, to, num}}, got {}",
                                 internal::describe(f.node)));
    }
    (void)values_field;
    std::vector<double> numbers;
    if (list) {
      if (list->node.size() == 0) reader.fail(*list, "empty grid: expected at least one value");
      for (std::size_t i = 0; i < list->node.size(); ++i) {
        const YAML::Node n = list->node[i];
        const Field item{n, internal::index_path(list->path, i),
                         n.IsNull() ? list->mark : n.Mark()};
        if (!scale.empty()) {
          numbers.push_back(reader.number(item));
        } else {
          texts.push_back(value_text(reader, item));
        }
      }
    } else {
      numbers = spaced_values(reader, *map);
    }
    if (!scale.empty() || !list) {
      for (double x : numbers) texts.push_back(shortest(x));
    }
    for (std::size_t i = 0; i < texts.size(); ++i) {
      std::vector<std::string> ov;
      if (scale.empty()) {
        ov.push_back(entry.key + "=" + texts[i]);
      } else {
        for (const auto& [key, b] : scale) {
          std::string v;
          if (b.size() == 1) {
            v = shortest(numbers[i] * b[0]);
          } else {
            v = "[";
            for (std::size_t k = 0; k < b.size(); ++k) {
              v += (k > 0 ? ", " : "") + shortest(numbers[i] * b[k]);
            }
            v += "]";
          }
          ov.push_back(key + "=" + v);
        }
      }
      a.overrides.push_back(ov);
    }
    a.values = texts;
    // Check every key once, with the axis's first value.
    if (scale.empty()) {
      check_key(entry.key_mark, f.path, entry.key, texts.front());
    } else {
      const Field s = *map->get("scale");
      const std::vector<Entry> keys = reader.entries(s, "a map");
      for (std::size_t k = 0; k < keys.size(); ++k) {
        const std::string& o = a.overrides.front()[k];
        check_key(keys[k].key_mark, keys[k].value.path, keys[k].key, o.substr(o.find('=') + 1));
      }
    }
    return a;
  }

  static bool is_label(const std::string& s) {
    return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
      return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
    });
  }

  RandomParameter random(const Entry& entry) const {
    RandomParameter p;
    p.key = entry.key;
    const MapView m(reader, entry.value, {"distribution", "low", "high", "mean", "sigma"});
    p.distribution = reader.choice<Distribution>(m.require("distribution"),
                                                 {{"uniform", Distribution::kUniform},
                                                  {"normal", Distribution::kNormal},
                                                  {"log_uniform", Distribution::kLogUniform}});
    const auto refuse = [&](std::string_view key) {
      if (const auto f = m.get(key)) {
        reader.fail(*f, fmt::format("'{}' does not apply to this distribution", key));
      }
    };
    if (p.distribution == Distribution::kNormal) {
      refuse("low");
      refuse("high");
      p.a = reader.number(m.require("mean"));
      const Field sigma = m.require("sigma");
      p.b = reader.number(sigma);
      if (!(p.b >= 0.0)) {
        reader.fail(sigma, fmt::format("expected sigma >= 0, got {}", sigma.node.Scalar()));
      }
    } else {
      refuse("mean");
      refuse("sigma");
      const Field low = m.require("low");
      const Field high = m.require("high");
      const bool log = p.distribution == Distribution::kLogUniform;
      p.a = reader.number(low, log ? Sign::kPositive : Sign::kAny);
      p.b = reader.number(high, log ? Sign::kPositive : Sign::kAny);
      if (!(p.b >= p.a)) {
        reader.fail(high,
                    fmt::format("expected high >= low ({}), got {}", shortest(p.a), shortest(p.b)));
      }
    }
    check_key(entry.key_mark, entry.value.path, entry.key,
              shortest(p.distribution == Distribution::kNormal ? p.a : p.a));
    return p;
  }
};

std::string read_text_file(const std::string& path, const char* what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ScenarioError(path, 0, 0, "", fmt::format("cannot read the {}: it is a directory", what));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const std::string reason =
        std::filesystem::exists(path, ec) ? "permission denied or unreadable" : "no such file";
    throw ScenarioError(path, 0, 0, "", fmt::format("cannot open the {}: {}", what, reason));
  }
  std::string text(kMaxSweepBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxSweepBytes) {
    throw ScenarioError(
        path, 0, 0, "",
        fmt::format("the {} is larger than {} bytes (1 MiB)", what, kMaxSweepBytes));
  }
  return text;
}

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

/// Uniform on (0, 1): 53 random bits, never 0.
double unit(std::uint64_t& state) {
  return (static_cast<double>(splitmix64(state) >> 11) + 0.5) * 0x1.0p-53;
}

}  // namespace

std::uint64_t fnv1a64(const std::string& text, std::uint64_t h) {
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

std::size_t SweepSpec::grid_size() const {
  std::size_t n = 1;
  for (const GridAxis& a : grid) n *= a.values.size();
  return n;
}

std::size_t SweepSpec::point_count() const {
  return grid_size() * std::max<std::size_t>(1, monte_carlo.samples);
}

std::vector<std::string> SweepSpec::parameter_names() const {
  std::vector<std::string> out;
  for (const GridAxis& a : grid) out.push_back(a.name);
  for (const RandomParameter& p : monte_carlo.parameters) out.push_back(p.key);
  return out;
}

std::uint64_t SweepSpec::hash() const {
  return fnv1a64(scenario_text, fnv1a64(std::string(1, '\0'), fnv1a64(text)));
}

double monte_carlo_draw(const RandomParameter& p, std::uint64_t seed, std::size_t sample) {
  // State from (seed, sample, key) only: no stream is shared between points or parameters.
  std::uint64_t state = fnv1a64(p.key, fnv1a64(fmt::format("{}/{}/", seed, sample)));
  const double u1 = unit(state);
  switch (p.distribution) {
    case Distribution::kUniform: return p.a + (p.b - p.a) * u1;
    case Distribution::kLogUniform:
      return std::exp(std::log(p.a) + (std::log(p.b) - std::log(p.a)) * u1);
    case Distribution::kNormal: {
      const double u2 = unit(state);
      // Box–Muller: z = √(−2 ln u₁) cos(2π u₂).
      return p.a + p.b * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
    }
  }
  return p.a;
}

SweepSpec parse_sweep(const std::string& text, const std::string& source,
                      const std::optional<std::string>& scenario_text) {
  if (text.size() > kMaxSweepBytes) {
    throw ScenarioError(source, 0, 0, "", "the sweep file is larger than 1 MiB");
  }
  if (const auto at = internal::find_binary_byte(text)) {
    throw ScenarioError(source, 0, 0, "",
                        fmt::format("not a text YAML file: byte {} is 0x{:02x}", *at + 1,
                                    static_cast<unsigned char>(text[*at])));
  }
  if (const auto at = internal::find_excess_nesting(text)) {
    throw ScenarioError(
        source, at->line, at->column, "",
        fmt::format("YAML nested deeper than {} levels", internal::kMaxNestingDepth));
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(source, e.mark.line + 1, e.mark.column + 1, "",
                        fmt::format("YAML syntax error: {}", e.msg));
  } catch (const YAML::Exception& e) {
    throw ScenarioError(source, 0, 0, "", fmt::format("cannot read YAML: {}", e.msg));
  }
  const Reader reader(source, {});
  try {
    const Field top{root, "", root.Mark()};
    if (!root.IsMap()) {
      reader.fail(top, fmt::format("expected a map with keys scenario, runs, set, grid, "
                                   "monte_carlo; got {}",
                                   internal::describe(root)));
    }
    const MapView m(reader, top, {"scenario", "runs", "set", "grid", "monte_carlo"});
    SweepSpec spec;
    spec.source = source;
    spec.text = text;
    const Field scenario_field = m.require("scenario");
    spec.scenario = reader.scalar(scenario_field, "a scenario file path");
    const std::filesystem::path p(spec.scenario);
    spec.scenario_path =
        p.is_absolute()
            ? p.string()
            : (std::filesystem::path(source).parent_path() / p).lexically_normal().string();
    try {
      spec.scenario_text =
          scenario_text ? *scenario_text : read_text_file(spec.scenario_path, "scenario file");
    } catch (const ScenarioError& e) {
      reader.fail(scenario_field, e.what());
    }
    if (const auto set = m.get("set")) {
      if (!set->node.IsSequence()) {
        reader.fail(*set, fmt::format("expected a list of \"key.path=value\" strings, got {}",
                                      internal::describe(set->node)));
      }
      for (std::size_t i = 0; i < set->node.size(); ++i) {
        const YAML::Node n = set->node[i];
        spec.base_overrides.push_back(reader.scalar(
            Field{n, internal::index_path(set->path, i), n.IsNull() ? set->mark : n.Mark()},
            "a \"key.path=value\" string"));
      }
    }
    // The scenario with the base overrides must load: its errors are its own.
    Scenario sc;
    try {
      sc = parse_scenario(spec.scenario_text, spec.scenario_path, spec.base_overrides);
    } catch (const ScenarioError& e) {
      if (e.file() == internal::kOverrideSource) {
        reader.fail(m.get("set")->mark, "set", e.what());
      }
      throw;
    }
    spec.metrics =
        metric_schema(sc.is_spatial() ? recording_columns(sc.spatial_simulation_setup())
                                      : recording_columns(sc.simulation_setup()),
                      sc.is_object_space() ? RecordingForm::kObjectSpace : RecordingForm::kPaper);
    std::vector<std::string> names;
    for (const RunSpec& r : sc.runs) names.push_back(r.name);
    if (const auto runs = m.get("runs")) {
      if (!runs->node.IsSequence() || runs->node.size() == 0) {
        reader.fail(*runs, fmt::format("expected a non-empty list of run names, got {}",
                                       internal::describe(runs->node)));
      }
      std::vector<std::string> wanted;
      for (std::size_t i = 0; i < runs->node.size(); ++i) {
        const YAML::Node n = runs->node[i];
        const Field f{n, internal::index_path(runs->path, i), n.IsNull() ? runs->mark : n.Mark()};
        const std::string name = reader.scalar(f, "a run name");
        if (std::find(names.begin(), names.end(), name) == names.end()) {
          std::vector<std::string_view> known(names.begin(), names.end());
          reader.fail(f, fmt::format("no run named '{}' in {} (runs: {})", name, spec.scenario_path,
                                     internal::join(known, ", ")));
        }
        wanted.push_back(name);
      }
      for (const std::string& n : names) {
        if (std::find(wanted.begin(), wanted.end(), n) != wanted.end()) spec.runs.push_back(n);
      }
    } else {
      spec.runs = names;
    }
    const SweepReader sr{reader, spec.scenario_path, spec.scenario_text, spec.base_overrides};
    std::vector<std::string> seen;
    const auto unique = [&](const Entry& e) {
      if (std::find(seen.begin(), seen.end(), e.key) != seen.end()) {
        reader.fail(e.key_mark, e.value.path, fmt::format("parameter '{}' is swept twice", e.key));
      }
      seen.push_back(e.key);
    };
    std::size_t points = 1;
    const auto grow = [&](std::size_t n, const Field& where) {
      if (n == 0 || points > kMaxSweepPoints / n) {
        reader.fail(where,
                    fmt::format("the sweep would have more than {} points", kMaxSweepPoints));
      }
      points *= n;
    };
    const auto grid = m.get("grid");
    if (grid) {
      const std::vector<Entry> axes = reader.entries(*grid, "a map key -> values");
      if (axes.empty()) reader.fail(*grid, "empty grid: expected at least one axis");
      for (const Entry& e : axes) {
        unique(e);
        spec.grid.push_back(sr.axis(e));
        grow(spec.grid.back().values.size(), e.value);
      }
    }
    const auto mc = m.get("monte_carlo");
    if (mc) {
      const MapView mm(reader, *mc, {"samples", "seed", "parameters"});
      const Field samples = mm.require("samples");
      spec.monte_carlo.samples =
          static_cast<std::size_t>(reader.integer(samples, 1, static_cast<int>(kMaxSweepPoints)));
      if (const auto seed = mm.get("seed")) {
        spec.monte_carlo.seed = static_cast<std::uint64_t>(reader.integer(*seed, 0));
      }
      const Field params = mm.require("parameters");
      const std::vector<Entry> entries = reader.entries(params, "a map key -> distribution");
      if (entries.empty()) reader.fail(params, "expected at least one parameter");
      for (const Entry& e : entries) {
        unique(e);
        spec.monte_carlo.parameters.push_back(sr.random(e));
      }
      grow(spec.monte_carlo.samples, samples);
    }
    if (!grid && !mc) reader.fail(top, "a sweep needs a grid, a monte_carlo section, or both");
    return spec;
  } catch (const YAML::Exception& e) {
    const int line = e.mark.is_null() ? 0 : e.mark.line + 1;
    const int column = e.mark.is_null() ? 0 : e.mark.column + 1;
    throw ScenarioError(source, line, column, "", fmt::format("cannot read YAML: {}", e.msg));
  }
}

SweepSpec load_sweep(const std::string& path) {
  return parse_sweep(read_text_file(path, "sweep file"), path);
}

SweepPoint sweep_point(const SweepSpec& spec, std::size_t index) {
  if (index >= spec.point_count()) {
    throw std::out_of_range(fmt::format("point {} of a sweep of {}", index, spec.point_count()));
  }
  SweepPoint p;
  p.index = index;
  p.overrides = spec.base_overrides;
  const std::size_t samples = std::max<std::size_t>(1, spec.monte_carlo.samples);
  std::size_t g = index / samples;
  const std::size_t sample = index % samples;
  // Row-major: the last axis varies fastest.
  std::vector<std::size_t> k(spec.grid.size());
  for (std::size_t a = spec.grid.size(); a-- > 0;) {
    k[a] = g % spec.grid[a].values.size();
    g /= spec.grid[a].values.size();
  }
  for (std::size_t a = 0; a < spec.grid.size(); ++a) {
    p.values.push_back(spec.grid[a].values[k[a]]);
    for (const std::string& o : spec.grid[a].overrides[k[a]]) p.overrides.push_back(o);
  }
  for (const RandomParameter& r : spec.monte_carlo.parameters) {
    const std::string v = shortest(monte_carlo_draw(r, spec.monte_carlo.seed, sample));
    p.values.push_back(v);
    p.overrides.push_back(r.key + "=" + v);
  }
  return p;
}

ShardSpec parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  const auto integer = [&](std::string_view s, int& out) {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return !s.empty() && ec == std::errc() && end == s.data() + s.size();
  };
  ShardSpec s;
  if (slash == std::string::npos || !integer(std::string_view(text).substr(0, slash), s.index) ||
      !integer(std::string_view(text).substr(slash + 1), s.count)) {
    throw std::invalid_argument(
        fmt::format("--shard: expected K/N with integers 0 <= K < N, got '{}'", text));
  }
  if (s.count < 1 || s.index < 0 || s.index >= s.count) {
    throw std::invalid_argument(
        fmt::format("--shard {}: expected 0 <= K < N (K is 0-based, as SLURM_ARRAY_TASK_ID with "
                    "--array=0-(N-1))",
                    text));
  }
  return s;
}

}  // namespace coop
