"""Animation of the two arms carrying the object: one GIF (Pillow), and an MP4 if ffmpeg exists.

The selected runs are drawn side by side (one panel per run, at most five per row), above a
growing plot of the internal force h_r,x of every run, at real-time speed.
"""

import math
import os
import shutil
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
from matplotlib.animation import FFMpegWriter  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.transforms import Bbox  # noqa: E402
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.colors import LinearSegmentedColormap, Normalize  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from PIL import Image  # noqa: E402

from . import figures  # noqa: E402

FPS = 25
"""Frames per second of sim time (real-time playback); 25 fps = 4 cs per GIF frame."""

FORCE_CMAP = LinearSegmentedColormap.from_list(
    "coop_force", ["#2166ac", "#4d4d4d", "#b2182b"])
"""Object colour by internal force f_x: blue = compression, grey = 0, red = tension."""


def frame_times(duration, fps=FPS):
    """Frame times [s]: 0, 1/fps, ... up to ``duration`` inclusive, ndarray (n,)."""
    count = int(np.floor(duration * fps + 1e-9)) + 1
    return np.arange(count) / float(fps)


def frame_indices(t, times):
    """Index of the sample of ``t`` (n,) [s] nearest to each of ``times`` (m,) [s]."""
    idx = np.clip(np.searchsorted(t, times), 1, len(t) - 1)
    left = t[idx - 1]
    right = t[idx]
    return np.where(times - left <= right - times, idx - 1, idx)


_OVERLAP_PAD = 4.0
"""Pixels around the moving artists' region within which a later artist is redrawn per frame
(anti-aliasing reaches about one pixel beyond an artist's extent)."""

PANELS_PER_ROW = 5
"""Arm panels per row; more runs wrap to further rows."""


class ArmsAnimation:
    """Figure and artists of the animation; :meth:`update` moves them to frame k.

    Args:
        runs: dict run name -> :class:`coop.figures.RunData` on one output grid (a run that
            stopped early holds its last sample from then on).
        arms: ``Scenario.arms`` (``coop.ArmModel``), in CSV order.
        fps: frames per second of sim time.
        size: (width, height) [in]: the figure's width, and twice the height of the force plot;
            the panels' height follows from the width and the drawing's aspect ratio.
        dpi: pixels per inch.
        kinematics: ``f(arm, q) -> ndarray (nq+1, 2)``; default ``coop.joint_positions``.
    """

    def __init__(self, runs, arms, fps=FPS, size=(9.6, 4.6), dpi=80, kinematics=None):
        self.runs = list(runs.values())
        self.arms = list(arms)
        self.fps = fps
        horizon = max(d.t_end for d in self.runs)
        self.times = frame_times(horizon, fps)
        self.indices = [frame_indices(d.t, self.times) for d in self.runs]
        self.frames = [figures.arm_geometry(self.arms, d, idx, kinematics)
                       for d, idx in zip(self.runs, self.indices)]
        fx_all = np.concatenate([d["h_r_fx"] for d in self.runs])
        span = max(1e-9, float(np.max(np.abs(fx_all))))
        self.norm = Normalize(-span, span)
        labels = figures.run_labels(self.runs)

        n = len(self.runs)
        cols = min(n, PANELS_PER_ROW)
        rows = math.ceil(n / cols)
        lo, hi = self._limits()
        # Panel height [in]: the equal-aspect drawing at the panel's width, plus its title.
        panel = size[0] / cols * (hi[1] - lo[1]) / (hi[0] - lo[0]) + 0.3
        force = size[1] / 2
        self.fig = Figure(figsize=(size[0], rows * panel + force + 0.4), dpi=dpi,
                          layout="constrained")
        FigureCanvasAgg(self.fig)
        spec = self.fig.add_gridspec(rows + 1, cols, height_ratios=[panel] * rows + [force])
        self.arm_artists = []
        self.obj_artists = []
        self.text_artists = []
        for j, (data, frames) in enumerate(zip(self.runs, self.frames)):
            ax = self.fig.add_subplot(spec[j // cols, j % cols])
            for arm in self.arms:
                figures.draw_base(ax, np.asarray(arm.base, dtype=float), size=0.035)
            ax.plot(data["p_a_ref_x"], data["p_a_ref_y"], color="0.55", lw=0.8,
                    ls=(0, (3, 2)), zorder=2)
            self.arm_artists.append(figures.draw_arms(ax, frames[0], "0.2", lw=2.6,
                                                      joint_size=3.5, zorder=4))
            seg = figures.object_segment(frames[0])
            (obj,) = ax.plot(seg[:, 0], seg[:, 1], lw=6, solid_capstyle="butt", zorder=5)
            self.obj_artists.append(obj)
            ax.set_xlim(lo[0], hi[0])
            ax.set_ylim(lo[1], hi[1])
            ax.set_aspect("equal")
            ax.set_anchor("S")
            ax.set_xticks([])
            ax.set_yticks([])
            for side in ax.spines.values():
                side.set_color(data.colour)
                side.set_linewidth(1.5)
            ax.set_title(labels[data.name] if cols <= 3 else data.name,
                         fontsize=9 if cols <= 3 else 7, color=data.colour)
            text = ax.text(0.5, 0.42, "", transform=ax.transAxes, ha="center", va="center",
                           fontsize=7.5 if cols <= 3 else 6, family="monospace", color="0.1",
                           multialignment="left")
            text.set_in_layout(False)
            self.text_artists.append(text)

        self.ax_f = self.fig.add_subplot(spec[rows, :])
        self.force_lines = []
        for data in self.runs:
            (line,) = self.ax_f.plot([], [], color=data.colour, lw=1.4, label=labels[data.name])
            self.force_lines.append(line)
        pad = 0.08 * (float(fx_all.max()) - float(fx_all.min()) or 1.0)
        self.ax_f.set_xlim(0.0, horizon)
        self.ax_f.set_ylim(float(fx_all.min()) - pad, float(fx_all.max()) + pad)
        self.ax_f.axhline(0.0, color="0.6", lw=0.6)
        self.ax_f.grid(True, alpha=0.3)
        self.ax_f.set_xlabel("time $t$ [s]")
        self.ax_f.set_ylabel("internal force $f_x$ [N]")
        self.ax_f.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7,
                         frameon=False, ncols=math.ceil(n / 8))
        self.cursor = self.ax_f.axvline(0.0, color="0.3", lw=0.8, ls=":")
        self.title = self.fig.suptitle("", fontsize=10, family="monospace")
        self.fig.text(0.995, 0.005, "object colour: blue = compression, red = tension",
                      ha="right", va="bottom", fontsize=7, color="0.35")
        self.update(0)
        figures.fit_to_canvas(self.fig)
        self.fig.set_layout_engine("none")
        self._per_frame = self._per_frame_artists()
        for artist, _ in self._per_frame:
            artist.set_animated(True)
        self._background = None

    def _limits(self, pad=0.05):
        pts = np.vstack([p for frames in self.frames for frame in frames for p in frame]
                        + [np.asarray(a.base, dtype=float)[None, :2] for a in self.arms])
        lo = pts.min(axis=0) - pad
        hi = pts.max(axis=0) + pad
        lo[1] = min(lo[1], pts[:, 1].min() - 0.06)
        hi[1] += 0.02
        return lo, hi

    def __len__(self):
        return len(self.times)

    def update(self, k):
        """Move every artist to frame ``k`` (0 <= k < len(self))."""
        t = self.times[k]
        self.title.set_text(f"t = {t:5.2f} s   two arms carrying the object, real time")
        for j, data in enumerate(self.runs):
            i = int(self.indices[j][k])
            frame = self.frames[j][k]
            for line, pts in zip(self.arm_artists[j], frame):
                line.set_data(pts[:, 0], pts[:, 1])
            seg = figures.object_segment(frame)
            fx, fy, m = (float(data[c][i]) for c in figures.H_R_COLUMNS)
            self.obj_artists[j].set_data(seg[:, 0], seg[:, 1])
            self.obj_artists[j].set_color(FORCE_CMAP(self.norm(fx)))
            text = f"h_r  fx {fx:+7.2f} N\n     fy {fy:+7.2f} N\n      m {m:+7.2f} N\u00b7m"
            if data.partial and t > data.t_end:
                text += "\nstopped early"
            self.text_artists[j].set_text(text)
            self.force_lines[j].set_data(data.t[: i + 1], data["h_r_fx"][: i + 1])
        self.cursor.set_xdata([t, t])

    def _moving(self):
        """The artists :meth:`update` changes."""
        moving = [line for lines in self.arm_artists for line in lines]
        moving += self.obj_artists + self.text_artists + self.force_lines
        return moving + [self.cursor, self.title]

    def _per_frame_artists(self):
        """``(artist, parent)`` pairs redrawn on every frame, in drawing order.

        In each axes (and in the figure), the artists :meth:`update` changes and every artist
        drawn after the first of them in the parent's order (zorder, then insertion), so that
        a frame composed over the static background is the full drawing, pixel for pixel.
        """
        moving = set(map(id, self._moving()))
        renderer = self.fig.canvas.get_renderer()
        out = []
        for parent in self.fig.axes + [self.fig]:
            children = [a for a in parent.get_children()
                        if a is not parent.patch and not isinstance(a, Axes)]
            order = sorted(children, key=lambda a: a.get_zorder())
            first = next((i for i, a in enumerate(order) if id(a) in moving), None)
            if first is None:
                continue
            # Where the moving artists can draw: their axes (lines are clipped to it) and the
            # extent of those not clipped (texts); an artist drawn later that stays clear of
            # it (a title above the axes, a legend beside it) can stay in the background.
            boxes = [parent.bbox] if isinstance(parent, Axes) else []
            boxes += [a.get_window_extent(renderer) for a in order[first:]
                      if id(a) in moving and not (a.get_clip_on() and a.get_clip_box()
                                                  is not None)]
            region = Bbox.union(boxes).padded(_OVERLAP_PAD)
            for a in order[first:]:
                if not a.get_visible():
                    continue
                if id(a) in moving or a.get_window_extent(renderer).overlaps(region):
                    out.append((a, parent))
        return out

    def _draw_frame(self):
        """Draw the current state: the static background (drawn once per canvas size), then
        the per-frame artists over it (:meth:`_per_frame_artists`)."""
        canvas = self.fig.canvas
        size = tuple(self.fig.bbox.size)
        if self._background is None or self._background[0] != size:
            canvas.draw()
            self._background = (size, canvas.copy_from_bbox(self.fig.bbox))
        canvas.restore_region(self._background[1])
        renderer = canvas.get_renderer()
        for artist, _ in self._per_frame:
            artist.draw(renderer)

    def render(self, k):
        """Draw frame ``k``; return it as an RGB :class:`PIL.Image.Image`."""
        self.update(k)
        self._draw_frame()
        return self.image()

    def image(self):
        """The last drawn frame as an RGB :class:`PIL.Image.Image`."""
        return Image.frombuffer("RGBA", self.fig.canvas.get_width_height(),
                                self.fig.canvas.buffer_rgba(), "raw", "RGBA", 0, 1
                                ).convert("RGB")


class _CanvasWriter(FFMpegWriter):
    """``FFMpegWriter`` fed with the canvas as last drawn, instead of drawing the figure again
    (``grab_frame`` is a full ``savefig``). Same ffmpeg arguments and frame size."""

    def write_canvas(self):
        """Send the figure's canvas (RGBA, as drawn) to ffmpeg as the next frame."""
        self._proc.stdin.write(bytes(self.fig.canvas.buffer_rgba()))


def _palette(anim, colours):
    samples = [anim.render(k) for k in np.linspace(0, len(anim) - 1, 4).astype(int)]
    w, h = samples[0].size
    montage = Image.new("RGB", (w, h * len(samples)))
    for i, im in enumerate(samples):
        montage.paste(im, (0, i * h))
    palette = montage.quantize(colors=colours, method=Image.Quantize.MEDIANCUT,
                               dither=Image.Dither.NONE)
    entries = np.array(palette.getpalette()[: 3 * colours], dtype=np.uint8).reshape(-1, 3)
    entries[np.all(entries >= 246, axis=1)] = 255
    palette.putpalette(entries.ravel().tolist())
    return palette


def write_animation(results_dir, runs, arms, fps=FPS, mp4=None, colours=96, kinematics=None,
                    stem="animation"):
    """Write ``results_dir/figures/<stem>.gif`` (and ``<stem>.mp4`` when ffmpeg is available).

    Args:
        results_dir: results folder.
        runs: dict run name -> :class:`coop.figures.RunData`, drawn side by side.
        arms: ``Scenario.arms``.
        fps: frames per second of sim time; the GIF frame duration is 1000/fps ms.
        mp4: write an MP4 too; default: if ``shutil.which("ffmpeg")``.
        colours: size of the GIF's global palette.
        kinematics: ``f(arm, q) -> ndarray (nq+1, 2)``; default ``coop.joint_positions``.
        stem: file name without extension.

    Each frame is drawn once, over a background drawn once (:meth:`ArmsAnimation.render`); the
    same RGBA pixels go to ffmpeg and, quantized to the global palette, to the GIF.

    Returns:
        dict with "gif" (Path), "mp4" (Path or None), "frames" (int), "duration_ms" (int).
    """
    out_dir = Path(results_dir) / "figures"
    out_dir.mkdir(parents=True, exist_ok=True)
    anim = ArmsAnimation(runs, arms, fps=fps, kinematics=kinematics)
    mp4 = shutil.which("ffmpeg") is not None if mp4 is None else mp4
    palette = _palette(anim, colours)
    duration = int(round(1000.0 / fps))

    mp4_path = out_dir / f"{stem}.mp4" if mp4 else None
    writer = None
    mp4_tmp = out_dir / f".{stem}.tmp.mp4"
    if mp4:
        writer = _CanvasWriter(fps=fps, codec="h264", bitrate=-1,
                               extra_args=["-pix_fmt", "yuv420p", "-crf", "26"])
        writer.setup(anim.fig, str(mp4_tmp), dpi=anim.fig.dpi)
    frames = []
    try:
        for k in range(len(anim)):
            image = anim.render(k)
            if writer is not None:
                writer.write_canvas()
            frames.append(image.quantize(palette=palette, dither=Image.Dither.NONE))
    finally:
        if writer is not None:
            writer.finish()
    if mp4:
        os.replace(mp4_tmp, mp4_path)

    gif_path = out_dir / f"{stem}.gif"
    gif_tmp = out_dir / f".{stem}.tmp.gif"
    frames[0].save(gif_tmp, format="GIF", save_all=True, append_images=frames[1:],
                   duration=duration, loop=0, optimize=False, disposal=1)
    os.replace(gif_tmp, gif_path)
    return {"gif": gif_path, "mp4": mp4_path, "frames": len(frames), "duration_ms": duration}


__all__ = ["FPS", "FORCE_CMAP", "frame_times", "frame_indices", "ArmsAnimation",
           "write_animation"]
