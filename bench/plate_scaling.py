#!/usr/bin/env python3
"""Cost per particle-step of the benchmark plate from 1e4 to 1e6 particles, 1 and 2 threads.

Runs examples/benchmark_plate (the scene of shared/reference/benchmark_plate.md, 100 x 100 x nz
spheres) under /usr/bin/time -v for nz = 1, 3, 10, 30, 100 and each thread count, with about
2e7 particle-steps per run (2000 steps at 1e4 down to 20 at 1e6), and writes

  <out>/plate_scaling.csv  particles, bonds, threads, scalar, steps, wall_s, ns per particle-step,
                           ns per bond-step, peak resident memory (MiB, bytes per particle)
  <out>/plate_scaling.png  ns per particle-step against particles, one line per thread count

Usage: /usr/bin/python3 bench/plate_scaling.py --bin build/release/bin --out docs/performance
       [--threads 1 2] [--nz 1 3 10 30 100] [--scalar double] [--particle-steps 2e7]
Run it on an otherwise idle machine: two-thread figures need both cores.
"""
import argparse
import csv
import json
import os
import re
import subprocess
import sys
import tempfile


def run_one(binary, nz, steps, threads, scalar):
    with tempfile.TemporaryDirectory() as tmp:
        cmd = ["/usr/bin/time", "-v", binary, "--nx", "100", "--ny", "100", "--nz", str(nz),
               "--steps", str(steps), "--threads", str(threads), "--scalar", scalar, "--quiet",
               "--out", tmp]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"plate_scaling: {' '.join(cmd)} failed ({r.returncode}): {r.stderr.strip()}")
        summary = json.loads(r.stdout.strip().splitlines()[-1])
        m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", r.stderr)
        summary["peak_rss_kib_time_v"] = int(m.group(1)) if m else -1
        return summary


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", required=True, help="directory holding benchmark_plate")
    ap.add_argument("--out", required=True)
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--nz", type=int, nargs="+", default=[1, 3, 10, 30, 100])
    ap.add_argument("--scalar", default="double", choices=["double", "float"])
    ap.add_argument("--particle-steps", type=float, default=2e7)
    a = ap.parse_args()
    binary = os.path.join(a.bin, "benchmark_plate")
    rows = []
    for nz in a.nz:
        n = 100 * 100 * nz
        steps = max(10, int(round(a.particle_steps / n)))
        for t in a.threads:
            s = run_one(binary, nz, steps, t, a.scalar)
            rss = s["peak_rss_kib_time_v"] * 1024.0
            row = {"particles": s["particles"], "bonds": s["bonds"], "threads": t,
                   "scalar": a.scalar, "steps": steps, "wall_s": round(s["wall_s"], 3),
                   "ns_per_particle_step": round(s["ns_per_particle_step"], 1),
                   "ns_per_bond_step": round(s["ns_per_bond_step"], 1),
                   "bonds_broken": s["bonds_broken"], "rebuilds": s["rebuilds"],
                   "peak_rss_mib": round(rss / 2**20, 1),
                   "bytes_per_particle": round(rss / s["particles"])}
            rows.append(row)
            print(json.dumps(row), flush=True)
    os.makedirs(a.out, exist_ok=True)
    path = os.path.join(a.out, f"plate_scaling{'' if a.scalar == 'double' else '_' + a.scalar}.csv")
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, path)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("plate_scaling: matplotlib missing (use /usr/bin/python3); no plot", file=sys.stderr)
        return
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for t in a.threads:
        rr = [r for r in rows if r["threads"] == t]
        ax.plot([r["particles"] for r in rr], [r["ns_per_particle_step"] for r in rr], "o-",
                label=f"{t} thread{'s' if t > 1 else ''}")
    ax.axhline(80, color="C0", ls=":", lw=1, label="target, 1 thread (80 ns)")
    ax.axhline(46, color="C1", ls=":", lw=1, label="target, 2 threads (46 ns)")
    ax.set_xscale("log")
    ax.set_ylim(bottom=0)
    ax.set_xlabel("particles (100 x 100 x nz plate)")
    ax.set_ylabel("ns per particle-step")
    ax.set_title(f"benchmark plate, {a.scalar}, full bonded step")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    png = os.path.splitext(path)[0] + ".png"
    fig.savefig(png + ".tmp.png", dpi=120)
    os.replace(png + ".tmp.png", png)
    print(f"plate_scaling: wrote {path} and {png}")


if __name__ == "__main__":
    main()
