// End-to-end tests of the `coop` executable: outputs, CSV header, exit codes, atomic files.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "support/cli.hpp"

namespace {

namespace fs = std::filesystem;

using Result = coop::test::CliResult;

Result run(const std::string& args, const std::string& prefix = "") {
  return coop::test::run_cli(args, prefix);
}

const std::string kPaper = std::string(COOP_SOURCE_DIR) + "/scenarios/paper.yaml";

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("coop_cli_test_" + name);
  fs::remove_all(d);
  return d;
}

std::string first_line(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  return line;
}

std::size_t count_lines(const fs::path& p) {
  std::ifstream in(p);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

TEST(Cli, RunWritesCsvWithTheDocumentedHeaderAndASummary) {
  const fs::path out = fresh_dir("run");
  const Result r = run("run " + kPaper + " --run joint_space --run object_space --out " +
                       out.string() + " --set simulation.duration=0.1");
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string header =
      "t,q_arm1_1,q_arm1_2,q_arm1_3,q_arm2_1,q_arm2_2,q_arm2_3,"
      "dq_arm1_1,dq_arm1_2,dq_arm1_3,dq_arm2_1,dq_arm2_2,dq_arm2_3,"
      "tau_arm1_1,tau_arm1_2,tau_arm1_3,tau_arm2_1,tau_arm2_2,tau_arm2_3,"
      "p_a_x,p_a_y,phi_a,p_r,phi_r1,phi_r2,p_a_ref_x,p_a_ref_y,"
      "h_r_fx,h_r_fy,h_r_m,h_a_fx,h_a_fy,h_a_m,energy,h_r_obj_fx,h_r_obj_fy,h_r_obj_m";
  EXPECT_EQ(first_line(out / "joint_space.csv"), header);
  EXPECT_EQ(count_lines(out / "joint_space.csv"), 1u + 101u);  // header + t = 0 … 0.1 s by 1 ms
  EXPECT_TRUE(fs::exists(out / "object_space.csv"));
  EXPECT_FALSE(fs::exists(out / "object_space_task_spec.csv"));  // not selected
  std::ifstream in(out / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_TRUE(j["runs"].contains("joint_space"));
  const auto& js = j["runs"]["joint_space"];
  EXPECT_EQ(js["controller"], "joint_space");
  EXPECT_NEAR(js["h_r_initial"][0].get<double>(), -100.0, 1e-6);
  EXPECT_GT(js["steps"].get<long>(), 0);
  EXPECT_GT(js["rhs_evaluations"].get<long>(), js["steps"].get<long>());
  EXPECT_GT(js["wall_time"].get<double>(), 0.0);
  EXPECT_EQ(js["rows"].get<long>(), 101);
  // No temporary file is left behind.
  for (const auto& e : fs::directory_iterator(out)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
}

TEST(Cli, SetChangesThePlant) {
  const fs::path out = fresh_dir("set");
  const Result r = run("run " + kPaper + " --run joint_space --out " + out.string() +
                       " --set simulation.duration=0.01 --set object.length=0.202");
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(out / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  // 2 mm of compression: −200 N.
  EXPECT_NEAR(j["runs"]["joint_space"]["h_r_initial"][0].get<double>(), -200.0, 1e-6);
}

TEST(Cli, ValidateAcceptsThePaperScenario) {
  const Result r = run("validate " + kPaper);
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST(Cli, BadInputExitsWithTwoAndNamesFileLineAndKey) {
  const fs::path dir = fresh_dir("bad");
  fs::create_directories(dir);
  const fs::path bad = dir / "bad.yaml";
  {
    std::ifstream in(kPaper);
    std::ofstream out(bad);
    out << in.rdbuf() << "bogus_key: 1\n";
  }
  const Result r = run("validate " + bad.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(bad.string() + ":"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bogus_key"), std::string::npos) << r.out;

  const Result missing = run("run " + (dir / "nope.yaml").string() + " --out " + dir.string());
  EXPECT_EQ(missing.code, 2) << missing.out;
  EXPECT_FALSE(fs::exists(dir / "summary.json"));

  const Result unknown_run = run("run " + kPaper + " --run nope --out " + dir.string());
  EXPECT_EQ(unknown_run.code, 2) << unknown_run.out;
  EXPECT_NE(unknown_run.out.find("nope"), std::string::npos);

  const Result unwritable = run("run " + kPaper + " --out /proc/coop_cannot_write_here");
  EXPECT_EQ(unwritable.code, 2) << unwritable.out;
  EXPECT_NE(unwritable.out.find("--out: cannot create output folder"), std::string::npos)
      << unwritable.out;

  const Result bad_set = run("validate " + kPaper + " --set arms.0.links.1.mass=-3");
  EXPECT_EQ(bad_set.code, 2) << bad_set.out;
  EXPECT_NE(bad_set.out.find("mass"), std::string::npos) << bad_set.out;
}

TEST(Cli, UsageErrorsExitWithTwoHelpAndVersionWithZero) {
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
  EXPECT_EQ(run("run").code, 2);
  const Result help = run("--help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("validate"), std::string::npos);
  const Result version = run("--version");
  EXPECT_EQ(version.code, 0);
  EXPECT_NE(version.out.find("coop 0."), std::string::npos) << version.out;
}

TEST(Cli, SimulationFailureExitsWithThreeAndKeepsAPartialCsv) {
  const fs::path out = fresh_dir("diverge");
  const Result r = run("run " + kPaper + " --run joint_space --out " + out.string() +
                       " --set simulation.integrator=rk4 --set simulation.step=0.001");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("diverged at t ="), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out / "joint_space.csv"));
  EXPECT_TRUE(fs::exists(out / "joint_space.partial.csv"));
  std::ifstream in(out / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_TRUE(j["failed"].contains("joint_space"));
}

// A rerun into the same folder removes the run's earlier files before writing: the joint_space
// run that now fails leaves its .partial.csv and no stale .csv beside it; a later good run
// removes the .partial.csv; the earlier report goes too, and stderr says what went. Catches a
// removal that is missing, that forgets one of the two names, or that happens silently.
TEST(Cli, RerunIntoAFolderLeavesNoResultOfTheEarlierRun) {
  const fs::path out = fresh_dir("rerun");
  const std::string base = "run " + kPaper + " --run joint_space --out " + out.string();
  ASSERT_EQ(run(base).code, 0);
  ASSERT_TRUE(fs::exists(out / "joint_space.csv"));
  std::ofstream(out / "report.html") << "earlier";
  fs::create_directories(out / "figures");
  std::ofstream(out / "figures" / "h_r.png") << "earlier";
  std::ofstream(out / "notes.txt") << "the user's";
  const Result failing = run(base + " --set simulation.integrator=rk4 --set simulation.step=0.001");
  EXPECT_EQ(failing.code, 3) << failing.out;
  EXPECT_FALSE(fs::exists(out / "joint_space.csv"));
  EXPECT_TRUE(fs::exists(out / "joint_space.partial.csv"));
  EXPECT_FALSE(fs::exists(out / "report.html"));
  EXPECT_FALSE(fs::exists(out / "figures"));
  EXPECT_TRUE(fs::exists(out / "notes.txt"));
  EXPECT_NE(failing.out.find("coop: removed joint_space.csv, report.html, figures/ of an earlier "
                             "invocation"),
            std::string::npos)
      << failing.out;
  const Result good = run(base);
  EXPECT_EQ(good.code, 0) << good.out;
  EXPECT_TRUE(fs::exists(out / "joint_space.csv"));
  EXPECT_FALSE(fs::exists(out / "joint_space.partial.csv"));
  EXPECT_NE(good.out.find("removed joint_space.partial.csv"), std::string::npos) << good.out;
  fs::remove_all(out);
}

// A 100 kg box on dual_arm_box's Pandas (as the trial: the shoulders saturate and the
// arms sag onto their joint-2 limits at ±1.7628 rad). With the default stops the joints stay
// within 0.05 rad of their limits and summary.json and stderr name them; with `report` the same
// joints go on past the limits (0.46 rad measured); with `off` nothing is counted. Catches
// stops that are off by default, counters not written to summary.json, and `report` stopping.
TEST(Cli, JointLimitsAreStoppedAndReported) {
  const std::string box = std::string(COOP_SOURCE_DIR) + "/scenarios/dual_arm_box.yaml";
  const auto limits_of = [&](const std::string& mode, std::string* out_text) {
    const fs::path out = fresh_dir("limits_" + mode);
    std::string args =
        "run " + box + " --run joint_space --set object.mass=100 --out " + out.string();
    if (!mode.empty()) args += " --set simulation.joint_limits=" + mode;
    const Result r = run(args);
    EXPECT_EQ(r.code, 0) << r.out;
    *out_text = r.out;
    std::ifstream in(out / "summary.json");
    const nlohmann::json j = nlohmann::json::parse(in)["runs"]["joint_space"];
    fs::remove_all(out);
    return j;
  };
  std::string text;
  const nlohmann::json stopped = limits_of("", &text);
  ASSERT_TRUE(stopped.contains("position_limits_hit")) << stopped.dump();
  for (const char* joint : {"left_2", "right_2"}) {
    ASSERT_TRUE(stopped["position_limits_hit"].contains(joint)) << stopped.dump();
    const double peak = stopped["position_limits_hit"][joint]["peak_beyond_limit"];
    EXPECT_GT(peak, 0.0);
    EXPECT_LT(peak, 0.05);
    EXPECT_GT(stopped["position_limits_hit"][joint]["instants"].get<long>(), 0);
  }
  EXPECT_FALSE(stopped["velocity_limits_hit"].empty());
  EXPECT_NE(text.find("joints beyond their position limits: left_2"), std::string::npos) << text;
  EXPECT_NE(text.find("joints above their velocity limits"), std::string::npos) << text;
  const nlohmann::json reported = limits_of("report", &text);
  EXPECT_GT(reported["position_limits_hit"]["left_2"]["peak_beyond_limit"].get<double>(), 0.3);
  const nlohmann::json off = limits_of("off", &text);
  EXPECT_FALSE(off.contains("position_limits_hit"));
  EXPECT_EQ(text.find("position limits"), std::string::npos) << text;
}

// Every completed run gets a health verdict in summary.json; a run with findings is reported on
// stderr and exits 0, or 4 with --strict; a findings-free run exits 0 with --strict. Catches a
// verdict left out of summary.json, --strict ignored, and --strict failing healthy runs.
TEST(Cli, HealthVerdictIsInTheSummaryAndStrictExitsFour) {
  const fs::path out = fresh_dir("health");
  const Result healthy = run("run " + kPaper + " --run joint_space --strict --out " + out.string());
  EXPECT_EQ(healthy.code, 0) << healthy.out;
  {
    std::ifstream in(out / "summary.json");
    const nlohmann::json j = nlohmann::json::parse(in)["runs"]["joint_space"]["health"];
    EXPECT_EQ(j["ok"], true) << j.dump();
    EXPECT_TRUE(j["findings"].empty());
  }
  const std::string box = std::string(COOP_SOURCE_DIR) + "/scenarios/dual_arm_box.yaml";
  const std::string bad =
      "run " + box + " --run joint_space --set object.mass=100 --out " + out.string();
  const Result lenient = run(bad);
  EXPECT_EQ(lenient.code, 0) << lenient.out;
  EXPECT_NE(lenient.out.find("coop: run 'joint_space': health: position_limits at t = "),
            std::string::npos)
      << lenient.out;
  EXPECT_NE(lenient.out.find("1 of 1 run(s) completed with health findings"), std::string::npos);
  const Result strict = run(bad + " --strict");
  EXPECT_EQ(strict.code, 4) << strict.out;
  std::ifstream in(out / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in)["runs"]["joint_space"]["health"];
  EXPECT_EQ(j["ok"], false);
  std::vector<std::string> codes;
  for (const auto& f : j["findings"]) {
    codes.push_back(f["code"]);
    EXPECT_TRUE(f.contains("time") && f.contains("what") && f.contains("value") &&
                f.contains("bound"));
  }
  for (const char* code :
       {"tracking_error", "object_falling", "torque_demand", "position_limits"}) {
    EXPECT_NE(std::find(codes.begin(), codes.end(), code), codes.end()) << code << " " << j.dump();
  }
  fs::remove_all(out);
}

// A joint without an effort limit under torque_limits is warned at load: the paper's arms have
// none, so paper.yaml with torque_limits on names both arms.
TEST(Cli, TorqueLimitsOnJointsWithoutAnEffortLimitAreWarned) {
  const fs::path out = fresh_dir("effort");
  const Result r =
      run("run " + kPaper + " --run joint_space --set simulation.torque_limits=true --out " +
          out.string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("coop: warning: simulation.torque_limits is on, but arm 'arm1' has joints "
                       "without an effort limit (1, 2, 3)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("arm 'arm2'"), std::string::npos) << r.out;
  fs::remove_all(out);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Starts `coop run paper.yaml ...` as a child process (no shell) and returns its pid.
pid_t spawn_run(const fs::path& out, const std::vector<std::string>& extra) {
  std::vector<std::string> args = {COOP_CLI, "run", kPaper, "--out", out.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, COOP_CLI, &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

int wait_exit_code(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void expect_no_temporaries(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
}

TEST(Cli, SigintKeepsFinishedRunsDropsTheRunInProgressAndExits130) {
  const fs::path out = fresh_dir("sigint");
  // With the explicit integrator joint_space takes ~0.6 s of an 8 s horizon, object_space ~2 s:
  // interrupt the second.
  const pid_t pid =
      spawn_run(out, {"--run", "joint_space", "--run", "object_space", "--set",
                      "simulation.duration=8", "--set", "simulation.integrator=adaptive"});
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(out / "joint_space.csv") && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(fs::exists(out / "joint_space.csv"));
  kill(pid, SIGINT);
  EXPECT_EQ(wait_exit_code(pid), 130);
  EXPECT_TRUE(fs::exists(out / "joint_space.csv"));
  EXPECT_FALSE(fs::exists(out / "object_space.csv"));
  EXPECT_FALSE(fs::exists(out / "object_space.partial.csv"));
  expect_no_temporaries(out);
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_TRUE(j["runs"].contains("joint_space"));
  EXPECT_FALSE(j["runs"].contains("object_space"));
  EXPECT_EQ(j["interrupted"], "object_space");
  EXPECT_EQ(j["runs"]["joint_space"]["rows"].get<long>(), 8001);
}

TEST(Cli, SigtermDuringTheFirstRunLeavesOnlyAnEmptySummary) {
  const fs::path out = fresh_dir("sigterm");
  const pid_t pid = spawn_run(out, {"--run", "object_space", "--set", "simulation.duration=8",
                                    "--set", "simulation.integrator=adaptive"});
  // The output folder appears after the handlers are installed (main.cpp, run_command): a
  // fixed delay instead raced the process start under AddressSanitizer on a loaded machine.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(out) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(fs::exists(out));
  kill(pid, SIGTERM);
  EXPECT_EQ(wait_exit_code(pid), 130);
  EXPECT_FALSE(fs::exists(out / "object_space.csv"));
  expect_no_temporaries(out);
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_TRUE(j["runs"].empty());
  EXPECT_EQ(j["interrupted"], "object_space");
}

TEST(Cli, SameScenarioGivesByteIdenticalResults) {
  const fs::path a = fresh_dir("det_a");
  const fs::path b = fresh_dir("det_b");
  for (const fs::path& d : {a, b}) {
    ASSERT_EQ(run("run " + kPaper + " --out " + d.string()).code, 0);
  }
  for (const char* name :
       {"object_space.csv", "joint_space.csv", "object_space_task_spec.csv", "scenario.yaml"}) {
    const std::string x = slurp(a / name);
    EXPECT_GT(x.size(), 100u) << name;
    EXPECT_TRUE(x == slurp(b / name)) << name << " differs between two runs";
  }
  nlohmann::json ja = nlohmann::json::parse(slurp(a / "summary.json"));
  nlohmann::json jb = nlohmann::json::parse(slurp(b / "summary.json"));
  for (auto* j : {&ja, &jb}) {
    for (auto& [name, run_summary] : (*j)["runs"].items()) run_summary.erase("wall_time");
  }
  EXPECT_EQ(ja, jb);
}

// --- what a new user tripped over (issue 8) -----------------------------------------------

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

TEST(Cli, UnknownSubcommandListsTheKnownOnes) {
  const Result r = run("simulate " + kPaper);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("unknown command 'simulate'; commands: run, plot, view, validate"),
            std::string::npos)
      << r.out;
}

TEST(Cli, RepeatedRunRunsOnce) {
  const fs::path out = fresh_dir("repeat");
  const Result r = run("run " + kPaper + " --run joint_space --run joint_space --out " +
                       out.string() + " --set simulation.duration=0.01");
  ASSERT_EQ(r.code, 0) << r.out;
  std::size_t lines = 0;
  for (std::size_t at = r.out.find("joint_space "); at != std::string::npos;
       at = r.out.find("joint_space ", at + 1)) {
    ++lines;
  }
  EXPECT_EQ(lines, 1u) << r.out;
  EXPECT_NE(r.out.find("wrote 1 run(s)"), std::string::npos) << r.out;
  EXPECT_EQ(read_json(out / "summary.json")["runs"].size(), 1u);
}

TEST(Cli, OutNeverOverwritesTheInputScenario) {
  // coop run DIR/scenario.yaml --out DIR would replace the file it reads.
  const fs::path dir = fresh_dir("self");
  fs::create_directories(dir);
  const fs::path input = dir / "scenario.yaml";
  fs::copy_file(kPaper, input);
  const std::uintmax_t size = fs::file_size(input);
  const Result r =
      run("run " + input.string() + " --out " + dir.string() + " --set simulation.duration=0.01");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("would overwrite the scenario file being read"), std::string::npos) << r.out;
  EXPECT_EQ(fs::file_size(input), size);
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  // A run named like the input file: the same refusal, through a relative path.
  const fs::path named = dir / "joint_space.csv";
  fs::copy_file(kPaper, named);
  const Result r2 = run("run " + named.string() + " --run joint_space --out " + dir.string() +
                        "/. --set simulation.duration=0.01");
  EXPECT_EQ(r2.code, 2) << r2.out;
}

TEST(Cli, BinaryScenarioIsRefusedWithoutEchoingIt) {
  const fs::path dir = fresh_dir("binary");
  fs::create_directories(dir);
  const fs::path bin = dir / "model.bin";
  {
    std::ofstream out(bin, std::ios::binary);
    const char bytes[] = {'\x7f', 'E', 'L', 'F', '\x02', '\0', '\0', 'S', 'E', 'C', 'R', 'E', 'T'};
    out.write(bytes, sizeof bytes);
  }
  const Result r = run("validate " + bin.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(bin.string() + ": not a text YAML file"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("SECRET"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("ELF"), std::string::npos) << r.out;
}

TEST(Cli, SampledDivergencePointsToTheControlPeriod) {
  // The paper's gains sampled at 1 kHz diverge (docs/scenario.md, "Sampled control").
  const fs::path out = fresh_dir("zoh");
  const Result r = run("run " + kPaper + " --run joint_space --out " + out.string() +
                       " --set simulation.control_period=0.001");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("the control period 0.001 s is likely above the closed loop's stable "
                       "bound: shorten it or lower the gains"),
            std::string::npos)
      << r.out;
}

// A 40 kg box is beyond what the Pandas' effort limits hold: the torques saturate from the
// first samples, and the arms then move faster than max_joint_speed allows. The message blames
// the saturation, not the control period (the 3 kg box of the file, with the same speed bound,
// completes). Mutation caught: the period hint given whenever control is sampled.
TEST(Cli, DivergenceUnderSaturatedTorquesBlamesTheLimitsNotThePeriod) {
  const std::string box = std::string(COOP_SOURCE_DIR) + "/scenarios/dual_arm_box.yaml";
  const fs::path out = fresh_dir("saturated");
  const Result r = run("run " + box + " --run joint_space --out " + out.string() +
                       " --set object.mass=40 --set simulation.max_joint_speed=1");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("the joint torques were clamped at their effort limits from t = "),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("the arms could not give the torque the task asks for"), std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("is likely above the closed loop's stable bound"), std::string::npos)
      << r.out;
  const Result nominal =
      run("run " + box + " --run joint_space --out " + fresh_dir("unsaturated").string() +
          " --set simulation.max_joint_speed=1");
  EXPECT_EQ(nominal.code, 0) << nominal.out;
}

// A long run says how far it got, on stderr, at each interval of wall time (5 s; 0.05 s here
// through COOP_PROGRESS_INTERVAL), with the simulated time growing; a short run says nothing.
TEST(Cli, LongRunsReportTheirProgress) {
  const fs::path out = fresh_dir("progress");
  const Result r = run("run " + kPaper + " --run joint_space --out " + out.string() +
                           " --set simulation.integrator=rk4 --set simulation.step=2e-6",
                       "COOP_PROGRESS_INTERVAL=0.05 ");
  ASSERT_EQ(r.code, 0) << r.out;
  std::vector<double> times;
  for (std::size_t at = r.out.find("coop: run 'joint_space': t = "); at != std::string::npos;
       at = r.out.find("coop: run 'joint_space': t = ", at + 1)) {
    times.push_back(std::stod(r.out.substr(at + 29)));
  }
  ASSERT_GE(times.size(), 2u) << r.out;
  for (std::size_t k = 1; k < times.size(); ++k) EXPECT_GE(times[k], times[k - 1]) << r.out;
  EXPECT_LE(times.back(), 4.0) << r.out;
  EXPECT_NE(r.out.find(" s of 4 s ("), std::string::npos) << r.out;
  const Result quick = run("run " + kPaper + " --run joint_space --out " + out.string());
  EXPECT_EQ(quick.out.find("coop: run 'joint_space': t = "), std::string::npos) << quick.out;
}

// A nominal and a mis-modelled run in one folder (runs.<name>.model): the mis-modelled run's
// summary names its model, and its verdict uses that model's error. With the exact length the
// controllers explain none of the 100 N start force: initial_force, for that run only.
// Catches: the verdict or the warning taken from the file's model for every run.
TEST(Cli, ARunsOwnModelSharesTheFolderWithTheNominalRun) {
  const fs::path out = fresh_dir("run_model");
  const Result r = run(
      "run " + kPaper + " --run object_space --run exact_model --out " + out.string() +
      " --set 'runs.exact_model={controller: object_space, kp: [20000, 20000, 2000, 0, 0, 0], kd: "
      "[15000, 15000, 1500, 5000, 5000, 1250], model: {object: {length: 0.201}}}'");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("warning: run 'exact_model': arm 'arm1' starts with a force of 100 N on "
                       "the object, 100 times the 0 N the object-model error implies"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("warning: arm"), std::string::npos) << r.out;
  std::ifstream in(out / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in)["runs"];
  EXPECT_FALSE(j["object_space"].contains("model"));
  EXPECT_EQ(j["exact_model"]["model"], nlohmann::json::array({"object.model_length=0.201"}));
  EXPECT_EQ(j["object_space"]["health"]["ok"], true);
  ASSERT_EQ(j["exact_model"]["health"]["findings"].size(), 1u) << j.dump();
  EXPECT_EQ(j["exact_model"]["health"]["findings"][0]["code"], "initial_force");
  fs::remove_all(out);
}

// summary.json names the form its runs were recorded in (the recorder's, not guessed from
// column names): the paper's for paper.yaml, the object-space form for a spatial file and for a
// planar file with task.object. Catches: a form read from the columns of the wrong recorder.
TEST(Cli, TheSummaryNamesTheRecordingForm) {
  const fs::path out = fresh_dir("form");
  const std::string scenarios = std::string(COOP_SOURCE_DIR) + "/scenarios/";
  for (const auto& [file, form] : std::vector<std::pair<std::string, std::string>>{
           {"paper.yaml", "paper"},
           {"dual_arm_box.yaml", "object_space"},
           {"redundant_planar.yaml", "object_space"}}) {
    const Result r = run("run " + scenarios + file + " --out " + out.string() +
                         " --set simulation.duration=0.01");
    ASSERT_EQ(r.code, 0) << r.out;
    std::ifstream in(out / "summary.json");
    EXPECT_EQ(nlohmann::json::parse(in)["form"], form) << file;
  }
  fs::remove_all(out);
}

TEST(Cli, StartFarFromTheRestShapeIsWarned) {
  const fs::path out = fresh_dir("far");
  // Arm 2's first joint 0.05 rad off q̄_21(0) = atan2(4, 3): its hand moves ~4 cm.
  const Result r = run("run " + kPaper + " --run joint_space --out " + out.string() +
                       " --set simulation.duration=0.001 --set 'initial.arm2.q=[0.977295218, "
                       "1.570796327, 0.643501109]'");
  EXPECT_EQ(r.code, 0) << r.out;
  // The two ends of the elastic object carry the same force: the arm named is the one moved
  // (naming the first of equal forces would name arm1).
  EXPECT_NE(r.out.find("warning: arm 'arm2' starts with a force of 3007 N on the object, 30.1 "
                       "times the 100 N the object-model error implies"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("arm 'arm1' starts"), std::string::npos) << r.out;
  // The paper's own start (100 N, exactly the modelling error) and a 2π-shifted joint, the same
  // physical pose, are not warned.
  for (const std::string& set :
       {std::string(), std::string(" --set 'initial.arm2.q=[7.2104805251811985, "
                                   "1.5707963267948966, 0.6435011087932844]'")}) {
    const Result quiet = run("run " + kPaper + " --run joint_space --out " + out.string() +
                             " --set simulation.duration=0.001" + set);
    EXPECT_EQ(quiet.code, 0) << quiet.out;
    EXPECT_EQ(quiet.out.find("warning"), std::string::npos) << quiet.out;
  }
}

TEST(Cli, SummaryReportsTheReferenceBranches) {
  const fs::path out = fresh_dir("branches");
  const std::string four = std::string(COOP_SOURCE_DIR) + "/scenarios/redundant_4link.yaml";
  const Result r = run("run " + four + " --run joint_space --out " + out.string() +
                       " --set simulation.duration=0.01 --set arms.arm1.elbow=positive");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json ref = read_json(out / "summary.json")["reference"];
  EXPECT_EQ(ref["arm1"]["elbow_requested"], "positive");
  EXPECT_EQ(ref["arm1"]["elbow_at_start"], "positive");
  EXPECT_EQ(ref["arm2"]["elbow_at_start"], "positive");
  EXPECT_TRUE(ref["arm1"]["branch_changes_at"].is_null());
  EXPECT_FALSE(ref["arm1"]["seeded"].get<bool>());
}

// The results folder's scenario.yaml runs again from there, URDF arms included (their relative
// urdf: paths are rewritten relative to the folder, docs/output.md).
TEST(Cli, ResultsScenarioOfUrdfArmsRunsAgainFromTheResultsFolder) {
  const fs::path out = fresh_dir("relocated");
  const std::string urdf = std::string(COOP_SOURCE_DIR) + "/scenarios/paper_urdf.yaml";
  const Result r = run("run " + urdf + " --run joint_space --out " + out.string() +
                       " --set simulation.duration=0.01");
  ASSERT_EQ(r.code, 0) << r.out;
  const Result again =
      run("run " + (out / "scenario.yaml").string() + " --out " + (out / "again").string());
  EXPECT_EQ(again.code, 0) << again.out;
  EXPECT_EQ(first_line(out / "joint_space.csv"), first_line(out / "again" / "joint_space.csv"));
}

}  // namespace

namespace {

// Output instants k Δt_out a few ulps past the 1 kHz samples (110 · 1e-4 > 11 · 1e-3 by
// 1.7e-18 s) no longer stop Radau ("step below min_step"): the run completes, for output steps
// that do not divide the control period's instants exactly.
TEST(Cli, OutputStepsThatMissTheSamplesByRoundOffRun) {
  const std::string box = std::string(COOP_SOURCE_DIR) + "/scenarios/dual_arm_box.yaml";
  for (const char* step : {"1e-4", "2e-4", "5e-5"}) {
    const fs::path out = fresh_dir(std::string("output_step_") + step);
    const Result r = run("run " + box + " --run joint_space --out " + out.string() +
                         " --set simulation.duration=0.03 --set simulation.output_step=" + step);
    EXPECT_EQ(r.code, 0) << step << ": " << r.out;
  }
}

}  // namespace
