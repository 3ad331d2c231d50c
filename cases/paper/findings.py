#!/usr/bin/python3
"""docs/paper_reproduction.md from the outputs of cases/paper/reproduce.py (issue 18 §2, §3).

Each finding of SCIENCE §7 gets the paper's number, ours at 5,000 and at 1,000 spheres and a
verdict by the issue's rules: "Reproduced" (the same trend, and the paper's value inside our
spread over seeds or within 20 %), "Not reproduced" (numbers and a reason) or "Not run" (the
outputs are missing; no number is ever filled in). Figures go to docs/paper_figures/, named
after the paper's figure numbers. Reads only files; runs nothing.

Usage: findings.py [--out out/paper] [--record FILE] [--doc docs/paper_reproduction.md]
"""
import argparse
import csv
import math
import os
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
SIZES = (5000, 1000)
TOLERANCE = 0.2       # the "within 20 %"
CONVERGED = 0.02      # "3× the particles": |v(L_far) − v⁰|/v⁰ < 2 %
PAPER_DIP = 2.5e-3    # the time-domain v(L) dip, 2.5 mm from the source (SCIENCE §7) [m]
PAPER_DISPERSION = {"P": (0.065, 0.045), "S": (0.20, 0.13)}  # max(1 − v/v⁰), first loading


def read_table(path: Path):
    """A granwave CSV (header 'name [unit]'): list of dicts by bare name, floats; None if absent."""
    if not path.is_file():
        return None
    with path.open() as f:
        rows = list(csv.reader(f))
    if not rows:
        return None
    names = [h.split(" [")[0].strip() for h in rows[0]]
    out = []
    for r in rows[1:]:
        d = {}
        for n, v in zip(names, r):
            try:
                d[n] = float(v)
            except ValueError:
                d[n] = v
        out.append(d)
    return out


def finite(x):
    return x is not None and isinstance(x, float) and math.isfinite(x)


def pct(x, digits=1):
    return f"{100 * x:.{digits}f} %" if finite(x) else "–"


def num(x, fmt="{:.4g}"):
    return fmt.format(x) if finite(x) else "–"


class Outputs:
    def __init__(self, out: Path):
        self.out = out

    def state_dirs(self, n):
        d = self.out / f"n{n}" / "states"
        if not d.is_dir():
            return []
        return sorted(p for p in d.iterdir() if (p / "summary.csv").is_file())

    def state_summary(self, n):
        rows = []
        for d in self.state_dirs(n):
            t = read_table(d / "summary.csv")
            if t:
                row = dict(t[0])
                row["stem"] = d.name
                row["dir"] = d / d.name
                rows.append(row)
        rows.sort(key=lambda r: (r.get("branch", 0), order_on_branch(r)))
        return rows

    def column(self, n, pol, sig, copies):
        # One unit per column length and polarisation (reproduce.py): its signals are the
        # probes <pol>_<signal>_<copies> of out/n<N>/column/<pol>_<copies>/.
        # Folders <pol>_<copies>_<k>signals: the one with the most signals that has this one.
        name = f"{pol.lower()}_{sig}_{copies}"
        root = self.out / f"n{n}" / "column"
        found = []
        for d in (root.glob(f"{pol.lower()}_{copies}_*signals") if root.is_dir() else []):
            t = read_table(d / "summary.csv")
            if t and f"{name}_v0" in t[0]:
                found.append((int(d.name.split("_")[-1][:-len("signals")]), d, t))
        if not found:
            return None
        _, d, t = max(found, key=lambda x: x[0])
        summary = dict(t[0])
        # A plan with `frequency_domain` runs the two domains as <name> (time) and <name>_fd.
        fd = f"{name}_fd" if f"{name}_fd_v0" in summary else name
        summary[f"{name}_v0"] = summary.get(f"{fd}_v0")
        stem = next((p for p in sorted(d.iterdir()) if p.is_dir()), None)
        return {"summary": summary, "name": name,
                "travel": read_table(stem / f"{name}_travel.csv") if stem else None,
                "dispersion": read_table(stem / f"{fd}_dispersion.csv") if stem else None}

    def length(self, n, copies, stem, pol):
        d = self.out / f"n{n}" / f"length{copies}" / f"{stem}_{pol}"
        t = read_table(d / "summary.csv")
        return t[0] if t else None


def order_on_branch(r):
    # Along the path: loading branches (1, 3) in increasing e_a, unloading (2, 4) decreasing.
    e = r.get("axial_strain", 0.0)
    return e if int(r.get("branch", 1)) % 2 == 1 else -e


def acoustic_branch(disp):
    if not disp:
        return [], []
    pts = [r for r in disp if int(r.get("branch", 0)) == 0]
    pts.sort(key=lambda r: r["k"])
    return [r["k"] for r in pts], [r["phase_velocity"] for r in pts]


# The k range of max(1 − v(k)/v⁰): the paper's, k/2π < 2.0 mm⁻¹ (P) and < 3.0 mm⁻¹ (S), where
# it finds the normalised curves to collapse (beyond, the P curve rises again; reference §5).
# Beyond it our branch follower may hop between crowded lines (4 transits: a 4 % rise of the P
# curve, an S curve rising to 1.5 v⁰), so the maximum over the whole branch is not a property
# of the packing.
DISPERSION_K_MAX = {"P": 2 * math.pi * 2.0e3, "S": 2 * math.pi * 3.0e3}  # [1/m]


def median3(a, b, c):
    return sorted((a, b, c))[1]


def running_median3(v):
    """Tukey's running median of 3, with his end-point rule y₀ = median(x₀, y₁, 3y₁ − 2y₂): a
    single outlying point is replaced, a straight or smoothly curved run is left as it is."""
    if len(v) < 3:
        return list(v)
    med = median3
    y = [v[0]] + [med(v[i - 1], v[i], v[i + 1]) for i in range(1, len(v) - 1)] + [v[-1]]
    y[0] = med(v[0], y[1], 3 * y[1] - 2 * y[2])
    y[-1] = med(v[-1], y[-2], 3 * y[-2] - 2 * y[-3])
    return y


def max_dispersion(disp, v0, k_max=math.inf):
    """max(1 − v(k)/v⁰) over the acoustic branch below k_max (None without a branch), of the
    branch's running median of 3: where the acoustic branch meets an optical line, one k of the
    branch follower can sit on the line (seen at 0.11 %, 4 transits, on the RV of an earlier
    sitting: 1,341.5 m/s at k/2π = 1,640 m⁻¹ between 1,368 and 1,367 m/s), and a single such
    point is not the packing's dispersion."""
    k, v = acoustic_branch(disp)
    v = [x for kk, x in zip(k, v) if kk < k_max]
    if not v or not finite(v0):
        return None
    return max(1.0 - x / v0 for x in running_median3(v))


def verdict_value(paper, ours, spread=None):
    """Reproduced when the paper's value is inside our spread or within 20 % of ours."""
    if not finite(ours):
        return "Not run"
    lo, hi = (spread if spread else (ours, ours))
    if lo <= paper <= hi or abs(ours - paper) <= TOLERANCE * abs(paper):
        return "Reproduced"
    return "Not reproduced"


# ---- findings --------------------------------------------------------------------------------

def finding_frequency_independence(o: Outputs, n):
    """v⁰ over column lengths (impulse) and over signals (11 × and 22 ×): largest deviation."""
    devs, have = {}, False
    for pol in ("P", "S"):
        ref = o.column(n, pol, "impulse", 11)
        if not ref or not finite(ref["summary"].get(f"{ref['name']}_v0")):
            continue
        v_ref = ref["summary"][f"{ref['name']}_v0"]
        worst_len, worst_sig, have_len, have_sig = 0.0, 0.0, False, False
        for c in (22, 33, 44):
            r = o.column(n, pol, "impulse", c)
            if r and finite(r["summary"].get(f"{r['name']}_v0")):
                worst_len = max(worst_len, abs(r["summary"][f"{r['name']}_v0"] / v_ref - 1))
                have = have_len = True
        for c in (11, 22):
            for sig in SIGNAL_NAMES:
                r = o.column(n, pol, sig, c)
                if r and finite(r["summary"].get(f"{r['name']}_v0")):
                    base = o.column(n, pol, "impulse", c)
                    if base and finite(base["summary"].get(f"{base['name']}_v0")):
                        worst_sig = max(worst_sig, abs(r["summary"][f"{r['name']}_v0"] /
                                                       base["summary"][f"{base['name']}_v0"] - 1))
                        have = have_sig = True
        devs[pol] = (worst_len if have_len else None, worst_sig if have_sig else None)
    if not have:
        return None
    return devs


SIGNAL_NAMES = ["impulse"] + [f"{s}_{f}kHz" for s in ("cosine", "sine") for f in (750, 380, 250, 190)]


def travel_profile(r):
    if not r or not r["travel"]:
        return [], []
    pts = sorted(r["travel"], key=lambda x: x["distance"])
    return [p["distance"] for p in pts], [p["velocity"] for p in pts]


def finding_dip(o: Outputs, n):
    """Position of the v(L) minimum (longest column, 0.38 MHz cosine: an impulse's peak-to-peak
    speed is that of its slow high-k content and rises all along the column), flattest signal,
    near-source sign. The receivers of the last RV are left out: the held far layer reflects."""
    res = {}
    for pol in ("P", "S"):
        longest = None
        for c in (44, 33, 22, 11):
            r = o.column(n, pol, "cosine_380kHz", c)
            if r and r["travel"]:
                longest = (c, r)
                break
        if not longest:
            continue
        x, v = travel_profile(longest[1])
        rv_len = longest[1]["summary"].get("rv_height")
        x_end = (longest[0] - 1) * rv_len if finite(rv_len) else math.inf
        finite_pts = [(a, b) for a, b in zip(x, v) if finite(b) and a <= x_end]
        if not finite_pts:
            continue
        dip = min(finite_pts, key=lambda p: p[1])[0]
        flat = {}
        near = {}
        for sig in SIGNAL_NAMES:
            r = o.column(n, pol, sig, 22) or o.column(n, pol, sig, 11)
            xs, vs = travel_profile(r)
            vs = [b for b in vs if finite(b)]
            if len(vs) >= 3:
                mean = sum(vs) / len(vs)
                flat[sig] = math.sqrt(sum((b - mean) ** 2 for b in vs) / len(vs)) / mean
                near[sig] = vs[0] / vs[-1] - 1.0
        res[pol] = {"copies": longest[0], "dip": dip, "flatness": flat, "near": near}
    return res or None


# A jump of the time-domain speed: a receiver's speed off the median of the three before it by
# more than this (peak picking scatters by a few per cent along a column).
JUMP = 0.10
# The picked arrival is the reflection when the travel times match its front's to this (the
# front runs at v⁰, the reflected peak a little slower).
REFLECTION_MATCH = 0.05


def far_end_check(o: Outputs, n):
    """Where the impulse's v(L) jumps in the far half of its longest column, and how well the
    travel times from there on match the pulse reflected by the held far layer, its front
    arriving at (2L − x)/v⁰ (L = N_RV × RV height from the source): the median of
    |t/((2L − x)/v⁰) − 1| over those receivers."""
    res = {}
    for pol in ("P", "S"):
        for c in (44, 33, 22, 11):
            r = o.column(n, pol, "impulse", c)
            if r and r["travel"]:
                break
        else:
            continue
        h, v0 = r["summary"].get("rv_height"), r["summary"].get(f"{r['name']}_v0")
        if not (finite(h) and finite(v0)):
            continue
        pts = sorted((q["distance"], q["travel_time"], q["velocity"]) for q in r["travel"]
                     if finite(q.get("velocity")) and finite(q.get("travel_time")))
        length = c * h
        # The near half has its own peak-picking artefacts (finding 2's near-source speeds).
        k0 = next((k for k, q in enumerate(pts) if q[0] > 0.5 * length), len(pts))
        jump = next((k for k in range(max(k0, 3), len(pts)) if
                     abs(pts[k][2] / median3(*(q[2] for q in pts[k - 3:k])) - 1) > JUMP), None)
        match = None
        if jump is not None:
            rel = sorted(abs(t / ((2 * length - x) / v0) - 1) for x, t, _ in pts[jump:])
            match = rel[len(rel) // 2]
        res[pol] = {"copies": c, "rv": h, "length": length,
                    "jump": pts[jump][0] if jump is not None else None, "match": match,
                    "receivers": len(pts) - jump if jump is not None else 0}
    return res or None


def far_end_text(o: Outputs):
    parts = []
    for n in SIZES:
        for pol, f in (far_end_check(o, n) or {}).items():
            if f["jump"] is None:
                parts.append(f"{n:,} spheres, {pol}, {f['copies']}×RV: no jump > {JUMP:.0%} in "
                             f"the far half")
                continue
            parts.append(
                f"{n:,} spheres, {pol}, {f['copies']}×RV: v(L) jumps at {f['jump'] * 1e3:.2f} mm "
                f"({(f['length'] - f['jump']) / f['rv']:.1f} RVs before the far end), and the "
                f"travel times of the {f['receivers']} receivers from there on match the reflected "
                f"front's (2L − x)/v⁰ to a median {pct(f['match'])}: " +
                ("the picked arrival is the reflection" if f["match"] <= REFLECTION_MATCH else
                 "the jump is not the reflection"))
    return "; ".join(parts)


def finding_static_below_dynamic(rows):
    ratios = {"P": [], "S": []}
    for r in rows:
        for pol, st, dy in (("P", "axial_zz_velocity", "p_impulse_11_v0"),
                            ("S", "shear_xz_velocity", "s_impulse_11_v0")):
            if finite(r.get(st)) and finite(r.get(dy)):
                ratios[pol].append(r[st] / r[dy])
    return ratios if ratios["P"] or ratios["S"] else None


def finding_dispersion(rows):
    """max(1 − v/v⁰) at the first and last state of first loading, and per-branch spreads."""
    res = {}
    for pol, probe in (("P", "p_impulse_11"), ("S", "s_impulse_11")):
        per_state = []
        for r in rows:
            disp = read_table(r["dir"] / f"{probe}_dispersion.csv")
            d = max_dispersion(disp, r.get(f"{probe}_v0"), DISPERSION_K_MAX[pol])
            if d is not None:
                per_state.append((int(r["branch"]), r["axial_strain"], d))
        if not per_state:
            continue
        first = [p for p in per_state if p[0] == 1]
        first.sort(key=lambda p: p[1])
        spread = {}
        for b in (1, 2, 3, 4):
            vals = [p[2] for p in per_state if p[0] == b]
            if len(vals) >= 2:
                spread[b] = max(vals) - min(vals)
        res[pol] = {"first": first[0] if first else None,
                    "last": first[-1] if len(first) >= 2 else None,
                    "spread": spread, "states": per_state}
    return res or None


def finding_three_times(o: Outputs, n):
    """Shortest column whose far velocity is within 2 % of v⁰, per domain; v⁰ of the longest."""
    res = {}
    for pol in ("P", "S"):
        cols = {}
        for c in (11, 22, 33, 44):
            imp = o.column(n, pol, "impulse", c)
            cos = o.column(n, pol, "cosine_380kHz", c)
            cols[c] = (imp["summary"].get(f"{imp['name']}_v0") if imp else None,
                       cos["summary"].get(f"{cos['name']}_v_far") if cos else None)
        measured = [c for c in cols if finite(cols[c][0])]
        if len(measured) < 2:  # one length: nothing to converge against
            continue
        ref = cols[max(measured)][0]
        l_freq = next((c for c in sorted(cols) if finite(cols[c][0]) and
                       abs(cols[c][0] - ref) / ref < CONVERGED), None)
        l_time = next((c for c in sorted(cols) if finite(cols[c][1]) and
                       abs(cols[c][1] - ref) / ref < CONVERGED), None)
        res[pol] = {"ref": ref, "ref_copies": max(measured), "freq": l_freq, "time": l_time,
                    "cols": cols}
    return res or None


def run_length_sensitivity(o: Outputs, n):
    """'P a % (4 transits: b %), S …' at the state with an 8-transit reference, or None."""
    ref_root = o.out / f"n{n}" / "reference_8transits"
    if not ref_root.is_dir():
        return None
    parts = []
    for d in sorted(p for p in ref_root.iterdir() if (p / "summary.csv").is_file()):
        cur_t = read_table(o.out / f"n{n}" / "states" / d.name / "summary.csv")
        if not cur_t:
            continue
        ref, cur = read_table(d / "summary.csv")[0], cur_t[0]
        for pol, probe in (("P", "p_impulse_11"), ("S", "s_impulse_11")):
            a = max_dispersion(read_table(d / d.name / f"{probe}_dispersion.csv"),
                               ref.get(f"{probe}_v0"), DISPERSION_K_MAX[pol])
            b = max_dispersion(read_table(o.out / f"n{n}" / "states" / d.name / d.name /
                                          f"{probe}_dispersion.csv"), cur.get(f"{probe}_v0"),
                               DISPERSION_K_MAX[pol])
            if a is not None and b is not None:
                parts.append(f"{pol} {pct(a)} (4 transits: {pct(b)})")
    return ", ".join(parts) or None


def run_length_check(o: Outputs):
    """v⁰ and max(1 − v/v⁰) of the same state's 11 × RV impulses at 8 transits (granwave's
    default, out/n1000/reference_8transits/) and at the plans' 4."""
    lines = []
    for n in SIZES:
        ref_root = o.out / f"n{n}" / "reference_8transits"
        if not ref_root.is_dir():
            continue
        for d in sorted(p for p in ref_root.iterdir() if (p / "summary.csv").is_file()):
            ref = read_table(d / "summary.csv")[0]
            cur_t = read_table(o.out / f"n{n}" / "states" / d.name / "summary.csv")
            if not cur_t:
                continue
            cur = cur_t[0]
            for probe in ("p_impulse_11", "s_impulse_11"):
                a, b = ref.get(f"{probe}_v0"), cur.get(f"{probe}_v0")
                if not (finite(a) and finite(b)):
                    continue
                km = DISPERSION_K_MAX[probe[0].upper()]
                da = max_dispersion(read_table(d / d.name / f"{probe}_dispersion.csv"), a, km)
                db = max_dispersion(read_table(o.out / f"n{n}" / "states" / d.name / d.name /
                                               f"{probe}_dispersion.csv"), b, km)
                lines.append(f"| {n:,} | {d.name} | {probe} | {a:.1f} | {b:.1f} | {b / a - 1:+.2%} | "
                             f"{pct(da)} | {pct(db)} |")
    if not lines:
        return "Not run: no 8-transit reference (out/paper/n<N>/reference_8transits/)."
    return "\n".join(
        ["The plans run S(k, ω) for 4 transits L/v; the same state's run at granwave's default 8 "
         "(same base relaxation, same column) is the reference:", "",
         "| RV | state | probe | v⁰, 8 transits [m/s] | v⁰, 4 transits [m/s] | change | "
         "max(1 − v/v⁰), 8 (finding 4's k range) | max(1 − v/v⁰), 4 |", "|---|---|---|---|---|---|---|---|"] + lines)


# ---- the calibration gap ---------------------------------------------------------------------

def read_record(path: Path):
    if not path.is_file():
        return None
    rows = []
    for line in path.read_text().splitlines():
        s = line.split()
        if not s or s[0].startswith("#"):
            continue
        e, p, q, n = (float(x) for x in s[:4])
        rows.append((e, p * 1e6, q * 1e6, n))
    return rows


def fabric_anisotropy(h5file: Path):
    """F_zz − (F_xx + F_yy)/2 of F = ⟨n ⊗ n⟩ over touching contacts (None without h5py)."""
    try:
        import h5py
        import numpy as np
    except ImportError:
        return None
    if not h5file.is_file():
        return None
    with h5py.File(h5file, "r") as f:
        nrm = f["contacts/normal"][()]
    touching = np.any(nrm != 0.0, axis=1)
    nn = nrm[touching]
    if len(nn) == 0:
        return None
    F = nn.T @ nn / len(nn)
    return float(F[2, 2] - 0.5 * (F[0, 0] + F[1, 1]))


def gap_cell(o: Outputs, cell, record):
    d = o.out / "gap" / cell
    rv = read_table(d / "rv" / "timeseries.csv")
    path = read_table(d / "path" / "timeseries.csv")
    res = {"cell": cell}
    if rv:
        last = rv[-1]
        res["n0"], res["Z"] = last.get("porosity"), last.get("coordination_no_rattlers")
        res["fabric"] = fabric_anisotropy(d / "rv" / "rv.h5")
    if path and record:
        rows = [r for r in path if r.get("branch") and r.get("branch") >= 1]
        rows = rows[-len(record):] if len(rows) >= len(record) else rows
        if len(rows) == len(record):
            ep = [((r["p"] - rec[1]) / rec[1]) ** 2 for r, rec in zip(rows, record)]
            eq = [((r["q_signed"] - rec[2]) / rec[2]) ** 2 for r, rec in zip(rows, record)]
            res["rms_p"] = math.sqrt(sum(ep) / len(ep))
            res["rms_q"] = math.sqrt(sum(eq) / len(eq))
            k = max(range(27), key=lambda i: record[i][0])  # end of first loading (1.69 %)
            res["K0"] = rows[k].get("K0")
            p, q = record[k][1], record[k][2]
            res["K0_record"] = (p - q / 3) / (p + 2 * q / 3)
    return res


def path_against_record(timeseries: Path, record):
    """RMS relative error of p', q over the record points, interpolated along each branch."""
    rows = read_table(timeseries)
    if not rows:
        return {}
    res = {"n0": rows[0].get("porosity")}
    branch_of, b = [], 1
    for i, rec in enumerate(record):  # branch of each record point: a reversal starts the next
        if i >= 2 and (rec[0] - record[i - 1][0]) * (record[i - 1][0] - record[i - 2][0]) < 0:
            b += 1
        branch_of.append(b)
    ep, eq, k0 = [], [], None
    for (e, p, q, _), b in zip(record, branch_of):
        pts = sorted((r["axial_strain"], r["p"], r["q_signed"], r["K0"]) for r in rows
                     if int(r.get("branch", 0)) == b)
        for lo, hi in zip(pts, pts[1:]):
            if lo[0] <= e <= hi[0] and hi[0] > lo[0]:
                t = (e - lo[0]) / (hi[0] - lo[0])
                sp, sq = lo[1] + t * (hi[1] - lo[1]), lo[2] + t * (hi[2] - lo[2])
                ep.append(((sp - p) / p) ** 2)
                eq.append(((sq - q) / q) ** 2)
                if b == 1:
                    k0 = lo[3] + t * (hi[3] - lo[3])
                break
    if ep:
        res["rms_p"] = math.sqrt(sum(ep) / len(ep))
        res["rms_q"] = math.sqrt(sum(eq) / len(eq))
    res["K0"] = k0  # at the last record point of first loading that the path spans
    first = [r for r, b in zip(record, branch_of) if b == 1]
    if first:
        p, q = first[-1][1], first[-1][2]
        res["K0_record"] = (p - q / 3) / (p + 2 * q / 3)
    return res


def gap_verdicts(cells):
    """Effect of each factor (mean over the six cells at each level) against the seed spread."""
    lines = []
    for metric in ("rms_p", "rms_q", "K0"):
        groups = {}
        for c in cells:
            if finite(c.get(metric)):
                n, ps, seed = c["cell"].split("_")
                groups.setdefault((n, ps), []).append(c[metric])
        spreads = [max(v) - min(v) for v in groups.values() if len(v) >= 2]
        if not spreads:
            continue
        spread = max(spreads)
        for factor, levels in (("RV size", ("n1000", "n5000")), ("parameter set", ("published", "ours"))):
            means = []
            for lev in levels:
                vals = [v for (n, ps), vs in groups.items() for v in vs if lev in (n, ps)]
                means.append(sum(vals) / len(vals) if vals else None)
            if None in means:
                lines.append(f"| {metric} | {factor} | – | {num(spread, '{:.3g}')} | Not run (a level has no cell) |")
                continue
            effect = means[1] - means[0]
            verdict = "explains" if abs(effect) > spread else "does not explain"
            run = sum(len(v) for v in groups.values())
            if run < 12:  # an unbalanced design mixes the factors: the means are not comparable
                verdict += f" (provisional: {run} of 12 cells run)"
            lines.append(f"| {metric} | {factor} ({levels[1]} − {levels[0]}) | {effect:+.3g} | "
                         f"{spread:.3g} | {verdict} |")
    return lines


# ---- figures ---------------------------------------------------------------------------------

def figures(o: Outputs, figdir: Path, rows_by_size, record=None):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return {}
    figdir.mkdir(parents=True, exist_ok=True)
    made = {}

    def legend(ax):
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=6)

    def save(fig, name):
        tmp = figdir / (name + f".{os.getpid()}.tmp.png")
        fig.savefig(tmp, dpi=110)
        plt.close(fig)
        os.replace(tmp, figdir / (name + ".png"))
        made[name] = f"paper_figures/{name}.png"

    # Fig. 2: the cyclic path against the record, the probe states marked.
    for n in SIZES:
        ts = read_table(o.out / f"path{n}" / "timeseries.csv")
        if not ts or record is None:
            continue
        fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
        for ax, key, col, lab in ((axes[0], "p", 1, "p' [MPa]"), (axes[1], "q_signed", 2, "q [MPa]")):
            ax.plot([100 * r[0] for r in record], [r[col] / 1e6 for r in record], "k.-", lw=0.8,
                    label="record")
            ax.plot([100 * r["axial_strain"] for r in ts], [r[key] / 1e6 for r in ts], "-",
                    label=f"DEM, {n:,} spheres")
            ax.set_xlabel("e_a [%]")
            ax.set_ylabel(lab)
            legend(ax)
        save(fig, f"fig02_path_n{n}")
    for n, rows in rows_by_size.items():
        if not rows:
            continue
        # Fig. 5, 6: normalised degradation per branch.
        fig, axes = plt.subplots(2, 4, figsize=(14, 6), sharex=True, sharey=True)
        drawn = False
        for row_i, mode in enumerate(("axial_zz", "shear_xz")):
            for r in rows:
                t = read_table(r["dir"] / f"static_{mode}.csv")
                m_e = r.get(f"{mode}_modulus")
                if not t or not finite(m_e):
                    continue
                b = int(r["branch"])
                ax = axes[row_i][b - 1]
                ax.semilogx([x["xi"] for x in t], [x["modulus"] / m_e for x in t],
                            label=f"{100 * r['axial_strain']:.2f} %")
                ax.set_title(f"{'M_z' if mode == 'axial_zz' else 'G_xz'}, branch {b}")
                drawn = True
        for row_i, lab in enumerate(("M_z", "G_xz")):
            for b in range(4):
                axes[row_i][b].set_title(f"{lab}, branch {b + 1}", fontsize=9)
        for ax in axes.flat:
            legend(ax)
        for ax in axes[1]:
            ax.set_xlabel("ξ [-]")
        axes[0][0].set_ylabel("M/M^e [-]")
        axes[1][0].set_ylabel("G/G^e [-]")
        fig.tight_layout()
        if drawn:
            save(fig, f"fig05_06_degradation_n{n}")
        else:
            plt.close(fig)
        # Fig. 16: normalised dispersion v(k)/v⁰ against k d̄ per branch.
        fig, axes = plt.subplots(2, 4, figsize=(14, 6), sharex=True, sharey="row")
        drawn = False
        for row_i, probe in enumerate(("p_impulse_11", "s_impulse_11")):
            for r in rows:
                k, v = acoustic_branch(read_table(r["dir"] / f"{probe}_dispersion.csv"))
                v0 = r.get(f"{probe}_v0")
                if not k or not finite(v0):
                    continue
                b = int(r["branch"])
                # k d̄ ≤ 1.5: beyond, the followed branch hops between crowded lines (a P curve
                # rising to 1.3 v⁰, S curves to 1.5 or 0.4 v⁰), no property of the packing.
                pts = [(x * r["mean_diameter"], y / v0) for x, y in zip(k, v)
                       if x * r["mean_diameter"] <= 1.5]
                axes[row_i][b - 1].plot([p[0] for p in pts], [p[1] for p in pts],
                                        label=f"{100 * r['axial_strain']:.2f} %")
                axes[row_i][b - 1].axvline(DISPERSION_K_MAX[probe[0].upper()] * r["mean_diameter"],
                                           color="grey", ls=":", lw=0.6)
                axes[row_i][b - 1].set_title(f"{probe[0].upper()}, branch {b}")
                drawn = True
        for row_i, lab in enumerate(("P", "S")):
            for b in range(4):
                axes[row_i][b].set_title(f"{lab}, branch {b + 1}", fontsize=9)
        for ax in axes.flat:
            legend(ax)
        for ax in axes[1]:
            ax.set_xlabel("k d̄ [-]")
        axes[0][0].set_ylabel("v_p(k)/v_p⁰")
        axes[1][0].set_ylabel("v_s(k)/v_s⁰")
        fig.tight_layout()
        if drawn:
            save(fig, f"fig16_dispersion_normalised_n{n}")
        else:
            plt.close(fig)
        # Fig. 17: static against dynamic velocities along the path.
        fig, ax = plt.subplots(figsize=(7, 4.5))
        drawn = False
        for key, lab in (("axial_zz_velocity", "P static"), ("p_impulse_11_v0", "P v⁰ (11×RV)"),
                         ("shear_xz_velocity", "S static"), ("s_impulse_11_v0", "S v⁰ (11×RV)")):
            pts = [(r["p"], r[key]) for r in rows if finite(r.get(key))]
            if pts:
                ax.plot([p[0] / 1e6 for p in pts], [p[1] for p in pts], "o", label=lab)  # states, not a path
                drawn = True
        ax.set_xlabel("p' [MPa]")
        ax.set_ylabel("v [m/s]")
        legend(ax)
        if drawn:
            save(fig, f"fig17_static_vs_dynamic_n{n}")
        else:
            plt.close(fig)
        # Fig. 18: vDOS along the path.
        fig, ax = plt.subplots(figsize=(7, 4.5))
        drawn = False
        f_max = 0.0
        for r in rows:
            t = read_table(r["dir"] / "p_impulse_11_vdos.csv")
            if t:
                f = [x["omega"] / (2e6 * math.pi) for x in t]
                D = [x["D"] for x in t]
                ax.plot(f, D, label=f"b{int(r['branch'])} {100 * r['axial_strain']:.2f} %", lw=0.8)
                # Show the band that holds 98 % of D (the impulse spectrum's tail is flat zero
                # up to the sampling's Nyquist frequency).
                total, acc = sum(D), 0.0
                for fi, di in zip(f, D):
                    acc += di
                    if acc >= 0.98 * total:
                        f_max = max(f_max, fi)
                        break
                drawn = True
        if f_max > 0.0:
            ax.set_xlim(0.0, 1.1 * f_max)
        ax.set_title("P impulse, 11×RV", fontsize=9)
        ax.set_xlabel("f [MHz]")
        ax.set_ylabel("D(ω) [s/rad]")
        legend(ax)
        if drawn:
            save(fig, f"fig18_vdos_n{n}")
        else:
            plt.close(fig)
    for n in SIZES:
        # Fig. 8 (lengths) and Fig. 11 (signals): time-domain v(L).
        for figname, series in (("fig08_vL_lengths", [("impulse", c) for c in (11, 22, 33, 44)] +
                                 [("cosine_380kHz", c) for c in (11, 22, 33, 44)]),
                                ("fig11_vL_signals", [(s, 22) for s in SIGNAL_NAMES])):
            fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
            drawn = False
            for ax, pol in zip(axes, ("P", "S")):
                shown = []
                for sig, c in series:
                    r = o.column(n, pol, sig, c)
                    x, v = travel_profile(r)
                    # Without the last RV's receivers (the held far layer reflects; finding 2).
                    rv_len = r["summary"].get("rv_height") if r else None
                    x_end = (c - 1) * rv_len if finite(rv_len) else math.inf
                    pts = [(a, b) for a, b in zip(x, v) if a <= x_end and finite(b)]
                    if pts:
                        ax.plot([a * 1e3 for a, _ in pts], [b for _, b in pts],
                                label=f"{sig} {c}×RV", lw=0.9)
                        shown += [b for _, b in pts]
                        drawn = True
                if len(shown) > 20:
                    # A few peak-picking outliers near the source must not squash the profiles.
                    shown.sort()
                    lo, hi = shown[len(shown) // 50], shown[-1]
                    ax.set_ylim(lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo))
                if not ax.lines:
                    ax.text(0.5, 0.5, f"{pol}: not run", transform=ax.transAxes, ha="center")
                ax.axvline(PAPER_DIP * 1e3, color="grey", ls=":", lw=0.8)
                ax.set_xlabel("L [mm]")
                ax.set_ylabel(f"v_{pol.lower()} [m/s]")
                legend(ax)
            if drawn:
                save(fig, f"{figname}_n{n}")
            else:
                plt.close(fig)
        # Fig. 10 (lengths) and Fig. 14 (signals): frequency-domain dispersion.
        for figname, series in (("fig10_dispersion_lengths", [("impulse", c) for c in (11, 22, 33, 44)]),
                                ("fig14_dispersion_signals",
                                 [(s, c) for c in (11, 22) for s in SIGNAL_NAMES])):
            fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
            drawn = False
            for ax, pol in zip(axes, ("P", "S")):
                for sig, c in series:
                    r = o.column(n, pol, sig, c)
                    k, v = acoustic_branch(r["dispersion"] if r else None)
                    if k:
                        ax.plot(k, v, label=f"{sig} {c}×RV", lw=0.9)
                        drawn = True
                if not ax.lines:
                    ax.text(0.5, 0.5, f"{pol}: not run", transform=ax.transAxes, ha="center")
                else:  # finding 4's k range (the paper's k/2π < 2.0 / 3.0 mm⁻¹)
                    ax.axvline(DISPERSION_K_MAX[pol], color="grey", ls=":", lw=0.8)
                ax.set_xlabel("k [1/m]")
                ax.set_ylabel(f"ω/k ({pol}) [m/s]")
                legend(ax)
            if drawn:
                save(fig, f"{figname}_n{n}")
            else:
                plt.close(fig)
    return made


def sizing(out: Path):
    """The full and quick plans priced with the measured CPU per weight of each kind."""
    import importlib.util
    spec = importlib.util.spec_from_file_location("reproduce", REPO / "cases" / "paper" / "reproduce.py")
    rep = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(rep)
    import yaml
    rates = rep.read_costs(out / "costs.csv")
    lines = ["Sizing by measurement (CPU per weight of each kind from the finished units; a kind "
             "not yet measured uses the driver's prior, marked *prior*; weights: reproduce.py):", "",
             "| plan | kind | units | CPU estimate | rate [s per weight] |", "|---|---|---|---|---|"]
    for plan in ("plan_quick.yaml", "plan_full.yaml"):
        f = REPO / "cases" / "paper" / plan
        units = rep.build_units(f, yaml.safe_load(f.read_text()), "granwave",
                                REPO / "../shared/data/glass_beads_oedometer/obsdata.dat")[1]
        total = 0.0
        for kind in rep.PRIOR_RATE:
            us = [u for u in units if u.kind == kind]
            if not us:
                continue
            rate = rates.get(kind, rep.PRIOR_RATE[kind])
            cpu = sum(u.weight for u in us) * rate
            total += cpu
            lines.append(f"| {plan} | {kind} | {len(us)} | {rep.hours(cpu)} | {rate:.3g}"
                         f"{'' if kind in rates else ' *prior*'} |")
        lines.append(f"| {plan} | **all** | {len(units)} | **{rep.hours(total)}** | |")
    return "\n".join(lines)


# ---- the document ----------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="out/paper")
    ap.add_argument("--record", default="../shared/data/glass_beads_oedometer/obsdata.dat")
    ap.add_argument("--doc", default="docs/paper_reproduction.md")
    a = ap.parse_args()
    os.chdir(REPO)
    o = Outputs(Path(a.out))
    record = read_record(Path(a.record))
    rows = {n: o.state_summary(n) for n in SIZES}
    figs = figures(o, Path(a.doc).parent / "paper_figures", rows, record)
    fig = lambda name: f"![{name}]({figs[name]})" if name in figs else "(figure: not run)"

    L = []
    w = L.append
    w("# The paper's findings at its own scale (generated)")
    w("")
    w("Generated by `cases/paper/findings.py` from the outputs in `" + a.out + "` of "
      "`make paper` / `make paper-quick` (cases/paper/README.md). Do not edit: rerun "
      "`/usr/bin/python3 cases/paper/findings.py`. \"Not run\" marks a figure whose outputs do not "
      "exist yet; no number is filled in by hand. Verdict rules (issue 18): *Reproduced* = the "
      "same trend, and the paper's value inside our spread over seeds or within 20 %; "
      "*Not reproduced* gives the numbers and a reason. Qualitative findings use the 2 % criterion "
      "of the \"3×\" row (a quantity is independent of X when it moves by < 2 % over X).")
    w("")
    w("States probed: " + ", ".join(f"{n:,} spheres {len(rows[n])}" for n in SIZES) + ".")
    w("")
    w("| # | finding (SCIENCE §7) | paper | ours, 5,000 | ours, 1,000 | verdict 5,000 | verdict 1,000 | paper fig. |")
    w("|---|---|---|---|---|---|---|---|")

    # 1 frequency-domain independence
    cells, verdicts = [], []
    for n in SIZES:
        f = finding_frequency_independence(o, n)
        if not f:
            cells.append("not run")
            verdicts.append("Not run")
            continue
        txt = "; ".join(f"{pol}: v⁰ over lengths " + (f"±{pct(dl)}" if dl is not None else
                                                      "not run (one length)") +
                        ", over signals " + (f"±{pct(ds)}" if ds is not None else "not run")
                        for pol, (dl, ds) in f.items())
        cells.append(txt)
        vals = [x for v in f.values() for x in v if x is not None]
        worst = max(vals)
        partial = any(x is None for v in f.values() for x in v)
        verdicts.append(("Reproduced" if worst < CONVERGED else
                         f"Not reproduced (v⁰ moves by {pct(worst)} > 2 %)") +
                        (" (partly run: see numbers)" if partial else ""))
    w(f"| 1 | frequency-domain v⁰ independent of column length and signal | hardly depends (11×RV suffices) | "
      f"{cells[0]} | {cells[1]} | {verdicts[0]} | {verdicts[1]} | 9, 10, 12–14 |")

    # 2 the dip
    cells, verdicts = [], []
    for n in SIZES:
        f = finding_dip(o, n)
        if not f:
            cells.append("not run")
            verdicts.append("Not run")
            continue
        parts, ok, why = [], True, []
        for pol, d in f.items():
            flat = d["flatness"]
            flattest = min(flat, key=flat.get) if flat else None
            cos_over = [s for s in flat if s.startswith("cosine") and d["near"][s] > 0]
            sin_under = [s for s in flat if s.startswith("sine") and d["near"][s] < 0]
            parts.append(f"{pol}: dip at {d['dip'] * 1e3:.2f} mm ({d['copies']}×RV 0.38 MHz cosine), "
                         f"flattest {flattest or '–'} ({len(flat)} signals), cosines over near the "
                         f"source {len(cos_over)}/{sum(s.startswith('cosine') for s in flat)}, "
                         f"sines under {len(sin_under)}/{sum(s.startswith('sine') for s in flat)}")
            dip_ok = abs(d["dip"] - PAPER_DIP) <= TOLERANCE * PAPER_DIP
            ok = ok and dip_ok and flattest == "cosine_380kHz"
            if not dip_ok:
                why.append(f"{pol}: the minimum of the 0.38 MHz cosine's v(L) lies at "
                           f"{d['dip'] * 1e3:.2f} mm, not within 2.5 mm ± 20 %, on a profile flat "
                           f"to ±{pct(flat.get('cosine_380kHz'))} (rms) on {d['copies']}×RV: no "
                           f"pronounced dip")
            if flattest != "cosine_380kHz":
                why.append(f"{pol}: the flattest signal is {flattest}")
        cells.append("; ".join(parts))
        verdicts.append("Reproduced" if ok else "Not reproduced (" + "; ".join(why) + ")")
    w(f"| 2 | time-domain v(L) dips near 2.5 mm, then rises; depends on length and signal; cosines over-, "
      f"sines underestimate near the source; 0.38 MHz cosine flattest | dip ≈ 2.5 mm; cosine 0.38 MHz flattest | "
      f"{cells[0]} | {cells[1]} | {verdicts[0]} | {verdicts[1]} | 8, 11 |")

    # 3 static below dynamic
    cells, verdicts = [], []
    for n in SIZES:
        f = finding_static_below_dynamic(rows[n])
        if not f:
            cells.append("not run")
            verdicts.append("Not run")
            continue
        parts = [f"{pol}: v_static/v⁰ {min(r):.3f}–{max(r):.3f} over {len(r)} states"
                 for pol, r in f.items() if r]
        cells.append("; ".join(parts))
        below = all(x < 1 for r in f.values() for x in r)
        verdicts.append("Reproduced" if below else "Not reproduced (a static velocity at or above v⁰)")
    w(f"| 3 | static-probe velocities below the dynamic long-wavelength limit at every state | "
      f"systematically below (30 states) | {cells[0]} | {cells[1]} | {verdicts[0]} | {verdicts[1]} | 17 |")

    # 4 dispersion
    cells, verdicts = [], []
    for n in SIZES:
        f = finding_dispersion(rows[n])
        if not f:
            cells.append("not run")
            verdicts.append("Not run")
            continue
        parts, vs = [], []
        for pol, d in f.items():
            lo, hi = d["first"], d["last"]
            pa, pb = PAPER_DISPERSION[pol]
            txt = f"{pol}: {pct(lo[2]) if lo else '–'} at {100 * lo[1]:.2f} %" if lo else f"{pol}: –"
            if hi:
                txt += f" → {pct(hi[2])} at {100 * hi[1]:.2f} %"
            sp = d["spread"]
            txt += "; spread per branch " + ", ".join(f"b{k} {pct(v)}" for k, v in sorted(sp.items()))
            parts.append(txt)
            if lo and hi:
                ok = (verdict_value(pa, lo[2]) == "Reproduced" and verdict_value(pb, hi[2]) == "Reproduced"
                      and hi[2] < lo[2])
                vs.append(ok)
            else:
                vs.append(None)
        cells.append("; ".join(parts))
        # Collapse after cycling: the spread of max(1 − v/v⁰) over the states of the reloading
        # and second unloading (branches 3, 4) below that of first loading, for both waves.
        collapse = [d["spread"][b] < d["spread"][1] for d in f.values() for b in (3, 4)
                    if 1 in d["spread"] and b in d["spread"]]
        tail = ("; collapse after cycling: " + ("yes" if all(collapse) else "no")) if collapse else \
            "; collapse after cycling: not run"
        if any(v is None for v in vs):
            verdicts.append("Not run (first loading needs its first and last state)" + tail)
        elif all(vs):
            verdicts.append("Reproduced (fall)" + tail)
        else:
            why = "outside 20 % of the paper's values or no fall; see numbers"
            sens = run_length_sensitivity(o, n)
            if sens:
                why += ("; not robust: at 0.11 % the 8-transit run gives " + sens + ", so the "
                        "maximum, at the top of the k range where the acoustic branch meets crowded "
                        "optical lines, is limited by the frequency resolution of the run")
            verdicts.append(f"Not reproduced ({why})" + tail)
    w(f"| 4 | max(1 − v(k)/v⁰) (k/2π < 2.0 mm⁻¹ P, < 3.0 mm⁻¹ S, the paper's range) falls during first loading; normalised curves collapse after cycling | "
      f"P 6.5 % → 4.5 %, S 20 % → 13 % (0.11 % → 1.69 %) | {cells[0]} | {cells[1]} | {verdicts[0]} | "
      f"{verdicts[1]} | 15, 16 |")

    # 5 three times
    cells, verdicts = [], []
    for n in SIZES:
        f = finding_three_times(o, n)
        if not f:
            cells.append("not run")
            verdicts.append("Not run")
            continue
        parts, ratios = [], []
        for pol, d in f.items():
            far = ", ".join(f"{c}×RV {d['cols'][c][1]:.0f}" for c in sorted(d["cols"])
                            if finite(d["cols"][c][1]))
            v0s = ", ".join(f"{c}×RV {d['cols'][c][0]:.0f}" for c in sorted(d["cols"])
                            if finite(d["cols"][c][0]))
            parts.append(f"{pol}: frequency domain {d['freq'] or '> longest'}×RV, time domain (0.38 MHz "
                         f"cosine) {d['time'] or '> longest'}×RV (v⁰ of {d['ref_copies']}×RV "
                         f"{d['ref']:.1f} m/s; v⁰ {v0s}; cosine v(L_far) {far} m/s)")
            if d["freq"] and d["time"]:
                ratios.append(d["time"] / d["freq"])
        cells.append("; ".join(parts))
        longest = max(d["ref_copies"] for d in f.values())
        if not ratios and longest < 33:
            verdicts.append(f"Not run (columns up to {longest}×RV only: the frequency domain "
                            f"is judged against the longest column itself, and the paper's 33×RV "
                            f"needs the full plan's 33× and 44× columns)")
        elif not ratios:
            verdicts.append("Not run (a domain did not converge within the columns run)")
        else:
            verdicts.append("Reproduced" if all(abs(r - 3) <= TOLERANCE * 3 for r in ratios) else
                            f"Not reproduced (ratio {', '.join(f'{r:.1f}' for r in ratios)}: the "
                            f"0.38 MHz cosine's far-receiver speed is within 2 % of v⁰ on the "
                            f"shortest column already, its v(L) having no pronounced near-source "
                            f"dip (finding 2); the 2 % criterion cannot tell lengths apart finer "
                            f"than the columns run)")
    w(f"| 5 | time domain needs ~3× the particles of the frequency domain (column length with "
      f"\\|v(L_far) − v⁰\\|/v⁰ < 2 %) | 33×RV against 11×RV | {cells[0]} | {cells[1]} | {verdicts[0]} | "
      f"{verdicts[1]} | 8, 10 |")
    w("")
    w("What was cut (cases/paper/README.md, \"Cost\", and the plans' comments): frequency-domain "
      "runs of 4 transits L/v instead of 8 (checked below, \"Run length\"); one no-signal control "
      "per column length and polarisation shared by its signals. The quick version "
      "(plan_quick.yaml): 1,000 spheres, 8 states, 11 × and 22 × RV with three signals (impulse, "
      "0.38 MHz cosine, 0.38 MHz sine), S(k, ω) of the cosine and sine on 11 × RV only. The full "
      "study (plan_full.yaml): the issue's cut (nine signals on 11 × and 22 × RV, three on 33 × "
      "RV) at 1,000 spheres only, no 44 × RV column, S(k, ω) of the single-period signals on "
      "11 × RV only; at 5,000 spheres static probes (M_z, G_xz) at all 30 states, P and S impulses "
      "at 0.11 % and 1.69 %, the time domain of three signals on 11 × RV, no 33 × RV length check.")
    w("")
    w("## Figures (paper figure numbers)")
    w("")
    far = far_end_text(o)
    w("Reading them: the impulse's time-domain speed (Fig. 8) is the peak-to-peak speed of its "
      "slow high-k content, so it lies far below v⁰ and rises along the column. Near the far end "
      "the peak picking takes the pulse reflected by the held far layer instead of the direct "
      "one" + (f" (checked on the outputs: {far})" if far else
               " (not checked: no impulse column run)") +
      "; the last RV is not drawn. Dispersion curves (Figs. 10, 14, "
      "16) beyond the dotted line (finding 4's k range) and k d̄ ≈ 1 follow crowded lines and "
      "are not a property of the packing.")
    w("")
    for n in SIZES:
        for name, title in ((f"fig02_path_n{n}", "Fig. 2: the cyclic path against the record"),
                            (f"fig05_06_degradation_n{n}", "Figs. 5–6: normalised degradation per branch"),
                            (f"fig08_vL_lengths_n{n}", "Fig. 8: time-domain v(L), column lengths"),
                            (f"fig10_dispersion_lengths_n{n}", "Fig. 10: dispersion, column lengths"),
                            (f"fig11_vL_signals_n{n}", "Fig. 11: time-domain v(L), signals (22×RV)"),
                            (f"fig14_dispersion_signals_n{n}", "Fig. 14: dispersion, signals (11× and 22×RV)"),
                            (f"fig16_dispersion_normalised_n{n}", "Fig. 16: normalised dispersion per branch"),
                            (f"fig17_static_vs_dynamic_n{n}", "Fig. 17: static against dynamic velocities"),
                            (f"fig18_vdos_n{n}", "Fig. 18: vDOS along the path")):
            w(f"- {title}, {n:,} spheres: {fig(name)}")
    w("")
    w("## Per state")
    w("")
    for n in SIZES:
        if not rows[n]:
            w(f"{n:,} spheres: not run.")
            w("")
            continue
        w(f"{n:,} spheres:")
        w("")
        w("| branch | e_a | p' [MPa] | M_z^e [GPa] | G_xz^e [GPa] | G_yz^e [GPa] | v_p static [m/s] | v_p⁰ [m/s] | "
          "v_s static [m/s] | v_s⁰ [m/s] | wall time of the state [s] |")
        w("|---|---|---|---|---|---|---|---|---|---|---|")
        for r in rows[n]:
            w(f"| {int(r['branch'])} | {pct(r['axial_strain'], 2)} | {num(r['p'] / 1e6, '{:.3f}')} | "
              f"{num((r.get('axial_zz_modulus') or math.nan) / 1e9, '{:.3f}')} | "
              f"{num((r.get('shear_xz_modulus') or math.nan) / 1e9, '{:.3f}')} | "
              f"{num((r.get('shear_yz_modulus') or math.nan) / 1e9, '{:.3f}')} | "
              f"{num(r.get('axial_zz_velocity'), '{:.1f}')} | {num(r.get('p_impulse_11_v0'), '{:.1f}')} | "
              f"{num(r.get('shear_xz_velocity'), '{:.1f}')} | {num(r.get('s_impulse_11_v0'), '{:.1f}')} | "
              f"{num(r.get('wall_s'), '{:.0f}')} |")
        w("")

    w("## Run length of the frequency-domain runs")
    w("")
    w(run_length_check(o))
    w("")
    w("## The cyclic path against the record")
    w("")
    if record is None:
        w(f"Not run: the record `{a.record}` is absent.")
    else:
        w("The 30-state path cases (increments ≤ 3.4e-4, not the record's own points): p' and q "
          "interpolated linearly along each branch at the record's strain points; K0 at the end "
          "of first loading (record 1.69 %).")
        w("")
        w("| RV | n0 | RMS p' | RMS q | K0 at 1.69 % (record) | issue 18's record-point runs |")
        w("|---|---|---|---|---|---|")
        quoted = {1000: "5.8 %, 10.0 %", 5000: "10.7 %, 19.8 %, K0 0.403"}
        for n in SIZES:
            c = path_against_record(o.out / f"path{n}" / "timeseries.csv", record)
            w(f"| {n:,} | {num(c.get('n0'), '{:.4f}')} | {pct(c.get('rms_p'))} | {pct(c.get('rms_q'))} | "
              f"{num(c.get('K0'), '{:.3f}')} ({num(c.get('K0_record'), '{:.3f}')}) | {quoted[n]} |")
    w("")
    w("## The calibration gap (2 × 2 × 3)")
    w("")
    if record is None:
        w(f"Not run: the record `{a.record}` is absent.")
    else:
        cells = []
        for n in (1000, 5000):
            for ps in ("published", "ours"):
                for seed in (2024, 2025, 2026):
                    cells.append(gap_cell(o, f"n{n}_{ps}_s{seed}", record))
        w("| cell | n0 | Z (no rattlers) | fabric F_zz − (F_xx+F_yy)/2 | RMS p' | RMS q | K0 at 1.69 % (record) |")
        w("|---|---|---|---|---|---|---|")
        for c in cells:
            w(f"| {c['cell']} | {num(c.get('n0'), '{:.4f}')} | {num(c.get('Z'), '{:.2f}')} | "
              f"{num(c.get('fabric'), '{:.4f}')} | {pct(c.get('rms_p'))} | {pct(c.get('rms_q'))} | "
              f"{num(c.get('K0'), '{:.3f}')} ({num(c.get('K0_record'), '{:.3f}')}) |")
        w("")
        lines = gap_verdicts(cells)
        if lines:
            w("Verdict rule: a factor explains the gap if its effect (mean over its six cells at one level "
              "minus the other) exceeds the spread between seeds (largest max − min over the three "
              "seeds of a size × parameter-set pair).")
            w("")
            w("| metric | factor | effect | seed spread | verdict |")
            w("|---|---|---|---|---|")
            L.extend(lines)
        else:
            w("Verdicts: not run (fewer than two seeds of any cell finished).")
    w("")
    w("## Cost")
    w("")
    costs = read_table(Path(a.out) / "costs.csv")
    if costs:
        w("CPU seconds per unit, measured by the driver (`" + a.out + "/costs.csv`, one thread, "
          "nice 10, on a shared 2-core machine):")
        w("")
        w("| kind | unit | CPU [s] | wall [s] |")
        w("|---|---|---|---|")
        ok = [c for c in costs if c.get("rc") == 0.0]
        for c in ok:
            w(f"| {c['kind']} | {c['label']} | {c['cpu_s']:.0f} | {c['wall_s']:.0f} |")
        w(f"| **all** | {len(ok)} units | **{sum(c['cpu_s'] for c in ok):.0f}** | "
          f"**{sum(c['wall_s'] for c in ok):.0f}** |")
        w("")
        w("The rates are measured on 1,000-sphere units; the 5,000-sphere units below are "
          "extrapolated by their weights (particles × steps and a cache factor, reproduce.py), "
          "estimates until a 5,000-sphere unit of the kind has run.")
    else:
        w("Not run: no unit has finished.")
    w("")
    w(sizing(Path(a.out)))
    w("")
    text = "\n".join(L) + "\n"
    doc = Path(a.doc)
    doc.parent.mkdir(parents=True, exist_ok=True)
    tmp = doc.with_name(doc.name + f".{os.getpid()}.tmp")
    tmp.write_text(text)
    os.replace(tmp, doc)
    print(f"wrote {doc} ({len(figs)} figures)")


if __name__ == "__main__":
    main()
