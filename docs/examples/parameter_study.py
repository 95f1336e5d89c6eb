"""A parameter study from Python: tracking error of three controllers against the oil's bulk modulus.

    python3 docs/examples/parameter_study.py [OUT_DIR]      (default runs/examples)

The plant's bulk modulus (table.bulk_modulus) sets the oil column's stiffness
and so the table's bandwidth. Each controller is designed, as in a laboratory,
on the fixed design model (Eq. 5, the model.* keys: the paper's, of the
nominal table), which the swept table.bulk_modulus does not reach; so the
study shows how the tracking error J2 of the chirp test moves when the real
table's oil is stiffer or softer than the table the design assumed (a
robustness study, not one design per plant). The cases run on a pool of threads (vrths.sweep). Writes
OUT_DIR/parameter_study.png and parameter_study.csv. VRTHS_EXAMPLE_SHORT=1
runs fewer, shorter cases.
"""
import csv
import os
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import vrths  # noqa: E402


def main():
    out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "runs/examples")
    out.mkdir(parents=True, exist_ok=True)
    short = bool(os.environ.get("VRTHS_EXAMPLE_SHORT"))
    nominal = vrths.Config()["table.bulk_modulus"]
    factors = np.linspace(0.5, 1.5, 3 if short else 9)
    controllers = ["none", "outer", "drc"]
    base = vrths.Config(engine="reference", **{"chirp.duration": 2 if short else 20})
    axes = {"controller": controllers, "table.bulk_modulus": [f * nominal for f in factors]}
    results = vrths.sweep(base, axes, command="chirp")
    fig, ax = plt.subplots(figsize=(7, 4.5))
    rows = []
    for i, name in enumerate(controllers):
        chunk = results[i * len(factors):(i + 1) * len(factors)]
        j2 = [r.metrics["J2_nrms_percent"] if r.status == "ok" else np.nan for r in chunk]
        ax.plot(factors, j2, "o-", label=name)
        rows += [(name, f * nominal, r.status, v) for f, r, v in zip(factors, chunk, j2)]
    ax.set_xlabel("bulk modulus / nominal")
    ax.set_ylabel("J2 NRMS tracking error [%]")
    ax.set_yscale("log")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    ax.set_title("chirp test against the oil's bulk modulus (reference engine)")
    fig.tight_layout()
    fig.savefig(out / "parameter_study.png", dpi=110)
    with open(out / "parameter_study.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["controller", "bulk_modulus", "status", "J2_nrms_percent"])
        w.writerows(rows)
    for row in rows:
        print(f"{row[0]:6s} bulk modulus {row[1]:.3g} Pa: {row[2]}, J2 {row[3]:.3f} %")
    print(f"-> {out / 'parameter_study.png'}")


if __name__ == "__main__":
    main()
