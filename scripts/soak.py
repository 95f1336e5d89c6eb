"""Soak of vrths (docs/RESULTS.md "Long runs and the soak"; a benchmark, not part of CI).

    python3 scripts/soak.py [--vrths build/apps/vrths] [--hours 1] [--engines reference,simbody]
                            [--spans 100] [--out build/soak] [--keep]

Runs, on each engine:
  chirp  `drc` tracking the paper's 0.1-5 Hz chirp swept again and again
         (chirp.repeat) for --hours of simulated time, evaluated per 20 s
         window (metrics.window = chirp.duration) with metrics.keep_series = off;
  vbi    `drc` on a bridge of --spans spans of 66 m at 350 km/h, 1 s windows,
         metrics.keep_series = off.
While a run goes, its resident memory (VmRSS of /proc/PID/status) is sampled
every 0.5 s. Afterwards it reports per run: the memory after the first
minute and at the end (and the peak, VmHWM), the drift of the table's mean
position window by window against the displacement sensor's noise
(sensors.displacement_rms, and its standard error over a window), and J2 per
window (mean, spread, first and last); it writes soak.json, memory.csv and
soak.png (memory over time, drift, J2 per window) into --out. The
timeseries.csv of each run (every row, about 0.6 GB per simulated hour) is
deleted afterwards unless --keep.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import time

import numpy as np


def rss_kib(pid):
    """(VmRSS, VmHWM) of a process in KiB, or None once it is gone."""
    try:
        with open(f"/proc/{pid}/status") as f:
            fields = dict(line.split(":", 1) for line in f if ":" in line)
        return int(fields["VmRSS"].split()[0]), int(fields["VmHWM"].split()[0])
    except (OSError, KeyError, ValueError):
        return None


def run_sampled(cmd, period=0.5):
    """Runs cmd, sampling its memory; returns (exit status, wall s, [(t, rss KiB)], peak KiB)."""
    start = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    samples, peak = [], 0
    while proc.poll() is None:
        m = rss_kib(proc.pid)
        if m:
            samples.append((time.monotonic() - start, m[0]))
            peak = max(peak, m[1])
        time.sleep(period)
    err = proc.stderr.read()
    wall = time.monotonic() - start
    if proc.returncode != 0:
        sys.stderr.write(err)
    return proc.returncode, wall, samples, peak


def memory_summary(samples, wall):
    """Memory [MiB] after the first minute (of wall time; the first sample
    past 60 s, or past a tenth of a shorter run) and at the end."""
    t = np.array([s[0] for s in samples])
    rss = np.array([s[1] for s in samples]) / 1024.0
    settle = min(60.0, 0.1 * wall)
    late = t >= settle
    if not late.any():
        late = t >= 0
    return {
        "settled_after_s": settle,
        "rss_settled_mib": float(rss[late][0]),
        "rss_end_mib": float(rss[late][-1]),
        "rss_max_after_settle_mib": float(rss[late].max()),
        "growth_after_settle_mib": float(rss[late].max() - rss[late][0]),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--vrths", default="build/apps/vrths")
    ap.add_argument("--hours", type=float, default=1.0, help="simulated hours of the chirp (default 1)")
    ap.add_argument("--engines", default="reference,simbody")
    ap.add_argument("--spans", type=int, default=100, help="spans of the bridge run (default 100)")
    ap.add_argument("--out", default="build/soak")
    ap.add_argument("--keep", action="store_true", help="keep the runs' timeseries.csv")
    ap.add_argument("--plot-only", action="store_true", help="redraw soak.png from --out's soak.json")
    args = ap.parse_args()
    if args.plot_only:
        with open(os.path.join(args.out, "soak.json")) as f:
            plot(json.load(f), os.path.join(args.out, "soak.png"))
        return 0
    if args.hours <= 0 or args.spans < 1:
        ap.error("--hours must be > 0 and --spans >= 1")
    os.makedirs(args.out, exist_ok=True)
    repeat = max(1, round(args.hours * 3600 / 20))
    runs = []
    for engine in args.engines.split(","):
        for kind in ("chirp", "vbi"):
            out = os.path.join(args.out, f"{kind}_{engine}")
            shutil.rmtree(out, ignore_errors=True)
            if kind == "chirp":
                cmd = [args.vrths, "chirp", "--controller", "drc", "--engine", engine,
                       "--chirp.repeat", str(repeat), "--metrics.window", "20",
                       "--metrics.keep_series", "off", "--out", out]
            else:
                cmd = [args.vrths, "vbi", "--controller", "drc", "--engine", engine,
                       "--bridge.spans", ",".join(["66"] * args.spans), "--run.speed_kmh", "350",
                       "--metrics.window", "1", "--metrics.keep_series", "off", "--out", out]
            print(f"soak: {kind} on {engine} ...", flush=True)
            status, wall, samples, peak = run_sampled(cmd)
            with open(os.path.join(out, "metrics.json")) as f:
                metrics = json.load(f)
            rec = {"kind": kind, "engine": engine, "exit_status": status, "wall_s": wall,
                   "status": metrics["status"], "simulated_s": metrics["simulated_time_s"],
                   "samples": metrics["samples"], "peak_rss_mib": peak / 1024.0,
                   "real_time_factor": metrics["simulated_time_s"] / wall, "memory": memory_summary(samples, wall),
                   "rss": samples}
            windows = metrics.get("windows", [])
            if kind == "chirp" and windows:
                noise = 1e-5  # sensors.displacement_rms (default)
                mean_x = np.array([w["mean_x_table_m"] for w in windows])
                j2 = np.array([w["J2_nrms_percent"] for w in windows])
                drift = mean_x[1:] - mean_x[1]  # the first window starts from rest
                rec.update({
                    "J2_whole_percent": metrics["J2_nrms_percent"],
                    "windows": len(windows),
                    "J2_window_first": float(j2[0]), "J2_window_second": float(j2[1]) if len(j2) > 1 else None,
                    "J2_window_last": float(j2[-1]),
                    "J2_window_mean_from_2nd": float(j2[1:].mean()), "J2_window_std_from_2nd": float(j2[1:].std()),
                    "J2_window_min_from_2nd": float(j2[1:].min()), "J2_window_max_from_2nd": float(j2[1:].max()),
                    "drift_max_abs_m": float(np.abs(drift).max()) if drift.size else 0.0,
                    "sensor_noise_m": noise, "sensor_noise_mean_se_m": noise / np.sqrt(windows[0]["samples"]),
                    "mean_x_table_m": mean_x.tolist(), "J2_windows": j2.tolist()})
            ts = os.path.join(out, "timeseries.csv")
            if os.path.exists(ts):
                rec["timeseries_bytes"] = os.path.getsize(ts)
                if not args.keep:
                    os.remove(ts)
            runs.append(rec)
            m = rec["memory"]
            print(f"soak: {kind} {engine}: {rec['status']}, {rec['simulated_s']:.0f} s simulated in {wall:.0f} s "
                  f"({rec['real_time_factor']:.1f}x); RSS {m['rss_settled_mib']:.1f} MiB at {m['settled_after_s']:.0f} s, "
                  f"{m['rss_end_mib']:.1f} MiB at the end (peak {rec['peak_rss_mib']:.1f})", flush=True)
            if kind == "chirp" and windows:
                print(f"soak:   J2 per 20 s window: first {rec['J2_window_first']:.4f} %, then "
                      f"{rec['J2_window_mean_from_2nd']:.4f} +- {rec['J2_window_std_from_2nd']:.2e} % "
                      f"(min {rec['J2_window_min_from_2nd']:.4f}, max {rec['J2_window_max_from_2nd']:.4f}); "
                      f"drift of the mean position {rec['drift_max_abs_m']:.2e} m (sensor noise 1e-5 m RMS)",
                      flush=True)
    with open(os.path.join(args.out, "soak.json"), "w") as f:
        json.dump(runs, f, indent=1)
    with open(os.path.join(args.out, "memory.csv"), "w") as f:
        f.write("run,engine,wall_s,rss_mib\n")
        for r in runs:
            for t, rss in r["rss"]:
                f.write(f"{r['kind']},{r['engine']},{t:.2f},{rss / 1024.0:.2f}\n")
    plot(runs, os.path.join(args.out, "soak.png"))
    return 0 if all(r["exit_status"] == 0 for r in runs) else 1


def plot(runs, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 4, figsize=(18, 4))
    for r in runs:
        # wall time -> simulated time by the run's mean real-time factor
        t = np.array([s[0] for s in r["rss"]]) / max(r["wall_s"], 1e-9) * r["simulated_s"]
        rss = np.array([s[1] for s in r["rss"]]) / 1024.0
        if r["kind"] == "chirp":
            ax[0].plot(t / 60.0, rss, label=r["engine"])
            if "J2_windows" in r:
                x = np.arange(len(r["J2_windows"])) * 20 / 60.0
                ax[2].plot(x[1:], (np.array(r["mean_x_table_m"][1:]) - r["mean_x_table_m"][1]) * 1e6,
                           label=r["engine"])
                ax[3].plot(x, r["J2_windows"], label=r["engine"])
        else:
            ax[1].plot(t, rss, label=r["engine"])
    ax[0].set(xlabel="simulated time [min]", ylabel="resident memory [MiB]", title="drc chirp: memory")
    ax[1].set(xlabel="simulated time [s]", ylabel="resident memory [MiB]",
              title="100-span bridge, 350 km/h: memory")
    ax[2].axhline(10, color="grey", ls=":")
    ax[2].axhline(-10, color="grey", ls=":", label="sensor noise RMS")
    ax[2].set(xlabel="simulated time [min]", ylabel="mean x_table - 2nd window's [um]",
              title="drift of the table's mean position")
    ax[3].set(xlabel="simulated time [min]", ylabel="J2 [%]", title="drc chirp: J2 per 20 s window")
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
    for a in ax[:2]:
        a.set_ylim(bottom=0)
    fig.tight_layout()
    fig.savefig(path, dpi=80)


if __name__ == "__main__":
    sys.exit(main())
