#pragma once
/// @file
/// The paper's planar revolute arm as a list of links (`links:` in a scenario), and its chain.

#include <string>
#include <vector>

#include "coop/arm/chain_model.hpp"
#include "coop/core/types.hpp"

namespace coop {

/// One rigid link of a planar revolute chain, from joint k to joint k+1.
struct Link {
  double length = 0.0;   ///< ℓ_k [m], joint k to joint k+1 (or to the tip).
  double com = 0.0;      ///< ℓ_ck [m], joint k to the link's centre of mass, on the link axis.
  double mass = 0.0;     ///< m_k [kg].
  double inertia = 0.0;  ///< I_k [kg·m²], about the centre of mass.
  double damping = 0.0;  ///< d_k [N·m·s/rad], viscous friction of joint k (plant only).
};

/// A planar serial chain of revolute joints fixed to the world at `base`.
///
/// Joint k's angle is relative to link k−1 (link 0 is the base x axis, rotated by base(2)).
/// The tip of the last link is the end effector (contact point).
struct ArmModel {
  std::string name;
  Vector3 base = Vector3::Zero();  ///< (x, y, angle) of the base in the world frame [m, m, rad].
  std::vector<Link> links;         ///< From base to tip; 1 ≤ size ≤ kMaxJoints.

  int nq() const { return static_cast<int>(links.size()); }

  /// Throws std::invalid_argument if the model is not physically meaningful
  /// (no links, too many links, non-positive length/mass/inertia, negative damping, com outside
  /// [0, length]).
  void validate() const;

  /// The chain of these links, to_chain(*this): an ArmModel is a way to write a planar chain, so
  /// it converts wherever a ChainModel<Planar> is expected.
  operator ChainModel<Planar>() const;  // NOLINT(google-explicit-constructor)
};

/// The planar arm as a chain of revolute joints about z (docs/model.md §2): joint k sits at the
/// tip of link k−1 (translation (ℓ_{k−1}, 0)), body k has mass m_k, centre of mass (ℓ_ck, 0) and
/// inertia I_k about it, the tip is (ℓ_n, 0) in the last body, the base is (x, y, angle).
ChainModel<Planar> to_chain(const ArmModel& arm);

/// The link description of a planar chain with straight links (straight_links()) and centres of
/// mass on the link axes: the inverse of to_chain().
/// @throws std::invalid_argument for any other chain.
ArmModel to_arm_model(const ChainModel<Planar>& chain);

}  // namespace coop
