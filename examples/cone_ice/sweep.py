#!/usr/bin/python3
"""Parameter studies of the cone ice-load example (examples/cone_ice).

  sweep       cone angle 45-70 deg (5 deg steps), waterline diameter (0.5, 1.0, 1.5 m, neck
              0.4 D) and ice thickness (0.1, 0.2, 0.3 m, bond parameters calibrated for each
              thickness), each around the default scene; DEM loads beside ISO 19906 (Croasdale
              and Ralston) in sweep.csv and sweep.png.
  angles      the cone-angle sweep with long records: 45-70 deg, 9 s of drift each (7.2 m of ice,
              5-10 breaking events; the 3 s runs of `sweep` hold 1-4, too few for a trend),
              in angles.csv and angles.png.
  resolution  the default scene at three particle sizes (0.1, 0.0667, 0.05 m: 2, 3, 4 spheres
              through the thickness, each with its own calibrated bond parameters) and two time
              steps (0.5 and 0.25 of the guard's critical step): mean peak load, wall time and the
              difference from the finest run in resolution.csv.
  jz20        a JZ20-2 MUQ-like cone (assumed geometry, see docs/cone.md) under typical Bohai ice:
              loads per breaking event, mean, period and load / (sigma_f h^2) in jz20.csv.
  plot        redraws the PNGs from the CSVs.

Usage:
  /usr/bin/python3 examples/cone_ice/sweep.py --bin build/release/bin --out docs/cone sweep
Runs are cached in --work (default /tmp/icedem_cone_sweep) keyed by their options, so an
interrupted study resumes where it stopped. Standard library + numpy + matplotlib.
"""
import argparse
import csv
import hashlib
import json
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
CALIB = os.path.normpath(os.path.join(HERE, "..", "..", "docs", "calibration", "cone"))


def params_for(h, d):
    """The calibrated parameter file for ice thickness h and particle diameter d."""
    tag = "h%g_d%s" % (h, ("%.3f" % d).rstrip("0").rstrip("."))
    path = os.path.join(CALIB, tag, "params.json")
    if not os.path.exists(path):
        sys.exit("sweep.py: no calibration %s (run examples/calibrate/calibrate.py inverse "
                 "--particle-diameter %g --bending-depth %g --out %s)" % (path, d, h, os.path.dirname(path)))
    return path


def write_atomic(path, text):
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".tmp_", dir=d)
    with os.fdopen(fd, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def write_csv(path, fields, rows):
    import io
    s = io.StringIO()
    w = csv.DictWriter(s, fieldnames=fields, extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow(r)
    write_atomic(path, s.getvalue())


class Runner:
    def __init__(self, exe, work, threads):
        self.exe, self.work, self.threads = exe, work, threads
        os.makedirs(work, exist_ok=True)
        self.cache_path = os.path.join(work, "cache.jsonl")
        import threading
        self.lock = threading.Lock()
        self.cache = {}
        if os.path.exists(self.cache_path):
            for line in open(self.cache_path):
                try:
                    e = json.loads(line)
                    self.cache[e["key"]] = e["summary"]
                except (ValueError, KeyError):
                    pass

    def run(self, opts, keep_plot=False):
        args = []
        for k in sorted(opts):
            args += ["--" + k, str(opts[k])]
        key = hashlib.sha1(json.dumps(args).encode()).hexdigest()[:16]
        if key in self.cache:
            return self.cache[key]
        out = os.path.join(self.work, "runs", key)
        cmd = [self.exe] + args + ["--threads", str(self.threads), "--out", out, "--quiet"]
        if not keep_plot:
            cmd.append("--no-plot")
        print("  run cone_ice " + " ".join(args), flush=True)
        t0 = time.perf_counter()
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if p.returncode != 0:
            raise RuntimeError("%s failed (%d): %s" % (" ".join(cmd), p.returncode, p.stderr.strip()[-500:]))
        s = json.loads([l for l in p.stdout.splitlines() if l.strip()][-1])
        s["out_dir"] = out
        print("    -> mean peak %.3g kN, max %.3g kN, %d events, %.0f s" % (
            s["mean_peak_force_x_n"] / 1e3, s["peak_force_x_n"] / 1e3, s["peak_events"],
            time.perf_counter() - t0), flush=True)
        with self.lock:
            self.cache[key] = s
            with open(self.cache_path, "a") as f:
                f.write(json.dumps({"key": key, "summary": s}) + "\n")
        return s

    def run_many(self, opts_list, jobs):
        """Runs the option sets, `jobs` at a time (give each --threads 1 on a 2-core machine:
        the results are the same for any thread count)."""
        if jobs <= 1:
            return [self.run(o) for o in opts_list]
        from concurrent.futures import ThreadPoolExecutor
        with ThreadPoolExecutor(max_workers=jobs) as ex:
            return list(ex.map(self.run, opts_list))


FIELDS = ["study", "parameter", "value", "cone_angle_deg", "waterline_diameter_m", "neck_diameter_m",
          "ice_thickness_m", "ice_speed_m_s", "particle_diameter_m", "timestep_fraction", "timestep_s",
          "mean_peak_force_x_n", "peak_force_x_n", "mean_force_x_n", "peak_events",
          "mean_force_z_n", "mean_peak_force_z_n", "iso_croasdale_n", "iso_ralston_n", "mean_peak_over_croasdale",
          "mean_peak_over_ralston", "mean_peak_per_sigma_f_h2", "breaking_frequency_hz",
          "breaking_frequency_spectrum_hz", "breaking_period_s", "iec_frequency_band_low_hz",
          "iec_frequency_band_high_hz", "mean_piece_size_m", "max_speed_over_drift",
          "energy_balance_error", "particles", "bonds", "bonds_broken", "steps", "wall_s",
          "ns_per_particle_step"]


def row(study, parameter, value, s, frac):
    r = dict(s)
    r.update(study=study, parameter=parameter, value=value, timestep_fraction=frac)
    return r


def scene(h=0.2, d=0.1, **kw):
    o = {"ice-thickness": h, "particle-diameter": d, "params": params_for(h, d)}
    o.update(kw)
    return o


def cmd_sweep(a, runner):
    rows = []
    for ang in (45, 50, 55, 60, 65, 70):
        rows.append(row("sweep", "cone_angle_deg", ang, runner.run(scene(**{"cone-angle": ang})), 0.5))
    for D in (0.5, 1.0, 1.5):
        o = scene(**{"waterline-diameter": D, "neck-diameter": round(0.4 * D, 6)})
        rows.append(row("sweep", "waterline_diameter_m", D, runner.run(o), 0.5))
    for h in (0.1, 0.2, 0.3):
        rows.append(row("sweep", "ice_thickness_m", h, runner.run(scene(h=h)), 0.5))
    write_csv(os.path.join(a.out, "sweep.csv"), FIELDS, rows)
    plot_sweep(a.out)


ANGLE_DURATION = 9.0


def cmd_angles(a, runner):
    opts = [scene(**{"cone-angle": ang, "duration": ANGLE_DURATION}) for ang in (45, 50, 55, 60, 65, 70)]
    sums = runner.run_many(opts, a.jobs)
    rows = [row("angles", "cone_angle_deg", o["cone-angle"], s, 0.5) for o, s in zip(opts, sums)]
    for r in rows:
        r["mean_force_x_over_z"] = r["mean_force_x_n"] / r["mean_force_z_n"] if r["mean_force_z_n"] else 0
    write_csv(os.path.join(a.out, "angles.csv"), FIELDS + ["mean_force_x_over_z"], rows)
    plot_angles(a.out)


def cmd_resolution(a, runner):
    rows = []
    plan = [(0.1, 0.5), (0.1, 0.25), (0.2 / 3, 0.5), (0.2 / 3, 0.25), (0.05, 0.5)]
    if a.finest_half_step:
        plan.append((0.05, 0.25))
    for d, frac in plan:
        o = scene(d=d, **{"timestep-fraction": frac})
        try:
            s = runner.run(o)
        except RuntimeError as e:
            print("  skipped: %s" % e)
            continue
        rows.append(row("resolution", "particle_diameter_m", d, s, frac))
    ref = min(rows, key=lambda r: (r["particle_diameter_m"], r["timestep_fraction"]))
    for r in rows:
        r["mean_peak_vs_finest_pct"] = 100.0 * (r["mean_peak_force_x_n"] / ref["mean_peak_force_x_n"] - 1)
        r["peak_vs_finest_pct"] = 100.0 * (r["peak_force_x_n"] / ref["peak_force_x_n"] - 1)
        r["spheres_through_thickness"] = round(r["ice_thickness_m"] / r["particle_diameter_m"])
    write_csv(os.path.join(a.out, "resolution.csv"),
              FIELDS[:11] + ["spheres_through_thickness", "mean_peak_vs_finest_pct", "peak_vs_finest_pct"] + FIELDS[11:],
              rows)
    plot_resolution(a.out)


# JZ20-2 MUQ-like cone (assumptions stated in docs/cone.md): upward cone, 60 deg, waterline
# diameter 3.5 m, neck 1.5 m; Bohai ice 0.2 m thick drifting at 0.5 m/s.
JZ20 = {"cone-angle": 60, "waterline-diameter": 3.5, "neck-diameter": 1.5, "cone-depth": 1.0,
        "leg-height": 2.0, "ice-speed": 0.5, "duration": 5}


def cmd_jz20(a, runner):
    s = runner.run(scene(**JZ20), keep_plot=True)
    rows = [row("jz20", "case", "JZ20-2 MUQ-like", s, 0.5)]
    write_csv(os.path.join(a.out, "jz20.csv"), FIELDS, rows)
    png = os.path.join(s["out_dir"], "cone_ice.png")
    if os.path.exists(png):
        import shutil
        shutil.copyfile(png, os.path.join(a.out, "jz20.png"))
        shutil.copyfile(os.path.join(s["out_dir"], "loads.csv"), os.path.join(a.out, "jz20_loads.csv"))
    print(json.dumps({k: s[k] for k in FIELDS[11:] if k in s}))


def read_rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def plot_sweep(out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rows = read_rows(os.path.join(out, "sweep.csv"))
    fig, axs = plt.subplots(1, 3, figsize=(14, 4.4))
    for ax, (p, xl) in zip(axs, (("cone_angle_deg", r"cone angle $\alpha$ [deg]"),
                                 ("waterline_diameter_m", "waterline diameter D [m]"),
                                 ("ice_thickness_m", "ice thickness h [m]"))):
        rr = sorted([r for r in rows if r["parameter"] == p], key=lambda r: float(r["value"]))
        x = [float(r["value"]) for r in rr]
        g = lambda k: [float(r[k]) / 1e3 for r in rr]
        ax.plot(x, g("mean_peak_force_x_n"), "o-", label="DEM mean peak $F_x$")
        ax.plot(x, g("peak_force_x_n"), "^--", label="DEM max $F_x$")
        ax.plot(x, g("iso_croasdale_n"), "s-", color="k", label="ISO 19906 Croasdale (3D)")
        ax.plot(x, g("iso_ralston_n"), "d:", color="gray", label="ISO 19906 Ralston")
        ax.set_xlabel(xl)
        ax.set_ylabel("horizontal ice load [kN]")
        ax.grid(alpha=0.3)
    axs[0].legend(fontsize=8)
    fig.suptitle("Level ice on a narrow upward cone: DEM against ISO 19906 (defaults: 60 deg, D = 1 m, h = 0.2 m, v = 0.8 m/s)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "sweep.png"), dpi=120)
    plt.close(fig)


def plot_angles(out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rr = sorted(read_rows(os.path.join(out, "angles.csv")), key=lambda r: float(r["value"]))
    x = [float(r["value"]) for r in rr]
    g = lambda k: [float(r[k]) / 1e3 for r in rr]
    fig, axs = plt.subplots(1, 2, figsize=(12, 4.4))
    ax = axs[0]
    ax.plot(x, g("mean_peak_force_x_n"), "o-", label="DEM mean peak $F_x$")
    ax.plot(x, g("peak_force_x_n"), "^--", label="DEM max $F_x$")
    ax.plot(x, g("iso_croasdale_n"), "s-", color="k", label="ISO 19906 Croasdale (3D)")
    ax.plot(x, g("iso_ralston_n"), "d:", color="gray", label="ISO 19906 Ralston")
    ax.set_ylabel("horizontal ice load [kN]")
    ax.legend(fontsize=8)
    ax = axs[1]
    ax.plot(x, g("mean_force_x_n"), "o-", label="DEM mean $F_x$")
    ax.plot(x, [abs(v) for v in g("mean_force_z_n")], "s--", label="DEM mean $|F_z|$")
    ax.set_ylabel("mean ice load [kN]")
    ax.legend(fontsize=8)
    for ax in axs:
        ax.set_xlabel(r"cone angle $\alpha$ [deg]")
        ax.grid(alpha=0.3)
    fig.suptitle("Cone angle, 9 s records (D = 1 m, h = 0.2 m, v = 0.8 m/s, d = 0.1 m)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "angles.png"), dpi=120)
    plt.close(fig)


def plot_resolution(out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rows = read_rows(os.path.join(out, "resolution.csv"))
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for frac, mk, mk_max in (("0.5", "o-", "o:"), ("0.25", "s--", "s:")):
        rr = sorted([r for r in rows if r["timestep_fraction"] == frac], key=lambda r: -float(r["particle_diameter_m"]))
        if not rr:
            continue
        x = [float(r["spheres_through_thickness"]) for r in rr]
        ax.plot(x, [float(r["mean_peak_force_x_n"]) / 1e3 for r in rr], mk, label="mean peak, dt = %s dt_crit" % frac)
        ax.plot(x, [float(r["peak_force_x_n"]) / 1e3 for r in rr], mk_max, alpha=0.5,
                label="max, dt = %s dt_crit" % frac)
    ax.set_xlabel("spheres through the ice thickness h / d")
    ax.set_ylabel("horizontal ice load [kN]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "resolution.png"), dpi=120)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True, help="directory with the cone_ice executable")
    ap.add_argument("--out", required=True, help="output directory for the CSVs and PNGs")
    ap.add_argument("--work", default=os.path.join(tempfile.gettempdir(), "icedem_cone_sweep"))
    ap.add_argument("--threads", type=int, default=2)
    sub = ap.add_subparsers(dest="cmd", required=True)
    sub.add_parser("sweep")
    g = sub.add_parser("angles")
    g.add_argument("--jobs", type=int, default=1, help="runs at a time (with --threads 1 on 2 cores: --jobs 2)")
    r = sub.add_parser("resolution")
    r.add_argument("--finest-half-step", action="store_true", help="also d = 0.05 m at 0.25 dt_crit (long)")
    sub.add_parser("jz20")
    sub.add_parser("plot")
    a = ap.parse_args()
    exe = os.path.join(a.bin, "cone_ice")
    if not os.access(exe, os.X_OK):
        sys.exit("sweep.py: no executable %s (--bin)" % exe)
    os.makedirs(a.out, exist_ok=True)
    runner = Runner(exe, a.work, a.threads)
    if a.cmd == "sweep":
        cmd_sweep(a, runner)
    elif a.cmd == "angles":
        cmd_angles(a, runner)
    elif a.cmd == "resolution":
        cmd_resolution(a, runner)
    elif a.cmd == "jz20":
        cmd_jz20(a, runner)
    else:
        for f, fn in (("sweep.csv", plot_sweep), ("angles.csv", plot_angles),
                      ("resolution.csv", plot_resolution)):
            if os.path.exists(os.path.join(a.out, f)):
                fn(a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
