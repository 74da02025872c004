// scenarios/dual_arm_box.yaml: the closed-loop right-hand side per scheme (controller update +
// plant_derivative of two Pandas and the rigid box, continuous control) at the states of a
// recorded run, in time order (the inverse kinematics of schemes 2 and 3 warm-starts from the
// previous instant as in a simulation); the same with each Panda's forward dynamics by Orocos
// KDL (ChainFdSolver_RNE) in place of coop's ABA, for the ratio; and one whole 5 s run per
// scheme as shipped (1 kHz zero-order hold, Radau at tolerance 1e-8).

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <kdl/chainfdsolver_recursive_newton_euler.hpp>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "coop/control/controller.hpp"
#include "coop/io/scenario.hpp"
#include "coop/sim/plant.hpp"
#include "external/urdf_to_kdl.hpp"
#include "fixture.hpp"

namespace coop::bench {
namespace {

const Scenario& box_scenario() {
  static const Scenario sc =
      load_scenario(std::string(COOP_SOURCE_DIR) + "/scenarios/dual_arm_box.yaml");
  return sc;
}

// The states (t, x) of run 0 (object_space) recorded every 5 ms with continuous control.
struct BoxStates {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> x;
  BoxStates() {
    SpatialSimulationSetup setup = box_scenario().spatial_simulation_setup();
    setup.options.control_period = 0.0;
    setup.options.output_step = 0.005;
    const Recording rec = simulate(setup, box_scenario().runs[0].controller);
    const int n = setup.plant.state_size();
    const int nq = setup.plant.nq();
    for (std::size_t r = 0; r < rec.rows(); ++r) {
      // Recorded: t, q, dq, τ, then p_o and the quaternion, then the body twist.
      Eigen::VectorXd state(n);
      for (int k = 0; k < 2 * nq; ++k) state[k] = rec.at(r, 1 + static_cast<std::size_t>(k));
      const std::size_t o = 1 + 3 * static_cast<std::size_t>(nq);
      for (int k = 0; k < 13; ++k) state[2 * nq + k] = rec.at(r, o + static_cast<std::size_t>(k));
      t.push_back(rec.at(r, 0));
      x.push_back(state);
    }
  }
};

const BoxStates& box_states() {
  static const BoxStates s;
  return s;
}

void box_closed_loop_rhs(benchmark::State& st) {
  const Scenario& sc = box_scenario();
  const RunSpec& run = sc.runs[static_cast<std::size_t>(st.range(0))];
  const SpatialControllerSetup setup = sc.spatial_controller_setup();
  const std::unique_ptr<SpatialController> c = make_configured_controller(setup, run.controller);
  const SpatialSystemModel& plant = sc.spatial->plant;
  SpatialSystemData data(plant);
  const BoxStates& s = box_states();
  const int nq = plant.nq();
  Eigen::VectorXd tau(nq), dx(plant.state_size());
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ % s.t.size();
    const Eigen::VectorXd& x = s.x[j];
    c->update(s.t[j], x.head(nq), x.segment(nq, nq), tau);
    plant_derivative(plant, data, x, tau, dx);
    benchmark::DoNotOptimize(dx.data());
    benchmark::ClobberMemory();
  }
  st.SetLabel(run.name);
}

// plant_derivative() with each arm's forward dynamics by KDL's ChainFdSolver_RNE in place of
// coop's ABA (docs/model.md §2: M q̈ + c + g = τ − τ_f − J_tipᵀ h). The kinematics, the grasp
// wrenches h and the box are coop's (plant_kinematics()), so the two derivatives differ only
// in who solves the arms' dynamics. Buffers are allocated once, as coop's SystemData.
class KdlPlant {
 public:
  explicit KdlPlant(const SpatialSystemModel& plant) {
    for (const ChainModel<Spatial>& arm : plant.arms) {
      const KDL::Chain& chain = chains_.emplace_back(external::make_kdl_chain(arm));
      solvers_.emplace_back(chain, external::to_kdl(plant.gravity));
      const auto n = static_cast<unsigned>(arm.nq());
      q_.emplace_back(n);
      dq_.emplace_back(n);
      tau_.emplace_back(n);
      ddq_.emplace_back(n);
      f_ext_.emplace_back(chain.getNrOfSegments(), KDL::Wrench::Zero());
    }
  }

  void derivative(const SpatialSystemModel& model, SpatialSystemData& data,
                  const Eigen::VectorXd& x, const Eigen::VectorXd& tau, Eigen::VectorXd& dx) {
    const int nq = model.nq();
    plant_kinematics(model, data, x);
    for (std::size_t i = 0; i < model.arms.size(); ++i) {
      const ChainModel<Spatial>& arm = model.arms[i];
      const int offset = model.q_offsets[i];
      const int n = arm.nq();
      q_[i].data = x.segment(offset, n);
      dq_[i].data = x.segment(nq + offset, n);
      tau_[i].data = tau.segment(offset, n) - joint_friction(arm, dq_[i].data);
      // The environment's wrench on the tip, −h, as KDL's f_ext of the tip segment: in the
      // tip frame, reference point at its origin.
      const Spatial::Motion F = -data.hand_wrenches[i];
      const KDL::Rotation R = external::to_kdl(data.arms[i].X_W_tip.R);
      f_ext_[i].back() = R.Inverse(KDL::Wrench(external::to_kdl(Eigen::Vector3d(F.head<3>())),
                                               external::to_kdl(Eigen::Vector3d(F.tail<3>()))));
      if (solvers_[i].CartToJnt(q_[i], dq_[i], tau_[i], f_ext_[i], ddq_[i]) < 0) {
        throw std::runtime_error("bench_spatial_scenario: KDL's ChainFdSolver_RNE failed");
      }
      dx.segment(offset, n) = dq_[i].data;
      dx.segment(nq + offset, n) = ddq_[i].data;
    }
    if (model.object.type == ObjectType::kRigid) {
      const int o = model.object_state_offset();
      pose_coordinates_rate<Spatial>(x.segment(o, kPoseCoordinates<Spatial>), data.X_WO.R, data.V_O,
                                     dx.segment(o, kPoseCoordinates<Spatial>));
      dx.segment<Spatial::kDim>(o + kPoseCoordinates<Spatial>) =
          rigid_body_acceleration(model.rigid_object, data.V_O, data.F_O);
    }
  }

 private:
  std::deque<KDL::Chain> chains_;  // the solvers keep references: no reallocation
  std::deque<KDL::ChainFdSolver_RNE> solvers_;
  std::vector<KDL::JntArray> q_, dq_, tau_, ddq_;
  std::vector<KDL::Wrenches> f_ext_;
};

// The closed loop on KDL dynamics. Before timing, both derivatives are compared at every
// recorded state: they must agree to 1e-9 relative (the chain cross-checks agree to ~1e-12).
void box_closed_loop_rhs_kdl(benchmark::State& st) {
  const Scenario& sc = box_scenario();
  const RunSpec& run = sc.runs[static_cast<std::size_t>(st.range(0))];
  const SpatialControllerSetup setup = sc.spatial_controller_setup();
  const SpatialSystemModel& plant = sc.spatial->plant;
  SpatialSystemData data(plant);
  KdlPlant kdl(plant);
  const BoxStates& s = box_states();
  const int nq = plant.nq();
  Eigen::VectorXd tau(nq), dx(plant.state_size()), dx_coop(plant.state_size());
  {
    const std::unique_ptr<SpatialController> c = make_configured_controller(setup, run.controller);
    double worst = 0.0;
    for (std::size_t j = 0; j < s.t.size(); ++j) {
      c->update(s.t[j], s.x[j].head(nq), s.x[j].segment(nq, nq), tau);
      plant_derivative(plant, data, s.x[j], tau, dx_coop);
      kdl.derivative(plant, data, s.x[j], tau, dx);
      worst = std::max(worst, (dx - dx_coop).lpNorm<Eigen::Infinity>() /
                                  std::max(1.0, dx_coop.lpNorm<Eigen::Infinity>()));
    }
    if (!(worst <= 1e-9)) {
      throw std::runtime_error(fmt::format(
          "bench_spatial_scenario: KDL's and coop's closed loops differ by {:g}", worst));
    }
    st.counters["max_rel_diff"] = worst;
  }
  const std::unique_ptr<SpatialController> c = make_configured_controller(setup, run.controller);
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ % s.t.size();
    const Eigen::VectorXd& x = s.x[j];
    c->update(s.t[j], x.head(nq), x.segment(nq, nq), tau);
    kdl.derivative(plant, data, x, tau, dx);
    benchmark::DoNotOptimize(dx.data());
    benchmark::ClobberMemory();
  }
  st.SetLabel(run.name);
}

void box_run(benchmark::State& st) {
  const Scenario& sc = box_scenario();
  const RunSpec& run = sc.runs[static_cast<std::size_t>(st.range(0))];
  const SpatialSimulationSetup setup = sc.spatial_simulation_setup();
  SimulationStats stats;
  double integration_s = 0.0;
  for (auto _ : st) {
    const Recording rec = simulate(setup, run.controller, &stats);
    integration_s += stats.wall_time_s;
    benchmark::DoNotOptimize(rec.values.data());
  }
  // The measure: the integration alone (advance_to()), without configure and recording.
  st.counters["integration_ms"] =
      1e3 * integration_s /
      static_cast<double>(std::max<benchmark::IterationCount>(1, st.iterations()));
  st.counters["steps"] = static_cast<double>(stats.steps);
  st.counters["rhs"] = static_cast<double>(stats.rhs_evaluations);
  st.counters["decompositions"] = static_cast<double>(stats.decompositions);
  st.SetLabel(run.name);
}

void box_runs(benchmark::internal::Benchmark* b) {
  for (int k = 0; k < static_cast<int>(box_scenario().runs.size()); ++k) b->Arg(k);
  b->ArgName("run");
}

BENCHMARK(box_closed_loop_rhs)->Name("BM_ClosedLoopRhs/dual_arm_box")->Apply(box_runs);
BENCHMARK(box_closed_loop_rhs_kdl)->Name("BM_ClosedLoopRhs/dual_arm_box_kdl")->Apply(box_runs);
BENCHMARK(box_run)
    ->Name("BM_DualArmBoxRun")
    ->Apply(box_runs)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

}  // namespace
}  // namespace coop::bench

namespace coop::bench {
namespace {

// N UR5e arms 360°/N apart, 0.9 m from the centre, each holding a corner of a regular N-gon
// plate (circumradius 0.25 m, 2 kg, as a disc for its inertia) that they lift 0.2 m in 1 s:
// scenarios/three_arms.yaml for any N. Scheme 2, continuous control, Radau at 1e-8, 1 s.
std::string ring_scenario(int n) {
  std::string arms, grasps;
  for (int i = 0; i < n; ++i) {
    const double th = 2.0 * kPi * i / n;
    arms += fmt::format(
        "  - {{name: arm{}, urdf: ../robots/ur5e.urdf, tip: tool0, seed: [0.21, -1.99, -1.54, "
        "-1.19, 1.57, 1.78], base: {{xyz: [{}, {}, 0.0], rpy: [0.0, 0.0, {}]}}}}\n",
        i, 0.9 * std::cos(th), 0.9 * std::sin(th), th + kPi);
    grasps += fmt::format("    - {{xyz: [{}, {}, 0.005], rpy: [3.141592653589793, 0.0, {}]}}\n",
                          0.25 * std::cos(th), 0.25 * std::sin(th), th);
  }
  const double m = 2.0, r = 0.25;
  return fmt::format(
      "space: spatial\ngravity: [0.0, 0.0, -9.81]\narms:\n{}object:\n  type: rigid\n  mass: {}\n"
      "  inertia: [{}, {}, {}, 0.0, 0.0, 0.0]\n  grasps:\n{}  grasp_stiffness: [5000, "
      "5000, 5000, 100, 100, 100]\n  grasp_damping: [50, 50, 50, 2, 2, 2]\ntask:\n  object:\n"
      "    start: {{xyz: [0.0, 0.0, 0.3]}}\n    waypoints: [{{xyz: [0.0, 0.0, 0.5], duration: "
      "1.0}}]\nsimulation: {{duration: 1.0, integrator: radau, tolerance: 1.0e-8, output_step: "
      "0.01}}\nruns:\n  joint_space: {{controller: joint_space, kp: [{}], kd: [{}]}}\n",
      arms, m, m * r * r / 4.0 + m * 1e-4 / 12.0, m * r * r / 4.0 + m * 1e-4 / 12.0,
      m * r * r / 2.0, grasps,
      fmt::join(std::vector<int>(static_cast<std::size_t>(6 * n), 400), ", "),
      fmt::join(std::vector<int>(static_cast<std::size_t>(6 * n), 40), ", "));
}

void arms_scaling(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const Scenario sc =
      parse_scenario(ring_scenario(n), std::string(COOP_SOURCE_DIR) + "/scenarios/ring.yaml");
  const SpatialSimulationSetup setup = sc.spatial_simulation_setup();
  SimulationStats stats;
  for (auto _ : st) {
    const Recording rec = simulate(setup, sc.runs[0].controller, &stats);
    benchmark::DoNotOptimize(rec.values.data());
  }
  st.counters["arms"] = n;
  st.counters["state_size"] = setup.plant.state_size();
  st.counters["steps"] = static_cast<double>(stats.steps);
  st.counters["rhs"] = static_cast<double>(stats.rhs_evaluations);
  st.counters["us_per_rhs"] = 1e6 * stats.wall_time_s / static_cast<double>(stats.rhs_evaluations);
}

BENCHMARK(arms_scaling)
    ->Name("BM_ArmsScaling/ur5e_ring_1s")
    ->Arg(2)
    ->Arg(3)
    ->Arg(4)
    ->Arg(6)
    ->ArgName("N")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

}  // namespace
}  // namespace coop::bench
