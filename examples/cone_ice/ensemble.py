#!/usr/bin/env python3
"""Pools cone_ice runs of several seeds into one table with 95 % confidence intervals.

Usage: ensemble.py --csv OUT.csv LABEL=DIR [LABEL=DIR ...]

Each DIR holds seed_*/summary.json (one cone_ice run per seed: `cone_ice --seeds N`, or one
process per seed with `--seed k --out DIR/seed_k`); for seed summaries without the event peaks,
the ensemble summary DIR/summary.json of `cone_ice --seeds` gives the pooled mean peak. Per group: the mean load over seeds (t
interval, n - 1 degrees of freedom), the mean peak over every event of every seed (the summaries'
event_peaks_x_n), the maximum over seeds, the failure-mode split (of all breaks, and of the
breaks at the events: event_breaks_tensile / _shear), dt / t_c and the wall time.
The t quantile is the same table as the library's load::student_t975 (no SciPy needed)."""
import argparse
import glob
import json
import math
import os
import sys

T975 = [12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060, 2.2622, 2.2281,
        2.2010, 2.1788, 2.1604, 2.1448, 2.1314, 2.1199, 2.1098, 2.1009, 2.0930, 2.0860,
        2.0796, 2.0739, 2.0687, 2.0639, 2.0595, 2.0555, 2.0518, 2.0484, 2.0452, 2.0423]


def t975(dof):
    if dof <= 30:
        return T975[dof - 1]
    z, n = 1.959963984540054, float(dof)
    return (z + (z**3 + z) / (4 * n) + (5 * z**5 + 16 * z**3 + 3 * z) / (96 * n * n)
            + (3 * z**7 + 19 * z**5 + 17 * z**3 - 15 * z) / (384 * n**3))


def ci(values):
    """(mean, half-width of the 95 % interval or nan, n)."""
    n = len(values)
    if n == 0:
        return float("nan"), float("nan"), 0
    m = sum(values) / n
    if n < 2:
        return m, float("nan"), n
    s = math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1))
    return m, t975(n - 1) * s / math.sqrt(n), n


def fail(msg):
    """One line on stderr and exit status 2 (bad input), as the programs do."""
    print("ensemble.py: " + msg, file=sys.stderr)
    sys.exit(2)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--csv", required=True)
    ap.add_argument("groups", nargs="+", metavar="LABEL=DIR")
    a = ap.parse_args()
    rows = []
    for g in a.groups:
        if "=" not in g:
            fail(f"{g}: expected LABEL=DIR")
        label, d = g.split("=", 1)
        runs = []
        for f in sorted(glob.glob(os.path.join(d, "seed_*", "summary.json"))):
            with open(f) as fh:
                runs.append(json.loads(fh.read().strip().splitlines()[-1]))
        if not runs:
            fail(f"{d}: no seed_*/summary.json")
        mean = ci([r["mean_force_x_n"] for r in runs])
        if all("event_peaks_x_n" in r for r in runs):
            peak = ci([p for r in runs for p in r["event_peaks_x_n"]])
        else:  # runs older than the key: the ensemble summary cone_ice --seeds wrote
            e = {}
            if os.path.exists(os.path.join(d, "summary.json")):
                with open(os.path.join(d, "summary.json")) as fh:
                    e = json.loads(fh.read().strip().splitlines()[-1])
            if e.get("seeds") != len(runs):
                fail(f"{d}: seed summaries without event_peaks_x_n and no ensemble summary of "
                     "the same seeds")
            peak = (e["mean_peak_force_x_n"], e["mean_peak_force_x_ci95_n"] or float("nan"),
                    e["peak_events"])
        mx = ci([r["peak_force_x_n"] for r in runs])
        tensile = sum(r["bonds_broken_tensile"] for r in runs)
        shear = sum(r["bonds_broken_shear"] for r in runs)
        # the breaks at the events (runs older than the key: nan)
        if all("event_breaks_tensile" in r for r in runs):
            et = sum(r["event_breaks_tensile"] for r in runs)
            es = sum(r["event_breaks_shear"] for r in runs)
            event_tensile = et / (et + es) if et + es else float("nan")
        else:
            event_tensile = float("nan")
        rows.append({
            "label": label, "seeds": len(runs),
            "particle_diameter_m": runs[0]["particle_diameter_m"],
            "timestep_over_contact_time": runs[0]["timestep_over_contact_time"],
            "mean_force_x_n": mean[0], "mean_force_x_ci95_n": mean[1],
            "mean_peak_force_x_n": peak[0], "mean_peak_force_x_ci95_n": peak[1],
            "events": peak[2],
            "peak_force_x_n": mx[0], "peak_force_x_ci95_n": mx[1],
            "tensile_fraction": tensile / max(1, tensile + shear),
            "event_tensile_fraction": event_tensile,
            "max_speed_over_drift": max(r["max_speed_over_drift"] for r in runs),
            "energy_balance_error_max": max(r["energy_balance_error"] for r in runs),
            "wall_s_per_run": sum(r["wall_s"] for r in runs) / len(runs),
        })
    keys = list(rows[0].keys())
    tmp = a.csv + ".tmp"
    with open(tmp, "w") as f:
        f.write(",".join(keys) + "\n")
        for r in rows:
            f.write(",".join(f"{r[k]:.6g}" if isinstance(r[k], float) else str(r[k])
                             for k in keys) + "\n")
    os.replace(tmp, a.csv)
    for r in rows:
        print(f"{r['label']}: {r['seeds']} seeds, mean F_x {r['mean_force_x_n']/1e3:.3f} "
              f"+- {r['mean_force_x_ci95_n']/1e3:.3f} kN, mean peak "
              f"{r['mean_peak_force_x_n']/1e3:.2f} +- {r['mean_peak_force_x_ci95_n']/1e3:.2f} kN "
              f"({r['events']} events), tensile {r['tensile_fraction']:.2f}")


if __name__ == "__main__":
    main()
