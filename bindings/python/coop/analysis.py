"""``coop.analyze``: the predictions of ``coop analyze`` from Python.

Steady state, linearized modes, largest stable explicit steps and zero-order-hold period, the
gain scale for a requested period, and the manipulability along the path, for the runs of a
scenario, as the dict that ``analysis.json`` holds (docs/analysis.md).
"""

import json
import os
from pathlib import Path

from . import _coop


def analyze(scenario, runs=None, at=None, period=1e-3, out=None, plot=False):
    """Analyse runs of a scenario without simulating them.

    Args:
        scenario: a :class:`coop.Scenario`, or the path of a scenario file.
        runs: run names (a str for one), or None for every run, in scenario order.
        at: linearization instants [s], each in [0, simulation.duration]; None for t = 0, the
            middle of the motion and the horizon.
        period: the zero-order-hold period [s] to find a gain scale for (> 0).
        out: a folder to write ``analysis.json`` to (atomically), or None.
        plot: with ``out``, also draw the figures (:mod:`coop.analysis_figures`).

    Returns:
        dict: the content of ``analysis.json`` (docs/analysis.md); +inf bounds are None.

    Raises:
        ValueError: an unknown run, an instant outside the horizon, a period <= 0.
        coop.ScenarioError: the scenario file is invalid.
    """
    if isinstance(scenario, (str, os.PathLike)):
        scenario = _coop.load_scenario(str(scenario))
    if isinstance(runs, str):
        runs = [runs]
    names = list(dict.fromkeys(runs)) if runs is not None else []
    instants = [float(t) for t in at] if at is not None else []
    text = _coop._analyze(scenario, names, instants, float(period))
    if out is not None:
        folder = Path(out)
        folder.mkdir(parents=True, exist_ok=True)
        tmp = folder / ".analysis.json.tmp"
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, folder / "analysis.json")
        if plot:
            from . import analysis_figures
            analysis_figures.write_figures(folder)
    return json.loads(text)


__all__ = ["analyze"]
