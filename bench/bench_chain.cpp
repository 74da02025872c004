// Spatial chains (issue 9): per-call cost of forward dynamics, mass matrix and bias c + g of
// ChainModel<Spatial> against Orocos KDL and MuJoCo on the same 7-joint arm, the growth of forward
// dynamics with the number of joints (1 … 12) against KDL, and the paper's planar 3R arm through
// the planar code (ArmModel) and through ChainModel<Planar>.
//
// The 7-joint arm is robots/panda.urdf: coop from load_urdf(), KDL from our urdfdom converter
// (tests/external/urdf_to_kdl.hpp), MuJoCo from mj_loadXML on the same file, cross-checked in
// tests/external/test_chain_external.cpp. The scaling chains are built in C++ (random_chain_spec)
// and given to KDL (ChainModel → KDL) and MuJoCo (as URDF text). Every iteration works on a
// different one of 1024 pre-generated random states; each library starts from q (and q̇, τ), so
// forward kinematics is part of every figure. Names are BM_<Quantity>/<library> and
// BM_Scaling<Quantity>/<library>/<n> for bench/ratios.py.

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainfdsolver_recursive_newton_euler.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>

#include <fstream>
#include <map>
#include <optional>
#include <memory>
#include <sstream>

#include "coop/arm/chain_algorithms.hpp"
#include "planar_arm/dynamics.hpp"
#include "coop/arm/urdf.hpp"
#include "coop/sim/plant.hpp"
#include "external/urdf_to_kdl.hpp"
#include "fixture.hpp"
#include "support/spatial_fixture.hpp"

namespace coop::bench {
namespace {

/// kStates random states of a spatial chain (revolute joints: q ∈ [−π, π]; prismatic:
/// [−0.3, 0.3] m), with KDL copies.
struct ChainStates {
  std::vector<Eigen::VectorXd> q, dq, tau;
  std::vector<KDL::JntArray> kq, kdq, ktau;

  ChainStates(const ChainModel<Spatial>& model, unsigned seed) {
    const int n = model.nq();
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> angle(-kPi, kPi), slide(-0.3, 0.3), speed(-3.0, 3.0),
        torque(-30.0, 30.0);
    for (std::size_t i = 0; i < kStates; ++i) {
      Eigen::VectorXd a(n), b(n), c(n);
      for (int k = 0; k < n; ++k) {
        const bool prismatic =
            model.joints[static_cast<std::size_t>(k)].type == JointType::kPrismatic;
        a[k] = prismatic ? slide(rng) : angle(rng);
        b[k] = speed(rng);
        c[k] = torque(rng);
      }
      q.push_back(a);
      dq.push_back(b);
      tau.push_back(c);
      kq.push_back(ArmStates::to_kdl(a));
      kdq.push_back(ArmStates::to_kdl(b));
      ktau.push_back(ArmStates::to_kdl(c));
    }
  }
};

/// One spatial chain as coop, KDL and MuJoCo models. KDL: make_kdl_chain(minimal) — no
/// segment for an identity base or for the tip, which the dynamics do not need. MuJoCo: the
/// URDF with fusestatic (fixed-joint bodies merged, MuJoCo's default for URDF), contacts,
/// limits, friction loss and equality constraints disabled, no damping or armature.
struct Bench {
  ChainModel<Spatial> model;
  Eigen::Vector3d gravity;
  KDL::Chain kdl;
  std::unique_ptr<external::MujocoModel> mj;
  ChainStates states;

  Bench(const external::ChainSpec& spec, const Eigen::Vector3d& g, unsigned seed)
      : model(external::to_model(spec)),
        gravity(g),
        kdl(external::make_kdl_chain(model, true)),
        mj(external::mujoco_from_urdf(external::to_urdf(spec), g, true)),
        states(model, seed) {
    model.validate();
    check();
  }
  /// From a URDF file: `tip` for coop, `last_moving` (the link of the last joint) ends the KDL
  /// chain, so that it has no trailing fixed segment.
  Bench(const std::string& file, const std::string& tip, const std::string& last_moving,
        const Eigen::Vector3d& g, unsigned seed)
      : model(load_urdf(file, UrdfOptions{tip, "", {}, {}})),
        gravity(g),
        kdl(external::kdl_chain_from_urdf(*external::parse_urdf_file(file), last_moving)),
        mj(external::mujoco_from_urdf(read(file), g, true)),
        states(model, seed) {
    check();
  }
  /// The three libraries must compute the same q̈ (tests/external/ checks this closely; here
  /// at the first state, so that a benchmark never times different models): throws otherwise.
  void check() const {
    ChainData<Spatial> data(model);
    forward_kinematics(model, data, states.q[0]);
    const Eigen::VectorXd a = forward_dynamics(model, data, states.dq[0], states.tau[0], gravity);
    KDL::ChainFdSolver_RNE fd(kdl, kdl_gravity());
    KDL::JntArray b(kdl.getNrOfJoints());
    fd.CartToJnt(states.kq[0], states.kdq[0], states.ktau[0],
                 KDL::Wrenches(kdl.getNrOfSegments(), KDL::Wrench::Zero()), b);
    set_mujoco(0);
    mj_forward(mj->m(), mj->d());
    const Eigen::VectorXd c = Eigen::Map<const Eigen::VectorXd>(mj->d()->qacc, model.nq());
    const double scale = a.cwiseAbs().maxCoeff();
    // 1e-5: MuJoCo's diagonalisation of the Panda's tensors gives up to 5e-7 (tests/external/).
    if ((a - b.data).cwiseAbs().maxCoeff() > 1e-5 * scale ||
        (a - c).cwiseAbs().maxCoeff() > 1e-5 * scale) {
      throw std::runtime_error("bench_chain: coop, KDL and MuJoCo disagree on " + model.name);
    }
  }
  static std::string read(const std::string& file) {
    std::ifstream in(file);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  KDL::Vector kdl_gravity() const { return external::to_kdl(gravity); }
  void set_mujoco(std::size_t j) const {
    mjData* d = mj->d();
    for (int k = 0; k < model.nq(); ++k) {
      d->qpos[k] = states.q[j][k];
      d->qvel[k] = states.dq[j][k];
      d->qfrc_applied[k] = states.tau[j][k];
    }
  }
};

// robots/panda.urdf (Franka's kinematics, Gaz et al.'s identified inertias).
const Bench& arm7() {
  static const Bench b(std::string(COOP_ROBOTS_DIR) + "/panda.urdf", "panda_link8", "panda_link7",
                       Eigen::Vector3d(0.0, 0.0, -9.81), kSeed + 7);
  return b;
}

// --- 7 joints: coop -----------------------------------------------------------------------------

void coop_fd7(benchmark::State& st) {
  const Bench& b = arm7();
  ChainData<Spatial> data(b.model);
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ & kMask;
    forward_kinematics(b.model, data, b.states.q[j]);
    benchmark::DoNotOptimize(
        forward_dynamics(b.model, data, b.states.dq[j], b.states.tau[j], b.gravity).data());
    benchmark::ClobberMemory();
  }
}

// The articulated-body variant (forward_dynamics_aba): same q̈, no mass matrix.
void coop_aba7(benchmark::State& st) {
  const Bench& b = arm7();
  ChainData<Spatial> data(b.model);
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ & kMask;
    forward_kinematics(b.model, data, b.states.q[j]);
    benchmark::DoNotOptimize(
        forward_dynamics_aba(b.model, data, b.states.dq[j], b.states.tau[j], b.gravity).data());
    benchmark::ClobberMemory();
  }
}

void coop_mass7(benchmark::State& st) {
  const Bench& b = arm7();
  ChainData<Spatial> data(b.model);
  std::size_t i = 0;
  for (auto _ : st) {
    forward_kinematics(b.model, data, b.states.q[i++ & kMask]);
    benchmark::DoNotOptimize(crba(b.model, data).data());
    benchmark::ClobberMemory();
  }
}

void coop_bias7(benchmark::State& st) {
  const Bench& b = arm7();
  ChainData<Spatial> data(b.model);
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ & kMask;
    forward_kinematics(b.model, data, b.states.q[j]);
    benchmark::DoNotOptimize(compute_bias(b.model, data, b.states.dq[j], b.gravity).data());
    benchmark::ClobberMemory();
  }
}

// Forward kinematics alone (every body frame and the joint subspaces): the part of every
// figure above that the dynamics cannot avoid; seven sincos calls are most of it.
void coop_fk7(benchmark::State& st) {
  const Bench& b = arm7();
  ChainData<Spatial> data(b.model);
  std::size_t i = 0;
  for (auto _ : st) {
    forward_kinematics(b.model, data, b.states.q[i++ & kMask]);
    benchmark::DoNotOptimize(data.S_W.data());
    benchmark::ClobberMemory();
  }
}

// --- 7 joints: KDL ------------------------------------------------------------------------------

void kdl_fd7(benchmark::State& st) {
  const Bench& b = arm7();
  KDL::ChainFdSolver_RNE fd(b.kdl, b.kdl_gravity());
  const KDL::Wrenches f(b.kdl.getNrOfSegments(), KDL::Wrench::Zero());
  KDL::JntArray ddq(b.kdl.getNrOfJoints());
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ & kMask;
    benchmark::DoNotOptimize(fd.CartToJnt(b.states.kq[j], b.states.kdq[j], b.states.ktau[j], f, ddq));
    benchmark::DoNotOptimize(ddq.data.data());
    benchmark::ClobberMemory();
  }
}

void kdl_mass7(benchmark::State& st) {
  const Bench& b = arm7();
  KDL::ChainDynParam dyn(b.kdl, b.kdl_gravity());
  KDL::JntSpaceInertiaMatrix M(b.kdl.getNrOfJoints());
  std::size_t i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(dyn.JntToMass(b.states.kq[i++ & kMask], M));
    benchmark::DoNotOptimize(M.data.data());
    benchmark::ClobberMemory();
  }
}

// c + g as ChainDynParam::JntToCoriolis + JntToGravity (KDL's dynamic-parameter interface).
void kdl_bias7(benchmark::State& st) {
  const Bench& b = arm7();
  KDL::ChainDynParam dyn(b.kdl, b.kdl_gravity());
  const unsigned n = b.kdl.getNrOfJoints();
  KDL::JntArray c(n), g(n), out(n);
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ & kMask;
    dyn.JntToCoriolis(b.states.kq[j], b.states.kdq[j], c);
    dyn.JntToGravity(b.states.kq[j], g);
    out.data = c.data + g.data;
    benchmark::DoNotOptimize(out.data.data());
    benchmark::ClobberMemory();
  }
}

// c + g as one ChainIdSolver_RNE pass with q̈ = 0 (what coop's compute_bias does).
void kdl_bias_rne7(benchmark::State& st) {
  const Bench& b = arm7();
  KDL::ChainIdSolver_RNE id(b.kdl, b.kdl_gravity());
  const KDL::Wrenches f(b.kdl.getNrOfSegments(), KDL::Wrench::Zero());
  const unsigned n = b.kdl.getNrOfJoints();
  KDL::JntArray zero(n), out(n);
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ & kMask;
    benchmark::DoNotOptimize(id.CartToJnt(b.states.kq[j], b.states.kdq[j], zero, f, out));
    benchmark::DoNotOptimize(out.data.data());
    benchmark::ClobberMemory();
  }
}

// The tip pose (KDL's recursive position solver walks every segment).
void kdl_fk7(benchmark::State& st) {
  const Bench& b = arm7();
  KDL::ChainFkSolverPos_recursive fk(b.kdl);
  KDL::Frame tip;
  std::size_t i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(fk.JntToCart(b.states.kq[i++ & kMask], tip));
    benchmark::DoNotOptimize(tip.p.data);
    benchmark::ClobberMemory();
  }
}

// --- 7 joints: MuJoCo ---------------------------------------------------------------------------

// The whole forward pipeline, q̈ = M⁻¹ (τ − c − g) with the constraint stages disabled.
void mj_fd7(benchmark::State& st) {
  const Bench& b = arm7();
  std::size_t i = 0;
  for (auto _ : st) {
    b.set_mujoco(i++ & kMask);
    mj_forward(b.mj->m(), b.mj->d());
    benchmark::DoNotOptimize(b.mj->d()->qacc);
    benchmark::ClobberMemory();
  }
}

// The stages M needs: kinematics, the composite inertias (mj_crb fills the sparse qM), then
// mj_fullM to a dense matrix like coop's and KDL's.
void mj_mass7(benchmark::State& st) {
  const Bench& b = arm7();
  mjModel* m = b.mj->m();
  mjData* d = b.mj->d();
  std::vector<mjtNum> M(static_cast<std::size_t>(m->nv * m->nv));
  std::size_t i = 0;
  for (auto _ : st) {
    b.set_mujoco(i++ & kMask);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_crb(m, d);
    mj_fullM(m, M.data(), d->qM);
    benchmark::DoNotOptimize(M.data());
    benchmark::ClobberMemory();
  }
}

// The stages c + g needs: kinematics, com-based velocities, then mj_rne without acceleration.
void mj_bias7(benchmark::State& st) {
  const Bench& b = arm7();
  mjModel* m = b.mj->m();
  mjData* d = b.mj->d();
  std::size_t i = 0;
  for (auto _ : st) {
    b.set_mujoco(i++ & kMask);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_comVel(m, d);
    mj_rne(m, d, 0, d->qfrc_bias);
    benchmark::DoNotOptimize(d->qfrc_bias);
    benchmark::ClobberMemory();
  }
}

// Every body frame and axis (mj_kinematics).
void mj_fk7(benchmark::State& st) {
  const Bench& b = arm7();
  std::size_t i = 0;
  for (auto _ : st) {
    b.set_mujoco(i++ & kMask);
    mj_kinematics(b.mj->m(), b.mj->d());
    benchmark::DoNotOptimize(b.mj->d()->xpos);
    benchmark::ClobberMemory();
  }
}

BENCHMARK(coop_fk7)->Name("BM_Arm7ForwardKinematics/coop");
BENCHMARK(kdl_fk7)->Name("BM_Arm7ForwardKinematics/kdl");
BENCHMARK(mj_fk7)->Name("BM_Arm7ForwardKinematics/mujoco");
BENCHMARK(coop_fd7)->Name("BM_Arm7ForwardDynamics/coop");
BENCHMARK(coop_aba7)->Name("BM_Arm7ForwardDynamicsABA/coop");
BENCHMARK(kdl_fd7)->Name("BM_Arm7ForwardDynamics/kdl");
BENCHMARK(mj_fd7)->Name("BM_Arm7ForwardDynamics/mujoco");
BENCHMARK(coop_mass7)->Name("BM_Arm7MassMatrix/coop");
BENCHMARK(kdl_mass7)->Name("BM_Arm7MassMatrix/kdl");
BENCHMARK(mj_mass7)->Name("BM_Arm7MassMatrix/mujoco");
BENCHMARK(coop_bias7)->Name("BM_Arm7Bias/coop");
BENCHMARK(kdl_bias7)->Name("BM_Arm7Bias/kdl");
BENCHMARK(kdl_bias_rne7)->Name("BM_Arm7Bias/kdl_rne");
BENCHMARK(mj_bias7)->Name("BM_Arm7Bias/mujoco");

// --- scaling: spatial chains of 1 … 12 joints ---------------------------------------------------

// random_chain_spec(n) with revolute joints only and the base at the world origin, so that the
// minimal KDL chain has exactly n segments.
const Bench& chain_n(int n) {
  static std::map<int, std::unique_ptr<Bench>> cache;
  auto& c = cache[n];
  if (!c) {
    external::ChainSpec spec = external::random_chain_spec(n, 900u + static_cast<unsigned>(n), 0);
    spec.base_xyz.setZero();
    spec.base_rpy.setZero();
    c = std::make_unique<Bench>(spec, Eigen::Vector3d(0.0, 0.0, -9.81), kSeed + static_cast<unsigned>(n));
  }
  return *c;
}

void coop_scaling(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const Bench& b = chain_n(n);
  ChainData<Spatial> data(b.model);
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ & kMask;
    forward_kinematics(b.model, data, b.states.q[j]);
    benchmark::DoNotOptimize(
        forward_dynamics(b.model, data, b.states.dq[j], b.states.tau[j], b.gravity).data());
    benchmark::ClobberMemory();
  }
  st.SetComplexityN(n);
}

void coop_scaling_aba(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const Bench& b = chain_n(n);
  ChainData<Spatial> data(b.model);
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ & kMask;
    forward_kinematics(b.model, data, b.states.q[j]);
    benchmark::DoNotOptimize(
        forward_dynamics_aba(b.model, data, b.states.dq[j], b.states.tau[j], b.gravity).data());
    benchmark::ClobberMemory();
  }
  st.SetComplexityN(n);
}

void kdl_scaling(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const Bench& b = chain_n(n);
  KDL::ChainFdSolver_RNE fd(b.kdl, b.kdl_gravity());
  const KDL::Wrenches f(b.kdl.getNrOfSegments(), KDL::Wrench::Zero());
  KDL::JntArray ddq(static_cast<unsigned>(n));
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ & kMask;
    benchmark::DoNotOptimize(fd.CartToJnt(b.states.kq[j], b.states.kdq[j], b.states.ktau[j], f, ddq));
    benchmark::DoNotOptimize(ddq.data.data());
    benchmark::ClobberMemory();
  }
  st.SetComplexityN(n);
}

BENCHMARK(coop_scaling)->Name("BM_ScalingSpatialForwardDynamics/coop")->DenseRange(1, 12)->Complexity();
BENCHMARK(coop_scaling_aba)->Name("BM_ScalingSpatialForwardDynamics/coop_aba")->DenseRange(1, 12)->Complexity();
BENCHMARK(kdl_scaling)->Name("BM_ScalingSpatialForwardDynamics/kdl")->DenseRange(1, 12)->Complexity();

// --- the paper's 3R arm: planar code vs ChainModel<Planar> --------------------------------------

// forward_dynamics(ArmModel, …): forward kinematics, M, c + g and the solve, with the joint
// damping D q̇ (docs/model.md §2).
void planar_fd3(benchmark::State& st) {
  const ArmModel& arm = paper_arm();
  const ArmStates& s = paper_states();
  ArmData data(arm);
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ & kMask;
    benchmark::DoNotOptimize(forward_dynamics(arm, data, s.q[j], s.dq[j], s.tau[j], kGravity).data());
    benchmark::ClobberMemory();
  }
}

// The same through to_chain(): forward_kinematics + forward_dynamics of ChainModel<Planar>, the
// damping subtracted from τ here (the chain algorithms have none; the plant adds it), so both
// compute the same q̈.
void chain_fd3(benchmark::State& st) {
  const ArmModel& arm = paper_arm();
  const ChainModel<Planar> chain = to_chain(arm);
  const ArmStates& s = paper_states();
  ChainData<Planar> data(chain);
  JointVector damping(arm.nq());
  for (int k = 0; k < arm.nq(); ++k) damping[k] = arm.links[static_cast<std::size_t>(k)].damping;
  JointVector tau(arm.nq());
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ & kMask;
    forward_kinematics(chain, data, s.q[j]);
    tau = s.tau[j] - damping.cwiseProduct(s.dq[j]);
    benchmark::DoNotOptimize(forward_dynamics(chain, data, s.dq[j], tau, kGravity).data());
    benchmark::ClobberMemory();
  }
}

void chain_aba3(benchmark::State& st) {
  const ArmModel& arm = paper_arm();
  const ChainModel<Planar> chain = to_chain(arm);
  const ArmStates& s = paper_states();
  ChainData<Planar> data(chain);
  JointVector damping(arm.nq());
  for (int k = 0; k < arm.nq(); ++k) damping[k] = arm.links[static_cast<std::size_t>(k)].damping;
  JointVector tau(arm.nq());
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t j = i++ & kMask;
    forward_kinematics(chain, data, s.q[j]);
    tau = s.tau[j] - damping.cwiseProduct(s.dq[j]);
    benchmark::DoNotOptimize(forward_dynamics_aba(chain, data, s.dq[j], tau, kGravity).data());
    benchmark::ClobberMemory();
  }
}

BENCHMARK(planar_fd3)->Name("BM_Paper3RForwardDynamics/planar");
BENCHMARK(chain_fd3)->Name("BM_Paper3RForwardDynamics/chain");
BENCHMARK(chain_aba3)->Name("BM_Paper3RForwardDynamics/chain_aba");


// --- the plant's right-hand side: two Pandas and the spatial elastic object or a rigid box -------

// ẋ = f(x, τ) of plant_derivative(): both arms' kinematics, the object's wrenches and each arm's
// forward dynamics (ABA in space), at kStates random states near the nominal posture. The paper's
// planar plant is BM_PlantDerivative (bench_case_study.cpp).
template <class S>
void plant_rhs(benchmark::State& st, const SystemModelTpl<S>& m, const Eigen::VectorXd& q0,
               const std::optional<Pose<S>>& X_o = std::nullopt) {
  SystemDataTpl<S> d(m);
  const int n = m.nq();
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::VectorXd> xs;
  for (std::size_t i = 0; i < kStates; ++i) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(m.state_size());
    for (int k = 0; k < n; ++k) {
      x[k] = q0[k] + 0.02 * u(rng);
      x[n + k] = u(rng);
    }
    if (X_o) {  // the rigid object near its rest pose, moving
      pose_to_coordinates(*X_o, x.segment(2 * n, 7));
      for (int k = 0; k < 6; ++k) x[2 * n + 7 + k] = 0.3 * u(rng);
    }
    xs.push_back(x);
  }
  const Eigen::VectorXd tau = Eigen::VectorXd::Constant(n, 1.0);
  Eigen::VectorXd dx(m.state_size());
  std::size_t i = 0;
  for (auto _ : st) {
    plant_derivative(m, d, xs[i++ & kMask], tau, dx);
    benchmark::DoNotOptimize(dx.data());
    benchmark::ClobberMemory();
  }
}

void plant_two_pandas(benchmark::State& st) {
  const test::TwoPandas p = test::two_pandas();
  SpatialSystemModel m = p.model;
  m.object.type = ObjectType::kElastic;
  m.object.stiffness = Spatial::Motion::Constant(1e3);
  m.object.length = 0.3;
  m.finalize();
  plant_rhs(st, m, p.q_nominal);
}

BENCHMARK(plant_two_pandas)->Name("BM_PlantDerivative/two_pandas_elastic");

// docs/model.md §3.2: the same arms holding a 3 kg box through damped grasp springs; the
// state carries the box's pose and twist.
void plant_two_pandas_box(benchmark::State& st) {
  const test::PandasHoldingBox p = test::passive_pandas_holding_rigid_box(2e3, 60.0, 50.0, 2.0);
  plant_rhs<Spatial>(st, p.model, p.q_nominal, p.X_o);
}

BENCHMARK(plant_two_pandas_box)->Name("BM_PlantDerivative/two_pandas_rigid_box");

}  // namespace
}  // namespace coop::bench
