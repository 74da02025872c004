// The internal wrench in the object frame (columns h_r_obj_*): tension is positive along the
// object's axis however the object is tilted (docs/output.md).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "coop/io/scenario.hpp"
#include "coop/sim/simulator.hpp"

namespace coop {
namespace {

const std::string kPaper = std::string(COOP_SOURCE_DIR) + "/scenarios/paper.yaml";

Recording run_joint_space(const std::vector<std::string>& overrides) {
  const Scenario sc = load_scenario(kPaper, overrides);
  SimulationSetup setup;
  setup.plant = sc.plant;
  setup.controller = sc.controller_setup();
  setup.options = sc.simulation;
  return simulate(setup, sc.runs[1].controller);
}

TEST(ObjectFrameWrench, TiltedObjectStillStartsAtOneHundredNewtonsOfCompression) {
  // The object held at φ̄_a = 0.4 rad: 1 mm of modelling error compresses it along its own axis.
  const double tilt = 0.4;
  const Recording rec =
      run_joint_space({"task.absolute_orientation=0.4", "simulation.duration=0.01"});
  const std::size_t fx = rec.column("h_r_fx");
  const std::size_t ox = rec.column("h_r_obj_fx");
  // World frame: the compression along (cos 0.4, sin 0.4).
  EXPECT_NEAR(rec.at(0, fx), -100.0 * std::cos(tilt), 1e-6);
  EXPECT_NEAR(rec.at(0, fx + 1), -100.0 * std::sin(tilt), 1e-6);
  // Object frame: pure compression along the axis.
  EXPECT_NEAR(rec.at(0, ox), -100.0, 1e-6);
  EXPECT_NEAR(rec.at(0, ox + 1), 0.0, 1e-6);
  EXPECT_EQ(rec.at(0, ox + 2), rec.at(0, fx + 2));
}

TEST(ObjectFrameWrench, IsTheWorldWrenchRotatedByTheObjectAngle) {
  // Over the paper's joint-space run: (h_r_obj_fx, h_r_obj_fy) = R(φ_o)ᵀ (h_r_fx, h_r_fy) with
  // φ_o = ½(φ_1 + φ_2 − π), φ_i = Σ_k q_ik, from the recorded joints (docs/model.md §3).
  const Recording rec = run_joint_space({"simulation.duration=2.0"});
  const std::size_t q = rec.column("q_arm1_1");
  const std::size_t fx = rec.column("h_r_fx");
  const std::size_t ox = rec.column("h_r_obj_fx");
  double largest_angle = 0.0;
  for (std::size_t r = 0; r < rec.rows(); ++r) {
    const double phi_1 = rec.at(r, q) + rec.at(r, q + 1) + rec.at(r, q + 2);
    const double phi_2 = rec.at(r, q + 3) + rec.at(r, q + 4) + rec.at(r, q + 5);
    const double phi_o = 0.5 * (phi_1 + phi_2 - M_PI);
    largest_angle = std::max(largest_angle, std::abs(phi_o));
    const double c = std::cos(phi_o);
    const double s = std::sin(phi_o);
    const double f_x = rec.at(r, fx);
    const double f_y = rec.at(r, fx + 1);
    EXPECT_NEAR(rec.at(r, ox), c * f_x + s * f_y, 1e-9) << r;
    EXPECT_NEAR(rec.at(r, ox + 1), -s * f_x + c * f_y, 1e-9) << r;
  }
  // The object does turn during the motion, so the rotation is exercised.
  EXPECT_GT(largest_angle, 1e-5);
}

// In space the object-frame columns are Rᵀ of the world-frame ones, R the object's recorded
// orientation: dual_arm_box turns the box 30° about y, so R and Rᵀ differ by 60° by the end of
// the motion. Checked at every 100th row on h_r and h_a, forces and moments, from the quaternion
// columns. Catches R for Rᵀ in the recorder (the audit's mutation moved dual_arm_box's README
// numbers from 2.81/−3.07/3.49 to 1.08/−5.54/0.90 N and passed every test), and a frame left
// out for the moments.
TEST(ObjectFrameWrench, SpatialColumnsAreTheWorldWrenchInTheObjectFrame) {
  const Scenario sc = load_scenario(std::string(COOP_SOURCE_DIR) + "/scenarios/dual_arm_box.yaml");
  const Recording rec = simulate(sc.spatial_simulation_setup(), sc.runs[0].controller);
  const auto vec = [&](std::size_t r, const std::string& prefix, const char* kind) {
    Eigen::Vector3d v;
    for (int k = 0; k < 3; ++k) {
      v[k] = rec.at(r, rec.column(prefix + kind + std::string(1, "xyz"[k])));
    }
    return v;
  };
  double worst = 0.0, turned = 0.0;
  for (std::size_t r = 0; r < rec.rows(); r += 100) {
    const Eigen::Quaterniond q(rec.at(r, rec.column("quat_o_w")), rec.at(r, rec.column("quat_o_x")),
                               rec.at(r, rec.column("quat_o_y")),
                               rec.at(r, rec.column("quat_o_z")));
    const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
    turned = std::max(turned, Eigen::AngleAxisd(R).angle());
    for (const std::string h : {"h_r_", "h_a_"}) {
      for (const char* kind : {"f", "m"}) {
        const Eigen::Vector3d world = vec(r, h, kind);
        const Eigen::Vector3d object = vec(r, h.substr(0, h.size() - 1) + "_obj_", kind);
        worst = std::max(worst, (object - R.transpose() * world).norm() / (1.0 + world.norm()));
      }
    }
  }
  EXPECT_GT(turned, 0.5);  // the box did turn by 30°
  EXPECT_LT(worst, 1e-9);
}

}  // namespace
}  // namespace coop
