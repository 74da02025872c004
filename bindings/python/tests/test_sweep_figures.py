"""`coop plot DIR` on sweep folders: lines for one axis, heat maps for two, histograms for MC."""

from pathlib import Path

import coop
from support import PAPER, coop_cli

BASE = {"scenario": PAPER, "runs": ["joint_space", "object_space"],
        "set": ["simulation.duration=0.3"]}


def _plot(tmp_path, name, extra):
    out = tmp_path / name
    coop.sweep({**BASE, **extra}, out=out, as_frame=False)
    proc = coop_cli("plot", out)
    assert "report:" in proc.stdout
    report = (out / "report.html").read_text()
    assert "Parameter sweep" in report
    return out, report


def test_one_axis_draws_lines(tmp_path):
    out, report = _plot(tmp_path, "one", {"grid": {"object.length": [0.199, 0.2, 0.201]}})
    assert (out / "figures" / "sweep_lines.png").stat().st_size > 10000
    assert (out / "figures" / "sweep_lines.svg").is_file()
    assert report.count("<img") == 1


def test_two_axes_draw_a_heat_map_per_run(tmp_path):
    out, report = _plot(tmp_path, "two", {"grid": {"object.length": [0.199, 0.201],
                                                   "simulation.integrator": ["radau", "dopri5"]}})
    for run in BASE["runs"]:
        assert (out / "figures" / f"sweep_heat_{run}.png").is_file()
    assert report.count("<img") == 2


def test_monte_carlo_draws_histograms(tmp_path):
    out, _ = _plot(tmp_path, "mc", {"monte_carlo": {"samples": 6, "seed": 2, "parameters": {
        "object.length": {"distribution": "uniform", "low": 0.199, "high": 0.201}}}})
    assert (out / "figures" / "sweep_histograms.png").is_file()


def test_spatial_sweep_plots_its_own_internal_wrench_components(tmp_path):
    """An object-space scenario's sweep: one panel per metric column of sweep.csv, with the
    spatial components (h_r_fz …, h_r_mz …) and their units."""
    from coop.sweep_figures import _unit, metric_names
    out = tmp_path / "spatial"
    table = coop.sweep({"scenario": str(Path(PAPER).with_name("paper_spatial.yaml")),
                        "runs": ["joint_space"], "set": ["simulation.duration=0.3"],
                        "grid": {"object.length": [0.2, 0.201]}}, out=out, as_frame=False)
    names = metric_names(table)
    assert names[:6] == ["h_r_fx_T", "h_r_fy_T", "h_r_fz_T", "h_r_mx_T", "h_r_my_T", "h_r_mz_T"]
    # the components in the world and the object frame, the magnitudes of h_r and of each arm's
    # internal force (T, peak, RMS), the squeezes, tracking, settling and counters
    assert len(names) == 3 * 12 + 3 * 3 + 3 * 2 + 5
    assert names[6:8] == ["h_r_obj_fx_T", "h_r_obj_fy_T"]
    assert names[36:39] == ["h_r_f_T", "h_int_arm1_f_T", "h_int_arm2_f_T"]
    assert names[45:47] == ["squeeze_arm1_T", "squeeze_arm2_T"]
    assert (_unit("h_r_fz_peak"), _unit("h_r_mz_T"), _unit("tracking_max"),
            _unit("squeeze_arm2_min")) == (" [N]", " [N m]", " [m]", " [N]")
    proc = coop_cli("plot", out)
    assert "report:" in proc.stdout
    assert (out / "figures" / "sweep_lines.png").stat().st_size > 10000


def test_units_come_from_sweep_json_and_metrics_can_be_chosen(tmp_path):
    # sweep.json's metric_units names every metric column's unit (the figures read it, not the
    # names); coop plot --metrics draws the chosen panels only, and a pattern that matches
    # nothing exits 2 naming the metrics. Mutations caught: a unit list shifted by a column,
    # --metrics ignored.
    import json
    from coop.sweep_figures import _unit, metric_names, select_metrics
    out = tmp_path / "units"
    table = coop.sweep({**BASE, "grid": {"object.length": [0.199, 0.201],
                                         "simulation.integrator": ["radau", "dopri5"]}},
                       out=out, as_frame=False)
    meta = json.loads((out / "sweep.json").read_text())
    units = meta["metric_units"]
    assert list(units) == metric_names(table)
    assert (units["h_r_fx_T"], units["h_r_m_peak"], units["tracking_rms"],
            units["settling_time"], units["steps"]) == ("N", "N m", "m", "s", "count")
    assert _unit("h_r_m_rms_last", meta) == " [N m]" and _unit("steps", meta) == ""
    assert select_metrics(table, ["h_r_f*_T", "tracking_max"]) == [
        "h_r_fx_T", "h_r_fy_T", "tracking_max"]
    whole = (out / "figures" / "sweep_heat_joint_space.png")
    coop_cli("plot", out)
    all_size = whole.stat().st_size
    coop_cli("plot", out, "--metrics", "h_r_fx_T,tracking_max")
    assert whole.stat().st_size < 0.5 * all_size     # 2 panels instead of 14
    bad = coop_cli("plot", out, "--metrics", "nothing_*", check=False)
    assert bad.returncode == 2
    assert "nothing_* matches no metric of sweep.csv" in bad.stderr


def test_runs_with_health_findings_are_counted_and_listed(tmp_path):
    """A grid that tightens the tracking bound below the paper's error on one point: that
    point's two runs are listed under "Health findings" with their codes, the other's are not."""
    out, report = _plot(tmp_path, "health", {"grid": {"health.tracking_error": [1e-9, 1.0]}})
    table = coop.read_sweep_table(out / "sweep.csv")
    assert list(table["health"]) == ["tracking_error", "tracking_error", "ok", "ok"]
    assert "ok 4 (with health findings 2)" in report
    section = report[report.index("<h2>Health findings</h2>"):report.index("<h2>Sweep file")]
    assert section.count("<tr>") == 1 + 2  # the header and the two runs of point 0
    assert "<td>1e-09</td>" in section and "<td>1.0</td>" not in section


def test_an_object_space_sweep_draws_its_wrenches_by_magnitude_by_default():
    # Without --metrics, an object-space sweep (it has the force magnitudes …_f_T) draws them and
    # not every component in two frames (56 panels for dual_arm_box); "*" draws all; the paper's
    # form keeps every column. Mutation caught: the default filter applied to the paper's form,
    # or dropping the magnitudes with the components.
    import numpy as np
    from coop.sweep_figures import select_metrics
    fixed = ["index", "run", "status", "health", "failed_at", "reason"]
    spatial = ["h_r_fx_T", "h_r_obj_mz_peak", "h_r2_my_rms_last", "h_r_f_T", "h_int_a_f_peak",
               "squeeze_a_T", "tracking_max", "settling_time"]
    table = np.zeros(1, dtype=[(n, "f8") for n in fixed + spatial])
    assert select_metrics(table) == ["h_r_f_T", "h_int_a_f_peak", "squeeze_a_T", "tracking_max",
                                     "settling_time"]
    assert select_metrics(table, ["*"]) == spatial
    paper = ["h_r_fx_T", "h_r_m_peak", "tracking_max"]
    assert select_metrics(np.zeros(1, dtype=[(n, "f8") for n in fixed + paper])) == paper
