// A controller of one's own in simulate() (docs/own-controller.md): an instance closes the loop
// as the built-in schemes do, and a controller that senses the wrist wrenches reads exactly what
// the recording's h_<arm>_… columns hold, the wrenches that carry the object.

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/io/scenario.hpp"
#include "coop/planning/object_task.hpp"
#include "coop/sim/simulator.hpp"

namespace coop {
namespace {

std::string scenario_path(const std::string& name) {
  return std::string(COOP_SOURCE_DIR) + "/scenarios/" + name;
}

const RunSpec& run_named(const Scenario& sc, const std::string& name) {
  for (const RunSpec& r : sc.runs) {
    if (r.name == name) return r;
  }
  throw std::invalid_argument("no run " + name);
}

// A built-in scheme behind a controller of one's own that senses the wrist wrenches: it keeps
// every (t, h_1 … h_N) it was given and passes the scheme's torques through.
template <class S>
class Sensing final : public ControllerTpl<S> {
 public:
  struct Sample {
    double t;
    std::vector<typename S::Motion> h;
  };

  void configure(const ControllerSetupTpl<S>& setup, const ControllerParams& params) override {
    scheme_ = make_configured_controller(setup, params);
  }
  bool senses_wrenches() const noexcept override { return true; }
  void sense(const std::vector<typename S::Motion>& hand_wrenches) noexcept override {
    pending_ = hand_wrenches;
  }
  Status update(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                const Eigen::Ref<const Eigen::VectorXd>& dq,
                Eigen::Ref<Eigen::VectorXd> tau) noexcept override {
    samples.push_back({t, pending_});
    return scheme_->update(t, q, dq, tau);
  }
  ControllerType type() const override { return scheme_->type(); }
  const StackedJointVector* last_joint_reference() const noexcept override {
    return scheme_->last_joint_reference();
  }

  std::vector<Sample> samples;

 private:
  std::unique_ptr<ControllerTpl<S>> scheme_;
  std::vector<typename S::Motion> pending_;
};

template <class S>
void expect_same_recording(const Recording& a, const Recording& b, const std::string& what) {
  ASSERT_EQ(a.columns, b.columns) << what;
  ASSERT_EQ(a.values.size(), b.values.size()) << what;
  for (std::size_t i = 0; i < a.values.size(); ++i) {
    ASSERT_EQ(a.values[i], b.values[i])
        << what << ": value " << i << " (row " << i / a.columns.size() << ", column "
        << a.columns[i % a.columns.size()] << ")";
  }
}

template <class S>
void expect_sensed_columns(const Recording& rec, const Sensing<S>& law,
                           const std::vector<std::string>& arms, const std::string& what) {
  // At each output instant t_k some update saw the state of row k: the zero-order hold's
  // sample at t_k (the only update there), or with continuous control the torque simulate()
  // records (the integrator's evaluations at t_k see other states: stages, Jacobian columns).
  const std::vector<std::string> axes =
      S::kDim == 6 ? std::vector<std::string>{"fx", "fy", "fz", "mx", "my", "mz"}
                   : std::vector<std::string>{"fx", "fy", "m"};
  const auto row_matches = [&](const typename Sensing<S>::Sample& sample, std::size_t row) {
    for (std::size_t a = 0; a < arms.size(); ++a) {
      for (int c = 0; c < S::kDim; ++c) {
        const std::string column = "h_" + arms[a] + "_" + axes[static_cast<std::size_t>(c)];
        if (sample.h[a][c] != rec.at(row, rec.column(column))) return false;
      }
    }
    return true;
  };
  // the updates by time (a rejected step goes back in time: the calls are not in order)
  std::multimap<double, const typename Sensing<S>::Sample*> by_time;
  for (const auto& sample : law.samples) by_time.emplace(sample.t, &sample);
  const std::size_t t_col = rec.column("t");
  for (std::size_t row = 0; row < rec.rows(); ++row) {
    const double t = rec.at(row, t_col);
    bool matched = false;
    int updates_at_t = 0;
    const auto [first, last] = by_time.equal_range(t);
    for (auto it = first; it != last; ++it) {
      ++updates_at_t;
      matched = matched || row_matches(*it->second, row);
    }
    ASSERT_GT(updates_at_t, 0) << what << ": no update at t = " << t;
    ASSERT_TRUE(matched) << what << ": no update at t = " << t << " sensed the wrenches of row "
                         << row << " (" << updates_at_t << " updates there)";
  }
}

// Mutation caught: simulate(setup, controller&) that builds its own controller or records
// with another one; a sensing path that disturbs the integration (the kinematics cache).
TEST(OwnController, AnInstanceRecordsWhatItsParametersRecord) {
  {
    const Scenario sc =
        load_scenario(scenario_path("dual_arm_box.yaml"), {"simulation.duration=0.05"});
    const SpatialSimulationSetup setup = sc.spatial_simulation_setup();
    for (const char* name : {"object_space", "joint_space", "object_space_task_spec_ff"}) {
      const RunSpec& run = run_named(sc, name);
      Sensing<Spatial> own;
      own.configure(setup.controller, run.controller);
      SimulationStats own_stats, stats;
      const Recording mine = simulate(setup, own, &own_stats);
      const Recording theirs = simulate(setup, run.controller, &stats);
      expect_same_recording<Spatial>(mine, theirs, name);
      EXPECT_EQ(own_stats.steps, stats.steps) << name;
      EXPECT_FALSE(own.samples.empty());
    }
  }
  {
    const Scenario sc =
        load_scenario(scenario_path("redundant_planar.yaml"), {"simulation.duration=0.2"});
    const SimulationSetup setup = sc.simulation_setup();
    const RunSpec& run = sc.runs.front();
    Sensing<Planar> own;
    own.configure(setup.controller, run.controller);
    expect_same_recording<Planar>(simulate(setup, own), simulate(setup, run.controller), run.name);
  }
}

// Mutations caught: wrenches given at the grasp frame's origin instead of the tip, in the hand
// or body frame, with the other sign, for the wrong arm, or at a state other than the update's.
TEST(OwnController, SensedWrenchesAreTheRecordedWristWrenches) {
  {
    // rigid body, zero-order hold at 1 kHz, output every 1 ms
    const Scenario sc =
        load_scenario(scenario_path("dual_arm_box.yaml"), {"simulation.duration=0.1"});
    const SpatialSimulationSetup setup = sc.spatial_simulation_setup();
    Sensing<Spatial> own;
    own.configure(setup.controller, run_named(sc, "object_space").controller);
    expect_sensed_columns(simulate(setup, own), own, {"left", "right"}, "dual_arm_box");
  }
  {
    // three arms, a rigid plate, continuous control
    const Scenario sc = load_scenario(scenario_path("three_arms.yaml"),
                                      {"simulation.duration=0.02", "simulation.control_period=0"});
    const SpatialSimulationSetup setup = sc.spatial_simulation_setup();
    Sensing<Spatial> own;
    own.configure(setup.controller, sc.runs.front().controller);
    std::vector<std::string> arms;
    for (const ChainModel<Spatial>& arm : setup.plant.arms) arms.push_back(arm.name);
    expect_sensed_columns(simulate(setup, own), own, arms, "three_arms");
  }
  {
    // planar elastic object, continuous control
    const Scenario sc =
        load_scenario(scenario_path("redundant_planar.yaml"), {"simulation.duration=0.05"});
    const SimulationSetup setup = sc.simulation_setup();
    Sensing<Planar> own;
    own.configure(setup.controller, sc.runs.front().controller);
    std::vector<std::string> arms;
    for (const ChainModel<Planar>& arm : setup.plant.arms) arms.push_back(arm.name);
    expect_sensed_columns(simulate(setup, own), own, arms, "redundant_planar");
  }
}

// Schemes 2 and 3 record their joint reference q̄(t) as qbar_<arm>_<k>, scheme 1 (which has
// none) does not. Checked independently: each arm's tip at q_ref (forward kinematics of the
// controllers' model) is the hand's reference at t from the object task, X_s(t) · stick⁻¹.
// Mutations caught: q̄ of another instant (a sample behind), of another arm, or q for q̄.
TEST(OwnController, SchemesTwoAndThreeRecordTheirJointReference) {
  const Scenario sc =
      load_scenario(scenario_path("dual_arm_box.yaml"), {"simulation.duration=0.5"});
  const SpatialSimulationSetup setup = sc.spatial_simulation_setup();
  const SpatialSystemModel& model = setup.controller.model;
  for (const char* name : {"joint_space", "object_space_task_spec", "object_space"}) {
    const Recording rec = simulate(setup, run_named(sc, name).controller);
    const bool has =
        std::find(rec.columns.begin(), rec.columns.end(), "qbar_left_1") != rec.columns.end();
    if (std::string(name) == "object_space") {
      EXPECT_FALSE(has) << "scheme 1 has no joint reference";
      continue;
    }
    ASSERT_TRUE(has) << name;
    std::vector<Pose<Spatial>> X_s(2);
    std::vector<Spatial::Motion> V_s(2);
    double worst = 0.0, moved = 0.0;
    for (std::size_t row = 0; row < rec.rows(); row += 50) {
      const double t = rec.at(row, rec.column("t"));
      stick_tip_references<Spatial>(*setup.controller.task, t, X_s, V_s);
      for (std::size_t a = 0; a < 2; ++a) {
        const ChainModel<Spatial>& arm = model.arms[a];
        Eigen::VectorXd q_ref(arm.nq()), q(arm.nq());
        for (int k = 0; k < arm.nq(); ++k) {
          const std::string j = arm.name + "_" + std::to_string(k + 1);
          q_ref[k] = rec.at(row, rec.column("qbar_" + j));
          q[k] = rec.at(row, rec.column("q_" + j));
        }
        ChainData<Spatial> d(arm);
        forward_kinematics(arm, d, q_ref);
        const Pose<Spatial> hand = X_s[a] * model.sticks[a].inverse();
        worst = std::max({worst, (d.X_W_tip.p - hand.p).norm(), (d.X_W_tip.R - hand.R).norm()});
        moved = std::max(moved, (q_ref - q).lpNorm<Eigen::Infinity>());
      }
    }
    // the inversion's tolerance is 1e-12 (mixed m and rad); measured below 1e-11
    EXPECT_LT(worst, 1e-9) << name;
    EXPECT_GT(moved, 1e-6) << name << ": q_ref is not q";
  }
}

}  // namespace
}  // namespace coop
