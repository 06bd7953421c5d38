"""Plot the per-leg ice-load histories of multi_leg: F_x against time, one curve per leg.

usage: plot.py OUT.png ISOLATED_MEAN_PEAK LOADS_leg1.csv [LOADS_leg2.csv ...] [loads_isolated.csv]
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    t, fx = [], []
    with open(path, newline="") as f:
        r = csv.reader(f)
        head = next(r)
        ix = head.index("force_x [N]")
        for row in r:
            t.append(float(row[0]))
            fx.append(float(row[ix]) / 1e3)
    return t, fx


def main():
    png, iso_peak = sys.argv[1:3]
    files = sys.argv[3:]
    fig, ax = plt.subplots(figsize=(10, 4.8))
    for path in files:
        name = os.path.splitext(os.path.basename(path))[0].replace("loads_", "")
        t, fx = read(path)
        if name == "isolated":
            ax.plot(t, fx, lw=0.8, color="grey", alpha=0.7, ls="--", label="isolated cone")
        else:
            ax.plot(t, fx, lw=0.8, label=name)
    try:
        v = float(iso_peak) / 1e3
        ax.axhline(v, color="k", ls=":", lw=1.0, label=f"isolated mean peak: {v:.1f} kN")
    except ValueError:
        pass
    ax.set_xlabel("time [s]")
    ax.set_ylabel("horizontal ice load $F_x$ [kN]")
    ax.set_title("Level ice against a multi-leg structure")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    tmp = png + ".tmp.png"
    fig.savefig(tmp, dpi=120)
    os.replace(tmp, png)


if __name__ == "__main__":
    main()
