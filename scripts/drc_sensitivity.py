"""Why `drc` is fragile on perturbed plants in the vehicle-bridge run
(docs/MODEL.md section 16; issue 26 item 4; a study, not part of CI).

    PYTHONPATH=build/python /usr/bin/python3 scripts/drc_sensitivity.py
        [--samples 40] [--out build/drc_sensitivity] [--figure docs/drc_sensitivity.png]

1. One at a time: `vrths robustness --case vbi` (reference engine, run.seed 1)
   for `drc`, `outer` and `dob` with every `spread.*` key at 0 but one group
   at its default (bulk modulus 0.2, platen mass 0.1, leakage 0.5, valve gain
   0.2, vehicle: masses 0.1 and stiffnesses 0.2), plus all at their defaults;
   the 95th percentile, median and worst of the wheel-set NRMS error over
   --samples plants -> OUT/oat.csv.
2. The spread that matters (leakage) at several half-widths -> OUT/leakage_spread.csv.
3. One plant at a time: `vrths vbi --compare-standard` with table.leakage
   = f * 2.87e-10 and table.valve_gain = g * nominal (the design nominal),
   for f on a grid and g in {0.8, 1, 1.2} -> OUT/leakage_scan.csv (a run
   that trips an interlock has no wheel-set error: status `interlock`), and
   the lowest f whose error stays below twice that of f = 1 (bisection to
   0.005) beside the linear threshold f* of docs/MODEL.md section 16
   (closed form without G_L, and with G_L) -> OUT/threshold.csv.
4. The law with the compensator's a0 scaled by alpha (d = F_L' + alpha |a33| F_L,
   `drc` written out in Python from `vrths design`; alpha = 1 reproduces the
   built-in `drc`) on the nominal plant and on the 40 plants of the default
   spreads (the draws of `vrths robustness`, replayed on its reference
   engine) -> OUT/fix.csv.
   --only-fix runs this part alone.
The figure (--figure) shows 1-3.
"""
import argparse
import csv
import math
import os
import time

import numpy as np
import vrths

CONTROLLERS = ["drc", "outer", "dob"]
DEFAULTS = {
    "bulk_modulus": 0.2,
    "platen_mass": 0.1,
    "leakage": 0.5,
    "valve_gain": 0.2,
    "vehicle_masses": 0.1,
    "vehicle_stiffnesses": 0.2,
    "vehicle_dampings": 0.0,
}
GROUPS = {
    "all": list(DEFAULTS),
    "bulk_modulus": ["bulk_modulus"],
    "platen_mass": ["platen_mass"],
    "leakage": ["leakage"],
    "valve_gain": ["valve_gain"],
    "vehicle": ["vehicle_masses", "vehicle_stiffnesses"],
}
METRIC = "wheelset_nrms_error_percent"


def spreads(group, leakage=None):
    """The spread.* keys with only `group` at its default (leakage overridden)."""
    keys = {f"spread.{k}": (DEFAULTS[k] if k in GROUPS[group] else 0.0) for k in DEFAULTS}
    if leakage is not None:
        keys["spread.leakage"] = leakage
    return keys


def robust(controller, keys, samples):
    r = vrths.robustness(samples=samples, case="vbi", controller=controller, **keys)
    s = r["summary"][METRIC]
    return {
        "nominal": r["summary"]["nominal"][METRIC],
        "median": s["median"],
        "p95": s["p95"],
        "worst": s["worst"],
        "trips": r["summary"]["interlock_trips"],
    }


def linear_threshold(cfg, valve_factor=1.0, with_filter=True):
    """Lowest leakage factor f = C_tl / C_tl(Tab. 2) for which the
    compensated table (the wheel set on the platen, the table's own loop, no
    outer loop, continuous) is stable: docs/MODEL.md section 16. Without
    G_L it is the closed form f* of Eq. 16.3; with G_L the roots of Eq. 16.2."""
    beta, ap, vol = cfg["table.bulk_modulus"], cfg["table.piston_area"], cfg["table.volume"]
    m_t, m_w = cfg["table.platen_mass"], cfg["vehicle.wheel_mass"]
    flow = valve_factor * cfg["table.valve_gain"] * math.sqrt(cfg["table.supply_pressure"] / cfg["table.oil_density"])
    k_h = 4 * beta * ap**2 / vol                        # the oil column's stiffness [N/m]
    k_v = 4 * beta * ap * flow * cfg["table.kp"] / vol  # valve force gain [N/(m s)]
    a0_nominal = 4 * beta * cfg["table.leakage"] / vol  # 4 beta_e C_tl / V_t [1/s]
    a0_hat, b3_hat, T = -cfg["model.a33"], cfg["model.b3"], cfg["drc.filter_time_constant"]
    kappa = k_v / (b3_hat * m_t)
    m_eff = m_t + (1 - kappa) * m_w
    if not with_filter:
        return (kappa * m_w * a0_hat + m_eff * k_v / k_h) / ((m_t + m_w) * a0_nominal)
    s = np.poly1d([1.0, 0.0])

    def stable(f):
        lhs = (m_t + m_w) * (s + f * a0_nominal) * np.poly1d([T, 1.0]) - kappa * m_w * (s + a0_hat)
        return max((s * s * lhs + (k_h * s + k_v) * np.poly1d([T, 1.0])).r.real) < 0

    lo, hi = 0.01, 10.0  # unstable, stable
    while hi - lo > 1e-5:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if stable(mid) else (mid, hi)
    return hi


def scan_run(leak0, gain0, f, g):
    v = vrths.vbi(controller="drc", compare_standard=True,
                  **{"table.leakage": f * leak0, "table.valve_gain": g * gain0})
    return v.status, v.metrics.get(METRIC, float("nan"))


class ScaledA0Drc:
    """`drc` (Eqs. 6-8, 11) as a Python controller from `vrths design`'s
    matrices, with the compensator's a0 = alpha |a33|; the design (the outer
    loop, the Kalman filter, m_t, b3) is the nominal one."""

    def __init__(self, alpha=1.0):
        d = vrths.design(controller="drc")
        self.phi, self.gamma = np.array(d["Phi"]), np.array(d["Gamma"])
        self.kf, self.k0, self.m = np.array(d["Kf"]), d["K0"], np.array(d["kalman_gain"])
        cfg = vrths.Config()
        self.mass = cfg["model.platen_mass"] or cfg["table.platen_mass"]
        a0, b3, T = -alpha * cfg["model.a33"], cfg["model.b3"], cfg["drc.filter_time_constant"]
        c = 2 / d["Ts"]  # Tustin, docs/MODEL.md section 5
        self.b0 = -(c + a0) / ((T * c + 1) * self.mass * b3)
        self.b1 = (c - a0) / ((T * c + 1) * self.mass * b3)
        self.a1 = (1 - T * c) / (1 + T * c)

    def start(self, info):
        self.xp, self.fl1, self.de1 = np.zeros(3), 0.0, 0.0

    def update(self, x_ref, y):
        fl = y.F_actuator - self.mass * y.a_table  # Eq. 7
        de = self.b0 * fl + self.b1 * self.fl1 - self.a1 * self.de1  # Eq. 6
        self.fl1, self.de1 = fl, de
        xc = self.xp + self.m @ np.array([y.x_table - self.xp[0], y.a_table - self.xp[2]])
        ur = self.k0 * x_ref - self.kf @ xc  # Eq. 11
        self.xp = self.phi @ xc + self.gamma * ur
        return ur - de  # Eq. 8


def quantile(values, q):
    """The quantile of `vrths robustness` (linear between order statistics)."""
    v = np.sort(values)
    h = q * (len(v) - 1)
    lo = int(math.floor(h))
    hi = min(lo + 1, len(v) - 1)
    return v[lo] if v[hi] == v[lo] else v[lo] + (h - lo) * (v[hi] - v[lo])


def fix_rows(samples, alphas=(1.0, 0.8, 0.6, 0.4)):
    draws = vrths.robustness(samples=samples, case="vbi", controller="drc")["table"]

    def plant(i):
        return {"table.bulk_modulus": draws["bulk_modulus"][i], "table.platen_mass": draws["platen_mass"][i],
                "table.leakage": draws["leakage"][i], "table.valve_gain": draws["valve_gain"][i],
                "vehicle.wheel_mass": draws["wheel_mass"][i],
                "vehicle.masses": [draws["mass_bogie"][i], draws["mass_carbody"][i]],
                "vehicle.stiffnesses": [draws["stiffness_bogie"][i], draws["stiffness_carbody"][i]],
                "vehicle.dampings": [draws["damping_bogie"][i], draws["damping_carbody"][i]]}

    rows = []
    for alpha in alphas:
        errors = []
        for i in range(samples):
            v = vrths.vbi(controller=ScaledA0Drc(alpha), compare_standard=True, engine="reference", **plant(i))
            errors.append(v.metrics[METRIC] if v.status == "ok" else float("inf"))
        nominal = vrths.vbi(controller=ScaledA0Drc(alpha), compare_standard=True, engine="reference").metrics[METRIC]
        rows.append({"alpha": alpha, "samples": samples, "nominal": nominal, "median": quantile(errors, 0.5),
                     "p95": quantile(errors, 0.95), "worst": max(errors)})
        print(rows[-1], flush=True)
    return rows


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def figure(path, oat, spread_rows, scan_rows, threshold):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 3, figsize=(15, 4.4))
    groups = list(GROUPS)
    width = 0.27
    for i, c in enumerate(CONTROLLERS):
        p95 = [next(r["p95"] for r in oat if r["controller"] == c and r["spread"] == g) for g in groups]
        ax[0].bar(np.arange(len(groups)) + (i - 1) * width, p95, width, label=c)
    ax[0].set_xticks(np.arange(len(groups)))
    ax[0].set_xticklabels(groups, rotation=20)
    ax[0].set_yscale("log")
    ax[0].set_ylabel("p95 wheel-set NRMS error [%]")
    ax[0].set_title("one spread at a time (vbi)")
    ax[0].legend()

    for c in CONTROLLERS:
        rows = [r for r in spread_rows if r["controller"] == c]
        ax[1].plot([r["spread_leakage"] for r in rows], [r["p95"] for r in rows], "o-", label=c)
    ax[1].set_yscale("log")
    ax[1].set_xlabel("spread.leakage (others 0)")
    ax[1].set_ylabel("p95 wheel-set NRMS error [%]")
    ax[1].set_title("leakage spread alone")
    ax[1].legend()

    for g in sorted({r["valve_gain_factor"] for r in scan_rows}):
        rows = [r for r in scan_rows if r["valve_gain_factor"] == g]
        err = [r[METRIC] if r["status"] == "ok" else 1e3 for r in rows]  # a trip drawn at 1000 %
        line = ax[2].plot([r["leakage_factor"] for r in rows], err, "o-", label=f"drc, valve gain x{g:g}")
        if g in threshold:
            ax[2].axvline(threshold[g], color=line[0].get_color(), ls=":")
    ax[2].set_yscale("log")
    ax[2].set_xlabel("table.leakage / 2.87e-10 (one plant)")
    ax[2].set_ylabel("wheel-set NRMS error [%]")
    ax[2].set_title("drc, one plant (trip: 1000 %); dotted: Eq. 16.2")
    ax[2].legend()
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--samples", type=int, default=40)
    ap.add_argument("--out", default="build/drc_sensitivity")
    ap.add_argument("--figure", default="docs/drc_sensitivity.png")
    ap.add_argument("--only-fix", action="store_true", help="run part 4 alone")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    t0 = time.time()
    write_csv(os.path.join(args.out, "fix.csv"), fix_rows(args.samples))
    if args.only_fix:
        print(f"wrote {args.out}/fix.csv in {time.time() - t0:.0f} s")
        return

    oat = []
    for c in CONTROLLERS:
        for g in GROUPS:
            row = {"controller": c, "spread": g, "samples": args.samples}
            row.update(robust(c, spreads(g), args.samples))
            oat.append(row)
            print(f"{c:6s} {g:13s} p95 {row['p95']:9.2f} median {row['median']:7.2f} "
                  f"worst {row['worst']:9.2f} trips {row['trips']}", flush=True)
    write_csv(os.path.join(args.out, "oat.csv"), oat)

    spread_rows = []
    for c in CONTROLLERS:
        for s in [0.1, 0.2, 0.3, 0.4, 0.5]:
            row = {"controller": c, "spread_leakage": s, "samples": args.samples}
            row.update(robust(c, spreads("leakage", leakage=s), args.samples))
            spread_rows.append(row)
            print(f"{c:6s} spread.leakage {s:.1f} p95 {row['p95']:9.2f}", flush=True)
    write_csv(os.path.join(args.out, "leakage_spread.csv"), spread_rows)

    nominal = vrths.Config()
    leak0, gain0 = nominal["table.leakage"], nominal["table.valve_gain"]
    scan_rows = []
    for g in [0.8, 1.0, 1.2]:
        for f in [0.4, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.9, 1.0, 1.25, 1.5]:
            status, err = scan_run(leak0, gain0, f, g)
            scan_rows.append({"valve_gain_factor": g, "leakage_factor": f, "status": status, METRIC: err})
            print(f"drc valve x{g} leakage x{f}: {status} {err:.2f} %", flush=True)
    write_csv(os.path.join(args.out, "leakage_scan.csv"), scan_rows)

    threshold_rows, threshold = [], {}
    for g in [0.8, 1.0, 1.2]:
        limit = 2 * next(r[METRIC] for r in scan_rows if r["valve_gain_factor"] == g and r["leakage_factor"] == 1.0)
        lo, hi = 0.3, 1.0  # error above / below the limit
        while hi - lo > 0.005:
            mid = 0.5 * (lo + hi)
            status, err = scan_run(leak0, gain0, mid, g)
            lo, hi = (lo, mid) if status == "ok" and err < limit else (mid, hi)
        threshold[g] = linear_threshold(nominal, g)
        threshold_rows.append({"valve_gain_factor": g, "measured": round(hi, 4),
                               "linear_with_filter": threshold[g],
                               "closed_form": linear_threshold(nominal, g, with_filter=False)})
        print(threshold_rows[-1], flush=True)
    write_csv(os.path.join(args.out, "threshold.csv"), threshold_rows)

    figure(args.figure, oat, spread_rows, scan_rows, threshold)
    print(f"wrote {args.out}/*.csv and {args.figure} in {time.time() - t0:.0f} s")


if __name__ == "__main__":
    main()
