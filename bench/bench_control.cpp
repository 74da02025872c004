// Per-call cost of the five controllers' update() and of the full closed-loop right-hand side
// (controller update + plant_derivative: two arms' forward dynamics + the elastic object) at
// random states near the paper's reference q̄(t), t ∈ [0, 4] s.

#include <memory>

#include "coop/control/controller.hpp"
#include "coop/planning/kinematic_inversion.hpp"
#include "coop/sim/plant.hpp"
#include "fixture.hpp"

namespace coop::bench {
namespace {

struct ClosedLoopStates {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> x;  ///< (q; q̇), size 12

  ClosedLoopStates() {
    const ControllerSetup setup = test::paper_controller_setup();
    JointReferenceData ref(setup.model);
    std::mt19937_64 rng(kSeed);
    std::uniform_real_distribution<double> time(0.0, 4.0);
    std::normal_distribution<double> dq_noise(0.0, 0.05), q_noise(0.0, 0.01);
    const int nq = setup.model.nq();
    while (t.size() < kStates) {
      const double ti = time(rng);
      if (compute_joint_reference(setup.model, setup.reference, ref, ti) != Status::kOk) continue;
      Eigen::VectorXd xi(2 * nq);
      for (int k = 0; k < nq; ++k) {
        xi[k] = ref.q_bar[k] + q_noise(rng);
        xi[nq + k] = ref.dq_bar[k] + dq_noise(rng);
      }
      t.push_back(ti);
      x.push_back(xi);
    }
  }
};

const ClosedLoopStates& closed_loop_states() {
  static const ClosedLoopStates s;
  return s;
}

ControllerType type_of(const benchmark::State& st) {
  return static_cast<ControllerType>(st.range(0));
}

void label(benchmark::State& st) { st.SetLabel(std::string(to_string(type_of(st)))); }

void controller_update(benchmark::State& st) {
  const ControllerSetup setup = test::paper_controller_setup();
  const std::unique_ptr<Controller> c =
      make_configured_controller(setup, test::paper_params(type_of(st)));
  const ClosedLoopStates& s = closed_loop_states();
  const int nq = setup.model.nq();
  Eigen::VectorXd tau(nq);
  std::size_t i = 0;
  long failures = 0;
  for (auto _ : st) {
    const std::size_t j = i++ & kMask;
    const Eigen::VectorXd& x = s.x[j];
    failures += c->update(s.t[j], x.head(nq), x.tail(nq), tau) != Status::kOk;
    benchmark::DoNotOptimize(tau.data());
    benchmark::ClobberMemory();
  }
  st.counters["failed_updates"] = static_cast<double>(failures);
  label(st);
}

// ẋ = f(x, τ(t, x)): what the integrator evaluates (rhs_evaluations times per run).
void closed_loop_rhs(benchmark::State& st) {
  const ControllerSetup setup = test::paper_controller_setup();
  const std::unique_ptr<Controller> c =
      make_configured_controller(setup, test::paper_params(type_of(st)));
  const SystemModel plant = test::paper_plant();
  SystemData pdata(plant);
  const ClosedLoopStates& s = closed_loop_states();
  const int nq = plant.nq();
  Eigen::VectorXd tau(nq), dx(2 * nq);
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ & kMask;
    const Eigen::VectorXd& x = s.x[j];
    c->update(s.t[j], x.head(nq), x.tail(nq), tau);
    plant_derivative(plant, pdata, x, tau, dx);
    benchmark::DoNotOptimize(dx.data());
    benchmark::ClobberMemory();
  }
  label(st);
}

// The plant alone (τ from the pre-generated states' controller-free value 0).
void plant_only(benchmark::State& st) {
  const SystemModel plant = test::paper_plant();
  SystemData pdata(plant);
  const ClosedLoopStates& s = closed_loop_states();
  const int nq = plant.nq();
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(nq);
  Eigen::VectorXd dx(2 * nq);
  std::size_t i = 0;
  for (auto _ : st) {
    plant_derivative(plant, pdata, s.x[i++ & kMask], tau, dx);
    benchmark::DoNotOptimize(dx.data());
    benchmark::ClobberMemory();
  }
}

void all_types(benchmark::internal::Benchmark* b) {
  for (ControllerType t : {ControllerType::kNone, ControllerType::kGravity,
                           ControllerType::kObjectSpace, ControllerType::kJointSpace,
                           ControllerType::kObjectSpaceTaskSpec}) {
    b->Arg(static_cast<int>(t));
  }
  b->ArgName("type");
}

BENCHMARK(controller_update)->Name("BM_ControllerUpdate")->Apply(all_types);
BENCHMARK(closed_loop_rhs)->Name("BM_ClosedLoopRhs")->Apply(all_types);
BENCHMARK(plant_only)->Name("BM_PlantDerivative");

}  // namespace
}  // namespace coop::bench
