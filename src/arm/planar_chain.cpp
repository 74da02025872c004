#include "coop/arm/planar_chain.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace coop {

namespace {

double angle(const Planar::Rotation& R) { return std::atan2(R(1, 0), R(0, 0)); }

// |R − I| and |p_y| below this count as exact: URDF and scenario numbers are decimal.
constexpr double kExact = 1e-12;

bool is_identity(const Planar::Rotation& R) {
  return (R - Planar::Rotation::Identity()).cwiseAbs().maxCoeff() <= kExact;
}

bool revolute(const ChainJoint<Planar>& j) { return j.type != JointType::kPrismatic; }

}  // namespace

double tip_angle_offset(const ChainModel<Planar>& model) {
  double theta = angle(model.base.R);
  for (const ChainJoint<Planar>& j : model.joints) theta += angle(j.placement.R);
  return theta + angle(model.tip.R);
}

Vector3 tip_pose(const ChainModel<Planar>& model, const ChainData<Planar>& data, double theta_0,
                 const Eigen::Ref<const Eigen::VectorXd>& q) {
  // φ = θ_0 + Σ_{revolute k} q_k: rotations about z add (docs/model.md §1)
  double phi = theta_0;
  for (int k = 0; k < model.nq(); ++k) {
    if (revolute(model.joints[static_cast<std::size_t>(k)])) phi += q[k];
  }
  return {data.X_W_tip.p.x(), data.X_W_tip.p.y(), phi};
}

std::optional<StraightLinks> straight_links(const ChainModel<Planar>& model) {
  const int n = model.nq();
  StraightLinks out;
  out.lengths.resize(n);
  for (int k = 0; k < n; ++k) {
    const ChainJoint<Planar>& j = model.joints[static_cast<std::size_t>(k)];
    if (!revolute(j)) return std::nullopt;
    if (k == 0) continue;
    // joint k+1 at (ℓ_k, 0) in body k
    if (!is_identity(j.placement.R) || std::abs(j.placement.p.y()) > kExact ||
        !(j.placement.p.x() > 0.0)) {
      return std::nullopt;
    }
    out.lengths[k - 1] = j.placement.p.x();
  }
  if (!is_identity(model.tip.R) || std::abs(model.tip.p.y()) > kExact ||
      !(model.tip.p.x() > 0.0)) {
    return std::nullopt;
  }
  out.lengths[n - 1] = model.tip.p.x();
  const Pose<Planar> first = model.base * model.joints.front().placement;
  out.base << first.p.x(), first.p.y(), angle(model.base.R) + angle(model.joints.front().placement.R);
  return out;
}

template <class S>
double chain_reach(const ChainModel<S>& model) {
  double reach = 0.0;
  for (int k = 0; k < model.nq(); ++k) {
    const ChainJoint<S>& j = model.joints[static_cast<std::size_t>(k)];
    if (k > 0) reach += j.placement.p.norm();
    if (j.type == JointType::kPrismatic) {
      reach += std::max(std::abs(j.limits.lower), std::abs(j.limits.upper));
    }
  }
  return reach + model.tip.p.norm();
}

template double chain_reach(const ChainModel<Planar>&);
template double chain_reach(const ChainModel<Spatial>&);

template <class S>
typename S::Vector chain_reach_origin(const ChainModel<S>& model) {
  if (model.joints.empty()) return model.base.p;
  return model.base.act(model.joints.front().placement.p);
}

template Planar::Vector chain_reach_origin(const ChainModel<Planar>&);
template Spatial::Vector chain_reach_origin(const ChainModel<Spatial>&);

namespace {

// A spatial rotation about z, as the planar rotation it is; throws otherwise.
Planar::Rotation planar_rotation(const Spatial::Rotation& R, const std::string& what) {
  const bool about_z = std::abs(R(0, 2)) <= kExact && std::abs(R(1, 2)) <= kExact &&
                       std::abs(R(2, 0)) <= kExact && std::abs(R(2, 1)) <= kExact &&
                       std::abs(R(2, 2) - 1.0) <= kExact;
  if (!about_z) {
    throw std::invalid_argument(fmt::format(
        "{} is not a rotation about z (its z axis is ({:.6g}, {:.6g}, {:.6g})): the chain does "
        "not move in the x-y plane",
        what, R(0, 2), R(1, 2), R(2, 2)));
  }
  return Planar::rotation_exp(Planar::Angular(std::atan2(R(1, 0), R(0, 0))));
}

Pose<Planar> planar_pose_of(const Pose<Spatial>& X, const std::string& what) {
  return {planar_rotation(X.R, what), X.p.head<2>()};
}

}  // namespace

ChainModel<Planar> to_planar(const ChainModel<Spatial>& model) {
  model.validate();
  ChainModel<Planar> out;
  out.name = model.name;
  out.base = planar_pose_of(model.base, fmt::format("arm '{}': the base", model.name));
  for (std::size_t k = 0; k < model.joints.size(); ++k) {
    const ChainJoint<Spatial>& j = model.joints[k];
    const std::string who = fmt::format("arm '{}': joint '{}'", model.name, j.name);
    ChainJoint<Planar> p;
    p.name = j.name;
    p.type = j.type;
    p.placement = planar_pose_of(j.placement, who + "'s placement");
    p.limits = j.limits;
    p.damping = j.damping;
    p.friction = j.friction;
    if (j.type == JointType::kPrismatic) {
      if (std::abs(j.axis.z()) > kExact) {
        throw std::invalid_argument(
            fmt::format("{} slides along ({:g}, {:g}, {:g}), out of the x-y plane", who,
                        j.axis.x(), j.axis.y(), j.axis.z()));
      }
      p.axis = j.axis.head<2>().normalized();
    } else if (std::abs(j.axis.z() - 1.0) > kExact) {
      throw std::invalid_argument(fmt::format(
          "{} turns about ({:g}, {:g}, {:g}); a planar arm needs every revolute axis along +z "
          "(for -z, flip the axis and the sign of the joint's angle)",
          who, j.axis.x(), j.axis.y(), j.axis.z()));
    }
    out.joints.push_back(p);
    const Inertia<Spatial>& b = model.bodies[k];
    // Rotation about z: the body's inertia about its centre of mass along the z axis.
    out.bodies.push_back({b.mass, b.com.head<2>(), Planar::AngularInertia(b.I_c(2, 2))});
  }
  out.tip = planar_pose_of(model.tip, fmt::format("arm '{}': the tip", model.name));
  out.validate();
  return out;
}

}  // namespace coop
