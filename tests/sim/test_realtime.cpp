// The real-time path allocates nothing: after configure()/construction, Controller::update(),
// plant_derivative() and Simulator::advance_to() run while every heap allocation of the process
// is counted.
//
// How allocations are seen:
//  - malloc, calloc, realloc, free, aligned_alloc, posix_memalign and memalign are defined in this
//    executable and forward to glibc's __libc_* entry points, counting while a guard is armed.
//    Executable symbols interpose on the shared libraries' references, so this sees Eigen's
//    aligned_malloc (which calls std::malloc), libstdc++'s operator new, Boost's std::vector
//    buffers and the library's own code (libcoop.a is linked into this executable).
//  - Under AddressSanitizer (scripts/sanitize) ASan owns malloc; the same counters are fed by its
//    allocation hooks (__sanitizer_install_malloc_and_free_hooks) instead.
//  - This file is also compiled with EIGEN_RUNTIME_NO_MALLOC, and Eigen's heap check is turned
//    off around the same calls (set_is_malloc_allowed(false)); eigen_assert is redefined here to
//    count the violations instead of aborting. That check reaches only Eigen code compiled in
//    this translation unit (libcoop.a is built without the macro), so it is a second, narrower
//    witness; the interposer above is the proof for library code.
// The first two tests show that each counter sees a deliberate allocation inside the guard.

#define EIGEN_RUNTIME_NO_MALLOC
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace coop_rt {
inline std::atomic<long> g_eigen_violations{0};
// eigen_assert replacement: Eigen's "heap allocation is forbidden" check is counted, any other
// Eigen assertion aborts as it would in a debug build.
inline void eigen_assert_failed(const char* expr, const char* file, int line) {
  if (std::strstr(expr, "heap allocation is forbidden") != nullptr) {
    ++g_eigen_violations;
    return;
  }
  std::fprintf(stderr, "%s:%d: Eigen assertion failed: %s\n", file, line, expr);
  std::abort();
}
}  // namespace coop_rt
#define eigen_assert(x) \
  ((x) ? static_cast<void>(0) : ::coop_rt::eigen_assert_failed(#x, __FILE__, __LINE__))

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <memory>
#include <new>
#include <utility>
#include <vector>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/arm/urdf.hpp"
#include "coop/cooperative/object_variables.hpp"
#include "coop/io/scenario.hpp"
#include "coop/planning/chain_inverse_kinematics.hpp"
#include "coop/planning/object_trajectory.hpp"
#include "coop/sim/plant.hpp"
#include "coop/sim/simulator.hpp"
#include "support/paper_fixture.hpp"
#include "support/spatial_fixture.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define COOP_RT_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define COOP_RT_ASAN 1
#endif
#endif

namespace coop_rt {
std::atomic<bool> g_armed{false};
std::atomic<long> g_allocations{0};
std::atomic<long> g_frees{0};

inline void count_allocation() {
  if (g_armed.load(std::memory_order_relaxed))
    g_allocations.fetch_add(1, std::memory_order_relaxed);
}
inline void count_free(const void* p) {
  if (p != nullptr && g_armed.load(std::memory_order_relaxed)) {
    g_frees.fetch_add(1, std::memory_order_relaxed);
  }
}
}  // namespace coop_rt

#ifdef COOP_RT_ASAN
// From <sanitizer/allocator_interface.h> (not shipped with Debian's gcc; the runtime has it).
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void asan_malloc_hook(const volatile void*, std::size_t) { coop_rt::count_allocation(); }
void asan_free_hook(const volatile void* p) { coop_rt::count_free(const_cast<const void*>(p)); }
const int g_hooks_installed =
    __sanitizer_install_malloc_and_free_hooks(asan_malloc_hook, asan_free_hook);
}  // namespace
#else
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
void* __libc_memalign(std::size_t, std::size_t);

void* malloc(std::size_t n) {
  coop_rt::count_allocation();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  coop_rt::count_allocation();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  coop_rt::count_allocation();
  return __libc_realloc(p, n);
}
void free(void* p) {
  coop_rt::count_free(p);
  __libc_free(p);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  coop_rt::count_allocation();
  return __libc_memalign(alignment, n);
}
void* memalign(std::size_t alignment, std::size_t n) {
  coop_rt::count_allocation();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  coop_rt::count_allocation();
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}  // extern "C"
#endif

namespace coop {
namespace {

// Counts every heap allocation and free between construction and stop(); Eigen's own check is
// disabled for the same span.
class AllocationGuard {
 public:
  AllocationGuard()
      : allocations_(coop_rt::g_allocations.load()),
        frees_(coop_rt::g_frees.load()),
        eigen_(coop_rt::g_eigen_violations.load()) {
    Eigen::internal::set_is_malloc_allowed(false);
    coop_rt::g_armed = true;
  }
  ~AllocationGuard() { stop(); }
  void stop() {
    if (!coop_rt::g_armed) return;
    coop_rt::g_armed = false;
    Eigen::internal::set_is_malloc_allowed(true);
    allocations_ = coop_rt::g_allocations.load() - allocations_;
    frees_ = coop_rt::g_frees.load() - frees_;
    eigen_ = coop_rt::g_eigen_violations.load() - eigen_;
  }
  // After stop(): what happened while armed.
  long allocations() const { return allocations_; }
  long frees() const { return frees_; }
  long eigen_violations() const { return eigen_; }

 private:
  long allocations_, frees_, eigen_;
};

constexpr ControllerType kAll[] = {ControllerType::kNone, ControllerType::kGravity,
                                   ControllerType::kObjectSpace, ControllerType::kJointSpace,
                                   ControllerType::kObjectSpaceTaskSpec};

// Keeps the compiler from removing a deliberate allocation.
template <typename T>
void keep(T&& value) {
  asm volatile("" : : "g"(&value) : "memory");
}

TEST(RealTime, GuardSeesMallocNewAndEigenTemporaries) {
  {
    AllocationGuard g;
    void* p = std::malloc(64);
    keep(p);
    std::free(p);
    g.stop();
    EXPECT_EQ(g.allocations(), 1);
    EXPECT_EQ(g.frees(), 1);
  }
  {
    AllocationGuard g;
    auto* v = new std::vector<double>(100);  // operator new twice (object and buffer)
    keep(v);
    delete v;
    g.stop();
    EXPECT_EQ(g.allocations(), 2);
    EXPECT_EQ(g.frees(), 2);
  }
  {
    AllocationGuard g;
    Eigen::VectorXd v(10);  // Eigen's aligned_malloc → std::malloc
    v.setOnes();
    keep(v);
    g.stop();
    EXPECT_EQ(g.allocations(), 1);
    EXPECT_EQ(g.eigen_violations(), 1);  // Eigen's own check saw it as well
  }
  {
    // An Eigen temporary inside an expression: (A * x) of dynamic size evaluated into a heap
    // temporary before the sum.
    const Eigen::MatrixXd A = Eigen::MatrixXd::Ones(8, 8);
    const Eigen::VectorXd x = Eigen::VectorXd::Ones(8);
    Eigen::VectorXd y = Eigen::VectorXd::Zero(8);
    AllocationGuard g;
    y = y + A * x;
    keep(y);
    g.stop();
    EXPECT_GE(g.allocations(), 1);
    EXPECT_EQ(y[0], 8.0);
  }
  {
    // Fixed-capacity types, as the library uses, do not allocate.
    AllocationGuard g;
    StackedTaskVector v = StackedTaskVector::Ones(6);
    JointMatrix M = JointMatrix::Identity(3, 3);
    v.head<3>() = M * v.head<3>();
    keep(v);
    g.stop();
    EXPECT_EQ(g.allocations(), 0);
    EXPECT_EQ(g.eigen_violations(), 0);
  }
}

TEST(RealTime, GuardSeesAllocationsInsideTheLibrary) {
  const SystemModel plant = test::paper_plant();
  AllocationGuard g;
  auto data = std::make_unique<SystemData>(plant);  // std::vectors of ArmData, in libcoop.a
  keep(data);
  data.reset();
  g.stop();
  EXPECT_GE(g.allocations(), 3);
  EXPECT_EQ(g.frees(), g.allocations());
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
      {
        // Not even the first call after configure() allocates (no lazy initialisation).
        AllocationGuard first;
        c->update(0.0, q, dq, tau);
        first.stop();
        EXPECT_EQ(first.allocations(), 0) << to_string(type) << " first update";
      }
      Status worst = Status::kOk;
      AllocationGuard g;
      for (int k = 0; k < 2000; ++k) {
        q[k % 6] += 1e-4;
        const Status s = c->update(1e-3 * k, q, dq, tau);
        if (!ok(s)) worst = s;
      }
      g.stop();
      EXPECT_EQ(worst, Status::kOk) << to_string(type);
      EXPECT_EQ(g.allocations(), 0) << to_string(type);
      EXPECT_EQ(g.frees(), 0) << to_string(type);
      EXPECT_EQ(g.eigen_violations(), 0) << to_string(type);
    }
  }
}

// The planned joint reference of a redundant arm with a null-space objective
// (scenarios/redundant_planar.yaml, docs/model.md §5.4): interpolating the knots allocates
// nothing, inside the task and after it.
TEST(RealTime, PlannedJointReferenceUpdateDoesNotAllocate) {
  const Scenario sc =
      load_scenario(std::string(COOP_SOURCE_DIR) + "/scenarios/redundant_planar.yaml");
  ASSERT_EQ(sc.inversion.ik.objective, NullSpaceObjective::kManipulability);
  const ControllerSetup setup = sc.controller_setup();
  for (const RunSpec& run : sc.runs) {
    if (run.controller.type == ControllerType::kObjectSpace) continue;  // uses no joint reference
    auto c = make_configured_controller(setup, run.controller);
    const Eigen::VectorXd x0 = initial_state(sc.simulation_setup());
    Eigen::VectorXd q = x0.head(8);
    const Eigen::VectorXd dq = Eigen::VectorXd::Constant(8, 0.1);
    Eigen::VectorXd tau(8);
    AllocationGuard g;
    for (int k = 0; k < 3000; ++k) c->update(1e-3 * k + 3e-4, q, dq, tau);
    g.stop();
    EXPECT_EQ(g.allocations(), 0) << run.name;
    EXPECT_EQ(g.eigen_violations(), 0) << run.name;
  }
}

TEST(RealTime, PlantDerivativeDoesNotAllocate) {
  const SystemModel plant = test::paper_plant();
  SystemData data(plant);
  Eigen::VectorXd x(12), dx(12), tau = Eigen::VectorXd::Ones(6);
  x << test::paper_q0(), Eigen::VectorXd::Constant(6, 0.2);
  AllocationGuard g;
  for (int k = 0; k < 2000; ++k) {
    x[k % 12] += 1e-5;
    plant_derivative(plant, data, x, tau, dx);
  }
  g.stop();
  EXPECT_EQ(g.allocations(), 0);
  EXPECT_EQ(g.frees(), 0);
  EXPECT_EQ(g.eigen_violations(), 0);
  EXPECT_TRUE(dx.allFinite());
}

// plant_derivative() and plant_energy() at 500 states near x, under the allocation guard; the
// workspace of the last call.
SpatialSystemData expect_plant_does_not_allocate(const SpatialSystemModel& m, Eigen::VectorXd x) {
  SpatialSystemData data(m);
  const Eigen::Index nx = x.size();
  Eigen::VectorXd dx(nx);
  const Eigen::VectorXd tau = Eigen::VectorXd::Ones(m.nq());
  double sink = 0.0;
  AllocationGuard g;
  for (int k = 0; k < 500; ++k) {
    x[k % nx] += 1e-5;
    plant_derivative(m, data, x, tau, dx);
    sink += plant_energy(m, data, x, true);
  }
  g.stop();
  EXPECT_EQ(g.allocations(), 0);
  EXPECT_EQ(g.frees(), 0);
  EXPECT_EQ(g.eigen_violations(), 0);
  EXPECT_TRUE(dx.allFinite());
  EXPECT_TRUE(std::isfinite(sink));
  return data;
}

// Two Pandas holding a 6-D elastic object, joint stops as given, and a state near their nominal
// posture.
std::pair<SpatialSystemModel, Eigen::VectorXd> pandas_with_elastic_object(bool joint_stops) {
  test::TwoPandas p = test::two_pandas();
  SpatialSystemModel m = p.model;
  m.object.type = ObjectType::kElastic;
  m.object.stiffness = Spatial::Motion::Constant(1e3);
  m.object.length = 0.3;
  m.joint_stops.enabled = joint_stops;
  m.finalize();
  Eigen::VectorXd x(2 * m.nq());
  x << p.q_nominal, Eigen::VectorXd::Constant(m.nq(), 0.2);
  return {m, x};
}

// The spatial plant: two Pandas holding the 6-D elastic object (elastic_wrenches<Spatial>, ABA).
TEST(RealTime, SpatialPlantDerivativeDoesNotAllocate) {
  const auto [m, x] = pandas_with_elastic_object(false);
  const SpatialSystemData data = expect_plant_does_not_allocate(m, x);
  EXPECT_GT(data.wrenches.energy, 0.0);
}

// The joint stops (docs/model.md §2.1) in the plant: the Pandas with two joints beyond their
// limits, one at each end, so that the stop torque and its energy are computed at every call.
TEST(RealTime, PlantDerivativeWithJointStopsDoesNotAllocate) {
  auto [m, x] = pandas_with_elastic_object(true);
  x[0] = m.arms[0].joints[0].limits.upper + 0.01;
  x[8] = m.arms[1].joints[1].limits.lower - 0.02;
  ASSERT_TRUE(std::isfinite(x[0]) && std::isfinite(x[8]));
  expect_plant_does_not_allocate(m, x);
}

// The chain algorithms of both spaces (issue 9): kinematics, Jacobian, RNEA, gravity, bias,
// CRBA and forward dynamics (CRBA + Cholesky and ABA), after ChainData's construction.
template <class S>
void expect_chain_algorithms_do_not_allocate(const ChainModel<S>& chain,
                                             const typename S::Vector& gravity) {
  ChainData<S> data(chain);
  const int n = chain.nq();
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(n, -1.0, 1.0);
  const Eigen::VectorXd dq = Eigen::VectorXd::Constant(n, 0.3);
  const Eigen::VectorXd tau = Eigen::VectorXd::Constant(n, 1.0);
  typename S::Motion F = S::Motion::Constant(0.5);
  double sink = 0.0;
  AllocationGuard g;
  for (int k = 0; k < 500; ++k) {
    q[k % n] += 1e-4;
    forward_kinematics(chain, data, q);
    sink += compute_tip_jacobian(chain, data).sum();
    sink += rnea(chain, data, dq, dq, gravity, F).sum();
    sink += compute_gravity(chain, data, gravity).sum();
    sink += compute_bias(chain, data, dq, gravity).sum();
    sink += crba(chain, data).sum();
    sink += forward_dynamics(chain, data, dq, tau, gravity, F).sum();
    sink += forward_dynamics_aba(chain, data, dq, tau, gravity, F).sum();
    sink += kinetic_energy(data, dq) + potential_energy(chain, data, gravity);
  }
  g.stop();
  EXPECT_EQ(g.allocations(), 0);
  EXPECT_EQ(g.frees(), 0);
  EXPECT_EQ(g.eigen_violations(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

// The rigid object with mass (docs/model.md §3.2): two Pandas holding a box through damped
// grasp springs; the state carries the box's pose (quaternion) and twist.
TEST(RealTime, RigidObjectPlantDerivativeDoesNotAllocate) {
  const test::PandasHoldingBox p = test::passive_pandas_holding_rigid_box(2e3, 60.0, 20.0, 1.0);
  const int n = p.model.nq();
  Eigen::VectorXd x = Eigen::VectorXd::Constant(p.model.state_size(), 0.2);
  x.head(n) = p.q_nominal;
  pose_to_coordinates(p.X_o, x.segment(2 * n, 7));
  const SpatialSystemData data = expect_plant_does_not_allocate(p.model, x);
  EXPECT_GT(data.grasp_energy, 0.0);
}

TEST(RealTime, ChainAlgorithmsDoNotAllocate) {
  // The paper's 3R arm as a planar chain.
  expect_chain_algorithms_do_not_allocate(to_chain(test::paper_arm(0)), Planar::Vector(0.0, -9.81));
  // A 7-joint spatial chain with a prismatic joint and tilted axes.
  ChainModel<Spatial> chain;
  for (int k = 0; k < 7; ++k) {
    ChainJoint<Spatial> j;
    j.type = k == 3 ? JointType::kPrismatic : JointType::kRevolute;
    j.placement = pose_from_xyz_rpy({0.0, 0.05, 0.2}, {0.3 * k, 0.1, -0.2});
    j.axis = Eigen::Vector3d(1.0, 0.5 * k, 2.0).normalized();
    chain.joints.push_back(j);
    Inertia<Spatial> b;
    b.mass = 1.0 + k;
    b.com = Eigen::Vector3d(0.01, 0.02, 0.1);
    b.I_c = Eigen::Vector3d(0.02, 0.025, 0.03).asDiagonal();
    chain.bodies.push_back(b);
  }
  chain.validate();
  expect_chain_algorithms_do_not_allocate(chain, Spatial::Vector(0.0, 0.0, -9.81));
}

// The cooperative layer in space, N = 3: stick kinematics, J_sᵀ h_s, the Karcher mean (SVD and
// iteration) and the log-map object error; and the object-pose reference.
TEST(RealTime, SpatialCooperativeKinematicsDoNotAllocate) {
  const std::string robots = std::string(COOP_SOURCE_DIR) + "/robots/";
  SpatialSystemModel m;
  UrdfOptions panda;
  panda.tip = "panda_link8";
  for (int i = 0; i < 3; ++i) {
    panda.placement = pose_from_xyz_rpy({0.8 * i, 0.3 * i, 0.0}, {0.0, 0.0, 2.0 * i});
    m.arms.push_back(load_urdf(robots + "panda.urdf", panda));
  }
  m.sticks = {pose_from_xyz_rpy({0, 0, 0.1}, {0.1, 0.2, 0.3}),
              pose_from_xyz_rpy({0, 0.02, 0.1}, {-0.1, 0.2, 2.3}),
              pose_from_xyz_rpy({0.01, 0, 0.1}, {0.4, -0.2, 0.3})};
  m.finalize();
  SpatialSystemData d(m);
  ObjectTrajectory<Spatial> trajectory;
  trajectory.start = pose_from_xyz_rpy({0.4, 0.2, 0.5}, {0.0, 0.0, 0.0});
  trajectory.waypoints = {{pose_from_xyz_rpy({0.4, 0.2, 0.8}, {0.5, 0.0, 0.2}), 3.0}};
  trajectory.validate();
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(m.nq(), -1.0, 1.0);
  const Eigen::VectorXd dq = Eigen::VectorXd::Constant(m.nq(), 0.3);
  const StackedMotion<Spatial> h_s = StackedMotion<Spatial>::Constant(6 * 3, 2.0);
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(m.nq());
  StackedMotion<Spatial> e_o(6 * 3);
  std::vector<Pose<Spatial>> X_ref(3);
  double sink = 0.0;
  AllocationGuard g;
  for (int k = 0; k < 200; ++k) {
    q[k % m.nq()] += 1e-3;
    compute_stick_kinematics(m, d, q);
    stick_velocities(m, d, dq, d.v_s);
    add_stick_wrench_torques(m, d, h_s, tau);
    const ObjectSample<Spatial> x = evaluate(trajectory, 0.015 * k);
    for (Pose<Spatial>& X : X_ref) X = x.X;
    object_pose_error<Spatial>(X_ref, d.X_s, e_o);
    sink += e_o.sum() + d.v_s.sum() + tau.sum() + x.V.sum();
  }
  g.stop();
  EXPECT_EQ(g.allocations(), 0);
  EXPECT_EQ(g.frees(), 0);
  EXPECT_EQ(g.eigen_violations(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

// The controllers over SE(3): two Pandas, every controller configured for space (schemes 2 and 3
// with the per-arm inverse kinematics), from the first update on.
TEST(RealTime, SpatialControllerUpdateDoesNotAllocate) {
  const SpatialControllerSetup setup = test::two_pandas_setup();
  const Eigen::VectorXd q0 = test::two_pandas().q_nominal;
  ControllerParams null_space = test::spatial_object_space_params();  // §6.1 posture term
  null_space.null_space_kp = 20.0;
  null_space.null_space_kd = 5.0;
  for (const ControllerParams& params :
       {ControllerParams{ControllerType::kNone, {}, {}},
        ControllerParams{ControllerType::kGravity, {}, {}}, test::spatial_object_space_params(),
        null_space, test::spatial_joint_space_params(), test::spatial_task_spec_params()}) {
    auto c = make_configured_controller(setup, params);
    Eigen::VectorXd q = q0;
    const Eigen::VectorXd dq = Eigen::VectorXd::Constant(14, 0.1);
    Eigen::VectorXd tau(14);
    Status worst = Status::kOk;
    AllocationGuard g;
    for (int k = 0; k < 500; ++k) {
      q[k % 14] += 1e-4;
      const Status s = c->update(5e-3 * k, q, dq, tau);
      if (!ok(s)) worst = s;
    }
    g.stop();
    EXPECT_EQ(worst, Status::kOk) << to_string(params.type);
    EXPECT_EQ(g.allocations(), 0) << to_string(params.type);
    EXPECT_EQ(g.frees(), 0) << to_string(params.type);
    EXPECT_EQ(g.eigen_violations(), 0) << to_string(params.type);
    EXPECT_TRUE(tau.allFinite());
  }
}

// Per-arm inverse kinematics (coop/planning/chain_inverse_kinematics.hpp): the pose solver with
// each objective and the limits, and the velocity inversion, after ChainIkData's construction.
template <class S>
void expect_chain_ik_does_not_allocate(const ChainModel<S>& chain, const JointVector& q_true) {
  ChainIkData<S> data(chain);
  ChainData<S> fk(chain);
  const int n = chain.nq();
  forward_kinematics(chain, fk, q_true);
  const Pose<S> X_ref = fk.X_W_tip;
  JointVector q(n);
  JointVector dq(n);
  const typename S::Motion V = S::Motion::Constant(0.5);
  ChainIkOptions options;
  options.max_iterations = 50;
  double sink = 0.0;
  int solved = 0;
  AllocationGuard g;
  for (const NullSpaceObjective o : {NullSpaceObjective::kNone, NullSpaceObjective::kManipulability,
                                     NullSpaceObjective::kJointCentring}) {
    options.objective = o;
    q = q_true + JointVector::Constant(n, 0.2);
    const ClikResult r = solve_chain_ik(chain, data, X_ref, q, options);
    solved += r.error_norm <= options.tolerance ? 1 : 0;
    double sigma = 0.0;
    sink += static_cast<double>(chain_inverse_velocity(chain, data, q, V, dq, options, &sigma));
    sink += dq.sum() + sigma + r.min_singular_value;
  }
  g.stop();
  EXPECT_EQ(g.allocations(), 0);
  EXPECT_EQ(g.frees(), 0);
  EXPECT_EQ(g.eigen_violations(), 0);
  EXPECT_EQ(solved, 3);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(RealTime, ChainIkDoesNotAllocate) {
  expect_chain_ik_does_not_allocate(to_chain(test::four_link_arm(Vector3(0.0, 0.0, 0.0))),
                                    JointVector::LinSpaced(4, -1.0, -0.5));
  UrdfOptions panda;
  panda.tip = "panda_link8";
  JointVector q_panda(7);
  q_panda << 0.1, -0.3, 0.2, -1.8, 0.1, 1.5, 0.4;  // inside the limits
  expect_chain_ik_does_not_allocate(
      load_urdf(std::string(COOP_SOURCE_DIR) + "/robots/panda.urdf", panda), q_panda);
}

TEST(RealTime, SimulatorStepDoesNotAllocate) {
  for (IntegratorType integrator :
       {IntegratorType::kRk4, IntegratorType::kAdaptive, IntegratorType::kRadau}) {
    const char* name = integrator == IntegratorType::kRk4        ? "rk4"
                       : integrator == IntegratorType::kAdaptive ? "adaptive"
                                                                 : "radau";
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
        {
          // The first run after construction (no warm-up) does not allocate either.
          AllocationGuard first;
          sim.reset(0.0, x0);
          const StepStatus s = sim.advance_to(2e-2);
          first.stop();
          ASSERT_EQ(s, StepStatus::kOk) << to_string(type) << " " << name << " " << period << " "
                                        << sim.failed_index() << " t=" << sim.time();
          EXPECT_EQ(first.allocations(), 0) << to_string(type) << " " << name << " first run";
        }
        StepStatus worst = StepStatus::kOk;
        AllocationGuard g;
        sim.reset(0.0, x0);
        for (int k = 1; k <= 20; ++k) {
          const StepStatus s = sim.advance_to(2e-3 * k);
          if (s != StepStatus::kOk) worst = s;
        }
        sim.torque();
        g.stop();
        EXPECT_EQ(worst, StepStatus::kOk) << to_string(type) << " " << name << " " << period;
        EXPECT_EQ(g.allocations(), 0) << to_string(type) << " " << name << " period " << period;
        EXPECT_EQ(g.frees(), 0) << to_string(type) << " " << name << " period " << period;
        EXPECT_EQ(g.eigen_violations(), 0) << to_string(type) << " " << name;
        EXPECT_GT(sim.stats().steps, integrator == IntegratorType::kRadau ? 3 : 20);
        EXPECT_DOUBLE_EQ(sim.time(), 4e-2);
      }
    }
  }
}

// SpatialSimulator on the rigid object's state (docs/model.md §3.2): two Pandas holding a box,
// the three schemes (one with the weight feed-forward) continuous and sampled (zero-order hold
// at 50 kHz: the fixture's wrist damping needs T below ≈ 5e-5 s), Radau and RK4.
TEST(RealTime, SpatialSimulatorStepWithARigidObjectDoesNotAllocate) {
  const test::PandasHoldingBox p = test::passive_pandas_holding_rigid_box(2e3, 60.0, 50.0, 2.0);
  const SpatialControllerSetup setup = test::holding_setup(p);
  const Eigen::VectorXd x0 = test::box_at_rest(p);
  ControllerParams feedforward = test::spatial_joint_space_params();  // docs/model.md §6.2
  feedforward.weight_feedforward = true;
  // Torque limits of 5 N m on every joint: the clamp and its counters run at every instant;
  // the joint stops and their counters too, at limits the start is beyond.
  SpatialSystemModel weak = p.model;
  weak.joint_stops.enabled = true;
  weak.arms[0].joints[3].limits.upper = x0[3] - 0.01;
  for (ChainModel<Spatial>& arm : weak.arms) {
    for (ChainJoint<Spatial>& j : arm.joints) j.limits.effort = 5.0;
  }
  for (IntegratorType integrator : {IntegratorType::kRk4, IntegratorType::kRadau}) {
    for (double period : {0.0, 2e-5}) {
      for (const ControllerParams& params :
           {test::spatial_object_space_params(), test::spatial_joint_space_params(),
            test::spatial_task_spec_params(), feedforward}) {
        for (const bool limits : {false, true}) {
          SimulationOptions opt;
          opt.integrator = integrator;
          opt.step = 2e-5;
          opt.control_period = period;
          opt.torque_limits = limits;
          auto c = make_configured_controller(setup, params);
          SpatialSimulator sim(limits ? weak : p.model, *c, opt);
          AllocationGuard g;
          sim.reset(0.0, x0);
          StepStatus worst = StepStatus::kOk;
          for (int k = 1; k <= 10; ++k) {
            const StepStatus s = sim.advance_to(2e-3 * k);
            if (s != StepStatus::kOk) worst = s;
          }
          sim.torque();
          g.stop();
          const std::string what = std::string(to_string(params.type)) + " period " +
                                   std::to_string(period) + (limits ? " limits" : "");
          EXPECT_EQ(worst, StepStatus::kOk) << what;
          EXPECT_EQ(g.allocations(), 0) << what;
          EXPECT_EQ(g.frees(), 0) << what;
          EXPECT_EQ(g.eigen_violations(), 0) << what;
          EXPECT_DOUBLE_EQ(sim.time(), 2e-2);
          if (limits) {
            EXPECT_GT(sim.torque_saturation()[1].instants, 0) << what;
            EXPECT_GT(sim.position_limits()[3].instants, 0) << what;
          }
        }
      }
    }
  }
}

// A controller of one's own that senses the wrist wrenches (ControllerTpl::sense()): the plant
// kinematics the simulator computes for it before every update are on the real-time path too.
class SensingScheme final : public SpatialController {
 public:
  explicit SensingScheme(std::unique_ptr<SpatialController> scheme) : scheme_(std::move(scheme)) {}
  void configure(const SpatialControllerSetup&, const ControllerParams&) override {}
  bool senses_wrenches() const noexcept override { return true; }
  void sense(const std::vector<Spatial::Motion>& h) noexcept override {
    ++senses;
    for (const Spatial::Motion& w : h) load += w.norm();
  }
  Status update(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                const Eigen::Ref<const Eigen::VectorXd>& dq,
                Eigen::Ref<Eigen::VectorXd> tau) noexcept override {
    return scheme_->update(t, q, dq, tau);
  }
  ControllerType type() const override { return scheme_->type(); }
  long senses = 0;
  double load = 0.0;

 private:
  std::unique_ptr<SpatialController> scheme_;
};

TEST(RealTime, SpatialSimulatorWithASensingControllerDoesNotAllocate) {
  const test::PandasHoldingBox p = test::passive_pandas_holding_rigid_box(2e3, 60.0, 50.0, 2.0);
  const SpatialControllerSetup setup = test::holding_setup(p);
  const Eigen::VectorXd x0 = test::box_at_rest(p);
  for (double period : {0.0, 2e-5}) {
    SimulationOptions opt;
    opt.integrator = IntegratorType::kRadau;
    opt.step = 2e-5;
    opt.control_period = period;
    SensingScheme c(make_configured_controller(setup, test::spatial_joint_space_params()));
    SpatialSimulator sim(p.model, c, opt);
    AllocationGuard g;
    sim.reset(0.0, x0);
    StepStatus worst = StepStatus::kOk;
    for (int k = 1; k <= 10; ++k) {
      const StepStatus s = sim.advance_to(2e-3 * k);
      if (s != StepStatus::kOk) worst = s;
    }
    g.stop();
    EXPECT_EQ(worst, StepStatus::kOk) << period;
    EXPECT_EQ(g.allocations(), 0) << period;
    EXPECT_EQ(g.frees(), 0) << period;
    EXPECT_EQ(g.eigen_violations(), 0) << period;
    EXPECT_GT(c.senses, 10) << period;  // sensed before every update
    EXPECT_GT(c.load, 0.0) << period;   // the hands carry the box
  }
}

}  // namespace
}  // namespace coop
