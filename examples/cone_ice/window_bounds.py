#!/usr/bin/env python3
"""Bounds for a reduced cone scene: the first T seconds of the converged runs.

Usage: window_bounds.py --window T --csv OUT.csv RUN_DIR [RUN_DIR ...]

Each RUN_DIR holds one cone_ice run (summary.json and loads.csv) of the converged scene. A run
of the same scene cut at T (the same options with --duration T) is, step for step, the first T
seconds of such a run (cone_ice's sheet does not depend on --duration with --inflow), so its
mean and maximum F_x over [statistics_from_s, T] are one more draw of what these runs give over
the same window. Per run the table holds that window's mean and maximum F_x (exactly what the
summary of the cut run reports: the program's mean and maximum are over the 1 ms samples from
statistics_from_s on); below it the bounds: the 99 % prediction interval for one new run,
m +- t_{0.995, n-1} s sqrt(1 + 1/n) (normal model, n runs, sample mean m and deviation s).
A fixed-seed test of the cut scene that checks these bounds fails with ~1 % probability when a
change perturbs the trajectory (a new draw) and keeps the physics, and fails on a change of the
physics that moves the window's load by more than ~3.4 of its run-to-run deviations."""
import argparse
import csv
import json
import math
import os
import sys

# Student t 0.995 quantiles, 1..30 degrees of freedom
T995 = [63.657, 9.925, 5.841, 4.604, 4.032, 3.707, 3.499, 3.355, 3.250, 3.169,
        3.106, 3.055, 3.012, 2.977, 2.947, 2.921, 2.898, 2.878, 2.861, 2.845,
        2.831, 2.819, 2.807, 2.797, 2.787, 2.779, 2.771, 2.763, 2.756, 2.750]


def fail(msg):
    print("window_bounds.py: " + msg, file=sys.stderr)
    sys.exit(2)


def window(run_dir, t_end):
    with open(os.path.join(run_dir, "summary.json")) as f:
        s = json.load(f)
    t0 = float(s["statistics_from_s"])
    if float(s["simulated_s"]) < t_end * (1 - 1e-9):
        fail(f"{run_dir}: the run is {s['simulated_s']} s, shorter than --window {t_end}")
    fx = []
    with open(os.path.join(run_dir, "loads.csv")) as f:
        r = csv.reader(f)
        next(r)
        for row in r:
            t = float(row[0])
            if t > t_end:
                break
            if t >= t0:
                fx.append(float(row[1]))
    if not fx:
        fail(f"{run_dir}: no load samples in [{t0}, {t_end}] s")
    run = os.path.join(*os.path.normpath(run_dir).split(os.sep)[-2:])
    return {"run": run, "timestep_s": s["timestep_s"],
            "statistics_from_s": t0, "window_end_s": t_end,
            "mean_force_x_n": sum(fx) / len(fx), "peak_force_x_n": max(fx)}


def prediction(values):
    n = len(values)
    m = sum(values) / n
    s = math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1))
    half = T995[n - 2] * s * math.sqrt(1 + 1 / n)
    return m, s, m - half, m + half


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--window", type=float, required=True)
    ap.add_argument("--csv", required=True)
    ap.add_argument("runs", nargs="+")
    a = ap.parse_args()
    if not a.window > 0:
        fail(f"--window = {a.window}: must be > 0")
    if not 2 <= len(a.runs) <= 31:
        fail(f"{len(a.runs)} runs: 2..31 needed")
    try:
        rows = [window(d, a.window) for d in a.runs]
    except (OSError, KeyError, ValueError, IndexError, StopIteration) as e:
        fail(f"cannot read a run: {type(e).__name__}: {e}")
    keys = list(rows[0].keys())
    tmp = a.csv + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys)
        for r in rows:
            w.writerow([r[k] for k in keys])
        for q in ("mean_force_x_n", "peak_force_x_n"):
            m, s, lo, hi = prediction([r[q] for r in rows])
            f.write(f"# {q}: n = {len(rows)}, mean {m:.6g}, sd {s:.6g}, "
                    f"99 % prediction interval [{lo:.6g}, {hi:.6g}]\n")
            print(f"{q}: n = {len(rows)}, mean {m:.1f}, sd {s:.1f}, 99 % prediction interval "
                  f"[{lo:.1f}, {hi:.1f}]")
    os.replace(tmp, a.csv)


if __name__ == "__main__":
    main()
