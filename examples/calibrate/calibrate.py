#!/usr/bin/python3
"""Calibration and sensitivity driver for the icedem lab tests.

Runs the two example programs (uniaxial_compression, three_point_bending) and

  sweep    one-factor-at-a-time sweeps around the defaults: bond tensile strength, bond shear
           strength, bond modulus, stiffness ratio, bond friction, inter-particle friction,
           particle size (depth / d), seed and a quasi-static check (half loading speed).
           Writes sweep.csv (one row per run), fits.csv (linear fits with R^2), size.csv
           (speed against error), quasistatic.csv and one PNG per factor, all in --out.
  inverse  finds sigma_b^n and sigma_b^s (and E_b with --target-modulus) that give the target
           flexural and compressive strengths (and compression modulus) at --particle-diameter,
           by secant (Broyden) iterations on the 2x2 (3x3) system, writes --out/params.json and
           verifies it by running both examples with --params params.json. --packing (both
           specimens on the sheet's lattice), --compression-width-over-d, --bending-width,
           --strength-cov with --seeds (strengths as means over seeds), --start-from.
  lattice  the specimens' lattice and orientation: compression blocks of hcp along each axis
           and fcc, bending beams of sc, hcp and fcc at several widths (lattice.csv).
  blocksize  a calibration's sigma_c on blocks K d wide (blocksize.csv): its size limit.

Usage:
  /usr/bin/python3 examples/calibrate/calibrate.py --bin /tmp/fcal/bin --out docs/calibration sweep
  /usr/bin/python3 examples/calibrate/calibrate.py --bin /tmp/fcal/bin --out docs/calibration inverse \
      [--target-flexural 0.6e6] [--target-compressive 2.0e6] [--target-modulus E] [--particle-diameter 0.05]

Every run uses --threads 1 (override with --threads) and one run at a time. Runs are cached in
--work (default /tmp/icedem_calibrate) keyed by program and options, so an interrupted sweep
resumes where it stopped; --no-cache forces fresh runs. Standard library + numpy + matplotlib.
"""
import argparse
import csv
import hashlib
import io
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

PROGRAMS = {"compression": "uniaxial_compression", "bending": "three_point_bending"}

# The defaults of the examples (examples/common/cli.hpp, the two main.cpp). Only what we sweep.
DEFAULTS = {
    "bond-tensile-strength": 0.6e6,
    "bond-shear-strength": 0.6e6,
    "bond-modulus": 1e9,
    "stiffness-ratio": 2.5,
    "bond-friction": 0.3,
    "friction": 0.3,
    "seed": 1,
    "particle-diameter": 0.05,
}
LOADING_SPEED = {"compression": 0.05, "bending": 0.01}
BENDING_DEPTH = 0.25  # three_point_bending --depth default [m]
COMPRESSION_WIDTH = 0.3  # uniaxial_compression --width/--depth default [m]

# One-factor-at-a-time sweeps: (name in the CSV, option, values, tests)
SWEEPS = [
    ("bond_tensile_strength", "bond-tensile-strength", [0.3e6, 0.6e6, 0.9e6, 1.2e6], ("compression", "bending")),
    ("bond_shear_strength", "bond-shear-strength", [0.3e6, 0.6e6, 0.9e6, 1.2e6], ("compression", "bending")),
    # both bond strengths scaled together (sigma_b^n = sigma_b^s = value)
    ("bond_strength_both", ("bond-tensile-strength", "bond-shear-strength"), [0.3e6, 0.6e6, 0.9e6, 1.2e6], ("compression", "bending")),
    ("bond_modulus", "bond-modulus", [0.5e9, 1e9, 2e9, 4e9], ("compression", "bending")),
    ("stiffness_ratio", "stiffness-ratio", [1.5, 2.5, 3.5], ("compression", "bending")),
    ("bond_friction", "bond-friction", [0.1, 0.3, 0.5], ("compression", "bending")),
    ("friction", "friction", [0.0, 0.3, 0.6, 0.9], ("compression", "bending")),
    ("seed", "seed", [1, 2, 3], ("compression", "bending")),
    # inter-particle friction in a heterogeneous specimen: per-bond strength scatter (normal,
    # coefficient of variation 0.3) lets bonds break progressively before the peak, so contacts
    # between broken neighbours carry load while the specimen still holds
    ("friction_heterogeneous", "friction", [0.0, 0.3, 0.6, 0.9], ("compression", "bending"),
     {"strength-cov": 0.3}),
    # the same at the calibrated bond strengths (docs/calibration/params.json: shear-weak bonds,
    # sigma_b^s = 0.2 sigma_b^n, the regime of real ice, sigma_c / sigma_f ~ 3.3)
    ("friction_calibrated", "friction", [0.0, 0.3, 0.6, 0.9], ("compression", "bending"),
     {"strength-cov": 0.3, "bond-tensile-strength": 922527.6814055953,
      "bond-shear-strength": 180703.96700321528}),
]
DEFAULT_SIZES = [3, 4, 5, 6]  # depth / d of the bending beam

CSV_FIELDS = [
    "parameter", "value", "test", "sigma_c", "sigma_f", "modulus", "wall_s", "bonds_broken",
    "bonds_broken_tensile", "bonds_broken_shear", "particles", "bonds", "steps",
    "particle_diameter", "depth_over_d", "bond_tensile_strength", "bond_shear_strength",
    "bond_modulus", "stiffness_ratio", "bond_friction", "friction", "seed", "loading_speed",
    "stop_reason", "extra_options",
]


# --------------------------------------------------------------------------------------------
# files


def write_atomic(path, text):
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".tmp_", dir=d)
    try:
        with os.fdopen(fd, "w", newline="") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_csv(path, fields, rows):
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=fields, extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: fmt(r.get(k, "")) for k in fields})
    write_atomic(path, buf.getvalue())


def fmt(v):
    if isinstance(v, float):
        return "%.6g" % v
    return v


def savefig_atomic(fig, path):
    d = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".tmp_", suffix=".png", dir=d)
    os.close(fd)
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, path)


# --------------------------------------------------------------------------------------------
# running the examples


class Runner:
    def __init__(self, bindir, work, threads, use_cache, log=True):
        self.bindir = bindir
        self.work = work
        self.threads = threads
        self.use_cache = use_cache
        self.log = log
        os.makedirs(work, exist_ok=True)
        self.cache_path = os.path.join(work, "cache.jsonl")
        self.cache = {}
        if use_cache and os.path.exists(self.cache_path):
            with open(self.cache_path) as f:
                for line in f:
                    try:
                        e = json.loads(line)
                        self.cache[e["key"]] = e["summary"]
                    except (ValueError, KeyError):
                        pass
        for t, p in PROGRAMS.items():
            exe = os.path.join(bindir, p)
            if not os.access(exe, os.X_OK):
                sys.exit("calibrate.py: no executable %s (--bin)" % exe)

    def run(self, test, opts, params_file=None):
        """Runs one example with the given options ({name: value}); returns its summary dict
        (the JSON object of its last stdout line) with wall_s measured here too."""
        exe = os.path.join(self.bindir, PROGRAMS[test])
        args = []
        for k in sorted(opts):
            args += ["--" + k, repr_opt(opts[k])]
        key_src = json.dumps([PROGRAMS[test], args, params_file and open(params_file).read()])
        key = hashlib.sha1(key_src.encode()).hexdigest()[:16]
        if self.use_cache and key in self.cache:
            return self.cache[key]
        out = os.path.join(self.work, "runs", "%s_%s" % (test, key))
        cmd = [exe] + args + ["--threads", str(self.threads), "--out", out, "--quiet", "--no-plot"]
        if params_file:
            cmd += ["--params", params_file]
        if self.log:
            print("  run %s %s" % (PROGRAMS[test], " ".join(args) + (" --params " + params_file if params_file else "")),
                  flush=True)
        t0 = time.perf_counter()
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        wall = time.perf_counter() - t0
        if p.returncode != 0:
            raise RuntimeError("%s failed (%d): %s" % (" ".join(cmd), p.returncode, p.stderr.strip()[-500:]))
        lines = [l for l in p.stdout.splitlines() if l.strip()]
        s = json.loads(lines[-1])
        s["wall_s_driver"] = wall
        if self.log:
            main = s.get("compressive_strength_pa", s.get("flexural_strength_pa"))
            print("    -> %.4g Pa, %.1f s" % (main, wall), flush=True)
        self.cache[key] = s
        with open(self.cache_path, "a") as f:
            f.write(json.dumps({"key": key, "cmd": cmd, "summary": s}) + "\n")
        return s


def repr_opt(v):
    if isinstance(v, float):
        return "%.10g" % v
    return str(v)


def row_of(parameter, value, test, opts, s, extra=""):
    d = opts.get("particle-diameter", DEFAULTS["particle-diameter"])
    r = {
        "parameter": parameter, "value": value, "test": test,
        "sigma_c": s.get("compressive_strength_pa", ""),
        "sigma_f": s.get("flexural_strength_pa", ""),
        "modulus": s.get("youngs_modulus_pa", s.get("effective_modulus_pa", "")),
        "wall_s": s.get("wall_s", s.get("wall_s_driver")),
        "bonds_broken": s.get("bonds_broken", ""),
        "bonds_broken_tensile": s.get("bonds_broken_tensile", ""),
        "bonds_broken_shear": s.get("bonds_broken_shear", ""),
        "particles": s.get("particles", ""), "bonds": s.get("bonds", ""), "steps": s.get("steps", ""),
        "particle_diameter": d,
        "depth_over_d": (BENDING_DEPTH if test == "bending" else COMPRESSION_WIDTH) / d,
        "bond_tensile_strength": opts.get("bond-tensile-strength", DEFAULTS["bond-tensile-strength"]),
        "bond_shear_strength": opts.get("bond-shear-strength", DEFAULTS["bond-shear-strength"]),
        "bond_modulus": opts.get("bond-modulus", DEFAULTS["bond-modulus"]),
        "stiffness_ratio": opts.get("stiffness-ratio", DEFAULTS["stiffness-ratio"]),
        "bond_friction": opts.get("bond-friction", DEFAULTS["bond-friction"]),
        "friction": opts.get("friction", DEFAULTS["friction"]),
        "seed": opts.get("seed", DEFAULTS["seed"]),
        "loading_speed": opts.get("loading-speed", LOADING_SPEED[test]),
        "stop_reason": s.get("stop_reason", ""),
        "extra_options": extra,
    }
    return r


def base_opts():
    return dict(DEFAULTS)


# --------------------------------------------------------------------------------------------
# fits and plots


def linfit(x, y):
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    a, b = np.polyfit(x, y, 1)
    yhat = a * x + b
    ss_res = float(np.sum((y - yhat) ** 2))
    ss_tot = float(np.sum((y - y.mean()) ** 2))
    r2 = 1.0 - ss_res / ss_tot if ss_tot > 0 else float("nan")
    return float(a), float(b), r2


def plot_factor(outdir, parameter, rows, xlabel, xscale=1.0, logx=False, extra_modulus=False, wall_axis=False):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for test, key, lab, mk in (("compression", "sigma_c", r"$\sigma_c$ (uniaxial compression)", "o-"),
                               ("bending", "sigma_f", r"$\sigma_f$ (three-point bending)", "s-")):
        rr = sorted([r for r in rows if r["parameter"] == parameter and r["test"] == test], key=lambda r: float(r["value"]))
        if not rr:
            continue
        x = [float(r["value"]) * xscale for r in rr]
        y = [float(r[key]) / 1e6 for r in rr]
        ax.plot(x, y, mk, label=lab)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("strength [MPa]")
    if logx:
        ax.set_xscale("log")
    ax.grid(True, alpha=0.3)
    if extra_modulus or wall_axis:
        ax2 = ax.twinx()
        if extra_modulus:
            for test, mk, lab in (("compression", "o--", "E (compression)"), ("bending", "s--", "E_eff (bending)")):
                rr = sorted([r for r in rows if r["parameter"] == parameter and r["test"] == test], key=lambda r: float(r["value"]))
                if rr:
                    ax2.plot([float(r["value"]) * xscale for r in rr], [float(r["modulus"]) / 1e9 for r in rr], mk,
                             color="gray", alpha=0.8, label=lab)
            ax2.set_ylabel("modulus [GPa] (dashed, gray)")
        else:
            for test, mk, lab in (("bending", "s:", "wall time (bending)"), ("compression", "o:", "wall time (compression)")):
                rr = sorted([r for r in rows if r["parameter"] == parameter and r["test"] == test], key=lambda r: float(r["value"]))
                if rr:
                    ax2.plot([float(r["value"]) * xscale for r in rr], [float(r["wall_s"]) for r in rr], mk,
                             color="gray", alpha=0.8, label=lab)
            ax2.set_ylabel("wall time, one core [s] (dotted, gray)")
        h1, l1 = ax.get_legend_handles_labels()
        h2, l2 = ax2.get_legend_handles_labels()
        ax.legend(h1 + h2, l1 + l2, fontsize=8, loc="best")
    else:
        ax.legend(fontsize=8, loc="best")
    ax.set_title("icedem lab tests: sweep of %s" % parameter.replace("_", " "), fontsize=10)
    fig.tight_layout()
    savefig_atomic(fig, os.path.join(outdir, "sweep_%s.png" % parameter))
    plt.close(fig)


# --------------------------------------------------------------------------------------------
# sweep


def cmd_lattice(a, runner):
    """The specimens' lattice and orientation (docs/calibration.md section 7), at d = 0.1 m:
    compression blocks 12 d wide (1.2 x 1.2 x 2.4 m) of hcp loaded along each lattice axis and
    of fcc along two cube axes; three-point bending beams 0.2 m deep (the cone sheets' ice) of
    sc, hcp and fcc at several widths. Writes lattice.csv."""
    os.makedirs(a.out, exist_ok=True)
    d = 0.1
    block = {"width": 1.2, "depth": 1.2, "height": 2.4}
    weak = {"bond-tensile-strength": 3e5, "bond-shear-strength": 3e5, "strength-cov": 0.1}
    cases = []
    for seed in range(1, a.seeds + 1):
        for lat, axis, extra in (("hcp", "x", {}), ("hcp", "y", {}), ("hcp", "z", {}),
                                 ("hcp", "x", {"friction": 0.0}), ("fcc", "z", {}),
                                 ("fcc", "x", {})):
            o = dict(base_opts(), **block, **weak, **extra)
            o.update({"particle-diameter": d, "packing": lat, "loading-axis": axis, "seed": seed})
            cases.append(("compression", lat, axis, 1.2, o))
        for lat, widths, strengths in (
                ("sc", (0.25, 1.5), [{}]),
                ("hcp", (0.35, 0.5, 0.75, 1.0, 1.5, 3.0, 4.5), [{"strength-cov": 0.0}, {"strength-cov": 0.1}]),
                ("fcc", (0.5, 1.5, 3.0), [dict(weak)])):
            for w in widths:
                for st in strengths:
                    if lat != "hcp" and seed > 1 and not st.get("strength-cov"):
                        continue
                    o = dict(base_opts(), **st)
                    o.update({"particle-diameter": d, "packing": lat, "depth": 0.2, "width": w,
                              "seed": seed})
                    cases.append(("bending", lat, "x", w, o))
    rows = []
    for test, lat, axis, w, o in cases:
        r = runner.run(test, o)
        rows.append({
            "test": test, "packing": lat, "loading_axis": axis if test == "compression" else "",
            "width_m": w, "seed": o["seed"], "friction": o["friction"],
            "bond_tensile_strength": o["bond-tensile-strength"],
            "bond_shear_strength": o["bond-shear-strength"], "strength_cov": o.get("strength-cov", 0),
            "sigma_c": r.get("compressive_strength_pa", ""), "sigma_f": r.get("flexural_strength_pa", ""),
            "modulus": r.get("youngs_modulus_pa", r.get("effective_modulus_pa", "")),
            "bonds_broken": r["bonds_broken"], "bonds_broken_at_peak": r.get("bonds_broken_at_peak", ""),
            "stop_reason": r.get("stop_reason", ""), "particles": r["particles"], "wall_s": r["wall_s"]})
    write_csv(os.path.join(a.out, "lattice.csv"), list(rows[0].keys()), rows)
    print("wrote %s (%d runs)" % (os.path.join(a.out, "lattice.csv"), len(rows)))
    return 0


def cmd_blocksize(a, runner):
    """sigma_c of a calibration (--params) on compression blocks K d wide and deep, 2 K d tall,
    for each K of --sizes: how far the calibration's block is from its size limit. Means over
    --seeds seeds when the file has strength scatter. Writes blocksize.csv in --out."""
    os.makedirs(a.out, exist_ok=True)
    with open(a.params) as f:
        p = json.load(f)
    d = float(p["particle-diameter"])
    nseeds = a.seeds if float(p.get("strength-cov", 0)) > 0 else 1
    rows = []
    for K in [float(k) for k in a.sizes.split(",")]:
        w = K * d
        o = {"width": w, "depth": w, "height": 2 * w}
        vals = []
        for seed in range(1, nseeds + 1):
            r = runner.run("compression", dict(o, seed=seed), params_file=a.params)
            vals.append(r["compressive_strength_pa"])
            rows.append({"width_over_d": K, "seed": seed, "sigma_c": r["compressive_strength_pa"],
                         "modulus": r["youngs_modulus_pa"], "particles": r["particles"],
                         "wall_s": r["wall_s"]})
        m = sum(vals) / len(vals)
        sd = float(np.std(vals, ddof=1)) if len(vals) > 1 else float("nan")
        rows.append({"width_over_d": K, "seed": "mean", "sigma_c": m, "modulus": "",
                     "particles": rows[-1]["particles"], "wall_s": "", "sigma_c_seed_sd": sd})
        print("K = %g: sigma_c %.4g Pa (sd %.3g over %d seeds)" % (K, m, sd, len(vals)), flush=True)
    fields = ["width_over_d", "seed", "sigma_c", "sigma_c_seed_sd", "modulus", "particles", "wall_s"]
    for r in rows:
        r.setdefault("sigma_c_seed_sd", "")
    write_csv(os.path.join(a.out, "blocksize.csv"), fields, rows)
    return 0


def cmd_sweep(a, runner):
    out = a.out
    os.makedirs(out, exist_ok=True)
    rows = []
    csv_path = os.path.join(out, "sweep.csv")
    only = set(a.only.split(",")) if a.only else None
    if only and os.path.exists(csv_path):
        # a partial rerun keeps the other sweeps' rows of the existing table
        rerun = set(only) | ({"depth_over_d"} if "size" in only else set()) | \
            ({"loading_speed_factor"} if "quasistatic" in only else set())
        with open(csv_path) as f:
            rows = [r for r in csv.DictReader(f) if r["parameter"] not in rerun]

    def record(parameter, value, test, opts, extra=""):
        s = runner.run(test, opts)
        rows.append(row_of(parameter, value, test, opts, s, extra))
        write_csv(csv_path, CSV_FIELDS, rows)
        return s

    for entry in SWEEPS:
        name, opt, values, tests = entry[:4]
        fixed = entry[4] if len(entry) > 4 else {}
        if only and name not in only:
            continue
        print("sweep %s" % name, flush=True)
        for v in values:
            for t in tests:
                o = base_opts()
                o.update(fixed)
                for k in (opt if isinstance(opt, tuple) else (opt,)):
                    o[k] = v
                record(name, v, t, o, " ".join("--%s %s" % kv for kv in sorted(fixed.items())))

    sizes = [float(x) for x in a.sizes.split(",")]
    if not only or "size" in only:
        print("sweep particle size (depth / d)", flush=True)
        tests = ("bending", "compression") if not a.size_bending_only else ("bending",)
        for n in sizes:
            for t in tests:
                o = base_opts()
                o["particle-diameter"] = BENDING_DEPTH / n
                record("depth_over_d", n, t, o)
        # compression is cheaper per particle (fewer steps to the peak): finer sizes for it alone
        for n in [float(x) for x in a.compression_sizes.split(",") if x]:
            if n in sizes:
                continue
            o = base_opts()
            o["particle-diameter"] = BENDING_DEPTH / n
            record("depth_over_d", n, "compression", o)

    if not only or "quasistatic" in only:
        print("quasi-static check (half loading speed)", flush=True)
        for f in (1.0, 0.5):
            for t in ("compression", "bending"):
                o = base_opts()
                if f != 1.0:
                    o["loading-speed"] = LOADING_SPEED[t] * f
                record("loading_speed_factor", f, t, o)

    write_csv(csv_path, CSV_FIELDS, rows)
    analyse(out, rows)


def analyse(out, rows):
    def sel(p, t):
        return sorted([r for r in rows if r["parameter"] == p and r["test"] == t], key=lambda r: float(r["value"]))

    # linear fits against the bond strengths
    fits = []
    for p in ("bond_tensile_strength", "bond_shear_strength", "bond_strength_both", "bond_modulus"):
        for t, key in (("compression", "sigma_c"), ("bending", "sigma_f")):
            rr = sel(p, t)
            if len(rr) < 2:
                continue
            x = [float(r["value"]) for r in rr]
            y = [float(r[key]) for r in rr]
            sl, ic, r2 = linfit(x, y)
            fits.append({"x": p, "y": key, "points": len(rr), "x_min": min(x), "x_max": max(x),
                         "slope": sl, "intercept_pa": ic, "r2": r2,
                         "y_min_pa": min(y), "y_max_pa": max(y)})
            if p == "bond_modulus":
                ym = [float(r["modulus"]) for r in rr]
                sl, ic, r2 = linfit(x, ym)
                fits.append({"x": p, "y": "modulus_" + t, "points": len(rr), "x_min": min(x), "x_max": max(x),
                             "slope": sl, "intercept_pa": ic, "r2": r2, "y_min_pa": min(ym), "y_max_pa": max(ym)})
    if fits:
        write_csv(os.path.join(out, "fits.csv"),
                  ["x", "y", "points", "x_min", "x_max", "slope", "intercept_pa", "r2", "y_min_pa", "y_max_pa"], fits)
        for f in fits:
            print("fit %-22s %-20s slope %.4g intercept %.4g Pa R^2 %.5f" % (f["x"], f["y"], f["slope"], f["intercept_pa"], f["r2"]))

    # relative spread of each factor (how much it moves each strength)
    spread = []
    for name in [e[0] for e in SWEEPS] + ["depth_over_d", "loading_speed_factor"]:
        for t, key in (("compression", "sigma_c"), ("bending", "sigma_f"), ("compression", "modulus"), ("bending", "modulus")):
            rr = sel(name, t)
            if len(rr) < 2:
                continue
            y = [float(r[key]) for r in rr]
            spread.append({"parameter": name, "test": t, "quantity": key, "points": len(rr),
                           "value_min": float(rr[0]["value"]), "value_max": float(rr[-1]["value"]),
                           "at_min": y[0], "at_max": y[-1], "min": min(y), "max": max(y),
                           "change_pct": 100.0 * (y[-1] - y[0]) / y[0] if y[0] else float("nan"),
                           "range_pct_of_mean": 100.0 * (max(y) - min(y)) / (sum(y) / len(y))})
    if spread:
        write_csv(os.path.join(out, "sensitivity.csv"),
                  ["parameter", "test", "quantity", "points", "value_min", "value_max", "at_min", "at_max", "min",
                   "max", "change_pct", "range_pct_of_mean"], spread)

    # speed against error (particle size)
    size_rows = []
    for t, key in (("bending", "sigma_f"), ("compression", "sigma_c")):
        rr = sel("depth_over_d", t)
        if not rr:
            continue
        ref = float(rr[-1][key])
        for r in rr:
            size_rows.append({"test": t, "depth_over_d": float(r["value"]), "particle_diameter_m": float(r["particle_diameter"]),
                              "specimen_over_d": float(r["depth_over_d"]),
                              "particles": r["particles"], "strength_pa": float(r[key]),
                              "error_vs_finest_pct": 100.0 * (float(r[key]) - ref) / ref, "wall_s": float(r["wall_s"]),
                              "steps": r["steps"]})
    if size_rows:
        write_csv(os.path.join(out, "size.csv"),
                  ["test", "depth_over_d", "particle_diameter_m", "specimen_over_d", "particles", "strength_pa",
                   "error_vs_finest_pct", "wall_s", "steps"], size_rows)

    # quasi-static
    qs = []
    for t, key in (("compression", "sigma_c"), ("bending", "sigma_f")):
        rr = {float(r["value"]): r for r in sel("loading_speed_factor", t)}
        if 1.0 in rr and 0.5 in rr:
            a0, a1 = float(rr[1.0][key]), float(rr[0.5][key])
            qs.append({"test": t, "quantity": key, "speed_m_s": float(rr[1.0]["loading_speed"]), "at_speed_pa": a0,
                       "half_speed_m_s": float(rr[0.5]["loading_speed"]), "at_half_speed_pa": a1,
                       "change_pct": 100.0 * (a1 - a0) / a0})
    if qs:
        write_csv(os.path.join(out, "quasistatic.csv"),
                  ["test", "quantity", "speed_m_s", "at_speed_pa", "half_speed_m_s", "at_half_speed_pa", "change_pct"], qs)
        for q in qs:
            print("quasi-static %s: %.4g -> %.4g Pa (%+.2f %%)" % (q["test"], q["at_speed_pa"], q["at_half_speed_pa"], q["change_pct"]))

    # plots
    labels = {
        "bond_tensile_strength": (r"bond tensile strength $\sigma_b^n$ [MPa]", 1e-6, False, False, False),
        "bond_shear_strength": (r"bond shear strength $\sigma_b^s$ [MPa]", 1e-6, False, False, False),
        "bond_strength_both": (r"bond strengths $\sigma_b^n = \sigma_b^s$ [MPa]", 1e-6, False, False, False),
        "bond_modulus": (r"bond modulus $E_b$ [GPa]", 1e-9, True, True, False),
        "stiffness_ratio": (r"stiffness ratio $\kappa = k_n / k_s$", 1.0, False, True, False),
        "bond_friction": (r"bond friction $\mu_b$", 1.0, False, False, False),
        "friction": (r"inter-particle friction $\mu$", 1.0, False, False, False),
        "friction_heterogeneous": (r"inter-particle friction $\mu$ (bond strength scatter, CoV 0.3)", 1.0, False, False, False),
        "friction_calibrated": (r"inter-particle friction $\mu$ (calibrated bonds, scatter CoV 0.3)", 1.0, False, False, False),
        "seed": ("seed", 1.0, False, False, False),
        "depth_over_d": ("bending depth / particle diameter  (compression width / d = 1.2x)", 1.0, False, False, True),
        "loading_speed_factor": ("loading speed / default speed", 1.0, False, False, False),
    }
    for p, (xl, sc, logx, em, wa) in labels.items():
        if any(r["parameter"] == p for r in rows):
            plot_factor(out, p, rows, xl, sc, logx, em, wa)


# --------------------------------------------------------------------------------------------
# inverse


def cmd_inverse(a, runner):
    out = a.out
    os.makedirs(out, exist_ok=True)
    d = a.particle_diameter
    targets = [a.target_flexural, a.target_compressive]
    use_e = a.target_modulus is not None
    if use_e:
        targets.append(a.target_modulus)
    targets = np.array(targets, float)
    hist = []
    # the bending beam's depth: the level-ice thickness the parameters are for (a sheet of
    # thickness h holds h / d spheres through its depth, and sigma_f depends on that count)
    bend_extra = {"depth": a.bending_depth} if a.bending_depth else {}
    # an fcc / hcp beam's free side faces are weaker than its inside (their rows have fewer
    # bonds): a narrow beam understates the sheet's strength (docs/calibration.md), --bending-width
    if a.bending_width:
        bend_extra["width"] = a.bending_width
    # the sheet's own lattice (--packing: both specimens) and a compression block wide enough to
    # be near its size limit (--compression-width-over-d K: K d square, 2 K d tall), loaded along
    # the lattice axis the sheet is loaded along (--compression-axis x for a sheet pushed along x)
    comp_extra = {}
    if a.compression_width_over_d:
        w = a.compression_width_over_d * d
        comp_extra = {"width": w, "depth": w, "height": 2 * w}
    if a.compression_axis:
        comp_extra["loading-axis"] = a.compression_axis
    if a.packing:
        bend_extra["packing"] = a.packing
        comp_extra["packing"] = a.packing
    # sigma_c at the size limit: blocks K d and K2 d wide, extrapolated in 1 / K (the weaker
    # free side faces make sigma_c(K) = sigma_inf - c / K; docs/calibration.md section 7)
    comp_extra2 = None
    if a.compression_extrapolate:
        if not a.compression_width_over_d or a.compression_extrapolate <= a.compression_width_over_d:
            sys.exit("calibrate.py: --compression-extrapolate K2 needs --compression-width-over-d K < K2")
        w2 = a.compression_extrapolate * d
        comp_extra2 = dict(comp_extra, width=w2, depth=w2, height=2 * w2)
    K1, K2 = a.compression_width_over_d, a.compression_extrapolate

    def sigma_c_of(o, params_file=None):
        """(sigma_c used as the compressive strength, the K block's run, the K2 block's or None)"""
        r1 = mean_run("compression", dict(o, **comp_extra), params_file=params_file)
        if comp_extra2 is None:
            return r1["compressive_strength_pa"], r1, None
        r2 = mean_run("compression", dict(o, **comp_extra2), params_file=params_file)
        s1, s2 = r1["compressive_strength_pa"], r2["compressive_strength_pa"]
        return s2 + (s2 - s1) * K1 / (K2 - K1), r1, r2


    base = base_opts()
    base["particle-diameter"] = d
    for k in ("stiffness-ratio", "bond-friction", "friction", "seed", "strength-cov"):
        v = getattr(a, k.replace("-", "_"))
        if v is not None:
            base[k] = v
    # with strength scatter the strengths are means over seeds (the scatter is the only thing a
    # seed changes in a regular lattice without jitter)
    seeds = [base["seed"] + k for k in range(a.seeds)] if base.get("strength-cov") else [base["seed"]]

    def mean_run(test, o, params_file=None):
        rs = [runner.run(test, dict(o, seed=k), params_file=params_file) for k in seeds]
        m = dict(rs[0])
        for key in ("flexural_strength_pa", "compressive_strength_pa", "youngs_modulus_pa",
                    "effective_modulus_pa", "wall_s"):
            if key in m:
                vals = [r[key] for r in rs]
                m[key] = sum(vals) / len(vals) if key != "wall_s" else sum(vals)
                if key != "wall_s" and len(vals) > 1:
                    m[key + "_seed_sd"] = float(np.std(vals, ddof=1))
        return m

    def evaluate(x, tag):
        o = dict(base)
        o["bond-tensile-strength"] = float(x[0])
        o["bond-shear-strength"] = float(x[1])
        if use_e:
            o["bond-modulus"] = float(x[2])
        sb = mean_run("bending", dict(o, **bend_extra))
        sig_c, sc, sc2 = sigma_c_of(o)
        y = [sb["flexural_strength_pa"], sig_c]
        if use_e:
            y.append(sc["youngs_modulus_pa"])
        y = np.array(y, float)
        err = 100.0 * (y - targets) / targets
        h = {"iteration": tag, "bond_tensile_strength": x[0], "bond_shear_strength": x[1],
             "bond_modulus": x[2] if use_e else base["bond-modulus"],
             "sigma_f": y[0], "sigma_c": y[1], "modulus_compression": sc["youngs_modulus_pa"],
             "modulus_bending": sb["effective_modulus_pa"],
             "err_f_pct": err[0], "err_c_pct": err[1], "err_e_pct": err[2] if use_e else "",
             "sigma_c_block": sc["compressive_strength_pa"],
             "sigma_c_block2": sc2["compressive_strength_pa"] if sc2 else "",
             "wall_s": sb["wall_s"] + sc["wall_s"] + (sc2["wall_s"] if sc2 else 0)}
        hist.append(h)
        print("iter %s: sn %.4g ss %.4g Eb %.4g -> sf %.4g (%+.2f %%) sc %.4g (%+.2f %%)%s" % (
            tag, x[0], x[1], h["bond_modulus"], y[0], err[0], y[1], err[1],
            (" E %.4g (%+.2f %%)" % (y[2], err[2])) if use_e else ""), flush=True)
        write_csv(os.path.join(out, "inverse.csv"), list(hist[0].keys()), hist)
        return y

    # initial point and Jacobian: from the linear model of the sweep (Jacobian of [sigma_f,
    # sigma_c] against [sigma_b^n, sigma_b^s]) when a sweep.csv is given, else finite differences.
    if a.start_from:
        # the starting point from another calibration (e.g. a neighbouring particle size)
        with open(a.start_from) as f:
            sp = json.load(f)
        for k in ("bond-tensile-strength", "bond-shear-strength") + (("bond-modulus",) if use_e else ()):
            base[k] = float(sp[k])
    x = np.array([base["bond-tensile-strength"], base["bond-shear-strength"]] + ([base["bond-modulus"]] if use_e else []), float)
    n = len(x)
    y = evaluate(x, 0)
    J = None
    if a.sweep_csv and os.path.exists(a.sweep_csv):
        J = jacobian_from_sweep(a.sweep_csv, use_e, d)
        if J is not None:
            print("initial Jacobian from %s:\n%s" % (a.sweep_csv, J))
    if J is None and a.max_iter > 0 and not np.all(np.abs(y - targets) / targets < a.tol):
        J = np.zeros((n, n))
        for i in range(n):
            xp = x.copy()
            xp[i] *= a.fd_step
            yp = evaluate(xp, "fd%d" % i)
            J[:, i] = (yp - y) / (xp[i] - x[i])
    # strengths are nearly proportional to the bond strengths: a homogeneous model (y = J x)
    # is a good first guess; afterwards Broyden secant updates
    it = 0
    while True:
        err = np.abs(y - targets) / targets
        if np.all(err < a.tol) or it >= a.max_iter:
            break
        it += 1
        dx = np.linalg.solve(J, targets - y)
        # keep steps sane: at most a factor 2 per iteration, positive values
        xn = x + dx
        xn = np.clip(xn, x / 2.0, x * 2.0)
        yn = evaluate(xn, it)
        s = xn - x
        J = J + np.outer((yn - y) - J @ s, s) / float(s @ s)
        x, y = xn, yn

    best = min(hist, key=lambda h: max(abs(h["err_f_pct"]), abs(h["err_c_pct"]), abs(h["err_e_pct"]) if use_e else 0))
    params = {
        "particle-diameter": d,
        "bond-tensile-strength": best["bond_tensile_strength"],
        "bond-shear-strength": best["bond_shear_strength"],
        "bond-modulus": best["bond_modulus"],
        "stiffness-ratio": base["stiffness-ratio"],
        "bond-friction": base["bond-friction"],
        "friction": base["friction"],
        "seed": base["seed"],
        # without --packing, packing is left to each program's default on purpose (see
        # docs/calibration.md): uniaxial_compression uses hcp (sc never fails along its axis),
        # three_point_bending sc; with --packing both specimens and the sheet use it.
        "packing_compression": a.packing or "hcp",
        "packing_bending": a.packing or "sc",
        "target_flexural_strength_pa": a.target_flexural,
        "target_compressive_strength_pa": a.target_compressive,
        "calibration_iterations": it,
    }
    if a.packing:
        params["packing"] = a.packing
    if a.compression_axis:
        params["loading-axis"] = a.compression_axis
    if base.get("strength-cov"):
        params["strength-cov"] = base["strength-cov"]
        params["calibration_seeds"] = len(seeds)
    if a.bending_depth:
        params["calibration_bending_depth_m"] = a.bending_depth
    if a.bending_width:
        params["calibration_bending_width_m"] = a.bending_width
    for k in ("width", "depth", "height"):
        if k in comp_extra:
            params["calibration_compression_%s_m" % k] = comp_extra[k]
    if use_e:
        params["target_youngs_modulus_pa"] = a.target_modulus
    ppath = os.path.join(out, "params.json")
    write_atomic(ppath, json.dumps(params, indent=2) + "\n")

    # verify: both examples with --params params.json, nothing else but the run options
    print("verify with --params %s" % ppath, flush=True)
    vb = mean_run("bending", dict(bend_extra), params_file=ppath)
    vsig_c, vc, vc2 = sigma_c_of({}, params_file=ppath)
    params["flexural_strength_pa"] = vb["flexural_strength_pa"]
    params["compressive_strength_pa"] = vsig_c
    if vc2:
        params["calibration_compression_extrapolated_from_width_over_d"] = [K1, K2]
        params["compressive_strength_block_pa"] = vc["compressive_strength_pa"]
        params["compressive_strength_block2_pa"] = vc2["compressive_strength_pa"]
    params["youngs_modulus_pa"] = vc["youngs_modulus_pa"]
    params["effective_modulus_bending_pa"] = vb["effective_modulus_pa"]
    for key, v in (("flexural_strength_seed_sd_pa", vb), ("compressive_strength_seed_sd_pa", vc)):
        src = "flexural_strength_pa_seed_sd" if key.startswith("flex") else "compressive_strength_pa_seed_sd"
        if src in v:
            params[key] = v[src]
    params["flexural_error_pct"] = 100.0 * (vb["flexural_strength_pa"] - a.target_flexural) / a.target_flexural
    params["compressive_error_pct"] = 100.0 * (vsig_c - a.target_compressive) / a.target_compressive
    if use_e:
        params["modulus_error_pct"] = 100.0 * (vc["youngs_modulus_pa"] - a.target_modulus) / a.target_modulus
    write_atomic(ppath, json.dumps(params, indent=2) + "\n")
    print(json.dumps(params))
    ok = abs(params["flexural_error_pct"]) < 5 and abs(params["compressive_error_pct"]) < 5 and \
        (not use_e or abs(params["modulus_error_pct"]) < 5)
    print("verification %s: sigma_f %.4g Pa (%+.2f %%), sigma_c %.4g Pa (%+.2f %%)%s" % (
        "PASSED" if ok else "FAILED", vb["flexural_strength_pa"], params["flexural_error_pct"],
        vsig_c, params["compressive_error_pct"],
        (", E %.4g Pa (%+.2f %%)" % (vc["youngs_modulus_pa"], params["modulus_error_pct"])) if use_e else ""))
    return 0 if ok else 1


def jacobian_from_sweep(path, use_e, d):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    rows = [r for r in rows if abs(float(r["particle_diameter"]) - d) < 1e-9 * max(d, 1)]

    def slope(p, t, key):
        rr = [r for r in rows if r["parameter"] == p and r["test"] == t]
        if len(rr) < 2:
            return None
        return linfit([float(r["value"]) for r in rr], [float(r[key]) for r in rr])[0]

    ids = ["bond_tensile_strength", "bond_shear_strength"] + (["bond_modulus"] if use_e else [])
    outs = [("bending", "sigma_f"), ("compression", "sigma_c")] + ([("compression", "modulus")] if use_e else [])
    J = np.zeros((len(outs), len(ids)))
    for i, (t, k) in enumerate(outs):
        for j, p in enumerate(ids):
            s = slope(p, t, k)
            if s is None:
                return None
            J[i, j] = s
    return J


# --------------------------------------------------------------------------------------------


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True, help="directory with uniaxial_compression and three_point_bending")
    ap.add_argument("--out", required=True, help="output directory (CSV, PNG, params.json)")
    ap.add_argument("--work", default=os.path.join(tempfile.gettempdir(), "icedem_calibrate"),
                    help="run directories and the run cache")
    ap.add_argument("--threads", type=int, default=1, help="--threads of each run (default 1)")
    ap.add_argument("--no-cache", action="store_true", help="ignore the run cache")
    sub = ap.add_subparsers(dest="mode", required=True)
    sw = sub.add_parser("sweep", help="one-factor-at-a-time sweeps")
    sw.add_argument("--sizes", default=",".join(str(s) for s in DEFAULT_SIZES),
                    help="bending depth / particle diameter values (default 3,4,5,6)")
    sw.add_argument("--size-bending-only", action="store_true", help="size sweep: bending only")
    sw.add_argument("--compression-sizes", default="",
                    help="further depth / d values run for the compression test only (e.g. 10,12)")
    sw.add_argument("--only", default="", help="comma list of sweeps to run (names as in the CSV, plus size, quasistatic)")
    lt = sub.add_parser("lattice", help="the specimens' lattice and orientation (lattice.csv)")
    lt.add_argument("--seeds", type=int, default=1, help="seeds of the scattered cases (default 1)")
    bs = sub.add_parser("blocksize", help="a calibration's sigma_c against the block width (blocksize.csv)")
    bs.add_argument("--params", required=True, help="the calibrated params.json")
    bs.add_argument("--sizes", default="8,12,16", help="block width / d values (default 8,12,16)")
    bs.add_argument("--seeds", type=int, default=3, help="seeds with strength scatter (default 3)")
    inv = sub.add_parser("inverse", help="calibrate the bond strengths to target strengths")
    inv.add_argument("--target-flexural", type=float, default=0.6e6)
    inv.add_argument("--target-compressive", type=float, default=2.0e6)
    inv.add_argument("--target-modulus", type=float, default=None, help="compression Young's modulus [Pa]; calibrates E_b too")
    inv.add_argument("--particle-diameter", type=float, default=0.05,
                     help="particle size [m] (default 0.05: the lab specimens hold 5 particles across the beam depth)")
    inv.add_argument("--bending-depth", type=float, default=None,
                     help="depth of the bending beam [m] (default: the example's, 0.25 m); "
                          "use the ice thickness the parameters are for")
    inv.add_argument("--bending-width", type=float, default=None,
                     help="width of the bending beam [m] (default: the example's, 0.25 m)")
    inv.add_argument("--stiffness-ratio", type=float, default=None)
    inv.add_argument("--bond-friction", type=float, default=None)
    inv.add_argument("--friction", type=float, default=None)
    inv.add_argument("--seed", type=int, default=None, help="the (first) seed")
    inv.add_argument("--packing", choices=("sc", "fcc", "hcp"), default=None,
                     help="lattice of both specimens (the sheet's); default: each program's own "
                          "(compression hcp, bending sc)")
    inv.add_argument("--compression-axis", choices=("x", "y", "z"), default=None,
                     help="the lattice axis along the compression load (x: a sheet's in-plane "
                          "direction; default the program's, z)")
    inv.add_argument("--compression-width-over-d", type=float, default=None,
                     help="compression block K d wide and deep, 2 K d tall (default: the "
                          "program's 0.3 x 0.3 x 0.6 m); docs/calibration.md: K >= 12 is within "
                          "5 %% of the size limit")
    inv.add_argument("--compression-extrapolate", type=float, default=None,
                     help="K2 > K: sigma_c is extrapolated to the size limit in 1 / K from blocks "
                          "K d and K2 d wide")
    inv.add_argument("--strength-cov", type=float, default=None,
                     help="bond strength scatter (coefficient of variation), as the scenes use it")
    inv.add_argument("--seeds", type=int, default=3,
                     help="with --strength-cov: strengths are the means over this many seeds "
                          "(default 3)")
    inv.add_argument("--start-from", default=None,
                     help="params.json whose bond strengths are the starting point")
    inv.add_argument("--fd-step", type=float, default=1.25,
                     help="factor of the finite-difference steps of the first Jacobian (default 1.25)")
    inv.add_argument("--tol", type=float, default=0.02, help="stop when every error is below this fraction (default 0.02)")
    inv.add_argument("--max-iter", type=int, default=6)
    inv.add_argument("--sweep-csv", default=None, help="sweep.csv whose strength sweeps give the initial Jacobian")
    a = ap.parse_args()
    if getattr(a, "seeds", 1) < 1:
        ap.error("--seeds = %d: must be >= 1" % a.seeds)
    if getattr(a, "fd_step", 2.0) <= 1.0:
        ap.error("--fd-step = %g: must be > 1" % a.fd_step)
    runner = Runner(a.bin, a.work, a.threads, not a.no_cache)
    if a.mode == "sweep":
        cmd_sweep(a, runner)
        return 0
    if a.mode == "lattice":
        return cmd_lattice(a, runner)
    if a.mode == "blocksize":
        return cmd_blocksize(a, runner)
    return cmd_inverse(a, runner)


if __name__ == "__main__":
    sys.exit(main())
