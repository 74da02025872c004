// End-to-end tests of `coop complete SCENARIO [--out FILE] [--restarts N]`: the seeds a
// scenario leaves out are found within the joint limits, each arm's hand then starts where the
// task puts it, the rest of the file is kept byte for byte, and what cannot be completed exits 2.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/io/scenario.hpp"
#include "coop/planning/object_task.hpp"
#include "support/cli.hpp"

namespace coop {
namespace {

namespace fs = std::filesystem;

const std::string kSource = std::string(COOP_SOURCE_DIR);

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string replaced_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at)) {
    text.replace(at, from.size(), to);
    at += to.size();
  }
  return text;
}

// dual_arm_box.yaml with absolute robot paths (it is written to a temporary folder) and
// without the seed lines.
std::string box_text(bool seeds) {
  std::string text = replaced_all(read(kSource + "/scenarios/dual_arm_box.yaml"), "../robots/",
                                  kSource + "/robots/");
  if (seeds) return text;
  std::istringstream in(text);
  std::string out, line;
  while (std::getline(in, line)) {
    if (line.find("    seed: [") == std::string::npos) out += line + "\n";
  }
  return out;
}

fs::path temp_folder(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("coop_complete_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Each arm's seed lies within its limits and puts its hand at the task's start: the tip at
// the seed is X_s(0) · stick⁻¹ (the controllers' model). Mutations caught: the plant's sticks
// for the model's, a seed solved for another arm, limits not held.
void expect_seeds_start_the_task(const Scenario& sc) {
  ASSERT_TRUE(sc.is_spatial());
  const SpatialSystemModel& model = sc.spatial->model;
  const auto n = static_cast<std::size_t>(model.n_arms());
  std::vector<Pose<Spatial>> X_s(n);
  std::vector<Spatial::Motion> V_s(n);
  stick_tip_references<Spatial>(sc.spatial->task, 0.0, X_s, V_s);
  for (std::size_t a = 0; a < n; ++a) {
    const ChainModel<Spatial>& arm = model.arms[a];
    const Eigen::VectorXd& seed = sc.spatial->inversion.seeds[a];
    ASSERT_EQ(seed.size(), arm.nq());
    for (int k = 0; k < arm.nq(); ++k) {
      const JointLimits& l = arm.joints[static_cast<std::size_t>(k)].limits;
      EXPECT_GE(seed[k], l.lower) << arm.name << " joint " << k + 1;
      EXPECT_LE(seed[k], l.upper) << arm.name << " joint " << k + 1;
    }
    ChainData<Spatial> d(arm);
    forward_kinematics(arm, d, seed);
    const Pose<Spatial> hand = X_s[a] * model.sticks[a].inverse();
    // the seed is written with 6 significant digits: its tip is within about 1e-5 of the pose
    EXPECT_LT((d.X_W_tip.p - hand.p).norm(), 1e-4) << arm.name;
    EXPECT_LT((d.X_W_tip.R - hand.R).norm(), 1e-4) << arm.name;
  }
}

TEST(Complete, FindsTheMissingSeedsAndKeepsTheRest) {
  const fs::path dir = temp_folder("box");
  write(dir / "box.yaml", box_text(false));
  const auto r = test::run_cli("complete " + (dir / "box.yaml").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("arm 'left': seed ["), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("solves within the joint limits converged"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("along the task: reach margin"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("gains: coop analyze does not take the object-space form yet"),
            std::string::npos)
      << r.out;
  const fs::path done = dir / "box.complete.yaml";
  ASSERT_TRUE(fs::exists(done)) << r.out;
  const Scenario sc = load_scenario(done.string());
  expect_seeds_start_the_task(sc);
  // the file, with one seed line per arm at the arm's first key, and nothing else changed
  std::string text = read(done);
  std::size_t seeds = 0;
  for (std::size_t at = text.find("  - seed: ["); at != std::string::npos;
       at = text.find("  - seed: [", at + 1)) {
    const std::size_t end = text.find("\n    name: ", at);
    ASSERT_NE(end, std::string::npos);
    text.replace(at, end + 5 - at, "  - ");  // through the newline and the key's indentation
    ++seeds;
  }
  EXPECT_EQ(seeds, 2u);
  EXPECT_EQ(text, box_text(false));
  // the completed file runs
  const auto run = test::run_cli("run " + done.string() +
                                 " --run joint_space --set simulation.duration=0.2 --out " +
                                 (dir / "out").string());
  EXPECT_EQ(run.code, 0) << run.out;
}

TEST(Complete, AFileWithItsSeedsIsWrittenAsItIs) {
  const fs::path dir = temp_folder("kept");
  write(dir / "box.yaml", box_text(true));
  const auto r = test::run_cli("complete " + (dir / "box.yaml").string() + " --out " +
                               (dir / "same.yaml").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("(the file's)"), std::string::npos) << r.out;
  EXPECT_EQ(read(dir / "same.yaml"), box_text(true));
}

TEST(Complete, ArmsWrittenAsFlowMapsAndRelativeRobots) {
  // A flow-map arm, and the completed file in another folder: its relative urdf: still loads.
  const fs::path dir = temp_folder("flow");
  fs::create_directories(dir / "in");
  fs::create_directories(dir / "elsewhere");
  fs::copy_file(kSource + "/robots/panda.urdf", dir / "panda.urdf");
  std::string text = replaced_all(box_text(false), kSource + "/robots/", "../");
  const std::string block = "  - name: left\n    urdf: ../panda.urdf\n    tip: panda_link8\n";
  const std::size_t at = text.find(block);
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, block.size(), "  - {name: left, urdf: ../panda.urdf, tip: panda_link8}\n");
  write(dir / "in" / "box.yaml", text);
  const auto r = test::run_cli("complete " + (dir / "in" / "box.yaml").string() + " --out " +
                               (dir / "elsewhere" / "box.yaml").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string done = read(dir / "elsewhere" / "box.yaml");
  EXPECT_NE(done.find("  - {seed: ["), std::string::npos) << done;
  expect_seeds_start_the_task(load_scenario((dir / "elsewhere" / "box.yaml").string()));
}

TEST(Complete, WhatCannotBeCompletedExitsTwo) {
  const fs::path dir = temp_folder("bad");
  // the box 2.5 m away: no posture of the left arm holds it
  write(dir / "far.yaml", replaced_all(box_text(false), "start: {xyz: [0.5, 0.0, 0.3]}",
                                       "start: {xyz: [2.5, 0.0, 0.3]}"));
  const auto far = test::run_cli("complete " + (dir / "far.yaml").string() + " --restarts 4");
  EXPECT_EQ(far.code, 2) << far.out;
  EXPECT_NE(far.out.find("far.yaml:"), std::string::npos) << far.out;
  EXPECT_NE(far.out.find("no seed posture for arm 'left'"), std::string::npos) << far.out;
  EXPECT_NE(far.out.find("beyond its reach"), std::string::npos) << far.out;
  EXPECT_FALSE(fs::exists(dir / "far.complete.yaml"));
  const auto paper = test::run_cli("complete " + kSource + "/scenarios/paper.yaml --out " +
                                   (dir / "p.yaml").string());
  EXPECT_EQ(paper.code, 2) << paper.out;
  EXPECT_NE(paper.out.find("coop complete takes the object-space form"), std::string::npos)
      << paper.out;
  EXPECT_FALSE(fs::exists(dir / "p.yaml"));
}

}  // namespace
}  // namespace coop
