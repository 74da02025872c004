"""coop.plot on object-space folders (spatial runs, N arms): coop.object_figures and the report.

Every figure is checked against the CSV written by the real CLI, read here with the csv module;
the torque limits against the URDF's <limit effort>, read here with ElementTree.
"""

import html.parser
import math
import os
import pathlib
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
BUILD = pathlib.Path(os.environ.get("COOP_BUILD_DIR", ROOT / "build"))
PYDIR = BUILD / "python"
if (PYDIR / "coop").is_dir() and str(PYDIR) not in sys.path:
    sys.path.insert(0, str(PYDIR))

from coop import figures, object_figures, plot  # noqa: E402
from support import coop_cli, read_csv  # noqa: E402

THREE_ARMS_RUNS = ["object_space", "joint_space", "object_space_task_spec"]


def _plotted(tmp_path_factory, scenario, duration, runs=None):
    out = tmp_path_factory.mktemp(scenario)
    args = ["run", ROOT / "scenarios" / f"{scenario}.yaml", "--out", out, "--set",
            f"simulation.duration={duration}"]
    for run in runs or []:
        args += ["--run", run]
    coop_cli(*args)
    env = dict(os.environ, PYTHONPATH=str(PYDIR), MPLBACKEND="Agg")
    proc = subprocess.run([sys.executable, "-m", "coop.plot", str(out)], env=env,
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    return out


@pytest.fixture(scope="module")
def three_arms(tmp_path_factory):
    """three_arms.yaml over 0.2 s (its three runs), plotted by the CLI."""
    return _plotted(tmp_path_factory, "three_arms", 0.2)


@pytest.fixture(scope="module")
def planar(tmp_path_factory):
    """redundant_planar.yaml (planar, object-space form) over 0.2 s, plotted by the CLI."""
    return _plotted(tmp_path_factory, "redundant_planar", 0.2)


def _lines(ax):
    return [line for line in ax.get_lines() if len(line.get_xdata()) > 2]


def test_every_figure_and_the_report_are_written(three_arms):
    stems = (["tracking", "comparison", "external"]
             + [f"internal_{r}" for r in THREE_ARMS_RUNS]
             + [f"torques_{r}" for r in THREE_ARMS_RUNS])
    for stem in stems:
        for ext in ("png", "svg"):
            assert (three_arms / "figures" / f"{stem}.{ext}").stat().st_size > 10_000, stem
    text = (three_arms / "report.html").read_text()
    assert text.count("<img src=\"data:image/png;base64,") == len(stems)
    assert "Cooperative control of 3 arms" in text

    class Cells(html.parser.HTMLParser):
        rows, cell = [], None

        def handle_starttag(self, tag, attrs):
            if tag == "tr":
                self.rows.append([])
            elif tag in ("td", "th"):
                self.cell = ""

        def handle_data(self, data):
            if self.cell is not None:
                self.cell += data

        def handle_endtag(self, tag):
            if tag in ("td", "th"):
                self.rows[-1].append(self.cell)
                self.cell = None

    parser = Cells()
    parser.feed(text)
    header, body = parser.rows[0], parser.rows[1:]
    assert [row[0] for row in body] == [f"{r}{r}" for r in THREE_ARMS_RUNS]  # name, controller
    # |f_r1(T)| and peak |f_r2| of each run in the table: the norms of the CSV's h_r1 force at
    # the last sample and of h_r2's largest over the run (4 significant digits).
    end, peak = header.index("|fr1(T)|[N]"), header.index("peak |fr2|[N]")
    for run, row in zip(THREE_ARMS_RUNS, body):
        csv = read_csv(three_arms / f"{run}.csv")
        expected = math.sqrt(sum(csv[f"h_r1_f{a}"][-1] ** 2 for a in "xyz"))
        assert float(row[end].replace("\u2212", "-")) == pytest.approx(expected, rel=1e-3)
        largest = np.max(np.sqrt(sum(csv[f"h_r2_f{a}"] ** 2 for a in "xyz")))
        assert float(row[peak]) == pytest.approx(largest, rel=1e-3)
        # each arm's squeeze at T (docs/model.md §8), "arm_a 1.234arm_b …" once the <br> go
        cell = row[header.index("squeeze(T) per arm[N, tension +]")]
        for arm in ("arm_a", "arm_b", "arm_c"):
            value = float(cell.split(arm + " ")[1].split("arm_")[0].replace("\u2212", "-"))
            assert value == pytest.approx(csv[f"squeeze_{arm}"][-1], rel=1e-3)


def test_internal_figure_holds_each_component_of_each_internal_wrench(three_arms):
    summary = figures.load_summary(three_arms)
    wrenches = object_figures.internal_wrenches(summary)
    assert [name for name, _ in wrenches] == ["h_r1", "h_r2"]
    runs = object_figures.load_runs(three_arms, THREE_ARMS_RUNS, summary)
    csv = read_csv(three_arms / "joint_space.csv")
    fig = object_figures.internal_figure(runs["joint_space"], wrenches)
    panels = fig.axes[:4]  # rows h_r1, h_r2; columns force, moment
    for (name, _), row in zip(wrenches, (panels[0:2], panels[2:4])):
        for ax, part in zip(row, ("fx fy fz", "mx my mz")):
            lines = _lines(ax)
            assert len(lines) == 3
            for line, component in zip(lines, part.split()):
                np.testing.assert_array_equal(line.get_xdata(), csv["t"])
                np.testing.assert_array_equal(line.get_ydata(), csv[f"{name}_{component}"])
    title = fig._suptitle.get_text()
    assert "h_r2(t = 0.2 s) = (" in title
    assert figures._num(csv["h_r2_mz"][-1], 4) in title


def test_comparison_figure_draws_the_norms_of_every_run(three_arms):
    summary = figures.load_summary(three_arms)
    wrenches = object_figures.internal_wrenches(summary)
    runs = object_figures.load_runs(three_arms, THREE_ARMS_RUNS, summary)
    fig = object_figures.comparison_figure(runs, wrenches)
    for k, (name, _) in enumerate(wrenches):
        for ax, parts in zip(fig.axes[2 * k:2 * k + 2], ("fx fy fz", "mx my mz")):
            lines = _lines(ax)
            assert len(lines) == len(THREE_ARMS_RUNS)
            for line, run in zip(lines, THREE_ARMS_RUNS):
                csv = read_csv(three_arms / f"{run}.csv")
                norm = np.sqrt(sum(csv[f"{name}_{c}"] ** 2 for c in parts.split()))
                np.testing.assert_allclose(line.get_ydata(), norm, rtol=1e-15, atol=0)
                assert line.get_color() == runs[run].colour


def test_tracking_figure_and_its_title_come_from_the_pose_errors(three_arms):
    runs = object_figures.load_runs(three_arms, THREE_ARMS_RUNS)
    fig = object_figures.tracking_figure(runs)
    csvs = {r: read_csv(three_arms / f"{r}.csv") for r in THREE_ARMS_RUNS}
    for ax, column in zip(fig.axes[:2], ("e_p_o", "e_R_o")):
        for line, run in zip(_lines(ax), THREE_ARMS_RUNS):
            drawn = line.get_ydata()
            values = csvs[run][column] * 1e3
            positive = values > 0
            np.testing.assert_array_equal(drawn[positive], values[positive])
            assert np.all(np.isnan(drawn[~positive]))
    worst = max(THREE_ARMS_RUNS, key=lambda r: csvs[r]["e_p_o"].max())
    title = fig._suptitle.get_text()
    assert (f"largest position error: {figures._num(csvs[worst]['e_p_o'].max() * 1e3, 3)} mm "
            f"({worst}," in title)


def _urdf_efforts(path):
    root = ET.parse(path).getroot()
    return {j.get("name"): float(j.find("limit").get("effort"))
            for j in root.iter("joint") if j.find("limit") is not None}


def test_torque_figure_is_tau_over_the_urdf_effort_limit(three_arms):
    # three_arms.yaml: each arm a UR5e (robots/ur5e.urdf), joints in chain order.
    efforts = list(_urdf_efforts(ROOT / "robots" / "ur5e.urdf").values())[:6]
    csv = read_csv(three_arms / "object_space.csv")
    summary = figures.load_summary(three_arms)
    runs = object_figures.load_runs(three_arms, ["object_space"], summary)
    data = runs["object_space"]
    import coop
    limits = coop.load_scenario(str(three_arms / "scenario.yaml"), []).effort_limits
    assert limits == [efforts] * 3
    fig = object_figures.torques_figure(data, list(zip(data.arm_names, limits)),
                                        summary["runs"]["object_space"])
    for ax, arm in zip(fig.axes[:3], data.arm_names):
        lines = _lines(ax)
        assert len(lines) == 6
        for k, line in enumerate(lines, start=1):
            np.testing.assert_array_equal(line.get_ydata(),
                                          csv[f"tau_{arm}_{k}"] / efforts[k - 1])
        assert sorted(line.get_ydata()[0] for line in ax.get_lines()
                      if len(line.get_xdata()) == 2) == [-1.0, 1.0]
    peak = summary["runs"]["object_space"]["peak_torque_over_limit"]
    assert f"largest demanded |\u03c4| / \u03c4_max: {figures._num(peak['ratio'], 3)}" in \
        fig._suptitle.get_text()


def test_torque_figure_draws_a_prismatic_joint_in_newtons(three_arms):
    # Without effort limits the efforts are drawn as they are: N·m for a revolute joint, N for a
    # prismatic one. The shipped arms are revolute; the labels of a prismatic joint are checked
    # on the same data, declared prismatic. Mutation caught: every axis labelled N·m.
    summary = figures.load_summary(three_arms)
    data = object_figures.load_runs(three_arms, ["object_space"], summary)["object_space"]
    no_limits = [(arm, [float("inf")] * 6) for arm in data.arm_names]
    kinds = [[False] * 6, [True] * 6, [False, True, False, False, False, False]]
    fig = object_figures.torques_figure(data, no_limits, prismatic=kinds)
    labels = [ax.get_ylabel() for ax in fig.axes[:3]]
    assert labels[0].endswith(r"$\tau_k$ [N$\cdot$m]")
    assert labels[1].endswith("$f_k$ [N]")
    assert labels[2].endswith(r"$\tau_k$ [N$\cdot$m], joint 2 [N]")
    import coop
    sc = coop.load_scenario(str(three_arms / "scenario.yaml"), [])
    assert sc.prismatic_joints == [[False] * 6] * 3


def test_planar_object_space_runs_split_force_and_moment(planar):
    summary = figures.load_summary(planar)
    wrenches = object_figures.internal_wrenches(summary)
    assert wrenches == [("h_r", ["fx", "fy", "m"])]
    runs = object_figures.load_runs(planar, None, summary)
    data = runs["joint_space"]
    csv = read_csv(planar / "joint_space.csv")
    fig = object_figures.internal_figure(data, wrenches)
    force, moment = (_lines(ax) for ax in fig.axes[:2])
    assert [list(line.get_ydata()) for line in force] == [list(csv["h_r_fx"]),
                                                          list(csv["h_r_fy"])]
    assert [list(line.get_ydata()) for line in moment] == [list(csv["h_r_m"])]
    # The 4R arms have no effort limits: torques in N·m.
    fig = object_figures.torques_figure(data, list(zip(data.arm_names, [[math.inf] * 4] * 2)))
    np.testing.assert_array_equal(_lines(fig.axes[0])[2].get_ydata(),
                                  csv[f"tau_{data.arm_names[0]}_3"])
    assert "N$\\cdot$m" in fig.axes[0].get_ylabel()


def test_a_csv_without_the_pose_errors_is_refused_naming_the_file(three_arms, tmp_path,
                                                                  capsys):
    folder = tmp_path  # as deep as the original: the scenario's relative URDF paths hold
    shutil.copytree(three_arms, folder, dirs_exist_ok=True)
    path = folder / "joint_space.csv"
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    keep = [i for i, name in enumerate(header) if name != "e_R_o"]
    path.write_text("\n".join(",".join(row.split(",")[i] for i in keep) for row in lines) + "\n")
    assert plot.main([str(folder)]) == 2
    err = capsys.readouterr().err
    assert str(path) in err and "e_R_o" in err
