// A run's own model (docs/scenario.md, "A run's own model"): the keys of `runs.<name>.model`
// as the file's model keys they stand for, written over a copy of the tree.

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "coop/io/scenario.hpp"
#include "scenario_readers.hpp"
#include "yaml_reader.hpp"

namespace coop::internal {

namespace {

/// `node` with `value` at `path` below it, `node` itself unchanged: the maps and sequences along
/// the path are new, every other item is shared with `node` (its marks kept for errors).
YAML::Node with_value(const YAML::Node& node, std::span<const std::string> path,
                      const YAML::Node& value) {
  if (path.empty()) return value;
  if (node.IsSequence()) {
    const std::size_t index = std::stoul(path.front());  // written below, in range
    YAML::Node out(YAML::NodeType::Sequence);
    for (std::size_t k = 0; k < node.size(); ++k) {
      out.push_back(k == index ? with_value(node[k], path.subspan(1), value) : node[k]);
    }
    return out;
  }
  YAML::Node out(YAML::NodeType::Map);
  bool found = false;
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string key = kv.first.Scalar();  // the file's keys are scalars (read already)
      if (key == path.front()) {
        out[key] = with_value(kv.second, path.subspan(1), value);
        found = true;
      } else {
        out[key] = kv.second;
      }
    }
  }
  if (!found) out[path.front()] = with_value(YAML::Node(), path.subspan(1), value);
  return out;
}

std::string flow_text(const YAML::Node& node) {
  YAML::Emitter e;
  e << YAML::Flow << node;
  return e.c_str();
}

}  // namespace

RunModelTree read_run_model(const Reader& r, const MapView& top, const Field& model,
                            const Scenario& sc) {
  struct Key {
    std::vector<std::string> target;  ///< the file's key path, segment by segment
    Field value;
  };
  std::vector<Key> keys;
  const MapView m(r, model, {"arms", "object"});
  if (auto arms = m.get("arms")) {
    std::vector<std::string> names;
    for (int i = 0; i < sc.n_arms(); ++i) {
      const auto a = static_cast<std::size_t>(i);
      names.push_back(sc.is_spatial() ? sc.spatial->plant.arms[a].name : sc.plant.arms[a].name);
    }
    for (const Entry& e : r.entries(*arms, "a map from arm name to {mass_scale, links, stick}")) {
      const auto it = std::find(names.begin(), names.end(), e.key);
      if (it == names.end()) {
        r.fail(e.key_mark, e.value.path,
               fmt::format("unknown arm '{}'; arms are: {}", e.key,
                           join(std::vector<std::string_view>(names.begin(), names.end()), ", ")));
      }
      const std::string index = std::to_string(it - names.begin());
      const MapView am(r, e.value, {"mass_scale", "links", "stick"});
      for (const char* key : {"mass_scale", "links"}) {
        if (auto f = am.get(key)) keys.push_back({{"arms", index, "model", key}, *f});
      }
      if (auto f = am.get("stick")) {
        if (!sc.is_object_space()) {
          r.fail(*f,
                 "'stick' belongs to the object-space form; the paper's form takes the sticks "
                 "from the object's modelled length (model.object.length)");
        }
        keys.push_back({{"arms", index, "stick"}, *f});
      }
    }
  }
  if (auto object = m.get("object")) {
    const ObjectType type = sc.is_spatial() ? sc.spatial->plant.object.type : sc.plant.object.type;
    const MapView om(r, *object, {"length", "mass", "com", "inertia", "grasps"});
    for (const Entry& e : om.entries()) {
      const bool elastic_key = e.key == "length";
      if (type == ObjectType::kNone || elastic_key != (type == ObjectType::kElastic)) {
        r.fail(e.key_mark, e.value.path,
               fmt::format("'{}' does not belong to {}: an elastic object's model takes length, "
                           "a rigid one's mass, com, inertia and grasps",
                           e.key,
                           type == ObjectType::kNone      ? "a scenario without an object"
                           : type == ObjectType::kElastic ? "an elastic object"
                                                          : "a rigid object"));
      }
      keys.push_back({elastic_key ? std::vector<std::string>{"object", "model_length"}
                                  : std::vector<std::string>{"object", "model", e.key},
                      e.value});
    }
  }
  RunModelTree out;
  if (keys.empty()) return out;
  // The top level as read (its values shared), then each key written over a copy of its path.
  out.root = YAML::Node(YAML::NodeType::Map);
  for (const Entry& e : top.entries()) out.root[e.key] = e.value.node;
  for (const Key& k : keys) {
    std::string path;
    for (std::size_t s = 0; s < k.target.size(); ++s) {
      const bool index = s > 0 && k.target[s - 1] == "arms";
      path = index ? index_path(path, std::stoul(k.target[s])) : child_path(path, k.target[s]);
    }
    out.root = with_value(out.root, k.target, k.value.node);
    out.applied.push_back({path, "", k.value.path, k.value.mark});
    out.keys.push_back(fmt::format("{}={}", path, flow_text(k.value.node)));
  }
  return out;
}

}  // namespace coop::internal
