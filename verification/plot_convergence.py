"""Plots convergence.csv of `granwave verify`: |relative error| against the resolution parameter
and against wall time, log-log, one line per study (observed and expected order in the legend)."""
import csv
import os
import sys
from collections import OrderedDict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(csv_path, png_path):
    studies = OrderedDict()
    with open(csv_path, newline="") as f:
        for row in csv.DictReader(f):
            s = studies.setdefault(row["study"], {"parameter": row["parameter"], "x": [], "err": [],
                                                  "wall": [], "expected": float(row["expected_order"]),
                                                  "observed": float(row["observed_order"])})
            s["x"].append(float(row["parameter_value"]))
            s["err"].append(abs(float(row["rel_error"])))
            s["wall"].append(max(float(row["wall_s"]), 1e-6))
    parameters = list(OrderedDict.fromkeys(s["parameter"] for s in studies.values()))
    fig, axes = plt.subplots(len(parameters), 2, figsize=(12, 4.2 * len(parameters)), squeeze=False)
    for row, parameter in enumerate(parameters):
        ax_p, ax_w = axes[row]
        for name, s in studies.items():
            if s["parameter"] != parameter:
                continue
            label = f"{name} (order {s['observed']:.2f}, expected {s['expected']:g})"
            ax_p.loglog(s["x"], s["err"], "o-", label=label)
            ax_w.loglog(s["wall"], s["err"], "o-", label=name)
        ax_p.set_xlabel(parameter)
        ax_p.set_ylabel("|relative error| [-]")
        ax_p.legend(fontsize=7)
        ax_p.grid(True, which="both", alpha=0.3)
        ax_w.set_xlabel("wall time of the level [s]")
        ax_w.set_ylabel("|relative error| [-]")
        ax_w.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    tmp = png_path + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, png_path)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
