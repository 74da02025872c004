"""The helper scripts of scripts/ on every form."""

import os
import subprocess
import sys

from support import COOP, ROOT


def test_sampled_gains_runs_on_a_spatial_scenario():
    """scripts/sampled_gains.py on dual_arm_box (object-space summaries, no h_r_final): each pair
    is printed with its first internal wrench at T, and the best pair is one without health
    findings (the 1 ms period with the gains halved is the scenario's own, stable)."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    proc = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "sampled_gains.py"), "--coop", str(COOP),
         "--scenario", str(ROOT / "scenarios" / "dual_arm_box.yaml"), "--run", "joint_space",
         "--set", "simulation.duration=0.05", "--kp-scales", "1", "0.5", "--kd-scales", "1"],
        capture_output=True, text=True, timeout=600, env=env)
    assert proc.returncode == 0, proc.stderr
    lines = [ln for ln in proc.stdout.splitlines() if "K_P×" in ln]
    assert len(lines) == 3, proc.stdout  # two pairs and the best
    assert all("h_r(T) = (" in ln for ln in lines[:2]), proc.stdout
    assert lines[2].lstrip().startswith("best: K_P×1, K_D×1"), proc.stdout
