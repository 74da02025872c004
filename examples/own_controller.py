"""A control law of one's own, from Python, through coop's results pipeline
(docs/own-controller.md).

    PYTHONPATH=build/python /usr/bin/python3 examples/own_controller.py [SCENARIO] [OUT_DIR]

The law is the one of examples/own_controller.cpp: scheme 2 (the scenario's ``joint_space``
run) plus each wrist sensor's load fed back through the arm's Jacobian, tau_i += J_i^T h_i. It
runs next to the scenario's own ``joint_space`` run; both are written to OUT_DIR as
``coop run --out`` writes a folder, so that ``coop plot OUT_DIR`` draws them side by side.
"""

import sys
from pathlib import Path

import coop

ROOT = Path(__file__).resolve().parents[1]


def load_compensated(scenario, run_name="joint_space"):
    """The law fn(t, q, dq, wrenches) -> tau for a spatial scenario."""
    run = next(r for r in scenario.runs if r.name == run_name)
    scheme_2 = coop.Controller(scenario.controller_setup(), run.controller)
    arms = scenario.arms                       # coop.Arm: jacobian(q_i) is 6 x nq_i at the tip
    joints = [slice(scenario.plant.joint_offset(i), scenario.plant.joint_offset(i) + arm.nq)
              for i, arm in enumerate(arms)]

    def law(t, q, dq, wrenches):
        tau = scheme_2.update(t, q, dq)
        for arm, k, h in zip(arms, joints, wrenches):
            tau[k] += arm.jacobian(q[k]).T @ h  # tau_i += J_i^T h_i
        return tau

    return law


def main(argv):
    scenario = argv[1] if len(argv) > 1 else str(ROOT / "scenarios" / "dual_arm_box.yaml")
    out = argv[2] if len(argv) > 2 else "results/own_controller_py"
    sc = coop.load_scenario(scenario)
    results = coop.run(sc, ["joint_space"], on_failure="keep")
    results.update(coop.run_controller(sc, load_compensated(sc), "load_compensated",
                                       on_failure="keep"))
    coop.write_results(out, results)
    for name, r in results.items():
        health = r["summary"].get("health")
        if r["failed"]:
            print(f"{name}: stopped: {r['failed']}")
        else:
            print(f"{name}: " + ("healthy" if health["ok"] else health["findings"][0]["what"]))
    print(f"wrote {len(results)} run(s) and summary.json to {out}")
    return 0 if not any(r["failed"] for r in results.values()) else 3


if __name__ == "__main__":
    sys.exit(main(sys.argv))
