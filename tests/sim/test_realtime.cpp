// The real-time path allocates nothing: after configure()/construction, Controller::update(),
// plant_derivative() and Simulator::advance_to() run under a counting global operator new.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "coop/sim/plant.hpp"
#include "coop/sim/simulator.hpp"
#include "support/paper_fixture.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace coop {
namespace {

constexpr ControllerType kAll[] = {ControllerType::kNone, ControllerType::kGravity,
                                   ControllerType::kObjectSpace, ControllerType::kJointSpace,
                                   ControllerType::kObjectSpaceTaskSpec};

TEST(RealTime, CountingAllocatorSeesAllocations) {
  const long before = g_allocations;
  auto* v = new std::vector<double>(100);
  delete v;
  EXPECT_GE(g_allocations - before, 2);  // the guard itself works
}

TEST(RealTime, ControllerUpdateDoesNotAllocate) {
  for (InversionMethod inversion : {InversionMethod::kClosedForm, InversionMethod::kClik}) {
    for (ControllerType type : kAll) {
      ControllerSetup setup = test::paper_controller_setup();
      setup.reference.task.inversion = inversion;
      auto c = make_configured_controller(setup, test::paper_params(type));
      Eigen::VectorXd q = test::paper_q0();
      Eigen::VectorXd dq = Eigen::VectorXd::Constant(6, 0.1);
      Eigen::VectorXd tau(6);
      c->update(0.0, q, dq, tau);  // warm-up
      const long before = g_allocations;
      for (int k = 0; k < 2000; ++k) {
        q[k % 6] += 1e-4;
        c->update(1e-3 * k, q, dq, tau);
      }
      EXPECT_EQ(g_allocations - before, 0) << to_string(type);
    }
  }
}

TEST(RealTime, PlantDerivativeDoesNotAllocate) {
  const PlantModel plant = test::paper_plant();
  PlantData data(plant);
  Eigen::VectorXd x(12), dx(12), tau = Eigen::VectorXd::Ones(6);
  x << test::paper_q0(), Eigen::VectorXd::Constant(6, 0.2);
  const long before = g_allocations;
  for (int k = 0; k < 2000; ++k) plant_derivative(plant, data, x, tau, dx);
  EXPECT_EQ(g_allocations - before, 0);
}

TEST(RealTime, SimulatorStepDoesNotAllocate) {
  for (IntegratorType integrator :
       {IntegratorType::kRk4, IntegratorType::kAdaptive, IntegratorType::kRadau}) {
    // Zero-order hold needs T < 2/|λ_max| ≈ 3e-5 s with the paper's gains (docs/scenario.md).
    for (double period : {0.0, 1e-5}) {
      for (ControllerType type : kAll) {
        const SimulationSetup setup = test::paper_setup();
        SimulationOptions opt = setup.options;
        opt.integrator = integrator;
        opt.control_period = period;
        auto c = make_configured_controller(setup.controller, test::paper_params(type));
        Simulator sim(setup.plant, *c, opt);
        const Eigen::VectorXd x0 = initial_state(setup);
        sim.reset(0.0, x0);
        ASSERT_EQ(sim.advance_to(2e-2), StepStatus::kOk)
            << to_string(type) << " " << static_cast<int>(integrator) << " " << period << " "
            << sim.failed_index() << " t=" << sim.time();  // warm-up
        const long before = g_allocations;
        sim.reset(0.0, x0);
        for (int k = 1; k <= 20; ++k) {
          ASSERT_EQ(sim.advance_to(2e-3 * k), StepStatus::kOk)
              << to_string(type) << " " << period << " index " << sim.failed_index();
        }
        sim.torque();
        EXPECT_EQ(g_allocations - before, 0)
            << to_string(type) << (integrator == IntegratorType::kRk4 ? " rk4" : " adaptive")
            << " period " << period;
        EXPECT_GT(sim.stats().steps, integrator == IntegratorType::kRadau ? 3 : 20);
      }
    }
  }
}

}  // namespace
}  // namespace coop
