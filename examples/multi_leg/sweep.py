"""Shadow-factor sweep of the multi_leg example: spacing (inline, side by side), drift angle
(square), writing docs/multi_leg/*.csv, *.png and results.md (tables in Markdown).

Runs that share a sheet share one isolated-cone run: the first run of a group computes it in
process, the others read it with --isolated-from (multi_leg checks that the sheet and the
parameters match).

usage: /usr/bin/python3 examples/multi_leg/sweep.py --bin build/release/bin/multi_leg
           [--work build/multi_leg_sweep] [--docs docs/multi_leg] [--jobs 2] [--reuse]
           [-- extra multi_leg options]
"""
import argparse
import concurrent.futures as cf
import csv
import json
import os
import shlex
import subprocess
import sys
import threading
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

D = 1.0  # waterline diameter of the sweep [m] (multi_leg's default)
OBLIQUE = 15.0  # drift angle of the "oblique" in-line group [deg]
GAP, H, V, WINDOW = 0.1, 0.2, 0.8, 3.0  # multi_leg's defaults, used to size the shared sheets


def duration_for(travel):
    """multi_leg's automatic duration for a jacket whose last leg is `travel` downstream."""
    return (GAP + travel) / V + 2 * H / V + WINDOW


def jobs():
    """(name, group, options, depends-on) of every run."""
    out = []
    # inline, 2 legs: one sheet for all spacings (sized for the largest), one isolated run
    t_inline = duration_for(8 * D)
    base = ["--legs", "2", "--layout", "inline", "--duration", f"{t_inline:g}"]
    out.append(("inline_8D", "inline", base + ["--spacing", f"{8 * D:g}"], None))
    for s in (2, 3, 4, 6):
        out.append((f"inline_{s}D", "inline", base + ["--spacing", f"{s * D:g}"], "inline_8D"))
    # side by side, 2 legs: the sheet width follows the spacing (isolated run per spacing)
    for s in (2, 3, 4):
        out.append((f"side_{s}D", "side", ["--legs", "2", "--layout", "side", "--spacing",
                                           f"{s * D:g}"], None))
    # square, 4 legs, spacing 3 D, drift angles 0, 22.5, 45 deg (isolated run per angle: the
    # most upstream leg sits at another place in the sheet)
    # (a 2 s window: the square runs are the largest scenes of the sweep)
    for a in (0, 22.5, 45):
        out.append((f"square_{a:g}deg", "square", ["--layout", "square", "--spacing",
                                                   f"{3 * D:g}", "--drift-angle", f"{a:g}",
                                                   "--window", "2"], None))
    # inline, 2 legs, the drift 15 deg off the line of the legs (real drift wanders by that much):
    # the rear leg sits s sin 15 deg off the front leg's channel. Automatic duration and sheet
    # per spacing, isolated run per spacing (the upstream leg's place in the sheet changes).
    # The lateral edges 2 D clear of the legs (with 1 D the rear leg at 8 D meets a 2 m strip
    # between the front leg's channel and a free edge) and a 6 s window (more breaking events).
    for s in (2, 3, 4, 6, 8):
        out.append((f"oblique_{s}D", "oblique", ["--legs", "2", "--layout", "inline", "--spacing",
                                                f"{s * D:g}", "--drift-angle", f"{OBLIQUE:g}",
                                                "--edge-clearance", "2", "--window", "6"], None))
    # inline, 3 D, with a water current at the drift speed (the water carries the broken ice
    # downstream with the sheet); the default scene otherwise. Not run by default (--with-current)
    out.append(("current_3D", "current", ["--legs", "2", "--layout", "inline", "--spacing",
                                          f"{3 * D:g}", "--current", f"{V:g}"], None))
    # independent runs first: a run waiting for its isolated run must not hold a worker early
    return [j for j in out if j[3] is None] + [j for j in out if j[3] is not None]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--bin", required=True, help="the multi_leg executable")
    ap.add_argument("--work", default="build/multi_leg_sweep", help="run directories")
    ap.add_argument("--docs", default="docs/multi_leg", help="tables and plots")
    ap.add_argument("--jobs", type=int, default=2, help="runs at a time (each --threads 1)")
    ap.add_argument("--reuse", action="store_true", help="keep runs whose summary.json exists")
    ap.add_argument("--only", default="", help="comma-separated groups to run (default: all)")
    ap.add_argument("--with-current", action="store_true",
                    help="also the inline runs with a water current at the drift speed")
    ap.add_argument("extra", nargs="*", help="extra multi_leg options (after --)")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    os.makedirs(os.path.join(a.docs, "summaries"), exist_ok=True)
    todo = [j for j in jobs() if (not a.only or j[1] in a.only.split(","))
            and (a.with_current or j[1] != "current")]
    done = {}
    events = {j[0]: threading.Event() for j in todo}
    log_lock = threading.Lock()
    commands = {}

    def run(job):
        name, group, opts, dep = job
        out = os.path.join(a.work, name)
        summ = os.path.join(out, "summary.json")
        cmd = [a.bin] + opts + ["--threads", "1", "--quiet", "--out", out] + a.extra
        if dep:
            events[dep].wait()
            cmd += ["--isolated-from", os.path.join(a.work, dep, "summary.json")]
        commands[name] = cmd
        try:
            if not (a.reuse and os.path.exists(summ)):
                t0 = time.time()
                r = subprocess.run(["nice", "-n", "10"] + cmd, capture_output=True, text=True)
                if r.returncode != 0:
                    raise RuntimeError(f"{name}: exit {r.returncode}: {r.stderr.strip()}")
                with log_lock:
                    print(f"{name}: {time.time() - t0:.0f} s", flush=True)
            with open(summ) as f:
                done[name] = json.loads(f.read().strip().splitlines()[-1])
        finally:
            events[name].set()

    with cf.ThreadPoolExecutor(max_workers=a.jobs) as ex:
        futs = [ex.submit(run, j) for j in todo]
        for f in futs:
            f.result()
    # provenance: each run's summary and command
    ran = set(done)
    if a.only:
        # the groups not run this time keep their recorded results (docs/.../summaries), so the
        # tables and plots still show every group
        for name, *_ in jobs():
            path = os.path.join(a.docs, "summaries", name + ".json")
            if name not in done and os.path.exists(path):
                with open(path) as f:
                    j = json.load(f)
                commands[name] = shlex.split(j.pop("command", ""))
                done[name] = j
    for name, j in done.items():
        if name not in ran:
            continue
        with open(os.path.join(a.docs, "summaries", name + ".json"), "w") as f:
            j = dict(j)
            j["command"] = " ".join(shlex.quote(c) for c in commands[name])
            json.dump(j, f, indent=1)
            f.write("\n")
    report(done, commands, a.docs)


def leg_rows(j):
    n = j["legs"]
    return [{k: j[f"leg{i}_{k}"] for k in ("x_m", "y_m", "downstream_m", "angle_from_drift_deg",
                                            "mean_force_x_n", "mean_peak_force_x_n",
                                            "peak_events", "shadow_factor", "shadow_factor_peak",
                                            "icefloe_factor")} for i in range(1, n + 1)]


def fmt(x, p=2):
    return "–" if x is None else f"{x:.{p}f}"


def write_csv(path, head, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(head)
        w.writerows(rows)


def report(done, commands, docs):
    md = ["# multi_leg sweep results (generated by examples/multi_leg/sweep.py)", ""]
    # ---- inline and current: 2 legs along the drift
    for group, title in (("inline", "2 legs in line with the drift (still water)"),
                         ("oblique", f"2 legs in line, drift {OBLIQUE:g}° off their line"),
                         ("current", "2 legs in line, water current = drift speed")):
        runs = sorted((j["spacing_over_d"], n) for n, j in done.items() if n.startswith(group))
        if not runs:
            continue
        head = ["spacing_over_d", "leg1_mean_kn", "leg2_mean_kn", "isolated_mean_kn",
                "leg1_mean_peak_kn", "leg2_mean_peak_kn", "isolated_mean_peak_kn",
                "leg1_events", "leg2_events", "isolated_events", "leg1_shadow", "leg2_shadow",
                "leg1_shadow_peak", "leg2_shadow_peak", "total_over_isolated_sum",
                "sum_mean_peak_over_isolated_sum", "wall_s"]
        rows = []
        for s, n in runs:
            j = done[n]
            L = leg_rows(j)
            rows.append([s, L[0]["mean_force_x_n"] / 1e3, L[1]["mean_force_x_n"] / 1e3,
                         j["isolated_mean_force_x_n"] / 1e3, L[0]["mean_peak_force_x_n"] / 1e3,
                         L[1]["mean_peak_force_x_n"] / 1e3, j["isolated_mean_peak_force_x_n"] / 1e3,
                         L[0]["peak_events"], L[1]["peak_events"], j["isolated_peak_events"],
                         L[0]["shadow_factor"], L[1]["shadow_factor"], L[0]["shadow_factor_peak"],
                         L[1]["shadow_factor_peak"], j["total_over_isolated_sum"],
                         j["sum_mean_peak_over_isolated_sum"],
                         j["wall_s"] + j.get("isolated_wall_s", 0)])
        write_csv(os.path.join(docs, f"{group}.csv"), head, rows)
        md += [f"## {title}", "", "| s/D | leg1 mean [kN] | leg2 mean [kN] | isolated mean [kN] | "
               "leg1 / leg2 / isolated mean peak [kN] (events) | shadow leg1 | shadow leg2 | "
               "shadow-peak leg1 | shadow-peak leg2 | total / Σ isolated (mean) | "
               "Σ mean peaks / Σ isolated | wall [s] |", "|" + "---|" * 12]
        for r in rows:
            md.append(f"| {r[0]:g} | {r[1]:.2f} | {r[2]:.2f} | {r[3]:.2f} | {r[4]:.1f} / {r[5]:.1f}"
                      f" / {r[6]:.1f} ({r[7]} / {r[8]} / {r[9]}) | {fmt(r[10])} | {fmt(r[11])} | "
                      f"{fmt(r[12])} | {fmt(r[13])} | {fmt(r[14])} | {fmt(r[15])} | {r[16]:.0f} |")
        md.append("")
    # ---- side by side
    runs = sorted((j["spacing_over_d"], n) for n, j in done.items() if n.startswith("side"))
    if runs:
        head = ["spacing_over_d", "leg1_mean_kn", "leg2_mean_kn", "isolated_mean_kn",
                "leg1_shadow", "leg2_shadow", "leg1_shadow_peak", "leg2_shadow_peak",
                "total_over_isolated_sum", "sum_mean_peak_over_isolated_sum", "wall_s"]
        rows = []
        for s, n in runs:
            j = done[n]
            L = leg_rows(j)
            rows.append([s, L[0]["mean_force_x_n"] / 1e3, L[1]["mean_force_x_n"] / 1e3,
                         j["isolated_mean_force_x_n"] / 1e3, L[0]["shadow_factor"],
                         L[1]["shadow_factor"], L[0]["shadow_factor_peak"],
                         L[1]["shadow_factor_peak"], j["total_over_isolated_sum"],
                         j["sum_mean_peak_over_isolated_sum"],
                         j["wall_s"] + j.get("isolated_wall_s", 0)])
        write_csv(os.path.join(docs, "side.csv"), head, rows)
        md += ["## 2 legs side by side (across the drift)", "",
               "| s/D | leg1 mean [kN] | leg2 mean [kN] | isolated mean [kN] | shadow leg1 | "
               "shadow leg2 | shadow-peak leg1 | shadow-peak leg2 | total / Σ isolated (mean) | "
               "Σ mean peaks / Σ isolated | wall [s] |", "|" + "---|" * 11]
        for r in rows:
            md.append(f"| {r[0]:g} | {r[1]:.2f} | {r[2]:.2f} | {r[3]:.2f} | {fmt(r[4])} | "
                      f"{fmt(r[5])} | {fmt(r[6])} | {fmt(r[7])} | {fmt(r[8])} | {fmt(r[9])} | "
                      f"{r[10]:.0f} |")
        md.append("")
    # ---- square
    runs = sorted((j["drift_angle_deg"], n) for n, j in done.items() if n.startswith("square"))
    if runs:
        head = ["drift_angle_deg", "leg", "x_m", "y_m", "angle_from_drift_deg", "mean_kn",
                "mean_peak_kn", "events", "shadow", "shadow_peak", "icefloe_factor"]
        rows = []
        md += ["## 4 legs on a square, spacing 3 D", "",
               "| drift angle | leg (position x, y [m]; direction from the centroid) | mean [kN] "
               "| mean peak [kN] (events) | shadow | shadow-peak | IceFloe factor |",
               "|" + "---|" * 7]
        for a, n in runs:
            j = done[n]
            for i, L in enumerate(leg_rows(j), 1):
                rows.append([a, i, L["x_m"], L["y_m"], L["angle_from_drift_deg"],
                             L["mean_force_x_n"] / 1e3, L["mean_peak_force_x_n"] / 1e3,
                             L["peak_events"], L["shadow_factor"], L["shadow_factor_peak"],
                             L["icefloe_factor"]])
                md.append(f"| {a:g}° | leg{i} ({L['x_m']:.2f}, {L['y_m']:.2f}; "
                          f"{L['angle_from_drift_deg']:.1f}°) | {L['mean_force_x_n'] / 1e3:.2f} | "
                          f"{L['mean_peak_force_x_n'] / 1e3:.1f} ({L['peak_events']}) | "
                          f"{fmt(L['shadow_factor'])} | {fmt(L['shadow_factor_peak'])} | "
                          f"{fmt(L['icefloe_factor'], 0)} |")
            md.append(f"| {a:g}° | total / Σ isolated: mean {fmt(j['total_over_isolated_sum'])},"
                      f" Σ mean peaks {fmt(j['sum_mean_peak_over_isolated_sum'])}; isolated mean "
                      f"{j['isolated_mean_force_x_n'] / 1e3:.2f} kN, mean peak "
                      f"{j['isolated_mean_peak_force_x_n'] / 1e3:.1f} kN "
                      f"({j['isolated_peak_events']}); wall "
                      f"{j['wall_s'] + j.get('isolated_wall_s', 0):.0f} s | | | | | |")
        write_csv(os.path.join(docs, "square.csv"), head, rows)
        md.append("")
    md += ["## Commands", ""]
    for n in sorted(commands):
        md.append(f"- `{n}`: `{' '.join(shlex.quote(c) for c in commands[n])}`")
    with open(os.path.join(docs, "results.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    plots(done, docs)


def plots(done, docs):
    # shadow factor of the downstream / side legs against spacing
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    for group, style, lab in (("inline", "o-", "inline, downstream leg"),
                              ("oblique", "v-", f"inline, drift {OBLIQUE:g}° off, downstream leg"),
                              ("current", "s--", "inline, downstream leg, current = v"),
                              ("side", "^-", "side by side, mean of both legs")):
        runs = sorted((j["spacing_over_d"], n) for n, j in done.items() if n.startswith(group))
        if not runs:
            continue
        s = [r[0] for r in runs]
        if group == "side":
            m = [0.5 * (done[n]["leg1_shadow_factor"] + done[n]["leg2_shadow_factor"]) for _, n in runs]
            p = [0.5 * (done[n]["leg1_shadow_factor_peak"] + done[n]["leg2_shadow_factor_peak"])
                 for _, n in runs]
        else:
            m = [done[n]["leg2_shadow_factor"] for _, n in runs]
            p = [done[n]["leg2_shadow_factor_peak"] for _, n in runs]
        ax[0].plot(s, m, style, label=lab)
        ax[1].plot(s, p, style, label=lab)
    for k, t in enumerate(("mean load", "mean peak load")):
        ax[k].axhline(1, color="k", lw=0.8)
        ax[k].axvline(4, color="grey", ls=":", lw=0.8)
        ax[k].set_xlabel("spacing s / D")
        ax[k].set_ylabel(f"shadow factor ({t} / isolated)")
        ax[k].grid(alpha=0.3)
        ax[k].legend(fontsize=8)
    fig.suptitle("Shadow factor against leg spacing (IceFloe: s < 4 D jamming-prone)")
    fig.tight_layout()
    fig.savefig(os.path.join(docs, "shadow_spacing.png"), dpi=110)
    plt.close(fig)
    # square: per-leg factors against the drift angle, IceFloe's rule beside
    runs = sorted((j["drift_angle_deg"], n) for n, j in done.items() if n.startswith("square"))
    if runs:
        fig, ax = plt.subplots(figsize=(8, 4.2))
        w = 0.2
        for i in range(4):
            xs = [k + (i - 1.5) * w for k in range(len(runs))]
            ax.bar(xs, [done[n][f"leg{i + 1}_shadow_factor"] or 0 for _, n in runs], w,
                   label=f"leg{i + 1} (DEM, mean)")
            ax.plot(xs, [done[n][f"leg{i + 1}_icefloe_factor"] for _, n in runs], "kx")
        ax.plot([], [], "kx", label="IceFloe rule (0 or 1)")
        ax.set_xticks(range(len(runs)), [f"{a:g}°" for a, _ in runs])
        ax.set_xlabel("drift angle")
        ax.set_ylabel("shadow factor")
        ax.axhline(1, color="k", lw=0.8)
        ax.grid(alpha=0.3, axis="y")
        ax.legend(fontsize=8)
        ax.set_title("4 legs on a square, spacing 3 D")
        fig.tight_layout()
        fig.savefig(os.path.join(docs, "shadow_square.png"), dpi=110)
        plt.close(fig)
    # total load against the sum of isolated loads
    fig, ax = plt.subplots(figsize=(6.5, 5))
    mk = {"inline": "o", "side": "^", "square": "s", "current": "D", "oblique": "v"}
    top = 0
    for n, j in sorted(done.items()):
        g = n.split("_")[0]
        x = j["sum_isolated_mean_force_x_n"] / 1e3
        y = j["total_mean_force_x_n"] / 1e3
        top = max(top, x, y)
        ax.plot(x, y, mk.get(g, "o"), label=n)
    xx = [0, 1.1 * top]
    ax.plot(xx, xx, "k-", lw=0.8, label="= Σ isolated")
    ax.fill_between(xx, [0.53 * v for v in xx], [0.9 * v for v in xx], color="tab:green",
                    alpha=0.15, label="model tests 0.53–0.9 Σ isolated")
    ax.set_xlabel("Σ isolated-leg mean load [kN]")
    ax.set_ylabel("jacket mean load (sum of legs) [kN]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    ax.set_title("Total load against the algebraic sum")
    fig.tight_layout()
    fig.savefig(os.path.join(docs, "total_vs_isolated.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
