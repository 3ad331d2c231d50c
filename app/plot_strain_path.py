"""Plots p and q against the axial strain e_a on a strain path (rows of timeseries.csv with
branch > 0), with the measured record (columns e_a p q n, MPa) overlaid when one is given."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_record(path):
    rows = []
    with open(path) as f:
        for line in f:
            line = line.split("#")[0].split()
            if len(line) == 4:
                rows.append([float(v) for v in line])
    return rows


def main(csv_path, png_path, record_path="-"):
    with open(csv_path, newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], [[float(v) for v in r] for r in rows[1:] if r]
    col = {name.split(" [")[0]: k for k, name in enumerate(header)}
    path = [r for r in data if r[col["branch"]] > 0]
    e = [100.0 * r[col["axial_strain"]] for r in path]
    fig, ax = plt.subplots(figsize=(7, 5))
    ax.plot(e, [r[col["p"]] / 1e6 for r in path], "o-", ms=3, color="C0", label="p' (DEM)")
    ax.plot(e, [r[col["q_signed"]] / 1e6 for r in path], "s-", ms=3, color="C1",
            label="q = σ_a − σ_r (DEM)")
    if record_path != "-":
        rec = read_record(record_path)
        ax.plot([100.0 * r[0] for r in rec], [r[1] for r in rec], "--", color="C0",
                label="p' (measured)")
        ax.plot([100.0 * r[0] for r in rec], [r[2] for r in rec], "--", color="C1",
                label="q (measured)")
    ax.set_xlabel("axial strain e_a [%]")
    ax.set_ylabel("stress [MPa]")
    ax.legend()
    fig.tight_layout()
    fig.savefig(png_path, dpi=120)


if __name__ == "__main__":
    main(*sys.argv[1:4])
