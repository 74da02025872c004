"""The Python bindings: same numbers as the CLI, errors as exceptions, array shapes."""

import pathlib

import numpy as np
import pytest

import coop
from support import PAPER, coop_cli, read_csv


@pytest.fixture(scope="module")
def paper():
    return coop.load_scenario(PAPER)


@pytest.fixture(scope="module")
def cli_results(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli")
    coop_cli("run", PAPER, "--out", out, "--set", "simulation.duration=1.0")
    return out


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
    with pytest.raises(ValueError, match="no run named 'nope' \\(runs: object_space, joint_space, "
                                         "object_space_task_spec\\)"):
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
    D = np.array(arm.damping)
    np.testing.assert_allclose(coop.forward_dynamics(arm, q, dq, tau + D * dq, g), ddq, atol=1e-9)
    with pytest.raises(ValueError, match="size nq"):
        coop.jacobian(arm, np.zeros(2))


def test_cooperative_formulation_shapes(paper):
    for n in (2, 3):
        W, Wp, V, U = (coop.grasp_matrix(n), coop.grasp_pseudoinverse(n),
                       coop.internal_basis(n), coop.decomposition_matrix(n))
        assert W.shape == (3, 3 * n) and Wp.shape == (3 * n, 3) and V.shape == (3 * n, 3 * n - 3)
        np.testing.assert_allclose(W @ Wp, np.eye(3))
        np.testing.assert_allclose(W @ V, 0)
        np.testing.assert_allclose(U, np.hstack([Wp, V]))
    model = paper.controller_setup().model
    q0, dq0 = coop.joint_reference(model, paper.reference, 0.0)
    x_s, J_s = coop.stick_kinematics(model, q0)
    # docs/model.md §4: the stick tips meet, stick 2 a half turn, so both frames are the object's
    np.testing.assert_allclose(x_s, [0.3, 0.5, 0.0, 0.3, 0.5, 0.0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(model.sticks, [[0.1, 0, 0], [0.1, 0, np.pi]], atol=1e-15)
    assert [J.shape for J in J_s] == [(3, 3), (3, 3)]
    np.testing.assert_allclose(coop.object_variables(model, q0), [0.3, 0.5, 0, 0, 0, 0],
                               atol=1e-12)
    assert coop.task_jacobian(model, q0).shape == (6, 6)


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


def two_arm_decomposition_holds(U, rng, trials=20):
    """True if U maps (h_a, h_r) and stick twists as Eqs. (3)-(7) with V = (-I; I), N = 2.

    Written out without U's structure: the stick wrenches are h_1s = h_a/2 - h_r,
    h_2s = h_a/2 + h_r, and U^T (v_1s; v_2s) = (v_a; v_r) with v_a = (v_1s + v_2s)/2,
    v_r = v_2s - v_1s.
    """
    for _ in range(trials):
        h_a, h_r, v_1s, v_2s = rng.normal(size=(4, 3))
        h_s = U @ np.concatenate([h_a, h_r])
        v_o = U.T @ np.concatenate([v_1s, v_2s])
        if not (np.allclose(h_s[:3], 0.5 * h_a - h_r, rtol=0, atol=1e-12)
                and np.allclose(h_s[3:], 0.5 * h_a + h_r, rtol=0, atol=1e-12)
                and np.allclose(v_o[:3], 0.5 * (v_1s + v_2s), rtol=0, atol=1e-12)
                and np.allclose(v_o[3:], v_2s - v_1s, rtol=0, atol=1e-12)):
            return False
    return True


def test_two_arm_decomposition_maps_wrenches_and_twists_as_eqs_3_to_7(paper):
    rng = np.random.default_rng(7)
    U = coop.decomposition_matrix(2)
    assert U.shape == (6, 6)
    assert two_arm_decomposition_holds(U, rng)
    assert two_arm_decomposition_holds(paper.controller_setup().model.U, rng)
    I, Z = np.eye(3), np.zeros((3, 3))
    printed_v = np.block([[0.5 * I, I], [0.5 * I, -I]])      # the paper's printed V = (I; -I)
    sum_not_mean = np.block([[I, -I], [I, I]])               # W† = (I; I)
    assert not two_arm_decomposition_holds(printed_v, rng)
    assert not two_arm_decomposition_holds(sum_not_mean, rng)
    assert not two_arm_decomposition_holds(U.T, rng)
    assert not two_arm_decomposition_holds(np.block([[0.5 * I, -I], [0.5 * I, Z]]), rng)
    for i, j in [(0, 0), (2, 5), (4, 1)]:
        perturbed = U.copy()
        perturbed[i, j] += 1e-6
        assert not two_arm_decomposition_holds(perturbed, rng), (i, j)


OPTION_VALUES = {
    "duration": 0.5, "integrator": "adaptive", "step": 2e-5, "tolerance": 3e-7,
    "min_step": 4e-13, "max_step": 0.05, "output_step": 0.002, "control_period": 1e-4,
    "max_joint_speed": 900.0, "max_force": 2e5, "max_recorded_values": 3e6,
}


def test_every_simulation_option_reaches_its_cxx_field():
    """The scenario loader fills the C++ struct; the binding must read and write the same
    members (a swapped member would show up as a wrong value here)."""
    assert set(OPTION_VALUES) == {n for n in dir(coop.SimulationOptions())
                                  if not n.startswith("_") and n != "validate"}
    sc = coop.load_scenario(PAPER, [f"simulation.{k}={v}" for k, v in OPTION_VALUES.items()])
    loaded = sc.simulation
    for key, value in OPTION_VALUES.items():
        got = getattr(loaded, key)
        assert (got.name if key == "integrator" else got) == value, key
    built = coop.SimulationOptions(**OPTION_VALUES)
    assert repr(built) == repr(loaded)
    assigned = coop.SimulationOptions()
    for key, value in OPTION_VALUES.items():
        setattr(assigned, key, value)
    assert repr(assigned) == repr(loaded)
    assert coop.SimulationOptions(integrator="dopri5").integrator == coop.IntegratorType.adaptive
    assert coop.IntegratorType.dopri5 == coop.IntegratorType.adaptive
    assert coop.SimulationOptions().integrator == coop.IntegratorType.radau


def simulate_with(options, run=1, overrides=()):
    sc = coop.load_scenario(PAPER, list(overrides))
    setup = sc.simulation_setup()
    setup.options = options
    return coop.simulate(setup, sc.runs[run].controller)


def test_radau_from_python_equals_the_cli(tmp_path):
    options = coop.SimulationOptions(duration=0.5, integrator=coop.IntegratorType.radau,
                                     tolerance=1e-7, max_step=0.01, output_step=0.002)
    coop_cli("run", PAPER, "--out", tmp_path, "--run", "joint_space",
             "--set", "simulation.duration=0.5", "--set", "simulation.integrator=radau",
             "--set", "simulation.tolerance=1e-7", "--set", "simulation.max_step=0.01",
             "--set", "simulation.output_step=0.002")
    signals, stats = simulate_with(options)
    expected = read_csv(tmp_path / "joint_space.csv")
    assert list(signals) == list(expected)
    for column, values in expected.items():
        np.testing.assert_array_equal(signals[column], values, err_msg=column)
    assert stats["jacobians"] > 0 and stats["decompositions"] > 0
    coarse, coarse_stats = simulate_with(coop.SimulationOptions(
        duration=0.5, integrator="radau", tolerance=1e-7, max_step=0.1, output_step=0.002))
    assert coarse_stats["steps"] < stats["steps"]


@pytest.mark.parametrize("integrator", ["dopri5", "rk4"])
def test_explicit_integrators_from_python_equal_the_cli(tmp_path, integrator):
    coop_cli("run", PAPER, "--out", tmp_path, "--run", "joint_space",
             "--set", "simulation.duration=0.02", "--set", f"simulation.integrator={integrator}")
    signals, stats = simulate_with(coop.SimulationOptions(duration=0.02, integrator=integrator))
    expected = read_csv(tmp_path / "joint_space.csv")
    for column, values in expected.items():
        np.testing.assert_array_equal(signals[column], values, err_msg=column)
    assert stats["jacobians"] == 0
    if integrator == "rk4":
        assert stats["steps"] == 2000 and stats["rhs_evaluations"] == 4 * 2000


def test_max_force_from_python_stops_the_run_as_the_cli_does(tmp_path):
    proc = coop_cli("run", PAPER, "--out", tmp_path, "--run", "joint_space",
                    "--set", "simulation.max_force=50", check=False)
    assert proc.returncode == 3
    with pytest.raises(coop.SimulationError) as info:
        simulate_with(coop.SimulationOptions(max_force=50.0))
    err = info.value
    assert "exceeds max_force = 50 N" in err.message
    assert f"run 'joint_space': {err.message}" in proc.stderr
    partial = read_csv(tmp_path / "joint_space.partial.csv")
    for column, values in partial.items():
        np.testing.assert_array_equal(err.partial[column], values, err_msg=column)


def test_a_spatial_scenario_runs_from_python_as_from_the_cli(tmp_path):
    # scenarios/paper_spatial.yaml through coop.run() and through `coop run`: the same table,
    # in the object-space form (docs/output.md), with the spatial column names.
    path = str(pathlib.Path(PAPER).with_name("paper_spatial.yaml"))
    overrides = ["simulation.duration=0.2"]
    sc = coop.load_scenario(path, overrides)
    assert sc.is_spatial and sc.n_arms == 2
    coop_cli("run", path, "--out", tmp_path, "--run", "object_space",
             *[a for o in overrides for a in ("--set", o)])
    res = coop.run(sc, ["object_space"])["object_space"]
    csv_signals = read_csv(tmp_path / "object_space.csv")
    assert list(res["signals"]) == list(csv_signals)
    for column in ("quat_o_w", "h_r_fx", "h_r_mz", "h_arm1_fz", "e_R_o"):
        np.testing.assert_array_equal(res["signals"][column], csv_signals[column], err_msg=column)


def test_a_runs_own_model_reaches_python_as_the_cli_has_it(tmp_path):
    # runs.<name>.model (docs/scenario.md, "A run's own model"): coop.run(), the setup of that
    # run and the file with the same keys give one recording; the other runs keep the file's.
    # Catches: Scenario.simulation_setup(run=...) or coop.run() ignoring the run's model.
    path = str(pathlib.Path(PAPER).with_name("dual_arm_box.yaml"))
    short = ["simulation.duration=0.1"]
    sc = coop.load_scenario(path, short + ["runs.joint_space_ff.model.object.mass=3.6"])
    file = coop.load_scenario(path, short + ["object.model.mass=3.6"])
    [run] = [r for r in sc.runs if r.name == "joint_space_ff"]
    assert run.model_keys == ["object.model.mass=3.6"]
    assert all(r.model_keys == [] for r in sc.runs if r.name != "joint_space_ff")
    res = coop.run(sc, ["joint_space_ff"])["joint_space_ff"]
    assert res["summary"]["model"] == ["object.model.mass=3.6"]
    assert res["form"] == "object_space"
    own, _ = coop.simulate(sc.simulation_setup(run="joint_space_ff"), run.controller)
    expected, _ = coop.simulate(file.simulation_setup(), run.controller)
    nominal, _ = coop.simulate(sc.simulation_setup(), run.controller)
    for column in ("h_r_fz", "tau_left_2", "p_o_z"):
        np.testing.assert_array_equal(res["signals"][column], expected[column], err_msg=column)
        np.testing.assert_array_equal(own[column], expected[column], err_msg=column)
    assert not np.array_equal(own["h_r_fz"], nominal["h_r_fz"])
    assert sc.controller_setup(run="joint_space_ff").model.object.mass == 3.6
    assert sc.controller_setup().model.object.mass == 3.0
    with pytest.raises(ValueError, match="no run named 'nope'"):
        sc.simulation_setup(run="nope")
