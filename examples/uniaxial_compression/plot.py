#!/usr/bin/env python3
"""Stress-strain curve of uniaxial_compression: plot.py CSV PNG PEAK_PA PEAK_STRAIN E_PA E0_PA [E_SPECIMEN_PA]

Reads the CSV the example wrote, draws stress against platen strain (and against the specimen's
own strain), marks the peak and the modulus fit over 20-50 % of it.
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
    peak, peak_strain, slope, intercept = (num(a) for a in argv[3:7])
    gslope = num(argv[7]) if len(argv) > 7 else math.nan
    c = read_columns(csv_path)
    fig, ax = plt.subplots(figsize=(7, 4.8), dpi=120)
    e = [100 * x for x in c["strain"]]
    mpa = [y / 1e6 for y in c["stress"]]
    ax.plot(e, mpa, color="tab:blue", lw=1.4, label="stress vs platen strain")
    ax.plot([100 * x for x in c["specimen_strain"]], mpa, color="tab:gray", lw=0.9, ls="--",
            label="stress vs specimen strain")
    if math.isfinite(peak):
        ax.plot([100 * peak_strain], [peak / 1e6], "o", color="tab:red", ms=7,
                label=f"peak: $\\sigma_c$ = {peak / 1e6:.3g} MPa at {100 * peak_strain:.3g} %")
    lab = f"fit 20-50 % of peak: E = {slope / 1e9:.3g} GPa"
    if math.isfinite(gslope):
        lab += f" (specimen strain: {gslope / 1e9:.3g} GPa)"
    fit_line(ax, peak, slope, intercept, 100, 1e-6, lab)
    finish_lab(fig, ax, png, "Uniaxial compression (bonded-particle DEM)", e, c["bonds_broken"], "strain [%]", "stress [MPa]")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
