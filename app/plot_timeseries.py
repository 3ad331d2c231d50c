"""Plots a granwave time series (timeseries.csv): stresses, porosity and coordination vs step."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(csv_path, png_path):
    with open(csv_path, newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], [[float(v) for v in r] for r in rows[1:] if r]
    col = {name.split(" [")[0]: k for k, name in enumerate(header)}
    get = lambda name: [r[col[name]] for r in data]  # noqa: E731
    step = get("step")
    fig, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    axes[0].plot(step, [v / 1e6 for v in get("p")], label="p'")
    axes[0].plot(step, [v / 1e6 for v in get("q")], label="q")
    axes[0].set_ylabel("stress [MPa]")
    axes[0].legend()
    axes[1].plot(step, get("porosity"))
    axes[1].set_ylabel("porosity n [-]")
    axes[2].plot(step, get("coordination"), label="Z")
    axes[2].plot(step, get("coordination_no_rattlers"), label="Z (no rattlers)")
    axes[2].set_ylabel("coordination [-]")
    axes[2].set_xlabel("step")
    axes[2].legend()
    fig.tight_layout()
    fig.savefig(png_path, dpi=120)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
