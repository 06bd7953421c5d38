#!/usr/bin/env python3
"""Pools multi_leg runs of several seeds into shadow factors with 95 % confidence intervals.

Usage: shadow_ensemble.py --csv OUT.csv CASE_DIR [CASE_DIR ...]

Each CASE_DIR holds seed_*/summary.json (one multi_leg run per seed, with its isolated cone:
examples/multi_leg/seed_study.sh). Per case and leg: the shadow factor on the mean load and on
the mean peak, each as the mean over seeds of the seed's own factor (leg / isolated cone of the
same sheet and seed) with a t interval over seeds (n - 1 degrees of freedom), beside the pooled
ratio (sum over seeds of the leg's mean / sum of the isolated means). A seed whose isolated cone
had no breaking event has no peak factor and is left out of that column (the count says so).
Also the group factor (total / n x isolated), the events and the worst energy ledger."""
import argparse
import csv
import glob
import json
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "cone_ice"))
from ensemble import ci  # noqa: E402  (the same t table as the library's load::student_t975)


def fail(msg):
    """One line on stderr and exit status 2 (bad input), as the programs do."""
    print("shadow_ensemble.py: " + msg, file=sys.stderr)
    sys.exit(2)


def num(v):
    return float(v) if isinstance(v, (int, float)) and math.isfinite(v) else None


def case_rows(d):
    files = sorted(glob.glob(os.path.join(d, "seed_*", "summary.json")))
    if not files:
        fail(f"{d}: no seed_*/summary.json")
    runs = []
    for f in files:
        try:
            with open(f) as fh:
                runs.append(json.load(fh))
        except (OSError, ValueError) as e:
            fail(f"{f}: {e}")
    legs = runs[0].get("legs")
    if not isinstance(legs, int) or legs < 1:
        fail(f"{files[0]}: no 'legs'")
    iso_mean = [num(r.get("isolated_mean_force_x_n")) or 0.0 for r in runs]
    rows = []
    for i in range(1, legs + 1):
        p = f"leg{i}_"
        f_mean = [v for v in (num(r.get(p + "shadow_factor")) for r in runs) if v is not None]
        f_peak = [v for v in (num(r.get(p + "shadow_factor_peak")) for r in runs) if v is not None]
        leg_mean = [num(r.get(p + "mean_force_x_n")) or 0.0 for r in runs]
        m, hw, n = ci(f_mean)
        mp, hwp, n_p = ci(f_peak)
        pooled = sum(leg_mean) / sum(iso_mean) if sum(iso_mean) > 0 else float("nan")
        rows.append({
            "case": os.path.basename(os.path.normpath(d)),
            "leg": f"leg{i}",
            "seeds": len(runs),
            "downstream_m": num(runs[0].get(p + "downstream_m")),
            "shadow_mean": m, "shadow_mean_ci95": hw, "shadow_mean_seeds": n,
            "shadow_peak": mp, "shadow_peak_ci95": hwp, "shadow_peak_seeds": n_p,
            "shadow_mean_pooled": pooled,
            "leg_mean_force_x_n": sum(leg_mean) / len(runs),
            "leg_events": sum(int(r.get(p + "peak_events") or 0) for r in runs),
        })
    g, ghw, _ = ci([v for v in (num(r.get("total_over_isolated_sum")) for r in runs)
                    if v is not None])
    iso_m, iso_hw, _ = ci(iso_mean)
    iso_pk, iso_pk_hw, _ = ci([num(r.get("isolated_mean_peak_force_x_n")) or 0.0 for r in runs])
    for row in rows:
        row.update({
            "group_factor": g, "group_factor_ci95": ghw,
            "isolated_mean_force_x_n": iso_m, "isolated_mean_force_x_ci95_n": iso_hw,
            "isolated_mean_peak_force_x_n": iso_pk, "isolated_mean_peak_force_x_ci95_n": iso_pk_hw,
            "isolated_events": sum(int(r.get("isolated_peak_events") or 0) for r in runs),
            "energy_balance_error_max": max(abs(num(r.get("energy_balance_error")) or 0.0)
                                            for r in runs),
            "timestep_over_contact_time": num(runs[0].get("timestep_over_contact_time")),
        })
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--csv", required=True)
    ap.add_argument("cases", nargs="+", metavar="CASE_DIR")
    a = ap.parse_args()
    rows = [row for d in a.cases for row in case_rows(d)]
    tmp = a.csv + ".tmp"
    with open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0].keys()), lineterminator="\n")
        w.writeheader()
        for row in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in row.items()})
    os.replace(tmp, a.csv)  # atomic: an interrupted write leaves the old table
    for r in rows:
        print(f"{r['case']:>14} {r['leg']}: shadow {r['shadow_mean']:.2f} +- "
              f"{r['shadow_mean_ci95']:.2f} (mean, {r['shadow_mean_seeds']} seeds), "
              f"{r['shadow_peak']:.2f} +- {r['shadow_peak_ci95']:.2f} (peak), pooled "
              f"{r['shadow_mean_pooled']:.2f}; group {r['group_factor']:.2f} +- "
              f"{r['group_factor_ci95']:.2f}; ledger <= {100 * r['energy_balance_error_max']:.2f} %")


if __name__ == "__main__":
    main()
