// Scenario loader: regressions found while fuzzing (fuzz/, scripts/fuzz) and the hostile-input
// limits (file size, arms, links, nesting, output rows). Every input of the committed fuzz corpora
// (tests/fuzz/) is also replayed here: it loads, or is rejected with the ScenarioError its
// manifest (tests/fuzz/scenario_expected.tsv, overrides_expected.tsv) records.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "coop/io/scenario.hpp"

namespace coop {
namespace {

namespace fs = std::filesystem;

const std::string kSourceDir = COOP_SOURCE_DIR;
const std::string kPaperPath = kSourceDir + "/scenarios/paper.yaml";
const std::string kCorpusDir = kSourceDir + "/tests/fuzz";

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

const std::string& paper() {
  static const std::string text = read_file(kPaperPath);
  return text;
}

/// The ScenarioError that parse_scenario() throws; fails the test if it throws nothing or
/// anything else.
ScenarioError rejection(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    (void)parse_scenario(text, "test.yaml", overrides);
  } catch (const ScenarioError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected a ScenarioError, got another exception: " << e.what();
    return ScenarioError("", 0, 0, "", "(not a ScenarioError)");
  }
  ADD_FAILURE() << "expected a ScenarioError, the scenario was accepted";
  return ScenarioError("", 0, 0, "", "(accepted)");
}

/// paper.yaml with its line `from` (the first line that starts with it) replaced by `to`.
std::string paper_with(const std::string& from, const std::string& to) {
  std::string text = paper();
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at == std::string::npos) return text;
  const auto eol = text.find('\n', at);
  return text.replace(at, eol - at, to);
}

std::string arm(int index, int links) {
  std::string out = "  - name: arm" + std::to_string(index) + "\n    links:\n";
  for (int k = 0; k < links; ++k) {
    out += "      - {length: 0.1, com: 0.05, mass: 1, inertia: 0.01}\n";
  }
  return out;
}

// --- Crashes found by fuzzing -----------------------------------------------------------------

// std::regex_match (libstdc++) recursed once per character: a 30 000-digit number overflowed the
// stack (SIGSEGV). Reproducer: tests/fuzz/scenario/regress_long_number.yaml.
TEST(ScenarioFuzzRegression, LongNumberIsOutOfRangeNotAStackOverflow) {
  try {
    (void)load_scenario(kCorpusDir + "/scenario/regress_long_number.yaml");
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "gravity[1]");
    EXPECT_NE(e.message().find("out of range"), std::string::npos) << e.what();
  }
}

TEST(ScenarioFuzzRegression, LongButFiniteNumberIsRead) {
  const std::string text =
      paper_with("gravity:", "gravity: [0.0, -9.81" + std::string(40000, '0') + "]");
  const Scenario sc = parse_scenario(text, "test.yaml");
  EXPECT_DOUBLE_EQ(sc.plant.gravity.y(), -9.81);
}

// The same recursion in the name pattern [A-Za-z0-9_]+
// (tests/fuzz/scenario/regress_long_name.yaml).
TEST(ScenarioFuzzRegression, LongNameIsNotAStackOverflow) {
  const ScenarioError ok_name =
      rejection(read_file(kCorpusDir + "/scenario/regress_long_name.yaml"));
  EXPECT_EQ(ok_name.key(), "arms");  // a valid (long) name; then: only one arm
  const ScenarioError bad_name =
      rejection(paper_with("  - name: arm1", "  - name: " + std::string(40000, 'a') + "-"));
  EXPECT_EQ(bad_name.key(), "arms[0].name");
}

// ... and in the integer pattern (tests/fuzz/scenario/regress_long_integer.yaml).
TEST(ScenarioFuzzRegression, LongIntegerIsRejected) {
  const ScenarioError e = rejection(
      paper_with("  inversion:",
                 "  inversion: clik\n  clik: {max_iterations: " + std::string(40000, '9') + "}"));
  EXPECT_EQ(e.key(), "task.clik.max_iterations");
  (void)rejection(read_file(kCorpusDir + "/scenario/regress_long_integer.yaml"));
}

// std::stoul threw std::out_of_range (not a ScenarioError) on a huge --set index.
// Reproducers: tests/fuzz/overrides/regress_huge_index.txt, regress_huge_dotted_index.txt.
TEST(ScenarioFuzzRegression, HugeOverrideIndexIsAScenarioError) {
  for (const char* o : {"arms[99999999999999999999999].name=x", "arms.18446744073709551616.name=x",
                        "gravity[18446744073709551615]=1"}) {
    const ScenarioError e = rejection(paper(), {o});
    EXPECT_EQ(e.file(), "--set") << o;
    EXPECT_NE(e.message().find("out of range"), std::string::npos) << e.what();
  }
}

// CLIK with an unreachable tolerance ran all of max_iterations = 2e9 iterations: a hang (>20 s).
// Reproducer: tests/fuzz/overrides/regress_clik_hang.txt. max_iterations is now at most 1000.
TEST(ScenarioFuzzRegression, ClikIterationsAreBounded) {
  const ScenarioError e = rejection(
      paper(),
      {"task.inversion=clik", "task.clik.max_iterations=2000000000", "task.clik.tolerance=1e-300"});
  EXPECT_EQ(e.key(), "task.clik.max_iterations");
  EXPECT_NE(e.message().find("an integer in [1, 1000]"), std::string::npos) << e.what();
  // At the limit, the unreachable tolerance is reported (quickly) as a failed inversion.
  const ScenarioError f = rejection(
      paper(),
      {"task.inversion=clik", "task.clik.max_iterations=1000", "task.clik.tolerance=1e-300"});
  // The failure is the tolerance override's (it caused it), not the file's task line.
  EXPECT_EQ(f.file(), "--set");
  EXPECT_EQ(f.key(), "task.clik.tolerance");
  EXPECT_NE(f.message().find("cannot be inverted"), std::string::npos) << f.what();
}

// The duplicate-key check compared every key with all earlier ones: O(n^2), a hang (> 100 s) on a
// 1 MB map of 10^5 keys. Reproducer (smaller): tests/fuzz/scenario/regress_many_keys.yaml.
TEST(ScenarioFuzzRegression, ManyKeysAreCheckedInLinearTime) {
  std::string text;
  for (int i = 0; i < 100000; ++i) text += "k" + std::to_string(i) + ": 0\n";
  ASSERT_LT(text.size(), std::size_t{1} << 20);
  const auto start = std::chrono::steady_clock::now();
  const ScenarioError e = rejection(text);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(e.key(), "k0");  // unknown key
  EXPECT_LT(seconds, 60.0);  // was > 100 s (quadratic); ~1-10 s now, depending on sanitizers
  const ScenarioError d = rejection(text + "k5: 1\n");
  EXPECT_EQ(d.key(), "k5");
  EXPECT_NE(d.message().find("duplicate key 'k5' (first at line 6)"), std::string::npos)
      << d.what();
}

// --- Hostile-input limits ---------------------------------------------------------------------

TEST(ScenarioLimits, FileLargerThanOneMebibyteIsRejected) {
  const fs::path path = fs::temp_directory_path() / "coop_test_scenario_1_1MiB.yaml";
  {
    std::ofstream out(path, std::ios::binary);
    out << paper();
    const std::string comment = "# " + std::string(1021, 'x') + "\n";  // 1 KiB
    for (int i = 0; i < 1127; ++i) out << comment;                     // ~1.1 MiB in all
  }
  ASSERT_GT(fs::file_size(path), std::size_t{1} << 20);
  try {
    (void)load_scenario(path.string());
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "");
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.file(), path.string());
    EXPECT_NE(e.message().find("1 MiB"), std::string::npos) << e.what();
  }
  fs::remove(path);
  // The same text given directly.
  const ScenarioError e = rejection(paper() + std::string((1 << 20) + 1, '\n'));
  EXPECT_EQ(e.line(), 0);
  EXPECT_NE(e.message().find("1 MiB"), std::string::npos) << e.what();
}

TEST(ScenarioLimits, EndlessFileIsRejectedWithoutReadingItAll) {
  if (!fs::exists("/dev/zero")) GTEST_SKIP() << "no /dev/zero";
  try {
    (void)load_scenario("/dev/zero");
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(e.message().find("1 MiB"), std::string::npos) << e.what();
  }
}

TEST(ScenarioLimits, MoreThanEightArmsAreRejected) {
  std::string arms = "arms:\n";
  for (int i = 0; i < 9; ++i) arms += arm(i, 3);
  const ScenarioError e = rejection(arms);
  EXPECT_EQ(e.key(), "arms");
  EXPECT_NE(e.message().find("at most 8 arms, got 9"), std::string::npos) << e.what();
  // A huge number of arms is rejected just as quickly.
  std::string many = "arms: [";
  for (int i = 0; i < 20000; ++i) many += "{}, ";
  const ScenarioError f = rejection(many + "{}]");
  EXPECT_NE(f.message().find("at most 8 arms, got 20001"), std::string::npos) << f.what();
}

TEST(ScenarioLimits, MoreThanSixteenLinksAreRejected) {
  const ScenarioError e = rejection("arms:\n" + arm(1, 17) + arm(2, 3));
  EXPECT_EQ(e.key(), "arms[0].links");
  EXPECT_NE(e.message().find("1 to 16 links, got 17"), std::string::npos) << e.what();
}

TEST(ScenarioLimits, DeepFlowNestingIsRejectedBeforeYamlCpp) {
  for (const std::size_t depth : {std::size_t{65}, std::size_t{100000}}) {
    const ScenarioError e =
        rejection("gravity: " + std::string(depth, '[') + std::string(depth, ']') + "\n");
    EXPECT_EQ(e.line(), 1);
    EXPECT_NE(e.message().find("nested deeper than 64 levels"), std::string::npos) << e.what();
  }
  std::string maps = "gravity: ";
  for (int i = 0; i < 100000; ++i) maps += "{a: ";
  const ScenarioError e = rejection(maps);
  EXPECT_NE(e.message().find("nested deeper than 64 levels"), std::string::npos) << e.what();
  // Unclosed, and as a --set value.
  (void)rejection(std::string(100000, '['));
  const ScenarioError o = rejection(paper(), {"gravity=" + std::string(100000, '[')});
  EXPECT_EQ(o.file(), "--set");
  EXPECT_NE(o.message().find("nested deeper than 64 levels"), std::string::npos) << o.what();
}

TEST(ScenarioLimits, DeepBlockNestingIsRejected) {
  std::string text;
  for (int i = 0; i < 1000; ++i) text += std::string(static_cast<std::size_t>(i), ' ') + "k:\n";
  const ScenarioError e = rejection(text);
  EXPECT_EQ(e.line(), 65);
  EXPECT_NE(e.message().find("nested deeper than 64 levels"), std::string::npos) << e.what();
  std::string dashes = "arms:\n  ";
  for (int i = 0; i < 1000; ++i) dashes += "- ";
  const ScenarioError d = rejection(dashes + "x\n");
  EXPECT_NE(d.message().find("nested deeper than 64 levels"), std::string::npos) << d.what();
}

TEST(ScenarioLimits, BracketsInCommentsAndStringsDoNotCount) {
  const std::string brackets(200, '[');
  std::string text = paper_with("  - name: arm1", "  - name: arm1  # " + brackets);
  text = "# " + brackets + "\n" + text;
  EXPECT_NO_THROW((void)parse_scenario(text, "test.yaml"));
  const ScenarioError e = rejection(paper_with("  - name: arm1", "  - name: '" + brackets + "'"));
  EXPECT_EQ(e.key(), "arms[0].name");  // a bad name, not a nesting error
}

TEST(ScenarioLimits, OverrideKeyPathDepthIsLimited) {
  std::string path = "a";
  for (int i = 0; i < 100; ++i) path += ".a";
  const ScenarioError e = rejection(paper(), {path + "=1"});
  EXPECT_EQ(e.file(), "--set");
  EXPECT_NE(e.message().find("at most 64"), std::string::npos) << e.what();
}

TEST(ScenarioLimits, MoreThanTenMillionOutputRowsAreRejected) {
  // 4 s / 1e-7 s = 4e7 rows.
  const ScenarioError e = rejection(paper_with("  output_step:", "  output_step: 1.0e-7"));
  EXPECT_EQ(e.key(), "simulation.output_step");
  EXPECT_NE(e.message().find("40000000 output rows"), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("at most 10000000 rows"), std::string::npos) << e.what();
  EXPECT_GT(e.line(), 0);
  // Through --set, and with the default output_step (1e-3 s) and a long duration.
  const ScenarioError o = rejection(paper(), {"simulation.output_step=1e-9"});
  EXPECT_EQ(o.file(), "--set");
  EXPECT_EQ(o.key(), "simulation.output_step");
  const ScenarioError d = rejection(paper_with("  output_step:", "  max_joint_speed: 1000.0"),
                                    {"simulation.duration=1e5"});
  // The default output_step's check fails because of the duration override: reported there.
  EXPECT_EQ(d.key(), "simulation.duration");
  EXPECT_NE(d.message().find("simulation.output_step: simulation.duration / "
                             "simulation.output_step = 100000 / 0.001 = 100000000 output rows"),
            std::string::npos)
      << d.what();
  // Below the row limit (8e6 rows) the recording limit applies: 8e6 × 37 values need
  // max_recorded_values raised.
  const ScenarioError r = rejection(paper(), {"simulation.output_step=5e-7"});
  EXPECT_NE(r.message().find("8000001 rows × 37 columns"), std::string::npos) << r.what();
  EXPECT_NO_THROW((void)parse_scenario(
      paper(), "test.yaml",
      {"simulation.output_step=5e-7", "simulation.max_recorded_values=3e8"}));
}

// --- The committed fuzz corpora ---------------------------------------------------------------

std::vector<fs::path> corpus(const std::string& name) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kCorpusDir + "/" + name)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

/// tests/fuzz/<corpus>_expected.tsv: file name, tab, `loads` or the start of the
/// ScenarioError's what() (the file name of a scenario input removed).
std::map<std::string, std::string> expected_outcomes(const std::string& corpus_name) {
  std::map<std::string, std::string> out;
  std::ifstream in(kCorpusDir + "/" + corpus_name + "_expected.tsv");
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const auto tab = line.find('\t');
    if (tab == std::string::npos) {
      ADD_FAILURE() << corpus_name << "_expected.tsv: no tab in '" << line << "'";
      continue;
    }
    out[line.substr(0, tab)] = line.substr(tab + 1);
  }
  return out;
}

/// Replays a corpus: every file gives the outcome its manifest records. A file refused for
/// another reason than its own (a check that fires too early hides the one the file is for) or
/// loaded though it was refused fails; so does a file without a line, so that a new fuzz finding
/// is classified when it is committed. On a mismatch the failure prints the file's line.
template <class Load>
void replay(const std::string& corpus_name, std::size_t at_least, std::size_t loads_at_least,
            Load load) {
  const std::map<std::string, std::string> expected = expected_outcomes(corpus_name);
  const std::vector<fs::path> files = corpus(corpus_name);
  EXPECT_GE(files.size(), at_least);
  std::size_t loaded = 0;
  for (const fs::path& file : files) {
    const std::string name = file.filename().string();
    std::string outcome;
    try {
      load(file);
      outcome = "loads";
      ++loaded;
    } catch (const ScenarioError& e) {
      outcome = e.what();
      if (outcome.rfind(name, 0) == 0) outcome = outcome.substr(name.size());
      // an override list's errors in paper.yaml itself, without this checkout's path
      if (outcome.rfind(kPaperPath, 0) == 0) {
        outcome = "scenarios/paper.yaml" + outcome.substr(kPaperPath.size());
      }
      outcome = outcome.substr(0, std::min<std::size_t>(outcome.find('\n'), 72));
    } catch (const std::exception& e) {
      ADD_FAILURE() << name << ": not a ScenarioError: " << e.what();
      continue;
    }
    const auto it = expected.find(name);
    if (it == expected.end()) {
      ADD_FAILURE() << name << ": not in " << corpus_name << "_expected.tsv; its line:\n"
                    << name << "\t" << outcome;
      continue;
    }
    EXPECT_EQ(outcome.substr(0, it->second.size()), it->second)
        << name << "; its line now:\n"
        << name << "\t" << outcome;
    EXPECT_EQ(it->second == "loads", outcome == "loads") << name;
  }
  EXPECT_GE(loaded, loads_at_least);
  EXPECT_EQ(expected.size(), files.size());
}

TEST(ScenarioFuzzCorpus, EveryScenarioGivesItsExpectedOutcome) {
  replay("scenario", 15, 2, [](const fs::path& file) {
    (void)parse_scenario(read_file(file.string()), file.filename().string());
  });
}

TEST(ScenarioFuzzCorpus, EveryOverrideListGivesItsExpectedOutcome) {
  replay("overrides", 15, 1, [](const fs::path& file) {
    std::vector<std::string> overrides;
    std::istringstream lines(read_file(file.string()));
    for (std::string line; std::getline(lines, line);) overrides.push_back(line);
    (void)parse_scenario(paper(), kPaperPath, overrides);
  });
}

}  // namespace
}  // namespace coop

namespace coop {
namespace {

TEST(ScenarioLimits, MoreThanSixtyFourRunsAreRejected) {
  std::ifstream in(std::string(COOP_SOURCE_DIR) + "/scenarios/paper.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  for (int i = 0; i < 62; ++i) {
    yaml += "  extra_" + std::to_string(i) + ": {controller: gravity}\n";
  }
  // 3 + 62 = 65 runs.
  try {
    parse_scenario(yaml, "many_runs.yaml");
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "runs");
    EXPECT_NE(e.message().find("expected at most 64 runs, got 65"), std::string::npos)
        << e.what();
  }
  // 64 runs are fine.
  const std::string last = "  extra_61: {controller: gravity}\n";
  EXPECT_NO_THROW(parse_scenario(yaml.substr(0, yaml.size() - last.size()), "ok.yaml"));
}

}  // namespace
}  // namespace coop
