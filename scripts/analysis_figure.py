#!/usr/bin/python3
"""The README's eigenvalue figure: the closed loop's eigenvalues in the complex plane, one panel
per scheme, from a folder written by `coop analyze scenarios/paper.yaml --out DIR`.

    scripts/analysis_figure.py DIR [OUT.png]     (default docs/figures/analysis_eigenvalues.png)

It draws the figure that `coop analyze --plot` writes to DIR/figures/analysis_eigenvalues.png
(coop.analysis_figures.eigenvalue_figure). Needs the coop Python package on PYTHONPATH
(build/python) and Debian's matplotlib.
"""
import os
import sys
from pathlib import Path

from coop import analysis_figures


def main(folder, out):
    fig = analysis_figures.eigenvalue_figure(analysis_figures.load_analysis(folder))
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name("." + out.name + ".tmp")
    fig.savefig(tmp, format="png", dpi=120, metadata={"Software": "coop.analysis_figures"})
    os.replace(tmp, out)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    default = Path(__file__).resolve().parents[1] / "docs" / "figures" / "analysis_eigenvalues.png"
    sys.exit(main(Path(sys.argv[1]), Path(sys.argv[2]) if len(sys.argv) == 3 else default))
