#pragma once
// The object-space form of simulate()'s recording (docs/output.md): columns named from the
// model, for a planar or spatial system of N arms holding an elastic, rigid or no object.
// Internal to simulator.cpp.

#include <fmt/format.h>

#include <Eigen/LU>
#include <stdexcept>
#include <string>
#include <vector>

#include "coop/arm/chain_algorithms.hpp"
#include "coop/cooperative/object_variables.hpp"
#include "coop/planning/object_task.hpp"
#include "coop/sim/plant.hpp"
#include "coop/sim/simulator.hpp"
#include "coop/spatial/motion.hpp"

namespace coop::internal {

template <class S>
constexpr bool kIsPlanar = S::kAngular == 1;

/// Suffixes of a point's coordinates and of a wrench's components.
template <class S>
std::vector<std::string> point_suffixes() {
  if constexpr (kIsPlanar<S>) {
    return {"x", "y"};
  } else {
    return {"x", "y", "z"};
  }
}
template <class S>
std::vector<std::string> wrench_suffixes() {
  if constexpr (kIsPlanar<S>) {
    return {"fx", "fy", "m"};  // the paper's names
  } else {
    return {"fx", "fy", "fz", "mx", "my", "mz"};
  }
}

/// h_r for two arms, h_r1 … h_r(N−1) beyond.
inline std::vector<std::string> internal_wrench_names(int n_arms) {
  if (n_arms == 2) return {"h_r"};
  std::vector<std::string> out;
  for (int k = 1; k < n_arms; ++k) out.push_back(fmt::format("h_r{}", k));
  return out;
}

template <class S>
void push_pose_columns(std::vector<std::string>& c, const std::string& suffix) {
  for (const std::string& a : point_suffixes<S>()) c.push_back(fmt::format("p_o{}_{}", suffix, a));
  if constexpr (kIsPlanar<S>) {
    c.push_back(fmt::format("phi_o{}", suffix));
  } else {
    for (const char* a : {"w", "x", "y", "z"}) c.push_back(fmt::format("quat_o{}_{}", suffix, a));
  }
}

template <class S>
void push_wrench_columns(std::vector<std::string>& c, const std::string& name) {
  for (const std::string& a : wrench_suffixes<S>()) c.push_back(fmt::format("{}_{}", name, a));
}

template <class S>
std::vector<std::string> object_space_columns(const SystemModelTpl<S>& plant,
                                              bool joint_reference = false) {
  std::vector<std::string> c{"t"};
  for (const char* prefix : {"q", "dq", "tau"}) {
    for (const ChainModel<S>& arm : plant.arms) {
      for (int k = 1; k <= arm.nq(); ++k) c.push_back(fmt::format("{}_{}_{}", prefix, arm.name, k));
    }
  }
  push_pose_columns<S>(c, "");
  if (plant.object_has_state()) {
    for (const std::string& a : point_suffixes<S>()) c.push_back("v_o_" + a);
    if constexpr (kIsPlanar<S>) {
      c.emplace_back("w_o");
    } else {
      for (const char* a : {"x", "y", "z"}) c.push_back(fmt::format("w_o_{}", a));
    }
  }
  push_pose_columns<S>(c, "_ref");
  c.emplace_back("e_p_o");
  c.emplace_back("e_R_o");
  const std::vector<std::string> internal = internal_wrench_names(plant.n_arms());
  for (const char* frame : {"", "_obj"}) {
    push_wrench_columns<S>(c, fmt::format("h_a{}", frame));
    for (const std::string& h : internal) push_wrench_columns<S>(c, h + frame);
  }
  for (const ChainModel<S>& arm : plant.arms) push_wrench_columns<S>(c, "h_" + arm.name);
  for (const ChainModel<S>& arm : plant.arms) push_wrench_columns<S>(c, "h_int_" + arm.name);
  for (const ChainModel<S>& arm : plant.arms) c.push_back("squeeze_" + arm.name);
  c.emplace_back("energy");
  if (joint_reference) {
    for (const ChainModel<S>& arm : plant.arms) {
      for (int k = 1; k <= arm.nq(); ++k) c.push_back(fmt::format("qbar_{}_{}", arm.name, k));
    }
  }
  return c;
}

/// One output row of the object-space form (object_space_columns()).
template <class S>
class ObjectSpaceRecorder {
 public:
  /// @throws std::invalid_argument without an object-space task in a spatial setup (the
  /// planar two-arm task of Eqs. (10)–(14) is converted, object_task_from()).
  /// @param q_ref the controller's joint reference at its last update
  ///        (ControllerTpl::last_joint_reference()), recorded as qbar_<arm>_<k>; null: none
  ObjectSpaceRecorder(const SimulationSetupTpl<S>& setup, Recording& rec,
                      const StackedJointVector* q_ref = nullptr)
      : setup_(setup),
        rec_(rec),
        data_(setup.plant),
        X_s_(static_cast<std::size_t>(setup.plant.n_arms())),
        qbar_(q_ref) {
    rec.form = RecordingForm::kObjectSpace;
    rec.columns = object_space_columns(setup.plant, q_ref != nullptr);
    if (setup.controller.task) {
      task_ = *setup.controller.task;
    } else if constexpr (kIsPlanar<S>) {
      task_ = object_task_from(setup.controller.reference.task, setup.controller.model);
    } else {
      throw std::invalid_argument("a spatial setup needs an object-space task (controller.task)");
    }
    U_inv_ = setup.plant.U.inverse();
  }

  void record(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& tau) {
    const SystemModelTpl<S>& plant = setup_.plant;
    const int n = plant.n_arms();
    const Eigen::Index nq = tau.size();
    std::vector<double>& v = rec_.values;
    v.push_back(t);
    v.insert(v.end(), x.data(), x.data() + 2 * nq);
    v.insert(v.end(), tau.data(), tau.data() + nq);
    const double energy = plant_energy(plant, data_, x, false);  // also runs plant_kinematics
    for (int i = 0; i < n; ++i) {
      const auto a = static_cast<std::size_t>(i);
      X_s_[a] = data_.arms[a].X_W_tip * plant.sticks[a];
    }
    // The object's pose: the rigid body's, else the absolute pose of Eq. (6) (plant's sticks).
    const bool rigid = plant.object_has_state();
    const Pose<S> X_o = rigid ? data_.X_WO : absolute_pose<S>(X_s_);
    push_pose(X_o);
    if (rigid) push(data_.V_O);
    const Pose<S> X_ref = evaluate(task_.trajectory, t).X;
    push_pose(X_ref);
    const typename S::Motion e = pose_difference(X_o, X_ref);
    v.push_back(e.template head<S::kLinear>().norm());
    v.push_back(e.template tail<S::kAngular>().norm());
    // docs/model.md §8: h_s, the hands' wrenches moved to the stick tips (the object centre),
    // and h_o = U⁻¹ h_s = (h_a; h_r,1; …; h_r,N−1).
    for (int i = 0; i < n; ++i) {
      const auto a = static_cast<std::size_t>(i);
      h_s_.template segment<S::kDim>(S::kDim * i) =
          shift_wrench<S>(data_.hand_wrenches[a], X_s_[a].p - data_.arms[a].X_W_tip.p);
    }
    h_o_.noalias() = U_inv_ * h_s_;
    push(h_o_);
    for (int k = 0; k < n; ++k) {
      const typename S::Motion h = h_o_.template segment<S::kDim>(S::kDim * k);
      typename S::Motion h_obj;
      h_obj.template head<S::kLinear>() = X_o.R.transpose() * h.template head<S::kLinear>();
      h_obj.template tail<S::kAngular>() =
          S::rotate(typename S::Rotation(X_o.R.transpose()),
                    typename S::Angular(h.template tail<S::kAngular>()));
      push(h_obj);
    }
    // Each hand's wrench on the object where a wrist sensor reads it: at the hand frame's origin
    // (the tip), world-aligned; what ControllerTpl::sense() gives.
    for (const typename S::Motion& h : data_.hand_wrenches) push(h);
    // docs/model.md §8: each arm's internal wrench, h_int,i = h_is − (1/N) Σ_j h_js (the rows of
    // U⁻¹; h_r,k = h_int,k+1), then its squeeze: the internal force along the line from the
    // object centre to the grasp point, f_int,i · u_i, tension positive.
    mean_.setZero();
    for (int i = 0; i < n; ++i) mean_ += h_s_.template segment<S::kDim>(S::kDim * i);
    mean_ /= static_cast<double>(n);
    for (int i = 0; i < n; ++i)
      push(typename S::Motion(h_s_.template segment<S::kDim>(S::kDim * i) - mean_));
    for (int i = 0; i < n; ++i) {
      const auto a = static_cast<std::size_t>(i);
      const typename S::Vector p_g =
          rigid ? data_.X_WO.act(plant.rigid_object.grasps[a].p) : data_.arms[a].X_W_tip.p;
      const typename S::Vector d = p_g - X_o.p;
      const typename S::Vector f =
          h_s_.template segment<S::kLinear>(S::kDim * i) - mean_.template head<S::kLinear>();
      const double length = d.norm();
      v.push_back(length > 0.0 ? f.dot(d) / length : 0.0);
    }
    v.push_back(energy);
    if (qbar_ != nullptr) push(*qbar_);
  }

 private:
  template <class Vec>
  void push(const Vec& m) {
    rec_.values.insert(rec_.values.end(), m.data(), m.data() + m.size());
  }

  void push_pose(const Pose<S>& X) {
    push(X.p);
    if constexpr (kIsPlanar<S>) {
      rec_.values.push_back(S::rotation_log(X.R)[0]);
    } else {
      Eigen::Quaterniond q(X.R);
      if (q.w() < 0.0) q.coeffs() = -q.coeffs();
      rec_.values.insert(rec_.values.end(), {q.w(), q.x(), q.y(), q.z()});
    }
  }

  const SimulationSetupTpl<S>& setup_;
  Recording& rec_;
  SystemDataTpl<S> data_;
  ObjectTask<S> task_;
  std::vector<Pose<S>> X_s_;
  const StackedJointVector* qbar_;
  StackedMotionMatrix<S> U_inv_;
  StackedMotion<S> h_s_ = StackedMotion<S>::Zero(S::kDim * static_cast<int>(X_s_.size()));
  StackedMotion<S> h_o_ = h_s_;
  typename S::Motion mean_ = S::Motion::Zero();
};

}  // namespace coop::internal
