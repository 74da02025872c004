"""Interactive 3D view of the runs of a results folder, as one offline HTML page.

Usage: ``python3 -m coop.view DIR [--out FILE.html] [--runs a,b]``

The page inlines three.js (Debian's libjs-three: ``three.min.js`` and its
``examples/js/controls/OrbitControls.js``), the viewer script ``viewer.js`` of this package and
the runs' data as JSON, so that it opens from disk with no network. ``coop plot`` puts the same
viewer in ``report.html`` (:func:`viewer_section`). docs/view.md describes the page.

Per run, the page holds every ``stride``-th CSV row, the stride chosen so that a run has at
most :data:`MAX_FRAMES` + 1 frames (the last row always kept; :func:`decimation`): the joint
positions of every arm (planar forward kinematics, computed here with ``coop.joint_positions``),
the tip angles, p_a, p̄_a, h_r, h_a and |p̄_a − p_a|.

Exit code 0 on success, 2 if DIR or one of its files is missing or malformed, 1 on any other
failure (three.js not installed, an unwritable output).
"""

import argparse
import html
import json
import os
import sys
from pathlib import Path

import numpy as np

from . import figures

EXIT_OK = 0
EXIT_FAILURE = 1
EXIT_BAD_INPUT = 2

MAX_FRAMES = 400
"""At most this many intervals per run: a 4 s run recorded every 1 ms is shown every 10 ms."""

DIGITS = 6
"""Significant digits of the numbers in the page's JSON."""

THREE_DIR = Path("/usr/share/javascript/three")
"""Where Debian's libjs-three installs three.js; ``COOP_THREE_DIR`` overrides it."""

THREE_FILES = ("three.min.js", "examples/js/controls/OrbitControls.js")
"""The files of libjs-three the page inlines, in order."""

VIEWER_JS = Path(__file__).with_name("viewer.js")

LAYERS = (("arms", "arms", True), ("object", "object", True), ("frames", "contact frames", True),
          ("paths", "paths p\u0304_a, p_a", True), ("internal", "internal forces", True),
          ("external", "external forces", False))
"""(layer, label, shown at start) of the layer checkboxes."""

CSS = """
#coop-view { display: flex; flex-wrap: wrap; gap: 0.8em; align-items: flex-start; }
#coop-view .stage { flex: 1 1 640px; min-width: 320px; }
#coop-view canvas { width: 100%; height: 460px; display: block; border: 1px solid #ddd;
                    background: #fff; touch-action: none; }
#coop-view .bar { display: flex; flex-wrap: wrap; gap: 0.6em; align-items: center;
                  font-size: 0.85em; margin-top: 0.4em; }
#coop-view .bar input[type=range][data-role=time] { flex: 1 1 240px; }
#coop-view .side { flex: 0 0 260px; font-size: 0.85em; }
#coop-view pre { margin: 0 0 0.6em 0; min-height: 8em; }
#coop-view .legend span { display: inline-block; width: 0.9em; height: 0.9em;
                          vertical-align: -0.1em; margin-right: 0.3em; }
"""


class ViewError(Exception):
    """three.js, or another file the page inlines, is missing."""


def three_dir():
    """The libjs-three folder: ``$COOP_THREE_DIR``, else /usr/share/javascript/three."""
    return Path(os.environ.get("COOP_THREE_DIR") or THREE_DIR)


def _script_text(path):
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ViewError(f"{path}: file not found (three.js comes from the Debian package "
                        "libjs-three, installed by scripts/setup; or set COOP_THREE_DIR)"
                        ) from None
    # Inside <script>, "</script" would end the element early: escape it.
    return text.replace("</script", "<\\/script")


def decimation(rows, max_frames=MAX_FRAMES):
    """Row indices shown for a run of ``rows`` samples: every stride-th row, stride
    ``ceil((rows - 1) / max_frames)``, and always the last row. ndarray of ints."""
    stride = max(1, -(-(rows - 1) // max_frames))
    idx = np.arange(0, rows, stride)
    if idx[-1] != rows - 1:
        idx = np.append(idx, rows - 1)
    return idx


def _round(values):
    """Flat list of floats with :data:`DIGITS` significant digits (JSON numbers)."""
    return [float(f"{v:.{DIGITS}g}") for v in np.asarray(values, dtype=float).ravel()]


def _fk(arm, q):
    from . import joint_positions
    return np.asarray(joint_positions(arm, np.ascontiguousarray(q, dtype=float)), dtype=float)


def run_frames(data, arms, max_frames=MAX_FRAMES, kinematics=None):
    """The viewer's data of one run (a JSON-ready dict).

    Args:
        data: :class:`coop.figures.RunData`.
        arms: ``Scenario.arms`` in CSV order.
        max_frames: at most this many intervals (:func:`decimation`).
        kinematics: ``f(arm, q) -> ndarray (nq+1, 2)``; default ``coop.joint_positions``.

    Returns:
        dict with ``name``, ``controller``, ``colour``, ``partial``, ``failure``, ``rows`` (CSV
        rows), ``stride``, ``t`` (frames,) [s]; ``joints``: per arm, the flat (frames × (nq+1)
        × 2) joint positions [m], base first, tip last; ``tip_angle``: per arm (frames,) [rad],
        base angle + Σq; ``p_a``, ``p_a_ref``: flat (frames × 2) [m]; ``h_r``, ``h_a``: flat
        (frames × 3) [N, N, N·m]; ``err``: |p̄_a − p_a| (frames,) [m].
    """
    idx = decimation(len(data.t), max_frames)
    fk = kinematics or _fk
    joints, angles = [], []
    for arm in arms:
        q = data.q(arm.name)[idx]
        joints.append(_round(np.stack([fk(arm, qk) for qk in q])))
        angles.append(_round(float(arm.base[2]) + q.sum(axis=1)))
    cols = data.columns
    zero = np.zeros(len(data.t))
    h_a = np.column_stack([cols.get(c, zero) for c in ("h_a_fx", "h_a_fy", "h_a_m")])
    return {
        "name": data.name,
        "controller": data.controller,
        "colour": data.colour,
        "partial": data.partial,
        "failure": data.failure,
        "rows": int(len(data.t)),
        "stride": int(idx[1] - idx[0]) if len(idx) > 1 else 1,
        "t": _round(data.t[idx]),
        "joints": joints,
        "tip_angle": angles,
        "p_a": _round(np.column_stack([cols["p_a_x"], cols["p_a_y"]])[idx]),
        "p_a_ref": _round(np.column_stack([cols["p_a_ref_x"], cols["p_a_ref_y"]])[idx]),
        "h_r": _round(data.h_r()[idx]),
        "h_a": _round(h_a[idx]),
        "err": _round(data.tracking_error()[idx]),
    }


def _arrow_scale(peak, length=0.12):
    """Metres per newton so that a force of ``peak`` N is drawn ``length`` m long."""
    return length / peak if peak > 1e-9 else 0.0


def view_data(runs, arms, scenario=None, max_frames=MAX_FRAMES, kinematics=None):
    """Everything the viewer draws, as a JSON-ready dict.

    Args:
        runs: dict run name -> :class:`coop.figures.RunData`.
        arms: ``Scenario.arms`` (``coop.ArmModel``), in CSV order.
        scenario: the :class:`coop.Scenario` (for the object's lengths), or None.
        max_frames, kinematics: as :func:`run_frames`.

    Returns:
        dict with ``arms`` (name, base (x, y, angle), link lengths), ``object``, ``runs``
        (:func:`run_frames` of each, with its legend ``label``) and ``scales``: ``internal`` and
        ``external`` [m/N] (the largest force of the layer drawn 0.12 m long), ``force_span``
        [N] (the object's colour saturates at ±force_span of h_r,x).
    """
    labels = figures.run_labels(runs)
    frames = []
    for data in runs.values():
        entry = run_frames(data, arms, max_frames, kinematics)
        entry["label"] = labels[data.name]
        frames.append(entry)
    internal = max(float(np.max(np.hypot(d["h_r_fx"], d["h_r_fy"]))) for d in runs.values())
    external = max(float(np.max(0.5 * np.hypot(d["h_a_fx"], d["h_a_fy"])))
                   if "h_a_fx" in d else 0.0 for d in runs.values())
    span = max(float(np.max(np.abs(d["h_r_fx"]))) for d in runs.values())
    obj = None
    if scenario is not None:
        obj = {"length": float(getattr(scenario.object, "length", float("nan"))),
               "model_length": float(getattr(scenario, "model_length", float("nan")))}
    return {
        "format": 1,
        "arms": [{"name": a.name, "base": [float(v) for v in a.base],
                  "links": [float(link.length) for link in a.links]} for a in arms],
        "object": obj,
        "runs": frames,
        "scales": {"internal": _arrow_scale(internal), "external": _arrow_scale(external),
                   "internal_peak": internal, "external_peak": external,
                   "force_span": max(span, 1e-9)},
    }


def _scale_text(peak):
    if peak <= 1e-9:
        return "zero in every run"
    return f"the largest, {peak:.3g} N, drawn 0.12 m long"


def _json_script(payload):
    text = json.dumps(payload, separators=(",", ":"), allow_nan=False)
    return text.replace("</", "<\\/")


def viewer_section(runs, arms, scenario=None, max_frames=MAX_FRAMES, kinematics=None):
    """The viewer as an HTML fragment (``<style>``, markup, data and scripts), for a page's
    ``<body>``; three.js is inlined, nothing is fetched.

    Raises:
        ViewError: three.js or viewer.js is missing.
    """
    folder = three_dir()
    scripts = [_script_text(folder / name) for name in THREE_FILES]
    scripts.append(_script_text(VIEWER_JS))
    payload = view_data(runs, arms, scenario, max_frames, kinematics)
    checks = "".join(
        f"<label><input type=\"checkbox\" data-layer=\"{name}\""
        f"{' checked' if shown else ''}> {html.escape(label)}</label>"
        for name, label, shown in LAYERS)
    scales = payload["scales"]
    legend = (
        "<div class=\"legend\">"
        "<div><span style=\"background:#555\"></span>arms (flat links, joints)</div>"
        "<div><span style=\"background:linear-gradient(90deg,#2166ac,#4d4d4d,#b2182b)\">"
        "</span>object: compression \u2013 0 \u2013 tension (h<sub>r,x</sub>)</div>"
        "<div><span style=\"background:#c2185b\"></span>internal force per contact "
        f"(\u2213h<sub>r</sub>): {_scale_text(scales['internal_peak'])}</div>"
        "<div><span style=\"background:#00897b\"></span>external force per contact "
        f"(\u00bdh<sub>a</sub>): {_scale_text(scales['external_peak'])}</div>"
        "<div>contact frames: x red, y green, z blue; paths: p\u0304<sub>a</sub> dashed, "
        "p<sub>a</sub> in the run's colour</div></div>")
    frames = payload["runs"][0]
    note = (f"{len(frames['t'])} frames per run: every {frames['stride']}th of "
            f"{frames['rows']} samples")
    return "\n".join([
        "<style>" + CSS + "</style>",
        "<div id=\"coop-view\">",
        "<div class=\"stage\"><canvas width=\"900\" height=\"460\"></canvas>",
        "<div class=\"bar\">",
        "<button type=\"button\" data-role=\"play\">play</button>",
        "<input type=\"range\" data-role=\"time\" min=\"0\" max=\"0\" step=\"1\" value=\"0\" "
        "aria-label=\"time\">",
        "<span data-role=\"time-text\">t = 0 s</span>",
        "<label>speed <select data-role=\"speed\"><option value=\"0.1\">0.1\u00d7</option>"
        "<option value=\"0.25\">0.25\u00d7</option><option value=\"0.5\">0.5\u00d7</option>"
        "<option value=\"1\" selected>1\u00d7</option><option value=\"2\">2\u00d7</option>"
        "</select></label>",
        "<label>run <select data-role=\"run\"></select></label>",
        "</div><div class=\"bar\">" + checks,
        "<label>arrow scale <input type=\"range\" data-role=\"scale\" min=\"-1\" max=\"1\" "
        "step=\"0.05\" value=\"0\"></label>",
        "<button type=\"button\" data-role=\"reset\">reset view</button></div></div>",
        "<div class=\"side\"><pre data-role=\"values\"></pre>" + legend,
        f"<p class=\"meta\">Drag: orbit; right-drag or shift-drag: pan; wheel: zoom. {note}."
        "</p></div>",
        "</div>",
        "<script type=\"application/json\" id=\"coop-view-data\">" + _json_script(payload)
        + "</script>",
    ] + ["<script>" + s + "</script>" for s in scripts])


def view_page(runs, arms, scenario=None, title="coop view", **kwargs):
    """A whole HTML page holding only the viewer (:func:`viewer_section`)."""
    return "\n".join([
        "<!DOCTYPE html>",
        "<html lang=\"en\"><head><meta charset=\"utf-8\">",
        "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">",
        f"<title>{html.escape(title)}</title>",
        "<style>body { font-family: system-ui, sans-serif; margin: 1em; color: #222; }"
        " .meta { color: #555; }</style>",
        "</head><body>",
        f"<h1 style=\"font-size:1.3em\">{html.escape(title)}</h1>",
        viewer_section(runs, arms, scenario, **kwargs),
        "</body></html>\n",
    ])


def write_view(results_dir, out=None, runs=None):
    """Write the viewer page of a results folder.

    Args:
        results_dir: a folder written by ``coop run --out`` or :func:`coop.write_results`.
        out: the page's path; default ``results_dir/view.html``.
        runs: run names (list or comma-separated str); default every run with a CSV file.

    Returns:
        the written Path.

    Raises:
        coop.figures.ResultsError: the folder or one of its files is missing or malformed.
        ViewError: three.js is missing (Debian package libjs-three).
    """
    from . import plot

    results_dir = Path(results_dir)
    option = ",".join(runs) if isinstance(runs, (list, tuple)) else runs
    try:
        _, scenario, arms, data = plot.load_folder(results_dir, option)
    except plot._Usage as e:
        raise figures.ResultsError(str(e)) from None
    if arms is None:
        raise ViewError("the coop extension module is not importable (is PYTHONPATH "
                        "<build>/python?): the arms cannot be drawn")
    text = view_page(data, arms, scenario, title=f"coop view \u2013 {results_dir.name}")
    path = Path(out) if out is not None else results_dir / "view.html"
    tmp = path.with_name(f".{path.name}.tmp")
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)
    return path


def main(argv=None):
    """Run the command line; return the exit code (0 ok, 2 bad input, 1 other failure)."""
    parser = argparse.ArgumentParser(
        prog="python3 -m coop.view",
        description="Write an interactive 3D view (one offline HTML page) of a results folder.")
    parser.add_argument("dir", metavar="DIR", help="results folder (summary.json, <run>.csv)")
    parser.add_argument("--out", metavar="FILE.html", default=None,
                        help="output page (default DIR/view.html)")
    parser.add_argument("--runs", metavar="A,B", default=None,
                        help="comma-separated run names (default: every run with a CSV file)")
    parser.add_argument("--quiet", action="store_true", help="print only errors")
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:
        return EXIT_OK if e.code == 0 else EXIT_BAD_INPUT
    try:
        path = write_view(args.dir, args.out, args.runs)
    except figures.ResultsError as e:
        print(f"coop.view: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except (ViewError, OSError) as e:
        print(f"coop.view: {e}", file=sys.stderr)
        return EXIT_FAILURE
    if not args.quiet:
        print(f"view: {path} ({path.stat().st_size / 1e6:.2f} MB)")
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
