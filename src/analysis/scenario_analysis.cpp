#include "coop/analysis/scenario_analysis.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "coop/planning/kinematic_inversion.hpp"

namespace coop {

std::vector<double> default_instants(const Scenario& scenario) {
  const double horizon = scenario.simulation.duration;
  const double t_f = std::min(scenario.reference.task.absolute_position.duration, horizon);
  return {0.0, 0.5 * t_f, horizon};
}

void check_analysis_form(const Scenario& scenario) {
  if (scenario.is_object_space()) {
    throw std::invalid_argument(fmt::format(
        "{}: coop analyze takes the paper's planar two-arm form for now; this one is in the "
        "object-space form ({})",
        scenario.source, scenario.is_spatial() ? "space: spatial" : "task.object"));
  }
}

void validate_analysis_options(const Scenario& scenario, const AnalysisOptions& options) {
  const double horizon = scenario.simulation.duration;
  for (double t : options.instants) {
    if (!(t >= 0.0 && t <= horizon)) {
      throw std::invalid_argument(
          fmt::format("instant t = {:g} s is outside the horizon [0, {:g}] s "
                      "(simulation.duration)",
                      t, horizon));
    }
  }
  if (!(options.period > 0.0) || !std::isfinite(options.period)) {
    throw std::invalid_argument(
        fmt::format("period must be a finite number > 0 s, got {:g}", options.period));
  }
  if (options.path_samples < 2) {
    throw std::invalid_argument(
        fmt::format("path_samples must be at least 2, got {}", options.path_samples));
  }
}

namespace {

Eigen::VectorXd reference_state(const ControllerSetup& setup, JointReferenceData& ref, double t) {
  const Status s = compute_joint_reference(setup.model, setup.reference, ref, t);
  if (!ok(s) && s != Status::kDamped) {
    throw std::invalid_argument(
        fmt::format("the task reference cannot be inverted at t = {:g} s: {}", t, to_string(s)));
  }
  const int nq = setup.model.nq();
  Eigen::VectorXd x(2 * nq);
  x.head(nq) = ref.q_bar;
  x.tail(nq) = ref.dq_bar;
  return x;
}

std::vector<const OperatingPointAnalysis*> points_of(const RunAnalysis& r) {
  std::vector<const OperatingPointAnalysis*> out;
  for (const OperatingPointAnalysis& p : r.instants) out.push_back(&p);
  out.push_back(&r.at_steady_state);
  return out;
}

OperatingPointAnalysis analyze_point(const SystemModel& plant, Controller& controller, double t,
                                     const Eigen::VectorXd& x, const AnalysisOptions& options) {
  OperatingPointAnalysis p;
  p.t = t;
  p.linearization = linearize(plant, controller, t, x, options.linearization);
  p.spectrum = compute_spectrum(p.linearization.A);
  // The step bounds concern the decaying modes: a growing mode of the loop itself (e.g. the
  // object's compression at t = 0 against low gains) grows with any step (docs/analysis.md §3).
  std::vector<std::complex<double>> decaying;
  for (const std::complex<double>& l : p.spectrum.eigenvalues) {
    if (l.real() < 0.0) decaying.push_back(l);
  }
  p.euler_step = largest_stable_step(ExplicitMethod::kEuler, decaying);
  p.rk4_step = largest_stable_step(ExplicitMethod::kRk4, decaying);
  p.max_period = p.spectrum.stable
                     ? largest_stable_period({&p.linearization}, {p.linearization.K})
                     : std::numeric_limits<double>::quiet_NaN();
  return p;
}

RunAnalysis analyze_run(const Scenario& sc, const RunSpec& run, const AnalysisOptions& options,
                        const std::vector<double>& instants) {
  const ControllerSetup setup = sc.believed_by(run).controller_setup();
  const SystemModel& plant = sc.plant;
  const int nq = plant.nq();
  std::unique_ptr<Controller> controller = make_configured_controller(setup, run.controller);
  std::unique_ptr<Controller> gravity =
      make_configured_controller(setup, ControllerParams{ControllerType::kGravity, {}, {}});
  JointReferenceData ref(setup.model);
  RunAnalysis out;
  out.name = run.name;
  out.controller = run.controller;
  for (double t : instants) {
    out.instants.push_back(
        analyze_point(plant, *controller, t, reference_state(setup, ref, t), options));
  }
  out.steady_state_time = sc.simulation.duration;
  const Eigen::VectorXd x_end = reference_state(setup, ref, out.steady_state_time);
  out.steady_state = solve_equilibrium(plant, *controller, out.steady_state_time, x_end.head(nq),
                                       options.equilibrium);
  Eigen::VectorXd x_eq = Eigen::VectorXd::Zero(2 * nq);
  x_eq.head(nq) = out.steady_state.q;
  out.at_steady_state = analyze_point(plant, *controller, out.steady_state_time, x_eq, options);

  out.euler_step = out.rk4_step = out.max_period = std::numeric_limits<double>::infinity();
  for (const OperatingPointAnalysis* p : points_of(out)) {
    out.euler_step = std::min(out.euler_step, p->euler_step);
    out.rk4_step = std::min(out.rk4_step, p->rk4_step);
    if (!std::isnan(p->max_period)) out.max_period = std::min(out.max_period, p->max_period);
  }
  // The gain scale for the requested period, about the steady state (docs/analysis.md §4): the
  // scale found at the equilibrium of the paper's gains, then again at the equilibrium of the
  // suggested gains (the joint-space bias moves with K_P).
  const Equilibrium* eq = &out.steady_state;
  OperatingPointAnalysis scaled_point;
  double reference_scale = 1.0;
  const OperatingPointAnalysis* point = &out.at_steady_state;
  for (int pass = 0; pass < 2; ++pass) {
    const Eigen::MatrixXd K_g =
        controller_jacobian(*gravity, nq, point->t, point->linearization.x, options.linearization);
    // (S2) about this point: K(s) = K_g + (s / s_ref)(K(s_ref) − K_g)
    Linearization lin = point->linearization;
    lin.K = scaled_controller_jacobian(lin.K, K_g, 1.0 / reference_scale);
    GainScaleForPeriod g = gain_scale_for_period({&lin}, {K_g}, options.period);
    out.gains = g;
    if (pass == 1 || g.scale <= 0.0 || g.scale == 1.0) break;
    ControllerParams scaled = run.controller;
    scaled.kp *= g.scale;
    scaled.kd *= g.scale;
    std::unique_ptr<Controller> c = make_configured_controller(setup, scaled);
    const Equilibrium e = solve_equilibrium(plant, *c, out.steady_state_time, eq->q, options.equilibrium);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * nq);
    x.head(nq) = e.q;
    scaled_point.t = out.steady_state_time;
    scaled_point.linearization = linearize(plant, *c, out.steady_state_time, x, options.linearization);
    point = &scaled_point;
    reference_scale = g.scale;
  }
  out.kp = out.gains.scale * run.controller.kp;
  out.kd = out.gains.scale * run.controller.kd;
  return out;
}

}  // namespace

ScenarioAnalysis analyze_scenario(const Scenario& scenario, const std::vector<RunSpec>& runs,
                                  const AnalysisOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  check_analysis_form(scenario);
  validate_analysis_options(scenario, options);
  ScenarioAnalysis out;
  out.source = scenario.source;
  out.instants = options.instants.empty() ? default_instants(scenario) : options.instants;
  out.period = options.period;
  out.horizon = scenario.simulation.duration;
  out.motion_duration = scenario.reference.task.absolute_position.duration;
  for (const RunSpec& run : runs.empty() ? scenario.runs : runs) {
    out.runs.push_back(analyze_run(scenario, run, options, out.instants));
  }
  if (scenario.model.n_arms() == 2 && scenario.model.nq() >= 4) {
    const ControllerSetup setup = scenario.controller_setup();
    JointReferenceData ref(setup.model);
    SystemData data(setup.model);
    const double t_f = std::min(out.motion_duration, out.horizon);
    for (int k = 0; k < options.path_samples; ++k) {
      const double t = t_f * static_cast<double>(k) / static_cast<double>(options.path_samples - 1);
      const Eigen::VectorXd x = reference_state(setup, ref, t);
      out.path_times.push_back(t);
      out.manipulability.push_back(
          compute_manipulability(setup.model, data, x.head(setup.model.nq())));
      std::vector<Eigen::MatrixX2d> arms;
      for (int i = 0; i < setup.model.n_arms(); ++i) {
        const auto iu = static_cast<std::size_t>(i);
        const int n = setup.model.arms[iu].nq();
        Eigen::MatrixX2d P(n + 1, 2);
        for (int j = 0; j < n; ++j) {
          P.row(j) = data.arms[iu].X_W[static_cast<std::size_t>(j + 1)].p.transpose();
        }
        P.row(n) = data.arms[iu].X_W_tip.p.transpose();
        arms.push_back(P);
      }
      out.path_arms.push_back(std::move(arms));
    }
  }
  out.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

namespace {

using json = nlohmann::ordered_json;

// +∞ (no bound) as null, like every non-finite number in coop's JSON files.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json vector(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(number(v[i]));
  return a;
}

json mode_json(const Mode& m) {
  return {{"eigenvalue", {m.eigenvalue.real(), m.eigenvalue.imag()}},
          {"damping_ratio", number(m.damping_ratio)},
          {"natural_frequency", number(m.natural_frequency)},
          {"time_constant", number(m.time_constant)}};
}

json point_json(const OperatingPointAnalysis& p) {
  json ev = json::array();
  json zeta = json::array();
  for (const std::complex<double>& l : p.spectrum.eigenvalues) {
    ev.push_back({l.real(), l.imag()});
    zeta.push_back(number(make_mode(l).damping_ratio));
  }
  return {{"t", p.t},
          {"x", vector(p.linearization.x)},
          {"tau", vector(p.linearization.tau)},
          {"eigenvalues", ev},
          {"damping_ratios", zeta},
          {"slowest", mode_json(p.spectrum.slowest)},
          {"fastest", mode_json(p.spectrum.fastest)},
          {"stiffness_ratio", number(p.spectrum.stiffness_ratio)},
          {"stable", p.spectrum.stable},
          {"max_step", {{"euler", number(p.euler_step)}, {"rk4", number(p.rk4_step)}}},
          {"max_control_period", number(p.max_period)}};
}

json ellipse_json(const Ellipse& e) {
  return {{"major", number(e.major)}, {"minor", number(e.minor)}, {"angle", e.angle}};
}

}  // namespace

std::string to_analysis_json(const ScenarioAnalysis& a) {
  json runs = json::object();
  for (const RunAnalysis& r : a.runs) {
    json instants = json::array();
    for (const OperatingPointAnalysis& p : r.instants) instants.push_back(point_json(p));
    const Equilibrium& eq = r.steady_state;
    json steady = point_json(r.at_steady_state);
    steady["q"] = vector(eq.q);
    steady["h_r"] = vector(eq.wrenches.h_r);
    steady["h_a"] = vector(eq.wrenches.h_a);
    steady["h_r_object"] = vector(eq.wrenches.h_r_object);
    steady["residual"] = number(eq.residual);
    steady["iterations"] = eq.iterations;
    steady["converged"] = eq.converged;
    runs[r.name] = {
        {"controller", std::string(to_string(r.controller.type))},
        {"kp", vector(r.controller.kp)},
        {"kd", vector(r.controller.kd)},
        {"steady_state", steady},
        {"instants", instants},
        {"max_step", {{"euler", number(r.euler_step)}, {"rk4", number(r.rk4_step)}}},
        {"max_control_period", number(r.max_period)},
        {"gain_scale",
         {{"period", r.gains.period},
          {"spectral_radius", number(r.gains.spectral_radius)},
          {"stable", r.gains.spectral_radius < 1.0},
          {"max_scale", number(r.gains.max_scale)},
          {"scale", number(r.gains.scale)},
          {"spectral_radius_at_scale", number(r.gains.spectral_radius_at_scale)},
          {"kp", vector(r.kp)},
          {"kd", vector(r.kd)}}}};
  }
  json path = json::array();
  for (std::size_t k = 0; k < a.manipulability.size(); ++k) {
    const Manipulability& m = a.manipulability[k];
    json axes = json::array();
    for (int c = 0; c < 3; ++c) axes.push_back(vector(m.axes.col(c)));
    json arms = json::array();
    for (const Eigen::MatrixX2d& P : a.path_arms[k]) {
      json points = json::array();
      for (Eigen::Index r = 0; r < P.rows(); ++r) points.push_back({P(r, 0), P(r, 1)});
      arms.push_back(points);
    }
    path.push_back({{"t", a.path_times[k]},
                    {"arms", arms},
                    {"p_a", vector(m.p_a)},
                    {"singular_values", vector(m.singular_values)},
                    {"axes", axes},
                    {"sigma_min", number(m.sigma_min)},
                    {"condition", number(m.condition)},
                    {"volume", number(m.volume)},
                    {"task_sigma_min", number(m.task_sigma_min)},
                    {"task_condition", number(m.task_condition)},
                    {"velocity_ellipse", ellipse_json(m.velocity)},
                    {"force_ellipse", ellipse_json(m.force)}});
  }
  const json doc = {{"coop_version", COOP_VERSION},
                    {"scenario", a.source},
                    {"instants", a.instants},
                    {"period", a.period},
                    {"motion_duration", a.motion_duration},
                    {"horizon", a.horizon},
                    {"runs", runs},
                    {"manipulability", path},
                    {"wall_time", a.wall_time_s}};
  return doc.dump(2) + "\n";
}

namespace {

std::string seconds(double v) {
  if (std::isnan(v)) return "n/a";
  return std::isfinite(v) ? fmt::format("{:.3g}", v) : "none";
}

}  // namespace

std::string to_analysis_table(const ScenarioAnalysis& a) {
  std::string out;
  out += fmt::format("{:<24} {:>28}  {:>10} {:>10} {:>10}  {:>9}  {:>22}\n", "run",
                     "steady h_r [N, N, N m]", "rk4 h", "euler h", "ZOH T", "stiffness",
                     fmt::format("gain scale @ {:g} s", a.period));
  for (const RunAnalysis& r : a.runs) {
    const Vector3& h = r.steady_state.wrenches.h_r;
    out += fmt::format(
        "{:<24} ({:8.3f}, {:7.3f}, {:7.4f})  {:>10} {:>10} {:>10}  {:>9.3g}  {:>10.3g} (max {:.3g})\n",
        r.name, h.x(), h.y(), h.z(), seconds(r.rk4_step), seconds(r.euler_step),
        seconds(r.max_period), r.at_steady_state.spectrum.stiffness_ratio, r.gains.scale,
        r.gains.max_scale);
    for (const OperatingPointAnalysis& p : r.instants) {
      out += fmt::format(
          "  t = {:<6g} slowest λ = {:.4g}{:+.4g}i (ζ {:.3g})  fastest λ = {:.4g}{:+.4g}i  "
          "rk4 h {}  ZOH T {}{}\n",
          p.t, p.spectrum.slowest.eigenvalue.real(), p.spectrum.slowest.eigenvalue.imag(),
          p.spectrum.slowest.damping_ratio, p.spectrum.fastest.eigenvalue.real(),
          p.spectrum.fastest.eigenvalue.imag(), seconds(p.rk4_step), seconds(p.max_period),
          p.spectrum.stable ? "" : "  UNSTABLE");
    }
  }
  if (!a.manipulability.empty()) {
    double lo = std::numeric_limits<double>::infinity();
    double cond = 0.0;
    for (const Manipulability& m : a.manipulability) {
      lo = std::min(lo, m.sigma_min);
      cond = std::max(cond, m.condition);
    }
    out += fmt::format("manipulability along the path ({} samples): min σ_min {:.4g}, max "
                       "condition number {:.4g}\n",
                       a.manipulability.size(), lo, cond);
  }
  return out;
}

}  // namespace coop
