"""Band plots of `granwave propagate` (run by app/propagate.cpp with /usr/bin/python3).

    plot_propagation.py OUT_DIR

bands.png: wave speeds (static v_p, v_s from M_z, G_xz, and each dynamic probe's v0) and the
moduli M_z, G_xz against p' per probe state: weighted mean (marker), 90 % interval (bar), the
samples (dots, area ∝ weight); the series of a panel are set side by side at each state.
dispersion_band.png: for each dispersion table, v(k) = ω/k, weighted mean and 90 % band, one
panel per probe, over the acoustic branch (probes/branches.hpp) on the modes where every
sample's branch has a point.
"""
import csv
import glob
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

def acoustic_branch(d):
    """Rows of a propagated dispersion table: the acoustic branch, on the modes every sample's
    branch reached (the table holds no other rows)."""
    return list(range(len(d["mode"])))


def read(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    names = [c.rsplit(" [", 1)[0] for c in rows[0]]
    units = [c.rsplit(" [", 1)[1][:-1] for c in rows[0]]
    cols = {n: [float(r[i]) for r in rows[1:]] for i, n in enumerate(names)}
    return cols, dict(zip(names, units))


def main(out):
    prop, _ = read(os.path.join(out, "propagation.csv"))
    vals, _ = read(os.path.join(out, "values.csv"))
    states = range(len(prop["state_index"]))
    labels = ["b%d, e_a %.2f %%" % (prop["branch"][k], 100 * prop["axial_strain"][k]) for k in states]
    speeds = [("axial_zz_velocity", "v_p (static, M_z)"), ("shear_xz_velocity", "v_s (static, G_xz)")]
    speeds += [(n[: -len("_mean")], n[: -len("_v0_mean")] + " v0")
               for n in prop if n.endswith("_v0_mean")]
    speeds = [(n, l) for n, l in speeds if n + "_mean" in prop and any(math.isfinite(v) for v in prop[n + "_mean"])]
    moduli = [(n, l) for n, l in [("axial_zz_modulus", "M_z"), ("shear_xz_modulus", "G_xz")] if n + "_mean" in prop]
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    p = [v / 1e6 for v in prop["p_mean"]]
    sample_p = [v / 1e6 for v in vals["p"]]
    w = vals["weight"]
    for ax, group, scale, unit in [(axes[0], speeds, 1.0, "m/s"), (axes[1], moduli, 1e6, "MPa")]:
        # Series side by side at each state (static and dynamic speeds nearly coincide).
        step = 0.015 * ((max(p) - min(p)) or 1.0)
        for i, (name, label) in enumerate(group):
            dx = (i - (len(group) - 1) / 2) * step
            mean = [v / scale for v in prop[name + "_mean"]]
            lo = [(m - v / scale) for m, v in zip(mean, prop[name + "_q05"])]
            hi = [(v / scale - m) for m, v in zip(mean, prop[name + "_q95"])]
            line = ax.errorbar([x + dx for x in p], mean, yerr=[lo, hi], fmt="o", capsize=4,
                               label=label + " (mean, 90 %)")
            ax.scatter([x + dx for x in sample_p], [v / scale for v in vals[name]], s=[200 * x for x in w],
                       color=line[0].get_color(), alpha=0.3, edgecolors="none")
        for k in states:
            ax.annotate(labels[k], (p[k], ax.get_ylim()[0]), rotation=90, fontsize=7, va="bottom", alpha=0.6)
        ax.set_xlabel("p' [MPa]")
        ax.set_ylabel(unit)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[0].set_title("wave speeds at the probe states")
    axes[1].set_title("relaxed moduli on the elastic plateau")
    n = len(set(vals["sample"]))
    fig.suptitle("posterior propagation: %d samples, weighted mean and 90 %% interval" % n)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "bands.png"), dpi=120)
    plt.close(fig)

    tables = sorted(glob.glob(os.path.join(out, "dispersion_*.csv")))
    if not tables:
        return
    by_probe = {}  # dispersion_<state>_<probe>.csv, state = state_b<branch>_e<e_a>
    for t in tables:
        m = re.match(r"dispersion_(state_b\d+_e[0-9.eE+-]+?)_(.+)\.csv$", os.path.basename(t))
        if m:
            by_probe.setdefault(m.group(2), []).append((m.group(1), t))
    if not by_probe:
        return
    fig, axes = plt.subplots(1, len(by_probe), figsize=(6 * len(by_probe), 4.5), squeeze=False)
    for ax, (probe, items) in zip(axes[0], sorted(by_probe.items())):
        for stem, t in items:
            d, _ = read(t)
            keep = acoustic_branch(d)
            k = [d["k_mean"][i] for i in keep]
            line, = ax.plot(k, [d["phase_velocity_mean"][i] for i in keep], ".-", ms=3, label=stem)
            ax.fill_between(k, [d["phase_velocity_q05"][i] for i in keep], [d["phase_velocity_q95"][i] for i in keep],
                            color=line.get_color(), alpha=0.25)
        ax.set_xlabel("k [1/m]")
        ax.set_ylabel("phase velocity ω/k [m/s]")
        ax.set_title(probe + ": weighted mean and 90 % band\n(acoustic branch, modes reached by every sample)",
                     fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "dispersion_band.png"), dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main(sys.argv[1])
