#!/usr/bin/env python3
"""Force-deflection curve of three_point_bending:
plot.py CSV PNG PEAK_N DEFLECTION_AT_PEAK_M SLOPE_N_M INTERCEPT_N [SIGMA_F_PA E_PA]

Reads the CSV the example wrote, draws the load against the beam's mid-span deflection (and
against the load-roller travel), marks the peak and the elastic fit over 20-50 % of it.
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from plotting import finish_lab, fit_line, num, plt, read_columns  # noqa: E402


def main(argv):
    if len(argv) < 7:
        print(__doc__, file=sys.stderr)
        return 2
    csv_path, png = argv[1], argv[2]
    peak, dpeak, slope, intercept = (num(a) for a in argv[3:7])
    sigma_f = num(argv[7]) if len(argv) > 7 else math.nan
    modulus = num(argv[8]) if len(argv) > 8 else math.nan
    c = read_columns(csv_path)
    mm = [1e3 * x for x in c["deflection"]]
    kn = [y / 1e3 for y in c["force"]]
    fig, ax = plt.subplots(figsize=(7, 4.8), dpi=120)
    ax.plot(mm, kn, color="tab:blue", lw=1.4, label="load vs mid-span deflection (beam)")
    ax.plot([1e3 * x for x in c["load_displacement"]], kn, color="tab:gray", lw=0.9, ls="--",
            label="load vs load-roller travel")
    if math.isfinite(peak):
        lab = f"peak: F = {peak / 1e3:.3g} kN"
        if math.isfinite(sigma_f):
            lab += f", $\\sigma_f$ = {sigma_f / 1e6:.3g} MPa"
        ax.plot([1e3 * dpeak], [peak / 1e3], "o", color="tab:red", ms=7, label=lab)
    lab = f"fit 20-50 % of peak: k = {slope / 1e6:.3g} kN/mm"
    if math.isfinite(modulus):
        lab += f", E = {modulus / 1e9:.3g} GPa"
    fit_line(ax, peak, slope, intercept, 1e3, 1e-3, lab)
    finish_lab(fig, ax, png, "Three-point bending (bonded-particle DEM)", mm, c["bonds_broken"], "deflection [mm]", "load [kN]")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
