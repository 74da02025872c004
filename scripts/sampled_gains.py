#!/usr/bin/env python3
"""Gains for sampled (zero-order-hold) control of a scenario's runs, measured.

For each run of the scenario (default scenarios/paper.yaml; any form), scales its K_P by a and
K_D by b on a grid, runs `coop run` with simulation.control_period = PERIOD, and prints every
pair with its outcome (tracking error, the first internal wrench at T, the health findings, or
the failure). It then names, per run, the pair without health findings with the smallest
tracking RMS.

    PYTHONPATH=build/python /usr/bin/python3 scripts/sampled_gains.py [--period 0.001]
        [--scenario FILE] [--run NAME ...] [--set KEY=VALUE ...] [--kp-scales 1 0.5 ...]
        [--kd-scales 0.5 0.2 ...]
"""
import argparse
import json
import pathlib
import subprocess
import tempfile

import coop

ROOT = pathlib.Path(__file__).resolve().parent.parent
KP_SCALES = [1.0, 0.5, 0.2, 0.1, 0.05]
KD_SCALES = [0.5, 0.2, 0.1, 0.05, 0.04, 0.02, 0.01]


def run(cli, scenario, name, kp, kd, period, out, extra_sets=()):
    sets = [*extra_sets, f"simulation.control_period={period}",
            "runs.{}.kp=[{}]".format(name, ",".join(f"{v:g}" for v in kp)),
            "runs.{}.kd=[{}]".format(name, ",".join(f"{v:g}" for v in kd))]
    cmd = [cli, "run", str(scenario), "--run", name, "--out", str(out)]
    for s in sets:
        cmd += ["--set", s]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    summary = json.loads((out / "summary.json").read_text())
    if proc.returncode != 0 or name not in summary["runs"]:
        return None, summary.get("failed", {}).get(name, proc.stderr.strip())
    return summary["runs"][name], None


def internal_wrench_at_end(summary):
    """The name and the value at T of a run summary's first internal wrench: h_r_final in the
    paper's two-arm form, else internal_wrenches' first entry (docs/output.md)."""
    if "h_r_final" in summary:
        return "h_r", summary["h_r_final"]
    name, w = next(iter(summary["internal_wrenches"].items()))
    return name, w["final"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--coop", default=str(ROOT / "build/bin/coop"))
    parser.add_argument("--scenario", default=str(ROOT / "scenarios/paper.yaml"))
    parser.add_argument("--period", type=float, default=1e-3)
    parser.add_argument("--run", action="append", help="only these runs (default: every run)")
    parser.add_argument("--set", action="append", default=[], help="a --set for every run")
    parser.add_argument("--kp-scales", type=float, nargs="+", default=KP_SCALES)
    parser.add_argument("--kd-scales", type=float, nargs="+", default=KD_SCALES)
    args = parser.parse_args()
    sc = coop.load_scenario(args.scenario)
    with tempfile.TemporaryDirectory() as tmp:
        for spec in sc.runs:
            if args.run and spec.name not in args.run:
                continue
            kp0 = list(spec.controller.kp)
            kd0 = list(spec.controller.kd)
            print(f"\n{spec.name}: paper K_P = {kp0}, K_D = {kd0}, period {args.period:g} s")
            best = None
            for a in args.kp_scales:
                for b in args.kd_scales:
                    out = pathlib.Path(tmp) / f"{spec.name}_{a}_{b}"
                    s, failure = run(args.coop, args.scenario, spec.name,
                                     [a * v for v in kp0], [b * v for v in kd0], args.period, out,
                                     args.set)
                    if s is None:
                        print(f"  K_P×{a:<5g} K_D×{b:<5g} fails: {failure.splitlines()[-1][:90]}")
                        continue
                    name, h = internal_wrench_at_end(s)
                    findings = [f["code"] for f in s.get("health", {}).get("findings", [])]
                    print(f"  K_P×{a:<5g} K_D×{b:<5g} tracking rms {s['tracking_error_rms']*1e3:.3f} mm"
                          f" max {s['tracking_error_max']*1e3:.3f} mm, {name}(T) = "
                          f"({', '.join(f'{v:.4g}' for v in h)})"
                          + (f", health: {' '.join(findings)}" if findings else ""))
                    if findings:
                        continue
                    if best is None or s["tracking_error_rms"] < best[2]["tracking_error_rms"]:
                        best = (a, b, s)
            if best:
                a, b, s = best
                print(f"  best: K_P×{a:g}, K_D×{b:g}: K_P = {[a * v for v in kp0]}, "
                      f"K_D = {[b * v for v in kd0]}")


if __name__ == "__main__":
    main()
