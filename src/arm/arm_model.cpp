#include "coop/arm/arm_model.hpp"

#include "coop/arm/planar_chain.hpp"

#include <fmt/format.h>

#include <optional>

#include <cmath>
#include <stdexcept>
#include <string>

namespace coop {

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}
}  // namespace

void ArmModel::validate() const {
  const std::string who = "arm '" + name + "': ";
  require(!links.empty(), who + "needs at least one link");
  require(nq() <= kMaxJoints, who + "has " + std::to_string(nq()) + " links, at most " +
                                  std::to_string(kMaxJoints) + " are supported");
  require(base.allFinite(), who + "base must be finite");
  for (int k = 0; k < nq(); ++k) {
    const Link& l = links[static_cast<std::size_t>(k)];
    const std::string lk = who + "link " + std::to_string(k + 1) + ": ";
    require(std::isfinite(l.length) && l.length > 0.0, lk + "length must be > 0");
    require(std::isfinite(l.mass) && l.mass > 0.0, lk + "mass must be > 0");
    require(std::isfinite(l.inertia) && l.inertia > 0.0, lk + "inertia must be > 0");
    require(std::isfinite(l.damping) && l.damping >= 0.0, lk + "damping must be >= 0");
    require(std::isfinite(l.com) && l.com >= 0.0 && l.com <= l.length,
            lk + "com must lie in [0, length]");
  }
}

ChainModel<Planar> to_chain(const ArmModel& arm) {
  ChainModel<Planar> chain;
  chain.name = arm.name;
  chain.base = planar_pose(arm.base.x(), arm.base.y(), arm.base.z());
  double previous_length = 0.0;
  for (std::size_t k = 0; k < arm.links.size(); ++k) {
    const Link& link = arm.links[k];
    ChainJoint<Planar> joint;
    joint.name = fmt::format("{}_joint{}", arm.name, k + 1);
    joint.type = JointType::kContinuous;
    joint.placement = Pose<Planar>::translation(Planar::Vector(previous_length, 0.0));
    joint.damping = link.damping;
    chain.joints.push_back(joint);
    chain.bodies.push_back({link.mass, Planar::Vector(link.com, 0.0),
                            Planar::AngularInertia(link.inertia)});
    previous_length = link.length;
  }
  chain.tip = Pose<Planar>::translation(Planar::Vector(previous_length, 0.0));
  return chain;
}

ArmModel to_arm_model(const ChainModel<Planar>& chain) {
  const std::optional<StraightLinks> links = straight_links(chain);
  if (!links) throw std::invalid_argument("to_arm_model: the chain's links are not straight");
  ArmModel arm;
  arm.name = chain.name;
  arm.base = links->base;
  for (int k = 0; k < chain.nq(); ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const Inertia<Planar>& b = chain.bodies[ku];
    if (std::abs(b.com.y()) > 1e-12) {
      throw std::invalid_argument("to_arm_model: a centre of mass off the link axis");
    }
    arm.links.push_back({links->lengths[k], b.com.x(), b.mass, b.I_c(0, 0),
                         chain.joints[ku].damping});
  }
  return arm;
}

ArmModel::operator ChainModel<Planar>() const { return to_chain(*this); }

}  // namespace coop
