// End-to-end tests of `coop inspect ROBOT.urdf [--tip LINK] [--base LINK]`: what it prints for
// the shipped robots (reach, masses and joints against the published numbers, summed here),
// the options, and the exit code 2 with the loader's one-line message on bad files.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "support/cli.hpp"

namespace {

using Result = coop::test::CliResult;

Result run(const std::string& args) { return coop::test::run_cli(args); }

const std::string kRobots = std::string(COOP_SOURCE_DIR) + "/robots/";
const std::string kCorpus = std::string(COOP_SOURCE_DIR) + "/tests/fuzz/urdf/";

bool has(const Result& r, const std::string& part) { return r.out.find(part) != std::string::npos; }

TEST(Inspect, PrintsThePaperArm) {
  const Result r = run("inspect " + kRobots + "paper_3r.urdf");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(has(r, "paper_3r.urdf: robot 'paper_3r', chain base -> tip, 3 moving joints\n"))
      << r.out;
  EXPECT_TRUE(has(r,
                  "   1 joint1  continuous  axis (0, 0, 1)  position unlimited  velocity none  "
                  "effort none  damping 1.5  friction 0\n"))
      << r.out;
  EXPECT_TRUE(has(r, "   1 link1        mass 15 kg  com (0.2, 0, 0) m\n")) << r.out;
  EXPECT_TRUE(has(r, "   3 link3 + tip  mass 5 kg  com (0.1, 0, 0) m\n")) << r.out;  // tip merged
  EXPECT_TRUE(has(r, "total mass: 30 kg")) << r.out;
  // 0.4 + 0.3 + 0.2 m, the planar arm's reach (docs/model.md §2).
  EXPECT_TRUE(has(r,
                  "reach: 0.9 m (the sum of the distances between successive joint origins "
                  "and from the last joint to the tip, plus each prismatic joint's travel: how "
                  "far from joint 1 the tip can be)"))
      << r.out;
}

// --at: the tip pose at q by forward kinematics. The paper's arm at q = (π/2, −π/2, 0.3): the
// links of 0.4, 0.3, 0.2 m go up, right, then turn 0.3 rad: tip (0.3 + 0.2 cos 0.3, 0.4 +
// 0.2 sin 0.3, 0), yaw 0.3. Mutations caught: a swapped rpy order, a tip from another frame, the
// wrong limit side.
TEST(Inspect, AtPrintsTheTipPoseAndTheNearestLimit) {
  const auto r = run("inspect " + kRobots + "paper_3r.urdf --at 1.5707963267948966,-1.5707963267948966,0.3");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(has(r, fmt::format("position ({:.9g}, {:.9g}, 0) m", 0.3 + 0.2 * std::cos(0.3),
                                 0.4 + 0.2 * std::sin(0.3))))
      << r.out;
  EXPECT_TRUE(has(r, "rpy (0, 0, 0.3) rad")) << r.out;
  EXPECT_TRUE(has(r, "no joint has position limits")) << r.out;
  const auto panda = run("inspect " + kRobots + "panda.urdf --tip panda_link8 --at 0,0,0,-0.1,0,1.0,0");
  ASSERT_EQ(panda.code, 0) << panda.out;
  // joint 4's upper limit is −0.0698 rad: 0.0302 rad away, the nearest
  EXPECT_TRUE(has(panda, "nearest limit: panda_joint4 at 0.0302 rad from its upper limit"))
      << panda.out;
  const auto wrong = run("inspect " + kRobots + "panda.urdf --tip panda_link8 --at 0,0");
  EXPECT_EQ(wrong.code, 2) << wrong.out;
  EXPECT_TRUE(has(wrong, "--at: expected 7 joint positions (one per moving joint), got 2"))
      << wrong.out;
  const auto junk = run("inspect " + kRobots + "paper_3r.urdf --at 0,x,0");
  EXPECT_EQ(junk.code, 2) << junk.out;
  EXPECT_TRUE(has(junk, "--at: expected comma-separated joint positions [rad or m], got '0,x,0'"))
      << junk.out;
}

TEST(Inspect, ShippedRobotsReachAndMassFromThePublishedTables) {
  // UR5e: d1 + |a2| + |a3| + d4 + d5 + d6 (the DH offsets are mutually orthogonal steps).
  const Result ur = run("inspect " + kRobots + "ur5e.urdf");
  ASSERT_EQ(ur.code, 0) << ur.out;
  EXPECT_TRUE(has(ur, "chain base_link -> tool0, 6 moving joints")) << ur.out;
  EXPECT_TRUE(has(ur, "total mass: 17.7 kg")) << ur.out;  // 3.761 + 8.058 + … + 0.365
  EXPECT_TRUE(has(ur, "reach: 1.3123 m")) << ur.out;      // 0.1625 + 0.425 + … + 0.0996
  // Link 6: its centre of mass 0.0996 − 0.001159 m along the joint axis (DH frame 5).
  EXPECT_TRUE(has(ur, "wrist_3_link + flange + tool0  mass 0.365 kg  com (0, 0, 0.098441) m"))
      << ur.out;
  EXPECT_TRUE(has(ur, "effort 28")) << ur.out;
  // Panda: d3 + a4 + √(a5² + d5²) + a7 + d_flange = 0.316 + 0.0825 + 0.39276… + 0.088 + 0.107.
  const Result panda = run("inspect " + kRobots + "panda.urdf");
  ASSERT_EQ(panda.code, 0) << panda.out;
  EXPECT_TRUE(has(panda, "chain panda_link0 -> panda_link8, 7 moving joints")) << panda.out;
  EXPECT_TRUE(has(panda, "total mass: 16.062132 kg")) << panda.out;  // Gaz et al., Table VIII
  EXPECT_TRUE(has(panda, "reach: 0.986262 m")) << panda.out;
  EXPECT_TRUE(has(panda, "position [-3.0718, -0.0698]")) << panda.out;  // joint 4
}

TEST(Inspect, TipAndBaseOptions) {
  const Result tip = run("inspect " + kRobots + "paper_3r.urdf --tip link2");
  ASSERT_EQ(tip.code, 0) << tip.out;
  EXPECT_TRUE(has(tip, "chain base -> link2, 2 moving joints")) << tip.out;
  EXPECT_TRUE(has(tip, "reach: 0.4 m")) << tip.out;  // joint 1 to joint 2; link2 is at joint 2
  const Result base = run("inspect " + kRobots + "paper_3r.urdf --base link1");
  ASSERT_EQ(base.code, 0) << base.out;
  EXPECT_TRUE(has(base, "chain link1 -> tip, 2 moving joints")) << base.out;
  EXPECT_TRUE(has(base, "total mass: 15 kg")) << base.out;  // links 2 and 3
  EXPECT_TRUE(has(base, "reach: 0.5 m")) << base.out;
}

TEST(Inspect, SeveralLeavesNeedATip) {
  const Result r = run("inspect " + kCorpus + "two_leaves.urdf");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(r.out, "coop: " + kCorpus +
                       "two_leaves.urdf: no tip link given, and the tree below link 'base' has 2 "
                       "leaf links (side, tip): name the tip\n");
  EXPECT_EQ(run("inspect " + kCorpus + "two_leaves.urdf --tip tip").code, 0);
}

// Long lists of links are cut after ten names: twelve links fixed to the base in a row, one
// moving joint, and twelve links fixed to its body.
TEST(Inspect, LongLinkListsAreCut) {
  std::string xml = "<robot name=\"many\"><link name=\"b0\"/>";
  for (int k = 1; k <= 12; ++k) {
    xml += "<joint name=\"f" + std::to_string(k) + "\" type=\"fixed\"><parent link=\"b" +
           std::to_string(k - 1) + "\"/><child link=\"b" + std::to_string(k) + "\"/></joint>" +
           "<link name=\"b" + std::to_string(k) + "\"/>";
  }
  xml +=
      "<joint name=\"q\" type=\"continuous\"><parent link=\"b12\"/><child link=\"m0\"/>"
      "</joint><link name=\"m0\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" "
      "ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>";
  for (int k = 1; k <= 12; ++k) {
    xml += "<joint name=\"g" + std::to_string(k) + "\" type=\"fixed\"><parent link=\"m" +
           std::to_string(k - 1) + "\"/><child link=\"m" + std::to_string(k) + "\"/></joint>" +
           "<link name=\"m" + std::to_string(k) + "\"/>";
  }
  xml += "</robot>";
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "coop_inspect_test_many.urdf";
  std::ofstream(file) << xml;
  const Result r = run("inspect " + file.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(has(r, "chain b0 -> m12, 1 moving joint\n")) << r.out;
  EXPECT_TRUE(has(r,
                  "fixed to the base (do not move, not in the dynamics): b1, b2, b3, b4, b5, "
                  "b6, b7, b8, b9, b10, ... (12 in all)\n"))
      << r.out;
  EXPECT_TRUE(
      has(r, "   1 m0 + m1 + m2 + m3 + m4 + m5 + m6 + m7 + m8 + m9 + ... (13 in all)  mass 1"))
      << r.out;
}

// One line, "coop: file: element: message", exit 2; nothing of urdfdom's own logging.
TEST(Inspect, BadFilesExitWithTwoAndTheLoadersMessageOnly) {
  const Result axis = run("inspect " + kCorpus + "zero_axis.urdf");
  EXPECT_EQ(axis.code, 2);
  EXPECT_EQ(axis.out, "coop: " + kCorpus +
                          "zero_axis.urdf: joint 'j2': <axis xyz=\"0 0 0\">: the axis must be a "
                          "nonzero vector\n");
  const Result limit = run("inspect " + kCorpus + "revolute_without_limit.urdf");
  EXPECT_EQ(limit.code, 2);
  EXPECT_EQ(limit.out, "coop: " + kCorpus +
                           "revolute_without_limit.urdf: joint 'j2': urdfdom could not read the "
                           "URDF: Joint [j2] is of type REVOLUTE but it does not specify limits; "
                           "joint xml is not initialized correctly\n");
  const Result format = run("inspect " + kCorpus + "format_string.urdf");
  EXPECT_EQ(format.code, 2) << format.out;
  EXPECT_EQ(format.out.find('\n'), format.out.size() - 1) << format.out;
  const Result tip = run("inspect " + kRobots + "ur5e.urdf --tip gripper");
  EXPECT_EQ(tip.code, 2);
  EXPECT_TRUE(has(tip,
                  "ur5e.urdf: link 'gripper': no such link (tip); the URDF's links: base_link, "
                  "dh_frame_1, "))
      << tip.out;
  const Result missing = run("inspect " + kRobots + "nope.urdf");
  EXPECT_EQ(missing.code, 2);
  EXPECT_EQ(missing.out,
            "coop: " + kRobots + "nope.urdf: cannot open the URDF file: no such file\n");
}

TEST(Inspect, IsAListedCommandAndNeedsAFile) {
  const Result unknown = run("inspekt x.urdf");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_TRUE(has(unknown, "commands: run, plot, view, validate, inspect, complete, sweep, analyze (coop --help)")) << unknown.out;
  EXPECT_EQ(run("inspect").code, 2);
  const Result help = run("inspect --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_TRUE(has(help, "--tip")) << help.out;
}

}  // namespace
