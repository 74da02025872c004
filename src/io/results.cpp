#include "coop/io/results.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#ifndef COOP_VERSION
#define COOP_VERSION "unknown"
#endif

namespace coop {

namespace {

// The object-space form (docs/output.md): internal wrenches h_r… (world frame), e_p_o, e_R_o.
RunSummary summarize_object_space(RunSummary s, const Recording& rec) {
  s.object_space_form = true;
  for (const WrenchColumns& group : internal_wrench_columns(rec.columns)) {
    WrenchSummary w;
    w.name = group.name;
    w.components = group.components;
    for (const std::size_t k : group.columns) {
      w.initial.push_back(rec.at(0, k));
      w.final.push_back(rec.at(s.rows - 1, k));
      double peak = 0.0;
      for (std::size_t r = 0; r < s.rows; ++r) peak = std::max(peak, std::abs(rec.at(r, k)));
      w.peak_abs.push_back(peak);
    }
    s.internal_wrenches.push_back(std::move(w));
  }
  for (std::size_t c = 0; c < rec.columns.size(); ++c) {
    if (rec.columns[c].rfind("squeeze_", 0) != 0) continue;
    RunSummary::Squeeze q;
    q.arm = rec.columns[c].substr(8);
    q.initial = q.min = q.max = rec.at(0, c);
    q.final = rec.at(s.rows - 1, c);
    for (std::size_t r = 0; r < s.rows; ++r) {
      q.min = std::min(q.min, rec.at(r, c));
      q.max = std::max(q.max, rec.at(r, c));
    }
    s.squeeze.push_back(q);
  }
  const std::size_t ep = rec.column("e_p_o");
  const std::size_t er = rec.column("e_R_o");
  double sum_sq = 0.0;
  for (std::size_t r = 0; r < s.rows; ++r) {
    const double e = rec.at(r, ep);
    sum_sq += e * e;
    s.tracking_max = std::max(s.tracking_max, e);
    s.orientation_error_max = std::max(s.orientation_error_max, rec.at(r, er));
  }
  s.tracking_rms = std::sqrt(sum_sq / static_cast<double>(s.rows));
  return s;
}

}  // namespace

std::vector<WrenchColumns> internal_wrench_columns(const std::vector<std::string>& cols) {
  std::vector<WrenchColumns> out;
  for (std::size_t c = 0; c < cols.size(); ++c) {
    // h_r_fx or h_rK_fx (K digits): not h_<arm>_fx of an arm whose name starts with r.
    const std::string& n = cols[c];
    if (n.rfind("h_r", 0) != 0 || n.size() < 6 || n.substr(n.size() - 3) != "_fx") continue;
    const std::string index = n.substr(3, n.size() - 6);
    if (!std::all_of(index.begin(), index.end(), [](char ch) { return ch >= '0' && ch <= '9'; })) {
      continue;
    }
    WrenchColumns w;
    w.name = n.substr(0, n.size() - 3);
    for (std::size_t k = c; k < cols.size() && cols[k].rfind(w.name + "_", 0) == 0 &&
                            cols[k].rfind(w.name + "_obj", 0) != 0;
         ++k) {
      w.components.push_back(cols[k].substr(w.name.size() + 1));
      w.columns.push_back(k);
    }
    out.push_back(std::move(w));
  }
  return out;
}

RunSummary summarize(const std::string& name, const std::string& controller,
                     const Recording& recording, const SimulationStats& stats) {
  RunSummary s;
  s.name = name;
  s.controller = controller;
  s.stats = stats;
  s.rows = recording.rows();
  s.min_task_singular_value = recording.min_task_singular_value;
  // q_<arm>_<k> columns name the joints, in stacked order (else "joint <k>", 1-based).
  std::vector<std::string> joints;
  for (const std::string& c : recording.columns) {
    if (c.rfind("q_", 0) == 0) joints.push_back(c.substr(2));
  }
  const auto joint_name = [&joints](std::size_t k) {
    return k < joints.size() ? joints[k] : fmt::format("joint {}", k + 1);
  };
  for (std::size_t k = 0; k < stats.position_limits.size(); ++k) {
    const LimitExcursion& z = stats.position_limits[k];
    if (z.instants > 0) s.position_limits_hit.emplace_back(joint_name(k), z);
  }
  for (std::size_t k = 0; k < stats.velocity_limits.size(); ++k) {
    const LimitExcursion& z = stats.velocity_limits[k];
    if (z.instants > 0) s.velocity_limits_hit.emplace_back(joint_name(k), z);
  }
  // tau_<arm>_<k> columns name the joints, in stacked order.
  std::size_t joint = 0;
  for (const std::string& c : recording.columns) {
    if (c.rfind("tau_", 0) != 0) continue;
    if (joint < stats.torque_saturation.size()) {
      const TorqueSaturation& z = stats.torque_saturation[joint];
      if (z.instants > 0) s.torque_limits_hit.emplace_back(c.substr(4), z);
      if (z.peak_ratio > s.peak_torque_ratio) {
        s.peak_torque_ratio = z.peak_ratio;
        s.peak_torque_joint = c.substr(4);
      }
    }
    ++joint;
  }
  if (s.rows == 0) return s;
  if (recording.form == RecordingForm::kObjectSpace) {
    return summarize_object_space(std::move(s), recording);
  }
  const std::size_t fx = recording.column("h_r_fx");
  const std::size_t pax = recording.column("p_a_x");
  const std::size_t refx = recording.column("p_a_ref_x");
  double sum_sq = 0.0;
  double max_sq = 0.0;
  for (std::size_t r = 0; r < s.rows; ++r) {
    for (std::size_t c = 0; c < 3; ++c) {
      s.h_r_peak[static_cast<Eigen::Index>(c)] =
          std::max(s.h_r_peak[static_cast<Eigen::Index>(c)], std::abs(recording.at(r, fx + c)));
    }
    const double ex = recording.at(r, refx) - recording.at(r, pax);
    const double ey = recording.at(r, refx + 1) - recording.at(r, pax + 1);
    const double e2 = ex * ex + ey * ey;
    sum_sq += e2;
    max_sq = std::max(max_sq, e2);
  }
  s.tracking_rms = std::sqrt(sum_sq / static_cast<double>(s.rows));
  s.tracking_max = std::max(s.tracking_max, std::sqrt(max_sq));  // √ is monotonic: max √ = √ max
  for (std::size_t c = 0; c < 3; ++c) {
    s.h_r_initial[static_cast<Eigen::Index>(c)] = recording.at(0, fx + c);
    s.h_r_final[static_cast<Eigen::Index>(c)] = recording.at(s.rows - 1, fx + c);
  }
  return s;
}

void write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp =
      path.parent_path() / fmt::format(".{}.{}.tmp", path.filename().string(), ::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw std::runtime_error(
          fmt::format("{}: cannot write: {}", path.string(), std::strerror(errno)));
    }
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.flush();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error(fmt::format("{}: write failed", path.string()));
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(
        fmt::format("{}: cannot rename into place: {}", path.string(), ec.message()));
  }
}

std::string to_csv(const Recording& recording) {
  std::string out;
  out.reserve(recording.values.size() * 20 + 1024);
  for (std::size_t c = 0; c < recording.columns.size(); ++c) {
    if (c > 0) out += ',';
    out += recording.columns[c];
  }
  out += '\n';
  const std::size_t nc = recording.columns.size();
  for (std::size_t r = 0; r < recording.rows(); ++r) {
    for (std::size_t c = 0; c < nc; ++c) {
      if (c > 0) out += ',';
      fmt::format_to(std::back_inserter(out), "{}", recording.at(r, c));
    }
    out += '\n';
  }
  return out;
}

namespace {
nlohmann::ordered_json vec(const Vector3& v) {
  return nlohmann::ordered_json::array({v.x(), v.y(), v.z()});
}

// The counters of both forms, then, for runs with torque limits on, "peak_torque_over_limit"
// and "torque_limits_hit": {joint: {instants, first_time, peak_demand_over_limit}}.
void add_counters(nlohmann::ordered_json& run, const RunSummary& s) {
  run["steps"] = s.stats.steps;
  run["rejected_steps"] = s.stats.rejected_steps;
  run["rhs_evaluations"] = s.stats.rhs_evaluations;
  run["jacobians"] = s.stats.jacobians;
  run["decompositions"] = s.stats.decompositions;
  run["wall_time"] = s.stats.wall_time_s;
  run["rows"] = s.rows;
  const auto excursions = [](const std::vector<std::pair<std::string, LimitExcursion>>& hits,
                             const char* peak) {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    for (const auto& [joint, z] : hits) {
      j[joint] = {{"instants", z.instants}, {"first_time", z.first_time}, {peak, z.peak}};
    }
    return j;
  };
  if (!s.stats.position_limits.empty()) {
    run["position_limits_hit"] = excursions(s.position_limits_hit, "peak_beyond_limit");
    run["velocity_limits_hit"] = excursions(s.velocity_limits_hit, "peak_rate_over_limit");
  }
  if (s.health) {
    nlohmann::ordered_json findings = nlohmann::ordered_json::array();
    for (const HealthFinding& f : s.health->findings) {
      findings.push_back({{"code", f.code},
                          {"time", std::isnan(f.time) ? nlohmann::ordered_json(nullptr)
                                                      : nlohmann::ordered_json(f.time)},
                          {"what", f.what},
                          {"value", f.value},
                          {"bound", f.bound}});
    }
    run["health"] = {{"ok", s.health->ok()}, {"findings", findings}};
  }
  if (s.stats.torque_saturation.empty()) return;
  nlohmann::ordered_json hits = nlohmann::ordered_json::object();
  for (const auto& [joint, z] : s.torque_limits_hit) {
    hits[joint] = {{"instants", z.instants},
                   {"first_time", z.first_time},
                   {"peak_demand_over_limit", z.peak_ratio}};
  }
  run["torque_limits_hit"] = hits;
  run["peak_torque_over_limit"] = {{"joint", s.peak_torque_joint}, {"ratio", s.peak_torque_ratio}};
}
}  // namespace

std::string to_summary_json(const std::string& scenario, const std::vector<RunSummary>& runs,
                            const std::vector<std::pair<std::string, std::string>>& failures,
                            const std::string& interrupted,
                            const std::vector<ReferenceBranch>& branches) {
  nlohmann::ordered_json j;
  j["coop_version"] = COOP_VERSION;
  j["scenario"] = scenario;
  j["scenario_file"] = "scenario.yaml";
  j["units"] = {{"h_r", "[N, N, N m], tension positive"}, {"tracking", "m"}, {"wall_time", "s"}};
  nlohmann::ordered_json jr = nlohmann::ordered_json::object();
  const bool object_space = !runs.empty() && runs.front().object_space_form;
  if (!runs.empty()) {
    j["form"] = to_string(object_space ? RecordingForm::kObjectSpace : RecordingForm::kPaper);
  }
  if (object_space) {
    j["units"] = {{"internal_wrenches", "[N, N m], world frame, at the object centre"},
                  {"squeeze",
                   "N, tension positive, along the line from the object centre to "
                   "the grasp point"},
                  {"tracking", "m"},
                  {"orientation_error", "rad"},
                  {"wall_time", "s"}};
  }
  for (const RunSummary& s : runs) {
    if (s.object_space_form) {
      nlohmann::ordered_json jw = nlohmann::ordered_json::object();
      for (const WrenchSummary& w : s.internal_wrenches) {
        jw[w.name] = {{"components", w.components},
                      {"initial", w.initial},
                      {"final", w.final},
                      {"peak_abs", w.peak_abs}};
      }
      nlohmann::ordered_json jq = nlohmann::ordered_json::object();
      for (const RunSummary::Squeeze& q : s.squeeze) {
        jq[q.arm] = {{"initial", q.initial}, {"final", q.final}, {"min", q.min}, {"max", q.max}};
      }
      jr[s.name] = {
          {"controller", s.controller},
          {"internal_wrenches", jw},
          {"squeeze", jq},
          {"tracking_error_rms", s.tracking_rms},
          {"tracking_error_max", s.tracking_max},
          {"orientation_error_max", s.orientation_error_max},
      };
      add_counters(jr[s.name], s);
      if (!s.model.empty()) jr[s.name]["model"] = s.model;
      continue;
    }
    jr[s.name] = {
        {"controller", s.controller},
        {"h_r_initial", vec(s.h_r_initial)},
        {"h_r_final", vec(s.h_r_final)},
        {"h_r_peak_abs", vec(s.h_r_peak)},
        {"h_r_final_force_norm", s.h_r_final.head<2>().norm()},
        {"tracking_error_rms", s.tracking_rms},
        {"tracking_error_max", s.tracking_max},
        {"min_task_singular_value", s.min_task_singular_value},
    };
    add_counters(jr[s.name], s);
    if (!s.model.empty()) jr[s.name]["model"] = s.model;
  }
  j["runs"] = jr;
  nlohmann::ordered_json jf = nlohmann::ordered_json::object();
  for (const auto& [name, message] : failures) jf[name] = message;
  if (!failures.empty()) j["failed"] = jf;
  if (!interrupted.empty()) j["interrupted"] = interrupted;
  if (!branches.empty()) {
    nlohmann::ordered_json jb = nlohmann::ordered_json::object();
    for (const ReferenceBranch& b : branches) {
      jb[b.arm] = {
          {"elbow_requested", to_string(b.requested)},
          {"seeded", b.seeded},
          {"elbow_at_start", to_string(b.at_start)},
          {"branch_changes_at", std::isnan(b.changes_at) ? nlohmann::ordered_json(nullptr)
                                                         : nlohmann::ordered_json(b.changes_at)}};
    }
    j["reference"] = jb;
  }
  return j.dump(2) + "\n";
}

}  // namespace coop
