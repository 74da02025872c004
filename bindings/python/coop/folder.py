"""A results folder as ``coop run --out DIR`` writes it, read for the figures, the report and
the view: its summary, the scenario it was made with, the arms and the runs' signals. A library
module: its errors are :class:`coop.figures.ResultsError`, which the command lines report."""

import sys
from pathlib import Path

from . import figures, object_figures


def _coop_api():
    """``(load_scenario, ScenarioError)`` of the compiled extension, or None if unavailable."""
    package = sys.modules[__package__]
    if not all(hasattr(package, n) for n in ("load_scenario", "ScenarioError",
                                              "joint_positions")):
        return None
    return package.load_scenario, package.ScenarioError


def scenario_path(results_dir, summary):
    """The scenario file the results were made with: DIR/scenario.yaml, else summary "scenario".

    Raises:
        figures.ResultsError: no such file.
    """
    name = summary.get("scenario_file")
    candidates = [results_dir / name] if name else []
    candidates.append(results_dir / "scenario.yaml")
    original = summary.get("scenario")
    if original:
        original = Path(original)
        if original.is_absolute():
            candidates.append(original)
        else:
            candidates += [Path.cwd() / original, results_dir / original]
            candidates += [parent / original for parent in results_dir.resolve().parents]
    for path in candidates:
        if path.is_file():
            return path
    wanted = results_dir / (name or "scenario.yaml")
    raise figures.ResultsError(f"{wanted}: file not found (needed for the arms' geometry)")


def select_runs(summary, option, results_dir, order=None):
    """The runs to draw: ``--runs``, else every run with a CSV (completed, then stopped early),
    in scenario order when ``order`` (the scenario's run names) is given."""
    if option is None:
        runs = figures.default_runs(summary)
        if not runs:
            raise figures.ResultsError(f"{results_dir / 'summary.json'}: no run to draw")
        if order:
            rank = {name: i for i, name in enumerate(order)}
            runs.sort(key=lambda r: rank.get(r, len(rank)))
        return runs
    runs = [r.strip() for r in option.split(",") if r.strip()]
    if not runs:
        raise figures.ResultsError("--runs: empty list")
    return runs


def _check_arms(arms, data, source):
    names = [a.name for a in arms]
    for run in data.values():
        if run.arm_names != names:
            raise figures.ResultsError(
                f"{run.path}: arms {run.arm_names} do not match {source} ({names})")


def load_folder(results_dir, runs_option=None):
    """Read a results folder: its summary, scenario, arms and runs.

    Args:
        results_dir: results folder (Path).
        runs_option: comma-separated run names (``--runs``), or None for every run with a CSV.

    Returns:
        ``(summary, scenario, arms, runs)``: parsed summary.json, the :class:`coop.Scenario`
        (None without the extension module), ``list(scenario.arms)`` (or None) and dict run name
        -> :class:`coop.figures.RunData`.

    Raises:
        figures.ResultsError: a missing or malformed file (named in the message), or an empty
            ``--runs`` list.
    """
    summary = figures.load_summary(results_dir)
    api = _coop_api()
    arms = None
    scenario = None
    if api is not None:
        load_scenario, scenario_error = api
        path = scenario_path(results_dir, summary)
        try:
            scenario = load_scenario(str(path), [])
        except scenario_error as e:
            raise figures.ResultsError(f"{path}: {e}") from None
        arms = list(scenario.arms)
    order = list(scenario.run_names) if scenario is not None else None
    controllers = ({r.name: r.controller.type.name for r in scenario.runs}
                   if scenario is not None else None)
    selected = select_runs(summary, runs_option, results_dir, order)
    if object_figures.is_object_space(summary):
        runs = object_figures.load_runs(results_dir, selected, summary, controllers)
        if scenario is not None:
            _check_arm_count(scenario, runs, path)
        return summary, scenario, None, runs
    runs = figures.load_runs(results_dir, selected, summary, controllers)
    if arms is not None:
        _check_arms(arms, runs, path)
    return summary, scenario, arms, runs


def _check_arm_count(scenario, runs, source):
    limits = scenario.effort_limits
    for run in runs.values():
        if len(run.arm_names) != len(limits):
            raise figures.ResultsError(
                f"{run.path}: {len(run.arm_names)} arms ({', '.join(run.arm_names)}), "
                f"{source} has {len(limits)}")
