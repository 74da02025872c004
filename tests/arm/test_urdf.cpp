// URDF arms (coop/arm/urdf.hpp): the paper's 3R arm from robots/paper_3r.urdf against the planar
// arm's chain through the embedding of the plane in space; fixed-joint merging against inertias
// merged by hand; the shipped UR5e and Panda against their published DH tables and centres of
// mass, written out here; every rejection class with the element it names; the hostile-input
// limits, the fuzzing regressions and the replay of the fuzz corpus (tests/fuzz/urdf/).

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/arm/urdf.hpp"
#include "support/paper_fixture.hpp"

namespace coop {
namespace {

namespace fs = std::filesystem;

const std::string kSourceDir = COOP_SOURCE_DIR;
const std::string kRobots = kSourceDir + "/robots/";
const std::string kCorpus = kSourceDir + "/tests/fuzz/urdf/";

Eigen::VectorXd random_vector(std::mt19937& rng, int n, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

/// The UrdfError that parse_urdf() throws; fails the test if it throws nothing or another type.
UrdfError rejection(const std::string& xml, const UrdfOptions& options = {}) {
  try {
    (void)parse_urdf(xml, "test.urdf", options);
  } catch (const UrdfError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected a UrdfError, got another exception: " << e.what();
    return UrdfError("", "", "(not a UrdfError)");
  }
  ADD_FAILURE() << "expected a UrdfError, the URDF was accepted";
  return UrdfError("", "", "(accepted)");
}

/// `text` with the first occurrence of `from` replaced by `to` (which must occur).
std::string with(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at == std::string::npos) return text;
  return text.replace(at, from.size(), to);
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// A two-joint arm, the base of the rejection tests: base → j1 (z) → link1 → j2 (y) → link2 →
// j_tip (fixed) → tip.
const std::string kTwoLink = R"(<?xml version="1.0"?>
<robot name="two">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="2" effort="50"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="j2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" velocity="2" effort="30"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="j_tip" type="fixed">
    <parent link="link2"/>
    <child link="tip"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tip"/>
</robot>
)";

// --- the paper's arm ---------------------------------------------------------------------------

TEST(UrdfPaperArm, LoadsTheNumbersOfDocsModelSection2) {
  UrdfInfo info;
  const ChainModel<Spatial> arm = load_urdf(kRobots + "paper_3r.urdf", {}, &info);
  EXPECT_EQ(info.robot, "paper_3r");
  EXPECT_EQ(info.base, "base");
  EXPECT_EQ(info.tip, "tip");  // the only leaf
  const ChainModel<Planar> planar = to_chain(test::paper_arm(0));
  ASSERT_EQ(arm.nq(), 3);
  for (std::size_t k = 0; k < 3; ++k) {
    const ChainJoint<Spatial>& j = arm.joints[k];
    EXPECT_EQ(j.type, planar.joints[k].type);  // continuous, as the planar arm's joints
    EXPECT_EQ(j.axis, Eigen::Vector3d::UnitZ());
    EXPECT_EQ(j.damping, test::paper_links()[k].damping);
    EXPECT_TRUE(std::isinf(j.limits.velocity) && std::isinf(j.limits.effort));
    EXPECT_EQ(j.placement.R, Eigen::Matrix3d::Identity());
    EXPECT_EQ(j.placement.p, Eigen::Vector3d(planar.joints[k].placement.p.x(), 0.0, 0.0));
    EXPECT_EQ(arm.bodies[k].mass, planar.bodies[k].mass);
    EXPECT_EQ(arm.bodies[k].com, Eigen::Vector3d(planar.bodies[k].com.x(), 0.0, 0.0));
    EXPECT_EQ(arm.bodies[k].I_c(2, 2), planar.bodies[k].I_c[0]);
  }
  EXPECT_EQ(arm.tip.p, Eigen::Vector3d(0.2, 0.0, 0.0));
  EXPECT_EQ(total_mass(arm), 30.0);
}

// The URDF arm against the planar arm's chain (to_chain(paper_arm(0)), planar algorithms):
// z-rotations in the plane z = 0 are the planar motions, so M, c + g, the tip pose, the (x, y,
// ω_z) rows of the Jacobian and q̈ are the planar values, and the out-of-plane Jacobian rows
// vanish. Both sides sum the same products in a different order: measured worst differences
// 0 (tip, Jacobian), 7.1e-15 (M, c + g), 1.5e-15 of max(1, |q̈|) (q̈, values up to 2.1e3
// rad/s²); bound 1e-12 (q̈: relative to max(1, |q̈|)).
TEST(UrdfPaperArm, IsThePlanarArmThroughTheEmbedding) {
  const ChainModel<Spatial> arm = load_urdf(kRobots + "paper_3r.urdf", {});
  const ChainModel<Planar> planar = to_chain(test::paper_arm(0));
  ChainData<Spatial> sd(arm);
  ChainData<Planar> pd(planar);
  const Spatial::Vector g_spatial(0.0, -9.81, 0.0);
  const Planar::Vector g_planar(0.0, -9.81);
  std::mt19937 rng(21);
  double worst_kinematics = 0.0;
  double worst_dynamics = 0.0;
  double worst_ddq = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = random_vector(rng, 3, 3.2);
    const Eigen::VectorXd dq = random_vector(rng, 3, 3.0);
    const Eigen::VectorXd tau = random_vector(rng, 3, 50.0);
    forward_kinematics(arm, sd, q);
    forward_kinematics(planar, pd, q);
    const Pose<Spatial> tip = embed(pd.X_W_tip);
    worst_kinematics =
        std::max({worst_kinematics, (sd.X_W_tip.p - tip.p).norm(), max_abs(sd.X_W_tip.R - tip.R)});
    compute_tip_jacobian(arm, sd);
    compute_tip_jacobian(planar, pd);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Matrix<double, 6, 1> expected = embed(Planar::Motion(pd.J.col(k)));
      worst_kinematics = std::max(worst_kinematics, (sd.J.col(k) - expected).cwiseAbs().maxCoeff());
    }
    worst_dynamics = std::max(worst_dynamics, max_abs(crba(arm, sd) - crba(planar, pd)));
    worst_dynamics = std::max(worst_dynamics, max_abs(compute_bias(arm, sd, dq, g_spatial) -
                                                      compute_bias(planar, pd, dq, g_planar)));
    const JointVector ddq_planar = forward_dynamics(planar, pd, dq, tau, g_planar);
    worst_ddq =
        std::max(worst_ddq, max_abs(forward_dynamics(arm, sd, dq, tau, g_spatial) - ddq_planar) /
                                std::max(1.0, max_abs(ddq_planar)));
  }
  EXPECT_LT(worst_kinematics, 1e-12);
  EXPECT_LT(worst_dynamics, 1e-12);
  EXPECT_LT(worst_ddq, 1e-12);
  // The comparison can fail: a wrong centre of mass of link 2 (0.16 instead of 0.15) is seen.
  const std::string text = read_file(kRobots + "paper_3r.urdf");
  const ChainModel<Spatial> wrong =
      parse_urdf(with(text, "<origin xyz=\"0.15 0 0\"", "<origin xyz=\"0.16 0 0\""), "w", {});
  ChainData<Spatial> wd(wrong);
  const Eigen::VectorXd q = Eigen::Vector3d(0.3, 0.5, -0.4);
  forward_kinematics(wrong, wd, q);
  forward_kinematics(planar, pd, q);
  EXPECT_GT(max_abs(crba(wrong, wd) - crba(planar, pd)), 1e-2);
}

// --- frames, merging, the base ------------------------------------------------------------------

// urdfdom stores origin rpy as a quaternion; the placement built from it is
// pose_from_xyz_rpy(xyz, rpy) (measured 8.9e-16 over these angles, pitch up to ±π/2; bound
// 4e-15).
TEST(UrdfFrames, OriginRpyIsPoseFromXyzRpy) {
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> u(-3.14, 3.14);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d xyz(0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng));
    const Eigen::Vector3d rpy(
        u(rng), trial < 2 ? (trial ? -1.5707963267948966 : 1.5707963267948966) : 0.5 * u(rng),
        u(rng));
    const std::string origin =
        fmt::format("<origin xyz=\"{:.17g} {:.17g} {:.17g}\" rpy=\"{:.17g} {:.17g} {:.17g}\"/>",
                    xyz.x(), xyz.y(), xyz.z(), rpy.x(), rpy.y(), rpy.z());
    const ChainModel<Spatial> arm =
        parse_urdf(with(kTwoLink, "<origin xyz=\"0 0 0.2\" rpy=\"0 0 0\"/>", origin), "t", {});
    const Pose<Spatial> expected = pose_from_xyz_rpy(xyz, rpy);
    EXPECT_LT(max_abs(arm.joints[1].placement.R - expected.R), 4e-15) << rpy.transpose();
    EXPECT_EQ(arm.joints[1].placement.p, xyz);
  }
}

// A chain whose second body is two links joined by a fixed joint (both with rotated inertial
// frames) against the same chain written by hand with the two inertias merged by the
// parallel-axis theorem, written out here:
//   m = m_a + m_b,  c = (m_a c_a + m_b c_b) / m,
//   I = Σ R_k I_k R_kᵀ + m_k (|c_k − c|² 1 − (c_k − c)(c_k − c)ᵀ),
// with link b's centre and axes mapped into link a's frame by the fixed joint's origin X, which
// also folds into the next joint's placement X·Y and, after the last body, into the tip.
// Measured worst differences: 3.5e-18 (inertia, centre of mass), 1.8e-15 (M), 4.4e-15 (b),
// 8.0e-16 (tip); bound 1e-14.
TEST(UrdfMerging, FixedJointEqualsInertiasMergedByHand) {
  const std::string xml = R"(<robot name="merge">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/> <child link="a"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0.3 -0.2 0.1"/> <axis xyz="0 0.6 0.8"/>
    <limit lower="-3" upper="3" velocity="2" effort="50"/>
  </joint>
  <link name="a">
    <inertial>
      <origin xyz="0.02 0.01 0.15" rpy="0.4 0.2 -0.3"/> <mass value="2.5"/>
      <inertia ixx="0.03" ixy="0.002" ixz="-0.001" iyy="0.025" iyz="0.0015" izz="0.012"/>
    </inertial>
  </link>
  <joint name="fix" type="fixed">
    <parent link="a"/> <child link="b"/>
    <origin xyz="0.05 0.02 0.3" rpy="-0.5 0.7 0.2"/>
  </joint>
  <link name="b">
    <inertial>
      <origin xyz="0.03 -0.04 0.05" rpy="1.1 -0.3 0.6"/> <mass value="1.2"/>
      <inertia ixx="0.004" ixy="-0.0005" ixz="0.0003" iyy="0.006" iyz="0.0002" izz="0.005"/>
    </inertial>
  </link>
  <joint name="j2" type="prismatic">
    <parent link="b"/> <child link="c"/>
    <origin xyz="0 0.1 0.05" rpy="0.2 0.3 -0.4"/> <axis xyz="1 0 0"/>
    <limit lower="-0.2" upper="0.2" velocity="1" effort="100"/>
  </joint>
  <link name="c">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/> <mass value="0.8"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="end" type="fixed">
    <parent link="c"/> <child link="tip"/>
    <origin xyz="0.2 0 0.01" rpy="0 0.5 0"/>
  </joint>
  <link name="tip"/>
</robot>)";
  UrdfInfo info;
  const ChainModel<Spatial> loaded = parse_urdf(xml, "merge.urdf", {}, &info);
  ASSERT_EQ(loaded.nq(), 2);
  EXPECT_EQ(info.body_links[0], (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(info.body_links[1], (std::vector<std::string>{"c", "tip"}));

  auto tensor = [](double xx, double xy, double xz, double yy, double yz, double zz) {
    Eigen::Matrix3d I;
    I << xx, xy, xz, xy, yy, yz, xz, yz, zz;
    return I;
  };
  const Pose<Spatial> A = pose_from_xyz_rpy({0.02, 0.01, 0.15}, {0.4, 0.2, -0.3});
  const Pose<Spatial> X = pose_from_xyz_rpy({0.05, 0.02, 0.3}, {-0.5, 0.7, 0.2});
  const Pose<Spatial> B = X * pose_from_xyz_rpy({0.03, -0.04, 0.05}, {1.1, -0.3, 0.6});
  const double ma = 2.5;
  const double mb = 1.2;
  const Eigen::Matrix3d Ia =
      A.R * tensor(0.03, 0.002, -0.001, 0.025, 0.0015, 0.012) * A.R.transpose();
  const Eigen::Matrix3d Ib =
      B.R * tensor(0.004, -0.0005, 0.0003, 0.006, 0.0002, 0.005) * B.R.transpose();
  const double m = ma + mb;
  const Eigen::Vector3d c = (ma * A.p + mb * B.p) / m;
  auto shift = [&](double mk, const Eigen::Vector3d& ck) {
    const Eigen::Vector3d d = ck - c;
    return Eigen::Matrix3d(mk *
                           (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  ChainModel<Spatial> hand;
  hand.joints.resize(2);
  hand.joints[0].type = JointType::kRevolute;
  hand.joints[0].placement = pose_from_xyz_rpy({0.1, -0.2, 0.3}, {0.3, -0.2, 0.1});
  hand.joints[0].axis = Eigen::Vector3d(0.0, 0.6, 0.8);
  hand.joints[1].type = JointType::kPrismatic;
  hand.joints[1].placement = X * pose_from_xyz_rpy({0, 0.1, 0.05}, {0.2, 0.3, -0.4});
  hand.joints[1].axis = Eigen::Vector3d::UnitX();
  hand.bodies.push_back({m, c, Ia + shift(ma, A.p) + Ib + shift(mb, B.p)});
  hand.bodies.push_back({0.8, Eigen::Vector3d(0.1, 0, 0), tensor(0.001, 0, 0, 0.002, 0, 0.002)});
  hand.tip = pose_from_xyz_rpy({0.2, 0, 0.01}, {0, 0.5, 0});

  EXPECT_EQ(loaded.bodies[0].mass, m);
  EXPECT_LT((loaded.bodies[0].com - c).norm(), 1e-14);
  EXPECT_LT(max_abs(loaded.bodies[0].I_c - hand.bodies[0].I_c), 1e-14);
  EXPECT_LT(max_abs(loaded.joints[1].placement.R - hand.joints[1].placement.R), 1e-14);
  EXPECT_LT((loaded.joints[1].placement.p - hand.joints[1].placement.p).norm(), 1e-14);
  ChainData<Spatial> ld(loaded);
  ChainData<Spatial> hd(hand);
  std::mt19937 rng(23);
  const Spatial::Vector g(0.0, 0.0, -9.81);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = random_vector(rng, 2, 2.0);
    const Eigen::VectorXd dq = random_vector(rng, 2, 2.0);
    forward_kinematics(loaded, ld, q);
    forward_kinematics(hand, hd, q);
    EXPECT_LT((ld.X_W_tip.p - hd.X_W_tip.p).norm(), 1e-14);
    EXPECT_LT(max_abs(ld.X_W_tip.R - hd.X_W_tip.R), 1e-14);
    EXPECT_LT(max_abs(crba(loaded, ld) - crba(hand, hd)), 1e-14);
    EXPECT_LT(max_abs(compute_bias(loaded, ld, dq, g) - compute_bias(hand, hd, dq, g)), 1e-14);
  }
  // Merging is visible: without link b's mass, M differs.
  ChainModel<Spatial> without_b = hand;
  without_b.bodies[0] = {ma, A.p, Ia};
  ChainData<Spatial> wd(without_b);
  forward_kinematics(without_b, wd, Eigen::Vector2d(0.3, 0.1));
  forward_kinematics(loaded, ld, Eigen::Vector2d(0.3, 0.1));
  EXPECT_GT(max_abs(crba(loaded, ld) - crba(without_b, wd)), 1e-2);
}

// Links fixed to the base before the first moving joint do not move: they are not bodies, and
// their fixed origins fold into the first joint's placement. A link fixed off the path to a
// moving link is merged into its body; a subtree behind a moving joint off the path is not part
// of the chain.
TEST(UrdfMerging, BaseFixedLinksAreDroppedSideBranchesMergedOrIgnored) {
  std::string xml = with(kTwoLink, R"(<joint name="j1" type="revolute">
    <parent link="base"/>)",
                         R"(<joint name="pedestal_joint" type="fixed">
    <parent link="base"/> <child link="pedestal"/> <origin xyz="0 0 0.5" rpy="0 0 1.0"/>
  </joint>
  <link name="pedestal">
    <inertial> <origin xyz="0 0 0.2"/> <mass value="40"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/> </inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="pedestal"/>)");
  xml = with(xml, "</robot>", R"(
  <joint name="camera_joint" type="fixed">
    <parent link="link2"/> <child link="camera"/> <origin xyz="0 0.05 0" rpy="0 0 0"/>
  </joint>
  <link name="camera">
    <inertial> <origin xyz="0 0 0"/> <mass value="0.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/> </inertial>
  </link>
  <joint name="finger_joint" type="prismatic">
    <parent link="link2"/> <child link="finger"/> <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" velocity="0.1" effort="20"/>
  </joint>
  <link name="finger">
    <inertial> <mass value="0.1"/>
      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/> </inertial>
  </link>
</robot>)");
  UrdfOptions options;
  options.tip = "tip";
  UrdfInfo info;
  const ChainModel<Spatial> arm = parse_urdf(xml, "t.urdf", options, &info);
  ASSERT_EQ(arm.nq(), 2);
  EXPECT_EQ(info.fixed_to_base, std::vector<std::string>{"pedestal"});
  EXPECT_EQ(info.ignored, std::vector<std::string>{"finger"});
  EXPECT_EQ(info.body_links[1], (std::vector<std::string>{"link2", "camera", "tip"}));
  // Placement of j1 = pedestal origin · j1 origin; no pedestal mass; camera merged into body 2.
  const Pose<Spatial> expected = pose_from_xyz_rpy({0, 0, 0.5}, {0, 0, 1.0}) *
                                 Pose<Spatial>::translation(Eigen::Vector3d(0, 0, 0.1));
  EXPECT_LT(max_abs(arm.joints[0].placement.R - expected.R), 1e-15);
  EXPECT_LT((arm.joints[0].placement.p - expected.p).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(total_mass(arm), 2.0 + 1.0 + 0.5);
  EXPECT_LT((arm.bodies[1].com - Eigen::Vector3d(0.1 / 1.5, 0.05 * 0.5 / 1.5, 0)).norm(), 1e-15);
  // Without a tip the tree has two leaves; the error names them.
  const UrdfError e = rejection(xml);
  EXPECT_TRUE(contains(e.message(), "3 leaf links (camera, finger, tip)")) << e.what();
  // placement applies to the base, tool to the tip.
  options.placement = pose_from_xyz_rpy({1, 2, 3}, {0, 0, 0.5});
  options.tool = Pose<Spatial>::translation(Eigen::Vector3d(0, 0, 0.05));
  const ChainModel<Spatial> placed = parse_urdf(xml, "t.urdf", options);
  EXPECT_EQ(placed.base.p, Eigen::Vector3d(1, 2, 3));
  EXPECT_LT((placed.tip.p - Eigen::Vector3d(0.2, 0, 0.05)).norm(), 1e-15);
}

// --- the shipped robots --------------------------------------------------------------------------

TEST(UrdfRobots, ShippedRobotsLoadWithTheirJointCountAndMass) {
  struct Expected {
    const char* file;
    int nq;
    double mass;  // Σ of the published link masses
    const char* tip;
  };
  for (const Expected& e :
       {Expected{"ur5e.urdf", 6, 3.761 + 8.058 + 2.846 + 1.37 + 1.3 + 0.365, "tool0"},
        Expected{"panda.urdf", 7,
                 4.970684 + 0.646926 + 3.228604 + 3.587895 + 1.225946 + 1.666555 + 0.735522,
                 "panda_link8"},
        Expected{"paper_3r.urdf", 3, 30.0, "tip"}}) {
    UrdfInfo info;
    const ChainModel<Spatial> arm = load_urdf(kRobots + e.file, {}, &info);
    EXPECT_EQ(arm.nq(), e.nq) << e.file;
    EXPECT_NEAR(total_mass(arm), e.mass, 1e-13) << e.file;
    EXPECT_EQ(info.tip, e.tip) << e.file;
  }
}

/// A standard DH transform R_z(θ) T_z(d) T_x(a) R_x(α).
Eigen::Isometry3d dh(double theta, double d, double a, double alpha) {
  return Eigen::Isometry3d(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ())) *
         Eigen::Translation3d(0, 0, d) * Eigen::Translation3d(a, 0, 0) *
         Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX());
}

/// A modified (Craig) DH transform R_x(α) T_x(a) R_z(θ) T_z(d).
Eigen::Isometry3d mdh(double a, double alpha, double theta, double d) {
  return Eigen::Isometry3d(Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX())) *
         Eigen::Translation3d(a, 0, 0) * Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()) *
         Eigen::Translation3d(0, 0, d);
}

/// g_i = −z_i · Σ_{j ≥ i} (c_j − o_i) × m_j g: the gravity torque of revolute joint i (axis z_i
/// through o_i, world), with c_j the centres of mass (world) of the links it carries.
Eigen::VectorXd gravity_by_hand(const std::vector<Eigen::Isometry3d>& joint_frames,
                                const std::vector<Eigen::Vector3d>& coms_world,
                                const std::vector<double>& masses, const Eigen::Vector3d& g) {
  const auto n = joint_frames.size();
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d z = joint_frames[i].linear().col(2);
    const Eigen::Vector3d o = joint_frames[i].translation();
    for (std::size_t j = i; j < n; ++j) {
      tau[static_cast<Eigen::Index>(i)] -= z.dot((coms_world[j] - o).cross(masses[j] * g));
    }
  }
  return tau;
}

// robots/ur5e.urdf is UR's published UR5e table: the tool flange at T_01 ⋯ T_56 with
// T_{i−1,i} = R_z(q_i) T_z(d_i) T_x(a_i) R_x(α_i), and g(q) from the published masses and
// centres of mass (in DH frame i). Measured worst differences 2.8e-16 m and 5.6e-16 (tool0
// position, rotation), 1.4e-14 N m (g, values up to 60 N m); bounds 1e-14 and 1e-12.
TEST(UrdfRobots, Ur5eIsTheUrDhTable) {
  const ChainModel<Spatial> arm = load_urdf(kRobots + "ur5e.urdf", {});
  const std::vector<double> d = {0.1625, 0, 0, 0.1333, 0.0997, 0.0996};
  const std::vector<double> a = {0, -0.425, -0.3922, 0, 0, 0};
  const std::vector<double> alpha = {kPi / 2, 0, 0, kPi / 2, -kPi / 2, 0};
  const std::vector<double> mass = {3.761, 8.058, 2.846, 1.37, 1.3, 0.365};
  const std::vector<Eigen::Vector3d> com = {{0, -0.02561, 0.00193}, {0.2125, 0, 0.11336},
                                            {0.15, 0.0, 0.0265},    {0, -0.0018, 0.01634},
                                            {0, 0.0018, 0.01634},   {0, 0, -0.001159}};
  ChainData<Spatial> data(arm);
  std::mt19937 rng(24);
  const Eigen::Vector3d g(0, 0, -9.81);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = random_vector(rng, 6, 3.2);
    std::vector<Eigen::Isometry3d> joint_frames;  // DH frame i−1: joint i turns about its z
    std::vector<Eigen::Vector3d> coms;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (std::size_t i = 0; i < 6; ++i) {
      joint_frames.push_back(T);
      T = T * dh(q[static_cast<Eigen::Index>(i)], d[i], a[i], alpha[i]);
      coms.push_back(T * com[i]);
    }
    forward_kinematics(arm, data, q);
    EXPECT_LT((data.X_W_tip.p - T.translation()).norm(), 1e-14);
    EXPECT_LT(max_abs(data.X_W_tip.R - T.linear()), 1e-14);
    EXPECT_LT(max_abs(compute_gravity(arm, data, g) - gravity_by_hand(joint_frames, coms, mass, g)),
              1e-12);
  }
  for (int k = 0; k < 6; ++k) {
    EXPECT_DOUBLE_EQ(arm.joints[static_cast<std::size_t>(k)].limits.upper, 2 * kPi);
    EXPECT_DOUBLE_EQ(arm.joints[static_cast<std::size_t>(k)].limits.velocity, kPi);
    EXPECT_EQ(arm.joints[static_cast<std::size_t>(k)].limits.effort, k < 3 ? 150.0 : 28.0);
  }
}

// robots/panda.urdf is Franka's modified DH table (frame i = T_01 ⋯ T_{i−1,i} with
// T_{i−1,i} = R_x(α_{i−1}) T_x(a_{i−1}) R_z(q_i) T_z(d_i), flange T_z(0.107)) with the
// masses, centres of mass (frame i) and inertia tensors of Gaz et al. 2019, Tables VIII and IX.
// Measured worst differences 2.7e-16 m and 6.7e-16 (flange position, rotation), 1.4e-14 N m
// (g, values up to 48 N m); bounds 1e-14 and 1e-12.
TEST(UrdfRobots, PandaIsTheFrankaDhTableWithGazParameters) {
  const ChainModel<Spatial> arm = load_urdf(kRobots + "panda.urdf", {});
  const std::vector<double> a = {0, 0, 0, 0.0825, -0.0825, 0, 0.088};
  const std::vector<double> d = {0.333, 0, 0.316, 0, 0.384, 0, 0};
  const std::vector<double> alpha = {0, -kPi / 2, kPi / 2, kPi / 2, -kPi / 2, kPi / 2, kPi / 2};
  const std::vector<double> mass = {4.970684, 0.646926, 3.228604,   3.587895,
                                    1.225946, 1.666555, 7.35522e-01};
  const std::vector<Eigen::Vector3d> com = {{3.875e-03, 2.081e-03, 0},
                                            {-3.141e-03, -2.872e-02, 3.495e-03},
                                            {2.7518e-02, 3.9252e-02, -6.6502e-02},
                                            {-5.317e-02, 1.04419e-01, 2.7454e-02},
                                            {-1.1953e-02, 4.1065e-02, -3.8437e-02},
                                            {6.0149e-02, -1.4117e-02, -1.0517e-02},
                                            {1.0517e-02, -4.252e-03, 6.1597e-02}};
  // Table IX, link 2 (xx, xy, xz, yy, yz, zz), with off-diagonal terms.
  Eigen::Matrix3d I2;
  I2 << 7.9620e-03, -3.9250e-03, 1.0254e-02, -3.9250e-03, 2.8110e-02, 7.0400e-04, 1.0254e-02,
      7.0400e-04, 2.5995e-02;
  EXPECT_EQ(arm.bodies[1].I_c, I2);
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_EQ(arm.bodies[i].mass, mass[i]);
    EXPECT_EQ(arm.bodies[i].com, com[i]);
  }
  ChainData<Spatial> data(arm);
  std::mt19937 rng(25);
  const Eigen::Vector3d g(0, 0, -9.81);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = random_vector(rng, 7, 2.8);
    std::vector<Eigen::Isometry3d> frames;
    std::vector<Eigen::Vector3d> coms;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (std::size_t i = 0; i < 7; ++i) {
      T = T * mdh(a[i], alpha[i], q[static_cast<Eigen::Index>(i)], d[i]);
      frames.push_back(T);
      coms.push_back(T * com[i]);
    }
    const Eigen::Isometry3d flange = T * Eigen::Translation3d(0, 0, 0.107);
    forward_kinematics(arm, data, q);
    EXPECT_LT((data.X_W_tip.p - flange.translation()).norm(), 1e-14);
    EXPECT_LT(max_abs(data.X_W_tip.R - flange.linear()), 1e-14);
    EXPECT_LT(max_abs(compute_gravity(arm, data, g) - gravity_by_hand(frames, coms, mass, g)),
              1e-12);
  }
  const std::vector<double> lower = {-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973};
  const std::vector<double> upper = {2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973};
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_EQ(arm.joints[i].limits.lower, lower[i]);
    EXPECT_EQ(arm.joints[i].limits.upper, upper[i]);
    EXPECT_EQ(arm.joints[i].limits.velocity, i < 4 ? 2.175 : 2.61);
    EXPECT_EQ(arm.joints[i].limits.effort, i < 4 ? 87.0 : 12.0);
  }
}

// --- rejections
// ------------------------------------------------------------------------------------

TEST(UrdfReject, MalformedXmlNamesLineAndColumn) {
  const UrdfError e =
      rejection(with(kTwoLink, "  </link>\n  <joint name=\"j2\"", "\n  <joint name=\"j2\""));
  EXPECT_EQ(e.element(), "");
  EXPECT_TRUE(contains(e.message(), "malformed XML")) << e.what();
  // link1 is not closed: j2 … </robot> are inside it, and </robot> does not close it.
  EXPECT_EQ(e.message(),
            "line 38, column 1: malformed XML: end tag </robot> does not match "
            "<link> (line 11, column 3)");
  EXPECT_EQ(rejection("<robot name='x'><link name='a'></robot>").message(),
            "line 1, column 32: malformed XML: end tag </robot> does not match <link> (line 1, "
            "column 17)");
  EXPECT_TRUE(contains(rejection("<robot name=x></robot>").message(), "must be quoted"));
  EXPECT_TRUE(contains(rejection("<robot name='x'><!-- open").message(), "unterminated comment"));
  EXPECT_TRUE(contains(rejection("").message(), "no XML element"));
  EXPECT_TRUE(contains(rejection("<!DOCTYPE r><robot/>").message(), "DOCTYPE"));
}

TEST(UrdfReject, UrdfdomFailuresSayWhatUrdfdomSaidAndNameTheElement) {
  // A revolute joint without <limit>: urdfdom refuses it.
  const UrdfError no_limit =
      rejection(with(kTwoLink, R"(<limit lower="-2" upper="2" velocity="2" effort="30"/>)", ""));
  EXPECT_EQ(no_limit.element(), "joint 'j2'");
  EXPECT_TRUE(contains(no_limit.message(),
                       "urdfdom could not read the URDF: Joint [j2] is of type REVOLUTE but it "
                       "does not specify limits"))
      << no_limit.what();
  // NaN and Inf are not numbers to urdfdom: the element is named.
  const UrdfError nan = rejection(with(kTwoLink, "xyz=\"0 0 0.2\"", "xyz=\"0 nan 0.2\""));
  EXPECT_EQ(nan.element(), "joint 'j2'") << nan.what();
  EXPECT_TRUE(contains(nan.message(), "[nan]")) << nan.what();
  const UrdfError inf = rejection(with(kTwoLink, "<mass value=\"1\"/>", "<mass value=\"inf\"/>"));
  EXPECT_EQ(inf.element(), "link 'link2'") << inf.what();
  EXPECT_EQ(inf.message(),
            "urdfdom could not read the URDF: Inertial: mass [inf] is not a float; Could not "
            "parse inertial element for Link [link2]");
  EXPECT_EQ(rejection(with(kTwoLink, "<robot name=\"two\">", "<robot>")).message(),
            "urdfdom could not read the URDF: No name given for the robot.");
}

TEST(UrdfReject, MissingOrMisplacedTipAndBase) {
  UrdfOptions o;
  o.tip = "hand";
  EXPECT_EQ(rejection(kTwoLink, o).element(), "link 'hand'");
  EXPECT_TRUE(contains(rejection(kTwoLink, o).message(), "no such link (tip)"));
  o.tip = "tip";
  o.base = "pedestal";
  EXPECT_EQ(rejection(kTwoLink, o).element(), "link 'pedestal'");
  o.base = "link2";
  o.tip = "link1";  // above the base
  const UrdfError above = rejection(kTwoLink, o);
  EXPECT_EQ(above.element(), "link 'link1'");
  EXPECT_EQ(above.message(), "is not below the base link 'link2' (the root above it is 'base')");
  o.base = "link1";
  o.tip = "link1";
  EXPECT_TRUE(contains(rejection(kTwoLink, o).message(), "the tip link is the base link"));
  // The base link as tip of only fixed joints.
  o.base = "link2";
  o.tip = "tip";
  EXPECT_TRUE(contains(rejection(kTwoLink, o).message(), "no moving joint between link 'link2'"));
  // A base link from options: the chain starts there.
  o.base = "link1";
  EXPECT_EQ(parse_urdf(kTwoLink, "t", o).nq(), 1);
}

TEST(UrdfReject, FloatingPlanarAndMimicJointsOnThePath) {
  for (const char* type : {"floating", "planar"}) {
    const UrdfError e = rejection(with(kTwoLink, "<joint name=\"j2\" type=\"revolute\">",
                                       std::string("<joint name=\"j2\" type=\"") + type + "\">"));
    EXPECT_EQ(e.element(), "joint 'j2'");
    EXPECT_TRUE(
        contains(e.message(), std::string("a ") + type + " joint cannot be part of the chain"))
        << e.what();
  }
  const UrdfError mimic = rejection(
      with(kTwoLink, "<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 1 0\"/><mimic joint=\"j1\"/>"));
  EXPECT_EQ(mimic.element(), "joint 'j2'");
  EXPECT_TRUE(contains(mimic.message(), "mimic joints are not supported")) << mimic.what();
}

TEST(UrdfReject, ZeroAxisAndAxisIsNormalized) {
  const UrdfError e = rejection(with(kTwoLink, "<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 0 0\"/>"));
  EXPECT_EQ(e.element(), "joint 'j2'");
  EXPECT_EQ(e.message(), "<axis xyz=\"0 0 0\">: the axis must be a nonzero vector");
  const ChainModel<Spatial> arm =
      parse_urdf(with(kTwoLink, "<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 3 4\"/>"), "t", {});
  EXPECT_LT((arm.joints[1].axis - Eigen::Vector3d(0, 0.6, 0.8)).norm(), 1e-16);
}

TEST(UrdfReject, MovingBodiesNeedMass) {
  // No <inertial> on the body of j2 (link2 + tip).
  const std::string no_inertial = with(kTwoLink, R"(<link name="link2">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>)",
                                       "<link name=\"link2\"/>");
  const UrdfError e = rejection(no_inertial);
  EXPECT_EQ(e.element(), "link 'link2'");
  EXPECT_EQ(e.message(),
            "the body moved by joint 'j2' (links link2, tip) has no mass: give one of its links "
            "an <inertial> with <mass value> > 0");
  const UrdfError negative =
      rejection(with(kTwoLink, "<mass value=\"1\"/>", "<mass value=\"-1\"/>"));
  EXPECT_EQ(negative.element(), "link 'link2'");
  EXPECT_EQ(negative.message(), "<mass value> must be >= 0 kg, got -1");
  const UrdfError zero = rejection(with(kTwoLink, "<mass value=\"1\"/>", "<mass value=\"0\"/>"));
  EXPECT_EQ(zero.element(), "link 'link2'");
  EXPECT_TRUE(contains(zero.message(), "rotational inertia needs mass")) << zero.what();
}

TEST(UrdfReject, InertiaNotPositiveSemiDefiniteOrViolatingTheTriangleInequality) {
  const std::string tensor = R"(ixx="0.001" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01")";
  const UrdfError negative = rejection(
      with(kTwoLink, tensor, R"(ixx="0.001" ixy="0.02" ixz="0" iyy="0.01" iyz="0" izz="0.01")"));
  EXPECT_EQ(negative.element(), "link 'link2'");
  EXPECT_TRUE(contains(negative.message(), "is not positive semi-definite (principal moments"))
      << negative.what();
  const UrdfError triangle = rejection(
      with(kTwoLink, tensor, R"(ixx="0.001" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.02")"));
  EXPECT_EQ(triangle.element(), "link 'link2'");
  EXPECT_TRUE(contains(triangle.message(), "violates the triangle inequality")) << triangle.what();
}

TEST(UrdfReject, LimitsAndDynamics) {
  const std::string limit = R"(<limit lower="-2" upper="2" velocity="2" effort="30"/>)";
  const UrdfError interval =
      rejection(with(kTwoLink, limit, R"(<limit lower="2" upper="-2" velocity="2" effort="30"/>)"));
  EXPECT_EQ(interval.element(), "joint 'j2'");
  EXPECT_EQ(interval.message(), "<limit lower=\"2\" upper=\"-2\">: lower is above upper rad");
  const UrdfError velocity =
      rejection(with(kTwoLink, limit, R"(<limit lower="-2" upper="2" velocity="0" effort="30"/>)"));
  EXPECT_EQ(velocity.message(), "<limit velocity=\"0\"> must be > 0 rad/s");
  const UrdfError damping = rejection(
      with(kTwoLink, limit, std::string(limit) + R"(<dynamics damping="-0.5" friction="0.1"/>)"));
  EXPECT_EQ(damping.element(), "joint 'j2'");
  EXPECT_EQ(damping.message(), "<dynamics damping=\"-0.5\"> must be >= 0");
  const ChainModel<Spatial> arm = parse_urdf(
      with(kTwoLink, limit, std::string(limit) + R"(<dynamics damping="0.5" friction="0.1"/>)"),
      "t", {});
  EXPECT_EQ(arm.joints[1].damping, 0.5);
  EXPECT_EQ(arm.joints[1].friction, 0.1);
  EXPECT_EQ(arm.joints[1].limits.lower, -2.0);
  EXPECT_EQ(arm.joints[1].limits.effort, 30.0);
}

// A misspelt element or attribute is refused with its line: urdfdom skips it silently and keeps
// the default it stands for (the issue's <orign> moved a 7-DOF arm's reach from 1.06 to 0.87 m).
// Catches a schema check that is missing, that stops at the first level (<origon> in
// <inertial>), or that checks elements but not attributes.
TEST(UrdfReject, ElementsAndAttributesOutsideTheSpecification) {
  const UrdfError joint_origin = rejection(
      with(kTwoLink, R"(<origin xyz="0 0 0.2" rpy="0 0 0"/>)", R"(<orign xyz="0 0 0.2"/>)"));
  EXPECT_EQ(joint_origin.element(), "joint 'j2'");
  EXPECT_TRUE(contains(joint_origin.message(),
                       "line 21: <orign> is not an element of <joint> in the URDF specification"))
      << joint_origin.message();
  EXPECT_TRUE(contains(joint_origin.message(), "<origin>, <parent>")) << joint_origin.message();
  EXPECT_TRUE(contains(std::string(joint_origin.what()), "test.urdf: joint 'j2': line 21"));
  const UrdfError inertial_origin =
      rejection(with(kTwoLink, R"(<origin xyz="0.1 0 0" rpy="0 0 0"/>)",
                     R"(<origon xyz="0.1 0 0" rpy="0 0 0"/>)"));
  EXPECT_EQ(inertial_origin.element(), "link 'link2'");
  EXPECT_TRUE(contains(inertial_origin.message(),
                       "line 27: <origon> is not an element of "
                       "<inertial>"))
      << inertial_origin.message();
  const std::string limit = R"(<limit lower="-2" upper="2" velocity="2" effort="30"/>)";
  const UrdfError dynamics =
      rejection(with(kTwoLink, limit, std::string(limit) + R"(<dynamcs damping="0.5"/>)"));
  EXPECT_TRUE(contains(dynamics.message(), "<dynamcs> is not an element of <joint>"))
      << dynamics.message();
  const UrdfError in_robot =
      rejection(with(kTwoLink, R"(<link name="tip"/>)", R"(<link name="tip"/><jiont name="x"/>)"));
  EXPECT_TRUE(contains(in_robot.message(), "<jiont> is not an element of <robot>"))
      << in_robot.message();
  EXPECT_TRUE(contains(in_robot.message(), "extensions <gazebo>")) << in_robot.message();
  const UrdfError attribute =
      rejection(with(kTwoLink, limit, R"(<limit lowr="-2" upper="2" velocity="2" effort="30"/>)"));
  EXPECT_EQ(attribute.element(), "joint 'j2'");
  EXPECT_TRUE(contains(attribute.message(),
                       "<limit> has no attribute 'lowr' in the URDF specification (attributes "
                       "of <limit>: lower, upper, effort, velocity)"))
      << attribute.message();
  const UrdfError leaf_child = rejection(
      with(kTwoLink, R"(<mass value="1"/>)", R"(<mass value="1"><value>1</value></mass>)"));
  EXPECT_TRUE(contains(leaf_child.message(), "<value> is not an element of <mass>"))
      << leaf_child.message();
  // Extensions are not read: <gazebo>, <transmission>, namespaced elements and attributes.
  const std::string extended =
      with(with(kTwoLink, R"(<robot name="two">)",
                R"(<robot name="two" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <gazebo reference="link1"><mu1>0.2</mu1><anything/></gazebo>
  <transmission name="t"><type>x</type><joint name="j1"/></transmission>)"),
           R"(<axis xyz="0 0 1"/>)",
           R"(<axis xyz="0 0 1" drake:acceleration="2"/><drake:rotor_inertia value="1"/>)");
  const ChainModel<Spatial> arm = parse_urdf(extended, "t", {});
  EXPECT_EQ(arm.nq(), 2);
}

TEST(UrdfReject, ValuesThatOverflowAreNotFinite) {
  // Each mass is finite; merged, link2 + a fixed twin weigh more than the largest double.
  std::string xml = with(kTwoLink, "<mass value=\"1\"/>", "<mass value=\"1e308\"/>");
  xml = with(xml, R"(ixx="0.001" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01")",
             R"(ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0")");
  xml = with(xml, "<link name=\"tip\"/>", R"(<link name="tip">
    <inertial> <mass value="1e308"/> <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>)");
  const UrdfError e = rejection(xml);
  EXPECT_EQ(e.element(), "link 'link2'");
  EXPECT_TRUE(contains(e.message(), "is not finite")) << e.what();
  // Two fixed origins of 1e308 m fold into a tip 2e308 m away.
  const UrdfError far = rejection(with(with(kTwoLink, "xyz=\"0.2 0 0\"", "xyz=\"1e308 0 0\""),
                                       "<link name=\"tip\"/>", R"(<link name="tip"/>
  <joint name="far" type="fixed">
    <parent link="tip"/> <child link="beyond"/> <origin xyz="1e308 0 0" rpy="0 0 0"/>
  </joint>
  <link name="beyond"/>)"));
  EXPECT_EQ(far.element(), "joint 'far'");
  EXPECT_EQ(far.message(),
            "the fixed joints folded up to this one give a transform that is not finite");
  // Finite placements whose lengths add up to more than the largest double: at q = 0 the tip
  // would be 2e308 m from the base.
  const UrdfError sum = rejection(with(with(kTwoLink, "xyz=\"0 0 0.2\"", "xyz=\"1e308 0 0\""),
                                       "xyz=\"0.2 0 0\"", "xyz=\"1e308 0 0\""));
  EXPECT_EQ(sum.message(),
            "the distances along the chain (joint origins and tip) add up to more than the "
            "largest double");
}

TEST(UrdfReject, NotATreeAndTooManyJoints) {
  // A link that is the child of two joints.
  const UrdfError two_parents = rejection(with(kTwoLink, "</robot>", R"(
  <joint name="j3" type="fixed"> <parent link="base"/> <child link="link2"/> </joint>
</robot>)"));
  EXPECT_EQ(two_parents.element(), "link 'link2'");
  EXPECT_EQ(two_parents.message(), "is the child of two joints, 'j2' and 'j3' (a URDF is a tree)");
  // A loop away from the root (urdfdom finds the root and lets the loop pass).
  const UrdfError loop = rejection(with(kTwoLink, "</robot>", R"(
  <link name="x"/> <link name="y"/>
  <joint name="xy" type="fixed"> <parent link="x"/> <child link="y"/> </joint>
  <joint name="yx" type="fixed"> <parent link="y"/> <child link="x"/> </joint>
</robot>)"));
  EXPECT_TRUE(contains(loop.message(), "the joints form a loop")) << loop.what();
  // 17 moving joints: one more than kMaxJoints.
  std::string chain = "<robot name=\"long\"><link name=\"l0\"/>";
  for (int k = 1; k <= kMaxJoints + 1; ++k) {
    chain += fmt::format(
        "<joint name=\"q{}\" type=\"continuous\"><parent link=\"l{}\"/><child link=\"l{}\"/>"
        "<origin xyz=\"0 0 0.1\"/><axis xyz=\"0 1 0\"/></joint><link name=\"l{}\"><inertial>"
        "<mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" "
        "izz=\"0.01\"/></inertial></link>",
        k, k - 1, k, k);
  }
  chain += "</robot>";
  const UrdfError many = rejection(chain);
  EXPECT_EQ(many.element(), "joint 'q17'");
  EXPECT_EQ(many.message(),
            "the chain from link 'l0' to link 'l17' has more than 16 moving joints");
}

// --- hostile input
// ---------------------------------------------------------------------------------

TEST(UrdfLimits, SizeNestingAndBinary) {
  const std::string big(kMaxUrdfBytes + 1, ' ');
  EXPECT_EQ(rejection(big).message(), "the URDF is larger than 16777216 bytes (16 MiB)");
  std::string deep = "<robot name=\"d\">";
  for (int k = 0; k < 100000; ++k) deep += "<a>";
  const UrdfError nesting = rejection(deep);
  // <robot> and 63 <a> are 64 levels; the 64th <a> starts at byte 16 + 63 · 3 = 205.
  EXPECT_EQ(nesting.message(),
            "line 1, column 206: malformed XML: elements nested deeper than 64 "
            "levels");
  // TinyXML compares every attribute with all earlier ones of its element: 200 000 attributes
  // took minutes. The 65th attribute (name, x1 … x63, then x64 at byte 31 + 9 · 7 + 54 · 8 = 526)
  // is refused. Reproducer: many_attributes.urdf.
  const UrdfError attributes = rejection(read_file(kCorpus + "many_attributes.urdf"));
  EXPECT_EQ(attributes.message(),
            "line 1, column 527: malformed XML: more than 64 attributes in "
            "<link>");
  const UrdfError binary =
      rejection(with(kTwoLink, "name=\"two\"", std::string("name=\"t\0o\"", 10)));
  EXPECT_EQ(binary.message(),
            "not a text URDF file: byte 37 (line 2, column 15) is 0x00, which is not UTF-8 text");
  EXPECT_TRUE(contains(rejection("<robot name='\xff'/>").message(), "is 0xff"));
  // Names in messages: control bytes escaped, long names cut.
  UrdfOptions o;
  o.tip = std::string(200, 'n') + "\x1b[31m";
  const UrdfError name = rejection(kTwoLink, o);
  EXPECT_EQ(name.element(), "link '" + std::string(80, 'n') + "...'");
}

TEST(UrdfLimits, FilesTooLargeMissingOrNotFiles) {
  try {
    (void)load_urdf("/dev/zero", {});
    FAIL() << "accepted";
  } catch (const UrdfError& e) {
    EXPECT_EQ(e.what(), std::string("/dev/zero: the URDF file is larger than 16777216 bytes "
                                    "(16 MiB)"));
  }
  try {
    (void)load_urdf(kRobots + "nope.urdf", {});
    FAIL() << "accepted";
  } catch (const UrdfError& e) {
    EXPECT_EQ(e.message(), "cannot open the URDF file: no such file");
  }
  try {
    (void)load_urdf(kRobots, {});
    FAIL() << "accepted";
  } catch (const UrdfError& e) {
    EXPECT_EQ(e.message(), "cannot read the URDF file: it is a directory");
  }
}

// urdfdom logs through console_bridge; nothing of it may reach the terminal, and the caller's
// console_bridge handler and level are what they were.
class Recorder : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel, const char*, int) override {
    lines.push_back(text);
  }
  std::vector<std::string> lines;
};

TEST(UrdfLimits, UrdfdomMessagesNeverReachTheConsole) {
  Recorder recorder;
  console_bridge::OutputHandler* const before = console_bridge::getOutputHandler();
  const console_bridge::LogLevel level_before = console_bridge::getLogLevel();
  console_bridge::useOutputHandler(&recorder);
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_DEBUG);
  (void)rejection(with(kTwoLink, R"(<limit lower="-2" upper="2" velocity="2" effort="30"/>)", ""));
  (void)parse_urdf(kTwoLink, "t", {});
  EXPECT_TRUE(recorder.lines.empty()) << recorder.lines.front();
  EXPECT_EQ(console_bridge::getOutputHandler(), &recorder);
  EXPECT_EQ(console_bridge::getLogLevel(), console_bridge::CONSOLE_BRIDGE_LOG_DEBUG);
  console_bridge::useOutputHandler(before);
  console_bridge::setLogLevel(level_before);
}

// --- found by reading urdfdom and TinyXML, and by fuzzing
// ------------------------------------------

// urdfdom passes parts of the file to printf as the format (CONSOLE_BRIDGE_logError(e.what())
// with the bad vector component in e.what()): "%n" wrote to memory, "%s" read a wild pointer.
// The failing parse is repeated with '%' shown as '?'. Reproducer:
// tests/fuzz/urdf/format_string.urdf.
TEST(UrdfFuzzRegression, PercentInTheFileIsNotAFormat) {
  const UrdfError e = rejection(read_file(kCorpus + "format_string.urdf"));
  EXPECT_EQ(e.element(), "joint 'j2'");
  EXPECT_TRUE(contains(e.message(), "[?s?s?s?s?n]")) << e.what();
  EXPECT_TRUE(contains(e.message(), "('%' shown as '?')")) << e.what();
}

// TinyXML lets "&#x" swallow everything up to the next ';', markup included, so that its
// nesting is not ours; such references are refused. Reproducer: char_reference_skip.urdf.
TEST(UrdfFuzzRegression, CharacterReferencesMustBeWellFormed) {
  const UrdfError e = rejection(read_file(kCorpus + "char_reference_skip.urdf"));
  EXPECT_TRUE(contains(e.message(), "a character reference must be &#digits; or &#xhex;"))
      << e.what();
  EXPECT_EQ(parse_urdf(with(kTwoLink, "name=\"two\"", "name=\"t&#x77;o\""), "t", {}).name, "two");
}

// A joint whose parent is its child (or any loop of joints) made urdfdom's links own each other
// through shared_ptr; with a second root link urdfdom then gave up and leaked them (found by
// LeakSanitizer in fuzz_urdf). Loops are refused before urdfdom runs. Reproducers:
// regress_leak_joint_loop.urdf (found), regress_leak_self_loop.urdf (reduced).
TEST(UrdfFuzzRegression, JointLoopsAreRefusedBeforeUrdfdom) {
  const UrdfError self = rejection(read_file(kCorpus + "regress_leak_self_loop.urdf"));
  EXPECT_EQ(self.element(), "joint 'self'");
  EXPECT_EQ(self.message(), "the joints form a loop through link 'b' (a URDF is a tree)");
  const UrdfError found = rejection(read_file(kCorpus + "regress_leak_joint_loop.urdf"));
  EXPECT_EQ(found.element(), "joint 'panda_joint6'") << found.what();
}

// urdfdom logs an error for an <inertial> it cannot read but keeps the link, with mass 0: a link
// merged into a body through a fixed joint silently weighed nothing. Any error urdfdom logs now
// rejects the file. Found while writing docs/robustness.md (inf_mass.urdf loaded as massless).
// Reproducer: tests/fuzz/urdf/regress_unreadable_mass.urdf.
TEST(UrdfFuzzRegression, AnInertialUrdfdomCannotReadIsAnError) {
  const UrdfError e = rejection(read_file(kCorpus + "regress_unreadable_mass.urdf"));
  EXPECT_EQ(e.element(), "link 'tip'");
  EXPECT_EQ(e.message(),
            "urdfdom could not read the URDF: Inertial: mass [1e999] is not a float; Could not "
            "parse inertial element for Link [tip]");
}

// Every input of the committed corpus gives the outcome tests/fuzz/urdf_expected.tsv records:
// it loads, or it is refused with a UrdfError whose message starts as recorded (after the file
// name). Catches a file that should be refused loading, and one refused for another reason than
// its own (a check that fires too early hides the one the file is for). A corpus file without a
// line fails, so that a new fuzz finding is classified when it is committed.
TEST(UrdfFuzzCorpus, EveryInputGivesItsExpectedOutcome) {
  std::map<std::string, std::string> expected;
  std::ifstream manifest(kSourceDir + "/tests/fuzz/urdf_expected.tsv");
  for (std::string line; std::getline(manifest, line);) {
    if (line.empty() || line[0] == '#') continue;
    const auto tab = line.find('\t');
    ASSERT_NE(tab, std::string::npos) << line;
    expected[line.substr(0, tab)] = line.substr(tab + 1);
  }
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kCorpus)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  EXPECT_GE(files.size(), 40u);
  int loaded = 0;
  for (const fs::path& file : files) {
    const std::string name = file.filename().string();
    const auto it = expected.find(name);
    if (it == expected.end()) {
      ADD_FAILURE() << name << ": not in tests/fuzz/urdf_expected.tsv";
      continue;
    }
    try {
      const ChainModel<Spatial> arm = parse_urdf(read_file(file.string()), name, {});
      EXPECT_EQ(it->second, "loads") << name;
      EXPECT_GE(arm.nq(), 1) << name;
      ++loaded;
    } catch (const UrdfError& e) {
      const std::string what = e.what();
      const std::string prefix = name + ": ";
      ASSERT_EQ(what.rfind(prefix, 0), 0u) << what;
      EXPECT_EQ(what.substr(prefix.size(), it->second.size()), it->second) << name;
    } catch (const std::exception& e) {
      ADD_FAILURE() << name << ": not a UrdfError: " << e.what();
    }
  }
  EXPECT_GE(loaded, 4);  // the shipped robots and the extension elements at least
  EXPECT_EQ(expected.size(), files.size());
}

}  // namespace
}  // namespace coop
