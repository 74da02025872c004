// Linearization of the closed loop (include/coop/analysis/linearization.hpp): the spectrum of a
// system known in closed form, the chain rule (L1) against direct differences of the closed loop,
// and B against M⁻¹.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <complex>
#include <cstdio>
#include <string>
#include <vector>

#include "coop/analysis/linearization.hpp"
#include "coop/analysis/spectrum.hpp"
#include "coop/arm/chain_algorithms.hpp"
#include "coop/io/scenario.hpp"
#include "planar_arm/dynamics.hpp"
#include "planar_arm/kinematics.hpp"
#include "support/compare.hpp"
#include "support/finite_difference.hpp"
#include "support/paper_fixture.hpp"

namespace coop {
namespace {

// τ = K_P (q̄ − q) − K_D q̇ with constant q̄ and scalar gains: no gravity term (gravity is off).
class JointPd final : public Controller {
 public:
  JointPd(Eigen::VectorXd q_bar, double kp, double kd)
      : q_bar_(std::move(q_bar)), kp_(kp), kd_(kd) {}
  void configure(const ControllerSetup&, const ControllerParams&) override {}
  Status update(double, const Eigen::Ref<const Eigen::VectorXd>& q,
                const Eigen::Ref<const Eigen::VectorXd>& dq,
                Eigen::Ref<Eigen::VectorXd> tau) noexcept override {
    tau = kp_ * (q_bar_ - q) - kd_ * dq;
    return Status::kOk;
  }
  ControllerType type() const override { return ControllerType::kJointSpace; }

 private:
  Eigen::VectorXd q_bar_;
  double kp_, kd_;
};

SystemModel one_arm(const ArmModel& arm) {
  SystemModel m;
  m.arms = {to_chain(arm)};
  m.gravity = Vector2::Zero();
  m.finalize();
  return m;
}

std::vector<std::complex<double>> sorted(std::vector<std::complex<double>> v) {
  std::sort(v.begin(), v.end(), [](std::complex<double> a, std::complex<double> b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return v;
}

// At rest on q̄ with gravity off the closed loop is exactly linear to first order:
//   M(q̄) δq̈ + (K_D + D) δq̇ + K_P δq = 0
// (the Coriolis terms are quadratic in q̇; M⁻¹(q)' multiplies a zero net torque). With
// K_P = k_p I, K_D = k_d I, D = d I the modes decouple on the eigenvectors of M: for each
// eigenvalue m_k of M,  λ = (−c ± √(c² − 4 m_k k_p)) / (2 m_k),  c = k_d + d.
std::vector<std::complex<double>> closed_form_modes(const Eigen::VectorXd& m, double kp, double kd,
                                                    double d) {
  std::vector<std::complex<double>> out;
  const double c = kd + d;
  for (Eigen::Index k = 0; k < m.size(); ++k) {
    const std::complex<double> root = std::sqrt(std::complex<double>(c * c - 4.0 * m[k] * kp));
    out.push_back((-c + root) / (2.0 * m[k]));
    out.push_back((-c - root) / (2.0 * m[k]));
  }
  return sorted(out);
}

TEST(Linearization, OneLinkJointPdHasTheClosedFormModes) {
  ArmModel arm;
  arm.name = "pendulum";
  arm.links = {{0.4, 0.2, 15.0, 0.228, 1.5}};
  const SystemModel plant = one_arm(arm);
  const Eigen::VectorXd q_bar = test::vec({0.7});
  for (const auto& [kp, kd] : {std::pair{25000.0, 500.0}, std::pair{100.0, 2.0}}) {
    JointPd pd(q_bar, kp, kd);
    Eigen::VectorXd x(2);
    x << q_bar[0], 0.0;
    const Linearization lin = linearize(plant, pd, 0.0, x);
    // Inertia about the joint: I_c + m ℓ_c²
    const Eigen::VectorXd m = test::vec({0.228 + 15.0 * 0.2 * 0.2});
    const auto expected = closed_form_modes(m, kp, kd, 1.5);
    const auto actual = sorted(compute_spectrum(lin.A).eigenvalues);
    ASSERT_EQ(actual.size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
      // Measured relative error ≤ 2.6e-16 (kp 25000: overdamped, λ = −54.8, −550.9 s⁻¹; kp 100:
      // underdamped, λ = −2.11 ± 10.8i s⁻¹): at rest the net torque is zero, so the central
      // differences of this system carry only round-off. Bound 1e-11, as the 3R case below.
      EXPECT_LT(std::abs(actual[k] - expected[k]), 1e-11 * std::abs(expected[k]))
          << "kp " << kp << ": " << actual[k] << " vs " << expected[k];
    }
  }
}

TEST(Linearization, ThreeLinkJointPdHasTheClosedFormModes) {
  const ArmModel arm = test::paper_arm(0);
  const SystemModel plant = one_arm(arm);
  const Eigen::VectorXd q_bar = test::paper_q0().head(3);
  JointPd pd(q_bar, 25000.0, 500.0);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
  x.head(3) = q_bar;
  const Linearization lin = linearize(plant, pd, 0.0, x);
  // M(q̄) from coop 0.1's hand-written planar CRBA (tests/support/planar_arm), not the chain.
  ArmData data(arm);
  forward_kinematics(arm, data, q_bar);
  const Eigen::Matrix3d M = compute_mass_matrix(arm, data);
  const Eigen::VectorXd m = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(M).eigenvalues();
  const auto expected = closed_form_modes(m, 25000.0, 500.0, 1.5);
  const auto actual = sorted(compute_spectrum(lin.A).eigenvalues);
  ASSERT_EQ(actual.size(), expected.size());
  for (std::size_t k = 0; k < actual.size(); ++k) {
    // Measured relative error ≤ 3.2e-13 (the eigen-solutions of two different mass-matrix
    // codes); bound 1e-11. A missing friction D or a wrong K_D sign moves λ by O(1).
    EXPECT_LT(std::abs(actual[k] - expected[k]), 1e-11 * std::abs(expected[k]))
        << actual[k] << " vs " << expected[k];
  }
}

// The paper's plant and scheme 1 in the middle of the motion (moving, deformed object).
struct PaperPoint {
  Scenario sc = load_scenario(std::string(COOP_SOURCE_DIR) + "/scenarios/paper.yaml");
  std::unique_ptr<Controller> controller;
  Eigen::VectorXd x;
  explicit PaperPoint(const std::string& run) {
    const RunSpec* spec = nullptr;
    for (const RunSpec& r : sc.runs) {
      if (r.name == run) spec = &r;
    }
    controller = make_configured_controller(sc.controller_setup(), spec->controller);
    JointReferenceData ref(sc.model);
    EXPECT_EQ(compute_joint_reference(sc.model, sc.reference, ref, 1.0), Status::kOk);
    x.resize(12);
    x << ref.q_bar, ref.dq_bar;
    // Off the reference: 1 mrad and 0.1 rad/s, so that every term of f is exercised.
    x += Eigen::VectorXd::LinSpaced(12, -1.0, 1.0).cwiseProduct(
        (Eigen::VectorXd(12) << Eigen::VectorXd::Constant(6, 1e-3),
         Eigen::VectorXd::Constant(6, 0.1)).finished());
  }
};

TEST(Linearization, ChainRuleMatchesDifferencesOfTheClosedLoop) {
  for (const char* run : {"object_space", "joint_space", "object_space_task_spec"}) {
    PaperPoint p(run);
    const Linearization lin = linearize(p.sc.plant, *p.controller, 1.0, p.x);
    SystemData data(p.sc.plant);
    auto f = [&](const Eigen::VectorXd& x) {
      return closed_loop_derivative(p.sc.plant, data, *p.controller, 1.0, x);
    };
    // Direct central differences of f with a different step (1e-5 absolute): (L1) composes
    // A_p, B and K; a wrong order or a missing B K term is off by O(|A|).
    const Eigen::MatrixXd A_direct = test::central_difference(f, p.x, 1e-5);
    const double scale = A_direct.cwiseAbs().maxCoeff();
    // Measured max |ΔA| / max |A| ≤ 1.2e-10 (max |A| ≈ 3.8e6 s⁻², the stiff object on the
    // light last links; the direct difference's own truncation at 1e-5 dominates). Bound 1e-9.
    EXPECT_LT((lin.A - A_direct).cwiseAbs().maxCoeff(), 1e-9 * scale) << run;
    EXPECT_FALSE(lin.A.isApprox(lin.A_p)) << run << ": the controller adds B K";
  }
}

TEST(Linearization, TorqueInputMatrixIsTheInverseMassMatrix) {
  PaperPoint p("joint_space");
  const Linearization lin = linearize(p.sc.plant, *p.controller, 1.0, p.x);
  // ∂q̇/∂τ = 0, ∂q̈/∂τ = M⁻¹, block-diagonal over the arms.
  EXPECT_EQ(lin.B.topRows(6).cwiseAbs().maxCoeff(), 0.0);
  for (int i = 0; i < 2; ++i) {
    const ArmModel arm = test::paper_arm(i);
    ArmData data(arm);
    forward_kinematics(arm, data, p.x.segment(3 * i, 3));
    const Eigen::Matrix3d M_inv = compute_mass_matrix(arm, data).inverse();
    // Affine in τ: exact up to round-off; measured ≤ 1.3e-14 relative.
    EXPECT_MATRIX_NEAR(Eigen::Matrix3d(lin.B.block(6 + 3 * i, 3 * i, 3, 3)), M_inv,
                       1e-11 * M_inv.cwiseAbs().maxCoeff());
    EXPECT_EQ(lin.B.block(6 + 3 * i, 3 * (1 - i), 3, 3).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(Linearization, RejectsAWrongStateSize) {
  PaperPoint p("joint_space");
  EXPECT_THROW(linearize(p.sc.plant, *p.controller, 0.0, Eigen::VectorXd::Zero(6)),
               std::invalid_argument);
}

TEST(Linearization, RefusesAnObjectWithItsOwnState) {
  // docs/model.md §3.2: a rigid object adds its pose and twist to x; the analysis covers
  // x = (q; q̇) and says so rather than reading the object's state as joint rates.
  PaperPoint p("joint_space");
  SystemModel plant = p.sc.plant;
  plant.object.type = ObjectType::kRigid;
  plant.rigid_object.inertia.mass = 1.0;
  plant.rigid_object.inertia.I_c(0, 0) = 0.01;
  plant.rigid_object.grasps = {Pose<Planar>::identity(), Pose<Planar>::identity()};
  plant.finalize();
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(plant.state_size());
  try {
    linearize(plant, *p.controller, 0.0, x);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("linearize: the plant's object has a state of its own"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace coop
