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
          ("paths", "paths (reference, actual)", True), ("internal", "internal forces", True),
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


def _pad3(points):
    """(…, 2) or (…, 3) points as (…, 3), z = 0 in the plane."""
    points = np.asarray(points, dtype=float)
    if points.shape[-1] == 3:
        return points
    return np.concatenate([points, np.zeros(points.shape[:-1] + (1,))], axis=-1)


def _columns(data, prefix, axes):
    """The columns ``prefix + a`` for a in ``axes`` that exist, as (n, k), or None."""
    keys = [prefix + a for a in axes]
    if not all(k in data.columns for k in keys):
        return None
    return np.column_stack([data[k] for k in keys])


def _planar_arm_frames(data, arms, idx, kinematics):
    """Per arm: points (frames, nq+1, 3) — base, joints, tip — and the tip quaternions."""
    fk = kinematics or _fk
    out = []
    for arm in arms:
        q = data.q(arm.name)[idx]
        points = _pad3(np.stack([fk(arm, qk) for qk in q]))
        angle = float(arm.base[2]) + q.sum(axis=1)
        quats = np.column_stack([np.cos(angle / 2), np.zeros_like(angle), np.zeros_like(angle),
                                 np.sin(angle / 2)])
        out.append((points, quats))
    return out


def _object_space_arm_frames(data, scenario, idx):
    out = []
    for k, name in enumerate(data.arm_names):
        points, quats = scenario.arm_frames(k, np.ascontiguousarray(data.q(name)[idx]))
        out.append((np.reshape(points, (len(idx), -1, 3)), np.asarray(quats)))
    return out


def run_frames(data, arms, max_frames=MAX_FRAMES, kinematics=None, scenario=None):
    """The viewer's data of one run (a JSON-ready dict), either form.

    Args:
        data: :class:`coop.figures.RunData`.
        arms: ``Scenario.arms`` in CSV order (the planar two-arm form), or None for a run in
            the object-space form (then ``scenario`` gives the kinematics).
        max_frames: at most this many intervals (:func:`decimation`).
        kinematics: ``f(arm, q) -> ndarray (nq+1, 2)`` of a planar arm; default
            ``coop.joint_positions``.
        scenario: the :class:`coop.Scenario` (``Scenario.arm_frames`` of the object-space form).

    Returns:
        dict with ``name``, ``controller``, ``colour``, ``partial``, ``failure``, ``rows`` (CSV
        rows), ``stride``, ``t`` (frames,) [s]; per arm ``points``: flat (frames × points × 3)
        world positions [m] (planar: base, joints, tip, z = 0; spatial: base, each joint frame,
        tip) and ``tip_quat``: flat (frames × 4) tip-frame quaternions (w, x, y, z); ``p``,
        ``p_ref``: the object's position and its reference (planar two-arm: p_a, p̄_a), flat
        (frames × 3) [m]; ``quat``: the rigid object's orientation, flat (frames × 4), or None;
        ``forces``: per arm the force it exerts on the object, flat (frames × 3) [N] (planar
        two-arm: ½f_a ∓ f_r, docs/model.md §8; else ``h_<arm>_f*``); ``tension``: the internal
        force along a two-contact object (``h_r_fx``, ``h_r_obj_fx``) or None; ``wrench``: the
        internal wrenches of :func:`wrench_layout`, flat (frames × components); ``err``: the
        position error [m]; ``err_R``: the orientation error [rad] or None.
    """
    idx = decimation(len(data.t), max_frames)
    cols = data.columns
    planar = arms is not None
    if planar:
        frames = _planar_arm_frames(data, arms, idx, kinematics)
        p = _pad3(np.column_stack([cols["p_a_x"], cols["p_a_y"]]))
        p_ref = _pad3(np.column_stack([cols["p_a_ref_x"], cols["p_a_ref_y"]]))
        zero = np.zeros(len(data.t))
        f_a = np.column_stack([cols.get(c, zero) for c in ("h_a_fx", "h_a_fy")])
        f_r = np.column_stack([cols["h_r_fx"], cols["h_r_fy"]])
        forces = [_pad3(0.5 * f_a - f_r), _pad3(0.5 * f_a + f_r)]
        quat = None
        tension = cols["h_r_fx"]
        wrench = data.h_r()
        err, err_R = data.tracking_error(), None
    else:
        frames = _object_space_arm_frames(data, scenario, idx)
        p = _pad3(_columns(data, "p_o_", "xyz") if "p_o_z" in cols else
                  _columns(data, "p_o_", "xy"))
        p_ref = _pad3(_columns(data, "p_o_ref_", "xyz") if "p_o_ref_z" in cols else
                      _columns(data, "p_o_ref_", "xy"))
        forces = []
        for name in data.arm_names:
            f = _columns(data, f"h_{name}_", ("fx", "fy", "fz"))
            forces.append(_pad3(f if f is not None else
                                _columns(data, f"h_{name}_", ("fx", "fy"))))
        quat = _columns(data, "quat_o_", "wxyz")
        tension = cols.get("h_r_obj_fx") if len(data.arm_names) == 2 else None
        layout = wrench_layout(data)
        wrench = np.column_stack([cols[f"{n}_{c}"] for n, comps in layout for c in comps])
        err, err_R = cols["e_p_o"], cols["e_R_o"]
    return {
        "name": data.name,
        "controller": data.controller,
        "colour": data.colour,
        "partial": data.partial,
        "failure": data.failure,
        "rows": int(len(data.t)),
        "stride": int(idx[1] - idx[0]) if len(idx) > 1 else 1,
        "t": _round(data.t[idx]),
        "points": [_round(points) for points, _ in frames],
        "tip_quat": [_round(quats) for _, quats in frames],
        "p": _round(p[idx]),
        "p_ref": _round(p_ref[idx]),
        "quat": _round(quat[idx]) if quat is not None else None,
        "forces": [_round(f[idx]) for f in forces],
        "tension": _round(np.asarray(tension)[idx]) if tension is not None else None,
        "wrench": _round(wrench[idx]),
        "err": _round(np.asarray(err)[idx]),
        "err_R": _round(np.asarray(err_R)[idx]) if err_R is not None else None,
    }


def wrench_layout(data):
    """The internal wrenches a run records: list of (name, components): ``[("h_r", ["fx",
    "fy", "m"])]`` in the planar two-arm form, else from the ``h_r…`` columns (``h_r`` or
    ``h_r1`` … ``h_r(N−1)``; fx … mz in space, fx, fy, m in the plane)."""
    layout = []
    for key in data.columns:
        if not key.startswith("h_r") or "_obj_" in key:
            continue
        name, _, component = key.rpartition("_")
        if name != "h_r" and not name[3:].isdigit():
            continue
        for entry in layout:
            if entry[0] == name:
                entry[1].append(component)
                break
        else:
            layout.append((name, [component]))
    return layout


def _arrow_scale(peak, length=0.12):
    """Metres per newton so that a force of ``peak`` N is drawn ``length`` m long."""
    return length / peak if peak > 1e-9 else 0.0


def equivalent_box(body):
    """The box of uniform density with the body's mass and principal moments of inertia:
    ``(size (3,), rotation (3, 3))``, its edges along the principal axes (columns of the
    rotation, object frame), as MuJoCo draws inertia boxes. None without a positive mass."""
    if body is None or body["mass"] <= 0:
        return None
    moments, axes = np.linalg.eigh(np.asarray(body["inertia"], dtype=float))
    total = moments.sum()
    # I_1 = m/12 (b² + c²), …: a² = 6 (I_2 + I_3 − I_1) / m.
    size = np.sqrt(np.maximum(6.0 * (total - 2.0 * moments) / body["mass"], 0.0))
    if np.linalg.det(axes) < 0:
        axes[:, 0] = -axes[:, 0]
    return size, axes


def view_data(runs, arms, scenario=None, max_frames=MAX_FRAMES, kinematics=None):
    """Everything the viewer draws, as a JSON-ready dict.

    Args:
        runs: dict run name -> :class:`coop.figures.RunData`.
        arms: ``Scenario.arms`` (``coop.ArmModel``), in CSV order, for runs in the planar
            two-arm form; None for the object-space form (spatial, N arms), drawn from
            ``scenario``.
        scenario: the :class:`coop.Scenario` (the object's lengths, the object-space form's
            kinematics, body and up direction), or None.
        max_frames, kinematics: as :func:`run_frames`.

    Returns:
        dict with ``planar`` (the scene lies in the x–y plane), ``up`` (−g/|g|), ``arms`` (name,
        points per frame), ``object`` (``kind``: ``bar`` between the first and last contact,
        or ``box``: the rigid body's equivalent box, ``size`` [m], ``axes`` (rotation in the
        object frame, row-major) and ``com``), ``wrenches`` (:func:`wrench_layout`), ``runs``
        (:func:`run_frames` of each, with its legend ``label``) and ``scales``: ``internal``
        and ``external`` [m/N] (the largest force of the layer drawn 0.12 m long; per contact,
        internal = f_i − mean f, external = mean f), ``force_span`` [N] (the object's colour
        saturates at ±force_span of its tension).
    """
    labels = figures.run_labels(runs)
    frames = []
    for data in runs.values():
        entry = run_frames(data, arms, max_frames, kinematics, scenario)
        entry["label"] = labels[data.name]
        frames.append(entry)
    internal = external = span = 0.0
    for entry in frames:
        forces = np.stack([np.reshape(f, (-1, 3)) for f in entry["forces"]])
        mean = forces.mean(axis=0)
        internal = max(internal, float(np.max(np.linalg.norm(forces - mean, axis=2))))
        external = max(external, float(np.max(np.linalg.norm(mean, axis=1))))
        if entry["tension"] is not None:
            span = max(span, float(np.max(np.abs(entry["tension"]))))
    first = next(iter(runs.values()))
    planar = arms is not None
    obj = {"kind": "bar"}
    if planar and scenario is not None:
        obj.update(length=float(getattr(scenario.object, "length", float("nan"))),
                   model_length=float(getattr(scenario, "model_length", float("nan"))))
    if not planar and scenario is not None:
        box = equivalent_box(scenario.rigid_body)
        if box is not None and frames[0]["quat"] is not None:
            obj = {"kind": "box", "size": _round(box[0]), "axes": _round(box[1]),
                   "com": _round(scenario.rigid_body["com"])}
    if planar:
        arm_info = [{"name": a.name, "points": a.nq + 1} for a in arms]
        up = [0.0, 1.0, 0.0]
    else:
        arm_info = [{"name": name, "points": len(entry) // (3 * len(frames[0]["t"]))}
                    for name, entry in zip(first.arm_names, frames[0]["points"])]
        up = [float(v) for v in scenario.up] if scenario is not None else [0.0, 0.0, 1.0]
        # A planar file in the object-space form lies in the x–y plane too.
        planar = all(abs(v) < 1e-12 for v in frames[0]["points"][0][2::3])
        if planar:
            up = [0.0, 1.0, 0.0]
    return {
        "format": 2,
        "planar": planar,
        "up": up,
        "arms": arm_info,
        "object": obj,
        "position_error": ("|p\u0304_a \u2212 p_a|" if arms is not None
                           else "|p\u0304_o \u2212 p_o|"),
        "wrenches": [[name, comps] for name, comps in (
            [("h_r", ["fx", "fy", "m"])] if arms is not None else wrench_layout(first))],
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


def _every(stride):
    """"every sample", "every 2nd", "every 13th", … (of the CSV rows)."""
    if stride == 1:
        return "every sample"
    suffix = "th" if 10 <= stride % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(stride % 10,
                                                                                  "th")
    return f"every {stride}{suffix}"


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
    two_arm = arms is not None
    if two_arm:
        arms_text, tension = "arms (flat links, joints)", "h<sub>r,x</sub>"
        internal_text, external_text = "\u2213h<sub>r</sub>", "\u00bdh<sub>a</sub>"
        path_text = "p\u0304<sub>a</sub> dashed, p<sub>a</sub>"
    else:
        arms_text = ("arms (flat links, joints)" if payload["planar"]
                     else "arms (capsules between the joint frames)")
        tension = "h<sub>r,x</sub> in the object frame, two contacts"
        internal_text = "f<sub>i</sub> \u2212 mean f"
        external_text = "mean f = f<sub>a</sub>/N"
        path_text = "p\u0304<sub>o</sub> dashed, p<sub>o</sub>"
    body = ("the rigid body's equivalent box (its mass and principal inertia)"
            if payload["object"]["kind"] == "box" else "object")
    legend = (
        "<div class=\"legend\">"
        f"<div><span style=\"background:#555\"></span>{arms_text}</div>"
        "<div><span style=\"background:linear-gradient(90deg,#2166ac,#4d4d4d,#b2182b)\">"
        f"</span>{body}: compression \u2013 0 \u2013 tension ({tension})</div>"
        "<div><span style=\"background:#c2185b\"></span>internal force per contact "
        f"({internal_text}): {_scale_text(scales['internal_peak'])}</div>"
        "<div><span style=\"background:#00897b\"></span>external force per contact "
        f"({external_text}): {_scale_text(scales['external_peak'])}</div>"
        f"<div>contact frames: x red, y green, z blue; paths: {path_text} in the run's "
        "colour</div></div>")
    frames = payload["runs"][0]
    note = (f"{len(frames['t'])} frames per run: {_every(frames['stride'])} of "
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
    from .folder import load_folder

    results_dir = Path(results_dir)
    option = ",".join(runs) if isinstance(runs, (list, tuple)) else runs
    _, scenario, arms, data = load_folder(results_dir, option)
    if scenario is None:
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
