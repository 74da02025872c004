#!/usr/bin/python3
"""Markdown tables from coop_bench's JSON output (stdlib only).

    bin/coop_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
        --benchmark_out=bench.json --benchmark_out_format=json
    python3 bench/ratios.py bench.json

Times are CPU time per call by default (--time real for wall-clock time): on a shared machine
the wall-clock time includes preemption by other processes.

Benchmarks named BM_<Quantity>/<library> (library coop, kdl, kdl_rne, mujoco) are paired by
quantity; ratios are other/coop (> 1: coop is faster). Uses the median aggregate when present
(else the single run). Also prints the scaling benchmarks (BM_Scaling*/<library>/<n>) with a
log-log slope, a least-squares line t = a + b n (b: time per joint) and benchmark's own BigO fit,
and the case-study runs with their counters.

Issue 10's absolute targets (BM_ClosedLoopRhs/dual_arm_box ≤ 5 µs, BM_DualArmBoxRun ≤ 100 ms of
integration, the paper's three Radau runs ≤ 10 ms) are printed as measured and divided by the
machine factor: this run's KDL and MuJoCo Panda forward dynamics (BM_Arm7ForwardDynamics/kdl,
/mujoco, wall time) over their idle-machine figures, an estimate of the idle machine's times on a
shared one whose speed changes by the hour.

Spatial chains (bench/bench_chain.cpp, issue 9): BM_Arm7<Quantity>/<library> (the 7-joint
Panda; coop's forward dynamics also as BM_Arm7ForwardDynamicsABA/coop) against the issue's
targets (KDL / coop >= 10, MuJoCo / coop >= 2), and BM_Paper3RForwardDynamics/{planar, chain,
chain_aba} (the paper's 3R arm through the planar code and through ChainModel<Planar>) against
the planar figure of docs/performance.md (--planar-reference, ns) and within the run.
"""

import argparse
import json
import math
import statistics
import sys
from collections import OrderedDict

TO_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
LIBS = ["coop", "coop_aba", "kdl", "kdl_rne", "mujoco"]
LIB_TITLE = {"coop": "coop", "coop_aba": "coop (ABA)", "kdl": "KDL", "kdl_rne": "KDL (RNE)",
             "mujoco": "MuJoCo"}
# Benchmarks with their own tables (bench_chain.cpp).
CHAIN_PREFIXES = ("BM_Arm7", "BM_Paper3R")
PLANAR_LIBS = ["planar", "chain", "chain_aba"]
# Issue 9's targets for the 7-joint arm: other / coop at least this.
TARGETS = {"kdl": 10.0, "kdl_rne": 10.0, "mujoco": 2.0}
# The paper arm's forward dynamics in docs/performance.md ("Per call, paper arm (3R)"), ns.
PLANAR_REFERENCE_NS = 137.0


def load(path):
    with open(path) if path != "-" else sys.stdin as f:
        data = json.load(f)
    runs = OrderedDict()  # run_name -> entry (median preferred)
    bigo = OrderedDict()
    for b in data.get("benchmarks", []):
        name = b.get("run_name", b["name"])
        agg = b.get("aggregate_name")
        if agg in ("BigO", "RMS"):
            bigo.setdefault(b["name"].rsplit("_", 1)[0], {})[agg] = b
            continue
        if b.get("run_type") == "aggregate" and agg != "median":
            continue
        if agg == "median" or name not in runs:
            runs[name] = b
    return data.get("context", {}), runs, bigo


TIME_KEY = "cpu_time"  # --time: cpu (default, robust on a loaded machine) or real


def ns(b, key=None):
    return b[key or TIME_KEY] * TO_NS[b.get("time_unit", "ns")]


def fmt_ns(x):
    return f"{x:,.1f}" if x < 1e4 else f"{x:,.0f}"


def ratio_table(runs):
    groups = OrderedDict()
    for name, b in runs.items():
        parts = name.split("/")
        if len(parts) != 2 or parts[1] not in LIBS or name.startswith(CHAIN_PREFIXES):
            continue
        groups.setdefault(parts[0], {})[parts[1]] = ns(b)
    if not groups:
        return
    print(f"### coop vs KDL vs MuJoCo: median ns per call ({TIME_KEY}) and ratios\n")
    print("| quantity | coop ns | KDL ns | MuJoCo ns | KDL / coop | MuJoCo / coop |")
    print("|---|---:|---:|---:|---:|---:|")
    for q, libs in groups.items():
        c = libs.get("coop")
        for kdl_key in [k for k in ("kdl", "kdl_rne") if k in libs] or [None]:
            k = libs.get(kdl_key) if kdl_key else None
            m = libs.get("mujoco") if kdl_key != "kdl_rne" else None
            label = q.removeprefix("BM_") + (" (KDL: one RNE pass)" if kdl_key == "kdl_rne" else "")
            cells = [fmt_ns(c) if c else "–", fmt_ns(k) if k else "–", fmt_ns(m) if m else "–",
                     f"{k / c:.2f}" if (k and c) else "–", f"{m / c:.2f}" if (m and c) else "–"]
            print(f"| {label} | " + " | ".join(cells) + " |")
    print()


def other_table(runs):
    rows = [(n, b) for n, b in runs.items()
            if not n.startswith(("BM_Scaling", "BM_CaseStudy") + CHAIN_PREFIXES)
            and not (len(n.split("/")) == 2 and n.split("/")[1] in LIBS)]
    if not rows:
        return
    print(f"### Control (median ns per call, {TIME_KEY})\n")
    print("| benchmark | scheme | ns |")
    print("|---|---|---:|")
    for n, b in rows:
        print(f"| {n} | {b.get('label', '')} | {fmt_ns(ns(b))} |")
    print()


def slope(points):
    xs = [math.log(n) for n, _ in points]
    ys = [math.log(t) for _, t in points]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else float("nan")


def linear_fit(points):
    """Least-squares line t = a + b n through (n, t); returns (a, b)."""
    k = len(points)
    mx = sum(n for n, _ in points) / k
    my = sum(t for _, t in points) / k
    sxx = sum((n - mx) ** 2 for n, _ in points)
    b = sum((n - mx) * (t - my) for n, t in points) / sxx if sxx > 0 else float("nan")
    return my - b * mx, b


def chain_tables(runs):
    arm = OrderedDict()
    for name, b in runs.items():
        parts = name.split("/")
        if len(parts) == 2 and parts[0].startswith("BM_Arm7"):
            arm.setdefault(parts[0].removeprefix("BM_Arm7"), {})[parts[1]] = ns(b)
    if arm:
        print(f"### 7-joint arm (robots/panda.urdf): median ns per call ({TIME_KEY}) and ratios\n")
        print("| quantity | coop ns | KDL ns | MuJoCo ns | KDL / coop | MuJoCo / coop |")
        print("|---|---:|---:|---:|---:|---:|")
        for q, libs in arm.items():
            c = libs.get("coop")
            if c is None:
                continue
            variants = [k for k in ("kdl", "kdl_rne") if k in libs] or [None]
            for kdl_key in variants:
                k = libs.get(kdl_key) if kdl_key else None
                m = libs.get("mujoco") if kdl_key != "kdl_rne" else None
                label = q + (" (KDL: one RNE pass)" if kdl_key == "kdl_rne" else "")
                if q.endswith("ABA"):
                    label = q.removesuffix("ABA") + " (coop: ABA)"
                    k = arm.get(q.removesuffix("ABA"), {}).get("kdl")
                    m = arm.get(q.removesuffix("ABA"), {}).get("mujoco")

                def cell(other, key):
                    if not other:
                        return "–"
                    r = other / c
                    return f"{r:.2f}" + ("" if r >= TARGETS[key] else f" (target ≥ {TARGETS[key]:g})")
                print(f"| {label} | {fmt_ns(c)} | {fmt_ns(k) if k else '–'} | "
                      f"{fmt_ns(m) if m else '–'} | {cell(k, kdl_key or 'kdl')} | {cell(m, 'mujoco')} |")
        print()
    planar = {}
    for name, b in runs.items():
        parts = name.split("/")
        if len(parts) == 2 and parts[0] == "BM_Paper3RForwardDynamics" and parts[1] in PLANAR_LIBS:
            planar[parts[1]] = ns(b)
    if planar:
        p = planar.get("planar")
        print(f"### Paper 3R forward dynamics: planar code vs ChainModel<Planar> ({TIME_KEY})\n")
        print(f"| path | ns | / planar (this run) | / docs figure {PLANAR_REFERENCE_NS:g} ns |")
        print("|---|---:|---:|---:|")
        titles = {"planar": "forward_dynamics(ArmModel)", "chain": "ChainModel<Planar> (CRBA)",
                  "chain_aba": "ChainModel<Planar> (ABA)"}
        for lib in PLANAR_LIBS:
            if lib in planar:
                t = planar[lib]
                print(f"| {titles[lib]} | {fmt_ns(t)} | {t / p:.3f} | {t / PLANAR_REFERENCE_NS:.3f} |"
                      if p else f"| {titles[lib]} | {fmt_ns(t)} | – | {t / PLANAR_REFERENCE_NS:.3f} |")
        print("\n(target: the chain path within 10 % of the planar figure, ratio ≤ 1.10)\n")


def scaling_table(runs, bigo):
    series = OrderedDict()
    for name, b in runs.items():
        parts = name.split("/")
        if not parts[0].startswith("BM_Scaling") or len(parts) != 3:
            continue
        series.setdefault(parts[0], OrderedDict()).setdefault(int(parts[2]), {})[parts[1]] = ns(b)
    for group, by_n in series.items():
        libs = [l for l in LIBS if any(l in v for v in by_n.values())]
        print(f"### {group.removeprefix('BM_')}: median ns per call ({TIME_KEY}) vs number of links\n")
        both = "coop" in libs and "kdl" in libs
        print("| n | " + " | ".join(f"{LIB_TITLE[l]} ns" for l in libs)
              + (" | KDL / coop |" if both else " |"))
        print("|---:|" + "---:|" * len(libs) + ("---:|" if both else ""))
        for n, v in sorted(by_n.items()):
            cells = [fmt_ns(v[l]) if l in v else "–" for l in libs]
            r = f" {v['kdl'] / v['coop']:.2f} |" if "coop" in v and "kdl" in v else ""
            print(f"| {n} | " + " | ".join(cells) + " |" + r)
        print()
        fits = {}
        for l in libs:
            pts = [(n, v[l]) for n, v in sorted(by_n.items()) if l in v]
            fits[l] = linear_fit(pts)
            a, b = fits[l]
            line = (f"- {LIB_TITLE[l]}: least squares t = {a:,.1f} ns + {b:,.1f} ns · n; "
                    f"log-log slope {slope(pts):.2f} (time ∝ n^slope)")
            fit = bigo.get(f"{group}/{l}")
            if fit and "BigO" in fit:
                bo = fit["BigO"]
                unit = bo.get("time_unit", "ns")
                coef = bo.get(TIME_KEY.replace("_time", "_coefficient"), float("nan"))
                line += f"; benchmark fit {coef:.1f} {unit} · {bo.get('big_o', '?')}"
                if "RMS" in fit and "rms" in fit["RMS"]:
                    line += f", RMS {100 * fit['RMS']['rms']:.0f} %"
            print(line)
        for l in ("coop", "coop_aba"):
            if l in fits and "kdl" in fits:
                print(f"- time per joint, KDL / {LIB_TITLE[l]}: {fits['kdl'][1] / fits[l][1]:.2f}")
        print()


def case_study_table(runs):
    rows = [(n, b) for n, b in runs.items() if n.startswith("BM_CaseStudy")]
    if not rows:
        return
    print("### Paper case study: one 4 s run per scheme\n")
    print("| scheme | wall ms per run | CPU ms per run | integration ms (wall) | steps | rejected "
          "| rhs evaluations | wall ns per rhs |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for n, b in rows:
        print(f"| {b.get('label', n)} | {ns(b, 'real_time') / 1e6:,.1f} "
              f"| {ns(b, 'cpu_time') / 1e6:,.1f} | {1e3 * b.get('integration_s', 0):,.1f} "
              f"| {b.get('steps', 0):,.0f} | {b.get('rejected_steps', 0):,.0f} "
              f"| {b.get('rhs_evaluations', 0):,.0f} | {b.get('ns_per_rhs', 0):,.0f} |")
    print()


# The machine's speed: KDL's and MuJoCo's forward dynamics of the Panda (BM_Arm7ForwardDynamics)
# on the idle machine, ns (docs/performance.md, "Panda, 7 joints, idle machine").
IDLE_YARDSTICK_NS = {"kdl": 2668.0, "mujoco": 1736.0}
# Issue 10's absolute targets.
RHS_TARGET_US = 5.0
DUAL_ARM_RUN_TARGET_MS = 100.0
PAPER_TARGET_MS = 10.0


def machine_factor(runs):
    """Median over the yardsticks of (this run's wall ns) / (the idle machine's ns), or None."""
    factors = []
    for lib, idle in IDLE_YARDSTICK_NS.items():
        b = runs.get(f"BM_Arm7ForwardDynamics/{lib}")
        if b is not None:
            factors.append(ns(b, "real_time") / idle)
    return statistics.median(factors) if factors else None


def absolute_targets_table(runs):
    rows = []  # (what, measured, unit, target)
    for n, b in runs.items():
        if n.startswith("BM_ClosedLoopRhs/dual_arm_box/"):
            rows.append((f"`{n}` ({b.get('label', '')})", ns(b, "real_time") / 1e3, "µs",
                         RHS_TARGET_US))
    for n, b in runs.items():
        if n.startswith("BM_DualArmBoxRun/") and "integration_ms" in b:
            rows.append((f"`{n.split('/iterations')[0]}` ({b.get('label', '')}), integration",
                         b["integration_ms"], "ms", DUAL_ARM_RUN_TARGET_MS))
    paper = [b for n, b in runs.items()
             if n.startswith("BM_CaseStudy/") and "integrator:2" in n and "integration_s" in b]
    if len(paper) == 3:
        rows.append(("the paper's three Radau runs, integration",
                     sum(1e3 * b["integration_s"] for b in paper), "ms", PAPER_TARGET_MS))
    if not rows:
        return
    f = machine_factor(runs)
    print("### Issue 10's absolute targets, as measured and at the idle machine's speed\n")
    if f is None:
        print("(no BM_Arm7ForwardDynamics/kdl or /mujoco in this run: no machine factor)\n")
    else:
        yard = ", ".join(
            f"{lib} {ns(runs[f'BM_Arm7ForwardDynamics/{lib}'], 'real_time'):,.0f} ns "
            f"(idle {idle:,.0f})" for lib, idle in IDLE_YARDSTICK_NS.items()
            if f"BM_Arm7ForwardDynamics/{lib}" in runs)
        print(f"Machine factor {f:.2f}: this run's Panda forward dynamics by {yard}; "
              "a figure divided by it estimates the idle machine's.\n")
    print("| quantity | measured | at idle speed | target | met as measured | met at idle speed |")
    print("|---|---:|---:|---:|---|---|")
    for what, v, unit, target in rows:
        scaled = v / f if f else float("nan")
        print(f"| {what} | {v:,.2f} {unit} | {scaled:,.2f} {unit} | {target:g} {unit} "
              f"| {'yes' if v <= target else 'no'} | {'yes' if scaled <= target else 'no'} |")
    print()


def main():
    global TIME_KEY, PLANAR_REFERENCE_NS
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("json", help="coop_bench --benchmark_out file (or - for stdin)")
    ap.add_argument("--time", choices=["cpu", "real"], default="cpu",
                    help="which time to tabulate (default: cpu)")
    ap.add_argument("--planar-reference", type=float, default=PLANAR_REFERENCE_NS,
                    help="the paper arm's forward dynamics in docs/performance.md, ns "
                         f"(default {PLANAR_REFERENCE_NS:g})")
    args = ap.parse_args()
    TIME_KEY = f"{args.time}_time"
    PLANAR_REFERENCE_NS = args.planar_reference
    context, runs, bigo = load(args.json)
    if context:
        print(f"_{context.get('host_name', '?')}, {context.get('num_cpus', '?')} CPUs at "
              f"{context.get('mhz_per_cpu', '?')} MHz, library build "
              f"{context.get('library_build_type', '?')}, {context.get('date', '')}_\n")
    ratio_table(runs)
    chain_tables(runs)
    other_table(runs)
    scaling_table(runs, bigo)
    case_study_table(runs)
    absolute_targets_table(runs)


if __name__ == "__main__":
    main()
