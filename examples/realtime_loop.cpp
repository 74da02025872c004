// A controller in the user's own fixed-rate loop, with the simulator standing in for the robot.
//
//   realtime_loop [SCENARIO] [RUN] [PERIOD_S] [TICKS]
//
// Each tick reads (q, q̇) from the "robot", calls Controller::update() (the real-time path: no
// allocation, no throw), and applies τ for one period (zero-order hold). Prints the worst-case,
// median and 99th-percentile update() time over all ticks. The paper's gains need a period below
// about 3e-5 s to be stable when sampled (docs/scenario.md), hence the default 2e-5 s.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <coop/io/scenario.hpp>
#include <coop/sim/simulator.hpp>

namespace {

// The simulator's controller slot, fed by the loop: applies the torque the loop set.
class HeldTorque final : public coop::Controller {
 public:
  void configure(const coop::ControllerSetup& setup, const coop::ControllerParams&) override {
    tau_ = Eigen::VectorXd::Zero(setup.model.nq());
  }
  coop::Status update(double, const Eigen::Ref<const Eigen::VectorXd>&,
                      const Eigen::Ref<const Eigen::VectorXd>&,
                      Eigen::Ref<Eigen::VectorXd> tau) noexcept override {
    tau = tau_;
    return coop::Status::kOk;
  }
  coop::ControllerType type() const override { return coop::ControllerType::kNone; }
  Eigen::VectorXd tau_;
};

}  // namespace

int main(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : COOP_EXAMPLE_PAPER;
  const std::string run_name = argc > 2 ? argv[2] : "object_space_task_spec";
  const double period = argc > 3 ? std::stod(argv[3]) : 2e-5;
  const long ticks = argc > 4 ? std::stol(argv[4]) : 100000;

  const coop::Scenario sc = coop::load_scenario(file);
  const coop::RunSpec* run = nullptr;
  for (const coop::RunSpec& r : sc.runs) {
    if (r.name == run_name) run = &r;
  }
  if (run == nullptr) {
    std::fprintf(stderr, "no run named '%s'\n", run_name.c_str());
    return 2;
  }
  const coop::SimulationSetup setup = sc.simulation_setup();

  // Setup (may allocate and throw): the controller, and the "robot".
  std::unique_ptr<coop::Controller> controller =
      coop::make_configured_controller(setup.controller, run->controller);
  HeldTorque robot_input;
  robot_input.configure(setup.controller, {});
  coop::SimulationOptions robot_options = sc.simulation;
  robot_options.control_period = 0.0;  // the held torque is constant within a tick
  robot_options.duration = static_cast<double>(ticks) * period;
  coop::Simulator robot(setup.plant, robot_input, robot_options);
  robot.reset(0.0, coop::initial_state(setup));
  const Eigen::Index nq = setup.plant.nq();
  Eigen::VectorXd tau(nq);
  std::vector<double> update_ns(static_cast<std::size_t>(ticks));

  // The loop (allocation-free).
  for (long k = 0; k < ticks; ++k) {
    const double t = static_cast<double>(k) * period;
    const Eigen::VectorXd& x = robot.state();
    const auto t0 = std::chrono::steady_clock::now();
    const coop::Status s = controller->update(t, x.head(nq), x.tail(nq), tau);
    const auto t1 = std::chrono::steady_clock::now();
    update_ns[static_cast<std::size_t>(k)] =
        std::chrono::duration<double, std::nano>(t1 - t0).count();
    if (!coop::ok(s)) {
      std::fprintf(stderr, "t = %g s: controller status %s\n", t, coop::to_string(s).data());
      return 3;
    }
    robot_input.tau_ = tau;
    if (robot.advance_to(static_cast<double>(k + 1) * period) != coop::StepStatus::kOk) {
      std::fprintf(stderr, "the loop went unstable at t = %g s (period %g s too long?)\n", t,
                   period);
      return 3;
    }
  }

  std::vector<double> sorted = update_ns;
  std::sort(sorted.begin(), sorted.end());
  const auto pct = [&](double p) {
    return sorted[static_cast<std::size_t>(p * static_cast<double>(sorted.size() - 1))];
  };
  const Eigen::VectorXd& x = robot.state();
  std::printf("run %s, %ld ticks of %g s (%.0f Hz), %g s simulated\n", run->name.c_str(), ticks,
              period, 1.0 / period, static_cast<double>(ticks) * period);
  std::printf("update(): median %.0f ns, p99 %.0f ns, p99.9 %.0f ns, worst %.0f ns\n", pct(0.5),
              pct(0.99), pct(0.999), sorted.back());
  std::printf("final q = [");
  for (Eigen::Index i = 0; i < nq; ++i) std::printf(i ? ", %.6f" : "%.6f", x[i]);
  std::printf("]\n");
  return 0;
}
