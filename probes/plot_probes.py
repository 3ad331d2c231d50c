"""Plots of `granwave probe` results (argument: the output folder). Per state folder: log S(k, ω)
heat maps with the fitted branch, v against travel distance, v(k), vDOS, the static
degradation curves; across states:
dispersion normalised by v⁰ per load branch, and v_p, v_s against p' from the static,
time-domain and frequency-domain probes together."""
import csv
import glob
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_table(path):
    """Columns of a results CSV (header `name [unit]`) keyed by name."""
    with open(path) as f:
        rows = list(csv.reader(f))
    names = [h.rsplit(" [", 1)[0] for h in rows[0]]
    cols = {n: [] for n in names}
    for r in rows[1:]:
        for n, v in zip(names, r):
            cols[n].append(float(v))
    return cols


def branch_fits(t, rv_height=0.0):
    """Rows of the acoustic branch (branch 0) of a dispersion table, ascending k."""
    return [i for i, b in enumerate(t["branch"]) if b == 0]


def branches(t):
    """Row indices per branch id: 0 acoustic, 1, 2, … optical."""
    out = {}
    for i, b in enumerate(t["branch"]):
        out.setdefault(int(b), []).append(i)
    return out


OPTICAL_MARKERS = ["^", "s", "v", "D", "<", ">", "p", "h"]


def probe_of(path, suffix):
    return os.path.basename(path)[: -len(suffix)]


def state_label(s):
    b = int(s["branch"][0])
    e = s["axial_strain"][0]
    p = s["p"][0] / 1e6
    if b > 0 and not math.isnan(e):
        return f"branch {b}, e_a {100 * e:.2f} %, p' {p:.2f} MPa"
    return f"p' {p:.2f} MPa"


def spectrum_plots(state_dir, name):
    for path in sorted(glob.glob(os.path.join(state_dir, "*_spectrum.csv"))):
        probe = probe_of(path, "_spectrum.csv")
        t = read_table(path)
        ks = sorted(set(t["k"]))
        ws = sorted(set(t["omega"]))
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
        disp = os.path.join(state_dir, probe + "_dispersion.csv")
        d = read_table(disp) if os.path.exists(disp) else None
        for ax, key, title in ((axes[0], "S_l", "S_l(k, ω)"), (axes[1], "S_t", "S_t(k, ω)")):
            grid = [[0.0] * len(ks) for _ in ws]
            ki = {k: i for i, k in enumerate(ks)}
            wi = {w: i for i, w in enumerate(ws)}
            top = max(t[key]) if t[key] else 1.0
            for k, w, s in zip(t["k"], t["omega"], t[key]):
                grid[wi[w]][ki[k]] = math.log10(max(s, 1e-14 * top))
            ax.pcolormesh([k * 1e-3 for k in ks], [w / (2e6 * math.pi) for w in ws], grid,
                          shading="nearest", cmap="viridis")
            if d is not None:
                for b, rows in sorted(branches(d).items()):
                    ks_b = [d["k"][i] * 1e-3 for i in rows]
                    fs_b = [d["omega"][i] / (2e6 * math.pi) for i in rows]
                    if b == 0:
                        ax.plot(ks_b, fs_b, "w.-", ms=6, lw=0.6, label="acoustic branch ω(k)")
                    else:
                        ax.plot(ks_b, fs_b, OPTICAL_MARKERS[(b - 1) % len(OPTICAL_MARKERS)], mfc="none",
                                mec="orange", ms=4, label="optical branches" if b == 1 else None)
                ax.legend(loc="upper left", fontsize=8)
            ax.set_xlabel("k [1/mm]")
            ax.set_title(f"log10 {title}  [m²/s]")
        axes[0].set_ylabel("f = ω/2π [MHz]")
        fig.suptitle(f"{name}: {probe}")
        fig.tight_layout()
        fig.savefig(os.path.join(state_dir, probe + "_spectrum.png"), dpi=110)
        plt.close(fig)


def overlay(state_dir, name, suffix, x, y, xlabel, ylabel, out, xscale=1.0, yscale=1.0, logy=False,
            rows=None, robust=False):
    paths = sorted(glob.glob(os.path.join(state_dir, "*" + suffix)))
    if not paths:
        return
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    values = []
    for path in paths:
        t = read_table(path)
        keep = rows(t) if rows else range(len(t[x]))
        values += [t[y][i] * yscale for i in keep]
        ax.plot([t[x][i] * xscale for i in keep], [t[y][i] * yscale for i in keep], ".-", ms=3, lw=0.8,
                label=probe_of(path, suffix))
    if logy:
        ax.set_yscale("log")
    if robust and values:
        # Peak picks that fail (a receiver whose first major peak is not the wave's) give
        # travel times near zero and huge L/t_a: keep the axis on the bulk of the points.
        values.sort()
        ax.set_ylim(0.0, 2.0 * values[len(values) // 2])
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(name)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(state_dir, out), dpi=110)
    plt.close(fig)


def vdos_plot(state_dir, name):
    """D(ω) without the lowest bins (the drift of the released column and the DC leakage of
    the window), on a log axis, up to the frequency below which 99.9 % of the rest lies."""
    paths = sorted(glob.glob(os.path.join(state_dir, "*_vdos.csv")))
    if not paths:
        return
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    top = 0.0
    for path in paths:
        t = read_table(path)
        w, d = t["omega"][3:], t["D"][3:]
        total, running = sum(d), 0.0
        for wi, di in zip(w, d):
            running += di
            if running >= 0.999 * total:
                top = max(top, wi)
                break
        ax.plot([v / (2e6 * math.pi) for v in w], d, lw=0.8, label=probe_of(path, "_vdos.csv"))
    ax.set_yscale("log")
    if top > 0:
        ax.set_xlim(0.0, top / (2e6 * math.pi))
    ax.set_xlabel("f = ω/2π [MHz]")
    ax.set_ylabel("D(ω) [s/rad]")
    ax.set_title(name)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(state_dir, "vdos.png"), dpi=110)
    plt.close(fig)


def static_plot(state_dir, name):
    """Degradation curves: relaxed (±ξ) and affine moduli against ξ, per strain mode."""
    paths = sorted(glob.glob(os.path.join(state_dir, "static_*.csv")))
    if not paths:
        return
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for path in paths:
        mode = probe_of(path, ".csv")[len("static_"):]
        t = read_table(path)
        line = ax.plot(t["xi"], [m / 1e9 for m in t["modulus"]], "o-", ms=3, lw=0.8, label=f"{mode} relaxed")
        ax.plot(t["xi"], [m / 1e9 for m in t["affine_modulus"]], "--", lw=0.8, color=line[0].get_color(),
                label=f"{mode} affine")
    ax.set_xscale("log")
    ax.set_xlabel("ξ [-]")
    ax.set_ylabel("M_z, G [GPa]")
    ax.set_title(name)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(state_dir, "static.png"), dpi=110)
    plt.close(fig)


def main(out):
    states = []
    for d in sorted(glob.glob(os.path.join(out, "*", "summary.csv"))):
        state_dir = os.path.dirname(d)
        if state_dir.endswith(".partial"):
            continue
        s = read_table(d)
        states.append((state_dir, s))
        name = os.path.basename(state_dir)
        spectrum_plots(state_dir, name)
        overlay(state_dir, name, "_travel.csv", "distance", "velocity", "distance from the source [mm]",
                "v = L/t_a [m/s]", "travel.png", xscale=1e3, robust=True)
        overlay(state_dir, name, "_dispersion.csv", "k", "phase_velocity", "k [1/mm]", "ω/k [m/s]",
                "dispersion.png", xscale=1e-3, rows=lambda t: branch_fits(t, s["rv_height"][0]))
        vdos_plot(state_dir, name)
        static_plot(state_dir, name)
    if not states:
        return
    # Dispersion normalised by v⁰, one curve per state and probe (colour: load branch).
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    drawn = False
    for state_dir, s in states:
        dbar = s["mean_diameter"][0]
        for path in sorted(glob.glob(os.path.join(state_dir, "*_dispersion.csv"))):
            probe = probe_of(path, "_dispersion.csv")
            v0 = s.get(probe + "_v0", [float("nan")])[0]
            if not v0 > 0:
                continue
            t = read_table(path)
            keep = branch_fits(t, s["rv_height"][0])
            wave = "S" if s.get(probe + "_shear", [0])[0] > 0.5 else "P"
            ax.plot([t["k"][i] * dbar for i in keep], [t["phase_velocity"][i] / v0 for i in keep], ".-",
                    ms=3, lw=0.8, label=f"{wave} {probe}: {state_label(s)}")
            drawn = True
    if drawn:
        ax.set_xlabel("k d̄ [-]")
        ax.set_ylabel("v(k) / v⁰ [-]")
        ax.legend(fontsize=6)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "dispersion_normalised.png"), dpi=110)
    plt.close(fig)
    # v_p, v_s against p' from static, time-domain and frequency-domain probes.
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    series = {}

    def add(label, p, v, style):
        if v is not None and v > 0 and not math.isnan(v):
            series.setdefault(label, (style, []))[1].append((p, v))

    for _, s in states:
        p = s["p"][0] / 1e6
        add("v_p static", p, s.get("axial_zz_velocity", [None])[0], "o-")
        add("v_s static (xz)", p, s.get("shear_xz_velocity", [None])[0], "s-")
        probes = sorted({k[: -len("_v0")] for k in s if k.endswith("_v0")})
        for probe in probes:
            wave = "S" if s[probe + "_shear"][0] > 0.5 else "P"
            add(f"v⁰ {wave} {probe} (frequency domain)", p, s[probe + "_v0"][0], "^--")
            add(f"v {wave} {probe} (time domain, far receiver)", p, s[probe + "_v_far"][0], "v:")
    for label, (style, pts) in sorted(series.items()):
        pts.sort()
        ax.plot([a for a, _ in pts], [b for _, b in pts], style, ms=4, lw=0.8, label=label)
    ax.set_xlabel("p' [MPa]")
    ax.set_ylabel("v [m/s]")
    ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "velocities_vs_p.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main(sys.argv[1])
