"""Plots a granwave time series (timeseries.csv): stresses, porosity and coordination vs step,
with the stage boundaries marked. In a compress stage tuned to a target porosity, every friction
trial restarts from the loose state: the porosity jumps back up and the stresses fall to zero."""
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
    axes[0].plot(step, [v / 1e6 for v in get("q")], label="q = √(3/2 s:s)")
    axes[0].set_ylabel("stress [MPa]")
    axes[0].legend(loc="lower right", framealpha=0.9)
    axes[1].plot(step, get("porosity"))
    axes[1].set_ylabel("porosity n [-]")
    axes[2].plot(step, get("coordination"), label="Z")
    axes[2].plot(step, get("coordination_no_rattlers"), label="Z (no rattlers)")
    axes[2].set_ylabel("coordination [-]")
    axes[2].set_xlabel("step")
    axes[2].legend(loc="lower right", framealpha=0.9)
    stage = get("stage_index")
    starts = [k for k in range(len(stage)) if k == 0 or stage[k] != stage[k - 1]]
    for i, k in enumerate(starts):
        for ax in axes:
            ax.axvline(step[k], color="0.6", ls=":", lw=1)
        # Staggered: short stages at the end start close together; near the right edge the
        # label goes to the left of its line.
        right = step[k] > step[0] + 0.85 * (step[-1] - step[0])
        axes[0].annotate(f"stage {int(stage[k])}", (step[k], 1.0),
                         xycoords=("data", "axes fraction"),
                         xytext=(-3 if right else 3, -12 - 10 * (i % 3)),
                         textcoords="offset points", ha="right" if right else "left",
                         fontsize=8, color="0.35")
    for ax in axes:
        ax.grid(alpha=0.3)
    n = get("porosity")
    if any(b - a > 0.1 for a, b in zip(n, n[1:])):
        fig.suptitle("each friction trial of the compress stage restarts from the loose packing "
                     "(porosity jumps up, stresses drop to zero)", fontsize=9)
    fig.tight_layout()
    fig.savefig(png_path, dpi=120)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
