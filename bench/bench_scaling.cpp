// Forward dynamics per call vs number of links (planar chains of 2…12 links, fixture
// scaling_arm()): coop's forward_dynamics (RNEA + CRBA + dense Cholesky) and KDL's
// ChainFdSolver_RNE on the same chains. Benchmark's Complexity() fits the growth (BigO line);
// bench/ratios.py also prints a log–log slope.

#include <kdl/chainfdsolver_recursive_newton_euler.hpp>

#include <map>
#include <memory>

#include "planar_arm/dynamics.hpp"
#include "fixture.hpp"

namespace coop::bench {
namespace {

struct Chain {
  ArmModel arm;
  ArmStates states;
  explicit Chain(int n) : arm(scaling_arm(n)), states(arm, kSeed + static_cast<unsigned>(n)) {}
};

const Chain& chain(int n) {
  static std::map<int, std::unique_ptr<Chain>> cache;
  auto& c = cache[n];
  if (!c) c = std::make_unique<Chain>(n);
  return *c;
}

void coop_fd(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const Chain& c = chain(n);
  ArmData data(c.arm);
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ & kMask;
    benchmark::DoNotOptimize(
        forward_dynamics(c.arm, data, c.states.q[j], c.states.dq[j], c.states.tau[j], kGravity)
            .data());
    benchmark::ClobberMemory();
  }
  st.SetComplexityN(n);
}

void kdl_fd(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const Chain& c = chain(n);
  const KDL::Chain kchain = external::make_kdl_chain(c.arm);
  KDL::ChainFdSolver_RNE fd(kchain, KDL::Vector(0.0, -9.81, 0.0));
  const KDL::Wrenches f(kchain.getNrOfSegments(), KDL::Wrench::Zero());
  KDL::JntArray ddq(static_cast<unsigned>(n));
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ & kMask;
    benchmark::DoNotOptimize(
        fd.CartToJnt(c.states.kq[j], c.states.kdq[j], c.states.ktau_net[j], f, ddq));
    benchmark::DoNotOptimize(ddq.data.data());
    benchmark::ClobberMemory();
  }
  st.SetComplexityN(n);
}

BENCHMARK(coop_fd)->Name("BM_ScalingForwardDynamics/coop")->DenseRange(2, 12)->Complexity();
BENCHMARK(kdl_fd)->Name("BM_ScalingForwardDynamics/kdl")->DenseRange(2, 12)->Complexity();

}  // namespace
}  // namespace coop::bench
