// Spatial scenarios (`space: spatial`, docs/scenario.md "Spatial scenarios"): the paper's case
// study through the spatial path equals the planar one; the shipped dual-arm scenario loads and
// runs; bad input is refused with its location.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/arm/planar_chain.hpp"
#include "coop/arm/urdf.hpp"
#include "coop/io/results.hpp"
#include "coop/io/scenario.hpp"
#include "support/compare.hpp"
#include "support/static_equilibrium.hpp"
#include "support/text.hpp"

namespace coop {
namespace {

const std::string kScenarios = std::string(COOP_SOURCE_DIR) + "/scenarios/";

std::string read_text(const std::string& path) { return test::file_text(path); }

// `text` with the first occurrence of `from` replaced by `to` (a test failure if absent).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' is not in the text";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The ScenarioError of dual_arm_box.yaml edited by `edit` (a test failure if it loads).
template <class Edit>
ScenarioError box_error(Edit edit) {
  const std::string path = kScenarios + "dual_arm_box.yaml";
  try {
    parse_scenario(edit(read_text(path)), path);
  } catch (const ScenarioError& e) {
    return e;
  }
  ADD_FAILURE() << "the edited scenario loaded";
  return ScenarioError("", 0, 0, "", "");
}

void expect_error(const ScenarioError& e, const std::string& key, const std::string& part) {
  EXPECT_EQ(e.key(), key) << e.what();
  EXPECT_GT(e.line(), 0) << e.what();
  EXPECT_NE(e.message().find(part), std::string::npos)
      << "message '" << e.message() << "' lacks '" << part << "'";
}

// The paper's case study through the spatial path (URDF arms in space, the 6-D elastic object,
// the object trajectory in SE(3), per-arm inverse kinematics) against the planar path (links,
// the paper's object formulas, Eqs. (10)-(14) and their closed-form inversion): the internal
// wrench (f_x, f_y, m_z) of every scheme. Both integrate with the same fixed-step RK4, so the
// difference is the two formulations' round-off, not two adaptive step sequences (under Radau
// at tolerance 1e-8 the runs differ by the integrator's error, 3.4e-4 N for scheme 2).
TEST(SpatialScenario, PaperSpatialEqualsThePlanarCaseStudy) {
  const std::vector<std::string> rk4 = {"simulation.integrator=rk4", "simulation.step=2e-5",
                                        "simulation.duration=0.5"};
  const Scenario planar = load_scenario(kScenarios + "paper.yaml", rk4);
  const Scenario spatial = load_scenario(kScenarios + "paper_spatial.yaml", rk4);
  ASSERT_TRUE(spatial.is_spatial());
  ASSERT_EQ(planar.runs.size(), spatial.runs.size());
  const SimulationSetup planar_setup = planar.simulation_setup();
  const SpatialSimulationSetup spatial_setup = spatial.spatial_simulation_setup();
  for (std::size_t k = 0; k < planar.runs.size(); ++k) {
    const Recording a = simulate(planar_setup, planar.runs[k].controller);
    const Recording b = simulate(spatial_setup, spatial.runs[k].controller);
    ASSERT_EQ(a.rows(), b.rows());
    double worst = 0.0;
    double out_of_plane = 0.0;
    double peak = 0.0;
    for (std::size_t r = 0; r < a.rows(); ++r) {
      for (const auto& [ca, cb] : {std::pair{"h_r_fx", "h_r_fx"}, std::pair{"h_r_fy", "h_r_fy"},
                                   std::pair{"h_r_m", "h_r_mz"}}) {
        worst = std::max(worst, std::abs(a.at(r, a.column(ca)) - b.at(r, b.column(cb))));
        peak = std::max(peak, std::abs(a.at(r, a.column(ca))));
      }
      for (const char* c : {"h_r_fz", "h_r_mx", "h_r_my"}) {
        out_of_plane = std::max(out_of_plane, std::abs(b.at(r, b.column(c))));
      }
    }
    // Measured 1.4e-9 (scheme 1), 4.1e-8 (2), 6.8e-9 (3) N against a peak of 100 N; the bound
    // is the issue's.
    EXPECT_LT(worst, 1e-6) << planar.runs[k].name;
    EXPECT_GT(peak, 50.0) << planar.runs[k].name;
    EXPECT_LT(out_of_plane, 1e-9) << planar.runs[k].name;
    RecordProperty(planar.runs[k].name + "_max_difference_N", test::sci(worst));
  }
}

// dual_arm_box.yaml as a user runs it: every run completes, the box follows its reference, and
// the recorded wrenches obey Newton's law for the box (its centre of mass at the object origin):
// Σ_i h_i = h_a = m (a − g), with a from central differences of the recorded world velocity
// R(quat_o) v_o. Late in the hold the box has nearly settled, so h_a is nearly the weight, but
// not to 1e-6: the 2.8e-4 N left is m a, which the check accounts for.
TEST(SpatialScenario, DualArmBoxRunsAndTheHandsCarryTheBox) {
  const Scenario sc = load_scenario(kScenarios + "dual_arm_box.yaml");
  ASSERT_TRUE(sc.is_spatial());
  EXPECT_EQ(sc.n_arms(), 2);
  const SpatialSimulationSetup setup = sc.spatial_simulation_setup();
  const double m = setup.plant.rigid_object.inertia.mass;
  ASSERT_EQ(setup.plant.rigid_object.inertia.com, Eigen::Vector3d::Zero());
  ASSERT_TRUE(setup.options.torque_limits);
  ASSERT_EQ(setup.options.control_period, 1e-3);
  for (const RunSpec& run : sc.runs) {
    if (run.controller.weight_feedforward) continue;  // the next test
    SimulationStats stats;
    const Recording rec = simulate(setup, run.controller, &stats);
    const RunSummary s = summarize(run.name, "", rec, stats);
    // Torque limits are on: every joint is watched; the box is light, none saturates (the
    // largest demand is 30 % of left_2's 87 N m).
    EXPECT_EQ(stats.torque_saturation.size(), 14u);
    EXPECT_TRUE(s.torque_limits_hit.empty()) << run.name;
    EXPECT_GT(s.peak_torque_ratio, 0.1) << run.name;
    ASSERT_TRUE(s.object_space_form);
    ASSERT_EQ(s.internal_wrenches.size(), 1u);
    EXPECT_EQ(s.internal_wrenches[0].name, "h_r");
    // The largest tracking error of the three schemes is 14 mm (the grasps' sag under the
    // 3 kg box during the lift); 2 cm bounds it.
    EXPECT_LT(s.tracking_max, 0.02) << run.name;
    const auto world_velocity = [&](std::size_t r) {
      const Eigen::Quaterniond q(
          rec.at(r, rec.column("quat_o_w")), rec.at(r, rec.column("quat_o_x")),
          rec.at(r, rec.column("quat_o_y")), rec.at(r, rec.column("quat_o_z")));
      const Eigen::Vector3d v(rec.at(r, rec.column("v_o_x")), rec.at(r, rec.column("v_o_y")),
                              rec.at(r, rec.column("v_o_z")));
      return Eigen::Vector3d(q.normalized().toRotationMatrix() * v);
    };
    const double dt = rec.at(1, 0) - rec.at(0, 0);
    double worst = 0.0;
    for (std::size_t r = 100; r + 1 < rec.rows(); r += 100) {
      const Eigen::Vector3d a = (world_velocity(r + 1) - world_velocity(r - 1)) / (2.0 * dt);
      const Eigen::Vector3d f = m * (a - setup.plant.gravity);
      for (int k = 0; k < 3; ++k) {
        const char* axis[3] = {"x", "y", "z"};
        const double h_a = rec.at(r, rec.column(std::string("h_a_f") + axis[k]));
        const double sum = rec.at(r, rec.column(std::string("h_left_f") + axis[k])) +
                           rec.at(r, rec.column(std::string("h_right_f") + axis[k]));
        EXPECT_NEAR(sum, h_a, 1e-12 * m * 9.81) << run.name << " row " << r;
        worst = std::max(worst, std::abs(h_a - f[k]) / (m * 9.81));
      }
    }
    EXPECT_LT(worst, 1e-4) << run.name;
    RecordProperty(run.name + "_newton_residual", test::sci(worst));
  }
}

// docs/model.md §7: dual_arm_box's box starts where its grasps carry it (object.start: static,
// the default). Checked from first principles on the recorded row at t = 0: the hands' forces
// (h_<arm>_f, at the arms' tips, where a wrist sensor reads them) balance the weight,
// Σ f_i + m g = 0, and their moments about the centre of mass balance, Σ (p_i − c) × f_i + m_i
// = 0, with p_i each tip from the forward kinematics of the recorded q. The relaxed start
// carries almost none of the weight. Catches a settle that is skipped, solved for the wrong sign
// of gravity, or balanced at the wrong point, and wrenches recorded at another point (the grasp
// frame's origin: 1e-2 N·m off), in another frame or with the other sign.
TEST(SpatialScenario, DualArmBoxStartsWhereItsGraspsCarryTheBox) {
  for (const bool relaxed : {false, true}) {
    // Grasp springs stiffer along some axes than others and the centre of mass off the middle:
    // with isotropic springs and a symmetric load, each grasp's offset p_G − p_i is parallel to
    // its force, and the moments at p_G and at p_i agree.
    std::vector<std::string> overrides = {
        "simulation.duration=0.001", "simulation.output_step=0.001",
        "object.grasp_stiffness=[5000, 4000, 3000, 100, 120, 140]", "object.com=[0.04, 0.01, 0.0]"};
    if (relaxed) overrides.push_back("object.start=relaxed");
    const Scenario sc = load_scenario(kScenarios + "dual_arm_box.yaml", overrides);
    const SpatialSimulationSetup setup = sc.spatial_simulation_setup();
    const Recording rec = simulate(setup, sc.runs[1].controller);
    const double m = setup.plant.rigid_object.inertia.mass;
    const auto at0 = [&](const std::string& c) { return rec.at(0, rec.column(c)); };
    const Eigen::Quaterniond quat(at0("quat_o_w"), at0("quat_o_x"), at0("quat_o_y"),
                                  at0("quat_o_z"));
    const Pose<Spatial> X_o{quat.normalized().toRotationMatrix(),
                            Eigen::Vector3d(at0("p_o_x"), at0("p_o_y"), at0("p_o_z"))};
    const Eigen::Vector3d c = X_o.act(setup.plant.rigid_object.inertia.com);
    Eigen::Vector3d force = m * setup.plant.gravity, moment = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < 2; ++i) {
      const std::string arm = i == 0 ? "left" : "right";
      Eigen::Vector3d f, n;
      for (int k = 0; k < 3; ++k) {
        f[k] = at0("h_" + arm + "_f" + std::string(1, "xyz"[k]));
        n[k] = at0("h_" + arm + "_m" + std::string(1, "xyz"[k]));
      }
      const ChainModel<Spatial>& chain = setup.plant.arms[i];
      Eigen::VectorXd q(chain.nq());
      for (int k = 0; k < chain.nq(); ++k) q[k] = at0("q_" + arm + "_" + std::to_string(k + 1));
      ChainData<Spatial> data(chain);
      forward_kinematics(chain, data, q);
      force += f;
      moment += (data.X_W_tip.p - c).cross(f) + n;
    }
    const double weight = m * 9.81;
    RecordProperty(relaxed ? "relaxed_residual_N" : "static_residual_N", test::sci(force.norm()));
    if (relaxed) {
      EXPECT_GT(force.norm(), 0.9 * weight);  // the grasps carry (nearly) nothing yet
    } else {
      EXPECT_LT(force.norm(), 1e-9 * weight) << force.transpose();
      EXPECT_LT(moment.norm(), 1e-9 * weight) << moment.transpose();
    }
  }
  // Grasps without stiffness cannot carry the box: refused at load, naming object.start.
  try {
    load_scenario(kScenarios + "dual_arm_box.yaml", {"object.grasp_stiffness=[0, 0, 0, 0, 0, 0]"});
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "object.start") << e.what();
    EXPECT_NE(e.message().find("no static start"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(
      load_scenario(kScenarios + "dual_arm_box.yaml",
                    {"object.grasp_stiffness=[0, 0, 0, 0, 0, 0]", "object.start=relaxed"}));
}

// docs/scenario.md "What is checked": impossible layouts are refused at load (two arms on one
// base; a grasp frame far outside the object), doubtful ones warned (bases closer than a quarter
// of the arms' reach; a joint starting outside its limits; a hand starting far from where the
// object is held). Catches each check missing, and the warnings firing on the shipped file.
TEST(SpatialScenario, LayoutsThatCannotBeAreRefusedAndDoubtfulOnesWarned) {
  const std::string box = kScenarios + "dual_arm_box.yaml";
  try {
    load_scenario(box, {"arms[1].base={xyz: [0.0, 0.0, 0.0]}"});
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "arms[1]") << e.what();
    EXPECT_NE(e.message().find("stands on the base of arm 'left'"), std::string::npos) << e.what();
  }
  try {
    load_scenario(kScenarios + "three_arms.yaml",
                  {"object.grasps[0]={xyz: [2.5, 0.0, 0.005], rpy: [3.141592653589793, 0, 0]}"});
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "object.grasps[0]") << e.what();
    EXPECT_NE(e.message().find("2.5 m from the object's centre of mass"), std::string::npos)
        << e.what();
  }
  const Scenario shipped = load_scenario(box);
  EXPECT_TRUE(scenario_warnings(shipped).empty());
  const auto warned = [](const Scenario& sc, const std::string& part) {
    for (const std::string& w : scenario_warnings(sc)) {
      if (w.find(part) != std::string::npos) return true;
    }
    return false;
  };
  Scenario close = shipped;
  close.spatial->plant.arms[1].base.p = Eigen::Vector3d(0.2, 0.0, 0.0);
  EXPECT_TRUE(warned(close, "the bases of arms 'left' and 'right' are 0.2 m apart"));
  Scenario limited = shipped;
  limited.spatial->plant.arms[0].joints[3].limits.upper = -2.8;  // q̄_4(0) ≈ −2.65 rad
  EXPECT_TRUE(warned(limited, "arm 'left' starts with joint 4 at"));
  const Scenario far = load_scenario(box, {"initial.right.q=[0.21, -0.33, -0.01, -2.65, 0.0, "
                                           "2.32, 0.0]"});
  EXPECT_TRUE(warned(far, "starts with a force of"));
}

// docs/model.md §8: every arm's internal wrench h_int,i = h_is − (1/N) Σ_j h_js and its squeeze,
// recorded for every form. three_arms: the rows of U⁻¹ (h_int of arm_b and arm_c are h_r1 and
// h_r2, arm_a's is −(h_r1 + h_r2), and Σ_i h_int,i = 0); at t = 0 each hand pulls its corner
// outward by 10 N (2 mm of the grasps' model error on 5,000 N/m), the worked example of §8, so
// every squeeze is 10 N times the cosine between the horizontal pull and the line to the corner
// 5 mm above the centre plane, 10 · 0.25/√(0.25² + 0.005²) = 9.998 N. dual_arm_box: h_int of
// the right arm is h_r and of the left −h_r. Catches arm 1's wrench left out or signed as the
// others, a mean over N − 1 arms, and a squeeze of the wrong sign or measured from the wrong
// point.
TEST(SpatialScenario, EveryArmsInternalWrenchAndSqueezeAreRecorded) {
  const Scenario sc = load_scenario(kScenarios + "three_arms.yaml");
  const Recording rec = simulate(sc.spatial_simulation_setup(), sc.runs[1].controller);
  const char* components[] = {"fx", "fy", "fz", "mx", "my", "mz"};
  double worst = 0.0;
  for (std::size_t r = 0; r < rec.rows(); r += 100) {
    for (const char* c : components) {
      const auto at = [&](const std::string& name) { return rec.at(r, rec.column(name + c)); };
      const double a = at("h_int_arm_a_"), b = at("h_int_arm_b_"), cc = at("h_int_arm_c_");
      worst = std::max(worst, std::abs(b - at("h_r1_")));
      worst = std::max(worst, std::abs(cc - at("h_r2_")));
      worst = std::max(worst, std::abs(a + at("h_r1_") + at("h_r2_")));
      worst = std::max(worst, std::abs(a + b + cc));
    }
  }
  EXPECT_LT(worst, 1e-12);
  const double expected = 10.0 * 0.25 / std::hypot(0.25, 0.005);
  for (const char* arm : {"arm_a", "arm_b", "arm_c"}) {
    EXPECT_NEAR(rec.at(0, rec.column(std::string("squeeze_") + arm)), expected, 1e-6) << arm;
  }
  const RunSummary s = summarize("joint_space", "", rec, {});
  ASSERT_EQ(s.squeeze.size(), 3u);
  EXPECT_EQ(s.squeeze[0].arm, "arm_a");
  EXPECT_NEAR(s.squeeze[0].initial, expected, 1e-6);
  const Scenario box = load_scenario(kScenarios + "dual_arm_box.yaml", {"simulation.duration=1"});
  const Recording two = simulate(box.spatial_simulation_setup(), box.runs[0].controller);
  double two_worst = 0.0;
  for (std::size_t r = 0; r < two.rows(); r += 50) {
    for (const char* c : components) {
      const double h_r = two.at(r, two.column(std::string("h_r_") + c));
      two_worst = std::max(two_worst,
                           std::abs(two.at(r, two.column(std::string("h_int_right_") + c)) - h_r));
      two_worst = std::max(two_worst,
                           std::abs(two.at(r, two.column(std::string("h_int_left_") + c)) + h_r));
    }
  }
  EXPECT_LT(two_worst, 1e-12);
}

// A spatial scenario whose URDF is missing or refused says so at the arm's urdf key, with the
// URDF's own message (the file, its element and line). Catches a loader that swallows the URDF
// error or reports it at another key.
TEST(SpatialScenario, MissingOrBadUrdfFilesAreNamedAtTheArmsUrdfKey) {
  const std::string box = kScenarios + "dual_arm_box.yaml";
  const std::string corpus = std::string(COOP_SOURCE_DIR) + "/tests/fuzz/urdf/";
  const auto refusal = [&](const std::vector<std::string>& overrides) {
    try {
      load_scenario(box, overrides);
    } catch (const ScenarioError& e) {
      return e;
    }
    ADD_FAILURE() << "expected a ScenarioError";
    return ScenarioError("", 0, 0, "", "");
  };
  const ScenarioError missing = refusal({"arms[0].urdf=missing.urdf"});
  EXPECT_EQ(missing.key(), "arms[0].urdf");
  EXPECT_NE(missing.message().find("missing.urdf: cannot open the URDF file: no such file"),
            std::string::npos)
      << missing.what();
  const ScenarioError misspelt =
      refusal({"arms[1].urdf=" + corpus + "misspelt_joint_origin.urdf", "arms[1].tip=tip"});
  EXPECT_EQ(misspelt.key(), "arms[1].urdf");
  EXPECT_NE(misspelt.message().find("misspelt_joint_origin.urdf: joint 'j2': line 21: <orign>"),
            std::string::npos)
      << misspelt.what();
}

// The largest change of the joints [rad] and of the internal wrench's components (world and
// object frame) [N, N m] between t = 8 s and t = 12 s of a run of dual_arm_box held for 12 s.
std::pair<double, double> drift_of_the_hold(const Recording& rec) {
  const std::size_t a = 8000, b = 12000;  // rows at 8 s and 12 s (1 ms output)
  EXPECT_EQ(rec.rows(), 12001u);
  EXPECT_DOUBLE_EQ(rec.at(a, 0), 8.0);
  double dq = 0.0, dh = 0.0;
  for (std::size_t c = 0; c < rec.columns.size(); ++c) {
    const std::string& n = rec.columns[c];
    const double d = std::abs(rec.at(b, c) - rec.at(a, c));
    if (n.rfind("q_", 0) == 0) dq = std::max(dq, d);
    if (n.rfind("h_r_", 0) == 0) dh = std::max(dh, d);
  }
  return {dq, dh};
}

// docs/model.md §6.1: every run of dual_arm_box holds the Pandas' self-motion. Held for 12 s,
// the joints move by at most 1e-3 rad and the internal wrench by at most 0.05 N between 8 and
// 12 s. Without the null-space term scheme 3's left shoulder drifted 0.12 → 0.76 rad and
// h_r_obj_fx 6.05 → 17.8 N over that time: the same check on scheme 3 with null_space_kp = 0
// fails, which shows the test can.
TEST(SpatialScenario, DualArmBoxEveryRunHoldsItsSelfMotion) {
  const Scenario sc = load_scenario(kScenarios + "dual_arm_box.yaml", {"simulation.duration=12"});
  const SpatialSimulationSetup setup = sc.spatial_simulation_setup();
  for (const RunSpec& run : sc.runs) {
    EXPECT_TRUE(run_warnings(sc, run).empty()) << run.name;
    const auto [dq, dh] = drift_of_the_hold(simulate(setup, run.controller));
    EXPECT_LE(dq, 1e-3) << run.name;
    EXPECT_LE(dh, 0.05) << run.name;
    RecordProperty(run.name + "_joint_drift_rad", test::sci(dq));
    RecordProperty(run.name + "_wrench_drift_N", test::sci(dh));
  }
  for (const RunSpec& run : sc.runs) {
    if (run.controller.type != ControllerType::kObjectSpaceTaskSpec) continue;
    ControllerParams without = run.controller;
    without.null_space_kp = 0.0;
    without.null_space_kd = 0.0;
    RunSpec bare{run.name, without, nullptr, {}};
    EXPECT_EQ(run_warnings(sc, bare).size(), 2u);  // both Pandas are redundant
    const auto [dq, dh] = drift_of_the_hold(simulate(setup, without));
    EXPECT_GT(dq, 0.1) << run.name;
    EXPECT_GT(dh, 1.0) << run.name;
    break;
  }
}

// Scheme 2's steady state in dual_arm_box (as shipped: 1 kHz, torque limits) after a hold of
// 12 s instead of 2: its internal wrench equals that of an independent static solve (Newton on
// the joint and box equilibrium, support/static_equilibrium.hpp) with the same controller.
TEST(SpatialScenario, DualArmBoxSchemeTwoSettlesOnTheStaticSolution) {
  const Scenario sc = load_scenario(kScenarios + "dual_arm_box.yaml", {"simulation.duration=15"});
  const SpatialSimulationSetup setup = sc.spatial_simulation_setup();
  const RunSpec* scheme2 = nullptr;
  for (const RunSpec& r : sc.runs) {
    if (r.controller.type == ControllerType::kJointSpace && !r.controller.weight_feedforward) {
      scheme2 = &r;
    }
  }
  ASSERT_NE(scheme2, nullptr);
  auto controller = make_configured_controller(setup.controller, scheme2->controller);
  SpatialSimulator sim(setup.plant, *controller, setup.options);
  sim.reset(0.0, initial_state(setup));
  ASSERT_EQ(sim.advance_to(15.0), StepStatus::kOk);
  const Eigen::VectorXd x_static =
      test::static_equilibrium(setup.plant, *controller, 15.0, sim.state());
  // h_r of both states, as the recording computes it (the hands' wrenches moved to the stick
  // tips, h_r = ½(h_2s − h_1s) for two arms).
  const auto h_r = [&](const Eigen::VectorXd& x) {
    SpatialSystemData d(setup.plant);
    plant_kinematics(setup.plant, d, x);
    Spatial::Motion h[2];
    for (int i = 0; i < 2; ++i) {
      const auto a = static_cast<std::size_t>(i);
      const Pose<Spatial> X_s = d.arms[a].X_W_tip * setup.plant.sticks[a];
      h[i] = shift_wrench<Spatial>(d.hand_wrenches[a], X_s.p - d.arms[a].X_W_tip.p);
    }
    return Spatial::Motion(0.5 * (h[1] - h[0]));
  };
  // The static solution itself, from first principles rather than plant_derivative()'s
  // residual: at rest each arm's torque balances gravity and its hand's wrench, τ_i − g_i(q) =
  // J_tip,iᵀ h_i (the environment's wrench on the tip is −h_i; no friction at rest), and the
  // hands carry the box, Σ_i f_i + m g = 0 (its centre of mass at the origin). Measured 2.4e-13
  // and 7.6e-13 of the torques, 4.9e-12 N of the 29.4 N weight; the solve stops at 1e-9 in its
  // accelerations, so 1e-10 bounds both. Catches a fault the static solve shares with the plant
  // (a sign of h, a frame of J), which it would balance.
  {
    const int n = setup.plant.nq();
    Eigen::VectorXd tau(n);
    ASSERT_EQ(controller->update(15.0, x_static.head(n), Eigen::VectorXd::Zero(n), tau),
              Status::kOk);
    SpatialSystemData d(setup.plant);
    plant_kinematics(setup.plant, d, x_static);
    Eigen::Vector3d force = setup.plant.rigid_object.inertia.mass * setup.plant.gravity;
    for (int i = 0; i < 2; ++i) {
      const auto a = static_cast<std::size_t>(i);
      const ChainModel<Spatial>& arm = setup.plant.arms[a];
      ChainData<Spatial> cd(arm);
      forward_kinematics(arm, cd, x_static.segment(7 * i, 7));
      const Eigen::MatrixXd J = compute_tip_jacobian(arm, cd);
      const Eigen::VectorXd g = compute_gravity(arm, cd, setup.plant.gravity);
      const Eigen::VectorXd lhs = tau.segment(7 * i, 7) - g;
      const Eigen::VectorXd rhs = J.transpose() * d.hand_wrenches[a];
      EXPECT_LT((lhs - rhs).norm(), 1e-10 * (1.0 + lhs.norm())) << "arm " << i;
      RecordProperty("arm" + std::to_string(i) + "_torque_balance_residual",
                     test::sci((lhs - rhs).norm() / (1.0 + lhs.norm())));
      EXPECT_GT(rhs.norm(), 1.0);  // the hands do carry the box
      force += d.hand_wrenches[a].head<3>();
    }
    EXPECT_LT(force.norm(), 1e-10 * setup.plant.rigid_object.inertia.mass * 9.81);
    RecordProperty("box_force_balance_residual_N", test::sci(force.norm()));
  }
  const Spatial::Motion settled = h_r(sim.state());
  const Spatial::Motion expected = h_r(x_static);
  const double relative = (settled - expected).norm() / expected.norm();
  EXPECT_GT(expected.norm(), 1.0);
  EXPECT_LT(relative, 1e-9);  // measured 1.0e-13; the issue asks 1e-6
  RecordProperty("h_r_relative_difference", test::sci(relative));
}

// The weight feed-forward (docs/model.md §6.2) lowers scheme 2's tracking error in
// dual_arm_box: measured 12.9 mm without it, 2.4 mm with it (the largest |p̄_o − p_o|).
TEST(SpatialScenario, DualArmBoxWeightFeedForwardLowersSchemeTwosTrackingError) {
  const Scenario sc = load_scenario(kScenarios + "dual_arm_box.yaml");
  const SpatialSimulationSetup setup = sc.spatial_simulation_setup();
  double without = 0.0;
  double with = 0.0;
  for (const RunSpec& run : sc.runs) {
    if (run.controller.type != ControllerType::kJointSpace) continue;
    const RunSummary s = summarize(run.name, "", simulate(setup, run.controller), {});
    (run.controller.weight_feedforward ? with : without) = s.tracking_max;
  }
  ASSERT_GT(without, 0.0);
  ASSERT_GT(with, 0.0);
  EXPECT_LT(with, 0.5 * without);
  RecordProperty("tracking_max_without_m", test::sci(without));
  RecordProperty("tracking_max_with_m", test::sci(with));
}

// three_arms.yaml: three UR5e arms 120° apart lift a triangular plate. Scheme 2 controls each arm
// on its own joints, and the system is invariant under a third of a turn about z (bases, grasps,
// task, model error), so each hand's wrench is the previous one's turned by 120°. The recording
// of N = 3 names two internal wrenches h_r1, h_r2 (docs/output.md).
TEST(SpatialScenario, ThreeArmsSchemeTwoIsSymmetricUnderAThirdOfATurn) {
  const Scenario sc = load_scenario(kScenarios + "three_arms.yaml");
  ASSERT_EQ(sc.n_arms(), 3);
  const SpatialSimulationSetup setup = sc.spatial_simulation_setup();
  const RunSpec* scheme2 = nullptr;
  for (const RunSpec& r : sc.runs) {
    if (r.controller.type == ControllerType::kJointSpace) scheme2 = &r;
  }
  ASSERT_NE(scheme2, nullptr);
  const Recording rec = simulate(setup, scheme2->controller);
  const RunSummary s = summarize(scheme2->name, "", rec, {});
  ASSERT_EQ(s.internal_wrenches.size(), 2u);
  EXPECT_EQ(s.internal_wrenches[0].name, "h_r1");
  EXPECT_EQ(s.internal_wrenches[1].name, "h_r2");
  const Eigen::Matrix3d R = Spatial::rotation_exp(Eigen::Vector3d(0.0, 0.0, 2.0 * kPi / 3.0));
  const auto hand = [&](std::size_t r, const std::string& arm, const char* kind) {
    Eigen::Vector3d v;
    for (int k = 0; k < 3; ++k) {
      v[k] = rec.at(r, rec.column("h_" + arm + "_" + kind + std::string(1, "xyz"[k])));
    }
    return v;
  };
  double worst = 0.0;
  double scale = 0.0;
  for (std::size_t r = 0; r < rec.rows(); r += 50) {
    for (const char* kind : {"f", "m"}) {
      const Eigen::Vector3d a = hand(r, "arm_a", kind);
      worst = std::max(worst, (R * a - hand(r, "arm_b", kind)).cwiseAbs().maxCoeff());
      worst = std::max(worst, (R * R * a - hand(r, "arm_c", kind)).cwiseAbs().maxCoeff());
      scale = std::max(scale, a.cwiseAbs().maxCoeff());
    }
  }
  // Measured 2.6e-8 N against 10 N of grasp tension (the integrator's error, tolerance 1e-8);
  // writing the file's coordinates with 6 decimals instead of full precision broke the
  // symmetry by 2.5e-4 N.
  EXPECT_GT(scale, 5.0);
  EXPECT_LT(worst, 1e-6);
  RecordProperty("symmetry_residual_N", test::sci(worst));
}

// `initial` in a spatial scenario: the given joints, the others on q̄(0) (the seeds' inverse
// kinematics), and simulate() starts there.
TEST(SpatialScenario, InitialStateOverridesOneArmAndKeepsTheReferenceForTheOther) {
  const std::string path = kScenarios + "dual_arm_box.yaml";
  const Scenario plain = load_scenario(path);
  const Scenario sc =
      parse_scenario(read_text(path) + "initial:\n  right: {dq: [0.1, 0, 0, 0, 0, 0, 0]}\n", path);
  const SpatialSimulationSetup a = plain.spatial_simulation_setup();
  const SpatialSimulationSetup b = sc.spatial_simulation_setup();
  const Eigen::VectorXd xa = initial_state(a);
  const Eigen::VectorXd xb = initial_state(b);
  const int nq = a.plant.nq();
  EXPECT_EQ(xb.head(nq), xa.head(nq));
  EXPECT_EQ(xb[nq + 7], 0.1);
  EXPECT_EQ(xb.segment(nq, 7), Eigen::VectorXd::Zero(7));
  // the box at rest where its grasps carry it: the springs' balance, whatever the joint rates
  EXPECT_EQ(xb.tail(13), xa.tail(13));
}

// arms[i].model.mass_scale on URDF arms: every body of that arm in the controllers' model, and
// nothing in the plant; a URDF arm's model takes no links.
TEST(SpatialScenario, ArmModelMassScaleScalesTheControllersArmOnly) {
  const std::string path = kScenarios + "dual_arm_box.yaml";
  const Scenario nominal = load_scenario(path);
  const Scenario sc = load_scenario(path, {"arms[1].model.mass_scale=0.9"});
  const SpatialScenario& sp = *sc.spatial;
  const SpatialScenario& as_given = *nominal.spatial;
  for (std::size_t i = 0; i < 2; ++i) {
    for (std::size_t k = 0; k < sp.plant.arms[i].bodies.size(); ++k) {
      const Inertia<Spatial>& plant = sp.plant.arms[i].bodies[k];
      const Inertia<Spatial>& model = sp.model.arms[i].bodies[k];
      EXPECT_EQ(plant.mass, as_given.plant.arms[i].bodies[k].mass);
      EXPECT_EQ(plant.I_c, as_given.plant.arms[i].bodies[k].I_c);
      EXPECT_EQ(model.com, plant.com);
      EXPECT_EQ(model.mass, i == 1 ? 0.9 * plant.mass : plant.mass);
      EXPECT_EQ(model.I_c, i == 1 ? Eigen::Matrix3d(0.9 * plant.I_c) : plant.I_c);
    }
  }
  EXPECT_EQ(sc.spatial_controller_setup().model.arms[1].bodies[2].mass,
            0.9 * sp.plant.arms[1].bodies[2].mass);
  expect_error(box_error([](std::string t) {
                 return replaced(t, "    tip: panda_link8\n",
                                 "    tip: panda_link8\n    model: {links: [{mass: 1}]}\n");
               }),
               "arms[0].model.links", "a urdf arm's model takes mass_scale");
}

TEST(SpatialScenarioReject, OneArmOrMoreThanEight) {
  expect_error(box_error([](std::string t) {
                 const std::size_t a = t.find("  - name: right");
                 const std::size_t b = t.find("object:");
                 return t.erase(a, b - a);
               }),
               "arms", "expected 2 to 8 arms, got 1");
}

TEST(SpatialScenarioReject, GraspsThatDoNotMatchTheArms) {
  expect_error(box_error([](std::string t) {
                 return replaced(t,
                                 "    - {xyz: [0.1, 0.0, 0.05], rpy: [3.141592653589793, 0.0, "
                                 "3.141592653589793]}\n",
                                 "");
               }),
               "object.grasps", "expected 2 grasp frames");
}

TEST(SpatialScenarioReject, MassNotPositive) {
  expect_error(box_error([](std::string t) { return replaced(t, "mass: 3.0", "mass: 0"); }),
               "object.mass", "expected a number > 0");
}

TEST(SpatialScenarioReject, NonPhysicalInertia) {
  // Principal moments 0.0125, 0.025, 0.0500: J_z > J_x + J_y.
  expect_error(box_error([](std::string t) {
                 return replaced(t, "[0.0125, 0.025, 0.0325,", "[0.0125, 0.025, 0.05,");
               }),
               "object.inertia", "triangle");
}

TEST(SpatialScenarioReject, GainsOfTheWrongSizeStateTheExpectedSize) {
  expect_error(box_error([](std::string t) {
                 return replaced(t,
                                 "kp: &kp_o [3000, 3000, 3000, 150, 150, 150, 800, 800, 800, "
                                 "40, 40, 40]",
                                 "kp: &kp_o [3000, 3000, 3000]");
               }),
               "runs.object_space.kp", "expected 12 values (6 per arm)");
  expect_error(box_error([](std::string t) {
                 return replaced(t,
                                 "kp: &kp_j [400, 400, 400, 400, 150, 100, 40, 400, 400, 400, "
                                 "400, 150, 100, 40]",
                                 "kp: &kp_j [400, 400, 400, 400, 150, 100, 40]");
               }),
               "runs.joint_space.kp", "expected 14 values (one per joint)");
}

TEST(SpatialScenarioReject, UnreachableWaypointNamesArmTimePoseAndReach) {
  const ScenarioError e = box_error([](std::string t) {
    return replaced(t, "{xyz: [0.5, 0.0, 0.6], rpy", "{xyz: [0.5, 0.0, 1.6], rpy");
  });
  expect_error(e, "task", "arm 'left' cannot reach its hand's reference at t = ");
  // The reach is the one `coop inspect` prints (chain_reach(), from joint 1): one figure.
  // Mutation caught: a reach summed from the base (0.333 m more for the Panda).
  UrdfOptions options;
  options.tip = "panda_link8";
  const double reach =
      chain_reach(load_urdf(std::string(COOP_SOURCE_DIR) + "/robots/panda.urdf", options));
  // 1.6 m up is within the Panda's reach from joint 1, but not with the hand turned down: the
  // message says so rather than blaming the distance
  EXPECT_NE(e.message().find(fmt::format("m from the arm's joint 1, within its reach {:.4g} m "
                                         "(coop inspect)",
                                         reach)),
            std::string::npos)
      << e.message();
  EXPECT_NE(e.message().find("xyz = ["), std::string::npos) << e.message();
}

// A link the URDF does not have is reported at `tip:`, or at the --set that wrote it; a
// non-physical rotational inertia of the controllers' model at `object.model.inertia` (the
// plant's: NonPhysicalInertia). Mutations caught: the error located at `urdf:` or at `object`.
TEST(SpatialScenarioReject, ABadTipOrInertiaIsReportedAtItsKey) {
  expect_error(box_error([](std::string t) {
                 return replaced(t, "    tip: panda_link8\n", "    tip: panda_link9\n");
               }),
               "arms[0].tip", "link 'panda_link9': no such link (tip)");
  try {
    load_scenario(kScenarios + "dual_arm_box.yaml", {"arms[1].tip=panda_link9"});
    ADD_FAILURE() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), "--set") << e.what();
    EXPECT_EQ(e.key(), "arms[1].tip") << e.what();
    EXPECT_NE(e.message().find("no such link (tip)"), std::string::npos) << e.what();
  }
  expect_error(box_error([](std::string t) {
                 return replaced(t, "  model:                                            # what",
                                 "  model:\n    inertia: [0.01, 0.02, 0.03, 0.0, 0.0, 0.1]\n"
                                 "  # what");
               }),
               "object.model.inertia", "positive definite");
}

TEST(SpatialScenarioReject, LinksInASpatialScenario) {
  expect_error(box_error([](std::string t) {
                 return replaced(t,
                                 "    urdf: ../robots/panda.urdf\n    tip: panda_link8\n    seed",
                                 "    links: []\n    seed");
               }),
               "arms[0].links", "a spatial arm comes from a URDF file");
}

TEST(SpatialScenarioReject, AnArmNameThatReadsAsAnInternalWrench) {
  expect_error(box_error([](std::string t) { return replaced(t, "name: right", "name: r1"); }),
               "arms[1]", "arm name 'r1' would give columns h_r1_");
}

}  // namespace
}  // namespace coop
