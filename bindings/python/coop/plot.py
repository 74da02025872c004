"""Figures, animation and HTML report of a `coop run` results folder.

Usage: ``python3 -m coop.plot DIR [--no-animation] [--runs a,b] [--metrics p,q]``

Writes ``DIR/figures/*.png|svg``, ``DIR/figures/animation.gif`` (and ``.mp4`` when ffmpeg is
installed) and ``DIR/report.html``, which holds the interactive view of :mod:`coop.view`. A
folder in the object-space form (spatial runs, N arms) gets the figures of
:mod:`coop.object_figures`, the view and its report, without animation. Runs that stopped early
are drawn from their ``<run>.partial.csv`` and marked as such. Exit code 0 on success, 2 if DIR
or one of its files is missing or malformed, 1 on any other failure (among them three.js
missing: the report is then written without the interactive view).
"""

import argparse
import concurrent.futures
import multiprocessing
import os
import sys
import time
from pathlib import Path

from . import figures, object_figures
from .folder import load_folder

EXIT_OK = 0
EXIT_FAILURE = 1
EXIT_BAD_INPUT = 2


class _Usage(Exception):
    pass


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise _Usage(message)


def _parser():
    p = _Parser(prog="python3 -m coop.plot",
                description="Make the figures, the animation and report.html of a results "
                            "folder written by `coop run --out DIR`.")
    p.add_argument("dir", metavar="DIR", help="results folder (summary.json, <run>.csv)")
    p.add_argument("--no-animation", action="store_true",
                   help="skip the GIF/MP4 animation")
    p.add_argument("--runs", metavar="A,B", default=None,
                   help="comma-separated run names (default: every run with a CSV file)")
    p.add_argument("--metrics", metavar="P,Q", default=None,
                   help="a sweep folder: the metrics to draw, comma-separated shell-style "
                        "patterns (default: all)")
    p.add_argument("--quiet", action="store_true", help="print only errors")
    return p


_ANIMATION_JOB = None
"""(results_dir, runs, arms) of the animation a forked worker draws (see _start_animation)."""


def _cpus():
    """CPUs this process may run on."""
    if hasattr(os, "sched_getaffinity"):
        return max(1, len(os.sched_getaffinity(0)))
    return os.cpu_count() or 1


def _busy_cpus():
    """Tasks running or ready to run now, other than this process: the fourth field of
    /proc/loadavg ("running/total", this process included); elsewhere the 1-minute load
    average. The load average lags by a minute: right after a build or a run it still counts
    the cores that have gone idle since, and the figures would be drawn in one process."""
    try:
        with open("/proc/loadavg", encoding="ascii") as f:
            return max(0, int(f.read().split()[3].split("/")[0]) - 1)
    except (OSError, IndexError, ValueError):
        pass
    try:
        return int(os.getloadavg()[0] + 0.5)
    except OSError:
        return 0


def _idle_cpus():
    """CPUs not kept busy by other work, at least 1: on a loaded machine, more processes only
    add the cost of forking them."""
    return max(1, _cpus() - _busy_cpus())


def _animate():
    from . import animation
    return animation.write_animation(*_ANIMATION_JOB)


def _start_animation(results_dir, runs, arms):
    """Start drawing the animation; return a function that waits for it and returns the
    result of :func:`coop.animation.write_animation`.

    With two or more CPUs, a forked process draws the animation while this one draws the
    figures (the two share nothing but the input data, and write different files); with one
    CPU, or without ``fork``, it is drawn here when the result is asked for.
    """
    global _ANIMATION_JOB
    _ANIMATION_JOB = (results_dir, runs, arms)
    if _cpus() < 2 or "fork" not in multiprocessing.get_all_start_methods():
        return _animate
    pool = concurrent.futures.ProcessPoolExecutor(
        max_workers=1, mp_context=multiprocessing.get_context("fork"))
    future = pool.submit(_animate)

    def wait():
        try:
            return future.result()
        finally:
            pool.shutdown()
    return wait


def _plot_object_space(results_dir, summary, scenario, runs, say):
    """Figures, interactive view and report of an object-space folder (spatial or N arms): the
    figures of :mod:`coop.object_figures`, the view of :mod:`coop.view`; no animation."""
    t0 = time.perf_counter()
    ref = next(iter(runs.values()))
    arm_limits = (list(zip(ref.arm_names, scenario.effort_limits))
                  if scenario is not None else None)
    prismatic = scenario.prismatic_joints if scenario is not None else None
    tasks = object_figures.figure_tasks(summary, runs, arm_limits, prismatic)
    images = figures.draw_figures(results_dir, tasks, _idle_cpus(), first="comparison")
    say(f"figures: {len(images)} PNG + SVG in {results_dir / 'figures'} "
        f"({time.perf_counter() - t0:.1f} s)")
    from . import report, view
    status = EXIT_OK
    viewer = None
    if scenario is not None:
        t0 = time.perf_counter()
        try:
            viewer = view.viewer_section(runs, None, scenario)
            say(f"view: {len(viewer) / 1e6:.2f} MB of HTML ({time.perf_counter() - t0:.1f} s)")
        except view.ViewError as e:
            print(f"coop.plot: no interactive view in the report: {e}", file=sys.stderr)
            viewer = report.ViewMissing(str(e))
            status = EXIT_FAILURE
    else:
        status = EXIT_FAILURE
    path = report.write_report(results_dir, summary, images, None, runs, None, viewer,
                               object_space=True)
    say(f"report: {path}")
    return status


def main(argv=None):
    """Run the command line; return the exit code (0 ok, 2 bad input, 1 other failure)."""
    try:
        args = _parser().parse_args(argv)
    except _Usage as e:
        print(f"coop.plot: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    say = (lambda *a: None) if args.quiet else (lambda *a: print(*a, flush=True))
    results_dir = Path(args.dir)
    start = time.perf_counter()
    if (results_dir / "sweep.csv").is_file():  # a `coop sweep` folder: coop.sweep_figures
        from . import sweep_figures
        patterns = [m for m in args.metrics.split(",") if m] if args.metrics else None
        try:
            return sweep_figures.main(results_dir, say, patterns)
        except ValueError as e:
            print(f"coop.plot: {e}", file=sys.stderr)
            return EXIT_BAD_INPUT
    try:
        summary, scenario, arms, runs = load_folder(results_dir, args.runs)
    except figures.ResultsError as e:
        print(f"coop.plot: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT

    if object_figures.is_object_space(summary):
        try:
            if scenario is None:
                print("coop.plot: the coop extension module is not importable (is PYTHONPATH "
                      "<build>/python?): the torque figures are skipped", file=sys.stderr)
            return _plot_object_space(results_dir, summary, scenario, runs, say)
        except Exception as e:  # noqa: BLE001
            print(f"coop.plot: failed: {type(e).__name__}: {e}", file=sys.stderr)
            return EXIT_FAILURE

    try:
        from . import report, view

        status = EXIT_OK
        if arms is None:
            print("coop.plot: the coop extension module is not importable (is PYTHONPATH "
                  "<build>/python?): the motion sketch and the animation are skipped",
                  file=sys.stderr)
            status = EXIT_FAILURE
        t0 = time.perf_counter()
        animating = None
        if arms is not None and not args.no_animation:
            animating = _start_animation(results_dir, runs, arms)
        images = figures.make_figures(results_dir, runs, arms, jobs=_idle_cpus())
        say(f"figures: {len(images)} PNG + SVG in {results_dir / 'figures'} "
            f"({time.perf_counter() - t0:.1f} s)")
        gif = mp4 = None
        if animating is not None:
            result = animating()
            gif, mp4 = result["gif"], result["mp4"]
            size = gif.stat().st_size / 1e6
            say(f"animation: {gif} ({result['frames']} frames, {result['duration_ms']} ms "
                f"each, {size:.2f} MB)" + (f" and {mp4}" if mp4 else "")
                + f" (ready {time.perf_counter() - t0:.1f} s after the figures began)")
        viewer = None
        if arms is not None:
            t0 = time.perf_counter()
            try:
                viewer = view.viewer_section(runs, arms, scenario)
                say(f"view: {len(viewer) / 1e6:.2f} MB of HTML "
                    f"({time.perf_counter() - t0:.1f} s)")
            except view.ViewError as e:
                print(f"coop.plot: no interactive view in the report: {e}", file=sys.stderr)
                viewer = report.ViewMissing(str(e))
                status = EXIT_FAILURE
        if (results_dir / "analysis.json").is_file():  # `coop analyze --out` the same folder
            from . import analysis_figures
            analysis_figures.write_figures(results_dir)
        path = report.write_report(results_dir, summary, images, gif, runs, mp4, viewer)
        say(f"report: {path} (total {time.perf_counter() - start:.1f} s)")
        return status
    except Exception as e:  # noqa: BLE001
        print(f"coop.plot: failed: {type(e).__name__}: {e}", file=sys.stderr)
        return EXIT_FAILURE


if __name__ == "__main__":
    sys.exit(main())
