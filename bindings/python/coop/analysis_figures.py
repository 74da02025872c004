"""Figures of an ``analysis.json`` (``coop analyze``), and their part of ``report.html``.

- ``analysis_eigenvalues``: the closed loop's eigenvalues in the complex plane, one panel per
  run, one colour per linearization instant, crosses at the steady state;
- ``analysis_ellipsoids``: the velocity and force ellipses of the object (docs/analysis.md §5)
  drawn on the motion sketch at samples along the path;
- ``analysis_periods``: per run, the largest stable RK4 and Euler steps and zero-order-hold
  period, against the requested period.

``python3 -m coop.analysis_figures DIR`` draws them into ``DIR/figures``; exit code 2 when
``DIR/analysis.json`` is missing or malformed.
"""

import html
import json
import math
import sys
from pathlib import Path

import numpy as np

from . import figures
from .page import data_uri

STEMS = ("analysis_eigenvalues", "analysis_ellipsoids", "analysis_periods")

CAPTIONS = {
    "analysis_eigenvalues": "Eigenvalues of the closed loop linearized on the reference at each "
                            "instant (dots) and at the predicted steady state (crosses), per run; "
                            "both axes symmetric-logarithmic [1/s].",
    "analysis_ellipsoids": "Manipulability of the held object along the path: velocity ellipses "
                           "(blue, |q\u0307| \u2264 1 rad/s) and force ellipses (orange, "
                           "|\u03c4| \u2264 1 N\u00b7m), scaled as the legend says, on the arms at "
                           "the reference configurations.",
    "analysis_periods": "Largest stable RK4 and explicit-Euler steps and zero-order-hold control "
                        "period per run (minimum over the instants and the steady state); the "
                        "dashed line is the requested period, the label the gain scale that "
                        "makes it stable.",
}


def load_analysis(folder):
    """The parsed ``folder/analysis.json``."""
    with open(Path(folder) / "analysis.json", encoding="utf-8") as f:
        return json.load(f)


def _label(name):
    return figures.SHORT_NAMES.get(name, name)


def eigenvalue_figure(analysis):
    runs = analysis["runs"]
    n = max(1, len(runs))
    fig = figures._new_figure(4.2 * n, 4.0)
    axes = fig.subplots(1, n, squeeze=False)[0]
    instants = analysis["instants"]
    colours = [matplotlib_colour(k, len(instants)) for k in range(len(instants))]
    for ax, (name, run) in zip(axes, runs.items()):
        imag = [abs(e[1]) for p in run["instants"] + [run["steady_state"]] for e in p["eigenvalues"]]
        limit = max(10.0, 2.0 * max(imag, default=0.0))
        for k, point in enumerate(run["instants"]):
            ev = np.array(point["eigenvalues"], dtype=float).reshape(-1, 2)
            ax.scatter(ev[:, 0], ev[:, 1], s=18, color=colours[k], label=f"t = {point['t']:g} s",
                       zorder=3)
        ev = np.array(run["steady_state"]["eigenvalues"], dtype=float).reshape(-1, 2)
        ax.scatter(ev[:, 0], ev[:, 1], s=30, marker="x", color="black", label="steady state",
                   zorder=4)
        ax.set_xscale("symlog", linthresh=1.0)
        ax.set_yscale("symlog", linthresh=1.0)
        ax.set_ylim(-limit, limit)
        ax.axvline(0.0, color="0.6", lw=0.8)
        ax.axhline(0.0, color="0.6", lw=0.8)
        ax.set_xlabel(r"Re $\lambda$ [1/s]")
        ax.set_ylabel(r"Im $\lambda$ [1/s]")
        fast = run["steady_state"]["fastest"]["eigenvalue"]
        slow = run["steady_state"]["slowest"]["eigenvalue"]
        ax.set_title(f"{_label(name)}\nslowest {slow[0]:.3g}{slow[1]:+.3g}i, fastest "
                     f"{fast[0]:.3g}{fast[1]:+.3g}i", fontsize=9)
        ax.grid(True, which="major", alpha=0.3)
        ax.legend(fontsize=figures.LEGEND_FONT, loc="lower left")
    return fig


def matplotlib_colour(k, n):
    from matplotlib import colormaps
    return colormaps["viridis"](0.15 + 0.7 * (k / max(1, n - 1)))


def _ellipse_points(e, centre, scale):
    a, b = e["major"], e["minor"]
    if a is None or b is None or not math.isfinite(a) or not math.isfinite(b):
        return None
    s = np.linspace(0.0, 2.0 * math.pi, 73)
    c, d = math.cos(e["angle"]), math.sin(e["angle"])
    x = scale * (a * np.cos(s) * c - b * np.sin(s) * d)
    y = scale * (a * np.cos(s) * d + b * np.sin(s) * c)
    return centre[0] + x, centre[1] + y


def ellipsoid_figure(analysis, drawn=5):
    path = analysis.get("manipulability") or []
    fig = figures._new_figure(6.0, 5.2)
    ax = fig.subplots()
    if not path:
        ax.text(0.5, 0.5, "no manipulability (needs two arms)", ha="center", transform=ax.transAxes)
        return fig
    picks = sorted(set(int(round(k)) for k in np.linspace(0, len(path) - 1, min(drawn, len(path)))))
    v_max = max(p["velocity_ellipse"]["major"] for p in path)
    f_max = max(p["force_ellipse"]["major"] or 0.0 for p in path)
    size = 0.06  # m on the sketch for the largest ellipse
    v_scale = size / v_max if v_max else 1.0
    f_scale = size / f_max if f_max else 1.0
    for rank, k in enumerate(picks):
        p = path[k]
        shade = 0.75 - 0.6 * rank / max(1, len(picks) - 1)
        colour = (shade, shade, shade)
        frame = [np.asarray(a, dtype=float) for a in p["arms"]]
        figures.draw_arms(ax, frame, colour, lw=3.0, joint_size=4.0, zorder=2)
        seg = figures.object_segment(frame)
        ax.plot(seg[:, 0], seg[:, 1], color=colour, lw=5, alpha=0.6, zorder=2)
        centre = p["p_a"]
        for key, col, scale in (("velocity_ellipse", "#1f77b4", v_scale),
                                ("force_ellipse", "#ff7f0e", f_scale)):
            pts = _ellipse_points(p[key], centre, scale)
            if pts is not None:
                ax.plot(pts[0], pts[1], color=col, lw=1.4, zorder=4)
    p_a = np.array([p["p_a"] for p in path])
    ax.plot(p_a[:, 0], p_a[:, 1], color="black", lw=1.0, ls=":", zorder=3)
    bases = [np.asarray(a, dtype=float)[0] for a in path[0]["arms"]]
    for b in bases:
        figures.draw_base(ax, (b[0], b[1], 0.0))
    from matplotlib.lines import Line2D
    ax.legend(handles=[
        Line2D([], [], color="#1f77b4", label=f"velocity, 1 m on the sketch = {1 / v_scale:.3g} "
                                              "m/s per rad/s"),
        Line2D([], [], color="#ff7f0e", label=f"force, 1 m on the sketch = {1 / f_scale:.3g} "
                                              "N per N\u00b7m")],
        fontsize=figures.LEGEND_FONT, loc="center")
    smin = min(p["sigma_min"] for p in path)
    cond = max(p["condition"] or math.inf for p in path)
    ax.set_title(f"Object manipulability along the path: min \u03c3_min {smin:.3g}, max "
                 f"condition {cond:.3g}", fontsize=9)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    return fig


def period_figure(analysis):
    runs = analysis["runs"]
    names = list(runs)
    fig = figures._new_figure(max(5.0, 1.9 * len(names) + 2.0), 4.0)
    ax = fig.subplots()
    width = 0.26
    kinds = (("rk4", "RK4 step", "#9467bd"), ("euler", "Euler step", "#8c564b"),
             ("zoh", "ZOH period", "#17becf"))
    x = np.arange(len(names))
    for j, (key, label, colour) in enumerate(kinds):
        values = []
        for n in names:
            r = runs[n]
            v = r["max_control_period"] if key == "zoh" else r["max_step"][key]
            values.append(np.nan if v is None else v)
        bars = ax.bar(x + (j - 1) * width, values, width, color=colour, label=label)
        for b, v in zip(bars, values):
            if np.isfinite(v):
                ax.annotate(f"{v:.2g}", (b.get_x() + b.get_width() / 2, v), ha="center",
                            va="bottom", fontsize=7)
    period = analysis["period"]
    ax.axhline(period, color="black", ls="--", lw=1.0, label=f"requested {period:g} s")
    for i, n in enumerate(names):
        g = runs[n]["gain_scale"]
        if g["scale"] is not None:
            ax.annotate(f"gains \u00d7 {g['scale']:.3g}\nfor {period:g} s", (x[i], period),
                        xytext=(0, 4), textcoords="offset points", ha="center", fontsize=7)
    ax.set_yscale("log")
    ax.set_xticks(x, [_label(n) for n in names], fontsize=8)
    ax.set_ylabel("largest stable step / period [s]")
    ax.legend(fontsize=figures.LEGEND_FONT, loc="upper left")
    ax.grid(True, axis="y", which="major", alpha=0.3)
    return fig


def write_figures(folder):
    """Draw the three figures of ``folder/analysis.json`` into ``folder/figures``.

    Returns:
        dict stem -> PNG path.
    """
    analysis = load_analysis(folder)
    out = {}
    for stem, make in (("analysis_eigenvalues", eigenvalue_figure),
                       ("analysis_ellipsoids", ellipsoid_figure),
                       ("analysis_periods", period_figure)):
        fig = make(analysis)
        out[stem] = figures.save_figure(fig, folder, stem)[0]
    return out


def report_section(folder):
    """The report's "Analysis" section when ``folder/figures`` holds the analysis figures, else
    an empty list (HTML fragments)."""
    folder = Path(folder)
    images = [(s, folder / "figures" / f"{s}.png") for s in STEMS]
    images = [(s, p) for s, p in images if p.is_file()]
    if not images:
        return []
    parts = ["<h2>Analysis (coop analyze)</h2>"]
    try:
        analysis = load_analysis(folder)
    except (OSError, ValueError):
        analysis = None
    if analysis is not None:
        rows = []
        for name, r in analysis["runs"].items():
            h = r["steady_state"]["h_r"]
            g = r["gain_scale"]
            cells = [html.escape(name), f"{h[0]:.4g}, {h[1]:.4g}, {h[2]:.4g}",
                     _num(r["max_step"]["rk4"]), _num(r["max_step"]["euler"]),
                     _num(r["max_control_period"]), _num(g["scale"])]
            rows.append("<tr>" + "".join(f"<td>{c}</td>" for c in cells) + "</tr>")
        head = ("<tr><th>run</th><th>steady h<sub>r</sub> [N, N, N\u00b7m]</th><th>RK4 step [s]</th>"
                "<th>Euler step [s]</th><th>ZOH period [s]</th>"
                f"<th>gain scale for {analysis['period']:g} s</th></tr>")
        parts.append("<div class=\"scroll\"><table>" + head + "".join(rows) + "</table></div>")
    for stem, path in images:
        parts.append(f"<figure><img src=\"{data_uri(path)}\" alt=\"{stem}\">"
                     f"<figcaption>{html.escape(CAPTIONS[stem])}</figcaption></figure>")
    return parts


def _num(v):
    return "none" if v is None else f"{v:.3g}"


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        print("usage: python3 -m coop.analysis_figures DIR", file=sys.stderr)
        return 2
    folder = Path(argv[0])
    try:
        paths = write_figures(folder)
    except (OSError, ValueError, KeyError) as e:
        print(f"coop.analysis_figures: {folder / 'analysis.json'}: {e}", file=sys.stderr)
        return 2
    for p in paths.values():
        print(f"wrote {p}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
