// A control law of one's own through coop's results pipeline (docs/own-controller.md).
//
//   own_controller [SCENARIO] [OUT_DIR]
//
// The law is scheme 2 (control in joint space, the scenario's `joint_space` run) plus the wrist
// sensors' load fed back through each arm's Jacobian, τ_i += J_iᵀ h_i: h_i is the wrench hand
// i exerts on the object (ControllerTpl::sense()), and the plant's arm feels −J_iᵀ h_i
// (docs/model.md §2), so each arm tracks q̄(t) as if it carried nothing. The program runs the
// scenario's `joint_space` run and this law, writes both to OUT_DIR as `coop run --out` does
// (CSV, summary.json with each run's health verdict, scenario.yaml), and prints each run's
// verdict; `coop plot OUT_DIR` then draws them side by side. Exit code 0 when both completed.

#include <coop/arm/chain_algorithms.hpp>
#include <coop/io/results_folder.hpp>
#include <coop/io/scenario.hpp>
#include <coop/sim/simulator.hpp>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace {

class LoadCompensated final : public coop::SpatialController {
 public:
  // Setup: may allocate and throw.
  void configure(const coop::SpatialControllerSetup& setup,
                 const coop::ControllerParams& params) override {
    model_ = setup.model;
    data_ = std::make_unique<coop::SpatialSystemData>(model_);
    scheme_2_ = coop::make_configured_controller(setup, params);
    h_.assign(static_cast<std::size_t>(model_.n_arms()), coop::Spatial::Motion::Zero());
  }

  bool senses_wrenches() const noexcept override { return true; }

  void sense(const std::vector<coop::Spatial::Motion>& hand_wrenches) noexcept override {
    for (std::size_t i = 0; i < h_.size(); ++i) h_[i] = hand_wrenches[i];
  }

  // The real-time path: no allocation, no throw.
  coop::Status update(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& dq,
                      Eigen::Ref<Eigen::VectorXd> tau) noexcept override {
    const coop::Status status = scheme_2_->update(t, q, dq, tau);
    coop::compute_tip_kinematics(model_, *data_, q);
    for (int i = 0; i < model_.n_arms(); ++i) {
      const auto iu = static_cast<std::size_t>(i);
      // τ_i += J_iᵀ h_i, J_i the tip Jacobian (world-aligned at the tip, where h_i is read)
      tau.segment(model_.joint_offset(i), model_.arms[iu].nq()).noalias() +=
          coop::compute_tip_jacobian(model_.arms[iu], data_->arms[iu]).transpose() * h_[iu];
    }
    return status;
  }

  coop::ControllerType type() const override { return coop::ControllerType::kJointSpace; }
  // scheme 2's joint reference, recorded as qbar_<arm>_<k>
  const coop::StackedJointVector* last_joint_reference() const noexcept override {
    return scheme_2_->last_joint_reference();
  }

 private:
  coop::SpatialSystemModel model_;
  std::unique_ptr<coop::SpatialSystemData> data_;
  std::unique_ptr<coop::SpatialController> scheme_2_;
  std::vector<coop::Spatial::Motion> h_;
};

const coop::RunSpec& find_run(const coop::Scenario& sc, const std::string& name) {
  for (const coop::RunSpec& r : sc.runs) {
    if (r.name == name) return r;
  }
  throw std::invalid_argument(sc.source + ": no run named '" + name + "'");
}

}  // namespace

int main(int argc, char** argv) try {
  const std::string file = argc > 1 ? argv[1] : COOP_EXAMPLE_DUAL_ARM_BOX;
  const std::string out_dir = argc > 2 ? argv[2] : "results/own_controller";

  const coop::Scenario sc = coop::load_scenario(file);
  if (!sc.is_spatial()) throw std::invalid_argument(sc.source + ": expected a spatial scenario");
  const coop::SpatialSimulationSetup setup = sc.spatial_simulation_setup();
  const coop::RunSpec& scheme_2 = find_run(sc, "joint_space");

  coop::ResultsFolder folder(out_dir, &sc);
  int failed = 0;
  const auto record = [&](const std::string& name, const std::string& controller,
                          coop::SpatialController& law) {
    coop::SimulationStats stats;
    try {
      const coop::Recording rec = coop::simulate(setup, law, &stats);
      const coop::RunSummary& s = folder.add(name, controller, rec, stats);
      std::printf("%s: %s\n", name.c_str(),
                  s.health->ok() ? "healthy" : s.health->findings.front().what.c_str());
    } catch (const coop::SimulationError& e) {
      folder.add_failure(name, e.what(), e.partial());
      std::printf("%s: stopped: %s\n", name.c_str(), e.what());
      ++failed;
    }
  };
  const std::unique_ptr<coop::SpatialController> builtin =
      coop::make_configured_controller(setup.controller, scheme_2.controller);
  record("joint_space", "joint_space", *builtin);
  LoadCompensated own;
  own.configure(setup.controller, scheme_2.controller);
  record("load_compensated", "load_compensated", own);
  folder.finish();
  std::printf("wrote %zu run(s) and summary.json to %s\n", folder.summaries().size(),
              out_dir.c_str());
  return failed == 0 ? 0 : 3;
} catch (const std::exception& e) {
  std::fprintf(stderr, "own_controller: %s\n", e.what());
  return 2;
}
