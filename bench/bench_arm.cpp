// Per-call cost of the arm kinematics and dynamics on the paper's 3R arm: coop (the chain
// algorithms the plant and the controllers run) vs Orocos KDL vs
// MuJoCo computing the same quantity (the models are the ones cross-checked to ~1e-14 in
// tests/external/). Names are BM_<Quantity>/<library> so that bench/ratios.py can pair them.

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfdsolver_recursive_newton_euler.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/cooperative/system_model.hpp"
#include "coop/sim/plant.hpp"
#include "fixture.hpp"

namespace coop::bench {
namespace {

const KDL::Vector kKdlGravity(0.0, -9.81, 0.0);

// --- coop: the chain algorithms the plant and the controllers run (ChainModel<Planar>) --------

const ChainModel<Planar>& paper_chain() {
  static const ChainModel<Planar> chain = to_chain(paper_arm());
  return chain;
}

void coop_fk(benchmark::State& st) {
  const ChainModel<Planar>& arm = paper_chain();
  const ArmStates& s = paper_states();
  ChainData<Planar> data(arm);
  std::size_t i = 0;
  for (auto _ : st) {
    forward_kinematics(arm, data, s.q[i++ & kMask]);
    benchmark::DoNotOptimize(data.X_W_tip.p.data());
    benchmark::ClobberMemory();
  }
}

void coop_jacobian(benchmark::State& st) {
  const ChainModel<Planar>& arm = paper_chain();
  const ArmStates& s = paper_states();
  ChainData<Planar> data(arm);
  std::size_t i = 0;
  for (auto _ : st) {
    forward_kinematics(arm, data, s.q[i++ & kMask]);
    benchmark::DoNotOptimize(compute_tip_jacobian(arm, data).data());
    benchmark::ClobberMemory();
  }
}

// The stick tip pose and Jacobian of one arm, as compute_stick_kinematics() computes them.
void coop_stick(benchmark::State& st) {
  SystemModel one;
  one.arms = {paper_chain()};
  one.sticks = {planar_pose(kStick.x(), kStick.y(), 0.0)};
  one.finalize();
  const ArmStates& s = paper_states();
  SystemData data(one);
  std::size_t i = 0;
  for (auto _ : st) {
    compute_stick_kinematics(one, data, s.q[i++ & kMask]);
    benchmark::DoNotOptimize(data.X_s[0].p.data());
    benchmark::DoNotOptimize(data.J_s[0].data());
    benchmark::ClobberMemory();
  }
}

void coop_mass(benchmark::State& st) {
  const ChainModel<Planar>& arm = paper_chain();
  const ArmStates& s = paper_states();
  ChainData<Planar> data(arm);
  std::size_t i = 0;
  for (auto _ : st) {
    forward_kinematics(arm, data, s.q[i++ & kMask]);
    benchmark::DoNotOptimize(crba(arm, data).data());
    benchmark::ClobberMemory();
  }
}

void coop_bias(benchmark::State& st) {
  const ChainModel<Planar>& arm = paper_chain();
  const ArmStates& s = paper_states();
  ChainData<Planar> data(arm);
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ & kMask;
    forward_kinematics(arm, data, s.q[j]);
    benchmark::DoNotOptimize(compute_bias(arm, data, s.dq[j], kGravity).data());
    benchmark::ClobberMemory();
  }
}

void coop_id(benchmark::State& st) {
  const ChainModel<Planar>& arm = paper_chain();
  const ArmStates& s = paper_states();
  ChainData<Planar> data(arm);
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ & kMask;
    forward_kinematics(arm, data, s.q[j]);
    benchmark::DoNotOptimize(rnea(arm, data, s.dq[j], s.ddq[j], kGravity).data());
    benchmark::ClobberMemory();
  }
}

// Forward dynamics with the joint friction D q̇, as the plant computes it (plant_derivative()).
void coop_fd(benchmark::State& st) {
  const ChainModel<Planar>& arm = paper_chain();
  const ArmStates& s = paper_states();
  ChainData<Planar> data(arm);
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ & kMask;
    forward_kinematics(arm, data, s.q[j]);
    const JointVector tau = s.tau[j] - joint_friction(arm, s.dq[j]);
    benchmark::DoNotOptimize(forward_dynamics(arm, data, s.dq[j], tau, kGravity).data());
    benchmark::ClobberMemory();
  }
}

// One explicit step: forward dynamics then semi-implicit Euler (for comparison with mj_step).
void coop_step(benchmark::State& st) {
  const ChainModel<Planar>& arm = paper_chain();
  const ArmStates& s = paper_states();
  ChainData<Planar> data(arm);
  Eigen::VectorXd q(3), dq(3);
  constexpr double h = 1e-3;
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ & kMask;
    q = s.q[j];
    dq = s.dq[j];
    forward_kinematics(arm, data, q);
    const JointVector tau = s.tau[j] - joint_friction(arm, dq);
    const JointVector& ddq = forward_dynamics(arm, data, dq, tau, kGravity);
    dq += h * ddq;
    q += h * dq;
    benchmark::DoNotOptimize(q.data());
    benchmark::DoNotOptimize(dq.data());
    benchmark::ClobberMemory();
  }
}

// --- Orocos KDL ---------------------------------------------------------------------------------

void kdl_fk(benchmark::State& st) {
  const KDL::Chain chain = external::make_kdl_chain(paper_arm());
  KDL::ChainFkSolverPos_recursive solver(chain);
  const ArmStates& s = paper_states();
  KDL::Frame f;
  std::size_t i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(solver.JntToCart(s.kq[i++ & kMask], f));
    benchmark::DoNotOptimize(f);
    benchmark::ClobberMemory();
  }
}

void kdl_jacobian(benchmark::State& st) {
  const KDL::Chain chain = external::make_kdl_chain(paper_arm());
  KDL::ChainJntToJacSolver solver(chain);
  const ArmStates& s = paper_states();
  KDL::Jacobian J(3);
  std::size_t i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(solver.JntToJac(s.kq[i++ & kMask], J));
    benchmark::DoNotOptimize(J.data.data());
    benchmark::ClobberMemory();
  }
}

// Stick tip: the chain with the stick as a fixed tool segment; pose and Jacobian.
void kdl_stick(benchmark::State& st) {
  const KDL::Chain chain = external::make_kdl_chain(paper_arm(), kStick);
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  const ArmStates& s = paper_states();
  KDL::Frame f;
  KDL::Jacobian J(3);
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ & kMask;
    benchmark::DoNotOptimize(fk.JntToCart(s.kq[j], f));
    benchmark::DoNotOptimize(jac.JntToJac(s.kq[j], J));
    benchmark::DoNotOptimize(f);
    benchmark::DoNotOptimize(J.data.data());
    benchmark::ClobberMemory();
  }
}

void kdl_mass(benchmark::State& st) {
  const KDL::Chain chain = external::make_kdl_chain(paper_arm());
  KDL::ChainDynParam dyn(chain, kKdlGravity);
  const ArmStates& s = paper_states();
  KDL::JntSpaceInertiaMatrix M(3);
  std::size_t i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(dyn.JntToMass(s.kq[i++ & kMask], M));
    benchmark::DoNotOptimize(M.data.data());
    benchmark::ClobberMemory();
  }
}

// c + g as ChainDynParam::JntToCoriolis + JntToGravity (two recursions).
void kdl_bias(benchmark::State& st) {
  const KDL::Chain chain = external::make_kdl_chain(paper_arm());
  KDL::ChainDynParam dyn(chain, kKdlGravity);
  const ArmStates& s = paper_states();
  KDL::JntArray c(3), g(3), b(3);
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ & kMask;
    dyn.JntToCoriolis(s.kq[j], s.kdq[j], c);
    dyn.JntToGravity(s.kq[j], g);
    b.data = c.data + g.data;
    benchmark::DoNotOptimize(b.data.data());
    benchmark::ClobberMemory();
  }
}

// c + g as one ChainIdSolver_RNE pass with q̈ = 0 (what coop's compute_bias does).
void kdl_bias_rne(benchmark::State& st) {
  const KDL::Chain chain = external::make_kdl_chain(paper_arm());
  KDL::ChainIdSolver_RNE id(chain, kKdlGravity);
  const ArmStates& s = paper_states();
  const KDL::Wrenches f(chain.getNrOfSegments(), KDL::Wrench::Zero());
  KDL::JntArray zero(3), b(3);
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ & kMask;
    benchmark::DoNotOptimize(id.CartToJnt(s.kq[j], s.kdq[j], zero, f, b));
    benchmark::DoNotOptimize(b.data.data());
    benchmark::ClobberMemory();
  }
}

void kdl_id(benchmark::State& st) {
  const KDL::Chain chain = external::make_kdl_chain(paper_arm());
  KDL::ChainIdSolver_RNE id(chain, kKdlGravity);
  const ArmStates& s = paper_states();
  const KDL::Wrenches f(chain.getNrOfSegments(), KDL::Wrench::Zero());
  KDL::JntArray tau(3);
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ & kMask;
    benchmark::DoNotOptimize(id.CartToJnt(s.kq[j], s.kdq[j], s.kddq[j], f, tau));
    benchmark::DoNotOptimize(tau.data.data());
    benchmark::ClobberMemory();
  }
}

// ChainFdSolver_RNE has no joint friction: it gets τ − D q̇ (pre-computed, like coop's τ).
void kdl_fd(benchmark::State& st) {
  const KDL::Chain chain = external::make_kdl_chain(paper_arm());
  KDL::ChainFdSolver_RNE fd(chain, kKdlGravity);
  const ArmStates& s = paper_states();
  const KDL::Wrenches f(chain.getNrOfSegments(), KDL::Wrench::Zero());
  KDL::JntArray ddq(3);
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ & kMask;
    benchmark::DoNotOptimize(fd.CartToJnt(s.kq[j], s.kdq[j], s.ktau_net[j], f, ddq));
    benchmark::DoNotOptimize(ddq.data.data());
    benchmark::ClobberMemory();
  }
}

// --- MuJoCo -------------------------------------------------------------------------------------

struct Mj {
  external::MujocoModel model{external::make_mjcf(paper_arm(), kGravity)};
  mjModel* m = model.m();
  mjData* d = model.d();
  void set(const ArmStates& s, std::size_t j) const {
    for (int k = 0; k < 3; ++k) {
      d->qpos[k] = s.q[j][k];
      d->qvel[k] = s.dq[j][k];
      d->qfrc_applied[k] = s.tau[j][k];
    }
  }
};

void mj_fk(benchmark::State& st) {
  const Mj mj;
  const ArmStates& s = paper_states();
  std::size_t i = 0;
  for (auto _ : st) {
    mj.set(s, i++ & kMask);
    mj_kinematics(mj.m, mj.d);
    benchmark::DoNotOptimize(mj.d->site_xpos);
    benchmark::ClobberMemory();
  }
}

void mj_jacobian(benchmark::State& st) {
  const Mj mj;
  const ArmStates& s = paper_states();
  const int site = mj.model.tip_site();
  mjtNum jacp[9], jacr[9];
  std::size_t i = 0;
  for (auto _ : st) {
    mj.set(s, i++ & kMask);
    mj_kinematics(mj.m, mj.d);
    mj_comPos(mj.m, mj.d);
    mj_jacSite(mj.m, mj.d, jacp, jacr, site);
    benchmark::DoNotOptimize(jacp);
    benchmark::DoNotOptimize(jacr);
    benchmark::ClobberMemory();
  }
}

// Composite rigid body into the sparse qM, then expanded to a dense matrix.
void mj_mass(benchmark::State& st) {
  const Mj mj;
  const ArmStates& s = paper_states();
  mjtNum M[9];
  std::size_t i = 0;
  for (auto _ : st) {
    mj.set(s, i++ & kMask);
    mj_kinematics(mj.m, mj.d);
    mj_comPos(mj.m, mj.d);
    mj_crb(mj.m, mj.d);
    mj_fullM(mj.m, M, mj.d->qM);
    benchmark::DoNotOptimize(M);
    benchmark::ClobberMemory();
  }
}

void mj_bias(benchmark::State& st) {
  const Mj mj;
  const ArmStates& s = paper_states();
  std::size_t i = 0;
  for (auto _ : st) {
    mj.set(s, i++ & kMask);
    mj_kinematics(mj.m, mj.d);
    mj_comPos(mj.m, mj.d);
    mj_comVel(mj.m, mj.d);
    mj_rne(mj.m, mj.d, 0, mj.d->qfrc_bias);
    benchmark::DoNotOptimize(mj.d->qfrc_bias);
    benchmark::ClobberMemory();
  }
}

void mj_id(benchmark::State& st) {
  const Mj mj;
  const ArmStates& s = paper_states();
  mjtNum tau[3];
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ & kMask;
    mj.set(s, j);
    for (int k = 0; k < 3; ++k) mj.d->qacc[k] = s.ddq[j][k];
    mj_kinematics(mj.m, mj.d);
    mj_comPos(mj.m, mj.d);
    mj_comVel(mj.m, mj.d);
    mj_rne(mj.m, mj.d, 1, tau);
    benchmark::DoNotOptimize(tau);
    benchmark::ClobberMemory();
  }
}

// The whole forward pipeline (includes joint damping as qfrc_passive).
void mj_fd(benchmark::State& st) {
  const Mj mj;
  const ArmStates& s = paper_states();
  std::size_t i = 0;
  for (auto _ : st) {
    mj.set(s, i++ & kMask);
    mj_forward(mj.m, mj.d);
    benchmark::DoNotOptimize(mj.d->qacc);
    benchmark::ClobberMemory();
  }
}

// mj_step with the Euler integrator (which treats joint damping implicitly: one more
// factorization of M + h D).
void mj_step_bm(benchmark::State& st) {
  const Mj mj;
  const ArmStates& s = paper_states();
  std::size_t i = 0;
  for (auto _ : st) {
    mj.set(s, i++ & kMask);
    mj_step(mj.m, mj.d);
    benchmark::DoNotOptimize(mj.d->qpos);
    benchmark::ClobberMemory();
  }
}

BENCHMARK(coop_fk)->Name("BM_ForwardKinematics/coop");
BENCHMARK(kdl_fk)->Name("BM_ForwardKinematics/kdl");
BENCHMARK(mj_fk)->Name("BM_ForwardKinematics/mujoco");
BENCHMARK(coop_jacobian)->Name("BM_Jacobian/coop");
BENCHMARK(kdl_jacobian)->Name("BM_Jacobian/kdl");
BENCHMARK(mj_jacobian)->Name("BM_Jacobian/mujoco");
BENCHMARK(coop_stick)->Name("BM_StickTipPoseJacobian/coop");
BENCHMARK(kdl_stick)->Name("BM_StickTipPoseJacobian/kdl");
BENCHMARK(coop_mass)->Name("BM_MassMatrix/coop");
BENCHMARK(kdl_mass)->Name("BM_MassMatrix/kdl");
BENCHMARK(mj_mass)->Name("BM_MassMatrix/mujoco");
BENCHMARK(coop_bias)->Name("BM_Bias/coop");
BENCHMARK(kdl_bias)->Name("BM_Bias/kdl");
BENCHMARK(kdl_bias_rne)->Name("BM_Bias/kdl_rne");
BENCHMARK(mj_bias)->Name("BM_Bias/mujoco");
BENCHMARK(coop_id)->Name("BM_InverseDynamics/coop");
BENCHMARK(kdl_id)->Name("BM_InverseDynamics/kdl");
BENCHMARK(mj_id)->Name("BM_InverseDynamics/mujoco");
BENCHMARK(coop_fd)->Name("BM_ForwardDynamics/coop");
BENCHMARK(kdl_fd)->Name("BM_ForwardDynamics/kdl");
BENCHMARK(mj_fd)->Name("BM_ForwardDynamics/mujoco");
BENCHMARK(coop_step)->Name("BM_Step/coop");
BENCHMARK(mj_step_bm)->Name("BM_Step/mujoco");

}  // namespace
}  // namespace coop::bench
