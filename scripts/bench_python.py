"""Per-sample cost of a controller written in Python (docs/RESULTS.md, docs/PYTHON.md).

    PYTHONPATH=build/python python3 scripts/bench_python.py [--repeat N] [--duration S]

Runs the 20 s chirp on the reference engine with the built-in `none` law,
the same law written in Python (u = x_ref), a lead law written in Python and
the built-in drc, in rounds (a busy machine slows them alike), and reports
the fastest of N runs each. The Python cost per sample is the wall time over
the built-in none's, divided by the samples; the real-time factor is the
simulated time over the wall time (the target: >= 100x with a Python law).
"""
import argparse
import time

import vrths


class NoneLaw:
    def update(self, x_ref, y):
        return x_ref


class Lead:
    """u = x_ref + T dx_ref/dt + Kp (x_ref - x_table) (the lead law of tests/python)."""

    def start(self, info):
        self.ts, self.previous = info["Ts"], None

    def update(self, x_ref, y):
        rate = 0.0 if self.previous is None else (x_ref - self.previous) / self.ts
        self.previous = x_ref
        return x_ref + 0.05 * rate + 2.0 * (x_ref - y.x_table)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=10)
    ap.add_argument("--duration", type=float, default=20.0)
    a = ap.parse_args()
    laws = {"none (C++)": lambda: "none", "python:NoneLaw": NoneLaw, "python:Lead": Lead, "drc (C++)": lambda: "drc"}
    best = {name: float("inf") for name in laws}
    engine = {name: float("inf") for name in laws}  # the loop alone: metrics' wall_time_s
    for _ in range(a.repeat):
        for name, make in laws.items():
            t0 = time.perf_counter()
            r = vrths.chirp(engine="reference", controller=make(), **{"chirp.duration": a.duration})
            best[name] = min(best[name], time.perf_counter() - t0)
            assert r.status == "ok", f"{name}: {r.message}"
            engine[name] = min(engine[name], r.metrics["wall_time_s"])
    n = r.series.rows
    base = engine["none (C++)"]
    print(f"{'controller':16s} {'loop [ms]':>10s} {'us/sample':>10s} {'Python us/sample':>17s} "
          f"{'x real time':>12s} {'call [ms]':>10s} {'x real time':>12s}")
    for name, wall in engine.items():
        extra = f"{1e6 * (wall - base) / n:17.2f}" if name.startswith("python") else ""
        print(f"{name:16s} {1e3 * wall:10.1f} {1e6 * wall / n:10.2f} {extra:>17s} {a.duration / wall:12.0f} "
              f"{1e3 * best[name]:10.1f} {a.duration / best[name]:12.0f}")
    print(f"({n} samples of a {a.duration:g} s chirp at {n / a.duration:.0f} Hz, reference engine, fastest of "
          f"{a.repeat}; loop: the sampled loop and the engine (metrics' wall_time_s); call: the whole "
          "vrths.chirp() call, design, metrics and NumPy results included)")


if __name__ == "__main__":
    main()
