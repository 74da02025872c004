"""The Python bindings: same numbers as the CLI, errors as exceptions, array shapes."""

import csv
import os
import pathlib
import subprocess

import numpy as np
import pytest

import coop

ROOT = pathlib.Path(__file__).resolve().parents[3]
BUILD = pathlib.Path(os.environ.get("COOP_BUILD_DIR", ROOT / "build"))
PAPER = str(ROOT / "scenarios" / "paper.yaml")


@pytest.fixture(scope="module")
def paper():
    return coop.load_scenario(PAPER)


@pytest.fixture(scope="module")
def cli_results(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli")
    subprocess.run([str(BUILD / "bin" / "coop"), "run", PAPER, "--out", str(out),
                    "--set", "simulation.duration=1.0"], check=True, capture_output=True)
    return out


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    return {name: data[:, i] for i, name in enumerate(header)}


def test_bindings_give_the_same_numbers_as_the_cli(cli_results):
    sc = coop.load_scenario(PAPER, ["simulation.duration=1.0"])
    results = coop.run(sc)
    assert list(results) == ["object_space", "joint_space", "object_space_task_spec"]
    for name, res in results.items():
        csv_signals = read_csv(cli_results / f"{name}.csv")
        assert list(res["signals"]) == list(csv_signals)
        for column, values in csv_signals.items():
            # The CSV prints shortest round-trip decimals: equality is exact.
            np.testing.assert_array_equal(res["signals"][column], values, err_msg=column)
        assert res["stats"]["steps"] > 0
        assert res["stats"]["rhs_evaluations"] > res["stats"]["steps"]


def test_signal_arrays_have_one_row_per_output_step(paper):
    sc = coop.load_scenario(PAPER, ["simulation.duration=0.25"])
    sig = coop.run(sc, ["joint_space"])["joint_space"]["signals"]
    assert all(v.shape == (251,) for v in sig.values())
    np.testing.assert_allclose(sig["t"], np.arange(251) * 1e-3, atol=1e-15)
    np.testing.assert_allclose(sig["h_r_fx"][0], -100.0, atol=1e-9)


def test_scenario_errors_are_python_exceptions_with_location(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(pathlib.Path(PAPER).read_text() + "bogus: 1\n")
    with pytest.raises(coop.ScenarioError) as info:
        coop.load_scenario(str(bad))
    err = info.value
    assert err.file == str(bad)
    assert err.line == len(pathlib.Path(PAPER).read_text().splitlines()) + 1
    assert err.key == "bogus"
    assert isinstance(err, ValueError)
    with pytest.raises(coop.ScenarioError, match="no such file"):
        coop.load_scenario(str(tmp_path / "missing.yaml"))
    with pytest.raises(coop.ScenarioError) as info:
        coop.load_scenario(PAPER, ["runs.joint_space.kp=[1, 2]"])
    assert info.value.key == "runs.joint_space.kp"


def test_divergence_raises_simulation_error_with_time_and_partial_signals():
    sc = coop.load_scenario(PAPER, ["simulation.integrator=rk4", "simulation.step=0.001"])
    with pytest.raises(coop.SimulationError) as info:
        coop.run(sc, ["joint_space"])
    assert 0.0 < info.value.time < 1.0
    partial = info.value.partial
    assert 0 < len(partial["t"]) < 4001
    assert np.all(np.isfinite(partial["h_r_fx"]))
    with pytest.raises(ValueError, match="no run named"):
        coop.run(sc, ["nope"])


def test_arm_functions_shapes_and_cross_checks(paper):
    arm = paper.arms[0]
    rng = np.random.default_rng(3)
    q, dq, ddq = rng.normal(size=(3, 3))
    assert coop.joint_positions(arm, q).shape == (4, 2)
    np.testing.assert_allclose(coop.joint_positions(arm, q)[-1], coop.forward_kinematics(arm, q)[:2])
    J = coop.jacobian(arm, q)
    assert J.shape == (3, 3)
    h = 1e-6
    fd = np.column_stack([(coop.forward_kinematics(arm, q + h * e) -
                           coop.forward_kinematics(arm, q - h * e)) / (2 * h) for e in np.eye(3)])
    np.testing.assert_allclose(J, fd, atol=1e-8)
    M = coop.mass_matrix(arm, q)
    assert M.shape == (3, 3)
    np.testing.assert_allclose(M, M.T)
    assert np.all(np.linalg.eigvalsh(M) > 0)
    g = np.array([0.0, -9.81])
    tau = coop.rnea(arm, q, dq, ddq, g)
    np.testing.assert_allclose(tau, M @ ddq + coop.bias_torques(arm, q, dq, g), atol=1e-10)
    # Forward dynamics includes the plant's friction D q̇.
    D = np.array([l.damping for l in arm.links])
    np.testing.assert_allclose(coop.forward_dynamics(arm, q, dq, tau + D * dq, g), ddq, atol=1e-9)
    with pytest.raises(ValueError, match="size nq"):
        coop.jacobian(arm, np.zeros(2))


def test_cooperative_formulation_shapes_and_duality(paper):
    for n in (2, 3):
        W, Wp, V, U = (coop.grasp_matrix(n), coop.grasp_pseudoinverse(n),
                       coop.internal_basis(n), coop.decomposition_matrix(n))
        assert W.shape == (3, 3 * n) and Wp.shape == (3 * n, 3) and V.shape == (3 * n, 3 * n - 3)
        np.testing.assert_allclose(W @ Wp, np.eye(3))
        np.testing.assert_allclose(W @ V, 0)
        h_o, v_s = np.random.default_rng(n).normal(size=(2, 3 * n))
        assert np.isclose((U @ h_o) @ v_s, h_o @ (U.T @ v_s))
    model = paper.controller_setup().model
    q0, dq0 = coop.joint_reference(model, paper.reference, 0.0)
    x_s, J_s = coop.stick_kinematics(model, q0)
    np.testing.assert_allclose(x_s, [0.3, 0.5, 0.0, 0.3, 0.5, np.pi], atol=1e-12)
    assert [J.shape for J in J_s] == [(3, 3), (3, 3)]
    np.testing.assert_allclose(coop.object_variables(model, q0), [0.3, 0.5, np.pi / 2, 0, 0, np.pi],
                               atol=1e-12)
    assert coop.task_jacobian(paper.arms[0], paper.arms[1], q0).shape == (6, 6)


def test_a_python_loop_with_a_controller_matches_the_simulator(paper):
    """A user's own loop: explicit RK4 in Python around Controller.update and the plant."""
    setup = paper.simulation_setup()
    params = paper.runs[1].controller  # joint_space
    ctrl = coop.Controller(paper.controller_setup(), params)
    x = coop.initial_state(setup)
    nq = paper.plant.nq
    q_bar, _ = coop.joint_reference(paper.controller_setup().model, paper.reference, 0.0)
    np.testing.assert_allclose(ctrl.update(0.0, q_bar, np.zeros(nq)),
                               np.concatenate([coop.gravity_torques(a, q_bar[3 * i:3 * i + 3])
                                               for i, a in enumerate(paper.arms)]), atol=1e-9)
    assert ctrl.last_status == "ok"

    def f(t, x):
        tau = ctrl.update(t, x[:nq], x[nq:])
        return coop.plant_derivative(paper.plant, x, tau)

    h, steps = 1e-5, 200
    for k in range(steps):
        t = k * h
        k1 = f(t, x)
        k2 = f(t + h / 2, x + h / 2 * k1)
        k3 = f(t + h / 2, x + h / 2 * k2)
        k4 = f(t + h, x + h * k3)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    options = setup.options
    options.duration, options.output_step, options.tolerance = steps * h, steps * h, 1e-12
    setup.options = options
    sig, _ = coop.simulate(setup, params)
    names = [f"{p}_{a.name}_{k}" for p in ("q", "dq") for a in paper.arms for k in (1, 2, 3)]
    np.testing.assert_allclose(x, [sig[n][-1] for n in names], rtol=1e-7, atol=1e-9)
