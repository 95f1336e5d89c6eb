"""J1-J3 of the vRTHS benchmark's first must-show over run.seeds, with the
sensors' two noise wirings (docs/MODEL.md section 18; a study, not part of CI).

    /usr/bin/python3 scripts/seismic_seeds.py [--vrths build/apps/vrths]
        [--seeds 50] [--engine reference] [--workers 2] [--out build/seismic_seeds]

Runs `vrths seismic --record el-centro --partition 1 --controller pi-lead
--engine ENGINE --run.seed N` for N = 1..SEEDS with sensors.noise_streams
independent and shared, and once with sensors.noise off; prints, per
wiring, the mean, sample standard deviation, min and max of the
benchmark's J1, J2, J3, the percentile of the published 4.6 / 10.4 / 11.5
(the share of the seeds below it), the mean increase over the noise-off
run, and shared - independent seed by seed (the two draw the same x and a
noise, SampledLoop.h). OUT/seeds.csv holds every run's figures.
"""
import argparse
import csv
import json
import os
import statistics
import subprocess
import tempfile
from concurrent.futures import ThreadPoolExecutor

PUBLISHED = {"J1": 4.6, "J2": 10.4, "J3": 11.5}
BASE = ["seismic", "--record", "el-centro", "--partition", "1", "--controller", "pi-lead"]


def run(vrths, engine, extra):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "run")
        cmd = ["nice", vrths] + BASE + ["--engine", engine, "--out", out] + extra
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        with open(os.path.join(out, "metrics.json")) as f:
            b = json.load(f)["benchmark"]
    return {j: b[j] for j in ("J1", "J2", "J3")}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--vrths", default="build/apps/vrths")
    ap.add_argument("--seeds", type=int, default=50)
    ap.add_argument("--engine", default="reference")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default="build/seismic_seeds")
    a = ap.parse_args()
    seeds = list(range(1, a.seeds + 1))
    modes = ["independent", "shared"]
    jobs = [(m, s) for m in modes for s in seeds]
    with ThreadPoolExecutor(max_workers=a.workers) as pool:
        off = pool.submit(run, a.vrths, a.engine, ["--sensors.noise", "off"])
        results = list(
            pool.map(
                lambda ms: run(a.vrths, a.engine, ["--sensors.noise_streams", ms[0], "--run.seed", str(ms[1])]),
                jobs,
            )
        )
        off = off.result()
    by = {m: {} for m in modes}
    for (m, s), r in zip(jobs, results):
        by[m][s] = r
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "seeds.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["noise_streams", "run_seed", "J1_ms", "J2_percent", "J3_percent"])
        w.writerow(["noise-off", "", off["J1"], off["J2"], off["J3"]])
        for m in modes:
            for s in seeds:
                w.writerow([m, s, by[m][s]["J1"], by[m][s]["J2"], by[m][s]["J3"]])
    print(f"{a.engine} engine, run.seed 1..{a.seeds}; noise off: J1 {off['J1']:.4f} J2 {off['J2']:.4f} "
          f"J3 {off['J3']:.4f}")
    for m in modes:
        print(f"sensors.noise_streams = {m}")
        for j in ("J1", "J2", "J3"):
            v = [by[m][s][j] for s in seeds]
            below = sum(x < PUBLISHED[j] for x in v)
            print(f"  {j}: mean {statistics.mean(v):.4f} sd {statistics.stdev(v):.4f} min {min(v):.4f} "
                  f"max {max(v):.4f}; {PUBLISHED[j]} at percentile {100.0 * below / len(v):.0f} "
                  f"({below} of {len(v)} below); mean - noise-off {statistics.mean(v) - off[j]:+.4f}")
        print(f"  seed 1: J1 {by[m][1]['J1']:.4f} J2 {by[m][1]['J2']:.4f} J3 {by[m][1]['J3']:.4f}")
    for j in ("J2", "J3"):
        d = [by["shared"][s][j] - by["independent"][s][j] for s in seeds]
        print(f"shared - independent, {j}: mean {statistics.mean(d):+.4f} sd {statistics.stdev(d):.4f} "
              f"min {min(d):+.4f} max {max(d):+.4f}")


if __name__ == "__main__":
    main()
