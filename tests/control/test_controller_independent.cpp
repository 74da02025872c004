// The controllers' torques (include/coop/control/controller.hpp) on the shipped N-arm and
// rigid-box scenarios, on four arms and on bases tilted about x and y, against a formulation
// written from docs/model.md alone: §4.1 (stick tips, absolute and relative poses, the Karcher
// mean, U and U⁻¹ for N arms), §5.1 (the object's reference motion), §5.4 (joint references),
// §6 (the three schemes), §6.1 (the null-space term) and §6.2 (the weight feed-forward). Rotations
// are logged and exponentiated with Eigen's AngleAxis; stick-tip and hand Jacobians are central
// differences of forward_kinematics(); none of coop's U matrices, log maps, Jacobian routines,
// trajectory evaluation or controller internals is used. Gravity torques are compute_gravity()
// (checked against KDL and MuJoCo in tests/external/).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/control/controller.hpp"
#include "coop/io/scenario.hpp"

namespace coop {
namespace {

using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix3d;
using X3 = Pose<Spatial>;

const std::string kScenarios = std::string(COOP_SOURCE_DIR) + "/scenarios/";
const std::string kRobots = std::string(COOP_SOURCE_DIR) + "/robots/";
constexpr double kH = 1e-6;  // central differences: truncation ~h², round-off ~ε/h ≈ 2e-10

std::size_t at(int i) { return static_cast<std::size_t>(i); }

// log: R = exp([θ]×), |θ| ≤ π;  exp: the rotation by |w| about w/|w|.
Vec3 log3(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}
Mat3 exp3(const Vec3& w) {
  const double a = w.norm();
  return a == 0.0 ? Mat3::Identity() : Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}
// ω from Ṙ Rᵀ = [ω]× (its skew part).
Vec3 vee(const Mat3& W) {
  return 0.5 * Vec3(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1));
}
double wrap(double a) { return std::remainder(a, 2.0 * kPi); }

// --- §5.1: X̄_o(t), (v̄_o, ω̄_o) ------------------------------------------------------------------
// On segment k, τ = t − t_(k−1), s = 10σ³ − 15σ⁴ + 6σ⁵ with σ = τ/T_k:
//   p̄ = p_(k−1) + s (p_k − p_(k−1)),  R̄ = R_(k−1) exp(s θ_k),  θ_k = log(R_(k−1)ᵀ R_k)
//   v̄ = ṡ (p_k − p_(k−1)),  ω̄ = ṡ R_(k−1) θ_k;  X_0 held before 0, the last pose after.
struct Reference {
  X3 X;
  Vec6 V;
};

Reference object_reference(const ObjectTrajectory<Spatial>& tr, double t) {
  X3 X0 = tr.start;
  double t0 = 0.0;
  for (const PoseWaypoint<Spatial>& w : tr.waypoints) {
    const double T = w.duration;
    if (t < t0 + T) {
      const double sg = std::max(t - t0, 0.0) / T;
      const double s = sg * sg * sg * (10.0 - 15.0 * sg + 6.0 * sg * sg);
      const double ds = 30.0 * sg * sg * (1.0 - 2.0 * sg + sg * sg) / T;
      const Vec3 theta = log3(X0.R.transpose() * w.pose.R);
      Reference r;
      r.X = {X0.R * exp3(s * theta), X0.p + s * (w.pose.p - X0.p)};
      r.V << ds * (w.pose.p - X0.p), ds * (X0.R * theta);
      return r;
    }
    X0 = w.pose;
    t0 += T;
  }
  return {X0, Vec6::Zero()};
}

// --- kinematics by forward_kinematics() and central differences -------------------------------
X3 tip_frame(const ChainModel<Spatial>& arm, const Eigen::VectorXd& qi) {
  ChainData<Spatial> d(arm);
  forward_kinematics(arm, d, qi);
  return d.X_W_tip;
}

// Columns j: the twist (v, ω) of the frame X_tip(q) · offset, world-aligned at its origin, when
// q_j moves: v = ∂p/∂q_j, [ω]× = ∂R/∂q_j Rᵀ.
Eigen::MatrixXd frame_jacobian(const ChainModel<Spatial>& arm, const X3& offset,
                               const Eigen::VectorXd& qi) {
  const X3 c = tip_frame(arm, qi) * offset;
  Eigen::MatrixXd J(6, qi.size());
  for (int j = 0; j < qi.size(); ++j) {
    Eigen::VectorXd qp = qi, qm = qi;
    qp[j] += kH;
    qm[j] -= kH;
    const X3 P = tip_frame(arm, qp) * offset;
    const X3 M = tip_frame(arm, qm) * offset;
    J.col(j) << (P.p - M.p) / (2 * kH), vee((P.R - M.R) / (2 * kH) * c.R.transpose());
  }
  return J;
}

std::vector<int> offsets(const SpatialSystemModel& m) {
  std::vector<int> o{0};
  for (const ChainModel<Spatial>& a : m.arms) o.push_back(o.back() + a.nq());
  return o;
}

// §3.2, §4.1: the sticks of a rigid object given without `stick:` keys, stick_i = X_OG,i⁻¹ of
// the controllers' model grasps, so that in the nominal grasp every stick tip is the object frame.
X3 stick(const SpatialSystemModel& m, int i) { return m.rigid_object.grasps[at(i)].inverse(); }

// X_is = X_i stick_i, J_is (6 × nq_i) and g_i(q_i), per arm.
struct Kinematics {
  std::vector<X3> X_s;
  std::vector<Eigen::MatrixXd> J_s;
  Eigen::VectorXd g;
};

Kinematics kinematics(const SpatialSystemModel& m, const Eigen::VectorXd& q) {
  const std::vector<int> o = offsets(m);
  Kinematics k;
  k.g.resize(q.size());
  for (int i = 0; i < m.n_arms(); ++i) {
    const ChainModel<Spatial>& arm = m.arms[at(i)];
    const Eigen::VectorXd qi = q.segment(o[at(i)], arm.nq());
    k.X_s.push_back(tip_frame(arm, qi) * stick(m, i));
    k.J_s.push_back(frame_jacobian(arm, stick(m, i), qi));
    ChainData<Spatial> d(arm);
    forward_kinematics(arm, d, qi);
    k.g.segment(o[at(i)], arm.nq()) = compute_gravity(arm, d, m.gravity);
  }
  return k;
}

// --- §4.1: absolute and relative poses, U and Uᵀ for N arms -----------------------------------
// R_a: the Karcher mean, Σ_i log(R_aᵀ R_is) = 0, by R ← R exp((1/N) Σ log(Rᵀ R_is)) from the
// chordal mean (the rotation nearest Σ R_is).
Mat3 mean_rotation(const std::vector<Mat3>& Rs) {
  Mat3 S = Mat3::Zero();
  for (const Mat3& R : Rs) S += R;
  const Eigen::JacobiSVD<Mat3> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 D = Mat3::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant();
  Mat3 R = svd.matrixU() * D * svd.matrixV().transpose();
  for (int it = 0; it < 100; ++it) {
    Vec3 w = Vec3::Zero();
    for (const Mat3& Ri : Rs) w += log3(R.transpose() * Ri);
    w /= static_cast<double>(Rs.size());
    R = R * exp3(w);
    if (w.norm() < 1e-16) break;
  }
  return R;
}

// p_a = (1/N) Σ p_is, R_a = mean(R_is);  p_r,k = p_(k+1)s − p_1s, R_r,k = R_(k+1)s R_1sᵀ.
struct ObjectPoses {
  Vec3 p_a;
  Mat3 R_a;
  std::vector<Vec3> p_r;
  std::vector<Mat3> R_r;
};

ObjectPoses object_poses(const std::vector<X3>& X) {
  ObjectPoses o;
  o.p_a.setZero();
  std::vector<Mat3> Rs;
  for (const X3& Xi : X) {
    o.p_a += Xi.p / static_cast<double>(X.size());
    Rs.push_back(Xi.R);
  }
  o.R_a = mean_rotation(Rs);
  for (std::size_t k = 1; k < X.size(); ++k) {
    o.p_r.push_back(X[k].p - X[0].p);
    o.R_r.push_back(X[k].R * X[0].R.transpose());
  }
  return o;
}

// e = (p̄ − p, log(R̄ Rᵀ)) for the absolute pose, then each relative pose.
Eigen::VectorXd pose_error(const ObjectPoses& ref, const ObjectPoses& x) {
  const int n = static_cast<int>(x.p_r.size()) + 1;
  Eigen::VectorXd e(6 * n);
  e.head<6>() << ref.p_a - x.p_a, log3(ref.R_a * x.R_a.transpose());
  for (int k = 0; k + 1 < n; ++k) {
    e.segment<6>(6 * (k + 1)) << ref.p_r[at(k)] - x.p_r[at(k)],
        log3(ref.R_r[at(k)] * x.R_r[at(k)].transpose());
  }
  return e;
}

// v_o = Uᵀ v_s:  v_a = (1/N) Σ v_is,  v_r,k = v_(k+1)s − v_1s.
Eigen::VectorXd u_transpose(const Eigen::VectorXd& v_s) {
  const int n = static_cast<int>(v_s.size()) / 6;
  Eigen::VectorXd v_o = Eigen::VectorXd::Zero(6 * n);
  for (int i = 0; i < n; ++i) v_o.head<6>() += v_s.segment<6>(6 * i) / static_cast<double>(n);
  for (int k = 1; k < n; ++k) v_o.segment<6>(6 * k) = v_s.segment<6>(6 * k) - v_s.head<6>();
  return v_o;
}

// h_s = U h_o:  h_1s = (1/N) h_a − Σ_k h_r,k,  h_(k+1)s = (1/N) h_a + h_r,k.
Eigen::VectorXd u_times(const Eigen::VectorXd& h_o) {
  const int n = static_cast<int>(h_o.size()) / 6;
  Eigen::VectorXd h_s(6 * n);
  for (int i = 0; i < n; ++i) h_s.segment<6>(6 * i) = h_o.head<6>() / static_cast<double>(n);
  for (int k = 1; k < n; ++k) {
    h_s.head<6>() -= h_o.segment<6>(6 * k);
    h_s.segment<6>(6 * k) += h_o.segment<6>(6 * k);
  }
  return h_s;
}

// --- §5.2, §5.4: reference stick tips, hands and joints ---------------------------------------
// X̄_is = X̄_o G_i, v̄_is = (v̄_o + ω̄_o × (p̄_is − p̄_o), ω̄_o);  X̄_i = X̄_is stick_i⁻¹,
// v̄_i = (v̄_is + ω̄_o × (p̄_i − p̄_is), ω̄_o).
struct ArmReferences {
  std::vector<X3> X_s, X_hand;
  std::vector<Vec6> V_s, V_hand;
};

ArmReferences arm_references(const SpatialSystemModel& m, const ObjectTask<Spatial>& task,
                             double t) {
  const Reference o = object_reference(task.trajectory, t);
  const Vec3 w = o.V.tail<3>();
  ArmReferences r;
  for (int i = 0; i < m.n_arms(); ++i) {
    const X3 G = task.grasps.empty() ? X3{Mat3::Identity(), Vec3::Zero()} : task.grasps[at(i)];
    const X3 Xs = o.X * G;
    const X3 Xh = Xs * stick(m, i).inverse();
    Vec6 Vs, Vh;
    Vs << o.V.head<3>() + w.cross(Xs.p - o.X.p), w;
    Vh << Vs.head<3>() + w.cross(Xh.p - Xs.p), w;
    r.X_s.push_back(Xs);
    r.X_hand.push_back(Xh);
    r.V_s.push_back(Vs);
    r.V_hand.push_back(Vh);
  }
  return r;
}

// q̄(t), q̄̇(t), stacked.
using JointReference = std::function<void(double, Eigen::VectorXd&, Eigen::VectorXd&)>;

// Non-redundant arms (nq_i = 6): X̄_i has a locally unique inverse, so q̄_i is it whatever the
// solver: Newton on e = (p̄_i − p, log(R̄_i Rᵀ)) with the difference Jacobian, from the seed at
// t = 0 and warm-started along the task; q̄̇_i = J_i⁻¹ v̄_i.
class NewtonReference {
 public:
  NewtonReference(const SpatialSystemModel& m, const ObjectTask<Spatial>& task,
                  const std::vector<JointVector>& seeds)
      : m_(m), task_(task) {
    const ArmReferences r = arm_references(m_, task_, 0.0);
    for (int i = 0; i < m_.n_arms(); ++i) {
      q0_.push_back(solve(m_.arms[at(i)], r.X_hand[at(i)], Eigen::VectorXd(seeds[at(i)])));
    }
  }

  void operator()(double t, Eigen::VectorXd& qbar, Eigen::VectorXd& dqbar) const {
    const std::vector<int> o = offsets(m_);
    qbar.resize(o.back());
    dqbar.resize(o.back());
    const int steps = 1 + static_cast<int>(std::ceil(std::max(t, 0.0) / 0.25));
    for (int i = 0; i < m_.n_arms(); ++i) {
      const ChainModel<Spatial>& arm = m_.arms[at(i)];
      Eigen::VectorXd qi = q0_[at(i)];
      for (int k = 1; k <= steps; ++k) {
        qi = solve(arm, arm_references(m_, task_, t * k / steps).X_hand[at(i)], qi);
      }
      const Eigen::MatrixXd J = frame_jacobian(arm, X3{Mat3::Identity(), Vec3::Zero()}, qi);
      qbar.segment(o[at(i)], arm.nq()) = qi;
      dqbar.segment(o[at(i)], arm.nq()) =
          J.fullPivLu().solve(arm_references(m_, task_, t).V_hand[at(i)]);
    }
  }

  const std::vector<Eigen::VectorXd>& start() const { return q0_; }

 private:
  static Eigen::VectorXd solve(const ChainModel<Spatial>& arm, const X3& target,
                               Eigen::VectorXd q) {
    for (int it = 0; it < 50; ++it) {
      const X3 X = tip_frame(arm, q);
      Vec6 e;
      e << target.p - X.p, log3(target.R * X.R.transpose());
      if (e.lpNorm<Eigen::Infinity>() < 1e-15) break;
      const Eigen::MatrixXd J = frame_jacobian(arm, X3{Mat3::Identity(), Vec3::Zero()}, q);
      q += J.fullPivLu().solve(e);
    }
    return q;
  }

  const SpatialSystemModel& m_;
  const ObjectTask<Spatial>& task_;
  std::vector<Eigen::VectorXd> q0_;
};

// --- §6, §6.1, §6.2: the three schemes --------------------------------------------------------
struct Formulation {
  const SpatialSystemModel* model;
  const ObjectTask<Spatial>* task;
  std::vector<JointVector> seeds;  // q_n of scheme 1's null-space term
  JointReference joint_reference;
};

// scheme 1: h_o = K_P e + K_D (Uᵀ v̄_s − Uᵀ J_s q̇),  e = pose_error(X̄_s, X_s)
// scheme 3: h_o = K_P Uᵀ J_s (q̄ − q) + K_D Uᵀ J_s (q̄̇ − q̇)
//           τ = J_sᵀ U h_o + g(q)   (schemes 1 and 3)
// scheme 2: τ = K_P (q̄ − q) + K_D (q̄̇ − q̇) + g(q)
// §6.1, schemes 1 and 3, arms with nq_i > 6: τ_i += (I − J_isᵀ (J_is J_isᵀ)⁻¹ J_is) τ_0,i,
//   τ_0 = k_n (q_n − q) − d_n q̇ (1),  k_n (q̄ − q) + d_n (q̄̇ − q̇) (3)
// §6.2: τ += J_sᵀ U (−w_a; 0),  w_a = (m g, (R_a c) × m g): each stick tip takes −w_a / N.
// Joint differences q̄ − q, q_n − q are wrapped (§10).
Eigen::VectorXd independent_torque(const Formulation& f, const ControllerParams& p, double t,
                                   const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
  const SpatialSystemModel& m = *f.model;
  const int n = m.n_arms();
  const std::vector<int> o = offsets(m);
  const Kinematics k = kinematics(m, q);
  auto J_times = [&](const Eigen::VectorXd& x) {  // J_s x, stacked 6N
    Eigen::VectorXd v(6 * n);
    for (int i = 0; i < n; ++i) {
      v.segment<6>(6 * i) = k.J_s[at(i)] * x.segment(o[at(i)], m.arms[at(i)].nq());
    }
    return v;
  };
  auto J_transpose_times = [&](const Eigen::VectorXd& h_s) {  // J_sᵀ h_s
    Eigen::VectorXd tau(q.size());
    for (int i = 0; i < n; ++i) {
      tau.segment(o[at(i)], m.arms[at(i)].nq()) = k.J_s[at(i)].transpose() * h_s.segment<6>(6 * i);
    }
    return tau;
  };
  Eigen::VectorXd qbar, dqbar, e_q, de_q;
  if (p.type != ControllerType::kObjectSpace) {
    f.joint_reference(t, qbar, dqbar);
    e_q = (qbar - q).unaryExpr([](double x) { return wrap(x); });
    de_q = dqbar - dq;
  }
  Eigen::VectorXd tau = k.g;
  if (p.type == ControllerType::kJointSpace) {
    tau += p.kp.cwiseProduct(e_q) + p.kd.cwiseProduct(de_q);
  } else {
    Eigen::VectorXd h_o;
    if (p.type == ControllerType::kObjectSpace) {
      const ArmReferences r = arm_references(m, *f.task, t);
      Eigen::VectorXd v_ref(6 * n);
      for (int i = 0; i < n; ++i) v_ref.segment<6>(6 * i) = r.V_s[at(i)];
      const Eigen::VectorXd e = pose_error(object_poses(r.X_s), object_poses(k.X_s));
      h_o = p.kp.cwiseProduct(e) + p.kd.cwiseProduct(u_transpose(v_ref) - u_transpose(J_times(dq)));
    } else {
      h_o = p.kp.cwiseProduct(u_transpose(J_times(e_q))) +
            p.kd.cwiseProduct(u_transpose(J_times(de_q)));
    }
    tau += J_transpose_times(u_times(h_o));
    for (int i = 0; i < n; ++i) {
      const int nq = m.arms[at(i)].nq();
      if (nq <= 6) continue;
      const Eigen::MatrixXd& J = k.J_s[at(i)];
      EXPECT_GT(Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues().minCoeff(), 1e-2)
          << "undamped (J Jᵀ)⁻¹ expected";
      const Eigen::VectorXd tau_0 =
          p.type == ControllerType::kObjectSpace
              ? Eigen::VectorXd(p.null_space_kp *
                                    (Eigen::VectorXd(f.seeds[at(i)]) - q.segment(o[at(i)], nq))
                                        .unaryExpr([](double x) { return wrap(x); }) -
                                p.null_space_kd * dq.segment(o[at(i)], nq))
              : Eigen::VectorXd(p.null_space_kp * e_q.segment(o[at(i)], nq) +
                                p.null_space_kd * de_q.segment(o[at(i)], nq));
      const Eigen::MatrixXd N_t =
          Eigen::MatrixXd::Identity(nq, nq) - J.transpose() * (J * J.transpose()).inverse() * J;
      tau.segment(o[at(i)], nq) += N_t * tau_0;
    }
  }
  if (p.weight_feedforward) {
    const double mass = m.rigid_object.inertia.mass;
    const Vec3 c = m.rigid_object.inertia.com;
    const Mat3 R_a = object_poses(k.X_s).R_a;
    Vec6 w_a;
    w_a << mass * m.gravity, (R_a * c).cross(mass * m.gravity);
    Eigen::VectorXd h_s(6 * n);
    for (int i = 0; i < n; ++i) h_s.segment<6>(6 * i) = -w_a / static_cast<double>(n);
    tau += J_transpose_times(h_s);
  }
  return tau;
}

// --- sampling ----------------------------------------------------------------------------------
const RunSpec& run_named(const Scenario& sc, const std::string& name) {
  for (const RunSpec& r : sc.runs) {
    if (r.name == name) return r;
  }
  throw std::invalid_argument("no run " + name);
}

struct Worst {
  double error = 0.0;  // max |τ − τ_independent|∞ [N·m]
  double scale = 0.0;  // max |τ − g|∞ [N·m]: the size of what is compared
};

// States near q_0: q = q_0 + 0.05 u, q̇ = 0.3 u, t uniform in [0, T], u ∈ [−1, 1].
Worst compare(const std::string& name, const SpatialControllerSetup& setup, const Formulation& f,
              const ControllerParams& p, const Eigen::VectorXd& q0, double T, int samples,
              unsigned seed) {
  auto c = make_configured_controller(setup, p);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Worst w;
  const Eigen::Index nq = q0.size();
  for (int s = 0; s < samples; ++s) {
    Eigen::VectorXd q = q0, dq(nq), tau(nq);
    for (Eigen::Index j = 0; j < nq; ++j) {
      q[j] += 0.05 * u(rng);
      dq[j] = 0.3 * u(rng);
    }
    const double t = 0.5 * T * (u(rng) + 1.0);
    EXPECT_EQ(c->update(t, q, dq, tau), Status::kOk);
    const Eigen::VectorXd expected = independent_torque(f, p, t, q, dq);
    w.error = std::max(w.error, (tau - expected).lpNorm<Eigen::Infinity>());
    w.scale = std::max(w.scale, (tau - kinematics(*f.model, q).g).lpNorm<Eigen::Infinity>());
  }
  std::printf("%-26s worst |τ − τ_indep| %.3g N·m, |τ − g| up to %.3g N·m\n", name.c_str(), w.error,
              w.scale);
  return w;
}

Eigen::VectorXd stacked(const std::vector<Eigen::VectorXd>& v) {
  Eigen::Index n = 0;
  for (const Eigen::VectorXd& x : v) n += x.size();
  Eigen::VectorXd out(n);
  n = 0;
  for (const Eigen::VectorXd& x : v) {
    out.segment(n, x.size()) = x;
    n += x.size();
  }
  return out;
}

struct RunBound {
  std::string run;
  double bound;  // on max |τ − τ_independent|∞ [N·m]
};

// Each run of `sc` against the formulation at 12 states around q_0 (q̄ from `reference`):
// |τ − τ_independent|∞ below the run's bound, and |τ − g| large (the states are off the
// reference, so the comparison is not of g with itself).
void expect_runs_match(const Scenario& sc, const JointReference& reference,
                       const Eigen::VectorXd& q0, const std::vector<RunBound>& runs) {
  const SpatialScenario& sp = *sc.spatial;
  const SpatialControllerSetup setup = sc.spatial_controller_setup();
  const Formulation f{&sp.model, &sp.task, sp.inversion.seeds, reference};
  unsigned seed = 7;
  for (const RunBound& r : runs) {
    const Worst w = compare(r.run, setup, f, run_named(sc, r.run).controller, q0,
                            sp.task.trajectory.duration(), 12, seed++);
    EXPECT_LT(w.error, r.bound) << r.run;
    EXPECT_GT(w.scale, 10.0) << r.run;
  }
}

// Error budget of the comparisons: each difference-Jacobian entry is off by ~ε/h ≈ 2e-10 (m or
// rad per rad); τ = J_sᵀ h_s sums 6 such entries per joint against wrenches |h| ≲ |τ − g| ≈ 300
// N, so ~4e-7 N·m at worst, 2 to 5e-8 typically; scheme 3 meets J_s twice (in h_o and in J_sᵀ).
// Scheme 2 on non-redundant arms sees only q̄̇ = J⁻¹ v̄ by differences: K_D |J⁻¹| 2e-10 |v̄|
// ≈ 40 · 10 · 2e-10 · 0.2 ≈ 2e-8 N·m.

// Catches a transposed relative rotation, arm 1's row of U as −h_r,1 instead of −Σ_k h_r,k, R_a not
// the Karcher mean.
TEST(IndependentController, ThreeArmsSchemesEqualTheDocsFormulation) {
  const Scenario sc = load_scenario(kScenarios + "three_arms.yaml");
  ASSERT_TRUE(sc.is_spatial());
  ASSERT_EQ(sc.n_arms(), 3);
  const SpatialScenario& sp = *sc.spatial;
  const NewtonReference ref(sp.model, sp.task, sp.inversion.seeds);
  // Measured 4.6e-8 (scheme 1), 4.0e-9 (2), 7.5e-8 (3) N·m; the budget above.
  expect_runs_match(
      sc, std::cref(ref), stacked(ref.start()),
      {{"object_space", 4e-7}, {"joint_space", 4e-8}, {"object_space_task_spec", 6e-7}});
}

// Redundant arms (the Pandas, nq_i = 7): q̄ is the planned reference of §5.4, a choice on each
// self-motion manifold that no closed formula fixes. It is read back from scheme 2 with unit
// gains (τ − g = q̄ − q for K_P = I, K_D = 0; q̄̇ − q̇ for K_P = 0, K_D = I) and checked against
// §5.4 by DualArmBoxReferenceIsTheTasksInverse below.
class ReadbackReference {
 public:
  ReadbackReference(const SpatialControllerSetup& setup, Eigen::VectorXd probe)
      : probe_(std::move(probe)) {
    const Eigen::Index nq = probe_.size();
    const Eigen::VectorXd one = Eigen::VectorXd::Ones(nq), zero = Eigen::VectorXd::Zero(nq);
    unit_p_ = make_configured_controller(setup, {ControllerType::kJointSpace, one, zero});
    unit_d_ = make_configured_controller(setup, {ControllerType::kJointSpace, zero, one});
    gravity_ = make_configured_controller(setup, {ControllerType::kGravity, {}, {}});
  }

  void operator()(double t, Eigen::VectorXd& qbar, Eigen::VectorXd& dqbar) const {
    const Eigen::Index nq = probe_.size();
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(nq);
    Eigen::VectorXd tp(nq), td(nq), tg(nq);
    EXPECT_EQ(unit_p_->update(t, probe_, zero, tp), Status::kOk);
    EXPECT_EQ(unit_d_->update(t, probe_, zero, td), Status::kOk);
    EXPECT_EQ(gravity_->update(t, probe_, zero, tg), Status::kOk);
    qbar = probe_ + (tp - tg);
    dqbar = td - tg;
  }

 private:
  Eigen::VectorXd probe_;
  std::shared_ptr<SpatialController> unit_p_, unit_d_, gravity_;
};

// Catches a wrong sign of the null-space term, a damped or weighted pseudo-inverse in N_i, the
// weight not shared by 1/N.
TEST(IndependentController, DualArmBoxSchemesWithNullSpaceAndFeedForwardEqualTheDoc) {
  const Scenario sc = load_scenario(kScenarios + "dual_arm_box.yaml");
  ASSERT_TRUE(sc.is_spatial());
  const SpatialScenario& sp = *sc.spatial;
  const SpatialControllerSetup setup = sc.spatial_controller_setup();
  const ReadbackReference ref(setup, stacked({Eigen::VectorXd(sp.inversion.seeds[0]),
                                              Eigen::VectorXd(sp.inversion.seeds[1])}));
  Eigen::VectorXd q0, dq0;
  ref(0.0, q0, dq0);
  for (const RunSpec& r : sc.runs) {
    const ControllerParams& p = r.controller;
    if (p.type != ControllerType::kJointSpace) {
      ASSERT_EQ(p.null_space_kp, 20.0) << r.name;
      ASSERT_EQ(p.null_space_kd, 5.0) << r.name;
    }
    ASSERT_EQ(p.weight_feedforward, r.name.ends_with("_ff")) << r.name;
  }
  // Schemes 1 and 3: the budget above (the null-space torques, ≲ 20 · 0.05 + 5 · 0.3 N·m, add
  // little); measured 5.7e-8 and 5.2e-8 (scheme 1, without and with feed-forward), 1.7e-7 and
  // 1.8e-7 (scheme 3) N·m. Scheme 2 reads q̄ back: round-off, ε |τ| ≈ 1e-13 (measured 7.4e-13
  // N·m), and with the feed-forward J_sᵀ (−w_a / 2) by differences, 6 · 2e-10 · 15 N ≈ 2e-8
  // (measured 2.6e-9 N·m).
  expect_runs_match(sc, std::cref(ref), q0,
                    {{"object_space", 5e-7},
                     {"joint_space", 5e-12},
                     {"object_space_task_spec", 1.5e-6},
                     {"object_space_ff", 5e-7},
                     {"joint_space_ff", 2e-8},
                     {"object_space_task_spec_ff", 1.5e-6}});
}

// Catches a planned q̄ off the hands' reference, a q̄̇ that is not J# v̄ (wrong rate, or a self-motion
// part at the knots).
TEST(IndependentController, DualArmBoxReferenceIsTheTasksInverse) {
  const Scenario sc = load_scenario(kScenarios + "dual_arm_box.yaml");
  const SpatialScenario& sp = *sc.spatial;
  ASSERT_EQ(sp.inversion.ik.objective, NullSpaceObjective::kNone);
  const ReadbackReference ref(
      sc.spatial_controller_setup(),
      stacked({Eigen::VectorXd(sp.inversion.seeds[0]), Eigen::VectorXd(sp.inversion.seeds[1])}));
  // Knots every h = T / ⌈T / 1 ms⌉ (§5.4); samples on knots and halfway between them.
  const double T = sp.task.trajectory.duration();
  const double h = T / std::ceil(T / 1e-3);
  double pose = 0.0, rate = 0.0, self_knot = 0.0, self_mid = 0.0;
  for (int s = 0; s < 24; ++s) {
    const bool mid = s % 2 == 1;
    const double t = (std::round((s / 2 + 0.3) * T / 12.0 / h) + (mid ? 0.5 : 0.0)) * h;
    Eigen::VectorXd qbar, dqbar;
    ref(t, qbar, dqbar);
    const ArmReferences r = arm_references(sp.model, sp.task, t);
    for (int i = 0; i < 2; ++i) {
      const ChainModel<Spatial>& arm = sp.model.arms[at(i)];
      const Eigen::VectorXd qi = qbar.segment(7 * i, 7), dqi = dqbar.segment(7 * i, 7);
      const X3 X = tip_frame(arm, qi);
      pose = std::max({pose, (X.p - r.X_hand[at(i)].p).norm(),
                       log3(r.X_hand[at(i)].R * X.R.transpose()).norm()});
      const Eigen::MatrixXd J = frame_jacobian(arm, X3{Mat3::Identity(), Vec3::Zero()}, qi);
      rate = std::max(rate, (J * dqi - r.V_hand[at(i)]).norm());
      const Eigen::MatrixXd P =
          Eigen::MatrixXd::Identity(7, 7) - J.transpose() * (J * J.transpose()).inverse() * J;
      double& self = mid ? self_mid : self_knot;
      self = std::max(self, (P * dqi).norm());
    }
  }
  std::printf(
      "planned reference: pose %.3g, J q̄̇ − v̄ %.3g, self-motion rate %.3g (knots), "
      "%.3g (between)\n",
      pose, rate, self_knot, self_mid);
  // On the pose: the solver's tolerance 1e-12 at the knots, the Hermite interpolant's O(h⁴)
  // between them; measured 2.9e-14 (m, rad). J q̄̇ = v̄ and, at the knots, no self-motion part
  // (q̄̇ = J# v̄): the difference Jacobian's 2e-10 times |q̄̇| ≲ 1; measured 2.4e-10 and 2.3e-10
  // rad/s. Between knots q̄̇ is the interpolant's derivative, whose self-motion part is the
  // knots' drift from the min-norm flow, O(h |q̈̄|) ≲ 3e-4 rad/s; measured 5.9e-7 rad/s.
  EXPECT_LT(pose, 3e-13);
  EXPECT_LT(rate, 2e-9);
  EXPECT_LT(self_knot, 2e-9);
  EXPECT_LT(self_mid, 5e-6);
}

// Four UR5e arms 90° apart on bases at different distances and heights, a plate with its centre
// of mass off the object origin, task grasps G_i ≠ I, a model that differs from the plant in
// mass, centre of mass and grasps, and gains that differ on every axis.
std::string four_arms_yaml() {
  const std::string urdf = kRobots + "ur5e.urdf";
  const double pi = kPi;
  const double theta[4] = {0.0, 0.5 * pi, pi, 1.5 * pi};
  const double radius[4] = {0.9, 0.88, 0.93, 0.9};
  const double height[4] = {0.0, 0.01, -0.012, 0.005};
  const double model_grasp[4] = {0.252, 0.251, 0.2535, 0.2525};
  auto pose = [](double x, double y, double z, double r, double p, double yaw) {
    char b[200];
    std::snprintf(b, sizeof b, "{xyz: [%.17g, %.17g, %.17g], rpy: [%.17g, %.17g, %.17g]}", x, y, z,
                  r, p, yaw);
    return std::string(b);
  };
  std::string yaml = "space: spatial\ngravity: [0.0, 0.0, -9.81]\narms:\n";
  const char* names[4] = {"arm_a", "arm_b", "arm_c", "arm_d"};
  for (int i = 0; i < 4; ++i) {
    yaml += std::string("  - {name: ") + names[i] + ", urdf: " + urdf + ", tip: tool0, base: " +
            pose(radius[i] * std::cos(theta[i]), radius[i] * std::sin(theta[i]), height[i], 0, 0,
                 theta[i] + pi) +
            ", seed: [0.21, -1.99, -1.54, -1.19, 1.57, 1.78]}\n";
  }
  yaml +=
      "object:\n  type: rigid\n  mass: 2.5\n  com: [0.01, -0.005, 0.002]\n"
      "  inertia: [0.02, 0.025, 0.04, 0.001, 0.0, 0.0]\n  grasps:\n";
  for (int i = 0; i < 4; ++i) {
    yaml += "    - " +
            pose(0.25 * std::cos(theta[i]), 0.25 * std::sin(theta[i]), 0.005, pi, 0, theta[i]) +
            "\n";
  }
  yaml +=
      "  grasp_stiffness: [5000, 4000, 6000, 100, 80, 120]\n"
      "  grasp_damping: [50, 40, 60, 2, 1.5, 2.5]\n"
      "  model:\n    mass: 2.6\n    com: [0.012, -0.004, 0.0]\n    grasps:\n";
  for (int i = 0; i < 4; ++i) {
    yaml += "      - " +
            pose(model_grasp[i] * std::cos(theta[i]), model_grasp[i] * std::sin(theta[i]), 0.005,
                 pi, 0.003 * i, theta[i]) +
            "\n";
  }
  yaml +=
      "task:\n  object:\n    start: {xyz: [0.01, -0.02, 0.3]}\n"
      "    waypoints:\n      - {xyz: [0.03, 0.01, 0.42], rpy: [0.06, -0.04, 0.12], duration: "
      "2.0}\n"
      "  grasps:\n    - {xyz: [0.003, 0.0, 0.0]}\n    - {xyz: [0.0, -0.002, 0.001], rpy: [0.02, "
      "0.0, 0.0]}\n    - {rpy: [0.0, 0.015, -0.01]}\n    - {xyz: [-0.001, 0.002, 0.0]}\n";
  yaml += "simulation:\n  duration: 2.5\n";
  std::string kp_o =
      "[3000, 2500, 3500, 300, 250, 350, 800, 700, 900, 80, 70, 90, 600, 850, 750, "
      "60, 85, 75, 900, 650, 800, 90, 65, 80]";
  std::string kd_o =
      "[400, 350, 450, 40, 35, 45, 100, 90, 110, 10, 9, 11, 80, 105, 95, 8, 10.5, "
      "9.5, 115, 85, 100, 11.5, 8.5, 10]";
  std::string kp_j = "[", kd_j = "[";
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 6; ++j) {
      kp_j += std::to_string(400 - 30 * j + 7 * i) + (i == 3 && j == 5 ? "]" : ", ");
      kd_j += std::to_string(40 - 3 * j + i) + (i == 3 && j == 5 ? "]" : ", ");
    }
  }
  yaml += "runs:\n  object_space: {controller: object_space, kp: " + kp_o + ", kd: " + kd_o +
          "}\n  joint_space: {controller: joint_space, kp: " + kp_j + ", kd: " + kd_j +
          "}\n  object_space_task_spec: {controller: object_space_task_spec, kp: " + kp_o +
          ", kd: " + kd_o + "}\n  object_space_ff: {controller: object_space, kp: " + kp_o +
          ", kd: " + kd_o + ", weight_feedforward: true}\n";
  return yaml;
}

// Catches U's 1/N hard-coded for fewer arms, reference stick tips without G_i, the moment (R_a c) ×
// m g mis-rotated.
TEST(IndependentController, FourArmsSchemesEqualTheDocsFormulation) {
  const Scenario sc = parse_scenario(four_arms_yaml(), "four_arms");
  ASSERT_EQ(sc.n_arms(), 4);
  ASSERT_EQ(sc.spatial->task.grasps.size(), 4u);
  const SpatialScenario& sp = *sc.spatial;
  const NewtonReference ref(sp.model, sp.task, sp.inversion.seeds);
  // Measured 3.6e-8 (scheme 1), 2.6e-9 (2), 5.0e-8 (3), 3.5e-8 (1 with feed-forward) N·m.
  expect_runs_match(sc, std::cref(ref), stacked(ref.start()),
                    {{"object_space", 3e-7},
                     {"joint_space", 2.5e-8},
                     {"object_space_task_spec", 5e-7},
                     {"object_space_ff", 3e-7}});
}

// three_arms.yaml with arm_a's base turned about x and y, arm_b's about x, arm_c's about y.
Scenario tilted_three_arms() {
  return load_scenario(
      kScenarios + "three_arms.yaml",
      {"arms[0].base={xyz: [0.9, 0.0, 0.0], rpy: [0.1, -0.08, 3.141592653589793]}",
       "arms[1].base={xyz: [-0.4499999999999998, 0.7794228634059949, 0.0], rpy: [0.15, 0.0, "
       "5.235987755982988]}",
       "arms[2].base={xyz: [-0.4499999999999998, -0.7794228634059949, 0.0], rpy: [0.0, -0.12, "
       "7.330382858376184]}"});
}

// Catches a base's roll or pitch dropped anywhere the controllers use the base (stick tips,
// Jacobians, q̄, g).
TEST(IndependentController, TiltedBasesSchemesEqualTheDocsFormulation) {
  const Scenario sc = tilted_three_arms();
  for (int i = 0; i < 3; ++i) {  // the bases are tilted: their z axes leave the vertical
    const Vec3 z = sc.spatial->model.arms[at(i)].base.R.col(2);
    EXPECT_GT(std::acos(z.z()), 0.09) << i;
  }
  const SpatialScenario& sp = *sc.spatial;
  const NewtonReference ref(sp.model, sp.task, sp.inversion.seeds);
  // Measured 4.8e-8 (scheme 1), 6.1e-9 (2), 7.0e-8 (3) N·m.
  expect_runs_match(
      sc, std::cref(ref), stacked(ref.start()),
      {{"object_space", 4e-7}, {"joint_space", 5e-8}, {"object_space_task_spec", 6e-7}});
}

// At rest at the task's start on the nominal grasp (q = q̄(0) by Newton, q̇ = 0, t = 0) every
// error and rate vanishes: each scheme commands τ = g(q).
// Catches a constant offset in the stick tips or references on tilted bases, a nonzero reference
// twist at t = 0.
TEST(IndependentController, TiltedBasesAtRestOnTheStartCommandGravityOnly) {
  const Scenario sc = tilted_three_arms();
  const SpatialScenario& sp = *sc.spatial;
  const SpatialControllerSetup setup = sc.spatial_controller_setup();
  const NewtonReference ref(sp.model, sp.task, sp.inversion.seeds);
  const Eigen::VectorXd q = stacked(ref.start());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(q.size());
  const Eigen::VectorXd g = kinematics(sp.model, q).g;
  for (const std::string name : {"object_space", "joint_space", "object_space_task_spec"}) {
    auto c = make_configured_controller(setup, run_named(sc, name).controller);
    Eigen::VectorXd tau(q.size());
    ASSERT_EQ(c->update(0.0, q, zero, tau), Status::kOk);
    const double d = (tau - g).lpNorm<Eigen::Infinity>();
    std::printf("%-24s at rest on the start: |τ − g| %.3g N·m (|g| %.3g)\n", name.c_str(), d,
                g.lpNorm<Eigen::Infinity>());
    // Newton and coop's solver each land on the pose to ~1e-15 m, rad, times K_P ≤ 3000 and
    // |J| ≲ 1: ~3e-12 N·m; measured 2.8e-13 (scheme 1), 2.7e-13 (2), 4.1e-13 (3) N·m.
    EXPECT_LT(d, 4e-12) << name;
    ASSERT_EQ(c->update(sp.task.trajectory.duration(), q, zero, tau), Status::kOk);
    EXPECT_GT((tau - g).lpNorm<Eigen::Infinity>(), 10.0) << name;  // the goal pulls
  }
}

}  // namespace
}  // namespace coop
