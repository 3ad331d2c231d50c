"""Plots convergence.csv of `granwave verify`: |relative error| against the resolution parameter
(observed and expected order in the legend) and the work-precision diagram, |relative error|
against the CPU seconds of the level (the minimum over its repetitions; observed work-precision
order next to the expected one, expected order / measured cost order), log-log, one line per
study. Studies whose levels carry no CPU time (cpu_s = 0) appear in the left panel only."""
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
            s = studies.setdefault(row["study"], {
                "parameter": row["parameter"], "x": [], "err": [], "cpu": [],
                "expected": float(row["expected_order"]),
                "observed": float(row["observed_order"]),
                "cost": float(row["cost_order"]),
                "wp": float(row["work_precision_order"])})
            s["x"].append(float(row["parameter_value"]))
            s["err"].append(max(abs(float(row["rel_error"])), 1e-300))
            s["cpu"].append(float(row["cpu_s"]))
    parameters = list(OrderedDict.fromkeys(s["parameter"] for s in studies.values()))
    fig, axes = plt.subplots(len(parameters), 2, figsize=(13, 4.4 * len(parameters)),
                             squeeze=False)
    for row, parameter in enumerate(parameters):
        ax_p, ax_w = axes[row]
        timed = False
        for name, s in studies.items():
            if s["parameter"] != parameter:
                continue
            label = f"{name} (order {s['observed']:.2f}, expected {s['expected']:g})"
            line, = ax_p.loglog(s["x"], s["err"], "o-", label=label)
            if all(c > 0.0 for c in s["cpu"]):
                timed = True
                expected_wp = s["expected"] / s["cost"] if s["cost"] != 0.0 else float("nan")
                ax_w.loglog(s["cpu"], s["err"], "o-", color=line.get_color(),
                            label=f"{name} (wp order {s['wp']:.2f}, expected {expected_wp:.2f})")
        ax_p.set_xlabel(parameter)
        ax_p.set_ylabel("|relative error| [-]")
        ax_p.legend(fontsize=7)
        ax_p.grid(True, which="both", alpha=0.3)
        ax_w.set_xlabel("CPU time of the level [s] (minimum of its repetitions)")
        ax_w.set_ylabel("|relative error| [-]")
        ax_w.set_title("work-precision", fontsize=9)
        if timed:
            ax_w.legend(fontsize=7)
        else:
            ax_w.text(0.5, 0.5, "levels not timed (a sample-size study, not a discretisation)",
                      ha="center", va="center", transform=ax_w.transAxes, fontsize=8)
        ax_w.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    tmp = png_path + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, png_path)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
