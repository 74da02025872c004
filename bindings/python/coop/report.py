"""Self-contained HTML report of a results folder (``DIR/report.html``).

Every image is embedded as a base64 data URI and the page has no external CSS, script or font,
so it works offline when opened from disk. An inline script records, after the window's load
event, how many images decoded in ``document.body.dataset.imagesLoaded`` ("ok/total").
"""

import datetime
import html
import math
import os
from pathlib import Path

import numpy as np

from . import figures
from .page import CSS, data_uri



SCRIPT = """
window.addEventListener("load", function () {
  var images = document.images, ok = 0;
  for (var i = 0; i < images.length; i++) {
    if (images[i].complete && images[i].naturalWidth > 0) { ok++; }
  }
  var result = ok + "/" + images.length;
  document.body.dataset.imagesLoaded = result;
  var status = document.getElementById("status");
  status.textContent = "images loaded: " + result;
  status.className = ok === images.length ? "ok" : "bad";
});
"""

CAPTIONS = {
    "motion": "Motion sketch: the arms at instants evenly spaced along the reference path, "
              "light to dark; the object between the tips; reference and actual path of the "
              "absolute position.",
    "comparison": "Internal wrench of every run overlaid (tension positive); the legend gives "
                  "each run's h_r at its last sample, the title the runs that end with "
                  f"{figures.BIAS_RULE} (f_r = (h_r_fx, h_r_fy)).",
    "tracking": "Absolute position against its reference, and the tracking error norm.",
}


class ViewMissing(str):
    """Why the report has no interactive view (shown in its place)."""


def _num(value, unit="", digits=4):
    if value is None:
        return "\u2013"
    v = float(value)
    if v == 0 or 1e-3 <= abs(v) < 1e6:
        text = f"{v:.{digits}g}"
    else:
        text = f"{v:.{max(1, digits - 3)}e}"
    text = text.replace("-", "\u2212")
    return f"{text}\u202f{unit}" if unit else text


def _int(value):
    return "\u2013" if value is None else f"{int(value)}"


def _model(info):
    """A run's own model (summary.json "model", runs.<name>.model), one key per line."""
    keys = info.get("model") or []
    return "".join(f"<br>model: {html.escape(str(k))}" for k in keys)


def _vector(values):
    if not isinstance(values, (list, tuple)) or len(values) != 3:
        return "\u2013"
    return "(" + ", ".join(_num(v, digits=3) for v in values) + ")"


def _mm(value):
    return None if value is None else float(value) * 1e3


def summary_table(summary, runs=None):
    """HTML table of the per-run summary fields of summary.json.

    Args:
        summary: parsed summary.json.
        runs: dict run name -> :class:`coop.figures.RunData` (their colours are used) or run
            names to list; default all of ``summary["runs"]``. Runs that stopped early are
            not in the table (summary.json lists them under "failed").
    """
    head = ("<tr><th>run<br>(controller)</th>"
            "<th>h<sub>r</sub>(0)<br>(f<sub>x</sub> N, f<sub>y</sub> N, m N\u00b7m)</th>"
            "<th>h<sub>r</sub>(T)<br>(N, N, N\u00b7m)</th>"
            "<th>peak |h<sub>r</sub>|<br>(N, N, N\u00b7m)</th>"
            "<th>|f<sub>r</sub>(T)|<br>[N]</th>"
            "<th>tracking RMS<br>[mm]</th><th>tracking max<br>[mm]</th>"
            "<th>steps<br>(rejected)</th><th>rhs<br>evaluations</th><th>wall time<br>[s]</th>"
            "</tr>")
    rows = []
    names = list(summary["runs"]) if runs is None else [r for r in runs if r in summary["runs"]]
    colours = figures.assign_colours(list(runs) if runs is not None else names)
    for name in names:
        info = summary["runs"][name]
        colour = runs[name].colour if isinstance(runs, dict) else colours[name]
        steps = info.get("steps")
        rejected = info.get("rejected_steps")
        steps_text = _int(steps)
        if rejected is not None:
            steps_text += f" ({int(rejected)})"
        rows.append(
            "<tr>"
            f"<td class=\"name\"><span class=\"swatch\" style=\"background:{colour}\"></span>"
            f"{html.escape(name)}<br><span class=\"ctrl\">"
            f"{html.escape(str(info.get('controller', '')))}{_model(info)}</span></td>"
            f"<td>{_vector(info.get('h_r_initial'))}</td>"
            f"<td>{_vector(info.get('h_r_final'))}</td>"
            f"<td>{_vector(info.get('h_r_peak_abs'))}</td>"
            f"<td>{_num(info.get('h_r_final_force_norm'))}</td>"
            f"<td>{_num(_mm(info.get('tracking_error_rms')))}</td>"
            f"<td>{_num(_mm(info.get('tracking_error_max')))}</td>"
            f"<td>{steps_text}</td>"
            f"<td>{_int(info.get('rhs_evaluations'))}</td>"
            f"<td>{_num(info.get('wall_time'))}</td>"
            "</tr>")
    return ("<div class=\"scroll\"><table>\n" + head + "\n" + "\n".join(rows)
            + "\n</table></div>")


def _figure(path, caption, alt):
    return (f"<figure><img src=\"{data_uri(path)}\" alt=\"{html.escape(alt)}\">"
            f"<figcaption>{html.escape(caption)}</figcaption></figure>")


def _scenario_text(results_dir, summary):
    name = summary.get("scenario_file") or "scenario.yaml"
    path = Path(results_dir) / name
    if not path.is_file():
        return None, name
    return path.read_text(encoding="utf-8", errors="replace"), name


def object_space_table(summary, runs):
    """HTML table of the per-run summary fields of an object-space summary.json: per internal
    wrench its force and moment norms at T and the peak of each component's magnitude, each arm's
    squeeze at T (docs/model.md §8), the object's position and orientation errors, the peak
    torque demand and the counters.

    Args:
        summary: parsed summary.json.
        runs: dict run name -> :class:`coop.figures.RunData` (their colours are used).
    """
    from . import object_figures
    wrenches = object_figures.internal_wrenches(summary)
    head = ["<tr><th>run<br>(controller)</th>"]
    for name, _ in wrenches:
        sub = html.escape(name[2:])
        head.append(f"<th>|f<sub>{sub}</sub>(T)|<br>[N]</th><th>|m<sub>{sub}</sub>(T)|<br>"
                    f"[N\u00b7m]</th><th>peak |f<sub>{sub}</sub>|<br>[N]</th>")
    head.append("<th>squeeze(T) per arm<br>[N, tension +]</th>")
    head.append("<th>position error<br>RMS [mm]</th><th>position error<br>max [mm]</th>"
                "<th>orientation error<br>max [mrad]</th><th>peak demanded<br>|\u03c4| / "
                "\u03c4<sub>max</sub></th>"
                "<th>steps<br>(rejected)</th><th>rhs<br>evaluations</th><th>wall time<br>[s]</th>"
                "</tr>")
    rows = []
    for name in [r for r in runs if r in summary["runs"]]:
        info = summary["runs"][name]
        cells = [f"<td class=\"name\"><span class=\"swatch\" style=\"background:"
                 f"{runs[name].colour}\"></span>{html.escape(name)}<br><span class=\"ctrl\">"
                 f"{html.escape(str(info.get('controller', '')))}{_model(info)}</span></td>"]
        for wrench, components in wrenches:
            w = info.get("internal_wrenches", {}).get(wrench, {})
            final = dict(zip(components, w.get("final", [])))
            force, moment = object_figures.split_components(components)
            norm = (lambda parts, values: math.sqrt(sum(values[c] ** 2 for c in parts))
                    if all(c in values for c in parts) else None)
            # The largest |f| over the run, from the CSV (summary.json has per-component peaks,
            # which can come from different instants).
            peak = float(np.max(object_figures.force_norm(runs[name], wrench, force)))
            cells.append(f"<td>{_num(norm(force, final))}</td><td>{_num(norm(moment, final))}"
                         f"</td><td>{_num(peak)}</td>")
        squeeze = info.get("squeeze") or {}
        cells.append("<td>" + "<br>".join(
            f"{html.escape(arm)} {_num(q.get('final'))}" for arm, q in squeeze.items()) + "</td>")
        peak_tau = (info.get("peak_torque_over_limit") or {}).get("ratio")
        steps_text = _int(info.get("steps"))
        if info.get("rejected_steps") is not None:
            steps_text += f" ({int(info['rejected_steps'])})"
        cells.append(f"<td>{_num(_mm(info.get('tracking_error_rms')))}</td>"
                     f"<td>{_num(_mm(info.get('tracking_error_max')))}</td>"
                     f"<td>{_num(_mm(info.get('orientation_error_max')))}</td>"
                     f"<td>{_num(peak_tau, digits=3)}</td><td>{steps_text}</td>"
                     f"<td>{_int(info.get('rhs_evaluations'))}</td>"
                     f"<td>{_num(info.get('wall_time'))}</td>")
        rows.append("<tr>" + "".join(cells) + "</tr>")
    return ("<div class=\"scroll\"><table>\n" + "".join(head) + "\n" + "\n".join(rows)
            + "\n</table></div>")


def health_section(summary):
    """The runs' health verdicts (summary.json's ``health``) as HTML: one line when every
    assessed run is findings-free, else each run's findings; '' when no run was assessed."""
    assessed = {name: info["health"] for name, info in summary.get("runs", {}).items()
                if isinstance(info, dict) and isinstance(info.get("health"), dict)}
    if not assessed:
        return ""
    unhealthy = {name: h for name, h in assessed.items() if not h.get("ok", True)}
    if not unhealthy:
        return (f"<p id=\"health\" class=\"healthy\">Health: no findings in the "
                f"{len(assessed)} completed run(s) (docs/robustness.md).</p>")
    rows = []
    for name, h in unhealthy.items():
        for f in h.get("findings", []):
            time = f.get("time")
            when = "" if time is None else f"{time:.4g} s"
            rows.append(f"<tr><td class=\"name\">{html.escape(name)}</td>"
                        f"<td class=\"code\">{html.escape(str(f.get('code', '')))}</td>"
                        f"<td>{html.escape(when)}</td>"
                        f"<td class=\"what\">{html.escape(str(f.get('what', '')))}</td></tr>")
    return ("<div id=\"health\" class=\"unhealthy\"><p><b>Health: "
            f"{len(unhealthy)} of {len(assessed)} completed run(s) have findings</b>: they "
            "completed, but failed physically; read their numbers with that in mind "
            "(docs/robustness.md lists the codes).</p>"
            "<div class=\"scroll\"><table><tr><th>run</th><th>finding</th><th>from</th>"
            "<th>what</th></tr>" + "".join(rows) + "</table></div></div>")


def build_report(results_dir, summary, images, animation=None, runs=None, mp4=None,
                 viewer=None, object_space=False):
    """The report's HTML text.

    Args:
        results_dir: results folder.
        summary: parsed summary.json.
        images: dict figure stem -> PNG path, in display order.
        animation: GIF path, or None.
        runs: dict run name -> :class:`coop.figures.RunData` (for scheme titles), or None.
        mp4: MP4 path, or None (mentioned, not embedded).
        viewer: the interactive view as an HTML fragment (:func:`coop.view.viewer_section`),
            or None; a str is shown as the reason why there is no view.
        object_space: the runs are in the object-space form (spatial or N arms): their table
            (:func:`object_space_table`) and the captions of :mod:`coop.object_figures`.
    """
    results_dir = Path(results_dir)
    runs = runs or {}
    if object_space:
        from . import object_figures
        n_arms = len(next(iter(runs.values())).arm_names) if runs else 0
        heading = f"Cooperative control of {n_arms} arms: results"
        table = object_space_table(summary, runs)
        legend = ("Internal wrenches at the object centre, world frame; position and "
                  "orientation errors of the object against its reference (the orientation "
                  "error is the angle of the log map); steps, rhs evaluations and wall time "
                  "are measured by the simulator.")
    else:
        heading = "Cooperative two-arm control: results"
        table = summary_table(summary, runs or None)
        legend = ("h<sub>r</sub>: internal wrench, tension positive; tracking: "
                  "norm of p\u0304<sub>a</sub> \u2212 p<sub>a</sub>; steps, rhs evaluations and "
                  "wall time are measured by the simulator.")
    parts = [
        "<!DOCTYPE html>",
        "<html lang=\"en\"><head><meta charset=\"utf-8\">",
        "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">",
        "<title>coop report \u2013 " + html.escape(results_dir.name) + "</title>",
        "<style>" + CSS + "</style>",
        "<script>" + SCRIPT + "</script>",
        "</head><body>",
        f"<h1>{html.escape(heading)}</h1>",
        "<p class=\"meta\">Scenario "
        f"<code>{html.escape(str(summary.get('scenario', '?')))}</code>, "
        f"{len(runs) or len(summary['runs'])} run(s), coop "
        f"{html.escape(str(summary.get('coop_version', '?')))}, results folder "
        f"<code>{html.escape(str(results_dir))}</code>, report written "
        f"{datetime.datetime.now().strftime('%Y-%m-%d %H:%M')}.</p>",
        "<p id=\"status\">images: checking\u2026</p>",
        health_section(summary),
        "<h2>Summary</h2>",
        table,
    ]
    failed = summary.get("failed") or {}
    if failed:
        parts.append("<p class=\"failed\">Runs that stopped early: " + "; ".join(
            f"<b>{html.escape(k)}</b>: {html.escape(str(v))}" for k, v in failed.items())
            + "</p>")
    parts.append(f"<p class=\"meta\">{legend}</p>")
    if viewer is not None:
        parts.append("<h2>Interactive view</h2>")
        if isinstance(viewer, ViewMissing):
            parts.append(f"<p class=\"failed\">No interactive view: {html.escape(viewer)}</p>")
        else:
            parts.append(viewer)
    if animation is not None:
        parts.append("<h2>Animation</h2>")
        caption = ("The arms carrying the object, real time (25 frames per second of simulated "
                   "time), one panel per run; below, the internal force f_x as it evolves.")
        if mp4 is not None:
            caption += f" An MP4 of the same is {Path(mp4).name} next to the figures."
        parts.append(_figure(animation, caption, "animation"))
    parts.append("<h2>Figures</h2>")
    for stem, path in images.items():
        if object_space:
            caption = object_figures.caption(stem, runs)
        elif stem.startswith("internal_"):
            name = stem[len("internal_"):]
            data = runs.get(name)
            title = figures.scheme_title(data) if data is not None else name
            caption = f"Internal forces of run {name} \u2013 {title}."
            if data is not None and data.partial:
                caption += (f" The run stopped early ({data.failure}); drawn up to its last "
                            f"sample, t = {data.t_end:g} s.")
        else:
            caption = CAPTIONS.get(stem, stem)
        parts.append(_figure(path, caption, stem))
    from . import analysis_figures
    parts.extend(analysis_figures.report_section(results_dir))
    text, name = _scenario_text(results_dir, summary)
    parts.append("<h2>Scenario</h2>")
    if text is None:
        parts.append(f"<p class=\"meta\">{html.escape(name)} not found in the results "
                     "folder.</p>")
    else:
        parts.append(f"<p class=\"meta\">Effective scenario ({html.escape(name)}, after "
                     "overrides):</p>")
        parts.append("<pre>" + html.escape(text) + "</pre>")
    parts.append("</body></html>\n")
    return "\n".join(parts)


def write_report(results_dir, summary, images, animation=None, runs=None, mp4=None,
                 viewer=None, object_space=False):
    """Write ``results_dir/report.html`` atomically; arguments as :func:`build_report`.

    Returns:
        the report's Path.
    """
    results_dir = Path(results_dir)
    text = build_report(results_dir, summary, images, animation, runs, mp4, viewer,
                        object_space)
    path = results_dir / "report.html"
    tmp = results_dir / ".report.html.tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)
    return path


__all__ = ["ViewMissing", "data_uri", "summary_table", "object_space_table", "build_report",
           "write_report"]
