"""Static figures of a `coop run` results folder (PNG and SVG, matplotlib Agg).

The results folder holds ``<run>.csv`` and ``summary.json`` as described in docs/output.md.
Every ``*_figure`` function returns the :class:`matplotlib.figure.Figure` it built, so that its
data can be inspected; :func:`save_figure` writes it to ``DIR/figures/<stem>.png`` and ``.svg``.
"""

import json
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Polygon, Rectangle  # noqa: E402

PALETTE = {
    "object_space": "#1f77b4",
    "joint_space": "#d62728",
    "object_space_task_spec": "#2ca02c",
}
"""Colour of each scheme (keyed by run or controller name), used by every figure."""

EXTRA_COLOURS = ("#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf", "#7f7f7f")

SCHEME_TITLES = {
    "object_space": "Scheme 1: control in object space (Fig. 1)",
    "joint_space": "Scheme 2: control in joint space (Fig. 2)",
    "object_space_task_spec": "Scheme 3: object space, task-space specification (Fig. 3)",
}

SHORT_NAMES = {
    "object_space": "Scheme 1 (object space)",
    "joint_space": "Scheme 2 (joint space)",
    "object_space_task_spec": "Scheme 3 (object space, task spec.)",
}

PAPER_FIGURES = {"object_space": "Fig. 5", "joint_space": "Fig. 6",
                 "object_space_task_spec": "Fig. 7"}

H_R_COLUMNS = ("h_r_fx", "h_r_fy", "h_r_m")
H_R_LABELS = (r"$f_x$ [N]", r"$f_y$ [N]", r"$m$ [N$\cdot$m]")
H_R_UNITS = ("N", "N", "N·m")

REQUIRED_COLUMNS = ("t", "p_a_x", "p_a_y", "p_a_ref_x", "p_a_ref_y") + H_R_COLUMNS

DPI = 150


class ResultsError(Exception):
    """A results folder, or one of its files, is missing or malformed."""


class RunData:
    """The columns of one ``<run>.csv``.

    Attributes:
        name: run name.
        controller: controller name from summary.json (or the run name if unknown).
        path: the CSV file.
        columns: mapping column name -> ndarray (n,), SI units as in docs/output.md.
        arm_names: arm names in CSV order.
    """

    def __init__(self, name, path, columns, controller=None):
        self.name = name
        self.path = Path(path)
        self.columns = columns
        self.controller = controller or name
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
    return summary


def load_run(results_dir, run, controller=None):
    """Read ``results_dir/<run>.csv`` into a :class:`RunData`.

    Raises:
        ResultsError: the file is missing, has no data rows, lacks a required column or holds a
            value that is not a number.
    """
    path = Path(results_dir) / f"{run}.csv"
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
    missing = [c for c in REQUIRED_COLUMNS if c not in header]
    if missing:
        raise ResultsError(f"{path}: malformed: missing column(s) {', '.join(missing)}")
    columns = {name: data[:, i] for i, name in enumerate(header)}
    return RunData(run, path, columns, controller)


def load_runs(results_dir, runs=None, summary=None):
    """Read the CSV of each run; ``runs`` defaults to the successful runs of summary.json.

    Returns:
        dict run name -> :class:`RunData`, in the order of ``runs``.
    """
    summary = summary if summary is not None else load_summary(results_dir)
    if runs is None:
        runs = list(summary["runs"])
    out = {}
    for run in runs:
        info = summary["runs"].get(run, {})
        out[run] = load_run(results_dir, run, info.get("controller") if info else None)
    return out


def run_colour(run, controller=None, index=0):
    """Colour of a run: :data:`PALETTE` by run name, then by controller, else a fixed cycle."""
    if run in PALETTE:
        return PALETTE[run]
    if controller in PALETTE:
        return PALETTE[controller]
    return EXTRA_COLOURS[index % len(EXTRA_COLOURS)]


def scheme_title(data):
    """Long title of the scheme a run uses, e.g. "Scheme 2: control in joint space (Fig. 2)"."""
    return SCHEME_TITLES.get(data.name) or SCHEME_TITLES.get(data.controller, data.controller)


def short_name(data):
    """Legend label of a run."""
    label = SHORT_NAMES.get(data.name) or SHORT_NAMES.get(data.controller)
    if label is None:
        return data.name
    if data.name not in SHORT_NAMES:
        return f"{data.name}: {label}"
    return label


def motion_end_time(data):
    """End of the reference motion t_f [s]: first sample after which p̄_a stays constant.

    Returns None if the reference never moves or is still moving at the last sample.
    """
    ref = np.column_stack([data["p_a_ref_x"], data["p_a_ref_y"]])
    moving = np.nonzero(np.any(ref != ref[-1], axis=1))[0]
    if moving.size == 0 or moving[-1] + 1 >= len(ref) - 1:
        return None
    return float(data.t[moving[-1] + 1])


def _new_figure(width, height):
    return Figure(figsize=(width, height), dpi=DPI, layout="constrained")


def _mark_tf(axes, t_f):
    if t_f is None:
        return
    for ax in axes:
        ax.axvline(t_f, color="0.35", lw=0.8, ls=":", zorder=1)


def _time_label(t_f, shaded=False):
    if t_f is None:
        return "time $t$ [s]"
    return f"time $t$ [s]        (dotted line: $t_f$ = {t_f:g} s, end of motion" + (
        "; shaded: settling)" if shaded else ")")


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
        fig.savefig(tmp, format=ext, dpi=DPI, metadata=_metadata(ext))
        os.replace(tmp, path)
        paths.append(path)
    return paths


def _metadata(ext):
    if ext == "svg":
        return {"Date": None}
    return {"Software": "coop.figures (matplotlib)"}


def internal_figure(data, t_f=None):
    """Internal wrench h_r of one run against time: the counterpart of the paper's Figs. 5-7.

    Args:
        data: :class:`RunData`.
        t_f: end of motion [s] marked with a vertical line; default :func:`motion_end_time`.

    Returns:
        Figure with three stacked axes (f_x [N], f_y [N], m [N·m]) sharing the time axis.
    """
    t_f = motion_end_time(data) if t_f is None else t_f
    fig = _new_figure(7.0, 6.0)
    axes = fig.subplots(3, 1, sharex=True)
    colour = run_colour(data.name, data.controller)
    for ax, column, label in zip(axes, H_R_COLUMNS, H_R_LABELS):
        ax.axhline(0.0, color="0.6", lw=0.6, zorder=1)
        ax.plot(data.t, data[column], color=colour, lw=1.4, label=column)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.margins(x=0)
    _mark_tf(axes, t_f)
    axes[-1].set_xlabel(_time_label(t_f))
    paper = PAPER_FIGURES.get(data.name) or PAPER_FIGURES.get(data.controller)
    what = "Internal forces $h_r$ (tension positive)" + (f", cf. paper {paper}" if paper else "")
    fig.suptitle(f"{data.name} \u2014 {scheme_title(data)}\n{what}", fontsize=11)
    return fig


def _final_value_labels(ax, entries, unit):
    """Write 'h_r(T)' and one coloured value per run in the right margin of ``ax``."""
    ax.annotate("at $T$:", xy=(1.0, 1.0), xycoords="axes fraction", xytext=(6, 0),
                textcoords="offset points", ha="left", va="top", fontsize=8, color="0.3")
    for i, (value, colour) in enumerate(entries):
        ax.annotate(f"{_fmt(value)} {unit}", xy=(1.0, 1.0), xycoords="axes fraction",
                    xytext=(6, -12 * (i + 1)), textcoords="offset points", ha="left",
                    va="top", fontsize=8, color=colour, fontweight="bold")


def _fmt(value):
    if value == 0 or abs(value) >= 0.01:
        return f"{value:+.2f}"
    return f"{value:+.1e}"


def comparison_figure(runs, t_f=None):
    """The schemes' internal wrenches overlaid, with the final value of each written alongside.

    Args:
        runs: dict run name -> :class:`RunData`.
        t_f: end of motion [s]; default from the first run.

    Returns:
        Figure; ``fig.axes[0:3]`` are the f_x [N], f_y [N], m [N·m] panels, each holding one
        line per run, labelled with the run name, with exactly the CSV samples.
    """
    runs = list(runs.values())
    if t_f is None and runs:
        t_f = motion_end_time(runs[0])
    fig = _new_figure(10.0, 7.8)
    spec = fig.add_gridspec(4, 1, height_ratios=[1, 1, 1, 0.08])
    axes = []
    for row in range(3):
        axes.append(fig.add_subplot(spec[row, 0], sharex=axes[0] if axes else None))
    legend_ax = fig.add_subplot(spec[3, 0])
    legend_ax.axis("off")
    for ax, column, label, unit in zip(axes, H_R_COLUMNS, H_R_LABELS, H_R_UNITS):
        finals = []
        for i, data in enumerate(runs):
            colour = run_colour(data.name, data.controller, i)
            ax.plot(data.t, data[column], color=colour, lw=1.4, label=data.name)
            finals.append((float(data[column][-1]), colour))
        ax.axhline(0.0, color="0.6", lw=0.6, zorder=1)
        if t_f is not None:
            ax.axvspan(t_f, max(float(d.t[-1]) for d in runs), color="0.5", alpha=0.07,
                       lw=0, zorder=0)
        ax.grid(True, alpha=0.3)
        ax.margins(x=0)
        ax.set_ylabel(label)
        _final_value_labels(ax, finals, unit)
    _mark_tf(axes, t_f)
    for ax in axes[:-1]:
        ax.tick_params(labelbottom=False)
    axes[-1].set_xlabel(_time_label(t_f, shaded=True))
    handles = [Line2D([], [], color=run_colour(d.name, d.controller, i), lw=2,
                      label=short_name(d)) for i, d in enumerate(runs)]
    legend_ax.legend(handles=handles, loc="center", ncols=max(1, len(handles)), frameon=False)
    fig.suptitle("Internal forces $h_r$ of the schemes (tension positive): "
                 "only joint-space control keeps a steady-state bias", fontsize=11)
    return fig


def tracking_figure(runs, t_f=None):
    """Absolute position p_a against its reference p̄_a, and the tracking error norm.

    Args:
        runs: dict run name -> :class:`RunData`.
        t_f: end of motion [s]; default from the first run.

    Returns:
        Figure with three stacked axes: x [m], y [m] (reference dashed, once, in black; the runs
        solid) and |p̄_a − p_a| [mm] on a log scale.
    """
    runs = list(runs.values())
    if t_f is None and runs:
        t_f = motion_end_time(runs[0])
    fig = _new_figure(8.0, 7.5)
    ax_x, ax_y, ax_e = fig.subplots(3, 1, sharex=True)
    for i, data in enumerate(runs):
        colour = run_colour(data.name, data.controller, i)
        ax_x.plot(data.t, data["p_a_x"], color=colour, lw=1.2, label=short_name(data))
        ax_y.plot(data.t, data["p_a_y"], color=colour, lw=1.2, label=short_name(data))
        err = data.tracking_error() * 1e3
        ax_e.plot(data.t, np.where(err > 0, err, np.nan), color=colour, lw=1.2,
                  label=short_name(data))
    if runs:
        ref = runs[0]
        ax_x.plot(ref.t, ref["p_a_ref_x"], color="k", lw=1.2, ls=(0, (5, 4)),
                  label=r"reference $\bar p_a$")
        ax_y.plot(ref.t, ref["p_a_ref_y"], color="k", lw=1.2, ls=(0, (5, 4)),
                  label=r"reference $\bar p_a$")
    ax_x.set_ylabel(r"$p_{a,x}$ [m]")
    ax_y.set_ylabel(r"$p_{a,y}$ [m]")
    ax_e.set_ylabel(r"$|\bar p_a - p_a|$ [mm]")
    ax_e.set_yscale("log")
    ax_e.set_xlabel(_time_label(t_f))
    for ax in (ax_x, ax_y, ax_e):
        ax.grid(True, alpha=0.3)
        ax.margins(x=0)
    _mark_tf((ax_x, ax_y, ax_e), t_f)
    ax_x.legend(loc="upper right", fontsize=8)
    ax_e.set_title("tracking error norm (log scale)", fontsize=9)
    fig.suptitle("Absolute position: reference (dashed) and actual, all schemes\n"
                 "(the curves coincide at this scale: the error norm is below)", fontsize=11)
    return fig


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
    """Motion sketch of the paper's Fig. 4: the arms at a few instants and the object path.

    Args:
        runs: dict run name -> :class:`RunData`.
        arms: sequence of ``coop.ArmModel`` (``Scenario.arms``).
        run: run whose configurations are drawn; default the first.
        instants: number of instants, evenly spaced along the reference path over [0, t_f]
            (over the horizon if the path has zero length).
        t_f: end of motion [s]; default :func:`motion_end_time`.
        kinematics: ``f(arm, q) -> ndarray (nq+1, 2)``; default ``coop.joint_positions``.

    Returns:
        Figure with one equal-aspect axes in m.
    """
    names = list(runs)
    data = runs[run or names[0]]
    t_f = motion_end_time(data) if t_f is None else t_f
    t_end = t_f if t_f is not None else float(data.t[-1])
    indices = path_instants(data, max(2, instants), t_end)
    frames = arm_geometry(arms, data, indices, kinematics)

    lo, hi = _limits(frames, arms)
    aspect = (hi[1] - lo[1]) / (hi[0] - lo[0])
    fig = _new_figure(9.0, min(9.0, 1.2 + 6.4 * aspect))
    ax = fig.subplots()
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
    colour = run_colour(data.name, data.controller)
    ax.plot(data["p_a_x"], data["p_a_y"], color=colour, lw=3.0, alpha=0.8, zorder=20,
            solid_capstyle="round", label=f"actual $p_a$ ({data.name})")
    ax.plot(data["p_a_ref_x"], data["p_a_ref_y"], color="k", lw=1.0, ls=(0, (4, 3)),
            zorder=21, label=r"reference path $\bar p_a$")
    start = (data["p_a_ref_x"][0], data["p_a_ref_y"][0])
    goal = (data["p_a_ref_x"][-1], data["p_a_ref_y"][-1])
    ax.plot(*start, marker="o", color="k", ms=4, zorder=22)
    ax.plot(*goal, marker="s", color="k", ms=4, zorder=22)
    arrow = {"arrowstyle": "-", "color": "0.3", "lw": 0.7}
    ax.annotate(f"start ({start[0]:.2f}, {start[1]:.2f})", start, xytext=(45, 18),
                textcoords="offset points", fontsize=8, zorder=23, arrowprops=arrow)
    ax.annotate(f"goal ({goal[0]:.2f}, {goal[1]:.2f})", goal, xytext=(0, -30),
                textcoords="offset points", fontsize=8, zorder=23, ha="center",
                arrowprops=arrow)
    handles.append(Line2D([], [], color="#8a5a1e", lw=7, label="object (between the tips)"))
    handles.append(Line2D([], [], ls="none", marker="o", ms=3.5, color="k",
                          label="contacts (arm tips)"))
    path_handles, _ = ax.get_legend_handles_labels()
    ax.legend(handles=handles + path_handles, loc="upper left", bbox_to_anchor=(1.02, 1.0),
              fontsize=8, frameon=False)
    ax.set_aspect("equal")
    ax.set_xlabel("$x$ [m]")
    ax.set_ylabel("$y$ [m]")
    ax.grid(True, alpha=0.25)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_title(f"Required motion (cf. paper Fig. 4): {len(frames)} instants evenly spaced "
                 f"along the path, light to dark", fontsize=10)
    return fig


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


def make_figures(results_dir, runs, arms=None, kinematics=None):
    """Write every static figure of ``runs`` into ``results_dir/figures``.

    Args:
        results_dir: results folder.
        runs: dict run name -> :class:`RunData`.
        arms: ``Scenario.arms``; the motion sketch is skipped when None.
        kinematics: passed to :func:`motion_figure`.

    Returns:
        dict figure stem -> PNG path, in report order.
    """
    written = {}
    t_f = motion_end_time(next(iter(runs.values())))
    if arms is not None:
        written["motion"] = _save(motion_figure(runs, arms, t_f=t_f, kinematics=kinematics),
                                  results_dir, "motion")
    written["comparison"] = _save(comparison_figure(runs, t_f), results_dir, "comparison")
    written["tracking"] = _save(tracking_figure(runs, t_f), results_dir, "tracking")
    for name, data in runs.items():
        written[f"internal_{name}"] = _save(internal_figure(data, t_f), results_dir,
                                            f"internal_{name}")
    return written


def _save(fig, results_dir, stem):
    return save_figure(fig, results_dir, stem)[0]


__all__ = [
    "PALETTE", "SCHEME_TITLES", "ResultsError", "RunData", "load_summary", "load_run",
    "load_runs", "run_colour", "scheme_title", "short_name", "motion_end_time", "save_figure",
    "internal_figure", "comparison_figure", "tracking_figure", "arm_geometry", "draw_base",
    "draw_arms", "object_segment", "path_instants", "motion_figure", "make_figures",
]

