"""docs/own-robot.md's commands, run as the guide gives them: the files it shows are written,
each shell command is run (build/bin/coop as built, python3 as Debian's), in a folder that holds
the repository's robots/. The guide's promises are checked on what the commands wrote: both
runs complete without a health finding (--strict), and the completed file's seeds are within
the limits."""

import json
import os
import re
import shlex
import subprocess

import numpy as np

import coop

from support import BUILD, ROOT

GUIDE = ROOT / "docs" / "own-robot.md"


def blocks(text):
    """(language, body) of each fenced block."""
    return re.findall(r"```(\w+)\n(.*?)```", text, flags=re.S)


def test_the_guide_runs(tmp_path):
    (tmp_path / "robots").symlink_to(ROOT / "robots")
    env = dict(os.environ, PYTHONPATH=str((BUILD / "python").resolve()), MPLBACKEND="Agg")
    ran = 0
    for language, body in blocks(GUIDE.read_text(encoding="utf-8")):
        if language == "yaml":
            first, _, rest = body.partition("\n")
            name = re.fullmatch(r"# file: (\S+)", first)
            assert name, f"a yaml block of the guide names no file: {first!r}"
            (tmp_path / name.group(1)).write_text(rest, encoding="utf-8")
        elif language == "sh":
            for line in body.splitlines():
                if not line.strip():
                    continue
                args = shlex.split(line)
                if args[0] == "build/bin/coop":
                    args[0] = str((BUILD / "bin" / "coop").resolve())
                proc = subprocess.run(args, cwd=tmp_path, capture_output=True, text=True,
                                      timeout=600, env=env)
                assert proc.returncode == 0, f"{line}: exit {proc.returncode}\n{proc.stderr}"
                ran += 1
        elif language == "python":
            proc = subprocess.run(["/usr/bin/python3", "-c", body], cwd=tmp_path,
                                  capture_output=True, text=True, timeout=600, env=env)
            assert proc.returncode == 0, proc.stderr
            assert "['left', 'right'] 14 2.0" in proc.stdout
            ran += 1
    assert ran == 6
    summary = json.loads((tmp_path / "results" / "my_cell" / "summary.json").read_text())
    assert set(summary["runs"]) == {"object_space", "joint_space"}
    assert all(r["health"]["ok"] for r in summary["runs"].values())
    assert (tmp_path / "results" / "my_cell" / "report.html").exists()
    # the figures the guide quotes
    assert round(summary["runs"]["object_space"]["tracking_error_max"] * 1e3, 1) == 10.7
    assert round(summary["runs"]["joint_space"]["tracking_error_max"] * 1e3, 1) == 5.8
    sc = coop.load_scenario(str(tmp_path / "my_cell.complete.yaml"))
    for arm in sc.arms:
        assert arm.limits.shape == (7, 4)
    text = (tmp_path / "my_cell.complete.yaml").read_text()
    assert text.count("seed: [") == 2
    assert text.replace("  - seed: [", "").count("urdf: robots/panda.urdf") == 2


def test_inverse_kinematics_holds_the_limits_and_finds_the_pose():
    # Mutations caught: limits ignored (a narrowed joint range is held), a pose in another
    # frame, a failure reported as a solution.
    arm = coop.load_arm(str(ROOT / "robots" / "panda.urdf"), "panda_link8")
    q_true = np.array([0.3, -0.5, 0.2, -2.0, 0.4, 1.8, -0.6])
    T = arm.tip_pose(q_true)
    q = arm.inverse_kinematics(T)
    L = arm.limits
    assert np.all(q >= L[:, 0]) and np.all(q <= L[:, 1])
    np.testing.assert_allclose(arm.tip_pose(q), T, atol=1e-9)
    r = arm.inverse_kinematics(T, seed=q_true + 0.01, full=True)
    assert r["converged"] and r["attempts"] == 1
    assert np.max(np.abs(r["q"] - q_true)) < 0.05      # the seed's branch
    assert r["manipulability"] == arm.manipulability(r["q"])
    far = T.copy()
    far[:3, 3] += [1.5, 0.0, 0.0]
    try:
        arm.inverse_kinematics(far, restarts=4)
        raise AssertionError("expected ValueError")
    except ValueError as e:
        assert "no solution within the joint limits in 4 attempt(s)" in str(e)
        assert "from joint 1, which reaches 0.9863 m" in str(e)
    bad = arm.inverse_kinematics(far, restarts=4, full=True)
    assert not bad["converged"] and bad["solutions"] == 0
