"""Figures of a spatial run folder (object-space form, docs/output.md) until `coop plot` draws
them: the internal force in the object frame and the tracking errors of every run.

    /usr/bin/python3 examples/plot_dual_arm_box.py results/dual_arm_box docs/figures/dual_arm_box.png
"""

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main(folder, out):
    folder = Path(folder)
    summary = json.loads((folder / "summary.json").read_text())
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8), constrained_layout=True)
    for name in summary["runs"]:
        data = np.genfromtxt(folder / f"{name}.csv", delimiter=",", names=True)
        t = data["t"]
        style = "--" if name.endswith("_ff") else "-"
        axes[0].plot(t, data["h_r_obj_fx"], style, label=name)
        axes[1].plot(t, 1e3 * data["e_p_o"], style, label=name)
        axes[2].plot(t, np.degrees(data["e_R_o"]), style, label=name)
    axes[0].set(xlabel="t [s]", ylabel="N", title="internal force $h_r$ along the box's x axis")
    axes[1].set(xlabel="t [s]", ylabel="mm", title="position error $|\\bar p_o - p_o|$")
    axes[2].set(xlabel="t [s]", ylabel="deg", title="orientation error (log map)")
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[1].legend(fontsize=7)
    fig.suptitle("scenarios/dual_arm_box.yaml: two Pandas carry a 3 kg box (dashed: weight "
                 "feed-forward)", fontsize=10)
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main(*sys.argv[1:3])
