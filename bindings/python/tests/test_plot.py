"""coop.plot: figures, animation and HTML report of a results folder written by the real CLI."""

import csv
import html.parser
import math
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
BUILD = pathlib.Path(os.environ.get("COOP_BUILD_DIR", ROOT / "build"))
PYDIR = BUILD / "python"
if (PYDIR / "coop").is_dir() and str(PYDIR) not in sys.path:
    sys.path.insert(0, str(PYDIR))

import coop  # noqa: E402
import matplotlib.ticker  # noqa: E402
from coop import animation, figures, plot, report  # noqa: E402
from PIL import Image  # noqa: E402

PAPER = ROOT / "scenarios" / "paper.yaml"
DURATION = 2.5
RUNS = ["object_space", "joint_space", "object_space_task_spec"]
STEMS = ["motion", "comparison", "tracking"] + [f"internal_{r}" for r in RUNS]
CHROMIUM = "/usr/bin/chromium"


def _env():
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(PYDIR)] + ([env["PYTHONPATH"]]
                                                        if env.get("PYTHONPATH") else []))
    env["MPLBACKEND"] = "Agg"
    return env


def _plot_cli(*args):
    return subprocess.run([sys.executable, "-m", "coop.plot", *map(str, args)], env=_env(),
                          capture_output=True, text=True, timeout=300)


def read_csv(path):
    """Independent CSV reader: dict column -> ndarray (n,)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    data = np.array(rows[1:], dtype=float)
    return {name: data[:, i] for i, name in enumerate(rows[0])}


def planar_fk(base, lengths, q):
    """Test-only planar forward kinematics: ndarray (nq+1, 2) of base, joints and tip [m]."""
    pts = [np.array(base[:2], dtype=float)]
    theta = float(base[2])
    for length, qk in zip(lengths, q):
        theta += qk
        pts.append(pts[-1] + length * np.array([math.cos(theta), math.sin(theta)]))
    return np.array(pts)


@pytest.fixture(scope="session")
def results(tmp_path_factory):
    """A results folder of the paper's scenario over 2.5 s, from the real CLI."""
    exe = BUILD / "bin" / "coop"
    assert exe.is_file(), f"{exe} not built (set COOP_BUILD_DIR)"
    out = tmp_path_factory.mktemp("results")
    subprocess.run([str(exe), "run", str(PAPER), "--out", str(out), "--set",
                    f"simulation.duration={DURATION}"], check=True, capture_output=True,
                   timeout=300)
    return out


@pytest.fixture(scope="session")
def plotted(results, tmp_path_factory):
    """The results folder after ``python3 -m coop.plot DIR``: (dir, completed process, s)."""
    out = tmp_path_factory.mktemp("plotted") / "paper"
    shutil.copytree(results, out)
    start = time.perf_counter()
    proc = _plot_cli(out)
    elapsed = time.perf_counter() - start
    assert proc.returncode == 0, proc.stderr
    return out, proc, elapsed


@pytest.fixture(scope="session")
def runs(results):
    return figures.load_runs(results)


@pytest.fixture(scope="session")
def scenario(results):
    return coop.load_scenario(str(results / "scenario.yaml"))


def test_cli_writes_every_figure_the_animation_and_the_report(plotted):
    out, proc, elapsed = plotted
    for stem in STEMS:
        png = out / "figures" / f"{stem}.png"
        with Image.open(png) as im:
            im.verify()
        with Image.open(png) as im:
            assert im.format == "PNG"
            assert im.width >= 800 and im.height >= 500, (stem, im.size)
            assert im.width <= 3000 and im.height <= 3000, (stem, im.size)
            pixels = np.asarray(im.convert("L"), dtype=float)
            assert pixels.std() > 5.0, f"{stem}.png looks blank"
        root = ET.parse(out / "figures" / f"{stem}.svg").getroot()
        assert root.tag.endswith("svg")
    assert (out / "figures" / "animation.gif").is_file()
    assert (out / "report.html").is_file()
    leftovers = [p.name for p in out.rglob("*") if p.name.endswith(".tmp")
                 or ".tmp." in p.name]
    assert leftovers == []
    assert "report:" in proc.stdout
    assert elapsed < 120.0


def test_comparison_figure_holds_exactly_the_csv_data(results, runs):
    fig = figures.comparison_figure(runs)
    assert [ax.get_ylabel() for ax in fig.axes[:3]] == list(figures.H_R_LABELS)
    for run in RUNS:
        csv_data = read_csv(results / f"{run}.csv")
        for ax, column in zip(fig.axes[:3], figures.H_R_COLUMNS):
            lines = [ln for ln in ax.get_lines() if ln.get_label() == run]
            assert len(lines) == 1, (run, column)
            np.testing.assert_array_equal(lines[0].get_xdata(), csv_data["t"])
            np.testing.assert_array_equal(lines[0].get_ydata(), csv_data[column])
            assert lines[0].get_color() == figures.PALETTE[run]
    legend = fig.axes[3].get_legend()
    texts = [t.get_text() for t in legend.get_texts()]
    for run, text in zip(RUNS, texts):
        final = read_csv(results / f"{run}.csv")["h_r_fx"][-1]
        assert text.startswith(f"{figures.SHORT_NAMES[run]}: h_r(T = {DURATION:g} s) = ("
                               + f"{final:.4g}".replace("-", "\u2212") + " N, ")
    assert len(texts) == len(RUNS)


def test_internal_figure_per_run_has_three_panels_titles_and_t_f(results, runs):
    for run in RUNS:
        fig = figures.internal_figure(runs[run])
        csv_data = read_csv(results / f"{run}.csv")
        assert figures.SCHEME_TITLES[run] in fig._suptitle.get_text()
        assert len(fig.axes) == 3
        for ax, column in zip(fig.axes, figures.H_R_COLUMNS):
            (line,) = [ln for ln in ax.get_lines() if ln.get_label() == column]
            np.testing.assert_array_equal(line.get_ydata(), csv_data[column])
            vlines = [ln for ln in ax.get_lines() if np.size(ln.get_xdata()) == 2
                      and np.all(np.asarray(ln.get_xdata()) == 2.0)]
            assert len(vlines) == 1
        assert "[s]" in fig.axes[-1].get_xlabel()


def test_motion_ends_at_t_f(runs):
    for data in runs.values():
        assert figures.motion_end_time(data) == pytest.approx(2.0, abs=1e-9)


def test_tracking_figure_error_is_the_norm_in_mm(results, runs):
    fig = figures.tracking_figure(runs)
    ax_x, ax_y, ax_e, _ = fig.axes
    csv_data = read_csv(results / "object_space.csv")
    err = 1e3 * np.hypot(csv_data["p_a_ref_x"] - csv_data["p_a_x"],
                         csv_data["p_a_ref_y"] - csv_data["p_a_y"])
    (line,) = [ln for ln in ax_e.get_lines() if ln.get_color() == figures.PALETTE["object_space"]]
    y = np.asarray(line.get_ydata(), dtype=float)
    keep = err > 0
    np.testing.assert_allclose(y[keep], err[keep], rtol=1e-12)
    assert "[mm]" in ax_e.get_ylabel()
    refs = [ln for ln in ax_x.get_lines() if ln.get_linestyle() == "--"]
    assert len(refs) == 1
    np.testing.assert_array_equal(refs[0].get_ydata(), csv_data["p_a_ref_x"])


def test_motion_figure_draws_the_arms_of_the_csv_state(results, runs, scenario):
    fig = figures.motion_figure(runs, scenario.arms)
    ax = fig.axes[0]
    assert ax.get_aspect() == 1.0
    assert "[m]" in ax.get_xlabel() and "[m]" in ax.get_ylabel()
    csv_data = read_csv(results / "object_space.csv")
    indices = figures.path_instants(runs["object_space"], 5, 2.0)
    assert len(indices) == 5 and indices[0] == 0
    arm_lines = [ln for ln in ax.get_lines() if ln.get_marker() == "o"
                 and len(ln.get_xdata()) == 4]
    assert len(arm_lines) == 2 * len(indices)
    for k, i in enumerate(indices):
        tips = []
        for a, arm in enumerate(scenario.arms):
            q = [csv_data[f"q_{arm.name}_{j + 1}"][i] for j in range(arm.nq)]
            expected = planar_fk(arm.base, [ln.length for ln in arm.links], q)
            line = arm_lines[2 * k + a]
            drawn = np.column_stack([line.get_xdata(), line.get_ydata()])
            np.testing.assert_allclose(drawn, expected, atol=1e-12)
            tips.append(drawn[-1])
        mid = 0.5 * (tips[0] + tips[1])
        np.testing.assert_allclose(mid, [csv_data["p_a_x"][i], csv_data["p_a_y"][i]],
                                   atol=1e-9)


def test_gif_runs_in_real_time_over_the_horizon(plotted):
    out, _, _ = plotted
    gif = out / "figures" / "animation.gif"
    assert gif.stat().st_size < 3e6
    expected = math.floor(DURATION * animation.FPS + 1e-9) + 1
    with Image.open(gif) as im:
        assert im.format == "GIF"
        assert im.n_frames == expected
        assert im.info.get("loop") == 0
        durations = []
        for k in range(im.n_frames):
            im.seek(k)
            durations.append(im.info["duration"])
        assert set(durations) == {1000 // animation.FPS}
        assert abs(sum(durations) / 1000.0 - (expected / animation.FPS)) < 1e-9


def test_figures_drawn_in_parallel_are_the_same_files(runs, scenario, tmp_path):
    serial = figures.make_figures(tmp_path / "serial", runs, scenario.arms, jobs=1)
    parallel = figures.make_figures(tmp_path / "parallel", runs, scenario.arms, jobs=2)
    assert list(parallel) == list(serial) == STEMS
    for stem in STEMS:
        assert parallel[stem].read_bytes() == serial[stem].read_bytes(), stem
        assert parallel[stem].parent == tmp_path / "parallel" / "figures"


def test_memoized_ticks_draw_the_same_files(runs, scenario, tmp_path, monkeypatch):
    """figures.memoize_ticks computes each set of ticks and labels once: the PNG files must be
    byte for byte those drawn with matplotlib's own locators and formatters."""
    memo = figures.make_figures(tmp_path / "memo", runs, scenario.arms, jobs=1)
    monkeypatch.setattr(figures, "MEMOIZE_TICKS", False)
    plain = figures.make_figures(tmp_path / "plain", runs, scenario.arms, jobs=1)
    for stem in STEMS:
        assert memo[stem].read_bytes() == plain[stem].read_bytes(), stem
    # The memo is keyed by the view: zooming an axis gives the ticks of the new view.
    monkeypatch.setattr(figures, "MEMOIZE_TICKS", True)
    fig = figures.tracking_figure(runs, figures.motion_end_time(figures._reference_run(runs)))
    ax = fig.axes[0]
    assert type(ax.yaxis.get_major_locator()).__name__.startswith("Memo")
    low, high = ax.get_ylim()
    ax.set_ylim(low, low + (high - low) / 7.0)
    fresh = matplotlib.ticker.AutoLocator()
    fresh.set_axis(ax.yaxis)
    assert np.array_equal(ax.yaxis.get_major_locator()(), fresh())


def _canvas_pixels(fig):
    fig.canvas.draw()
    return np.asarray(fig.canvas.buffer_rgba()).copy()


@pytest.mark.parametrize("change", ["zoom", "reset_ticks", "tick_params", "formatter",
                                    "log_zoom", "log_subs"])
def test_memoized_axes_follow_later_changes(runs, monkeypatch, change):
    """The memoized tick updates (figures._MemoAxis) are redone when the view, the tick
    objects or the formatter change after a layout: the drawing equals that of a figure
    drawn without the memo and changed the same way."""
    t_f = figures.motion_end_time(figures._reference_run(runs))

    def changed(memoize):
        monkeypatch.setattr(figures, "MEMOIZE_TICKS", memoize)
        fig = figures.tracking_figure(runs, t_f)
        ax = fig.axes[2 if change.startswith("log") else 0]
        if memoize:
            assert type(ax.yaxis).__name__ == "MemoYAxis"
        if change == "log_zoom":  # the tracking error's log axis: fewer decades
            low, high = ax.get_ylim()
            ax.set_ylim(low, low * (high / low) ** 0.3)
        elif change == "log_subs":
            ax.yaxis.get_minor_locator().set_params(subs=(2.0, 5.0))
        elif change == "zoom":
            low, high = ax.get_ylim()
            ax.set_ylim(low, low + (high - low) / 7.0)
        elif change == "reset_ticks":  # new tick objects, made with the new parameters
            ax.yaxis.reset_ticks()
            ax.yaxis.set_tick_params(labelcolor="tab:red")
        elif change == "tick_params":
            ax.tick_params(axis="y", labelsize=13)
        else:
            ax.yaxis.get_major_formatter().set_powerlimits((-1, 1))
        return _canvas_pixels(fig)

    memo, plain = changed(True), changed(False)
    assert memo.shape == plain.shape
    assert np.array_equal(memo, plain)


def test_png_files_hold_the_canvas_pixels(runs, tmp_path):
    """figures.write_png (RGB of an opaque canvas, zlib level 1) keeps savefig's pixels; a
    canvas with transparent pixels keeps its alpha channel."""
    import io
    t_f = figures.motion_end_time(figures._reference_run(runs))
    fig = figures.internal_figure(next(iter(runs.values())), t_f)
    png = figures.save_figure(fig, tmp_path, "internal")[0]
    reference = io.BytesIO()
    fig.savefig(reference, format="png", dpi=figures.DPI)
    with Image.open(png) as written, Image.open(reference) as saved:
        assert written.mode == "RGB" and saved.mode == "RGBA"
        assert written.size == saved.size
        assert np.array_equal(np.asarray(written), np.asarray(saved)[..., :3])
        assert np.asarray(saved)[..., 3].min() == 255
        assert written.info["Software"] == "coop.figures (matplotlib)"
        assert abs(written.info["dpi"][0] - figures.DPI) < 0.05
    fig.patch.set_alpha(0.5)
    pixels = _canvas_pixels(fig)
    path = tmp_path / "translucent.png"
    figures.write_png(path, fig.canvas.buffer_rgba())
    with Image.open(path) as written:
        assert written.mode == "RGBA"
        assert np.array_equal(np.asarray(written), pixels)


def test_animation_frames_are_the_full_drawing(runs, scenario):
    """Frames drawn over a cached background (blitting) equal a full redraw, pixel for pixel."""
    anim = animation.ArmsAnimation(runs, scenario.arms)
    for k in (0, len(anim) // 3, len(anim) - 1):
        fast = np.asarray(anim.render(k))
        for artist, _ in anim._per_frame:
            artist.set_animated(False)
        anim.fig.canvas.draw()
        full = np.asarray(anim.image())
        for artist, _ in anim._per_frame:
            artist.set_animated(True)
        assert fast.shape == full.shape
        np.testing.assert_array_equal(fast, full, err_msg=f"frame {k}")
    assert len({id(a) for a, _ in anim._per_frame}) >= 2 * len(runs)


def test_frame_times_cover_the_horizon():
    t = animation.frame_times(4.0)
    assert len(t) == 101 and t[-1] == pytest.approx(4.0) and t[1] == pytest.approx(0.04)
    grid = np.arange(4001) * 1e-3
    idx = animation.frame_indices(grid, t)
    np.testing.assert_allclose(grid[idx], t, atol=1e-12)


@pytest.mark.skipif(shutil.which("ffmpeg") is None, reason="ffmpeg not installed")
def test_mp4_is_written_when_ffmpeg_exists(plotted):
    out, _, _ = plotted
    mp4 = (out / "figures" / "animation.mp4").read_bytes()
    assert len(mp4) > 10000 and mp4[4:8] == b"ftyp"


class _Tags(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.tags = []

    def handle_starttag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))


def _tags(text):
    parser = _Tags()
    parser.feed(text)
    return parser.tags


def test_report_is_self_contained(plotted):
    out, _, _ = plotted
    text = (out / "report.html").read_text(encoding="utf-8")
    tags = _tags(text)
    # Nothing refers to a file or a server: every src or href is a data URI or a fragment.
    # (three.js, inlined, holds XML namespace URIs and links in comments, never fetched;
    # test_view.py opens the report with the network off.)
    refs = [a[k] for t, a in tags for k in ("src", "href") if a.get(k) is not None]
    assert [r for r in refs if not r.startswith(("data:", "#"))] == []
    assert "url(http" not in text and "@import" not in text
    assert not [t for t, a in tags if t in ("link", "iframe", "object", "embed")]
    srcs = [a["src"] for t, a in tags if "src" in a]
    images = [a for t, a in tags if t == "img"]
    assert len(images) == len(STEMS) + 1
    assert len(srcs) == len(images)
    assert all(s.startswith("data:image/") and ";base64," in s for s in srcs)
    assert sum(s.startswith("data:image/gif;base64,") for s in srcs) == 1
    png = (out / "figures" / "comparison.png").read_bytes()
    assert report.data_uri(out / "figures" / "comparison.png") in srcs
    assert len(png) > 0
    for run in RUNS:
        assert f"{run}<br>" in text
    assert "[mm]" in text and "wall time" in text
    assert "<pre>" in text and "model_length" in text
    assert "imagesLoaded" in text


def test_report_starts_with_the_health_verdict(plotted):
    """The paper's runs are findings-free, and the report says so above its summary; a
    summary with findings lists each one, escaped, with its run, code and time."""
    out, _, _ = plotted
    text = (out / "report.html").read_text(encoding="utf-8")
    assert text.index('id="health"') < text.index("<h2>Summary</h2>")
    assert f"Health: no findings in the {len(RUNS)} completed run(s)" in text
    summary = {"runs": {
        "good": {"health": {"ok": True, "findings": []}},
        "bad": {"health": {"ok": False, "findings": [
            {"code": "limit_cycle", "time": 0.408, "what": "torque <oscillates>", "value": 348.0,
             "bound": 0.1},
            {"code": "initial_force", "time": 0.0, "what": "a hand starts far", "value": 740.0,
             "bound": 100.0}]}},
        "failed_run": {"controller": "none"}}}
    section = report.health_section(summary)
    assert "1 of 2 completed run(s) have findings" in section
    assert section.count("<tr><td") == 2
    assert "limit_cycle" in section and "0.408 s" in section and "0 s" in section
    assert "torque &lt;oscillates&gt;" in section
    assert report.health_section({"runs": {"x": {}}}) == ""


def test_missing_folder_gives_exit_code_2(tmp_path):
    missing = tmp_path / "nope"
    assert plot.main([str(missing)]) == 2
    proc = _plot_cli(missing)
    assert proc.returncode == 2
    assert str(missing) in proc.stderr


def test_malformed_inputs_give_exit_code_2_naming_the_file(results, tmp_path, capsys):
    bad = tmp_path / "bad"
    shutil.copytree(results, bad)
    (bad / "joint_space.csv").write_text("t,q\n0,abc\n")
    assert plot.main([str(bad), "--no-animation"]) == 2
    assert str(bad / "joint_space.csv") in capsys.readouterr().err
    (bad / "joint_space.csv").unlink()
    assert plot.main([str(bad), "--no-animation"]) == 2
    assert "joint_space.csv: file not found" in capsys.readouterr().err
    (bad / "summary.json").write_text("{not json")
    assert plot.main([str(bad)]) == 2
    assert str(bad / "summary.json") in capsys.readouterr().err
    assert not (bad / "report.html").exists()


def test_runs_option_selects_runs(results, tmp_path):
    out = tmp_path / "one"
    shutil.copytree(results, out)
    assert plot.main([str(out), "--runs", "joint_space", "--no-animation", "--quiet"]) == 0
    names = sorted(p.name for p in (out / "figures").glob("*.png"))
    assert names == ["comparison.png", "internal_joint_space.png", "motion.png",
                     "tracking.png"]
    assert not (out / "figures" / "animation.gif").exists()
    assert plot.main([str(out), "--runs", "nosuchrun", "--no-animation"]) == 2


def _chromium(args, timeout=180):
    with tempfile.TemporaryDirectory(prefix="coop-chromium-") as profile:
        cmd = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu",
               "--disable-dev-shm-usage", "--no-first-run", "--disable-background-networking",
               "--disable-component-update", "--disable-sync", f"--user-data-dir={profile}",
               "--virtual-time-budget=10000", *args]
        return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


@pytest.mark.skipif(not os.path.exists(CHROMIUM), reason="chromium not installed")
def test_report_renders_in_headless_chromium(plotted, tmp_path):
    out, _, _ = plotted
    page = (out / "report.html").resolve().as_uri()
    n_images = sum(t == "img" for t, _ in _tags((out / "report.html").read_text()))
    proc = _chromium(["--dump-dom", page])
    assert proc.returncode == 0, proc.stderr[-2000:]
    body = [a for t, a in _tags(proc.stdout) if t == "body"]
    assert body, proc.stdout[:500]
    assert body[0].get("data-images-loaded") == f"{n_images}/{n_images}"
    assert f"images loaded: {n_images}/{n_images}" in proc.stdout

    shot = tmp_path / "report.png"
    proc = _chromium([f"--screenshot={shot}", "--window-size=1400,3000", page])
    assert shot.is_file(), proc.stderr[-2000:]
    with Image.open(shot) as im:
        assert im.size == (1400, 3000)
        grey = np.asarray(im.convert("L"), dtype=float)
        colours = np.asarray(im.convert("RGB").quantize(64)).ravel()
    assert grey.std() > 10.0
    assert (grey < 200).mean() > 0.02
    assert len(np.unique(colours)) > 8


@pytest.mark.skipif(not os.path.exists("/proc/loadavg"), reason="Linux /proc")
def test_busy_cpus_counts_a_running_process():
    """plot._busy_cpus reads the tasks running now (not the load average of the last minute):
    a process spinning in a loop is counted, and the figures use the other CPUs."""
    spinner = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    try:
        time.sleep(0.3)
        counts = [plot._busy_cpus() for _ in range(20)]
    finally:
        spinner.kill()
        spinner.wait()
    assert max(counts) >= 1
    assert plot._idle_cpus() >= 1
