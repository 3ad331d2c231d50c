#!/usr/bin/python3
"""Plots of one calibration iteration (SCIENCE §8): pair plot of the samples coloured by weight
and the ensemble band (weighted mean ± 2 sd) of each observable over the data points, labelled by
the data file's folder and name (a measured record or a twin experiment's synthetic one).
usage: plot_calibration.py ITER_DIR DATA_FILE CONTROL OBS[,OBS...] SCALE[,SCALE...]
(SCALE converts the data file's units to the SI units of the outputs, e.g. 1e6 for MPa.)"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def read_csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    names = [h.split(" [")[0] for h in header]
    data = np.genfromtxt(path, delimiter=",", skip_header=1, ndmin=2)
    return names, data


def main():
    it_dir, data_file, control, obs, scales = sys.argv[1:6]
    obs = obs.split(",")
    scales = [float(s) for s in scales.split(",")]
    names, s = read_csv(f"{it_dir}/samples.csv")
    w = s[:, names.index("weight")]
    params = names[1:names.index("ok")]
    d = len(params)
    fig, axes = plt.subplots(d, d, figsize=(2.6 * d, 2.6 * d), squeeze=False)
    order = np.argsort(w)
    for i in range(d):
        for j in range(d):
            ax = axes[i][j]
            xi = s[order, 1 + j]
            if i == j:
                ax.hist(s[:, 1 + j], bins=20, weights=w, color="tab:blue")
            else:
                sc = ax.scatter(xi, s[order, 1 + i], c=w[order], s=12, cmap="viridis")
            if i == d - 1:
                ax.set_xlabel(params[j])
            if j == 0:
                ax.set_ylabel(params[i])
    fig.colorbar(sc, ax=axes, shrink=0.6, label="weight")
    fig.savefig(f"{it_dir}/posterior_pairs.png", dpi=110)
    plt.close(fig)

    onames, o = read_csv(f"{it_dir}/observables.csv")
    # As the C++ reader: the first line names the columns ('#' optional), then whitespace- or
    # comma-separated rows.
    with open(data_file) as f:
        lines = [line.replace(",", " ").split() for line in f]
    header = [h for h in lines[0] if h != "#"]
    header[0] = header[0].lstrip("#") or header[0]
    data_points = np.array([[float(v) for v in row] for row in lines[1:] if row], ndmin=2)
    # Named by its folder and file (e.g. glass_beads_oedometer/obsdata.dat, the measured record,
    # or glass_beads_twin_truth/data.txt, a twin experiment's synthetic one).
    path = os.path.normpath(data_file)
    data_label = os.path.join(os.path.basename(os.path.dirname(path)), os.path.basename(path))
    n = int(o[:, 0].max()) + 1
    steps = int(o[:, 1].max()) + 1
    x = o[:steps, 2]
    fig, axes = plt.subplots(1, len(obs), figsize=(4.5 * len(obs), 3.6), squeeze=False)
    for k, name in enumerate(obs):
        y = o[:, onames.index(name)].reshape(n, steps)
        ok = np.all(np.isfinite(y), axis=1) & (w > 0)
        ww = w[ok] / w[ok].sum()
        mean = ww @ y[ok]
        sd = np.sqrt(np.maximum(ww @ (y[ok] - mean) ** 2, 0.0))
        ax = axes[0][k]
        ax.fill_between(x, mean - 2 * sd, mean + 2 * sd, alpha=0.3, label="ensemble ± 2 sd")
        ax.plot(x, mean, label="weighted mean")
        ax.plot(data_points[:, header.index(control)], data_points[:, header.index(name)] * scales[k], "k.",
                ms=3, label=data_label)
        ax.set_xlabel(control)
        ax.set_ylabel(name)
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(f"{it_dir}/ensemble_band.png", dpi=110)


if __name__ == "__main__":
    main()
