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
from .results import Results, run, write_results  # noqa: F401
from .sweep import read_sweep_table, sweep  # noqa: F401
