#!/usr/bin/python3
"""The paper's reproduction driver (issue 18): `make paper` / `make paper-quick`.

Reads a plan (cases/paper/plan_full.yaml or plan_quick.yaml), splits it into units of work —
an RV preparation, a cyclic path, the probes of one state, one column length ×
polarisation of the column study (all its signals), one cell of the calibration-gap design — and runs each as
`granwave run` or `granwave probe` (child processes by argument vector, never a shell) into its
own folder under the plan's `out`. A unit whose outputs exist is skipped, so a killed or
interrupted study resumes per state and per column length and polarisation. After every unit
it prints the progress and an ETA in CPU seconds from the measured cost of the finished units of the same kind
(out/paper/costs.csv; priors from cases/paper/README.md before the first one), then regenerates
docs/paper_reproduction.md (cases/paper/findings.py).

Usage: reproduce.py --plan PLAN.yaml --granwave BUILD/app/granwave [--record FILE]
                    [--only KIND[,KIND]] [--match TEXT] [--list] [--budget SECONDS]
                    [--jobs N] [--nice N] [--no-docs]
Kinds: rv, path, state, static, length, column, gap, reference. Exit 0 done (or budget reached), 1 a unit failed,
2 bad input.
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import time
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[2]
SIGNALS = {  # name → signal keys of a probe case (SCIENCE §6); frequencies in Hz
    "impulse": {"shape": "impulse"},
    **{f"{shape}_{khz}kHz": {"shape": shape, "frequency": khz * 1.0e3}
       for shape in ("cosine", "sine") for khz in (750, 380, 250, 190)},
}
# CPU seconds per unit of weight before any unit of a kind was measured (README "Cost": the full
# study on this machine, 2026-12-23, two units at once on the 2 cores, one thread each; replaced
# by the running mean of costs.csv as units finish). Under other load the CPU per particle-step
# rises too (shared L3 and memory bandwidth): ≈ 2.5 × these at load 5–7.
# Weights: rv, path, gap N; state N^(4/3); length, column N_RV² N^(4/3) (particles × run length)
# per time- plus frequency-domain run pair of a P wave (column_weight).
PRIOR_RATE = {"rv": 0.016, "path": 0.025, "state": 0.0079, "static": 7.3e-4, "length": 4.0e-5,
              "column": 4.0e-5, "gap": 0.014, "reference": 0.0124}
# Run lengths in units of the column's L/v (probes/probe_state.cpp planned_runs): time domain
# 1.2 L/v, frequency domain 8 L/v; an S wave is ≈ 1.6 × slower than a P wave at these states
# (v_p/v_s = 1,403/894 m/s at 0.11 %), so its runs are 1.6 × longer.
RUN_TIME_DOMAIN, RUN_FREQUENCY_DOMAIN, S_SLOWER = 1.2, 8.0, 1.6


def cache_factor(particles):
    """CPU per particle-step relative to a column that fits the 32 MB L3 (≈ 37,000 spheres):
    1 up to there, 2 from 128,000 on, log-linear between (docs/results.md: 84 ns at 16,000,
    172 ns at 128,000 on one thread)."""
    lo, hi = 37000.0, 128000.0
    if particles <= lo:
        return 1.0
    return 1.0 + min(1.0, math.log(particles / lo) / math.log(hi / lo))


def column_weight(n, copies, pol, runs):
    """particles × run length of a column unit: N_RV N × N_RV N^(1/3) per L/v of run, × runs
    (in units of a 1.2 + 8 L/v pair), × the cache factor."""
    return copies * copies * n ** (4 / 3) * runs / (RUN_TIME_DOMAIN + RUN_FREQUENCY_DOMAIN) * \
        (S_SLOWER if pol == "S" else 1.0) * cache_factor(copies * n)


class BadInput(Exception):
    pass


def fail(file, key, value, rule):
    raise BadInput(f"{file}: key '{key}': value {value!r}: {rule}")


def write_atomically(path: Path, text: str):
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + f".{os.getpid()}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


class Unit:
    """One granwave invocation: its argument vector, the files that mark it done, its weight."""

    def __init__(self, kind, label, argv, done, needs, weight, case_text=None, case_file=None,
                 size=0, copies=0):
        self.kind, self.label, self.argv, self.done, self.needs = kind, label, argv, done, needs
        self.weight, self.case_text, self.case_file = weight, case_text, case_file
        self.size, self.copies = size, copies

    def finished(self):
        return all(f.is_file() for f in self.done)

    def ready(self):
        return all(f.is_file() for f in self.needs)


def checkpoint_stems(path_case: Path):
    """state_b<branch>_e<e_a> of every checkpoint of a strain-path case (as granwave names them)."""
    scene = yaml.safe_load(path_case.read_text())
    stems = []
    for stage in scene.get("stages", []):
        for cp in stage.get("checkpoints", []) or []:
            e = cp["axial_strain"]
            stems.append(cp.get("name") or f"state_b{cp['branch']}_e{format_strain(e)}")
    return scene, stems


def format_strain(e):
    # granwave's strain_label (src/scene_loader.cpp): "%.4f" ("0.0011", "0.0090").
    return f"{float(e):.4f}"


def rv_checkpoint(scene, file):
    try:
        return Path(scene["packing"]["checkpoint"]["file"])
    except (KeyError, TypeError):
        fail(file, "packing.checkpoint.file", None, "a path case must start from an RV checkpoint")


def probe_case(name, scene_file, checkpoint, relax, dynamic, static=None):
    case = {"name": name, "scene": str(scene_file), "checkpoints": [str(checkpoint)],
            "relax": relax, "dynamic": dynamic}
    if static:
        case["static"] = static
    return ("# Generated by cases/paper/reproduce.py from the plan; do not edit.\n" +
            yaml.safe_dump(case, sort_keys=False, default_flow_style=None))


def signal_probe(name, copies, signal, polarisation, analyses):
    sig = dict(SIGNALS[signal])
    sig["polarisation"] = polarisation
    return {"name": name, "copies": copies, "signal": sig, "analyses": analyses}


def fd_duration(plan_file, plan, n, copies, polarisation):
    """Frequency-domain run length [s] of the plan's `frequency_domain` key (None: granwave's
    default of 8 L/v): transits × N_RV × h_RV / v, v the plan's wave speed (the lowest along the
    path, so every state gets at least that many transits)."""
    fd = plan.get("frequency_domain")
    if not fd:
        return None
    try:
        return (float(fd["transits"]) * copies * float(fd["rv_height"][n]) /
                float(fd["speed"][polarisation]))
    except (KeyError, TypeError, ValueError):
        fail(plan_file, "frequency_domain", fd,
             f"needs transits, speed.{polarisation} [m/s] and rv_height.{n} [m]")


def split_domains(probe, duration):
    """A probe with both domains as a time-domain probe (granwave's 1.2 L/v) and a frequency-
    domain one, <name>_fd, of `duration` [s] (the case key `duration` sets both runs)."""
    if duration is None:
        return [probe]
    fd = [a for a in probe["analyses"] if a != "time_domain"]
    td = [a for a in probe["analyses"] if a == "time_domain"]
    out = []
    if td:
        out.append(dict(probe, analyses=td))
    if fd:
        out.append(dict(probe, name=probe["name"] + ("_fd" if td else ""), analyses=fd,
                        signal=dict(probe["signal"]), duration=float(f"{duration:.6g}")))
    return out


def build_units(plan_file: Path, plan: dict, granwave: str, record: Path):
    out = Path(plan.get("out", "out/paper"))
    units, skipped = [], []
    sizes = {}
    for i, s in enumerate(plan.get("sizes", [])):
        for key in ("count", "rv", "path"):
            if key not in s:
                fail(plan_file, f"sizes[{i}].{key}", None, "required")
        n = int(s["count"])
        rv_case, path_case = Path(s["rv"]), Path(s["path"])
        for key, f in (("rv", rv_case), ("path", path_case)):
            if not f.is_file():
                fail(plan_file, f"sizes[{i}].{key}", str(f), "case file not found")
        scene, stems = checkpoint_stems(path_case)
        rv_file = rv_checkpoint(scene, path_case)
        rv_out = rv_file.parent
        path_out = out / f"path{n}"
        sizes[n] = {"path_case": path_case, "path_out": path_out, "stems": stems}
        units.append(Unit("rv", f"rv{n}", [granwave, "run", str(rv_case), "--out", str(rv_out)],
                          [rv_file], [], n, size=n))
        units.append(Unit("path", f"path{n}",
                          [granwave, "run", str(path_case), "--out", str(path_out)],
                          [path_out / f"{st}.h5" for st in stems] + [path_out / "timeseries.csv"],
                          [rv_file], n, size=n))

    def size_of(key, n):
        if n not in sizes:
            fail(plan_file, key, n, f"no entry of 'sizes' has count {n}")
        return sizes[n]

    # state_probes: one block, or a list of blocks (e.g. static probes at every state of one
    # size and the dynamic ones at a few); a block without `dynamic` makes `static` units.
    sp_blocks = plan.get("state_probes") or []
    if isinstance(sp_blocks, dict):
        sp_blocks = [sp_blocks]
    seen = set()
    for bi, sp in enumerate(sp_blocks):
        key = "state_probes" if len(sp_blocks) == 1 else f"state_probes[{bi}]"
        dynamic = sp.get("dynamic") or []
        for n in sp.get("sizes", []):
            sz = size_of(f"{key}.sizes", n)
            states = sz["stems"] if sp.get("states", "all") == "all" else sp["states"]
            if sp.get("except"):
                states = [st for st in states if st not in sp["except"]]
            for st in states:
                if st not in sz["stems"]:
                    fail(plan_file, f"{key}.states", st,
                         f"not a checkpoint of {sz['path_case']} ({', '.join(sz['stems'])})")
                if (n, st) in seen:
                    fail(plan_file, f"{key}.states", st, f"probed by two blocks at {n} spheres")
                seen.add((n, st))
                d = out / f"n{n}" / "states" / st
                case_file = out / "cases" / f"n{n}_state_{st}.yaml"
                dyn = [q for dp in dynamic for q in split_domains(
                    dp, fd_duration(plan_file, plan, n, int(dp["copies"]),
                                    dp["signal"].get("polarisation", "P")))]
                text = probe_case(f"paper_n{n}_{st}", sz["path_case"], sz["path_out"] / f"{st}.h5",
                                  sp["relax"], dyn, sp.get("static"))
                kind = "state" if dyn else "static"
                what = "static + 11×RV P/S" if dyn else "static"
                # Weight: particles × steps, N^(4/3) (relaxation and run lengths grow like
                # the RV's height), × the cache factor of the 11 × RV column.
                # A static unit: × its number of strain modes over 3.
                weight = n ** (4 / 3) * (cache_factor(11 * n) if dyn else
                                         len((sp.get("static") or {}).get("modes", [1, 2, 3])) / 3)
                units.append(Unit(kind, f"n{n} {st} {what}",
                                  [granwave, "probe", str(case_file), "--out", str(d), "--resume"],
                                  [d / "summary.csv"], [sz["path_out"] / f"{st}.h5"],
                                  weight, text, case_file, size=n, copies=11 if dyn else 0))
    # run_length_reference: the state's impulses at granwave's default S(k, ω) run length
    # (8 L/v, no `duration`) and without static probes, beside the plan's shorter runs
    # (findings.py, "Run length", reads out/paper/n<N>/reference_8transits/<state>/).
    rl = plan.get("run_length_reference")
    if rl:
        for n in rl.get("sizes", []):
            sz = size_of("run_length_reference.sizes", n)
            block = next((sp for sp in sp_blocks if n in sp.get("sizes", []) and sp.get("dynamic")),
                         None)
            if block is None:
                fail(plan_file, "run_length_reference.sizes", n,
                     "no state_probes block with dynamic probes at this size")
            for st in rl.get("states", []):
                if st not in sz["stems"]:
                    fail(plan_file, "run_length_reference.states", st,
                         f"not a checkpoint of {sz['path_case']}")
                d = out / f"n{n}" / "reference_8transits" / st
                case_file = out / "cases" / f"n{n}_reference_8transits_{st}.yaml"
                text = probe_case(f"paper_n{n}_reference_8transits_{st}", sz["path_case"],
                                  sz["path_out"] / f"{st}.h5", block["relax"], block["dynamic"])
                units.append(Unit("reference", f"n{n} {st} 11×RV P/S at 8 transits",
                                  [granwave, "probe", str(case_file), "--out", str(d), "--resume"],
                                  [d / "summary.csv"], [sz["path_out"] / f"{st}.h5"],
                                  n ** (4 / 3) * cache_factor(11 * n), text, case_file, size=n,
                                  copies=11))
    lc = plan.get("length_check")
    if lc:
        for n in lc.get("sizes", []):
            sz = size_of("length_check.sizes", n)
            c = int(lc["copies"])
            for st in lc["states"]:
                for pol in lc["polarisations"]:
                    name = f"{pol.lower()}_impulse_{c}"
                    d = out / f"n{n}" / f"length{c}" / f"{st}_{pol}"
                    case_file = out / "cases" / f"n{n}_length{c}_{st}_{pol}.yaml"
                    text = probe_case(f"paper_n{n}_length{c}_{st}_{pol}", sz["path_case"],
                                      sz["path_out"] / f"{st}.h5", sp_blocks[0]["relax"],
                                      split_domains(signal_probe(name, c, "impulse", pol,
                                                                 ["dispersion", "vdos"]),
                                                    fd_duration(plan_file, plan, n, c, pol)))
                    units.append(Unit("length", f"n{n} {st} {c}×RV {pol} impulse",
                                      [granwave, "probe", str(case_file), "--out", str(d), "--resume"],
                                      [d / "summary.csv"], [sz["path_out"] / f"{st}.h5"],
                                      column_weight(n, c, pol, 2 * float(
                                          (plan.get("frequency_domain") or {}).get(
                                              "transits", RUN_FREQUENCY_DOMAIN))),
                                      text, case_file, size=n, copies=c))
    # column_study: one block or a list of blocks (different columns per RV size).
    cs_blocks = plan.get("column_study") or []
    if isinstance(cs_blocks, dict):
        cs_blocks = [cs_blocks]
    first_sp = sp_blocks[0] if sp_blocks else {}
    for cs in cs_blocks:
        relax = first_sp.get(
            "relax", {"unbalanced_force": 1.0e-9, "damping": 0.7, "max_steps": 1000000})
        # Frequency-domain (S(k, ω)) runs of the single-period signals only on these column
        # lengths (default: all); the impulse always gets both domains.
        fd_signals_on = cs.get("signal_dispersion_on")
        # false: time domain only, also for the impulse (its S(k, ω) comes from a state unit).
        impulse_fd = cs.get("impulse_dispersion", True)
        fd_transits = float((plan.get("frequency_domain") or {}).get("transits",
                                                                      RUN_FREQUENCY_DOMAIN))
        for n in cs.get("sizes", []):
            sz = size_of("column_study.sizes", n)
            st = cs["state"]
            for copies, signals in cs["columns"].items():
                c = int(copies)
                for sig in signals:
                    if sig not in SIGNALS:
                        fail(plan_file, f"column_study.columns.{copies}", sig,
                             "valid signals: " + ", ".join(SIGNALS))
                # One unit per column length and polarisation with all its signals: the
                # column's no-signal controls (one per boundary, as long as its longest run)
                # are shared by the signals instead of repeated per signal (SCIENCE §6 asks one
                # per column); resumable per column and polarisation.
                for pol in cs["polarisations"]:
                    probes, runs = [], 0.0
                    for sig in signals:
                        fd = (impulse_fd if sig == "impulse" else
                              fd_signals_on is None or c in fd_signals_on)
                        probes += split_domains(
                            signal_probe(f"{pol.lower()}_{sig}_{c}", c, sig, pol,
                                         ["time_domain", "dispersion"] if fd else ["time_domain"]),
                            fd_duration(plan_file, plan, n, c, pol))
                        runs += RUN_TIME_DOMAIN + (fd_transits if fd else 0.0)
                    # The controls: held (time domain) and periodic (frequency domain) columns.
                    any_fd = impulse_fd and "impulse" in signals or fd_signals_on is None or \
                        c in fd_signals_on
                    runs += RUN_TIME_DOMAIN + (fd_transits if any_fd else 0.0)
                    # Named by its signal count too: the quick plan's 3-signal column is not
                    # the full plan's 9-signal one.
                    name = f"{pol.lower()}_{c}_{len(signals)}signals"
                    d = out / f"n{n}" / "column" / name
                    case_file = out / "cases" / f"n{n}_column_{name}.yaml"
                    text = probe_case(f"paper_n{n}_column_{name}", sz["path_case"],
                                      sz["path_out"] / f"{st}.h5", relax, probes)
                    units.append(Unit("column", f"n{n} {c}×RV {pol} {len(signals)} signals",
                                      [granwave, "probe", str(case_file), "--out", str(d),
                                       "--resume"],
                                      [d / "summary.csv"], [sz["path_out"] / f"{st}.h5"],
                                      column_weight(n, c, pol, runs), text, case_file, size=n,
                                      copies=c))
    cg = plan.get("calibration_gap")
    if cg:
        if not record.is_file():
            skipped.append(f"calibration gap: skipped, the record {record} is absent (setting "
                           f"'record' of {plan_file} or --record)")
        else:
            for n in cg["sizes"]:
                for ps in cg["parameter_sets"]:
                    for seed in cg["seeds"]:
                        cell = f"n{n}_{ps}_s{seed}"
                        rv_case = Path("cases/paper/gap") / f"rv_{cell}.yaml"
                        path_case = Path("cases/paper/gap") / f"path_{cell}.yaml"
                        for f in (rv_case, path_case):
                            if not f.is_file():
                                fail(plan_file, "calibration_gap", str(f),
                                     "case not found (cases/paper/gap/make_cases.py writes it)")
                        d = out / "gap" / cell
                        units.append(Unit("gap", f"gap {cell} RV",
                                          [granwave, "run", str(rv_case), "--out", str(d / "rv")],
                                          [d / "rv" / "rv.h5"], [], n, size=n))
                        units.append(Unit("gap", f"gap {cell} record path",
                                          [granwave, "run", str(path_case), "--out",
                                           str(d / "path")],
                                          [d / "path" / "timeseries.csv"], [d / "rv" / "rv.h5"],
                                          n, size=n))
    return out, units, skipped


def read_costs(file: Path):
    rates = {}
    if file.is_file():
        with file.open() as f:
            for row in csv.DictReader(f):
                if row.get("rc") != "0":
                    continue
                rates.setdefault(row["kind"], []).append(float(row["cpu_s"]) / float(row["weight"]))
    return {k: sum(v) / len(v) for k, v in rates.items()}


def eta(units, rates):
    return sum(u.weight * rates.get(u.kind, PRIOR_RATE[u.kind]) for u in units if not u.finished())


def hours(seconds):
    return f"{seconds / 3600:.2f} h" if seconds >= 3600 else f"{seconds / 60:.1f} min"


def log_file(u: Unit, out: Path):
    return out / "logs" / (u.label.replace(" ", "_").replace("×", "x").replace("/", "") + ".log")


def start_unit(u: Unit, out: Path):
    """Starts a unit's child process (argument vector, one thread); returns (Popen, log)."""
    if u.case_text is not None:
        write_atomically(u.case_file, u.case_text)
    log = log_file(u, out)
    log.parent.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    with log.open("w") as f:
        proc = subprocess.Popen(u.argv, stdout=f, stderr=subprocess.STDOUT, env=env, cwd=REPO)
    return proc, log


def wait_any(running):
    """Waits for one of the running units; returns (unit, rc, cpu, wall, log). The CPU time is
    that child's own (wait4), so it stays right with several units running at once."""
    pid, status, usage = os.wait4(-1, 0)
    u, proc, log, t0 = running.pop(pid)
    proc.returncode = os.waitstatus_to_exitcode(status)
    return u, proc.returncode, usage.ru_utime + usage.ru_stime, time.monotonic() - t0, log


def record_cost(costs: Path, u: Unit, cpu, wall, rc):
    new = not costs.is_file()
    with costs.open("a", newline="") as f:
        w = csv.writer(f)
        if new:
            w.writerow(["kind", "label", "size", "copies", "weight", "cpu_s", "wall_s", "rc"])
        w.writerow([u.kind, u.label, u.size, u.copies, f"{u.weight:.6g}", f"{cpu:.2f}",
                    f"{wall:.2f}", rc])


def run_units(todo, out: Path, costs: Path, jobs=1, budget=0.0):
    """Runs the unfinished units of `todo`, up to `jobs` at once, each as soon as its inputs
    exist; starts none after `budget` wall seconds (0: no limit). Returns the failed labels."""
    start = time.monotonic()
    failed, running, index = [], {}, {id(u): k for k, u in enumerate(todo, 1)}
    pending = [u for u in todo if not u.finished()]
    budget_said = False
    while pending or running:
        # Start what is ready, in plan order, up to --jobs at once; a unit whose input files
        # another running unit has not written yet waits (a state starts as soon as the path
        # has written its checkpoint, which granwave writes whole, by rename).
        over_budget = budget and time.monotonic() - start > budget
        if over_budget and pending and not budget_said:
            print(f"budget of {budget:.0f} s reached: starting no more units; run the same "
                  f"command to resume", flush=True)
            budget_said = True
        for u in list(pending):
            if over_budget or len(running) >= jobs:
                break
            if not u.ready():
                continue
            pending.remove(u)
            proc, log = start_unit(u, out)
            running[proc.pid] = (u, proc, log, time.monotonic())
            print(f"[{index[id(u)]}/{len(todo)}] {u.label}: running ({' '.join(u.argv[1:3])} …; "
                  f"progress in {log})", flush=True)
        if not running:
            if not over_budget:
                for u in pending:  # nothing runs that could make their inputs
                    missing = [str(f) for f in u.needs if not f.is_file()]
                    print(f"[{index[id(u)]}/{len(todo)}] {u.label}: skipped, needs "
                          f"{', '.join(missing)}")
            break
        u, rc, cpu, wall, log = wait_any(running)
        record_cost(costs, u, cpu, wall, rc)
        rates = read_costs(costs)
        finished = sum(v.finished() for v in todo)
        status = "done" if rc == 0 and u.finished() else f"FAILED (exit {rc}, log {log})"
        if status != "done":
            failed.append(u.label)
        print(f"[{index[id(u)]}/{len(todo)}] {u.label}: {status} in {cpu:.0f} s CPU, {wall:.0f} s "
              f"wall; {finished}/{len(todo)} finished, ETA {hours(eta(todo, rates))} CPU",
              flush=True)
    return failed


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--plan", required=True)
    ap.add_argument("--granwave", required=True)
    ap.add_argument("--record", help="the measured record (default: the plan's 'record')")
    ap.add_argument("--only", default="", help="comma-separated kinds to run")
    ap.add_argument("--match", default="", help="run only the units whose label contains this")
    ap.add_argument("--list", action="store_true", help="list the units and the ETA, run nothing")
    ap.add_argument("--budget", type=float, default=0.0,
                    help="stop starting units after this many wall seconds (0: no limit)")
    ap.add_argument("--jobs", type=int, default=1,
                    help="units run at once (each one thread; default 1)")
    ap.add_argument("--nice", type=int, default=10, help="niceness increment of the study")
    ap.add_argument("--no-docs", action="store_true", help="do not regenerate the findings table")
    a = ap.parse_args(argv)
    os.chdir(REPO)
    plan_file = Path(a.plan)
    try:
        if not plan_file.is_file():
            raise BadInput(f"{plan_file}: plan file not found")
        plan = yaml.safe_load(plan_file.read_text())
        if not isinstance(plan, dict):
            raise BadInput(f"{plan_file}: expected a map of plan keys")
        unknown = set(plan) - {"name", "out", "record", "sizes", "state_probes", "length_check",
                               "column_study", "calibration_gap", "frequency_domain",
                               "run_length_reference"}
        if unknown:
            fail(plan_file, sorted(unknown)[0], None, "unknown key")
        record = Path(a.record or plan.get("record", ""))
        granwave = str(Path(a.granwave).resolve())
        if not os.access(granwave, os.X_OK):
            raise BadInput(f"--granwave: {granwave} is not an executable")
        out, units, skipped = build_units(plan_file, plan, granwave, record)
        if a.jobs < 1:
            raise BadInput(f"--jobs: value {a.jobs}: must be ≥ 1")
        only = [k for k in a.only.split(",") if k]
        for k in only:
            if k not in PRIOR_RATE:
                raise BadInput(f"--only: value {k!r}: valid kinds: {', '.join(PRIOR_RATE)}")
    except (BadInput, yaml.YAMLError, KeyError, TypeError, ValueError) as e:
        print(f"reproduce.py: error: {e}", file=sys.stderr)
        return 2
    if a.nice:
        os.nice(a.nice)
    if not record.is_file():
        print(f"note: the measured record {record} is absent: record comparisons are skipped")
    for s in skipped:
        print(s)
    todo = [u for u in units if (not only or u.kind in only) and a.match in u.label]
    costs = out / "costs.csv"
    out.mkdir(parents=True, exist_ok=True)
    rates = read_costs(costs)
    done0 = sum(u.finished() for u in todo)
    print(f"{plan.get('name', plan_file.stem)}: {len(todo)} units, {done0} finished earlier, "
          f"ETA {hours(eta(todo, rates))} CPU (one thread; rates: " +
          ", ".join(f"{k} {rates.get(k, PRIOR_RATE[k]):.3g}{'' if k in rates else ' prior'}"
                    for k in PRIOR_RATE) + " s per weight)")
    if a.list:
        for u in todo:
            state = "done" if u.finished() else ("ready" if u.ready() else "waits")
            est = u.weight * rates.get(u.kind, PRIOR_RATE[u.kind])
            print(f"  [{state:5}] {u.kind:6} {u.label:45} ~{hours(est)} CPU")
        return 0
    failed = run_units(todo, out, costs, a.jobs, a.budget)
    if not a.no_docs:
        subprocess.run(["/usr/bin/python3", str(REPO / "cases" / "paper" / "findings.py"),
                        "--out", str(out), "--record", str(record)], cwd=REPO)
    if failed:
        print("failed units: " + "; ".join(failed), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
