"""Figures of a results folder in the object-space form: spatial runs and runs of N arms.

The CSV columns are those of docs/output.md ("Object-space runs"): the object pose error
``e_p_o`` [m] and ``e_R_o`` [rad] (angle of the log map), the external wrench ``h_a_*`` and the
N − 1 internal wrenches ``h_r_*`` (two arms) or ``h_r1_*`` … (N > 2) at the object centre in the
world frame, and the joint torques ``tau_<arm>_<k>``. summary.json names the internal wrenches
and their components (``runs.<run>.internal_wrenches``), so nothing here depends on the number of
arms or on the space: a planar run has the components (fx, fy, m), a spatial one
(fx, fy, fz, mx, my, mz).

Figures, each generic in the number of arms and runs, titles from the data:

- ``tracking``: position and orientation error of the object, every run;
- ``comparison``: |force| and |moment| of each internal wrench, every run;
- ``internal_<run>``: each internal wrench of one run, component by component;
- ``external``: the external wrench h_a of every run, component by component;
- ``torques_<run>``: each arm's joint torques of one run, as fractions of their effort limits
  when every joint has one (the plant saturates there), else in N·m.
"""

import math

import numpy as np
from matplotlib.lines import Line2D

from . import figures
from .figures import _mark_tf, _new_figure, _num, _time_label, fit_to_canvas, legend_row

REQUIRED_COLUMNS = figures.OBJECT_SPACE_REQUIRED_COLUMNS
COMPONENT_STYLES = {"x": "-", "y": (0, (5, 2)), "z": (0, (1, 1.5)), "": "-"}
"""Line style of a wrench component by its axis (a planar moment has none)."""
COMPONENT_COLOURS = {"x": "#1f77b4", "y": "#d62728", "z": "#2ca02c", "": "#9467bd"}
"""Colour of a component in the one-run figures."""


def is_object_space(summary):
    """True when summary.json describes runs in the object-space form (its "form"; a folder
    written before "form" was recorded: its runs list internal wrenches)."""
    if "form" in summary:
        return summary["form"] == "object_space"
    runs = list(summary.get("runs", {}).values())
    return any("internal_wrenches" in r for r in runs)


def internal_wrenches(summary):
    """The internal wrenches of the folder's runs: list of ``(name, components)``, e.g.
    ``[("h_r", ["fx", "fy", "fz", "mx", "my", "mz"])]`` for two spatial arms, from the first run
    that lists them; empty when no run does."""
    for info in summary.get("runs", {}).values():
        wrenches = info.get("internal_wrenches")
        if wrenches:
            return [(name, list(w["components"])) for name, w in wrenches.items()]
    return []


def split_components(components):
    """``(force, moment)`` components of a wrench: those named f… and m…."""
    return ([c for c in components if c.startswith("f")],
            [c for c in components if c.startswith("m")])


def _axis(component):
    return component[1:] if len(component) > 1 else ""


def wrench_symbol(prefix):
    """The mathtext symbol of a wrench column prefix: "h_r1" -> "$h_{r1}$"."""
    base, _, index = prefix.partition("_")
    return f"${base}_{{{index}}}$"


def force_norm(data, prefix, components):
    """|(prefix_c for c in components)| of every sample of a run, ndarray (n,)."""
    return np.sqrt(sum(data[f"{prefix}_{c}"] ** 2 for c in components))



def motion_end_time(data):
    """End of the object's reference motion t_f [s]: the first sample after which every
    ``*_o_ref*`` column stays constant; None if it never moves or still moves at the end."""
    return figures.reference_end_time(data, [k for k in data.columns if "_o_ref" in k])


def load_runs(results_dir, runs=None, summary=None, controllers=None):
    """:func:`coop.figures.load_runs` for object-space CSV files (their own required
    columns); raises :class:`coop.figures.ResultsError` naming the file."""
    return figures.load_runs(results_dir, runs, summary, controllers, REQUIRED_COLUMNS)


def _time_axes(fig, rows, cols, legend=True, **kwargs):
    """``rows`` × ``cols`` axes sharing the time axis, plus a legend row below (when
    ``legend``): returns (axes as a 2-D list, the legend's axes or None)."""
    ratios = [1.0] * rows + ([0.05] if legend else [])
    spec = fig.add_gridspec(len(ratios), cols, height_ratios=ratios, **kwargs)
    axes = []
    first = None
    for r in range(rows):
        row = []
        for c in range(cols):
            ax = fig.add_subplot(spec[r, c], sharex=first)
            first = first or ax
            ax.grid(True, alpha=0.3)
            if r < rows - 1:
                ax.tick_params(labelbottom=False)
            row.append(ax)
        axes.append(row)
    legend_ax = fig.add_subplot(spec[rows, :]) if legend else None
    return axes, legend_ax


def _finish(fig, runs, lines, t_f, axes, t_max):
    stopped = figures.failure_statement(runs)
    if stopped:
        lines.append(stopped)
    flat = [ax for row in axes for ax in row]
    for ax in flat:
        ax.set_xlim(0.0, t_max)
    _mark_tf(flat, t_f)
    for ax in axes[-1]:
        ax.set_xlabel(_time_label(t_f))
    fig.suptitle("\n".join(lines), fontsize=10)
    return fit_to_canvas(fig)


def tracking_figure(runs, t_f=None):
    """Object position error |p̄_o − p_o| [mm] and orientation error (angle of the log map of
    R̄_oᵀ R_o) [mrad] of every run, log scale.

    Returns:
        Figure; ``fig.axes[0]`` and ``fig.axes[1]`` hold one line per run (the CSV's ``e_p_o``
        in mm and ``e_R_o`` in mrad, zeros left out of the log scale), ``fig.axes[2]`` the
        legend. The title gives the largest of each error and its run.
    """
    runs = list(runs.values())
    t_f = motion_end_time(figures._reference_run(runs)) if t_f is None else t_f
    fig = _new_figure(8.0, 5.5)
    axes, legend_ax = _time_axes(fig, 2, 1)
    labels = figures.run_labels(runs)
    for (ax,), column, scale, label in zip(axes, ("e_p_o", "e_R_o"), (1e3, 1e3),
                                           (r"$|\bar p_o - p_o|$ [mm]",
                                            r"$|\log(\bar R_o^T R_o)|$ [mrad]")):
        for data in runs:
            values = data[column] * scale
            ax.plot(data.t, np.where(values > 0, values, np.nan), color=data.colour, lw=1.2,
                    marker="o" if len(data.t) < figures.FEW_SAMPLES else None, ms=3)
        ax.set_yscale("log")
        ax.set_ylabel(label)
        # Errors that start at round-off would squeeze the figure: five decades below the
        # largest at most.
        largest = max(float(np.max(d[column])) for d in runs) * scale
        if largest > 0:
            ax.set_ylim(bottom=largest * 1e-5)
    handles = [Line2D([], [], color=d.colour, lw=2, label=labels[d.name]) for d in runs]
    legend_row(fig, legend_ax, handles)
    lines = [figures.runs_title(runs, "Object pose error")]
    for column, what, unit in (("e_p_o", "position", "mm"), ("e_R_o", "orientation", "mrad")):
        worst = max(runs, key=lambda d: float(np.max(d[column])))
        k = int(np.argmax(worst[column]))
        lines.append(f"largest {what} error: {_num(worst[column][k] * 1e3, 3)} {unit} "
                     f"({worst.name}, t = {float(worst.t[k]):g} s)")
    return _finish(fig, runs, lines, t_f, axes, max(d.t_end for d in runs))


def comparison_figure(runs, wrenches, t_f=None):
    """|force| and |moment| of each internal wrench, every run overlaid.

    Args:
        runs: dict run name -> :class:`coop.figures.RunData`.
        wrenches: :func:`internal_wrenches` of the folder.

    Returns:
        Figure with one row per internal wrench, columns |f| [N] and |m| [N·m], one line per
        run; the legend gives each run's norms at its last sample.
    """
    runs = list(runs.values())
    t_f = motion_end_time(figures._reference_run(runs)) if t_f is None else t_f
    fig = _new_figure(10.0, 1.0 + 2.4 * len(wrenches))
    axes, legend_ax = _time_axes(fig, len(wrenches), 2)
    for row, (name, components) in zip(axes, wrenches):
        force, moment = split_components(components)
        label = wrench_symbol(name)
        for ax, part, unit in zip(row, (force, moment), ("N", r"N$\cdot$m")):
            for data in runs:
                ax.plot(data.t, force_norm(data, name, part), color=data.colour, lw=1.3,
                        marker="o" if len(data.t) < figures.FEW_SAMPLES else None, ms=3)
            what = "force" if part is force else "moment"
            ax.set_ylabel(f"|{what} of {label}| [{unit}]")
    labels = figures.run_labels(runs)
    handles = []
    for data in runs:
        ends = ", ".join(
            f"{name}: {_num(force_norm(data, name, split_components(c)[0])[-1], 3)} N, "
            f"{_num(force_norm(data, name, split_components(c)[1])[-1], 3)} N·m"
            for name, c in wrenches)
        handles.append(Line2D([], [], color=data.colour, lw=2,
                              label=f"{labels[data.name]} at t = {data.t_end:g} s: {ends}"))
    legend_row(fig, legend_ax, handles)
    lines = [figures.runs_title(runs, "Internal wrenches (norms of the force and moment parts, "
                                      "world frame, at the object centre)")]
    return _finish(fig, runs, lines, t_f, axes, max(d.t_end for d in runs))


def _components_figure(runs, prefixes, title_lines, t_f, row_names):
    """One row per (run, prefix) pair in ``prefixes`` (list of ``(data, prefix, components)``),
    columns force / moment, one line per component."""
    fig = _new_figure(10.0, 1.0 + 2.2 * len(prefixes))
    axes, legend_ax = _time_axes(fig, len(prefixes), 2)
    axes_seen = []
    for row, (data, prefix, components), row_name in zip(axes, prefixes, row_names):
        for ax, part, unit in zip(row, split_components(components), ("N", r"N$\cdot$m")):
            for c in part:
                ax.plot(data.t, data[f"{prefix}_{c}"], color=COMPONENT_COLOURS[_axis(c)],
                        ls=COMPONENT_STYLES[_axis(c)], lw=1.2,
                        marker="o" if len(data.t) < figures.FEW_SAMPLES else None, ms=3)
                if _axis(c) not in axes_seen:
                    axes_seen.append(_axis(c))
            ax.axhline(0.0, color="0.6", lw=0.6, zorder=1)
            what = "force" if part and part[0].startswith("f") else "moment"
            ax.set_ylabel(f"{row_name}\n{what} [{unit}]")
    handles = [Line2D([], [], color=COMPONENT_COLOURS[a], ls=COMPONENT_STYLES[a], lw=1.6,
                      label=f"{a} component" if a else "moment about z (planar)")
               for a in axes_seen]
    legend_row(fig, legend_ax, handles)
    return _finish(fig, runs, title_lines, t_f, axes, max(d.t_end for d in runs))


def _wrench_end(data, prefix, components):
    return "(" + ", ".join(_num(data[f"{prefix}_{c}"][-1], 4) for c in components) + ")"


def internal_figure(data, wrenches, t_f=None):
    """Each internal wrench of one run, component by component (world frame, at the object
    centre): one row per wrench, columns force [N] and moment [N·m]; the title gives each
    wrench at the last sample."""
    t_f = motion_end_time(data) if t_f is None else t_f
    lines = [f"{data.name} \u2014 {figures.scheme_title(data)}: internal wrenches"]
    for name, components in wrenches:
        lines.append(f"{name}(t = {data.t_end:g} s) = {_wrench_end(data, name, components)} "
                     f"({', '.join(components)}; N, N\u00b7m)")
    prefixes = [(data, name, components) for name, components in wrenches]
    return _components_figure([data], prefixes, lines, t_f,
                              [wrench_symbol(name) for name, _ in wrenches])


def external_figure(runs, components, t_f=None):
    """The external wrench h_a (world frame, at the object centre) of every run, component by
    component: one row per run, columns force [N] and moment [N·m]."""
    runs = list(runs.values())
    t_f = motion_end_time(figures._reference_run(runs)) if t_f is None else t_f
    lines = [figures.runs_title(runs, "External wrench $h_a$ on the object (world frame, at "
                                      "its centre)")]
    for data in runs:
        lines.append(f"{data.name}: h_a(t = {data.t_end:g} s) = "
                     f"{_wrench_end(data, 'h_a', components)}")
    prefixes = [(data, "h_a", components) for data in runs]
    return _components_figure(runs, prefixes, lines, t_f, [d.name for d in runs])


def torque_unit(prismatic):
    """The axis label of one arm's joint efforts: τ [N·m] for revolute joints, f [N] for
    prismatic ones (``prismatic``: one bool per joint), both with the prismatic joints named."""
    if not any(prismatic):
        return r"$\tau_k$ [N$\cdot$m]"
    if all(prismatic):
        return r"$f_k$ [N]"
    joints = ", ".join(str(k) for k, p in enumerate(prismatic, start=1) if p)
    return r"$\tau_k$ [N$\cdot$m]," + f" joint {joints} [N]"


def torques_figure(data, arm_limits, info=None, t_f=None, prismatic=None):
    """Each arm's joint torques of one run: one axes per arm, one line per joint.

    Args:
        data: :class:`coop.figures.RunData`.
        arm_limits: list of ``(arm name, effort limits)`` in arm order.
        info: the run's entry of summary.json (its ``peak_torque_over_limit`` and
            ``torque_limits_hit`` go into the title), or None.
        prismatic: per arm, whether each joint is prismatic (``Scenario.prismatic_joints``):
            its effort is drawn in N; None: every joint revolute.

    Returns:
        Figure; when every joint of the run has a finite limit, the lines are τ_k / τ_max,k with
        the limits ±1 marked, else τ_k [N·m].
    """
    t_f = motion_end_time(data) if t_f is None else t_f
    relative = all(math.isfinite(e) and e > 0 for _, limits in arm_limits for e in limits)
    fig = _new_figure(10.0, 1.0 + 2.0 * len(arm_limits))
    axes, legend_ax = _time_axes(fig, len(arm_limits), 1)
    cmap = figures.run_palette(max(len(limits) for _, limits in arm_limits))
    prismatic = prismatic or [[False] * len(limits) for _, limits in arm_limits]
    for (ax,), (arm, limits), kinds in zip(axes, arm_limits, prismatic):
        for k, effort in enumerate(limits, start=1):
            tau = data[f"tau_{arm}_{k}"]
            ax.plot(data.t, tau / effort if relative else tau, color=cmap[k - 1], lw=1.1)
        if relative:
            for bound in (-1.0, 1.0):
                ax.axhline(bound, color="k", lw=0.9, ls=(0, (5, 3)), zorder=1)
            ax.set_ylabel(f"{arm}\n" + r"$\tau_k / \tau_{k,\max}$")
        else:
            ax.set_ylabel(f"{arm}\n" + torque_unit(kinds))
    n_joints = max(len(limits) for _, limits in arm_limits)
    handles = [Line2D([], [], color=cmap[k], lw=2, label=f"joint {k + 1}")
               for k in range(n_joints)]
    if relative:
        handles.append(Line2D([], [], color="k", lw=0.9, ls=(0, (5, 3)),
                              label="effort limit (the plant saturates there)"))
    legend_row(fig, legend_ax, handles)
    lines = [f"{data.name} \u2014 {figures.scheme_title(data)}: joint torques"
             + (" relative to the effort limits" if relative else "")]
    info = info or {}
    peak = info.get("peak_torque_over_limit")
    if peak:
        lines.append(f"largest demanded |τ| / τ_max: {_num(peak['ratio'], 3)} "
                     f"(joint {peak['joint']})")
    hits = info.get("torque_limits_hit")
    if hits:
        lines.append("limits hit: " + "; ".join(
            f"{joint} ({hit['instants']} instants from t = {hit['first_time']:g} s, demand up "
            f"to {_num(hit['peak_demand_over_limit'], 3)} × the limit)"
            for joint, hit in hits.items()))
    elif hits is not None:
        lines.append("no demanded torque exceeded its limit")
    return _finish(fig, [data], lines, t_f, axes, data.t_end)


def figure_tasks(summary, runs, arm_limits=None, prismatic=None):
    """The figures of an object-space folder: list of ``(stem, build)`` (see
    :func:`coop.figures.draw_figures`); ``arm_limits``: list of ``(arm, effort limits)`` for
    the torque figures (None: left out); ``prismatic``: per arm, whether each joint is
    prismatic (None: every joint revolute)."""
    wrenches = internal_wrenches(summary)
    ref = figures._reference_run(runs)
    t_f = motion_end_time(ref)
    h_a = [c[len("h_a_"):] for c in ref.columns
           if c.startswith("h_a_") and not c.startswith("h_a_obj_")]
    tasks = [("tracking", lambda: tracking_figure(runs, t_f)),
             ("comparison", lambda: comparison_figure(runs, wrenches, t_f)),
             ("external", lambda: external_figure(runs, h_a, t_f))]
    for name, data in runs.items():
        tasks.append((f"internal_{name}",
                      (lambda d: lambda: internal_figure(d, wrenches, t_f))(data)))
    if arm_limits:
        for name, data in runs.items():
            info = summary["runs"].get(name)
            tasks.append((f"torques_{name}",
                          (lambda d, i: lambda: torques_figure(d, arm_limits, i, t_f,
                                                               prismatic))(data, info)))
    return tasks


CAPTIONS = {
    "tracking": "Object pose error of every run: position |p\u0304_o \u2212 p_o| and "
                "orientation (angle of the log map of R\u0304_o\u1d40 R_o), log scale.",
    "comparison": "Norms of the force and moment parts of each internal wrench (world frame, "
                  "at the object centre), every run overlaid.",
    "external": "External wrench h_a on the object (world frame, at its centre) of every run.",
}


def caption(stem, runs):
    """The report's caption of figure ``stem``."""
    if stem in CAPTIONS:
        return CAPTIONS[stem]
    for prefix, text in (("internal_", "Internal wrenches of run {} \u2013 {}, component by "
                                       "component."),
                         ("torques_", "Joint torques of run {} \u2013 {}, per arm.")):
        if stem.startswith(prefix):
            name = stem[len(prefix):]
            data = runs.get(name)
            text = text.format(name, figures.scheme_title(data) if data else name)
            if data is not None and data.partial:
                text += (f" The run stopped early ({data.failure}); drawn up to its last "
                         f"sample, t = {data.t_end:g} s.")
            return text
    return stem


__all__ = ["REQUIRED_COLUMNS", "is_object_space", "internal_wrenches", "split_components",
           "wrench_symbol", "force_norm", "torque_unit",
           "motion_end_time", "load_runs", "tracking_figure", "comparison_figure",
           "internal_figure", "external_figure", "torques_figure", "figure_tasks", "caption"]
