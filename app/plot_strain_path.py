"""Plots p', q and K0 against the axial strain e_a on a strain path (rows of timeseries.csv with
branch > 0), one panel each, with the measured record (columns e_a p q n, MPa) overlaid when one
is given; the record's K0 = σ_r/σ_a follows from σ_a = p + 2q/3, σ_r = p − q/3."""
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
    # e_a counted from the first row, as the strain_path stage counts it from its start.
    return [[r[0] - rows[0][0]] + r[1:] for r in rows] if rows else rows


def main(csv_path, png_path, record_path="-"):
    with open(csv_path, newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], [[float(v) for v in r] for r in rows[1:] if r]
    col = {name.split(" [")[0]: k for k, name in enumerate(header)}
    path = [r for r in data if r[col["branch"]] > 0]
    branches = sorted({int(r[col["branch"]]) for r in path})
    rec = read_record(record_path) if record_path != "-" else []

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.8))
    panels = [("p", "mean stress p' [MPa]", lambda r: r[col["p"]] / 1e6, lambda m: m[1]),
              ("q_signed", "deviatoric stress q = σ_a − σ_r [MPa]",
               lambda r: r[col["q_signed"]] / 1e6, lambda m: m[2]),
              ("K0", "K0 = σ_r / σ_a [-]", lambda r: r[col["K0"]],
               lambda m: (m[1] - m[2] / 3.0) / (m[1] + 2.0 * m[2] / 3.0))]
    for ax, (_, label, dem, measured) in zip(axes, panels):
        if rec:
            ax.plot([100.0 * m[0] for m in rec], [measured(m) for m in rec], "-", color="0.35",
                    lw=1.5, label="measured record")
        for k, b in enumerate(branches):
            # A branch starts at the turning point that ends the previous one.
            seg = [r for i, r in enumerate(path) if int(r[col["branch"]]) == b or
                   (i + 1 < len(path) and int(path[i + 1][col["branch"]]) == b and
                    int(r[col["branch"]]) == b - 1)]
            ax.plot([100.0 * r[col["axial_strain"]] for r in seg], [dem(r) for r in seg],
                    "o-", ms=3, lw=1.2, color=f"C{k}",
                    label=f"DEM branch {b} ({'loading' if b % 2 else 'unloading'})")
        ax.set_xlabel("axial strain e_a [%]")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="upper left")
    fig.suptitle("oedometric path (ε_xx = ε_yy = 0): DEM after each relaxed increment" +
                 (", measured record in grey" if rec else ""), fontsize=11)
    fig.tight_layout()
    fig.savefig(png_path, dpi=120)


if __name__ == "__main__":
    main(*sys.argv[1:4])
