"""Figures and report of a `coop sweep` folder (DIR/sweep.csv, DIR/sweep.json).

Each metric against the swept parameter: one line per run for one grid axis, a heat map per
run for two grid axes, histograms (one colour per run) for a Monte Carlo sweep or for more
axes. Writes ``DIR/figures/sweep_*.png|svg`` and ``DIR/report.html``. ``coop plot DIR`` calls
:func:`main` when DIR holds sweep.csv.
"""

import datetime
import fnmatch
import html
import json
import os
import re
from pathlib import Path

import numpy as np

from .page import CSS, data_uri
from .sweep import read_sweep_table


def metric_names(table):
    """The metric columns of a sweep table, in sweep.csv's order: everything after ``reason``
    (h_r… components at T, peak and RMS, each arm's squeeze at T, least and greatest, then
    tracking, settling, steps and evaluations)."""
    names = list(table.dtype.names)
    return names[names.index("reason") + 1:]


_COMPONENT = re.compile(r"^h_r\d*(_obj)?_(fx|fy|fz|mx|my|mz|m)_(T|peak|rms_last)$")


def select_metrics(table, patterns=None):
    """The metrics to draw: those matching one of ``patterns`` (shell-style, e.g.
    ``["h_r_f*_T", "tracking_max"]``; ``["*"]`` for all), in sweep.csv's order. Without patterns,
    every metric, but for an object-space sweep (which has the force magnitudes ``…_f_T``) the
    internal wrenches by magnitude rather than component by component.

    Raises:
        ValueError: a pattern matches no metric (the message lists them).
    """
    names = metric_names(table)
    if not patterns:
        if any(n.endswith("_f_T") for n in names):
            return [n for n in names if not _COMPONENT.match(n)]
        return names
    chosen = [n for n in names if any(fnmatch.fnmatchcase(n, p) for p in patterns)]
    unmatched = [p for p in patterns if not any(fnmatch.fnmatchcase(n, p) for n in names)]
    if unmatched:
        raise ValueError(f"--metrics: {', '.join(unmatched)} matches no metric of sweep.csv "
                         f"({', '.join(names)})")
    return chosen


def _unit(metric, meta=None):
    """The unit of a metric column, as sweep.json's ``metric_units`` gives it (folders before
    it: internal-wrench components by their name, <wrench>_fx … N, <wrench>_m… N m, squeezes in
    N, tracking in m, settling time in s)."""
    units = (meta or {}).get("metric_units", {})
    if metric in units:
        return "" if units[metric] == "count" else f" [{units[metric]}]"
    parts = metric.split("_")
    if metric.startswith("squeeze_"):
        return " [N]"
    if metric.startswith("h_r") and len(parts) >= 3:
        return " [N]" if parts[2].startswith("f") else " [N m]"
    for prefix, unit in (("tracking", "m"), ("settling", "s")):
        if metric.startswith(prefix):
            return f" [{unit}]"
    return ""


def _axis_positions(values):
    """Numeric positions and tick labels of an axis's values (categorical if not numeric)."""
    try:
        return np.array([float(v) for v in values]), None
    except (TypeError, ValueError):
        return np.arange(len(values), dtype=float), [str(v) for v in values]


def _save(fig, folder, stem):
    folder.mkdir(parents=True, exist_ok=True)
    png = folder / f"{stem}.png"
    fig.savefig(png, dpi=110)
    fig.savefig(folder / f"{stem}.svg")
    return png


def _title_room(fig):
    """The fraction of the figure's height below its title: the title keeps 0.45 in."""
    return 1.0 - 0.45 / fig.get_figheight()


def _panels(plt, n):
    cols = 4
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.0 * rows), squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return fig, list(axes.flat[:n])


def _lines(plt, table, meta, folder, metrics):
    axis = meta["parameters"][0]
    values = meta["grid"][axis]
    x, labels = _axis_positions(values)
    fig, axes = _panels(plt, len(metrics))
    for ax, metric in zip(axes, metrics):
        for run in meta["runs"]:
            rows = table[table["run"] == run]
            ax.plot(x[: len(rows)], rows[metric].astype(float), marker="o", ms=3, label=run)
        ax.set_title(metric + _unit(metric, meta), fontsize=9)
        ax.set_xlabel(axis, fontsize=8)
        if labels is not None:
            ax.set_xticks(x, labels, fontsize=7)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle(f"Metrics against {axis}, one line per run")
    fig.tight_layout(rect=(0, 0, 1, _title_room(fig)))
    png = _save(fig, folder, "sweep_lines")
    plt.close(fig)
    return {"sweep_lines": (png, f"Each metric against {axis}, one line per run; missing "
                                 "points are diverged or invalid runs.")}


def _heat_maps(plt, table, meta, folder, metrics):
    a, b = meta["parameters"][:2]
    va, vb = meta["grid"][a], meta["grid"][b]
    images = {}
    for run in meta["runs"]:
        rows = table[table["run"] == run]
        fig, axes = _panels(plt, len(metrics))
        for ax, metric in zip(axes, metrics):
            grid = rows[metric].astype(float).reshape(len(va), len(vb))
            im = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis")
            ax.set_xticks(range(len(vb)), [str(v) for v in vb], fontsize=6, rotation=45)
            ax.set_yticks(range(len(va)), [str(v) for v in va], fontsize=6)
            ax.set_xlabel(b, fontsize=8)
            ax.set_ylabel(a, fontsize=8)
            ax.set_title(metric + _unit(metric, meta), fontsize=9)
            fig.colorbar(im, ax=ax)
        fig.suptitle(f"Run {run}: metrics over {a} \u00d7 {b} (blank: not measured or never "
                     "settled)")
        fig.tight_layout(rect=(0, 0, 1, _title_room(fig)))
        stem = f"sweep_heat_{run}"
        images[stem] = (_save(fig, folder, stem),
                        f"Run {run}: each metric as a heat map over {a} (rows) and {b} "
                        "(columns); blank cells are diverged or invalid points, or a run "
                        "that never settled (settling_time nan).")
        plt.close(fig)
    return images


def _histograms(plt, table, meta, folder, metrics):
    fig, axes = _panels(plt, len(metrics))
    for ax, metric in zip(axes, metrics):
        for run in meta["runs"]:
            v = table[table["run"] == run][metric].astype(float)
            v = v[np.isfinite(v)]
            if len(v):
                ax.hist(v, bins=min(30, max(5, len(v) // 3)), alpha=0.5, label=run)
        ax.set_title(metric + _unit(metric, meta), fontsize=9)
        ax.tick_params(labelsize=7)
    axes[0].legend(fontsize=7)
    fig.suptitle(f"Distributions over the {meta['points']} points, one colour per run")
    fig.tight_layout(rect=(0, 0, 1, _title_room(fig)))
    png = _save(fig, folder, "sweep_histograms")
    plt.close(fig)
    return {"sweep_histograms": (png, "Histogram of each metric over the sweep's points, one "
                                      "colour per run (finite values only).")}


def make_sweep_figures(results_dir, metrics=None):
    """Draw the figures of a sweep folder; return {stem: (png path, caption)}. ``metrics``:
    shell-style patterns of the metrics to draw (:func:`select_metrics`), None for all."""
    import matplotlib

    matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
    import matplotlib.pyplot as plt

    results_dir = Path(results_dir)
    table = read_sweep_table(results_dir / "sweep.csv")
    meta = json.loads((results_dir / "sweep.json").read_text())
    folder = results_dir / "figures"
    grid_axes = list(meta.get("grid", {}))
    monte_carlo = "monte_carlo" in meta
    chosen = select_metrics(table, metrics)
    if not monte_carlo and len(grid_axes) == 1:
        return _lines(plt, table, meta, folder, chosen)
    if not monte_carlo and len(grid_axes) == 2:
        return _heat_maps(plt, table, meta, folder, chosen)
    return _histograms(plt, table, meta, folder, chosen)


def build_sweep_report(results_dir, images):
    """The HTML text of a sweep folder's report (figures embedded)."""
    results_dir = Path(results_dir)
    meta = json.loads((results_dir / "sweep.json").read_text())
    counts = meta.get("counts", {})
    parts = [
        "<!DOCTYPE html>", "<html lang=\"en\"><head><meta charset=\"utf-8\">",
        "<title>coop sweep report \u2013 " + html.escape(results_dir.name) + "</title>",
        "<style>" + CSS + "</style>", "</head><body>",
        "<h1>Parameter sweep</h1>",
        f"<p class=\"meta\">Sweep <code>{html.escape(str(meta.get('sweep')))}</code> of "
        f"<code>{html.escape(str(meta.get('scenario')))}</code>: {meta.get('points')} points "
        f"\u00d7 {len(meta.get('runs', []))} runs; ok {counts.get('ok', 0)} (with health "
        f"findings {counts.get('ok_with_findings', 0)}), diverged "
        f"{counts.get('diverged', 0)}, invalid {counts.get('invalid', 0)}; coop "
        f"{html.escape(str(meta.get('coop_version')))}; written "
        f"{datetime.datetime.now().strftime('%Y-%m-%d %H:%M')}.</p>",
        "<h2>Figures</h2>",
    ]
    for stem, (png, caption) in images.items():
        parts.append(f"<figure><img src=\"{data_uri(png)}\" alt=\"{html.escape(stem)}\">"
                     f"<figcaption>{html.escape(caption)}</figcaption></figure>")
    parts.extend(_findings_section(read_sweep_table(results_dir / "sweep.csv")))
    parts.append("<h2>Sweep file</h2>")
    parts.append("<pre>" + html.escape(meta.get("sweep_text", "")) + "</pre>")
    parts.append("</body></html>\n")
    return "\n".join(parts)


def _findings_section(table, limit=50):
    """The rows that completed with health findings (docs/robustness.md), as an HTML table."""
    names = table.dtype.names
    if "health" not in names:
        return []
    rows = [r for r in table if r["status"] == "ok" and r["health"] != "ok"]
    if not rows:
        return []
    parameters = names[names.index("index") + 1:names.index("run")]
    head = "".join(f"<th>{html.escape(c)}</th>" for c in ("index", *parameters, "run", "health"))
    out = ["<h2>Health findings</h2>",
           f"<p>{len(rows)} completed run(s) have health findings; their figures above are not "
           "results a controller achieved (<code>coop sweep --keep-runs</code> keeps each "
           "point's summary.json with the findings' values).</p>",
           f"<table><tr>{head}</tr>"]
    for r in rows[:limit]:
        cells = (r["index"], *(r[p] for p in parameters), r["run"], r["health"])
        out.append("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in cells) + "</tr>")
    out.append("</table>")
    if len(rows) > limit:
        out.append(f"<p>{len(rows) - limit} more in sweep.csv's health column.</p>")
    return out


def main(results_dir, say=print, metrics=None):
    """Figures and report.html of a sweep folder; returns the exit code (0). ``metrics``: as
    :func:`make_sweep_figures`."""
    results_dir = Path(results_dir)
    images = make_sweep_figures(results_dir, metrics)
    say(f"figures: {len(images)} PNG + SVG in {results_dir / 'figures'}")
    path = results_dir / "report.html"
    tmp = results_dir / ".report.html.tmp"
    tmp.write_text(build_sweep_report(results_dir, images), encoding="utf-8")
    os.replace(tmp, path)
    say(f"report: {path}")
    return 0
