#pragma once
// coop.Arm: a spatial chain with its workspace and gravity (expose_chain.cpp binds it; a spatial
// scenario's arms are returned as such).

#include <Eigen/Core>
#include <stdexcept>
#include <string>

#include "coop/arm/chain_algorithms.hpp"

namespace coop::python {

/// A URDF chain with its workspace and gravity: the Python object behind coop.Arm.
class SpatialArm {
 public:
  SpatialArm(ChainModel<Spatial> model, const Eigen::Vector3d& gravity)
      : model_(std::move(model)), data_(model_), gravity_(gravity) {}

  int nq() const { return model_.nq(); }
  const ChainModel<Spatial>& model() const { return model_; }
  const Eigen::Vector3d& gravity() const { return gravity_; }

  Eigen::MatrixXd mass_matrix(const Eigen::VectorXd& q) {
    kinematics(q);
    return crba(model_, data_);
  }
  Eigen::VectorXd bias(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
    kinematics(q);
    check(dq, "dq");
    return compute_bias(model_, data_, dq, gravity_);
  }
  Eigen::VectorXd gravity_torques(const Eigen::VectorXd& q) {
    kinematics(q);
    return compute_gravity(model_, data_, gravity_);
  }
  Eigen::VectorXd forward_dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                                   const Eigen::VectorXd& tau) {
    kinematics(q);
    check(dq, "dq");
    check(tau, "tau");
    return coop::forward_dynamics(model_, data_, dq, tau, gravity_);
  }
  Eigen::Matrix4d tip_pose(const Eigen::VectorXd& q) {
    kinematics(q);
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topLeftCorner<3, 3>() = data_.X_W_tip.R;
    T.topRightCorner<3, 1>() = data_.X_W_tip.p;
    return T;
  }
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& q) {
    kinematics(q);
    return compute_tip_jacobian(model_, data_);
  }

 private:
  void check(const Eigen::VectorXd& v, const char* what) const {
    if (v.size() != model_.nq()) {
      throw std::invalid_argument(std::string(what) +
                                  " must have size nq = " + std::to_string(model_.nq()) + ", got " +
                                  std::to_string(v.size()));
    }
  }
  void kinematics(const Eigen::VectorXd& q) {
    check(q, "q");
    forward_kinematics(model_, data_, q);
  }

  ChainModel<Spatial> model_;
  ChainData<Spatial> data_;
  Eigen::Vector3d gravity_;
};

}  // namespace coop::python
