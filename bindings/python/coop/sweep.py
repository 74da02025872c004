"""Parameter sweeps from Python: ``coop.sweep(path_or_dict, jobs=...)``.

Runs the C++ sweep engine (the thread pool of ``coop sweep``, GIL released) and returns the
table of ``DIR/sweep.csv``: a pandas DataFrame when pandas is installed, else a numpy
structured array (``as_frame=False`` always gives the array). docs/sweep.md describes the
sweep file and the columns.
"""

import csv
import json
import os
import tempfile
from pathlib import Path

import numpy as np

from . import _coop

_INTEGER_COLUMNS = ("index", "steps", "rhs_evaluations")
_TEXT_COLUMNS = ("run", "status", "health", "reason")


def _column_type(name, values):
    if name in _INTEGER_COLUMNS:
        return np.int64
    if name in _TEXT_COLUMNS:
        return object
    try:
        for v in values:
            float(v)
    except ValueError:
        return object
    return np.float64


def read_sweep_table(path):
    """The table of a sweep.csv file (or of DIR/sweep.csv) as a numpy structured array.

    Numbers are parsed with float() (``nan`` included); the run, status and reason columns
    and any parameter that is not numeric (e.g. ``simulation.integrator``) are Python strings.
    """
    path = Path(path)
    if path.is_dir():
        path = path / "sweep.csv"
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    columns = list(zip(*body)) if body else [() for _ in header]
    dtype = [(name, _column_type(name, col)) for name, col in zip(header, columns)]
    table = np.empty(len(body), dtype=dtype)
    for (name, kind), col in zip(dtype, columns):
        table[name] = [kind(v) if kind is not object else v for v in col] if col else []
    return table


def _to_frame(table):
    try:
        import pandas
    except ImportError:
        return None
    return pandas.DataFrame({name: table[name] for name in table.dtype.names})


def sweep(path_or_dict, jobs=None, out=None, resume=False, keep_runs=False, as_frame=None):
    """Runs a sweep and returns its table.

    Args:
        path_or_dict: a sweep file, or the sweep as a dict (its ``scenario`` path is then
            relative to the current folder).
        jobs: threads (default: all cores).
        out: the sweep folder to write (default: a temporary folder, removed afterwards).
        resume: run only the points missing from ``out``.
        keep_runs: also write each point's run folder (needs ``out``).
        as_frame: True for a pandas DataFrame, False for a numpy structured array; None (the
            default) gives a DataFrame when pandas is installed.

    Raises:
        coop.ScenarioError: a bad sweep file (file, line, column, key, message).
        coop.SweepFolderError: ``out`` holds records without ``resume``, or another sweep's.
    """
    if isinstance(path_or_dict, dict):
        text = json.dumps(path_or_dict)
        source = os.path.join(os.getcwd(), "<dict>")
    else:
        source = str(path_or_dict)
        text = Path(source).read_text()
    with tempfile.TemporaryDirectory(prefix="coop_sweep_") as tmp:
        folder = str(out) if out is not None else tmp
        _coop._run_sweep(text, source, folder, int(jobs or 0), bool(resume), bool(keep_runs))
        table = read_sweep_table(Path(folder) / "sweep.csv")
    if as_frame is False:
        return table
    frame = _to_frame(table)
    if frame is None:
        if as_frame:
            raise ImportError("as_frame=True needs pandas (Debian: python3-pandas)")
        return table
    return frame
