"""Whole runs of a scenario in memory, and results folders written from Python.

:func:`run` simulates the runs of a :class:`coop.Scenario` and returns, per run, the recorded
signals, the simulator's counters and the figures of merit of ``summary.json`` (computed by the
C++ ``coop::summarize``, as ``coop run`` does). :func:`write_results` writes those results as a
results folder (``<run>.csv``, ``summary.json``, ``scenario.yaml``) that ``coop plot DIR`` and
``python3 -m coop.plot DIR`` draw.
"""

import re
from pathlib import Path

from . import _coop

RUN_NAME = re.compile(r"[A-Za-z0-9_]+")
"""Run names name files: the scenario loader's pattern."""

REQUIRED_SIGNALS = ("t", "p_a_x", "p_a_y", "p_a_ref_x", "p_a_ref_y", "h_r_fx", "h_r_fy",
                    "h_r_m")
"""Columns the summary needs in the paper's two-arm form (docs/output.md)."""

OBJECT_SPACE_SIGNALS = ("t", "e_p_o", "e_R_o")
"""Columns the summary needs in the object-space form (docs/output.md): with ``e_p_o`` the
signals are read in that form."""


class Results(dict):
    """Run name -> per-run result dict, in scenario order; ``scenario`` is the
    :class:`coop.Scenario` the runs came from (None if unknown)."""

    def __init__(self, runs=(), scenario=None):
        super().__init__(runs)
        self.scenario = scenario


def run(scenario, runs=None, on_failure="raise"):
    """Simulate runs of a scenario.

    Args:
        scenario: a :class:`coop.Scenario` (``coop.load_scenario``).
        runs: run names, or None for every run, in scenario order.
        on_failure: ``"raise"``: a run that stops early raises :class:`coop.SimulationError`
            (attributes ``run``, ``time``, ``message``, ``partial``, ``stats``, ``summary``);
            ``"keep"``: the run's result holds what was recorded up to then, and the remaining
            runs are simulated (as ``coop run`` does).

    Returns:
        :class:`Results`: run name -> dict with
        ``"name"``, ``"controller"`` (str);
        ``"signals"``: column name -> ndarray (rows,), the columns of ``<run>.csv``;
        ``"stats"``: steps, rejected_steps, rhs_evaluations, jacobians, decompositions,
        wall_time [s];
        ``"summary"``: the run's entry of ``summary.json`` (h_r_initial, h_r_final,
        h_r_peak_abs, h_r_final_force_norm, tracking_error_rms, tracking_error_max,
        min_task_singular_value, steps, rejected_steps, rhs_evaluations, jacobians,
        decompositions, wall_time, rows; docs/output.md), over the recorded samples;
        ``"failed"``: None, or the message of the failure (``on_failure="keep"``);
        ``"failed_at"``: None, or the time [s] the run stopped.

    Raises:
        ValueError: ``runs`` names a run the scenario does not have, or ``on_failure`` is
            neither "raise" nor "keep".
        coop.SimulationError: a run stopped early and ``on_failure`` is "raise".
    """
    if on_failure not in ("raise", "keep"):
        raise ValueError(f"on_failure: expected 'raise' or 'keep', got {on_failure!r}")
    if isinstance(runs, str):
        runs = [runs]
    names = list(dict.fromkeys(runs)) if runs is not None else []
    out = _coop._run_scenario(scenario, names, on_failure == "keep")
    return Results(out, scenario)


def run_controller(scenario, law, name="own", controller=None, on_failure="raise"):
    """Simulate a control law of one's own on a scenario's system, through the same recording,
    summary and health verdict as :func:`run` (docs/own-controller.md).

    Args:
        scenario: a :class:`coop.Scenario` of any form (planar, spatial, N arms).
        law: a callable ``law(t, q, dq, wrenches) -> tau``: time [s], stacked joint positions
            and rates (shape (nq,)), and ``wrenches`` (shape (n_arms, 3) planar, (n_arms, 6)
            spatial): what each wrist force/torque sensor reads, the wrench the hand exerts on
            the object at its tip, world-aligned, force first [N, N·m]. It returns the joint
            torques, shape (nq,). With ``simulation.control_period`` > 0 it is called at the
            control samples only and its torques are held in between; otherwise at every
            evaluation of the plant's right-hand side. An exception in ``law`` stops the run and
            propagates.
        name: the run's name ([A-Za-z0-9_]+; it names ``<name>.csv``).
        controller: the label of ``"controller"`` in the result and summary.json; default
            ``name``.
        on_failure: as in :func:`run`.

    Returns:
        :class:`Results` with one entry, ``name``, as :func:`run` gives for a scenario run;
        merge it with :func:`run`'s (``results.update(...)``) to write and plot them together.
    """
    if on_failure not in ("raise", "keep"):
        raise ValueError(f"on_failure: expected 'raise' or 'keep', got {on_failure!r}")
    if not RUN_NAME.fullmatch(str(name)):
        raise ValueError(f"name: a run name must match [A-Za-z0-9_]+, got {name!r}")
    label = str(controller) if controller is not None else str(name)
    entry = _coop._run_controller(scenario, law, str(name), label, on_failure == "keep")
    return Results({str(name): entry}, scenario)


def _entry(name, result):
    if not RUN_NAME.fullmatch(str(name)):
        raise ValueError(f"results[{name!r}]: a run name must match [A-Za-z0-9_]+ "
                         "(it names the CSV file)")
    if not isinstance(result, dict) or "signals" not in result:
        raise ValueError(f"results[{name!r}]: expected a dict with 'signals' "
                         "(a result of coop.run)")
    signals = dict(result["signals"])
    # the form the recorder wrote (coop.run's "form"); for signals of one's own, by their columns
    form = result.get("form") or ("object_space" if "e_p_o" in signals else "paper")
    if form not in ("paper", "object_space"):
        raise ValueError(f"results[{name!r}]['form']: expected 'paper' or 'object_space', "
                         f"got {form!r}")
    required = OBJECT_SPACE_SIGNALS if form == "object_space" else REQUIRED_SIGNALS
    missing = [c for c in required if c not in signals]
    if missing:
        raise ValueError(f"results[{name!r}]['signals']: missing column(s) {', '.join(missing)}")
    summary = result.get("summary") or {}
    return {
        "name": str(name),
        "form": form,
        "controller": str(result.get("controller") or summary.get("controller") or ""),
        "signals": signals,
        "stats": result.get("stats"),
        "min_task_singular_value": summary.get("min_task_singular_value"),
        "failed": result.get("failed"),
    }


def write_results(folder, results, scenario=None):
    """Write a results folder, as ``coop run --out folder`` does.

    Each file is written to a temporary sibling and renamed into place.

    Args:
        folder: output folder, created if missing.
        results: run name -> result dict (``coop.run``'s return value, or any dict whose values
            hold ``"signals"``, and optionally ``"controller"``, ``"stats"``, ``"summary"``,
            ``"failed"``).
        scenario: the :class:`coop.Scenario` of the runs; default ``results.scenario``. With a
            scenario, ``scenario.yaml`` (its effective text) is written and ``summary.json``
            names its source; without, ``coop plot`` cannot draw the arms.

    Writes ``<run>.csv`` per completed run (``<run>.partial.csv`` for a run that failed), with
    the bytes ``coop run`` writes for the same signals, ``summary.json`` (metrics recomputed from
    the signals by ``coop::summarize``; counts and wall time from ``"stats"``) and
    ``scenario.yaml``.

    Returns:
        list of the written paths (:class:`pathlib.Path`).

    Raises:
        ValueError: a run name is not ``[A-Za-z0-9_]+``, a result lacks a required signal,
            signals differ in length, or the folder cannot be created.
        RuntimeError: a file cannot be written (the message names it).
    """
    if scenario is None:
        scenario = getattr(results, "scenario", None)
    entries = [_entry(name, result) for name, result in results.items()]
    written = _coop._write_results(str(folder), scenario, entries)
    return [Path(p) for p in written]


__all__ = ["Results", "run", "run_controller", "write_results"]
