"""A control law of one's own through the results pipeline, and the own-loop API on every form
(docs/own-controller.md, docs/python.md): spatial and N-arm scenarios give their plant, arms,
object, initial state, controllers and simulations; a Python callable runs through the same
recording, summary and health verdict as the built-in schemes."""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import coop
from coop import figures

from support import BUILD, ROOT, read_csv

BOX = str(ROOT / "scenarios" / "dual_arm_box.yaml")
THREE = str(ROOT / "scenarios" / "three_arms.yaml")
PLANAR = str(ROOT / "scenarios" / "redundant_planar.yaml")


def box(duration=0.3):
    return coop.load_scenario(BOX, [f"simulation.duration={duration}"])


def test_a_spatial_scenario_gives_its_system():
    # Mutation caught: the planar (empty) fields returned for a spatial file.
    sc = box()
    assert isinstance(sc.plant, coop.SpatialSystemModel)
    assert sc.plant.nq == 14 and sc.plant.n_arms == 2
    assert [a.name for a in sc.arms] == ["left", "right"]
    assert all(isinstance(a, coop.Arm) and a.nq == 7 for a in sc.arms)
    assert sc.arms[0].limits.shape == (7, 4)
    assert isinstance(sc.object, coop.SpatialRigidObjectModel)
    assert sc.object.mass == 3.0
    np.testing.assert_array_equal(np.diag(sc.object.inertia), [0.0125, 0.025, 0.0325])
    # the controllers' model has the file's object.model grasps, the plant its grasps
    assert sc.object.grasps[0][0, 3] == -0.1
    assert sc.model.object.grasps[0][0, 3] == -0.102
    # x = (q, q̇, p_o, quaternion, body twist): 14 + 14 + 7 + 6
    assert sc.plant.state_size == 41
    x0 = coop.initial_state(sc.simulation_setup())
    assert x0.shape == (41,)
    three = coop.load_scenario(THREE)
    assert three.n_arms == 3 and len(three.arms) == 3
    assert three.plant.nq == sum(a.nq for a in three.arms)


def test_the_static_start_carries_the_box():
    # Physical invariant: at the static start the object's acceleration is zero (its weight is
    # carried by the grasps), the arms start at rest. Mutation caught: a state vector laid out
    # otherwise (q̇ and the twist swapped), the relaxed start.
    sc = box()
    setup = sc.simulation_setup()
    x0 = coop.initial_state(setup)
    nq = sc.plant.nq
    assert np.all(x0[nq:2 * nq] == 0.0)
    q = x0[2 * nq + 3:2 * nq + 7]
    assert abs(np.linalg.norm(q) - 1.0) < 1e-12
    dx = coop.plant_derivative(sc.plant, x0, np.zeros(nq))
    # the object's twist rate: Newton's residual, measured 3e-10 m/s²
    assert np.max(np.abs(dx[-6:])) < 1e-8
    # without the grasps' support the box would fall at g: the test can fail
    setup.object_start = coop.ObjectStart.relaxed
    assert np.max(np.abs(coop.plant_derivative(sc.plant, coop.initial_state(setup),
                                               np.zeros(nq))[-6:])) > 1e-3


def test_simulate_and_controller_on_a_spatial_setup_are_the_runs():
    # coop.simulate(SpatialSimulationSetup) and coop.Controller(SpatialControllerSetup) are the
    # scenario's runs, value for value. Mutation caught: another setup or controller.
    sc = box(0.1)
    ran = coop.run(sc, ["object_space"])["object_space"]
    signals, stats = coop.simulate(sc.simulation_setup(), sc.runs[0].controller)
    assert signals.keys() == ran["signals"].keys()
    for k, v in signals.items():
        np.testing.assert_array_equal(v, ran["signals"][k], err_msg=k)
    assert stats["steps"] == ran["stats"]["steps"]
    ctl = coop.Controller(sc.controller_setup(), sc.runs[0].controller)
    x0 = coop.initial_state(sc.simulation_setup())
    tau = ctl.update(0.0, x0[:14], x0[14:28])
    np.testing.assert_array_equal(tau, [ran["signals"][c][0] for c in ran["signals"]
                                        if c.startswith("tau_")])
    with pytest.raises(ValueError, match="object-space form"):
        coop.analyze(sc)


def law_of(sc, run):
    ctl = coop.Controller(sc.controller_setup(), run.controller)
    seen = []

    def law(t, q, dq, wrenches):
        seen.append((t, np.array(wrenches)))
        return ctl.update(t, q, dq)

    return law, seen


@pytest.mark.parametrize("path, overrides, run", [
    (BOX, ["simulation.duration=0.2"], "joint_space"),                        # sampled, rigid
    (PLANAR, ["simulation.duration=0.1"], None),                              # continuous, planar
    (THREE, ["simulation.duration=0.02", "simulation.control_period=0"], None),  # 3 arms
])
def test_a_python_law_runs_through_the_pipeline(path, overrides, run):
    # A callable that forwards a built-in scheme gives that scheme's run bit for bit, with its
    # summary and health verdict; the wrenches it receives are the recorded h_<arm> columns
    # at the output instants. Mutations caught: a law called off the control samples, wrenches
    # of another state, point, frame or arm, a summary without the verdict.
    sc = coop.load_scenario(path, overrides)
    spec = next(r for r in sc.runs if r.name == run) if run else sc.runs[0]
    law, seen = law_of(sc, spec)
    mine = coop.run_controller(sc, law, "mine")["mine"]
    theirs = coop.run(sc, [spec.name])[spec.name]
    assert mine["controller"] == "mine" and mine["failed"] is None
    # a Python law has no joint reference to record: scheme 2's qbar_ columns are its only
    # columns the law's run lacks
    extra = set(theirs["signals"]) - set(mine["signals"])
    assert all(k.startswith("qbar_") for k in extra), extra
    assert set(mine["signals"]) <= set(theirs["signals"])
    for k, v in mine["signals"].items():
        np.testing.assert_array_equal(v, theirs["signals"][k], err_msg=k)
    assert mine["summary"]["health"] == theirs["summary"]["health"]
    assert mine["summary"]["rows"] == theirs["summary"]["rows"]
    arms = [a.name for a in sc.arms]
    dim = seen[0][1].shape[1]
    axes = ["fx", "fy", "fz", "mx", "my", "mz"] if dim == 6 else ["fx", "fy", "m"]
    t = theirs["signals"]["t"]
    at = {}
    for ts, h in seen:
        at.setdefault(ts, []).append(h)
    for row in range(len(t)):
        # some call at t_k saw row k's state: the sample (zero-order hold), or with continuous
        # control the torque the recording holds (the integrator's calls see other states)
        recorded = np.array([[theirs["signals"][f"h_{arm}_{a}"][row] for a in axes]
                             for arm in arms])
        assert any(np.array_equal(h, recorded) for h in at[t[row]]), (row, t[row])
    if spec.controller and sc.simulation.control_period > 0:
        # zero-order hold: the law is called once per sample, at t_k = k T
        times = np.array([s[0] for s in seen])
        np.testing.assert_allclose(np.diff(times), sc.simulation.control_period, rtol=1e-9)


def test_a_failing_law_stops_its_run_with_its_error():
    sc = box(0.05)

    def broken(t, q, dq, wrenches):
        if t > 0.01:
            raise ZeroDivisionError("my law")
        return np.zeros(14)

    with pytest.raises(ZeroDivisionError, match="my law"):
        coop.run_controller(sc, broken, "broken")
    with pytest.raises(ValueError, match=r"shape \(14,\)"):
        coop.run_controller(sc, lambda t, q, dq, h: np.zeros(3), "short")
    with pytest.raises(TypeError, match="callable"):
        coop.run_controller(sc, 42, "x")
    with pytest.raises(ValueError, match="run name"):
        coop.run_controller(sc, broken, "bad name")


def test_an_unhealthy_law_gets_its_verdict(tmp_path):
    # τ = 0: the arms drop the box. The verdict must say so (never a clean exit for a dropped
    # object), in the result, summary.json and the figures' input.
    sc = box(0.5)
    limp = coop.run_controller(sc, lambda t, q, dq, h: np.zeros(14), "limp", on_failure="keep")
    r = limp["limp"]
    assert r["failed"] is not None or not r["summary"]["health"]["ok"]
    coop.write_results(tmp_path, limp)
    summary = json.loads((tmp_path / "summary.json").read_text())
    if r["failed"] is None:
        assert summary["runs"]["limp"]["health"]["ok"] is False
    else:
        assert "limp" in summary["failed"]


def test_write_results_and_figures_take_spatial_results(tmp_path):
    # Mutation caught: the planar columns required of every result.
    sc = box(0.1)
    results = coop.run(sc, ["object_space"])
    law, _ = law_of(sc, sc.runs[1])
    results.update(coop.run_controller(sc, law, "mine"))
    paths = coop.write_results(tmp_path, results)
    assert [p.name for p in paths] == ["object_space.csv", "mine.csv", "scenario.yaml",
                                       "summary.json"]
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["runs"]["mine"]["controller"] == "mine"
    assert summary["runs"]["mine"]["health"] == results["mine"]["summary"]["health"]
    on_disk = read_csv(tmp_path / "mine.csv")
    np.testing.assert_array_equal(on_disk["e_p_o"], results["mine"]["signals"]["e_p_o"])
    runs = figures.runs_from_results(results)
    assert list(runs) == ["object_space", "mine"]


def test_the_examples_write_a_folder_coop_plot_reads(tmp_path):
    # examples/own_controller.cpp and examples/own_controller.py: one law in C++ and Python.
    # Both complete; the load feedback cancels the object's load on the arms, so each tracks
    # q̄(t) better than scheme 2 alone (measured in docs/own-controller.md).
    binary = (BUILD / "bin" / "own_controller").resolve()
    if not binary.exists():
        pytest.skip("examples not built (COOP_BUILD_EXAMPLES=OFF)")
    cpp, py = tmp_path / "cpp", tmp_path / "py"
    overrides_box = str(tmp_path / "box.yaml")
    pathlib.Path(overrides_box).write_text(
        pathlib.Path(BOX).read_text().replace("duration: 5.0", "duration: 1.0")
        .replace("../robots/", str(ROOT / "robots") + "/"))
    subprocess.run([str(binary), overrides_box, str(cpp)], check=True, timeout=600)
    env = dict(os.environ, PYTHONPATH=str((BUILD / "python").resolve()))
    subprocess.run(["/usr/bin/python3", str(ROOT / "examples" / "own_controller.py"),
                    overrides_box, str(py)], check=True, timeout=600, env=env)
    for folder in (cpp, py):
        summary = json.loads((folder / "summary.json").read_text())
        assert set(summary["runs"]) == {"joint_space", "load_compensated"}
        for r in summary["runs"].values():
            assert "health" in r
    c = read_csv(cpp / "load_compensated.csv")
    p = read_csv(py / "load_compensated.csv")
    j = read_csv(cpp / "joint_space.csv")
    np.testing.assert_array_equal(j["e_p_o"], read_csv(py / "joint_space.csv")["e_p_o"])
    # the two implementations of one law: the same run up to the round-off of J^T h (numpy's
    # and Eigen's sums): measured 4.3e-15 m apart over 5 s
    np.testing.assert_allclose(c["e_p_o"], p["e_p_o"], rtol=0, atol=1e-12)
    # the load feedback: max |e_p_o| 3.78 mm against scheme 2's 11.3 mm over this 1 s (12.9 mm
    # over the file's 5 s); a sign error in J^T h doubles the load instead
    s = json.loads((cpp / "summary.json").read_text())["runs"]
    assert s["load_compensated"]["tracking_error_max"] < 0.5 * s["joint_space"][
        "tracking_error_max"]
