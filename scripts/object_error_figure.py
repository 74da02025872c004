#!/usr/bin/python3
"""The README's object-error figure: h_r at the horizon against the actual object length, one line
per scheme, from a folder written by `coop sweep scenarios/sweeps/object_error.yaml --out DIR`.

    scripts/object_error_figure.py DIR [OUT.png]     (default docs/figures/object_error.png)

Needs the coop Python package on PYTHONPATH (build/python) and Debian's matplotlib.
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import coop  # noqa: E402


def main(folder, out):
    table = coop.read_sweep_table(folder)
    fig, axes = plt.subplots(1, 2, figsize=(9.0, 3.4), constrained_layout=True)
    # Schemes 1 and 3 both stay at zero: distinct markers and line styles keep both visible.
    styles = [("o", "--", 6), ("s", "-", 3), ("^", ":", 4)]
    for k, run in enumerate(dict.fromkeys(table["run"])):
        rows = table[table["run"] == run]
        length_mm = 1e3 * np.asarray(rows["object.length"], dtype=float)
        marker, line, size = styles[k % len(styles)]
        for ax, metric in zip(axes, ("h_r_fx_T", "h_r_m_T")):
            ax.plot(length_mm, rows[metric], marker=marker, ls=line, ms=size, mfc="none",
                    label=run)
    for ax, what in zip(axes, ("internal force f_r,x at T [N]", "internal moment m_r at T [N m]")):
        ax.axvline(200.0, color="0.6", lw=0.8, ls="--")
        ax.set_xlabel("actual object length [mm]")
        ax.set_ylabel(what)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle("Internal wrench at T = 4 s against the actual object length; the controllers "
                 "assume 200 mm")
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2] if len(sys.argv) == 3 else "docs/figures/object_error.png")
