"""coop.run's per-run metrics and coop.write_results, against the files `coop run` writes."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

import coop
from support import BUILD, PAPER, coop_cli, read_csv

SHORT = ["simulation.duration=1.0"]
DIVERGING = ["simulation.integrator=rk4", "simulation.step=0.001", "simulation.duration=0.01"]
RUNS = ["object_space", "joint_space", "object_space_task_spec"]


def set_args(overrides):
    return [a for o in overrides for a in ("--set", o)]


@pytest.fixture(scope="module")
def cli_folder(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli")
    coop_cli("run", PAPER, "--out", out, *set_args(SHORT))
    return out


@pytest.fixture(scope="module")
def results():
    return coop.run(coop.load_scenario(PAPER, SHORT))


def without_wall_time(entry):
    return {k: v for k, v in entry.items() if k != "wall_time"}


def test_run_carries_the_metrics_of_the_cli_summary(cli_folder, results):
    summary = json.loads((cli_folder / "summary.json").read_text())
    assert list(results) == RUNS == list(summary["runs"])
    for name, res in results.items():
        expected = summary["runs"][name]
        assert list(res["summary"]) == list(expected)
        assert without_wall_time(res["summary"]) == without_wall_time(expected), name
        assert res["summary"]["wall_time"] == res["stats"]["wall_time"] > 0.0
        assert res["name"] == name and res["controller"] == expected["controller"]
        assert res["failed"] is None and res["failed_at"] is None


def test_run_metrics_equal_values_recomputed_from_the_signals(results):
    for name, res in results.items():
        sig, s = res["signals"], res["summary"]
        h_r = np.column_stack([sig["h_r_fx"], sig["h_r_fy"], sig["h_r_m"]])
        err = np.hypot(sig["p_a_ref_x"] - sig["p_a_x"], sig["p_a_ref_y"] - sig["p_a_y"])
        assert s["h_r_initial"] == list(h_r[0])
        assert s["h_r_final"] == list(h_r[-1])
        assert s["h_r_peak_abs"] == list(np.max(np.abs(h_r), axis=0))
        assert s["h_r_final_force_norm"] == pytest.approx(np.hypot(*h_r[-1, :2]), rel=1e-15)
        assert s["tracking_error_rms"] == pytest.approx(np.sqrt(np.mean(err**2)), rel=1e-12)
        assert s["tracking_error_max"] == pytest.approx(np.max(err), rel=1e-15)
        assert s["rows"] == len(sig["t"]) == 1001
        for key in ("steps", "rejected_steps", "rhs_evaluations", "jacobians",
                    "decompositions"):
            assert s[key] == res["stats"][key], (name, key)
        assert s["steps"] > 0 and s["rhs_evaluations"] > s["steps"]


def test_written_folder_is_byte_identical_to_the_cli_folder(cli_folder, results, tmp_path):
    out = tmp_path / "py"
    written = coop.write_results(out, results)
    assert sorted(p.name for p in written) == sorted(
        [f"{r}.csv" for r in RUNS] + ["scenario.yaml", "summary.json"])
    for name in RUNS + ["scenario"]:
        file = f"{name}.csv" if name != "scenario" else "scenario.yaml"
        assert (out / file).read_bytes() == (cli_folder / file).read_bytes(), file
    mine = json.loads((out / "summary.json").read_text())
    cli = json.loads((cli_folder / "summary.json").read_text())
    for name in RUNS:
        assert without_wall_time(mine["runs"][name]) == without_wall_time(cli["runs"][name])
        assert mine["runs"][name]["wall_time"] == results[name]["stats"]["wall_time"]
        mine["runs"][name].pop("wall_time")
        cli["runs"][name].pop("wall_time")
    assert mine == cli
    assert sorted(p.name for p in out.iterdir()) == sorted(p.name for p in cli_folder.iterdir())


def test_a_folder_written_from_python_plots(results, tmp_path):
    out = tmp_path / "py"
    coop.write_results(out, results)
    proc = subprocess.run([sys.executable, "-m", "coop.plot", str(out), "--no-animation"],
                          capture_output=True, text=True, timeout=300,
                          env=dict(os.environ, PYTHONPATH=str(BUILD / "python"), MPLBACKEND="Agg"))
    assert proc.returncode == 0, proc.stderr
    stems = sorted(p.stem for p in (out / "figures").glob("*.png"))
    assert stems == sorted(["motion", "comparison", "tracking"] + [f"internal_{r}" for r in RUNS])
    assert (out / "report.html").is_file()
    from coop import figures
    fig = figures.comparison_figure(figures.load_runs(out))
    for name in RUNS:
        (line,) = [ln for ln in fig.axes[0].get_lines() if ln.get_label() == name]
        np.testing.assert_array_equal(line.get_ydata(), results[name]["signals"]["h_r_fx"])


def test_failed_runs_are_kept_and_written_as_the_cli_writes_them(tmp_path):
    cli = tmp_path / "cli"
    proc = coop_cli("run", PAPER, "--out", cli, *set_args(DIVERGING), check=False)
    assert proc.returncode == 3
    sc = coop.load_scenario(PAPER, DIVERGING)
    with pytest.raises(coop.SimulationError):
        coop.run(sc)
    results = coop.run(sc, on_failure="keep")
    assert list(results) == RUNS
    cli_summary = json.loads((cli / "summary.json").read_text())
    for name, res in results.items():
        assert res["failed"] == cli_summary["failed"][name]
        assert res["failed"].startswith(f"simulation diverged at t = {res['failed_at']:g} s")
        partial = read_csv(cli / f"{name}.partial.csv")
        assert res["summary"]["rows"] == len(partial["t"]) == len(res["signals"]["t"])
        assert res["signals"]["t"][-1] <= res["failed_at"]
    out = tmp_path / "py"
    coop.write_results(out, results)
    for name in RUNS:
        assert (out / f"{name}.partial.csv").read_bytes() == \
            (cli / f"{name}.partial.csv").read_bytes()
        assert not (out / f"{name}.csv").exists()
    assert json.loads((out / "summary.json").read_text()) == cli_summary


def test_results_of_coop_simulate_can_be_written(tmp_path, results):
    sc = coop.load_scenario(PAPER, SHORT)
    signals, stats = coop.simulate(sc.simulation_setup(), sc.runs[1].controller)
    coop.write_results(tmp_path, {"mine": {"signals": signals, "stats": stats,
                                           "controller": "joint_space"}}, sc)
    summary = json.loads((tmp_path / "summary.json").read_text())["runs"]["mine"]
    expected = results["joint_space"]["summary"]
    for key in ("h_r_final", "tracking_error_rms", "steps", "rows"):
        assert summary[key] == expected[key], key


def test_write_results_rejects_what_it_cannot_write(results, tmp_path):
    good = results["joint_space"]
    with pytest.raises(ValueError, match=r"results\['bad name'\]: a run name must match"):
        coop.write_results(tmp_path, {"bad name": good})
    signals = dict(good["signals"])
    del signals["h_r_fx"]
    with pytest.raises(ValueError, match=r"\['signals'\]: missing column\(s\) h_r_fx"):
        coop.write_results(tmp_path, {"x": {"signals": signals}})
    signals = dict(good["signals"])
    signals["energy"] = signals["energy"][:-1]
    with pytest.raises(ValueError, match=r"signals\['energy'\]: 1000 values, but 't' has 1001"):
        coop.write_results(tmp_path, {"x": {"signals": signals}})
    with pytest.raises(ValueError, match=r"\['form'\]: expected 'paper' or 'object_space'"):
        coop.write_results(tmp_path, {"x": {**good, "form": "planar"}})
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(ValueError, match="cannot create the results folder"):
        coop.write_results(blocker / "sub", results)
    with pytest.raises(ValueError, match="on_failure"):
        coop.run(results.scenario, on_failure="ignore")
