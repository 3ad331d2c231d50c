#!/usr/bin/env python3
"""Figure of the iteration-0 designs: the first two coordinates of each design's points, with
its centred L2 discrepancy (Hickernell 1998) in the title, next to N i.i.d. uniform points.

usage: plot_designs.py GRANWAVE_DESIGNS OUT.png [N DIM SEED]
(GRANWAVE_DESIGNS: the build's calibration/granwave_designs; default N = 100, DIM = 4, SEED = 1)
"""
import csv
import io
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def centred_l2(x):
    """CD of the rows of x (closed form, Hickernell 1998): the square root of CD²."""
    n, d = x.shape
    z = np.abs(x - 0.5)
    single = np.prod(1 + 0.5 * z - 0.5 * z**2, axis=1).sum()
    pair = np.prod(1 + 0.5 * z[:, None, :] + 0.5 * z[None, :, :] - 0.5 * np.abs(x[:, None, :] - x[None, :, :]), axis=2).sum()
    return np.sqrt((13 / 12) ** d - 2 / n * single + pair / n**2)


def main():
    if len(sys.argv) not in (3, 6):
        sys.exit(__doc__)
    n, dim, seed = (sys.argv[3], sys.argv[4], sys.argv[5]) if len(sys.argv) == 6 else ("100", "4", "1")
    text = subprocess.run([sys.argv[1], n, dim, seed], check=True, capture_output=True, text=True).stdout
    designs = {}
    for row in csv.DictReader(io.StringIO(text)):
        designs.setdefault(row["design"], []).append([float(row[f"u_{k}"]) for k in range(int(dim))])
    rng = np.random.default_rng(int(seed))
    iid = np.mean([centred_l2(rng.random((int(n), int(dim)))) for _ in range(100)])
    designs["i.i.d. uniform"] = rng.random((int(n), int(dim))).tolist()
    fig, axes = plt.subplots(1, len(designs), figsize=(3.2 * len(designs), 3.4))
    for ax, (name, points) in zip(axes, designs.items()):
        x = np.array(points)
        ax.plot(x[:, 0], x[:, 1], ".", ms=4)
        ax.set_title(f"{name}\nCD = {centred_l2(x):.4f} ({centred_l2(x) / iid:.2f}× i.i.d.)", fontsize=9)
        ax.set_xlim(0, 1)
        ax.set_ylim(0, 1)
        ax.set_aspect("equal")
        ax.set_xlabel("u_0 [-]")
        ax.set_ylabel("u_1 [-]")
        ax.set_xticks(np.linspace(0, 1, 6))
        ax.set_yticks(np.linspace(0, 1, 6))
        ax.grid(alpha=0.3)
    fig.suptitle(f"iteration-0 designs, N = {n} in {dim} dimensions (first two shown), seed {seed}; "
                 f"mean CD of 100 i.i.d. sets {iid:.4f}", fontsize=9)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)


if __name__ == "__main__":
    main()
