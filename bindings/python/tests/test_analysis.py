"""coop.analyze(): the same numbers as ``coop analyze``; errors; the figures and the report."""

import json
import math

import pytest

import coop
from coop import analysis_figures, report
from support import PAPER, coop_cli


def test_analyze_matches_the_cli(tmp_path):
    coop_cli("analyze", PAPER, "--run", "joint_space", "--at", "0,1", "--out", tmp_path / "cli")
    cli = json.loads((tmp_path / "cli" / "analysis.json").read_text())
    py = coop.analyze(PAPER, runs="joint_space", at=[0, 1], out=tmp_path / "py")
    assert list(py["runs"]) == ["joint_space"]
    for key in ("h_r", "q"):
        assert py["runs"]["joint_space"]["steady_state"][key] == \
            cli["runs"]["joint_space"]["steady_state"][key]
    assert py["runs"]["joint_space"]["max_step"] == cli["runs"]["joint_space"]["max_step"]
    written = json.loads((tmp_path / "py" / "analysis.json").read_text())
    assert written["runs"]["joint_space"]["gain_scale"] == py["runs"]["joint_space"]["gain_scale"]
    assert not list((tmp_path / "py").glob(".*.tmp"))


def test_analyze_takes_a_scenario_object_and_predicts_the_bias():
    sc = coop.load_scenario(PAPER)
    a = coop.analyze(sc, at=[0.0])
    assert list(a["runs"]) == ["object_space", "joint_space", "object_space_task_spec"]
    # docs/reproduction.md: the joint-space bias is about -57.6 N of compression; the
    # object-space schemes relax the object.
    assert a["runs"]["joint_space"]["steady_state"]["h_r"][0] < -50.0
    for run in ("object_space", "object_space_task_spec"):
        assert abs(a["runs"][run]["steady_state"]["h_r"][0]) < 1e-9
    assert all(r["steady_state"]["stable"] for r in a["runs"].values())


@pytest.mark.parametrize("kwargs, message", [
    ({"at": [5.0]}, "outside the horizon"),
    ({"period": 0.0}, "period"),
    ({"period": -1e-3}, "period"),
    ({"runs": ["nope"]}, "no run named 'nope'"),
])
def test_analyze_rejects_bad_input(kwargs, message):
    with pytest.raises(ValueError, match=message):
        coop.analyze(PAPER, **kwargs)


@pytest.fixture(scope="module")
def analysed(tmp_path_factory):
    folder = tmp_path_factory.mktemp("analysis")
    coop.analyze(PAPER, at=[0.0, 1.0], out=folder)
    return folder


def test_figures_and_report_section(analysed, tmp_path):
    assert analysis_figures.main([str(tmp_path)]) == 2  # no analysis.json
    assert analysis_figures.main([str(analysed)]) == 0
    for stem in analysis_figures.STEMS:
        assert (analysed / "figures" / f"{stem}.png").stat().st_size > 10000, stem
    assert math.isfinite(analysis_figures.load_analysis(analysed)["period"])
    section = "\n".join(analysis_figures.report_section(analysed))
    assert section.count("<img src=\"data:image/png;base64,") == 3
    assert "joint_space" in section
    summary = {"scenario": PAPER, "runs": {}}
    html = report.build_report(analysed, summary, {})
    assert "Analysis (coop analyze)" in html
    # Without the figures, the report has no analysis section.
    assert analysis_figures.report_section(tmp_path) == []
    assert "Analysis (coop analyze)" not in report.build_report(tmp_path, summary, {})


def test_plot_flag_writes_the_figures(tmp_path):
    coop.analyze(PAPER, runs=["object_space"], at=[0.0], out=tmp_path, plot=True)
    assert (tmp_path / "figures" / "analysis_periods.png").is_file()
