"""The RTHS benchmark's ranking (issue 36 item 5; docs/RESULTS.md, "The RTHS
benchmark: our controllers ranked"; a study, not part of CI).

    /usr/bin/python3 scripts/benchmark_ranking.py [--vrths build/apps/vrths]
        [--out build/benchmark_ranking] [--samples 20] [--workers 2]
        [--figure docs/benchmark_ranking.png] [--p95-records el-centro,kobe,morgan-hill]
        [--p95-partitions 1,2,3,4] [--skip-sweep]

1. The lab's identification of the benchmark's table: `vrths excite` (the
   default chirp, 0.1-20 Hz, 2 mm, open loop, the spring on) at 4096 Hz
   with the benchmark's sensor noise, then `vrths identify --model eq5`;
   the identified model is checked against the one studies/benchmark.ini
   links to actuator.model = benchmark (it stops if they differ).
2. The study: `vrths sweep --study studies/benchmark.ini` (3 records x 4
   partitions x pi-lead, outer, drc, dob on both actuator models, each
   controller at its default settings on the nominal plant) -> OUT/nominal.
3. The tuned best (when `vrths tune --case seismic` is there): each
   controller tuned on each table for J2 on El Centro, partition 1 (the
   benchmark's own sample case); its settings are then used in every cell.
4. The 95th percentiles (when `vrths robustness --case seismic` is there):
   each cell, default and tuned, on --samples perturbed plants as the
   benchmark draws them (run.seed 1), records --p95-records, partitions
   --p95-partitions. Finished tunings and robustness runs in OUT are kept:
   run again, the script resumes.
5. OUT/ranking.csv, OUT/summary.md (the table of docs/RESULTS.md), the
   table cell by cell (--table, docs/benchmark_ranking.md) and the figure
   (--figure, docs/benchmark_ranking.png).
Reference engine throughout; every number is of these runs.
"""
import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
STUDY = os.path.join(ROOT, "studies", "benchmark.ini")
RECORDS = ["el-centro", "kobe", "morgan-hill"]
PARTITIONS = ["1", "2", "3", "4"]
CONTROLLERS = ["pi-lead", "outer", "drc", "dob"]
ACTUATORS = ["benchmark", "eq13"]
CRITERIA = ["J2", "J4", "J6"]
WORKERS = 2
BUDGET = 120
# The study's [base]: the benchmark's rate and sensor noise, the spring, the reference engine.
BASE = ["--engine", "reference", "--specimen", "spring", "--control.rate_hz", "4096",
        "--sensors.displacement_rms", "1.6e-5", "--sensors.force_rms", "2.18", "--run.seed", "1"]


def run(vrths, args, check=True):
    p = subprocess.run([vrths] + args, capture_output=True, text=True)
    if check and p.returncode not in (0, 3):
        sys.exit(f"vrths {' '.join(args)}: exit {p.returncode}\n{p.stderr}")
    return p


def linked(actuator):
    """The study's [linked] keys of one actuator model, as options."""
    text = open(STUDY).read().split("[linked]")[1].split("[")[0]
    place = ACTUATORS.index(actuator)
    opts = []
    for line in text.splitlines():
        m = re.match(r"\s*([\w.]+)\s*=\s*actuator\.model:\s*(.+)", line)
        if m:
            opts += ["--" + m.group(1), m.group(2).split(",")[place].strip()]
    return opts


def identify(vrths, out):
    exc, idd = os.path.join(out, "excite"), os.path.join(out, "identify")
    run(vrths, ["excite", "--signal", "chirp", "--actuator.model", "benchmark", "--out", exc] + BASE)
    run(vrths, ["identify", "--data", os.path.join(exc, "timeseries.csv"), "--model", "eq5", "--out", idd])
    found = dict(re.findall(r"^(a31|a32|a33|b3) = (\S+)$", open(os.path.join(idd, "identified.ini")).read(), re.M))
    study = dict(zip(linked("benchmark")[0::2], linked("benchmark")[1::2]))
    for k, v in found.items():
        s = float(study["--model." + k])
        if abs(s / float(v) - 1) > 1e-6:
            sys.exit(f"the identified model.{k} = {v} is not the study's {s}: update studies/benchmark.ini")
    return found


def cell_options(actuator, record, partition, controller):
    return (BASE + ["--actuator.model", actuator, "--record", record, "--partition", partition,
                    "--controller", controller] + (linked(actuator) if controller != "pi-lead" else []))


def has_case(vrths, command):
    return re.search(r"--case [a-z|]*seismic", run(vrths, [command, "--help"], check=False).stdout) is not None


def tuned_settings(vrths, out, actuator, controller):
    """The tuned keys of `controller` on El Centro, partition 1, as options ([] when none)."""
    d = os.path.join(out, "tune", f"{actuator}_{controller}")
    path = os.path.join(d, "tune.json")
    if not os.path.exists(path):  # a finished tuning is kept: the script resumes
        p = run(vrths, ["tune", "--case", "seismic", "--objective", "J2", "--workers", str(WORKERS),
                        "--budget", str(BUDGET), "--out", d]
                + cell_options(actuator, "el-centro", "1", controller), check=False)
        if p.returncode != 0 or not os.path.exists(path):
            print(f"tune {actuator} {controller}: exit {p.returncode} {p.stderr.strip()[-300:]}", flush=True)
            return None
    j = json.load(open(path))
    if j.get("case") != "seismic":  # a vrths whose tune reads --case seismic but tunes another case
        print(f"tune {actuator} {controller}: tuned the {j.get('case')} case, not the seismic one", flush=True)
        return None
    opts = []
    for k, v in sorted(j["best"]["config"].items()):
        opts += ["--" + k, v]
    return opts


def p95(vrths, out, name, options, samples):
    d = os.path.join(out, "robustness", name)
    path = os.path.join(d, "robustness.json")
    done = os.path.exists(path) and json.load(open(path)).get("samples_requested") == samples
    if not done:  # a finished one of the same size is kept: the script resumes
        p = run(vrths, ["robustness", "--case", "seismic", "--samples", str(samples), "--out", d] + options,
                check=False)
    if not os.path.exists(path):
        print(f"robustness {name}: exit {p.returncode} {p.stderr.strip()[-200:]}", flush=True)
        return {}
    j = json.load(open(path))
    found = {c: j[c]["p95"] for c in CRITERIA if isinstance(j.get(c), dict) and j[c].get("p95") is not None}
    found["trips"] = j.get("interlock_trips")
    found["nominal_J2"] = j.get("nominal", {}).get("J2")
    return found


def nominal_rows(out, workers, vrths):
    d = os.path.join(out, "nominal")
    t0 = time.time()
    run(vrths, ["sweep", "--study", STUDY, "--out", d, "--workers", str(workers)])
    print(f"sweep: {time.time() - t0:.0f} s", flush=True)
    rows = {}
    for r in csv.DictReader(open(os.path.join(d, "results.csv"))):
        key = (r["actuator.model"], r["seismic.record"], r["seismic.partition"], r["controller"])
        rows[key] = r
    return rows


def tuned_rows(vrths, out, actuator, controller, settings, workers):
    """The nominal cells of one table and controller at its tuned settings: a sweep of the records and
    partitions with the study's [base], its linked keys and the tuned keys in [base]."""
    d = os.path.join(out, "tuned", f"{actuator}_{controller}")
    os.makedirs(os.path.dirname(d), exist_ok=True)
    base = [(BASE[i][2:], BASE[i + 1]) for i in range(0, len(BASE), 2)]
    keys = base + [("actuator.model", actuator), ("controller", controller)]
    opts = linked(actuator) + settings
    keys += [(opts[i][2:], opts[i + 1]) for i in range(0, len(opts), 2)]
    study = d + ".ini"
    with open(study, "w") as f:
        f.write("[base]\n" + "".join(f"{k} = {v}\n" for k, v in dict(keys).items())
                + "[axes]\nseismic.record = " + ",".join(RECORDS) + "\nseismic.partition = " + ",".join(PARTITIONS)
                + "\n[sweep]\nmode = grid\ncommand = seismic\n")
    run(vrths, ["sweep", "--study", study, "--out", d, "--workers", str(workers)])
    return {(r["seismic.record"], r["seismic.partition"]): r for r in csv.DictReader(open(os.path.join(d, "results.csv")))}


def fmt(v):
    return "–" if v is None or v == "" or (isinstance(v, float) and not math.isfinite(v)) else f"{float(v):.2f}"


def figure(path, table):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(ACTUATORS), len(CRITERIA), figsize=(15, 7.5), sharex=True)
    cells = [(r, p) for r in RECORDS for p in PARTITIONS]
    for i, a in enumerate(ACTUATORS):
        for j, c in enumerate(CRITERIA):
            ax = axes[i][j]
            for k, ctl in enumerate(CONTROLLERS):
                x = [n + (k - 1.5) * 0.18 for n in range(len(cells))]
                y = [table.get((a, r, p, ctl, "default"), {}).get(c) for r, p in cells]
                ax.bar(x, [v if v is not None else float("nan") for v in y], width=0.18, label=ctl,
                       color=f"C{k}")
                stopped = [xi for xi, v in zip(x, y) if v is None]
                ax.plot(stopped, [0.0] * len(stopped), "x", color=f"C{k}", markersize=7, clip_on=False)
                yp = [table.get((a, r, p, ctl, "default"), {}).get(c + "_p95") for r, p in cells]
                if any(v is not None for v in yp):
                    ax.plot(x, [v if v is not None else float("nan") for v in yp], "v", color=f"C{k}",
                            markersize=4)
                yt = [table.get((a, r, p, ctl, "tuned"), {}).get(c) for r, p in cells]
                if any(v is not None and v == v for v in yt):
                    ax.plot(x, [v if v is not None else float("nan") for v in yt], "k_", markersize=6)
            ax.set_title(f"{c}, {'the benchmark table' if a == 'benchmark' else 'the Eq. 13 table'}")
            ax.set_ylabel(f"{c} [%]")
            ax.set_xticks(range(len(cells)))
            ax.set_xticklabels([f"{r[:4]} {p}" for r, p in cells], rotation=90, fontsize=8)
            ax.grid(axis="y", alpha=0.3)
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper right", ncol=len(CONTROLLERS), fontsize=9)
    fig.suptitle("The RTHS benchmark's records and partitions (reference engine, run.seed 1)\n"
                 "bars: the nominal plant at the default settings; -: the tuned settings; v: the 95th percentile "
                 "over the perturbed plants; x at 0: stopped by an interlock", x=0.02, ha="left", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.94))
    fig.savefig(path, dpi=90)


def median(values):
    v = sorted(x for x in values if x is not None)
    return None if not v else (v[len(v) // 2] if len(v) % 2 else 0.5 * (v[len(v) // 2 - 1] + v[len(v) // 2]))


def summary(path, table):
    """Per table and controller: the settings, El Centro case 1 (the benchmark's sample case) and the
    median over the 12 cells of J2, J4, J6 nominal and p95; the cells stopped by an interlock."""
    with open(path, "w") as f:
        for a in ACTUATORS:
            f.write(f"\n`actuator.model = {a}`\n\n| controller | settings | cell | "
                    + " | ".join(f"{c} | {c} p95" for c in CRITERIA) + " | stopped |\n|---|---|---|"
                    + "---|---|" * len(CRITERIA) + "---|\n")
            for ctl in CONTROLLERS:
                for kind in ("default", "tuned"):
                    cells = [table.get((a, r, p, ctl, kind)) for r in RECORDS for p in PARTITIONS]
                    if not any(cells):
                        continue
                    cells = [e or {} for e in cells]
                    first = cells[0]
                    stopped = sum(1 for e in cells if e.get("status") not in (None, "ok"))
                    trips = sum(int(e.get("trips_p95") or 0) for e in cells)
                    settings = re.sub(r"-?\d+\.\d+(e-?\d+)?", lambda m: f"{float(m.group(0)):.4g}",
                                      first.get("settings", kind)).replace("--", "")
                    with_p95 = sum(1 for e in cells if e.get("J2_p95") is not None or e.get("trips_p95"))
                    of = "median of 12" + (f" (p95: of the {with_p95} run)" if 0 < with_p95 < 12 else "")
                    for label, get in (("El Centro, 1", lambda c: (first.get(c), first.get(c + "_p95"))),
                                       (of, lambda c: (median(e.get(c) for e in cells),
                                                                   median(e.get(c + "_p95") for e in cells)))):
                        vals = " | ".join(f"{fmt(get(c)[0]) if get(c)[0] is not None or label.startswith('m') else first.get('status')} | {fmt(get(c)[1])}" for c in CRITERIA)
                        f.write(f"| {ctl} | {settings if label.startswith('El') else ''} | {label} | {vals} | "
                                f"{f'{stopped}/12, {trips} draws' if label.startswith('median') else ''} |\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--vrths", default=os.path.join(ROOT, "build", "apps", "vrths"))
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "benchmark_ranking"))
    ap.add_argument("--samples", type=int, default=20)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--figure", default=os.path.join(ROOT, "docs", "benchmark_ranking.png"))
    ap.add_argument("--p95-records", default=",".join(RECORDS))
    ap.add_argument("--p95-partitions", default=",".join(PARTITIONS))
    ap.add_argument("--p95-tuned-partitions", default=None, help="the tuned cells' (default: --p95-partitions)")
    ap.add_argument("--tune-budget", type=int, default=120, help="vrths tune --budget")
    ap.add_argument("--table", default=os.path.join(ROOT, "docs", "benchmark_ranking.md"))
    ap.add_argument("--skip-sweep", action="store_true", help="reuse OUT/nominal")
    ap.add_argument("--no-tune", action="store_true", help="the default settings only")
    args = ap.parse_args()
    global WORKERS, BUDGET
    WORKERS, BUDGET = args.workers, args.tune_budget
    os.makedirs(args.out, exist_ok=True)
    t0 = time.time()
    model = identify(args.vrths, args.out)
    print(f"identified: {model}", flush=True)
    if args.skip_sweep:
        d = os.path.join(args.out, "nominal", "results.csv")
        rows = {(r["actuator.model"], r["seismic.record"], r["seismic.partition"], r["controller"]): r
                for r in csv.DictReader(open(d))}
    else:
        rows = nominal_rows(args.out, args.workers, args.vrths)
    tune_ok = not args.no_tune and has_case(args.vrths, "tune")
    robust_ok = has_case(args.vrths, "robustness")
    tuned = {}
    if tune_ok:
        for a in ACTUATORS:
            for ctl in CONTROLLERS:
                tuned[(a, ctl)] = tuned_settings(args.vrths, args.out, a, ctl)
                print(f"tuned {a} {ctl}: {tuned[(a, ctl)]}", flush=True)
    table = {}
    for (a, r, p, ctl), n in rows.items():
        e = {c: float(n[f"benchmark.{c}"]) if n["status"] == "ok" else None for c in CRITERIA}
        e["status"], e["settings"] = n["status"], "default"
        table[(a, r, p, ctl, "default")] = e
    for (a, ctl), t in tuned.items():
        if not t:
            continue
        for (r, p), n in tuned_rows(args.vrths, args.out, a, ctl, t, args.workers).items():
            e = {c: float(n[f"benchmark.{c}"]) if n["status"] == "ok" else None for c in CRITERIA}
            e["status"], e["settings"] = n["status"], " ".join(t)
            table[(a, r, p, ctl, "tuned")] = e
    print(f"nominal cells: {len(table)} ({time.time() - t0:.0f} s)", flush=True)
    if robust_ok:
        jobs = []
        for (a, r, p, ctl, kind), e in table.items():
            parts = args.p95_tuned_partitions if kind == "tuned" and args.p95_tuned_partitions else args.p95_partitions
            if r in args.p95_records.split(",") and p in parts.split(","):
                extra = tuned[(a, ctl)] if kind == "tuned" else []
                jobs.append(((a, r, p, ctl, kind), f"{a}_{r}_{p}_{ctl}_{kind}", cell_options(a, r, p, ctl) + extra))
        with ThreadPoolExecutor(max_workers=args.workers) as pool:
            done = pool.map(lambda j: (j[0], p95(args.vrths, args.out, j[1], j[2], args.samples)), jobs)
            for n, (key, found) in enumerate(done):
                table[key].update({c + "_p95": v for c, v in found.items()})
                print(f"p95 {n + 1}/{len(jobs)} {key}: {found} ({time.time() - t0:.0f} s)", flush=True)
    with open(os.path.join(args.out, "ranking.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["actuator.model", "record", "partition", "controller", "settings_kind", "status"]
                   + CRITERIA + [c + "_p95" for c in CRITERIA] + ["trips", "settings"])
        for (a, r, p, ctl, kind), e in table.items():
            w.writerow([a, r, p, ctl, kind, e["status"]] + [e.get(c) for c in CRITERIA]
                       + [e.get(c + "_p95") for c in CRITERIA] + [e.get("trips_p95"), e["settings"]])
    with open(args.table, "w") as f:
        f.write("# The RTHS benchmark's ranking, cell by cell\n\nMade by `scripts/benchmark_ranking.py` "
                f"(reference engine, run.seed 1, {args.samples} perturbed plants per p95; the settings and "
                "how each controller was designed: [RESULTS.md](RESULTS.md#the-rths-benchmark-our-controllers-ranked)). "
                "J2, J4, J6 in % on the nominal plant, and their 95th percentile over the perturbed plants "
                "(– where not run); `interlock`: the run stopped by a limit.\n")
        for a in ACTUATORS:
            f.write(f"\n`actuator.model = {a}`\n\n| record | case | controller | settings | "
                    + " | ".join(f"{c} | {c} p95" for c in CRITERIA) + " |\n|---|---|---|---|"
                    + "---|---|" * len(CRITERIA) + "\n")
            for r in RECORDS:
                for p in PARTITIONS:
                    for ctl in CONTROLLERS:
                        for kind in ("default", "tuned"):
                            e = table.get((a, r, p, ctl, kind))
                            if not e:
                                continue
                            vals = " | ".join(f"{fmt(e.get(c)) if e['status'] == 'ok' else e['status']} | "
                                              f"{fmt(e.get(c + '_p95'))}" for c in CRITERIA)
                            f.write(f"| {r} | {p} | {ctl} | {kind} | {vals} |\n")
    summary(os.path.join(args.out, "summary.md"), table)
    figure(args.figure, table)
    print(f"wrote {args.out}/ranking.csv, summary.md, {args.table} and {args.figure} in {time.time() - t0:.0f} s")


if __name__ == "__main__":
    main()
