"""Static figures of a `coop run` results folder (PNG and SVG, matplotlib Agg).

The results folder holds ``<run>.csv`` (``<run>.partial.csv`` for a run that stopped early) and
``summary.json`` as described in docs/output.md; :func:`runs_from_results` makes the same
:class:`RunData` from the in-memory results of :func:`coop.run`. Every ``*_figure`` function
returns the :class:`matplotlib.figure.Figure` it built, so that its data can be inspected;
:func:`save_figure` writes it to ``DIR/figures/<stem>.png`` and ``.svg``.

Titles and legends state only what the data show: the number of runs and their controllers,
h_r at the end of each run, and which runs end with an internal-force bias, i.e.
|f_r(T)| > max(1 % of |f_r(0)|, 1 N) with f_r = (h_r_fx, h_r_fy) (:func:`internal_bias`).
"""

import concurrent.futures
import gc
import json
import math
import multiprocessing
import os
from collections import namedtuple
from pathlib import Path

import matplotlib
import matplotlib.axis
import matplotlib.ticker
import PIL.Image
import PIL.PngImagePlugin

matplotlib.use("Agg")

import numpy as np  # noqa: E402
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Polygon, Rectangle  # noqa: E402

PALETTE = {
    "object_space": "#1f77b4",
    "joint_space": "#d62728",
    "object_space_task_spec": "#2ca02c",
}
"""Preferred colour of the runs named like the paper's three runs (kept while distinct)."""

SCHEME_TITLES = {
    "object_space": "Scheme 1: control in object space (Fig. 1)",
    "joint_space": "Scheme 2: control in joint space (Fig. 2)",
    "object_space_task_spec": "Scheme 3: object space, task-space specification (Fig. 3)",
    "gravity": "gravity compensation only",
    "none": "no control (zero torque)",
}
"""Description of each controller (keyed by controller name)."""

SHORT_NAMES = {
    "object_space": "Scheme 1 (object space)",
    "joint_space": "Scheme 2 (joint space)",
    "object_space_task_spec": "Scheme 3 (object space, task spec.)",
}

H_R_COLUMNS = ("h_r_fx", "h_r_fy", "h_r_m")
H_R_LABELS = (r"$f_x$ [N]", r"$f_y$ [N]", r"$m$ [N$\cdot$m]")
H_R_UNITS = ("N", "N", "N·m")

REQUIRED_COLUMNS = ("t", "p_a_x", "p_a_y", "p_a_ref_x", "p_a_ref_y") + H_R_COLUMNS
OBJECT_SPACE_REQUIRED_COLUMNS = ("t", "e_p_o", "e_R_o")
"""The columns every object-space run has (coop.object_figures draws it)."""

BIAS_RELATIVE = 0.01
"""An internal-force bias is |f_r(T)| above this fraction of |f_r(0)| ..."""
BIAS_FLOOR = 1.0
"""... and above this force [N]."""
BIAS_RULE = "|f_r(T)| > max(1 % of |f_r(0)|, 1 N)"
"""The bias test of :func:`internal_bias` as printed in the figures."""

DPI = 150
LEGEND_FONT = 8
FEW_SAMPLES = 20
"""Runs with fewer samples (one that stopped at once) are drawn with markers."""


class ResultsError(Exception):
    """A results folder, or one of its files, is missing or malformed."""


class RunData:
    """The columns of one run.

    Attributes:
        name: run name.
        controller: controller name (the run name if unknown).
        path: the CSV file, or None for in-memory results.
        columns: mapping column name -> ndarray (n,), SI units as in docs/output.md.
        arm_names: arm names in CSV order.
        failure: None, or the message of the failure of a run that stopped early (its columns
            then hold the samples up to the last good one).
        colour: the run's colour in every figure (set by :func:`assign_colours`).
    """

    def __init__(self, name, path, columns, controller=None, failure=None, colour=None):
        self.name = name
        self.path = Path(path) if path is not None else None
        self.columns = columns
        self.controller = controller or name
        self.failure = failure
        self.colour = colour or PALETTE.get(name) or run_palette(1)[0]
        arms = []
        for key in columns:
            if key.startswith("q_") and "_" in key[2:]:
                arm = key[2:].rsplit("_", 1)[0]
                if arm not in arms:
                    arms.append(arm)
        self.arm_names = arms

    def __getitem__(self, key):
        return self.columns[key]

    def __contains__(self, key):
        return key in self.columns

    @property
    def t(self):
        """Sample times, ndarray (n,) [s]."""
        return self.columns["t"]

    @property
    def partial(self):
        """True for a run that stopped early."""
        return self.failure is not None

    @property
    def t_end(self):
        """Time of the last sample [s]: the horizon T, or where a partial run stopped."""
        return float(self.t[-1])

    def q(self, arm):
        """Joint positions of ``arm``, ndarray (n, nq_arm) [rad]."""
        keys = [k for k in self.columns
                if k.startswith(f"q_{arm}_") and k[len(arm) + 3:].isdigit()]
        keys.sort(key=lambda k: int(k[len(arm) + 3:]))
        return np.column_stack([self.columns[k] for k in keys])

    def h_r(self):
        """Internal wrench, ndarray (n, 3): f_x [N], f_y [N], m [N·m]; tension positive."""
        return np.column_stack([self.columns[k] for k in H_R_COLUMNS])

    def tracking_error(self):
        """Norm of p̄_a − p_a, ndarray (n,) [m]."""
        return np.hypot(self.columns["p_a_ref_x"] - self.columns["p_a_x"],
                        self.columns["p_a_ref_y"] - self.columns["p_a_y"])


def run_palette(count):
    """``count`` distinct colours (hex): tab10 up to 10, tab20 up to 20, else a sampled
    colour map."""
    if count <= 10:
        cmap, n = matplotlib.colormaps["tab10"], 10
    elif count <= 20:
        cmap, n = matplotlib.colormaps["tab20"], 20
    else:
        cmap = matplotlib.colormaps["turbo"]
        return [matplotlib.colors.to_hex(cmap(x)) for x in np.linspace(0.03, 0.97, count)]
    return [matplotlib.colors.to_hex(cmap(i)) for i in range(min(count, n))]


def assign_colours(names):
    """One distinct colour per run name, in order: :data:`PALETTE` for the paper's run names
    while that colour is in the palette and unused, the rest from :func:`run_palette`."""
    names = list(names)
    size = 10 if len(names) <= 10 else (20 if len(names) <= 20 else len(names))
    palette = run_palette(size)
    colours = {}
    for name in names:
        preferred = PALETTE.get(name)
        if preferred in palette and preferred not in colours.values():
            colours[name] = preferred
    free = [c for c in palette if c not in colours.values()]
    for name in names:
        if name not in colours:
            colours[name] = free.pop(0)
    return colours


def _set_colours(runs):
    for name, colour in assign_colours(runs).items():
        runs[name].colour = colour
    return runs


def load_summary(results_dir):
    """Read ``results_dir/summary.json``; raise :class:`ResultsError` if missing or malformed."""
    results_dir = Path(results_dir)
    if not results_dir.is_dir():
        raise ResultsError(f"{results_dir}: results folder not found")
    path = results_dir / "summary.json"
    try:
        with open(path, encoding="utf-8") as f:
            summary = json.load(f)
    except FileNotFoundError:
        raise ResultsError(f"{path}: file not found") from None
    except (OSError, ValueError) as e:
        raise ResultsError(f"{path}: cannot read: {e}") from None
    if not isinstance(summary, dict) or not isinstance(summary.get("runs"), dict):
        raise ResultsError(f"{path}: malformed: no \"runs\" object")
    failed = summary.get("failed", {})
    if not isinstance(failed, dict):
        raise ResultsError(f"{path}: malformed: \"failed\" is not an object")
    return summary


def load_run(results_dir, run, controller=None, failure=None, required=REQUIRED_COLUMNS):
    """Read ``results_dir/<run>.csv`` (``<run>.partial.csv`` when ``failure`` is given) into a
    :class:`RunData`; ``required``: the columns it must have.

    Raises:
        ResultsError: the file is missing, has no data rows, lacks a required column or holds a
            value that is not a number.
    """
    suffix = ".partial.csv" if failure is not None else ".csv"
    path = Path(results_dir) / f"{run}{suffix}"
    try:
        with open(path, encoding="utf-8") as f:
            header = f.readline().strip().split(",")
            data = np.loadtxt(f, delimiter=",", ndmin=2)
    except FileNotFoundError:
        raise ResultsError(f"{path}: file not found") from None
    except (OSError, ValueError) as e:
        raise ResultsError(f"{path}: malformed: {e}") from None
    if data.shape[0] == 0:
        raise ResultsError(f"{path}: malformed: no data rows")
    if data.shape[1] != len(header):
        raise ResultsError(f"{path}: malformed: {data.shape[1]} values per row, "
                           f"{len(header)} header fields")
    missing = [c for c in required if c not in header]
    if missing:
        raise ResultsError(f"{path}: malformed: missing column(s) {', '.join(missing)}")
    columns = {name: data[:, i] for i, name in enumerate(header)}
    return RunData(run, path, columns, controller, failure)


def default_runs(summary):
    """The runs a results folder can draw: the completed runs, then those that stopped early
    (they left ``<run>.partial.csv``), as listed in summary.json."""
    return list(summary["runs"]) + [r for r in summary.get("failed", {})
                                    if r not in summary["runs"]]


def load_runs(results_dir, runs=None, summary=None, controllers=None,
              required=REQUIRED_COLUMNS):
    """Read the CSV of each run and give each run its colour (:func:`assign_colours`).

    Args:
        results_dir: results folder.
        runs: run names; default :func:`default_runs`.
        summary: parsed summary.json; default read from the folder.
        controllers: run name -> controller name, for runs summary.json does not describe
            (those that stopped early).
        required: the columns every CSV must have (:func:`load_run`).

    Returns:
        dict run name -> :class:`RunData`, in the order of ``runs``; a run listed under
        ``"failed"`` in summary.json is read from ``<run>.partial.csv``.
    """
    summary = summary if summary is not None else load_summary(results_dir)
    controllers = controllers or {}
    failed = summary.get("failed", {})
    if runs is None:
        runs = default_runs(summary)
    out = {}
    for run in runs:
        info = summary["runs"].get(run) or {}
        controller = info.get("controller") or controllers.get(run)
        failure = failed.get(run) if run not in summary["runs"] else None
        out[run] = load_run(results_dir, run, controller, failure, required)
    return _set_colours(out)


def runs_from_results(results):
    """:class:`RunData` of in-memory results (the return value of :func:`coop.run`), so that
    every figure function draws them without files.

    Returns:
        dict run name -> :class:`RunData` (``path`` None), coloured as :func:`load_runs` does.
    """
    out = {}
    for name, res in results.items():
        columns = {k: np.asarray(v, dtype=float) for k, v in res["signals"].items()}
        summary = res.get("summary")
        # the form coop.run recorded; else a summary in the object-space form lists its
        # internal wrenches; signals of one's own by their columns
        form = res.get("form")
        object_space = (form == "object_space" if form else
                        "internal_wrenches" in summary if summary else "e_p_o" in columns)
        required = OBJECT_SPACE_REQUIRED_COLUMNS if object_space else REQUIRED_COLUMNS
        missing = [c for c in required if c not in columns]
        if missing:
            raise ResultsError(f"results[{name!r}]: missing column(s) {', '.join(missing)}")
        if len(columns["t"]) == 0:
            raise ResultsError(f"results[{name!r}]: no samples")
        out[name] = RunData(name, None, columns, res.get("controller"), res.get("failed"))
    return _set_colours(out)


def run_colour(run, controller=None, index=0):
    """Colour of a run drawn alone: :data:`PALETTE` by run name, else the ``index``-th colour
    of :func:`run_palette`. Figures of several runs use :func:`assign_colours`."""
    if run in PALETTE:
        return PALETTE[run]
    return run_palette(20)[index % 20]


def scheme_title(data):
    """Description of the controller a run uses, e.g. "Scheme 2: control in joint space
    (Fig. 2)"."""
    return SCHEME_TITLES.get(data.controller, data.controller)


def short_name(data):
    """Legend label of a run among runs of several controllers."""
    label = SHORT_NAMES.get(data.controller)
    if label is None:
        return data.name if data.controller == data.name else f"{data.name} ({data.controller})"
    if data.name != data.controller:
        return f"{data.name}: {label}"
    return label


def run_labels(runs):
    """Legend label of each run: the run names when every run uses one controller (the
    controller is then in the title), else :func:`short_name`."""
    runs = list(runs.values()) if isinstance(runs, dict) else list(runs)
    if len({d.controller for d in runs}) == 1:
        return {d.name: d.name for d in runs}
    return {d.name: short_name(d) for d in runs}


def common_controller(runs):
    """The controller shared by every run, or None."""
    controllers = {d.controller for d in runs}
    return controllers.pop() if len(controllers) == 1 else None


BiasCheck = namedtuple("BiasCheck", "f_r0 f_r_end threshold biased")
BiasCheck.__doc__ = """|f_r| at t = 0 and at the last sample [N], the threshold [N], and
whether |f_r| at the last sample exceeds it."""


def internal_bias(data):
    """The internal-force bias test of a run: |f_r(T)| > max(BIAS_RELATIVE |f_r(0)|, BIAS_FLOOR)
    with f_r = (h_r_fx, h_r_fy) [N], at the last sample (T for a completed run)."""
    f_r0 = math.hypot(float(data["h_r_fx"][0]), float(data["h_r_fy"][0]))
    f_end = math.hypot(float(data["h_r_fx"][-1]), float(data["h_r_fy"][-1]))
    threshold = max(BIAS_RELATIVE * f_r0, BIAS_FLOOR)
    return BiasCheck(f_r0, f_end, threshold, f_end > threshold)


def _num(value, digits=4):
    """A number with ``digits`` significant digits (format ``g``), minus sign U+2212."""
    return f"{float(value):.{digits}g}".replace("-", "\u2212")


def wrench_text(values):
    """"(f_x N, f_y N, m N·m)" of three values."""
    return "(" + ", ".join(f"{_num(v)} {u}" for v, u in zip(values, H_R_UNITS)) + ")"


def _names(names, limit=6):
    names = list(names)
    if len(names) <= limit:
        return ", ".join(names)
    return ", ".join(names[:limit]) + f", \u2026 ({len(names) - limit} more)"


def _times(values):
    values = sorted({round(v, 9) for v in values})
    return " s, ".join(f"{v:g}" for v in values) + " s"


def failure_reason(data):
    """The first clause of a failure message, e.g. "simulation diverged at t = 0.002 s"."""
    return data.failure.split(":")[0].strip() if data.failure else ""


def bias_statement(runs):
    """One line naming the completed runs that end with an internal-force bias."""
    complete = [d for d in runs if not d.partial]
    if not complete:
        return "no run reached its horizon"
    checks = {d.name: internal_bias(d) for d in complete}
    biased = [d.name for d in complete if checks[d.name].biased]
    n = len(complete)
    where = f"at T = {_times(d.t_end for d in complete)}, {BIAS_RULE}"
    if not biased:
        largest = max(complete, key=lambda d: checks[d.name].f_r_end)
        return (f"{where} in none of the {n} completed run{'s' if n > 1 else ''} "
                f"(largest |f_r(T)|: {_num(checks[largest.name].f_r_end, 3)} N, {largest.name})")
    forces = [checks[b].f_r_end for b in biased]
    span = (f"{_num(forces[0], 3)} N" if len(forces) == 1
            else f"{_num(min(forces), 3)} N to {_num(max(forces), 3)} N")
    if len(biased) == n:
        who = f"in all {n} completed runs" if n > 1 else f"in {biased[0]}"
        return f"{where} {who} ({span})"
    return f"{where} in {len(biased)} of {n} completed runs: {_names(biased)} ({span})"


def failure_statement(runs):
    """One line naming the runs that stopped early, or ""."""
    partial = [d for d in runs if d.partial]
    if not partial:
        return ""
    return "stopped early: " + "; ".join(f"{d.name} ({failure_reason(d)})" for d in partial)


def runs_title(runs, what):
    """"<what> of N runs [of <controller> (<description>)]"."""
    n = len(runs)
    text = f"{what} of {n} run{'s' if n != 1 else ''}"
    shared = common_controller(runs)
    if shared is not None:
        text += f" of {shared} ({SCHEME_TITLES.get(shared, shared)})"
    return text


def motion_end_time(data):
    """End of the reference motion t_f [s]: first sample after which p̄_a stays constant.

    Returns None if the reference never moves or is still moving at the last sample.
    """
    return reference_end_time(data, ("p_a_ref_x", "p_a_ref_y"))


def reference_end_time(data, columns):
    """The first sample after which every one of ``columns`` stays constant [s]; None if none
    is given, they never change, or they still change at the last sample."""
    if not columns:
        return None
    ref = np.column_stack([data[k] for k in columns])
    moving = np.nonzero(np.any(ref != ref[-1], axis=1))[0]
    if moving.size == 0 or moving[-1] + 1 >= len(ref) - 1:
        return None
    return float(data.t[moving[-1] + 1])


def _reference_run(runs):
    """The run whose reference and time grid a figure uses: the first completed run."""
    runs = list(runs.values()) if isinstance(runs, dict) else list(runs)
    complete = [d for d in runs if not d.partial]
    return (complete or runs)[0]


def _new_figure(width, height):
    fig = Figure(figsize=(width, height), dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _mark_tf(axes, t_f):
    if t_f is None:
        return
    for ax in axes:
        ax.axvline(t_f, color="0.35", lw=0.8, ls=":", zorder=1)


def _time_label(t_f, shaded=False):
    if t_f is None:
        return "time $t$ [s]"
    return f"time $t$ [s]        (dotted line: $t_f$ = {t_f:g} s, end of motion" + (
        "; shaded: after the motion)" if shaded else ")")


def _legend_columns(fig, ax, handles, **kwargs):
    """The most legend columns (at most len(handles)) that fit the figure's width."""
    probe = ax.legend(handles=handles, ncols=1, fontsize=LEGEND_FONT, **kwargs)
    renderer = fig.canvas.get_renderer()
    entry = probe.get_window_extent(renderer).width
    spacing = probe.columnspacing * LEGEND_FONT * fig.dpi / 72.0
    probe.remove()
    usable = 0.96 * fig.bbox.width
    return max(1, min(len(handles), int((usable + spacing) // (entry + spacing))))


def legend_row(fig, ax, handles, **kwargs):
    """A legend of ``handles`` centred in ``ax`` (an axes kept for it, axis off), with as many
    columns as fit the figure's width; the figure grows by the legend's height."""
    ax.axis("off")
    ncols = _legend_columns(fig, ax, handles, **kwargs)
    rows = math.ceil(len(handles) / ncols)
    width, height = fig.get_size_inches()
    fig.set_size_inches(width, height + rows * 0.2)
    return ax.legend(handles=handles, loc="center", ncols=ncols, frameon=False,
                     fontsize=LEGEND_FONT, **kwargs)


class _MemoTicks:
    """Mixin for an AutoLocator or MaxNLocator: its ticks are a function of the view interval
    and of the axis' tick space alone, so they are computed once per pair. Laying a figure out
    asks for them at every extent it measures (a third of a figure's time went into ticks)."""

    def __call__(self):
        vmin, vmax = self.axis.get_view_interval()
        key = (vmin, vmax, self.axis.get_tick_space())
        memo = self.__dict__.setdefault("_coop_memo", {})
        if key not in memo:
            memo[key] = super().__call__()
        return np.array(memo[key], copy=True)


class _MemoLabels:
    """Mixin for a ScalarFormatter: its state after ``set_locs`` (offset, order of magnitude,
    format) and the labels are a function of the ticks, the view interval and its settings."""

    def _coop_key(self, locs):
        return (tuple(np.asarray(locs, dtype=float)), tuple(self.axis.get_view_interval()),
                self._useOffset, self._offset_threshold, tuple(self._powerlimits),
                self._useMathText, self._usetex, self._useLocale)

    def _coop_set_locs(self, locs):
        """``set_locs(locs)`` from the memo: the memo's entry for ``locs`` (its state, and its
        labels once formatted), None for no ticks."""
        if len(locs) == 0:
            super().set_locs(locs)
            return None
        key = self._coop_key(locs)
        memo = self.__dict__.setdefault("_coop_memo", {})
        entry = memo.get(key)
        if entry is None:
            super().set_locs(locs)
            entry = memo[key] = {"state": (self.offset, self.orderOfMagnitude, self.format)}
        else:
            self.locs = locs
            self.offset, self.orderOfMagnitude, self.format = entry["state"]
        return entry

    def set_locs(self, locs):
        self._coop_set_locs(locs)

    def format_ticks(self, values):
        entry = self._coop_set_locs(values)
        if entry is None:
            return []
        if "labels" not in entry:
            entry["labels"] = [self(value, i) for i, value in enumerate(values)]
        return list(entry["labels"])


class _MemoAxis:
    """Mixin for an XAxis or YAxis.

    With no minor ticks (a NullLocator's empty list), nothing is to be removed where they
    overlap the major ones; ``Axis.get_minorticklocs`` would still compare the empty list with
    the major ticks (``np.isclose``) at each of the hundreds of tick updates of a layout.

    On a linear or log scale, with locators and formatters of the types :func:`_ticker_key`
    knows, ``Axis._update_ticks`` (the ticks' positions and labels set, the ticks inside the
    view returned) is a function of the view interval, the tick space, the smallest positive
    datum, the scale, the tickers' settings and the tick objects: when none changed since the
    last call, the ticks are as that call left them, and the call restores the formatters'
    state and returns the same ticks without setting them again.
    """

    def get_minorticklocs(self):
        if type(self.minor.locator) is matplotlib.ticker.NullLocator:
            return np.asarray(self.minor.locator(), dtype=float)
        return super().get_minorticklocs()

    def _update_ticks(self):
        major, minor = self.major, self.minor
        tickers = (_ticker_key(major.locator), _ticker_key(major.formatter),
                   _ticker_key(minor.locator), _ticker_key(minor.formatter))
        if None in tickers or self.get_scale() not in ("linear", "log"):
            return super()._update_ticks()
        key = (tuple(self.get_view_interval()), self.get_tick_space(), float(self.get_minpos()),
               id(self._scale), tickers)
        last = self.__dict__.get("_coop_last_update")
        if last is not None and last[0] == key and all(
                a is b and m == n for (a, m), (b, n) in zip(last[1], self._coop_tick_lists())):
            major.formatter.set_locs(last[2])
            minor.formatter.set_locs(last[3])
            return list(last[4])
        ticks = super()._update_ticks()
        # The memo holds the objects whose identities it compares, so that none is reused.
        self.__dict__["_coop_last_update"] = (
            key, self._coop_tick_lists(), self.get_majorticklocs(), self.get_minorticklocs(),
            list(ticks), (self._scale, major.locator, major.formatter, minor.locator,
                          minor.formatter))
        return ticks

    def _coop_tick_lists(self):
        """The tick lists (created on first use by matplotlib's _LazyTickList, dropped when the
        ticks are reset), each with its length: new or removed ticks change it."""
        return tuple((ticks, len(ticks)) for ticks in (
            self.__dict__.get("majorTicks", ()), self.__dict__.get("minorTicks", ())))


def _ticker_key(ticker):
    """What the ticks a locator or formatter gives depend on besides the axis' view interval,
    tick space and smallest positive datum (all in :meth:`_MemoAxis._update_ticks`' key); None
    for a type whose dependencies are not known here (its ticks are then never memoized)."""
    cls = type(ticker)
    if cls in (matplotlib.ticker.NullLocator, matplotlib.ticker.NullFormatter):
        return (cls,)
    if isinstance(ticker, _MemoTicks):
        return (cls, id(ticker))
    if isinstance(ticker, _MemoLabels):
        return (cls, id(ticker), ticker._coop_key(()))
    if cls is matplotlib.ticker.LogLocator:
        subs = ticker._subs
        subs = tuple(np.atleast_1d(subs)) if not isinstance(subs, str) else subs
        return (cls, id(ticker), ticker._base, subs, ticker.numdecs, ticker.numticks)
    if cls is matplotlib.ticker.LogFormatterSciNotation:
        thresholds = ticker.minor_thresholds
        return (cls, id(ticker), ticker._base, ticker.labelOnlyBase,
                None if thresholds is None else tuple(thresholds), ticker._linthresh,
                matplotlib.rcParams["text.usetex"],
                matplotlib.rcParams["axes.formatter.min_exponent"])
    return None


_MEMO_CLASSES = {}
MEMOIZE_TICKS = True  # tests compare the figures drawn without it


def _memoized(obj, mixin):
    """``obj`` turned into an instance of a subclass of its own type with ``mixin``."""
    base = type(obj)
    cls = _MEMO_CLASSES.get((base, mixin))
    if cls is None:
        cls = _MEMO_CLASSES[base, mixin] = type(f"Memo{base.__name__}", (mixin, base), {})
    obj.__class__ = cls
    return obj


def memoize_ticks(fig):
    """Let the linear axes of ``fig`` compute each set of ticks and labels once (see
    :class:`_MemoTicks`): the same ticks, labels and offsets, fewer computations."""
    if not MEMOIZE_TICKS:
        return
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            if type(axis) in (matplotlib.axis.XAxis, matplotlib.axis.YAxis):
                _memoized(axis, _MemoAxis)
            for ticker in (axis.major, axis.minor):
                if type(ticker.locator) in (matplotlib.ticker.AutoLocator,
                                            matplotlib.ticker.MaxNLocator):
                    _memoized(ticker.locator, _MemoTicks)
                if type(ticker.formatter) is matplotlib.ticker.ScalarFormatter:
                    _memoized(ticker.formatter, _MemoLabels)


def fit_to_canvas(fig, pad=0.04, rounds=4):
    """Grow ``fig`` until everything drawn lies inside its canvas (legends, labels, titles).

    Constrained layout keeps axes decorations inside the figure, but axes with a fixed aspect
    ratio can leave artists that belong to them (legends) sticking out; each round enlarges
    the figure by the overflow and lays it out again.

    Returns:
        the figure; without fixed-aspect axes, drawn on its Agg canvas at its final size
        (:func:`save_figure` then writes the PNG from that drawing).
    """
    memoize_ticks(fig)
    # Axes of a fixed aspect ratio are placed when drawn: those figures are drawn each round;
    # the others only laid out (the same layout and extents, without rendering), then drawn.
    fixed_aspect = any(ax.get_aspect() != "auto" for ax in fig.axes)
    for _ in range(rounds):
        renderer = fig.canvas.get_renderer()
        engine = fig.get_layout_engine()
        if fixed_aspect:
            fig.canvas.draw()
        elif engine is not None:
            engine.execute(fig)
        box = fig.get_tightbbox(renderer)
        width, height = fig.get_size_inches()
        over_x = max(0.0, -box.x0 + pad) + max(0.0, box.x1 - width + pad)
        over_y = max(0.0, -box.y0 + pad) + max(0.0, box.y1 - height + pad)
        if over_x <= 1e-3 and over_y <= 1e-3:
            break
        fig.set_size_inches(width + over_x, height + over_y)
    converged = over_x <= 1e-3 and over_y <= 1e-3
    if not fixed_aspect and converged:
        # Laid out at this size just now: drawing would lay it out again, to the same places.
        freeze_layout(fig)
    if not fixed_aspect or not converged:
        fig.canvas.draw()
    # Drawing places the fixed-aspect axes (apply_aspect), which marks the figure stale although
    # the canvas holds it as it is: any later change marks it stale again.
    fig.stale = False
    return fig


def freeze_layout(fig):
    """Keep the axes where the layout engine put them: drop the engine, so that neither a draw
    nor ``savefig`` lays the figure out again (``savefig`` would also draw it once more, without
    rendering, for the engine's sake)."""
    with matplotlib.rc_context({"figure.autolayout": False,
                                "figure.constrained_layout.use": False}):
        fig.set_layout_engine(None)


def _drawn_canvas(fig):
    """True when the Agg canvas holds ``fig`` as it is now (drawn at its size and dpi, nothing
    changed since): :func:`save_figure` then writes the PNG from it instead of drawing again."""
    renderer = getattr(fig.canvas, "renderer", None)
    if renderer is None or fig.stale or not isinstance(fig.canvas, FigureCanvasAgg):
        return False
    width, height = fig.bbox.size
    return (renderer.width, renderer.height) == (width, height) and fig.dpi == DPI


def save_figure(fig, results_dir, stem):
    """Write ``fig`` to ``results_dir/figures/<stem>.png`` (150 dpi) and ``.svg``.

    Each file is written to a temporary sibling and renamed into place.

    Returns:
        list of the two written paths.
    """
    out_dir = Path(results_dir) / "figures"
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for ext in ("png", "svg"):
        path = out_dir / f"{stem}.{ext}"
        tmp = out_dir / f".{stem}.{ext}.tmp"
        if ext == "png" and fig.dpi == DPI and isinstance(fig.canvas, FigureCanvasAgg):
            # The pixels savefig(dpi=DPI) writes, without drawing the figure a second time when
            # the canvas holds it already.
            if not _drawn_canvas(fig):
                fig.canvas.draw()
            write_png(tmp, fig.canvas.buffer_rgba())
            # The SVG keeps the layout the PNG shows: without its layout engine the figure is
            # not laid out again by savefig (twice for SVG, a dry run and the drawing), which
            # was half the cost of a figure; the SVG's own text metrics would have moved
            # artists by up to 2 pt.
            freeze_layout(fig)
        else:
            fig.savefig(tmp, format=ext, dpi=DPI, metadata=_metadata(ext))
        os.replace(tmp, path)
        paths.append(path)
    return paths


PNG_COMPRESS_LEVEL = 1
"""zlib level of the figures' PNG files. Written as RGB (the canvas is opaque), level 1 gives
files of the size of matplotlib's RGBA files at level 6, in less than half the time
(docs/performance.md)."""


def write_png(path, rgba):
    """Write the ``rgba`` canvas buffer (rows top to bottom) to ``path`` as a PNG of 150 dpi:
    RGB when every pixel is opaque (the same pixels, no alpha channel to encode), else RGBA."""
    pixels = np.asarray(rgba)
    image = PIL.Image.fromarray(pixels, "RGBA")
    if pixels[..., 3].min() == 255:
        image = image.convert("RGB")
    info = PIL.PngImagePlugin.PngInfo()
    for key, value in _metadata("png").items():
        info.add_text(key, value)
    image.save(path, format="png", pnginfo=info, dpi=(DPI, DPI),
               compress_level=PNG_COMPRESS_LEVEL)


def _metadata(ext):
    if ext == "svg":
        return {"Date": None}
    return {"Software": "coop.figures (matplotlib)"}


def _end_text(data):
    """"h_r(T = 4 s) = (...)", or why a partial run stopped and h_r at its last sample."""
    h_end = data.h_r()[-1]
    if data.partial:
        return (f"stopped early ({failure_reason(data)}); h_r at the last sample "
                f"(t = {data.t_end:g} s) = {wrench_text(h_end)}")
    return f"h_r(T = {data.t_end:g} s) = {wrench_text(h_end)}"


def internal_figure(data, t_f=None):
    """Internal wrench h_r of one run against time.

    Args:
        data: :class:`RunData`.
        t_f: end of motion [s] marked with a vertical line; default :func:`motion_end_time`.

    Returns:
        Figure with three stacked axes (f_x [N], f_y [N], m [N·m]) sharing the time axis; the
        title gives h_r at the last sample and the result of :func:`internal_bias`.
    """
    t_f = motion_end_time(data) if t_f is None else t_f
    fig = _new_figure(7.0, 6.0)
    axes = fig.subplots(3, 1, sharex=True)
    for ax, column, label in zip(axes, H_R_COLUMNS, H_R_LABELS):
        ax.axhline(0.0, color="0.6", lw=0.6, zorder=1)
        ax.plot(data.t, data[column], color=data.colour, lw=1.4, label=column,
                marker="o" if len(data.t) < FEW_SAMPLES else None, ms=3)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.margins(x=0)
    _mark_tf(axes, t_f)
    axes[-1].set_xlabel(_time_label(t_f))
    lines = [f"{data.name} \u2014 {scheme_title(data)}: internal wrench $h_r$ "
             "(tension positive)", _end_text(data)]
    if not data.partial:
        check = internal_bias(data)
        verdict = "bias" if check.biased else "no bias"
        relation = ">" if check.biased else "\u2264"
        lines.append(f"{verdict}: |f_r(T)| = {_num(check.f_r_end, 3)} N {relation} "
                     f"{_num(check.threshold, 3)} N = max(1 % of |f_r(0)|, 1 N)")
    fig.suptitle("\n".join(lines), fontsize=10)
    return fit_to_canvas(fig)


def comparison_figure(runs, t_f=None):
    """The runs' internal wrenches overlaid; each run's h_r at its last sample in the legend.

    Args:
        runs: dict run name -> :class:`RunData`.
        t_f: end of motion [s]; default from the first completed run.

    Returns:
        Figure; ``fig.axes[0:3]`` are the f_x [N], f_y [N], m [N·m] panels, each holding one
        line per run, labelled with the run name, with exactly the CSV samples;
        ``fig.axes[3]`` holds the legend. The title names the runs that end with an
        internal-force bias (:func:`bias_statement`) and those that stopped early.
    """
    runs = list(runs.values())
    if t_f is None and runs:
        t_f = motion_end_time(_reference_run(runs))
    fig = _new_figure(10.0, 7.0)
    spec = fig.add_gridspec(4, 1, height_ratios=[1, 1, 1, 0.05])
    axes = []
    for row in range(3):
        axes.append(fig.add_subplot(spec[row, 0], sharex=axes[0] if axes else None))
    legend_ax = fig.add_subplot(spec[3, 0])
    t_max = max(d.t_end for d in runs)
    for ax, column, label in zip(axes, H_R_COLUMNS, H_R_LABELS):
        for data in runs:
            ax.plot(data.t, data[column], color=data.colour, lw=1.4, label=data.name,
                    marker="o" if len(data.t) < FEW_SAMPLES else None, ms=3)
        ax.axhline(0.0, color="0.6", lw=0.6, zorder=1)
        if t_f is not None and t_f < t_max:
            ax.axvspan(t_f, t_max, color="0.5", alpha=0.07, lw=0, zorder=0)
        ax.grid(True, alpha=0.3)
        ax.set_xlim(0.0, t_max)
        ax.set_ylabel(label)
    _mark_tf(axes, t_f)
    for ax in axes[:-1]:
        ax.tick_params(labelbottom=False)
    axes[-1].set_xlabel(_time_label(t_f, shaded=True))
    labels = run_labels(runs)
    handles = [Line2D([], [], color=d.colour, lw=2, label=f"{labels[d.name]}: {_end_text(d)}")
               for d in runs]
    legend_row(fig, legend_ax, handles)
    lines = [runs_title(runs, "Internal wrench $h_r$ (tension positive)"), bias_statement(runs)]
    stopped = failure_statement(runs)
    if stopped:
        lines.append(stopped)
    fig.suptitle("\n".join(lines), fontsize=10)
    return fit_to_canvas(fig)


def tracking_figure(runs, t_f=None):
    """Absolute position p_a against its reference p̄_a, and the tracking error norm.

    Args:
        runs: dict run name -> :class:`RunData`.
        t_f: end of motion [s]; default from the first completed run.

    Returns:
        Figure with three stacked axes: x [m], y [m] (reference dashed, once, in black; the runs
        solid) and |p̄_a − p_a| [mm] on a log scale, then an axes holding the legend; the title
        gives the largest tracking error and its run.
    """
    runs = list(runs.values())
    ref = _reference_run(runs)
    if t_f is None and runs:
        t_f = motion_end_time(ref)
    fig = _new_figure(8.0, 7.0)
    spec = fig.add_gridspec(4, 1, height_ratios=[1, 1, 1, 0.05])
    ax_x = fig.add_subplot(spec[0, 0])
    ax_y = fig.add_subplot(spec[1, 0], sharex=ax_x)
    ax_e = fig.add_subplot(spec[2, 0], sharex=ax_x)
    legend_ax = fig.add_subplot(spec[3, 0])
    labels = run_labels(runs)
    for data in runs:
        ax_x.plot(data.t, data["p_a_x"], color=data.colour, lw=1.2, label=labels[data.name])
        ax_y.plot(data.t, data["p_a_y"], color=data.colour, lw=1.2, label=labels[data.name])
        err = data.tracking_error() * 1e3
        ax_e.plot(data.t, np.where(err > 0, err, np.nan), color=data.colour, lw=1.2,
                  label=labels[data.name])
    reference = r"reference $\bar p_a$"
    ax_x.plot(ref.t, ref["p_a_ref_x"], color="k", lw=1.2, ls=(0, (5, 4)), label=reference)
    ax_y.plot(ref.t, ref["p_a_ref_y"], color="k", lw=1.2, ls=(0, (5, 4)), label=reference)
    ax_x.set_ylabel(r"$p_{a,x}$ [m]")
    ax_y.set_ylabel(r"$p_{a,y}$ [m]")
    ax_e.set_ylabel(r"$|\bar p_a - p_a|$ [mm]")
    ax_e.set_yscale("log")
    ax_e.set_xlabel(_time_label(t_f))
    for ax in (ax_x, ax_y, ax_e):
        ax.grid(True, alpha=0.3)
        ax.margins(x=0)
    for ax in (ax_x, ax_y):
        ax.tick_params(labelbottom=False)
    _mark_tf((ax_x, ax_y, ax_e), t_f)
    ax_e.set_title("tracking error norm (log scale)", fontsize=9)
    handles = [Line2D([], [], color=d.colour, lw=2, label=labels[d.name]) for d in runs]
    handles.append(Line2D([], [], color="k", lw=1.2, ls=(0, (5, 4)), label=reference))
    legend_row(fig, legend_ax, handles)
    worst = max(runs, key=lambda d: float(np.max(d.tracking_error())))
    lines = [runs_title(runs, "Absolute position $p_a$") + r" against the reference $\bar p_a$",
             f"largest |p\u0304_a \u2212 p_a|: {_num(np.max(worst.tracking_error()) * 1e3, 3)} mm "
             f"({worst.name}, t = {float(worst.t[np.argmax(worst.tracking_error())]):g} s)"]
    stopped = failure_statement(runs)
    if stopped:
        lines.append(stopped)
    fig.suptitle("\n".join(lines), fontsize=10)
    return fit_to_canvas(fig)


def _joint_positions(arm, q):
    from . import joint_positions
    return np.asarray(joint_positions(arm, np.ascontiguousarray(q, dtype=float)), dtype=float)


def arm_geometry(arms, data, indices, kinematics=None):
    """Joint locations of every arm at the given samples.

    Args:
        arms: sequence of ``coop.ArmModel`` in CSV order.
        data: :class:`RunData`.
        indices: sample indices, ints.
        kinematics: ``f(arm, q) -> ndarray (nq+1, 2)``; default ``coop.joint_positions``.

    Returns:
        list over samples of lists over arms of ndarray (nq+1, 2) [m] (base, joints, tip).
    """
    fk = kinematics or _joint_positions
    qs = [data.q(a.name) for a in arms]
    return [[np.asarray(fk(a, q[k]), dtype=float) for a, q in zip(arms, qs)] for k in indices]


def draw_base(ax, base, size=0.05, colour="0.25"):
    """Draw an arm base at ``base`` = (x, y, angle): a triangle on a hatched block."""
    x, y = float(base[0]), float(base[1])
    tri = Polygon([(x, y), (x - 0.55 * size, y - size), (x + 0.55 * size, y - size)],
                  closed=True, facecolor="0.85", edgecolor=colour, lw=1.2, zorder=2)
    block = Rectangle((x - size, y - 1.45 * size), 2 * size, 0.45 * size, facecolor="white",
                      edgecolor=colour, hatch="////", lw=1.0, zorder=2)
    ax.add_patch(block)
    ax.add_patch(tri)
    return tri, block


def draw_arms(ax, frame, colour, lw=4.0, joint_size=5.0, zorder=3, alpha=1.0):
    """Draw arms as thick lines with circular joints.

    Args:
        frame: list over arms of ndarray (nq+1, 2) [m].

    Returns:
        list of the Line2D of each arm.
    """
    lines = []
    for pts in frame:
        (line,) = ax.plot(pts[:, 0], pts[:, 1], color=colour, lw=lw, solid_capstyle="round",
                          marker="o", markersize=joint_size, markerfacecolor="white",
                          markeredgecolor=colour, markeredgewidth=1.2, zorder=zorder,
                          alpha=alpha)
        lines.append(line)
    return lines


def object_segment(frame):
    """The object drawn between the two tips: ndarray (2, 2) [m] (tip of arm 1, tip of arm 2)."""
    return np.array([frame[0][-1], frame[-1][-1]])


def motion_figure(runs, arms, run=None, instants=5, t_f=None, kinematics=None):
    """Motion sketch: the arms at a few instants, the object between the tips, and the path.

    Args:
        runs: dict run name -> :class:`RunData`.
        arms: sequence of ``coop.ArmModel`` (``Scenario.arms``).
        run: run whose configurations are drawn; default the first completed run.
        instants: number of instants, evenly spaced along the reference path over [0, t_f]
            (over the run if the path has zero length or is still moving at its end).
        t_f: end of motion [s]; default :func:`motion_end_time`.
        kinematics: ``f(arm, q) -> ndarray (nq+1, 2)``; default ``coop.joint_positions``.

    Returns:
        Figure; ``fig.axes[0]`` is the equal-aspect sketch in m, ``fig.axes[1]`` holds the
        legend.
    """
    data = runs[run] if run is not None else _reference_run(runs)
    t_f = motion_end_time(data) if t_f is None else t_f
    t_end = t_f if t_f is not None and t_f <= data.t_end else data.t_end
    indices = path_instants(data, max(2, instants), t_end)
    frames = arm_geometry(arms, data, indices, kinematics)

    lo, hi = _limits(frames, arms)
    aspect = (hi[1] - lo[1]) / (hi[0] - lo[0])
    width = 8.0
    fig = _new_figure(width, min(11.0, 1.6 + (width - 1.2) * aspect))
    spec = fig.add_gridspec(2, 1, height_ratios=[1, 0.04])
    ax = fig.add_subplot(spec[0, 0])
    legend_ax = fig.add_subplot(spec[1, 0])
    for arm in arms:
        draw_base(ax, np.asarray(arm.base, dtype=float))
    shades = np.linspace(0.78, 0.1, len(frames))
    handles = []
    for k, (frame, shade) in enumerate(zip(frames, shades)):
        grey = str(round(float(shade), 3))
        draw_arms(ax, frame, grey, lw=3.5, joint_size=4.5, zorder=3 + k)
        seg = object_segment(frame)
        obj_colour = _mix("#d9b77e", "#6b3e0a", k / max(1, len(frames) - 1))
        ax.plot(seg[:, 0], seg[:, 1], color=obj_colour, lw=7, solid_capstyle="butt",
                zorder=3 + k + 0.5)
        ax.plot(seg[:, 0], seg[:, 1], ls="none", marker="o", ms=3.5, color="k",
                zorder=3 + k + 0.6)
        handles.append(Line2D([], [], color=grey, lw=3.5, marker="o", markerfacecolor="white",
                              markeredgecolor=grey, label=f"t = {data.t[indices[k]]:.2f} s"))
    ax.plot(data["p_a_x"], data["p_a_y"], color=data.colour, lw=3.0, alpha=0.8, zorder=20,
            solid_capstyle="round", label=f"actual $p_a$ ({data.name})")
    ax.plot(data["p_a_ref_x"], data["p_a_ref_y"], color="k", lw=1.0, ls=(0, (4, 3)),
            zorder=21, label=r"reference path $\bar p_a$")
    start = (data["p_a_ref_x"][0], data["p_a_ref_y"][0])
    end = (data["p_a_ref_x"][-1], data["p_a_ref_y"][-1])
    end_name = "goal" if t_f is not None and t_f <= data.t_end else \
        f"reference at t = {data.t_end:g} s"
    ax.plot(*start, marker="o", color="k", ms=4, zorder=22)
    ax.plot(*end, marker="s", color="k", ms=4, zorder=22)
    arrow = {"arrowstyle": "-", "color": "0.3", "lw": 0.7}
    ax.annotate(f"start ({start[0]:.2f}, {start[1]:.2f})", start, xytext=(45, 18),
                textcoords="offset points", fontsize=8, zorder=23, arrowprops=arrow,
                annotation_clip=False)
    ax.annotate(f"{end_name} ({end[0]:.2f}, {end[1]:.2f})", end, xytext=(0, -30),
                textcoords="offset points", fontsize=8, zorder=23, ha="center",
                arrowprops=arrow, annotation_clip=False)
    handles.append(Line2D([], [], color="#8a5a1e", lw=7, label="object (between the tips)"))
    handles.append(Line2D([], [], ls="none", marker="o", ms=3.5, color="k",
                          label="contacts (arm tips)"))
    path_handles, _ = ax.get_legend_handles_labels()
    ax.set_aspect("equal")
    ax.set_xlabel("$x$ [m]")
    ax.set_ylabel("$y$ [m]")
    ax.grid(True, alpha=0.25)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    legend_row(fig, legend_ax, handles + path_handles)
    joints = "+".join(str(a.nq) for a in arms)
    title = (f"Motion of run {data.name} ({joints} joints): {len(frames)} instants evenly "
             f"spaced along the reference path, light to dark")
    if data.partial:
        title += f"\nstopped early ({failure_reason(data)}); drawn up to t = {data.t_end:g} s"
    ax.set_title(title, fontsize=10)
    return fit_to_canvas(fig)


def path_instants(data, count, t_end):
    """Sample indices of ``count`` instants evenly spaced along the reference path p̄_a.

    Args:
        data: :class:`RunData`.
        count: number of instants (>= 2).
        t_end: end of the motion [s].

    Returns:
        list of ints, non-decreasing, the first at t = 0.
    """
    last = int(np.searchsorted(data.t, t_end, side="right")) - 1
    last = max(0, min(last, len(data.t) - 1))
    ref = np.column_stack([data["p_a_ref_x"], data["p_a_ref_y"]])[: last + 1]
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(ref, axis=0).T))])
    if arc[-1] <= 0.0:
        times = np.linspace(0.0, float(data.t[last]), count)
        return [int(np.argmin(np.abs(data.t - tk))) for tk in times]
    targets = np.linspace(0.0, arc[-1], count)
    return [int(min(np.searchsorted(arc, a), last)) for a in targets]


def _limits(frames, arms, pad=0.06):
    pts = np.vstack([p for frame in frames for p in frame]
                    + [np.asarray(a.base, dtype=float)[None, :2] for a in arms])
    lo = pts.min(axis=0) - pad
    hi = pts.max(axis=0) + pad
    lo[1] = min(lo[1], pts[:, 1].min() - 0.09)
    hi[1] += 0.04
    return lo, hi


def _mix(c0, c1, w):
    a = np.array(matplotlib.colors.to_rgb(c0))
    b = np.array(matplotlib.colors.to_rgb(c1))
    return tuple(float(v) for v in (1 - w) * a + w * b)


def make_figures(results_dir, runs, arms=None, kinematics=None, jobs=1):
    """Write every static figure of ``runs`` into ``results_dir/figures``.

    Args:
        results_dir: results folder.
        runs: dict run name -> :class:`RunData` (:func:`load_runs`, :func:`runs_from_results`).
        arms: ``Scenario.arms``; the motion sketch is skipped when None.
        kinematics: passed to :func:`motion_figure`.
        jobs: processes drawing the figures (forked; 1: all in this process). Each figure is
            drawn by one process, as it would be alone: the files are the same.

    Returns:
        dict figure stem -> PNG path, in report order.
    """
    t_f = motion_end_time(_reference_run(runs))
    tasks = []
    if arms is not None:
        tasks.append(("motion", lambda: motion_figure(runs, arms, t_f=t_f,
                                                      kinematics=kinematics)))
    tasks.append(("comparison", lambda: comparison_figure(runs, t_f)))
    tasks.append(("tracking", lambda: tracking_figure(runs, t_f)))
    for name, data in runs.items():
        tasks.append((f"internal_{name}", (lambda d: lambda: internal_figure(d, t_f))(data)))
    return draw_figures(results_dir, tasks, jobs, first="tracking")


def draw_figures(results_dir, tasks, jobs=1, first=None):
    """Build and save each figure of ``tasks``, a list of ``(stem, build)`` with ``build()``
    returning the figure, in ``jobs`` forked processes (1: in this one); ``first``: the stem
    to start with (the most expensive, so that the processes finish together).

    Returns:
        dict stem -> PNG path, in the order of ``tasks``.
    """
    global _FIGURE_JOBS
    _FIGURE_JOBS = (results_dir, tasks)
    if jobs > 1 and len(tasks) > 1 and "fork" in multiprocessing.get_all_start_methods():
        context = multiprocessing.get_context("fork")
        with concurrent.futures.ProcessPoolExecutor(min(jobs, len(tasks)), context) as pool:
            order = sorted(range(len(tasks)), key=lambda i: tasks[i][0] != first)
            paths = dict(zip(order, pool.map(_draw_task, order)))
        return {tasks[i][0]: paths[i] for i in range(len(tasks))}
    return {stem: _draw_task(i) for i, (stem, _) in enumerate(tasks)}


_FIGURE_JOBS = None
"""(results_dir, [(stem, build)]) of the current :func:`draw_figures` (read by forked
workers)."""


def _draw_task(index):
    results_dir, tasks = _FIGURE_JOBS
    stem, build = tasks[index]
    # A figure's artists live until it is saved: the cycle collector would only walk them
    # (about 7 % of a figure's time). They are collected when it runs again.
    collecting = gc.isenabled()
    gc.disable()
    try:
        return _save(build(), results_dir, stem)
    finally:
        if collecting:
            gc.enable()


def _save(fig, results_dir, stem):
    return save_figure(fig, results_dir, stem)[0]


__all__ = [
    "PALETTE", "SCHEME_TITLES", "BIAS_RELATIVE", "BIAS_FLOOR", "BIAS_RULE", "ResultsError",
    "RunData", "load_summary", "load_run", "default_runs", "load_runs", "runs_from_results",
    "run_palette", "assign_colours", "run_colour", "scheme_title", "short_name", "run_labels",
    "internal_bias", "bias_statement", "failure_statement", "motion_end_time",
    "reference_end_time", "legend_row", "fit_to_canvas", "freeze_layout", "save_figure",
    "internal_figure", "comparison_figure", "tracking_figure", "arm_geometry", "draw_base",
    "draw_arms", "object_segment", "path_instants",
    "motion_figure", "make_figures", "draw_figures",
]
