"""A table controller written in Python, compared with the built-in drc on the chirp test.

    python3 docs/examples/python_controller.py [OUT_DIR]     (default runs/examples)

The law: the reference fed forward with a first-order lead that undoes most
of the table's lag, plus a PI on the tracking error,

    u = x_ref + T_lead * dx_ref/dt + Kp e + Ki sum(e) Ts,   e = x_ref - x_table.

It removes most of the lag (J1 below drc's) but, knowing nothing of the oil
column, overshoots towards the chirp's 5 Hz, where drc's model of the table
wins on J2. It runs inside the sampled loop (the reference engine here; engine="simbody"
works the same) and its result reads like any other run's. Writes
OUT_DIR/python_controller.png. VRTHS_EXAMPLE_SHORT=1 runs a 2 s chirp.
"""
import os
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import vrths  # noqa: E402


class LeadPI:
    name = "LeadPI"  # results name it python:LeadPI

    def __init__(self, t_lead=0.05, kp=2.0, ki=5.0):
        self.t_lead, self.kp, self.ki = t_lead, kp, ki

    def start(self, info):  # before every run: the sample period, fresh state
        self.ts, self.integral, self.previous = info["Ts"], 0.0, None

    def update(self, x_ref, y):
        rate = 0.0 if self.previous is None else (x_ref - self.previous) / self.ts
        self.previous = x_ref
        e = x_ref - y.x_table
        self.integral += e * self.ts
        return x_ref + self.t_lead * rate + self.kp * e + self.ki * self.integral


def main():
    out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "runs/examples")
    out.mkdir(parents=True, exist_ok=True)
    cfg = vrths.Config(engine="reference")
    if os.environ.get("VRTHS_EXAMPLE_SHORT"):
        cfg["chirp.duration"] = 2
    runs = {"drc": vrths.chirp(cfg, controller="drc"), "python:LeadPI": vrths.chirp(cfg, controller=LeadPI())}
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(9, 6))
    t = runs["drc"]["t"]
    top.plot(t, 1e3 * runs["drc"]["x_ref"], "k", lw=0.8, label="reference")
    for name, r in runs.items():
        m = r.metrics
        print(f"{name:14s} {r.status}: J1 {m['J1_delay_ms']:.2f} ms, J2 {m['J2_nrms_percent']:.2f} %, "
              f"J3 {m['J3_peak_percent']:.2f} %, {m['real_time_factor']:.0f}x real time")
        top.plot(r["t"], 1e3 * r["x_table"], lw=0.8, label=name)
        bottom.plot(r["t"], 1e3 * (r["x_table"] - r["x_ref"]), lw=0.8,
                    label=f"{name} (J2 {m['J2_nrms_percent']:.2f} %)")
    top.set_ylabel("table displacement [mm]")
    bottom.set_ylabel("tracking error [mm]")
    bottom.set_xlabel("t [s]")
    top.legend(loc="upper left")
    bottom.legend(loc="upper left")
    top.set_xlim(t[0], t[-1])
    fig.suptitle("chirp test: a controller written in Python against drc")
    fig.tight_layout()
    fig.savefig(out / "python_controller.png", dpi=110)
    print(f"-> {out / 'python_controller.png'}")


if __name__ == "__main__":
    main()
