// End-to-end tests of `coop sweep`: byte-identical sweep.csv across --jobs, shards + merge and
// mpirun; resume after SIGKILL (with a torn last record); SIGINT; bad sweep files; the paper's
// linear joint-space bias as a sweep.

#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/cli.hpp"
#include "sweep/sweep_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using coop::test::fresh_dir;
using coop::test::read_text;
using coop::test::write_sweep;

using Result = coop::test::CliResult;

Result run(const std::string& args, const std::string& prefix = "") {
  return coop::test::run_cli(args, prefix);
}

// Starts `coop args…` with output to `log`; returns its pid.
pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> all = {COOP_CLI};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, COOP_CLI, &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

// The shortest round-trip text of x, as sweep.csv prints numbers.
std::string fmt_double(double x) {
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), x);
  return std::string(buf.data(), r.ptr);
}

std::string fmt_resumed(std::size_t n) { return fmt::format("({} resumed, ", n); }

std::size_t count_lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

// Waits until the records file holds at least `lines` lines (header included) or 60 s pass.
void wait_for_records(const fs::path& file, std::size_t lines) {
  for (int i = 0; i < 6000; ++i) {
    if (fs::exists(file) && count_lines(read_text(file)) >= lines) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  FAIL() << file << " never reached " << lines << " lines";
}

// column -> values of sweep.csv rows whose `run` column is `run` (RFC 4180 quotes).
std::map<std::string, std::vector<std::string>> table(const fs::path& csv, const std::string& run) {
  std::istringstream in(read_text(csv));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string f; std::getline(hs, f, ',');) header.push_back(f);
  std::map<std::string, std::vector<std::string>> out;
  while (std::getline(in, line)) {
    std::vector<std::string> fields(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (c == '"' && quoted && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        fields.emplace_back();
      } else {
        fields.back() += c;
      }
    }
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < fields.size(); ++i) row[header[i]] = fields[i];
    if (row["run"] != run) continue;
    for (const auto& [k, v] : row) out[k].push_back(v);
  }
  return out;
}

// 7 object lengths × 3 runs, 1 s horizon.
fs::path small_sweep(const fs::path& dir) {
  return write_sweep(dir, "small.yaml",
                     "set: [simulation.duration=1.0]\n"
                     "grid:\n  object.length: {from: 0.197, to: 0.203, num: 7}\n");
}

TEST(Sweep, CsvIsByteIdenticalAcrossJobsShardsAndMpi) {
  const fs::path d = fresh_dir("determinism");
  const std::string s = small_sweep(d).string();
  ASSERT_EQ(run("sweep " + s + " --jobs 1 --out " + (d / "j1").string()).code, 0);
  const Result j2 = run("sweep " + s + " --jobs 2 --out " + (d / "j2").string());
  ASSERT_EQ(j2.code, 0) << j2.out;
  ASSERT_EQ(run("sweep " + s + " --shard 1/2 --out " + (d / "sh").string()).code, 0);
  const Result early = run("sweep merge " + (d / "sh").string());
  EXPECT_EQ(early.code, 2) << early.out;  // shard 0/2 is missing
  EXPECT_NE(early.out.find("4 of 7 points are not recorded yet (the first is point 0)"),
            std::string::npos)
      << early.out;
  ASSERT_EQ(run("sweep " + s + " --shard 0/2 --out " + (d / "sh").string()).code, 0);
  ASSERT_EQ(run("sweep merge " + (d / "sh").string()).code, 0);
  const std::string ref = read_text(d / "j1" / "sweep.csv");
  EXPECT_EQ(count_lines(ref), 1u + 7u * 3u);
  EXPECT_EQ(read_text(d / "j2" / "sweep.csv"), ref);
  EXPECT_EQ(read_text(d / "sh" / "sweep.csv"), ref);
  EXPECT_EQ(count_lines(read_text(d / "j1" / "timing.csv")), 1u + 7u * 3u);
  const nlohmann::json j = nlohmann::json::parse(read_text(d / "sh" / "sweep.json"));
  EXPECT_EQ(j["points"], 7);
  EXPECT_EQ(j["counts"]["ok"], 21);
  EXPECT_EQ(j["scenario"], coop::test::kPaperScenario);
  EXPECT_EQ(j["scenario_hash"].get<std::string>().size(), 16u);
#ifdef COOP_MPIEXEC
  const Result m = run("sweep " + s + " --out " + (d / "mpi").string(),
                       std::string(COOP_MPIEXEC) + " --allow-run-as-root --oversubscribe -np 2 ");
  ASSERT_EQ(m.code, 0) << m.out;
  EXPECT_EQ(read_text(d / "mpi" / "sweep.csv"), ref);
#else
  GTEST_SKIP() << "coop was built without MPI: mpirun -np 2 not compared";
#endif
}

TEST(Sweep, ResumeAfterSigkillLosesNoPointAndEqualsAnUninterruptedRun) {
  const fs::path d = fresh_dir("sigkill");
  // The explicit adaptive integrator makes a point cost ~0.1 s of CPU (Radau: ~3 ms), so the
  // six points left after the kill's trigger take ~0.6 s: a margin for the poll (10 ms) and the
  // kill that does not shrink as the implicit integrator gets faster.
  const std::string s = write_sweep(d, "k.yaml",
                                    "runs: [joint_space, object_space]\n"
                                    "set: [simulation.integrator=adaptive, simulation.duration=1]\n"
                                    "grid:\n  object.length: {from: 0.198, to: 0.202, num: 8}\n")
                            .string();
  const fs::path out = d / "out";
  const pid_t pid = spawn({"sweep", s, "--jobs", "1", "--out", out.string()}, d / "log");
  wait_for_records(out / "records" / "main.csv", 1 + 2 * 2);
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the sweep finished before it was killed";
  EXPECT_FALSE(fs::exists(out / "sweep.csv"));
  const std::string before = read_text(out / "records" / "main.csv");
  // A record torn by the kill: no newline, and a bad checksum.
  std::ofstream(out / "records" / "main.csv", std::ios::app) << "7,joint_space,ok,ok,nan,,1.5";
  const Result again = run("sweep " + s + " --out " + out.string());
  EXPECT_EQ(again.code, 2) << again.out;  // records exist: --resume is required
  const Result resumed = run("sweep " + s + " --resume --jobs 2 --out " + out.string());
  ASSERT_EQ(resumed.code, 0) << resumed.out;
  const std::size_t done_before = (count_lines(before) - 1) / 2;
  EXPECT_NE(resumed.out.find(fmt_resumed(done_before)), std::string::npos) << resumed.out;
  ASSERT_EQ(run("sweep " + s + " --jobs 2 --out " + (d / "ref").string()).code, 0);
  EXPECT_EQ(read_text(out / "sweep.csv"), read_text(d / "ref" / "sweep.csv"));
  // Resuming a complete sweep runs nothing and writes the same file.
  const Result twice = run("sweep " + s + " --resume --out " + out.string());
  EXPECT_NE(twice.out.find("(8 resumed, 0 run)"), std::string::npos) << twice.out;
  EXPECT_EQ(read_text(out / "sweep.csv"), read_text(d / "ref" / "sweep.csv"));
}

TEST(Sweep, SigintStopsWithExit130AndKeepsFinishedPoints) {
  const fs::path d = fresh_dir("sigint");
  // As above: ~0.15 s of CPU per point, ten points left after the trigger.
  const std::string s = write_sweep(d, "i.yaml",
                                    "set: [simulation.integrator=adaptive, simulation.duration=1]\n"
                                    "grid:\n  object.length: {from: 0.198, to: 0.202, num: 12}\n")
                            .string();
  const fs::path out = d / "out";
  const pid_t pid = spawn({"sweep", s, "--jobs", "2", "--out", out.string()}, d / "log");
  wait_for_records(out / "records" / "main.csv", 1 + 3 * 2);
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130) << read_text(d / "log");
  EXPECT_NE(read_text(d / "log").find("--resume runs the rest"), std::string::npos);
  const std::string records = read_text(out / "records" / "main.csv");
  EXPECT_EQ((count_lines(records) - 1) % 3, 0u);  // whole points only
  EXPECT_GE(count_lines(records), 7u);
  EXPECT_LT(count_lines(records), 1u + 12u * 3u) << "the sweep finished before it was stopped";
  EXPECT_FALSE(fs::exists(out / "sweep.csv"));
}

TEST(Sweep, DivergedAndInvalidPointsAreRecordedAndDoNotStopTheSweep) {
  const fs::path d = fresh_dir("faults");
  const std::string s = write_sweep(d, "f.yaml",
                                    "runs: [joint_space]\n"
                                    "set: [simulation.duration=0.5]\n"
                                    "grid:\n"
                                    "  object.length: [-0.1, 0.201]\n"
                                    "  simulation.max_joint_speed: [1.0e-3, 1000]\n")
                            .string();
  const Result r = run("sweep " + s + " --keep-runs --out " + (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  auto t = table(d / "out" / "sweep.csv", "joint_space");
  EXPECT_EQ(t["status"], (std::vector<std::string>{"invalid", "invalid", "diverged", "ok"}));
  EXPECT_EQ(t["failed_at"][0], "nan");
  EXPECT_NE(t["reason"][0].find("object.length: expected a number > 0, got -0.1"),
            std::string::npos)
      << t["reason"][0];
  EXPECT_NE(t["reason"][2].find("simulation diverged at t = "), std::string::npos)
      << t["reason"][2];
  EXPECT_GE(std::stod(t["failed_at"][2]), 0.0);
  EXPECT_LT(std::stod(t["failed_at"][2]), 0.5);
  EXPECT_EQ(t["h_r_fx_T"][2], "nan");
  EXPECT_NE(t["steps"][2], "0");
  EXPECT_TRUE(fs::exists(d / "out" / "runs" / "point_3" / "joint_space.csv"));
  EXPECT_TRUE(fs::exists(d / "out" / "runs" / "point_2" / "joint_space.partial.csv"));
  EXPECT_TRUE(fs::exists(d / "out" / "runs" / "point_3" / "summary.json"));
  EXPECT_FALSE(fs::exists(d / "out" / "runs" / "point_0"));
  const nlohmann::json j = nlohmann::json::parse(read_text(d / "out" / "sweep.json"));
  EXPECT_EQ(j["counts"]["invalid"], 2);
  EXPECT_EQ(j["counts"]["diverged"], 1);
  EXPECT_EQ(j["counts"]["ok"], 1);
}

TEST(Sweep, BadSweepFilesExit2WithTheirLocation) {
  const fs::path d = fresh_dir("bad");
  const auto check = [&](const std::string& name, const std::string& body,
                         const std::string& where) {
    const fs::path f = write_sweep(d, name, body);
    const Result r = run("sweep " + f.string() + " --out " + (d / "o").string());
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find(f.string() + ":" + where), std::string::npos) << r.out;
  };
  check("unknown.yaml", "grid:\n  object.masss: [1]\n", "3:3: grid.object.masss");
  check("empty.yaml", "grid:\n  object.length: []\n", "3:18: grid.object.length: empty grid");
  check("num.yaml", "grid:\n  object.length: {from: 0.1, to: 0.2, num: 0}\n",
        "3:44: "
        "grid.object.length.num: expected an integer in [1, 1000000], got 0");
  check("sigma.yaml",
        "monte_carlo:\n  samples: 4\n  parameters:\n"
        "    object.length: {distribution: normal, mean: 0.2, sigma: -0.01}\n",
        "5:61: monte_carlo.parameters.object.length.sigma: expected sigma >= 0");
  check("big.yaml",
        "monte_carlo:\n  samples: 1000001\n  parameters:\n"
        "    object.length: {distribution: uniform, low: 0.19, high: 0.21}\n",
        "3:12: "
        "monte_carlo.samples: expected an integer in [1, 1000000], got 1000001");
  const Result shard =
      run("sweep " + small_sweep(d).string() + " --shard 3/2 --out " + (d / "o").string());
  EXPECT_EQ(shard.code, 2);
  EXPECT_NE(shard.out.find("--shard 3/2"), std::string::npos) << shard.out;
  EXPECT_EQ(run("sweep merge " + (d / "nothing").string()).code, 2);
  EXPECT_EQ(run("sweep " + (d / "missing.yaml").string()).code, 2);
}

TEST(Sweep, ObjectErrorSweepReproducesTheLinearJointSpaceBias) {
  const fs::path d = fresh_dir("object_error");
  const std::string shipped = std::string(COOP_SOURCE_DIR) + "/scenarios/sweeps/object_error.yaml";
  const Result r = run("sweep " + shipped + " --out " + (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  auto js = table(d / "out" / "sweep.csv", "joint_space");
  ASSERT_EQ(js["object.length"].size(), 13u);
  // Least-squares line h_r_fx(T) = a + b (L − L_model) over the 13 lengths.
  std::vector<double> x, y;
  for (std::size_t i = 0; i < 13; ++i) {
    x.push_back(std::stod(js["object.length"][i]) - 0.200);
    y.push_back(std::stod(js["h_r_fx_T"][i]));
  }
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < 13; ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  const double b = (13 * sxy - sx * sy) / (13 * sxx - sx * sx);
  const double a = (sy - b * sx) / 13;
  double worst = 0.0;
  for (std::size_t i = 0; i < 13; ++i) worst = std::max(worst, std::abs(y[i] - (a + b * x[i])));
  // Measured: b = −57 567.95 N/m, a = −0.0158 N, residuals ≤ 0.025 N (a small quadratic term:
  // +172.66 N at −3 mm, −172.74 N at +3 mm).
  EXPECT_NEAR(b, -57568.0, 5.0);
  EXPECT_LT(std::abs(a), 0.03);
  EXPECT_LT(worst, 0.05);
  // The slope equals the bias of a single `coop run` at L = 0.201 m per mm of error (README:
  // −57.57 N).
  const Result single = run("run " + coop::test::kPaperScenario + " --run joint_space --out " +
                            (d / "single").string());
  ASSERT_EQ(single.code, 0) << single.out;
  const nlohmann::json sj = nlohmann::json::parse(read_text(d / "single" / "summary.json"));
  const double h201 = sj["runs"]["joint_space"]["h_r_final"][0];
  EXPECT_EQ(js["h_r_fx_T"][8], fmt_double(h201));  // point 8 is L = 0.201
  EXPECT_NEAR(b * 0.001, h201, 0.01 * std::abs(h201));
  // Schemes 1 and 3 remove the bias at every length.
  for (const char* run_name : {"object_space", "object_space_task_spec"}) {
    const auto t = table(d / "out" / "sweep.csv", run_name);
    ASSERT_EQ(t.at("h_r_fx_T").size(), 13u);
    for (const std::string& v : t.at("h_r_fx_T")) {
      EXPECT_LT(std::abs(std::stod(v)), 1e-5) << run_name;
    }
  }
}

}  // namespace
