#!/usr/bin/python3
"""Where the time of `coop plot` goes: each step timed on its own, on one results folder.

Usage (Debian's interpreter, the build's package):

    PYTHONPATH=build/python /usr/bin/python3 bench/plot_speed.py results/paper [--repeat 3]
        [--no-animation] [--profile]

Prints, for each step, the best wall time of ``--repeat`` rounds: reading the folder, each
figure built and saved (PNG and SVG) separately, the animation (GIF, and MP4 when ffmpeg is
installed), the interactive view and the report, then the whole of ``python3 -m coop.plot DIR``
in a fresh interpreter (imports included). Writes into a temporary copy of the folder.
``--profile`` prints the 25 most expensive functions (cumulative) of one full round.
docs/performance.md records the numbers.
"""

import argparse
import cProfile
import os
import pstats
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def _best(fn, repeat):
    best = float("inf")
    value = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        value = fn()
        best = min(best, time.perf_counter() - t0)
    return best, value


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    parser.add_argument("dir", help="results folder written by coop run")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--no-animation", action="store_true")
    parser.add_argument("--profile", action="store_true")
    args = parser.parse_args()

    t0 = time.perf_counter()
    import coop
    from coop import animation, figures, plot, report
    try:
        from coop import view
    except ImportError:  # a coop before the interactive view (to time the old code)
        view = None
    imports = time.perf_counter() - t0

    def load_folder(folder):
        if hasattr(plot, "load_folder"):
            return plot.load_folder(folder)
        summary = figures.load_summary(folder)
        scenario = coop.load_scenario(str(folder / "scenario.yaml"), [])
        return summary, scenario, list(scenario.arms), figures.load_runs(folder, None, summary)

    work = Path(tempfile.mkdtemp(prefix="coop-plot-speed-")) / Path(args.dir).name
    shutil.copytree(args.dir, work, ignore=shutil.ignore_patterns("figures", "*.html"))
    rows = []
    try:
        rows.append(("import coop.figures, animation, view", imports))
        t, (summary, scenario, arms, runs) = _best(lambda: load_folder(work), args.repeat)
        rows.append(("read summary, scenario and CSV files", t))
        t_f = figures.motion_end_time(figures._reference_run(runs))
        steps = [("motion", lambda: figures.motion_figure(runs, arms, t_f=t_f)),
                 ("comparison", lambda: figures.comparison_figure(runs, t_f)),
                 ("tracking", lambda: figures.tracking_figure(runs, t_f))]
        steps += [(f"internal_{name}", (lambda d: lambda: figures.internal_figure(d, t_f))(d))
                  for name, d in runs.items()]
        figures_total = 0.0
        for stem, build in steps:
            t_build, fig = _best(build, args.repeat)
            t_save, _ = _best(lambda: figures.save_figure(fig, work, stem), args.repeat)
            rows.append((f"figure {stem}: build / save PNG+SVG", (t_build, t_save)))
            figures_total += t_build + t_save
        t, images = _best(lambda: figures.make_figures(work, runs, arms), args.repeat)
        rows.append(("figures.make_figures (all figures)", t))
        gif = mp4 = None
        if not args.no_animation:
            t, result = _best(lambda: animation.write_animation(work, runs, arms), args.repeat)
            gif, mp4 = result["gif"], result["mp4"]
            rows.append((f"animation ({result['frames']} frames, GIF"
                         + (" + MP4)" if mp4 else ")"), t))
            t, _ = _best(lambda: animation.write_animation(work, runs, arms, mp4=False),
                         args.repeat)
            rows.append(("animation, GIF only", t))
        extra = {}
        if view is not None:
            t, section = _best(lambda: view.viewer_section(runs, arms, scenario), args.repeat)
            rows.append((f"interactive view ({len(section) / 1e6:.2f} MB of HTML)", t))
            extra["viewer"] = section
        t, path = _best(lambda: report.write_report(work, summary, images, gif, runs, mp4,
                                                    **extra), args.repeat)
        rows.append((f"report.html ({path.stat().st_size / 1e6:.2f} MB)", t))

        env = dict(os.environ, MPLBACKEND="Agg")
        for label, extra in (("python3 -m coop.plot DIR --no-animation", ["--no-animation"]),
                             ("python3 -m coop.plot DIR", [])):
            if extra == [] and args.no_animation:
                continue
            t, _ = _best(lambda: subprocess.run(
                [sys.executable, "-m", "coop.plot", str(work), "--quiet", *extra], env=env,
                check=True), args.repeat)
            rows.append((label + " (whole command)", t))

        width = max(len(r[0]) for r in rows)
        print(f"results folder: {args.dir} ({len(runs)} runs, "
              f"{len(next(iter(runs.values())).t)} samples each); best of {args.repeat}")
        for label, value in rows:
            if isinstance(value, tuple):
                text = " / ".join(f"{v:6.3f} s" for v in value)
            else:
                text = f"{value:6.3f} s"
            print(f"  {label:<{width}}  {text}")
        print(f"  {'sum of the figures, built and saved':<{width}}  {figures_total:6.3f} s")

        if args.profile:
            prof = cProfile.Profile()
            prof.enable()
            figures.make_figures(work, runs, arms)
            if not args.no_animation:
                animation.write_animation(work, runs, arms)
            prof.disable()
            pstats.Stats(prof).sort_stats("cumulative").print_stats(25)
    finally:
        shutil.rmtree(work.parent, ignore_errors=True)


if __name__ == "__main__":
    main()
