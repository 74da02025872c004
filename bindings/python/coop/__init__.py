"""coop: control and simulation of cooperative multi-arm robot systems.

The compiled core (``coop._coop``) exposes the library: arm kinematics and dynamics, the
elastic object, the cooperative formulation (virtual sticks, grasp matrices, task variables),
kinematic inversion, the controllers and the simulator, and scenario files. Arrays are numpy
arrays in SI units; stacked joint vectors are (q_1, q_2, ...). ``coop.run`` and
``coop.write_results`` (module ``coop.results``) simulate whole scenarios and write results
folders; ``coop.figures`` draws them. docs/python.md describes the API.

Quick start::

    import coop
    sc = coop.load_scenario("scenarios/paper.yaml")
    res = coop.run(sc, ["joint_space"])
    h_r_fx = res["joint_space"]["signals"]["h_r_fx"]
    h_r_T = res["joint_space"]["summary"]["h_r_final"]
    coop.write_results("/tmp/paper", res)
"""

from ._coop import *  # noqa: F401,F403
from ._coop import __version__  # noqa: F401
from .results import Results, run, run_controller, write_results  # noqa: F401
from .sweep import read_sweep_table, sweep  # noqa: F401
from .analysis import analyze  # noqa: F401


def write_view(results_dir, out=None, runs=None):
    """Write the interactive 3D view of a results folder: one HTML page that opens offline.

    ``out`` defaults to ``results_dir/view.html``; ``runs`` selects run names (default all).
    Returns the page's Path. Same as ``coop view DIR [--out FILE]``; see :mod:`coop.view`.
    """
    from .view import write_view as _write_view
    return _write_view(results_dir, out, runs)
