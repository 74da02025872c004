#include "coop/sweep/sweep_runner.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "coop/io/health.hpp"
#include "coop/io/results.hpp"
#include "coop/io/scenario.hpp"
#include "coop/sim/simulator.hpp"
#include "sweep_session.hpp"

#ifndef COOP_VERSION
#define COOP_VERSION "unknown"
#endif

namespace coop {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kRecordsHeader = "# coop sweep records 2 ";

std::string hex(std::uint64_t h) { return fmt::format("{:016x}", h); }

std::string number_text(double x) { return std::isnan(x) ? "nan" : fmt::format("{}", x); }

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

const char* to_string(PointStatus status) {
  switch (status) {
    case PointStatus::kOk: return "ok";
    case PointStatus::kDiverged: return "diverged";
    case PointStatus::kInvalid: return "invalid";
  }
  return "?";
}

std::vector<PointResult> evaluate_point(const SweepSpec& spec, std::size_t index,
                                        const std::atomic<bool>* stop, const fs::path& keep_dir) {
  return evaluate_point(spec, ScenarioDocument(spec.scenario_text, spec.scenario_path), index, stop,
                        keep_dir);
}

std::vector<PointResult> evaluate_point(const SweepSpec& spec, const ScenarioDocument& document,
                                        std::size_t index, const std::atomic<bool>* stop,
                                        const fs::path& keep_dir) {
  using Clock = std::chrono::steady_clock;
  const SweepPoint point = sweep_point(spec, index);
  std::vector<PointResult> out;
  const auto invalid = [&](const std::string& reason, double seconds) {
    out.clear();
    for (const std::string& run : spec.runs) {
      PointResult r;
      r.index = index;
      r.run = run;
      r.status = PointStatus::kInvalid;
      r.failed_at = kNaN;
      r.reason = reason;
      r.metrics = unmeasured_metrics(spec.metrics, SimulationStats{});
      r.wall_time_s = seconds / static_cast<double>(spec.runs.size());
      out.push_back(r);
    }
    return out;
  };
  const Clock::time_point t0 = Clock::now();
  const auto seconds = [](Clock::time_point from) {
    return std::chrono::duration<double>(Clock::now() - from).count();
  };
  Scenario sc;
  SimulationSetup setup;
  SpatialSimulationSetup spatial_setup;
  HealthInputs health;
  try {
    sc = document.read(point.overrides, !keep_dir.empty());
    health = health_inputs(sc);
    if (sc.is_spatial()) {
      spatial_setup = sc.spatial_simulation_setup();
    } else {
      setup = sc.simulation_setup();
    }
    // Without --keep-runs only the metrics and the health verdict are kept: record nothing else
    // (docs/sweep.md). The object-space form has no metrics-only recording yet: it records
    // everything. Nor do joints with effort limits that simulation.torque_limits does not
    // apply: the verdict's torque_demand then reads the recorded τ.
    const bool unapplied_limits =
        !health.torque_limits && std::any_of(health.effort.begin(), health.effort.end(),
                                             [](double e) { return std::isfinite(e); });
    const bool metrics_only = keep_dir.empty() && !sc.is_object_space() && !unapplied_limits;
    for (SimulationOptions* o : {&setup.options, &spatial_setup.options}) {
      o->recording = metrics_only ? RecordingContent::kMetrics : RecordingContent::kFull;
      o->time_integration = !keep_dir.empty();  // summary.json reports it
    }
  } catch (const ScenarioError& e) {
    return invalid(e.what(), seconds(t0));
  } catch (const std::invalid_argument& e) {
    return invalid(e.what(), seconds(t0));
  }
  const double load_time = seconds(t0);
  const fs::path pdir = keep_dir.empty() ? fs::path() : keep_dir / fmt::format("point_{}", index);
  if (!pdir.empty()) {
    fs::create_directories(pdir);
    write_file_atomically(pdir / "scenario.yaml", relocated_text(sc, pdir));
  }
  std::vector<RunSummary> summaries;
  std::vector<std::pair<std::string, std::string>> failures;
  for (const std::string& name : spec.runs) {
    const auto it = std::find_if(sc.runs.begin(), sc.runs.end(),
                                 [&](const RunSpec& r) { return r.name == name; });
    PointResult r;
    r.index = index;
    r.run = name;
    r.failed_at = kNaN;
    const Clock::time_point t1 = Clock::now();
    if (it == sc.runs.end()) {
      r.status = PointStatus::kInvalid;
      r.reason = fmt::format("no run named '{}' at this point", name);
      r.metrics = unmeasured_metrics(spec.metrics, SimulationStats{});
    } else {
      SimulationStats stats;
      try {
        // A run with its own model: the controllers and start it believes, the point's options.
        const auto own = [&](auto run_setup, const auto& point_setup) {
          run_setup.options = point_setup.options;
          return run_setup;
        };
        const Recording rec =
            sc.is_spatial()
                ? simulate(it->model ? own(sc.spatial_simulation_setup(*it), spatial_setup)
                                     : spatial_setup,
                           it->controller, &stats, stop)
                : simulate(it->model ? own(sc.simulation_setup(*it), setup) : setup, it->controller,
                           &stats, stop);
        r.metrics = sweep_metrics(rec, stats, spec.metrics);
        const HealthVerdict verdict =
            assess_health(rec, stats, it->model ? health_inputs(sc, *it) : health);
        r.health = finding_codes(verdict);
        if (!pdir.empty()) {
          write_file_atomically(pdir / (name + ".csv"), to_csv(rec));
          summaries.push_back(
              summarize(name, std::string(coop::to_string(it->controller.type)), rec, stats));
          summaries.back().health = verdict;
          summaries.back().model = it->model_keys;
        }
      } catch (const SimulationInterrupted&) {
        throw;
      } catch (const SimulationError& e) {
        r.status = PointStatus::kDiverged;
        r.failed_at = e.time();
        r.reason = e.what();
        r.metrics = unmeasured_metrics(spec.metrics, e.stats());
        if (!pdir.empty()) {
          write_file_atomically(pdir / (name + ".partial.csv"), to_csv(e.partial()));
          failures.emplace_back(name, e.what());
        }
      } catch (const std::invalid_argument& e) {
        r.status = PointStatus::kInvalid;
        r.reason = e.what();
        r.metrics = unmeasured_metrics(spec.metrics, stats);
      }
    }
    r.wall_time_s = seconds(t1) + load_time / static_cast<double>(spec.runs.size());
    out.push_back(r);
  }
  if (!pdir.empty()) {
    write_file_atomically(pdir / "summary.json",
                          to_summary_json(sc.source, summaries, failures, "", sc.branches));
  }
  return out;
}

namespace internal {

std::string csv_field(const std::string& text) {
  std::string t = text;
  std::replace(t.begin(), t.end(), '\n', ' ');
  std::replace(t.begin(), t.end(), '\r', ' ');
  if (t.find_first_of(",\"") == std::string::npos) return t;
  std::string out = "\"";
  for (const char c : t) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

namespace {

/// status,health,failed_at,reason,<metrics>
std::string result_text(const PointResult& r) {
  std::string s = fmt::format("{},{},{},{}", to_string(r.status), csv_field(r.health),
                              number_text(r.failed_at), csv_field(r.reason));
  for (const std::string& f : metric_fields(r.metrics)) s += "," + f;
  return s;
}

/// Number of fields of a record line.
std::size_t record_field_count(const SweepSpec& spec) {
  return 2 + 4 + metric_columns(spec.metrics).size() + 2;
}

}  // namespace

std::string record_lines(const std::vector<PointResult>& results) {
  std::string out;
  for (const PointResult& r : results) {
    const std::string body = fmt::format("{},{},{},{}", r.index, csv_field(r.run), result_text(r),
                                         number_text(r.wall_time_s));
    out += body + "," + hex(fnv1a64(body)) + "\n";
  }
  return out;
}

std::map<std::pair<std::size_t, std::string>, Record> read_records(const fs::path& dir,
                                                                   const SweepSpec& spec) {
  std::map<std::pair<std::size_t, std::string>, Record> out;
  const fs::path rdir = dir / "records";
  std::error_code ec;
  if (!fs::is_directory(rdir, ec)) return out;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(rdir)) {
    if (e.path().extension() == ".csv") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  const std::string header = kRecordsHeader + hex(spec.hash());
  for (const fs::path& f : files) {
    const std::string text = read_file(f);
    std::size_t pos = text.find('\n');
    if (pos == std::string::npos) continue;  // a header torn by a crash: no records yet
    if (text.compare(0, pos, header) != 0) {
      throw SweepFolderError(fmt::format(
          "{}: records of another sweep (header '{}', expected '{}'): the sweep file or its "
          "scenario changed; use another --out folder",
          f.string(), text.substr(0, std::min<std::size_t>(pos, 80)), header));
    }
    ++pos;
    while (pos < text.size()) {
      const std::size_t end = text.find('\n', pos);
      if (end == std::string::npos) break;  // torn last line
      const std::string line = text.substr(pos, end - pos);
      pos = end + 1;
      const std::size_t comma = line.rfind(',');
      if (comma == std::string::npos ||
          line.substr(comma + 1) != hex(fnv1a64(line.substr(0, comma)))) {
        continue;
      }
      const std::vector<std::string> fields = split_csv(line.substr(0, comma));
      if (fields.size() + 1 != record_field_count(spec)) continue;
      Record r;
      r.status = fields[2];
      r.health = fields[3];
      for (std::size_t i = 2; i + 1 < fields.size(); ++i) {
        r.result += (i > 2 ? "," : "") + csv_field(fields[i]);
      }
      r.wall_time = fields.back();
      std::size_t index = 0;
      try {
        index = std::stoul(fields[0]);
      } catch (const std::exception&) {
        continue;
      }
      out.emplace(std::make_pair(index, fields[1]), std::move(r));
    }
  }
  return out;
}

RecordWriter::RecordWriter(const fs::path& path, std::uint64_t hash) : path_(path) {
  fs::create_directories(path.parent_path());
  std::string text = fs::exists(path) ? read_file(path) : std::string();
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw std::runtime_error(
        fmt::format("{}: cannot open: {}", path.string(), std::strerror(errno)));
  }
  // Cut a torn last line (or a torn header) off before appending.
  const std::size_t keep = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
  if (::ftruncate(fd_, static_cast<off_t>(keep)) != 0 || ::lseek(fd_, 0, SEEK_END) < 0) {
    throw std::runtime_error(
        fmt::format("{}: cannot truncate: {}", path.string(), std::strerror(errno)));
  }
  if (keep == 0) append(kRecordsHeader + hex(hash) + "\n");
}

RecordWriter::~RecordWriter() {
  if (fd_ >= 0) {
    ::fdatasync(fd_);
    ::close(fd_);
  }
}

void RecordWriter::append(const std::string& lines) {
  bool sync = false;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::size_t done = 0;
    while (done < lines.size()) {
      const ssize_t n = ::write(fd_, lines.data() + done, lines.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        throw std::runtime_error(
            fmt::format("{}: write failed: {}", path_.string(), std::strerror(errno)));
      }
      done += static_cast<std::size_t>(n);
    }
    const auto now = std::chrono::steady_clock::now();
    if (now - last_sync_ >= kSyncPeriod) {
      last_sync_ = now;
      sync = true;
    }
  }
  // Outside the lock: the other threads keep appending while the disk syncs.
  if (sync && ::fdatasync(fd_) != 0) {
    throw std::runtime_error(
        fmt::format("{}: fdatasync failed: {}", path_.string(), std::strerror(errno)));
  }
}

std::string writer_name(const ShardSpec& shard) {
  return shard.count == 1 ? std::string("main")
                          : fmt::format("shard-{}-of-{}", shard.index, shard.count);
}

SweepSession::SweepSession(const SweepSpec& spec, const fs::path& dir, const SweepOptions& options,
                           const std::string& writer)
    : spec_(spec), options_(options) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw SweepFolderError(fmt::format("{}: --out: cannot create the sweep folder: {}",
                                       dir.string(), ec ? ec.message() : "not a directory"));
  }
  const fs::path own = dir / "records" / (writer + ".csv");
  if (!options.resume) {
    bool taken = fs::exists(own) || fs::exists(dir / "sweep.csv");
    if (options.shard.count == 1 && fs::is_directory(dir / "records")) {
      taken = taken || !fs::is_empty(dir / "records");
    }
    if (taken) {
      throw SweepFolderError(fmt::format(
          "{}: the folder already holds this or another sweep's records; add --resume to run "
          "only the missing points, or choose another --out folder",
          dir.string()));
    }
  }
  const auto records = read_records(dir, spec);
  for (std::size_t i = static_cast<std::size_t>(options.shard.index); i < spec.point_count();
       i += static_cast<std::size_t>(options.shard.count)) {
    ++total_;
    const bool done = std::all_of(spec.runs.begin(), spec.runs.end(), [&](const std::string& r) {
      return records.count({i, r}) > 0;
    });
    if (!done) pending_.push_back(i);
  }
  fs::create_directories(dir / "input");
  write_file_atomically(dir / "input" / "sweep.yaml", spec.text);
  write_file_atomically(dir / "input" / "scenario.yaml", spec.scenario_text);
  nlohmann::ordered_json j;
  j["sweep"] = spec.source;
  j["scenario"] = spec.scenario_path;
  write_file_atomically(dir / "input" / "sources.json", j.dump(2) + "\n");
  writer_ = std::make_unique<RecordWriter>(own, spec.hash());
}

void SweepSession::record(const std::string& lines) {
  writer_->append(lines);
  const std::lock_guard<std::mutex> lock(mutex_);
  ++ran_;
  if (options_.progress) options_.progress(resumed() + ran_, total_, resumed());
}

std::size_t SweepSession::ran() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return ran_;
}

std::size_t assemble(const SweepSpec& spec, const fs::path& dir, std::size_t* first_missing) {
  const auto records = read_records(dir, spec);
  std::size_t missing = 0;
  for (std::size_t i = 0; i < spec.point_count(); ++i) {
    for (const std::string& run : spec.runs) {
      if (records.count({i, run}) == 0) {
        if (missing == 0 && first_missing != nullptr) *first_missing = i;
        ++missing;
        break;
      }
    }
  }
  if (missing > 0) return missing;
  std::string csv = "index";
  for (const std::string& p : spec.parameter_names()) csv += "," + internal::csv_field(p);
  csv += ",run,status,health,failed_at,reason";
  for (const std::string& m : metric_columns(spec.metrics)) csv += "," + m;
  csv += "\n";
  std::string timing = "index,run,wall_time_s\n";
  nlohmann::ordered_map<std::string, std::size_t> counts = {
      {"ok", 0}, {"ok_with_findings", 0}, {"diverged", 0}, {"invalid", 0}};
  double wall = 0.0;
  for (std::size_t i = 0; i < spec.point_count(); ++i) {
    const SweepPoint p = sweep_point(spec, i);
    std::string prefix = fmt::format("{}", i);
    for (const std::string& v : p.values) prefix += "," + internal::csv_field(v);
    for (const std::string& run : spec.runs) {
      const Record& r = records.at({i, run});
      csv += prefix + "," + internal::csv_field(run) + "," + r.result + "\n";
      timing += fmt::format("{},{},{}\n", i, internal::csv_field(run), r.wall_time);
      ++counts[r.status];
      if (r.status == "ok" && r.health != "ok") ++counts["ok_with_findings"];
      wall += std::strtod(r.wall_time.c_str(), nullptr);
    }
  }
  write_file_atomically(dir / "sweep.csv", csv);
  write_file_atomically(dir / "timing.csv", timing);
  nlohmann::ordered_json j;
  j["coop_version"] = COOP_VERSION;
  j["sweep"] = spec.source;
  j["sweep_hash"] = hex(fnv1a64(spec.text));
  j["scenario"] = spec.scenario_path;
  j["scenario_hash"] = hex(fnv1a64(spec.scenario_text));
  j["hash"] = "FNV-1a 64-bit of the file's bytes";
  j["runs"] = spec.runs;
  j["set"] = spec.base_overrides;
  nlohmann::ordered_json grid = nlohmann::ordered_json::object();
  for (const GridAxis& a : spec.grid) grid[a.name] = a.values;
  j["grid"] = grid;
  if (spec.monte_carlo.samples > 0) {
    nlohmann::ordered_json mc;
    mc["samples"] = spec.monte_carlo.samples;
    mc["seed"] = spec.monte_carlo.seed;
    nlohmann::ordered_json ps = nlohmann::ordered_json::object();
    for (const RandomParameter& r : spec.monte_carlo.parameters) {
      const char* d = r.distribution == Distribution::kNormal    ? "normal"
                      : r.distribution == Distribution::kUniform ? "uniform"
                                                                 : "log_uniform";
      ps[r.key] = r.distribution == Distribution::kNormal
                      ? nlohmann::ordered_json{{"distribution", d}, {"mean", r.a}, {"sigma", r.b}}
                      : nlohmann::ordered_json{{"distribution", d}, {"low", r.a}, {"high", r.b}};
    }
    mc["parameters"] = ps;
    j["monte_carlo"] = mc;
  }
  j["parameters"] = spec.parameter_names();
  nlohmann::ordered_json units = nlohmann::ordered_json::object();
  const std::vector<std::string> columns = metric_columns(spec.metrics);
  const std::vector<std::string> unit = metric_units(spec.metrics);
  for (std::size_t k = 0; k < columns.size(); ++k) units[columns[k]] = unit[k];
  j["metric_units"] = units;
  j["points"] = spec.point_count();
  j["rows"] = spec.point_count() * spec.runs.size();
  j["counts"] = counts;
  j["wall_time_total_s"] = wall;
  j["files"] = {{"table", "sweep.csv"}, {"timing", "timing.csv"}, {"input", "input/"}};
  j["sweep_text"] = spec.text;
  write_file_atomically(dir / "sweep.json", j.dump(2) + "\n");
  return 0;
}

}  // namespace internal

SweepOutcome run_sweep(const SweepSpec& spec, const fs::path& dir, const SweepOptions& options) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point t0 = Clock::now();
  internal::SweepSession session(spec, dir, options, internal::writer_name(options.shard));
  SweepOutcome outcome;
  outcome.total = session.total();
  outcome.resumed = session.resumed();
  const std::vector<std::size_t>& pending = session.pending();
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t jobs =
      std::min<std::size_t>(options.jobs > 0 ? static_cast<std::size_t>(options.jobs) : cores,
                            std::max<std::size_t>(1, pending.size()));
  std::atomic<std::size_t> next{0};
  std::atomic<bool> interrupted{false};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  const fs::path keep = options.keep_runs ? dir / "runs" : fs::path();
  const auto stopped = [&] {
    return failed.load() || (options.stop != nullptr && options.stop->load());
  };
  const auto work = [&] {
    std::optional<ScenarioDocument> document;  // one per thread
    while (!stopped()) {
      const std::size_t k = next.fetch_add(1);
      if (k >= pending.size()) return;
      try {
        if (!document) document.emplace(spec.scenario_text, spec.scenario_path);
        session.record(internal::record_lines(
            evaluate_point(spec, *document, pending[k], options.stop, keep)));
      } catch (const SimulationInterrupted&) {
        interrupted.store(true);
        return;
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        failed.store(true);
        return;
      }
    }
  };
  if (options.progress) options.progress(outcome.resumed, outcome.total, outcome.resumed);
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < jobs; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  outcome.ran = session.ran();
  outcome.interrupted = interrupted.load() || (options.stop != nullptr && options.stop->load() &&
                                               outcome.resumed + outcome.ran < outcome.total);
  if (!outcome.interrupted && options.shard.count == 1) {
    outcome.assembled = internal::assemble(spec, dir) == 0;
  }
  outcome.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return outcome;
}

SweepSpec merge_sweep(const fs::path& dir) {
  const fs::path input = dir / "input";
  if (!fs::is_regular_file(input / "sweep.yaml") || !fs::is_regular_file(input / "scenario.yaml")) {
    throw SweepFolderError(
        fmt::format("{}: not a sweep folder (no input/sweep.yaml)", dir.string()));
  }
  std::string source = (input / "sweep.yaml").string();
  const nlohmann::json sources =
      nlohmann::json::parse(read_file(input / "sources.json"), nullptr, false);
  if (sources.is_object() && sources.contains("sweep") && sources["sweep"].is_string()) {
    source = sources["sweep"].get<std::string>();
  }
  const SweepSpec spec =
      parse_sweep(read_file(input / "sweep.yaml"), source, read_file(input / "scenario.yaml"));
  std::size_t first = 0;
  const std::size_t missing = internal::assemble(spec, dir, &first);
  if (missing > 0) {
    throw SweepFolderError(fmt::format(
        "{}: {} of {} points are not recorded yet (the first is point {}): run the missing "
        "shards (or --resume them) before merging",
        dir.string(), missing, spec.point_count(), first));
  }
  return spec;
}

SweepCounts read_sweep_counts(const fs::path& dir) {
  const fs::path path = dir / "sweep.json";
  try {
    const nlohmann::json j = nlohmann::json::parse(read_file(path)).at("counts");
    SweepCounts c;
    c.ok = j.at("ok").get<std::size_t>();
    c.ok_with_findings = j.value("ok_with_findings", std::size_t{0});
    c.diverged = j.at("diverged").get<std::size_t>();
    c.invalid = j.at("invalid").get<std::size_t>();
    return c;
  } catch (const std::exception& e) {
    throw SweepFolderError(
        fmt::format("{}: cannot read the sweep's counts: {}", path.string(), e.what()));
  }
}

}  // namespace coop

#ifndef COOP_HAVE_MPI
namespace coop {

bool mpi_launched() { return false; }
void mpi_initialize(int*, char***) {}
void mpi_finalize() {}
int mpi_rank() { return 0; }
SweepOutcome run_sweep_mpi(const SweepSpec&, const std::filesystem::path&, const SweepOptions&) {
  throw std::runtime_error("this coop was built without MPI (COOP_WITH_MPI=OFF or MPI not found)");
}

}  // namespace coop
#endif
