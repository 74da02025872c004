// coop inspect: the arm chain coop makes of a URDF file.

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "cli.hpp"
#include "coop/arm/chain_algorithms.hpp"
#include "coop/arm/planar_chain.hpp"
#include "coop/arm/urdf.hpp"
#include "coop/planning/chain_ik_search.hpp"

namespace coop::cli {

namespace {

std::string number(double x) { return std::isinf(x) ? "none" : fmt::format("{:g}", x); }

// "a, b, c", at most 10 names, then "... (N in all)".
std::string names_of(const std::vector<std::string>& names, const char* separator = ", ") {
  constexpr std::size_t kShown = 10;
  const auto n = static_cast<std::ptrdiff_t>(std::min(names.size(), kShown));
  const std::vector<std::string> shown(names.begin(), names.begin() + n);
  std::string out = fmt::format("{}", fmt::join(shown, separator));
  if (names.size() > kShown) out += fmt::format("{}... ({} in all)", separator, names.size());
  return out;
}

std::string vector3(const Eigen::Vector3d& v) {
  return fmt::format("({:g}, {:g}, {:g})", v.x(), v.y(), v.z());
}

const char* joint_type(coop::JointType type) {
  switch (type) {
    case coop::JointType::kRevolute: return "revolute";
    case coop::JointType::kContinuous: return "continuous";
    case coop::JointType::kPrismatic: return "prismatic";
  }
  return "?";
}

// Prints the chain that load_urdf() makes of the file: joints, bodies, total mass, reach.
int inspect_command(const std::string& file, const std::string& base, const std::string& tip,
                    const std::string& at) {
  coop::UrdfOptions options;
  options.base = base;
  options.tip = tip;
  coop::UrdfInfo info;
  const coop::ChainModel<coop::Spatial> model = coop::load_urdf(file, options, &info);
  fmt::print("{}: robot '{}', chain {} -> {}, {} moving joint{}\n", file, info.robot, info.base,
             info.tip, model.nq(), model.nq() == 1 ? "" : "s");
  std::size_t name_width = 4;
  for (const auto& j : model.joints) name_width = std::max(name_width, j.name.size());
  fmt::print(
      "joints (axis in the joint frame; position [rad] or [m], velocity [rad/s] or [m/s], "
      "effort [N m] or [N], damping [N m s/rad] or [N s/m], friction [N m] or [N]):\n");
  for (std::size_t k = 0; k < model.joints.size(); ++k) {
    const auto& j = model.joints[k];
    const std::string position =
        j.type == coop::JointType::kContinuous
            ? std::string("unlimited")
            : fmt::format("[{}, {}]", number(j.limits.lower), number(j.limits.upper));
    fmt::print(
        "  {:>2} {:<{}}  {:<10}  axis {}  position {}  velocity {}  effort {}  damping {:g}"
        "  friction {:g}\n",
        k + 1, j.name, name_width, joint_type(j.type), vector3(j.axis), position,
        number(j.limits.velocity), number(j.limits.effort), j.damping, j.friction);
  }
  fmt::print(
      "bodies (links merged into each; centre of mass in the body frame, the frame of its "
      "joint):\n");
  std::vector<std::string> names;
  std::size_t body_width = 4;
  for (const auto& links : info.body_links) {
    names.push_back(names_of(links, " + "));
    body_width = std::max(body_width, names.back().size());
  }
  for (std::size_t k = 0; k < model.bodies.size(); ++k) {
    const auto& b = model.bodies[k];
    fmt::print("  {:>2} {:<{}}  mass {:.9g} kg  com ({:.9g}, {:.9g}, {:.9g}) m\n", k + 1, names[k],
               body_width, b.mass, b.com.x(), b.com.y(), b.com.z());
  }
  fmt::print("total mass: {:.9g} kg (the moving bodies)\n", coop::total_mass(model));
  if (!info.fixed_to_base.empty()) {
    fmt::print("fixed to the base (do not move, not in the dynamics): {}\n",
               names_of(info.fixed_to_base));
  }
  if (!info.ignored.empty()) {
    fmt::print("not part of the chain (behind moving joints off the path): {}\n",
               names_of(info.ignored));
  }
  fmt::print(
      "reach: {:g} m (the sum of the distances between successive joint origins and from the "
      "last joint to the tip, plus each prismatic joint's travel: how far from joint 1 the tip "
      "can be)\n",
      coop::chain_reach(model));
  if (!at.empty()) {
    const std::vector<double> values = parse_numbers(at, "--at", "joint positions [rad or m]");
    if (static_cast<int>(values.size()) != model.nq()) {
      throw BadInput(
          fmt::format("{}: --at: expected {} joint positions (one per moving joint), "
                      "got {}",
                      file, model.nq(), values.size()));
    }
    const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(values.data(), model.nq());
    coop::ChainData<coop::Spatial> data(model);
    coop::forward_kinematics(model, data, q);
    const Eigen::Matrix3d& R = data.X_W_tip.R;
    const Eigen::Vector3d& p = data.X_W_tip.p;
    // URDF's rpy: R = R_z(y) R_y(p) R_x(r)
    const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
    const double roll = std::atan2(R(2, 1), R(2, 2));
    const double yaw = std::atan2(R(1, 0), R(0, 0));
    const Eigen::Quaterniond quat(R);
    fmt::print("tip at q = ({}), in the base link's frame:\n", fmt::join(values, ", "));
    fmt::print("  position ({:.9g}, {:.9g}, {:.9g}) m, {:.6g} m from joint 1\n", p.x(), p.y(),
               p.z(), (p - coop::chain_reach_origin(model)).norm());
    fmt::print(
        "  rpy ({:.9g}, {:.9g}, {:.9g}) rad; quaternion (w, x, y, z) ({:.9g}, {:.9g}, "
        "{:.9g}, {:.9g})\n",
        roll + 0.0, pitch + 0.0, yaw + 0.0, quat.w() + 0.0, quat.x() + 0.0, quat.y() + 0.0,
        quat.z() + 0.0);  // + 0.0: no "-0"
    const auto [joint, margin] = coop::nearest_joint_limit(model, q);
    if (joint < 0) {
      fmt::print("  no joint has position limits\n");
    } else {
      const auto& j = model.joints[static_cast<std::size_t>(joint)];
      fmt::print("  nearest limit: {} at {:g} {} from its {} limit{}\n", j.name, margin,
                 j.type == coop::JointType::kPrismatic ? "m" : "rad",
                 q[joint] - j.limits.lower <= j.limits.upper - q[joint] ? "lower" : "upper",
                 margin < 0.0 ? " (beyond it)" : "");
    }
  }
  return kExitOk;
}

}  // namespace

Command add_inspect(CLI::App& app) {
  struct Args {
    std::string robot, tip, base, at;
  };
  auto a = std::make_shared<Args>();
  CLI::App* inspect = app.add_subcommand("inspect", "print the arm chain of a URDF file");
  inspect->add_option("robot", a->robot, "robot file (URDF)")->required();
  inspect->add_option("--tip", a->tip, "tip link (default: the only leaf link)");
  inspect->add_option("--base", a->base, "base link (default: the URDF's root link)");
  inspect->add_option("--at", a->at,
                      "comma-separated joint positions [rad or m]: print the tip pose there and "
                      "the joint nearest its limit");
  return {inspect, [a] { return inspect_command(a->robot, a->base, a->tip, a->at); }};
}

}  // namespace coop::cli
