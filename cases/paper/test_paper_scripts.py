#!/usr/bin/python3
"""ctest paper_scripts: the driver and the findings generator without running any DEM.

- reproduce.py: a plan with an unknown key exits 2 with one line naming the file and the key;
  --list on the quick plan lists its 14 units (1 RV, 1 path, 8 states, 3 column units: 11 × RV
  P and S, 22 × RV P, each with its three signals; the 8-transit run-length reference) and
  exits 0; the full plan's --list ETA with the driver's priors (a fresh clone) is ≤ 8 h; the quick plan's 22 × RV P unit holds its three
  signals, the impulse split into time and frequency domain (4 transits).
- reproduce.run_units with fake units (python child processes): with --jobs 2 two independent
  units run at once (each waits for the other's start file; run one at a time the first would
  time out and fail), a unit starts only after the unit making its input has finished, a unit
  whose input was not made is skipped, and the CPU recorded per unit is that child's own (a
  unit burning ≈ 0.3 s CPU beside one sleeping).
- findings.py on a synthetic output tree (two first-loading states at 1,000 spheres whose
  acoustic branches have max(1 − v/v⁰) of exactly 6.5 % / 4.5 % (P) and 20 % / 13 % (S), static
  velocities 0.9 × v⁰): finding 4 at 1,000 spheres is "Reproduced", finding 3 "Reproduced" with
  the ratio 0.900, and every 5,000-sphere column "Not run"; with the first state's P value
  moved to 9 % (38 % off) finding 4 is "Not reproduced". Each synthetic branch has one point 8 %
  below its neighbours (an acoustic point on an optical line), which the measure must ignore.
- findings.far_end_check: on a synthetic impulse column whose far receivers pick the reflection
  from the held far layer it finds the jump of v(L) and a perfect match of their travel times
  with the reflected front's (2L − x)/v⁰; on a smooth profile it finds no jump.
"""
import os
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL: " + what)


def run(args):
    return subprocess.run(["/usr/bin/python3"] + args, capture_output=True, text=True, cwd=REPO)


def write_csv(path, header, rows):
    path.parent.mkdir(parents=True, exist_ok=True)
    lines = [",".join(header)] + [",".join(repr(float(x)) for x in r) for r in rows]
    path.write_text("\n".join(lines) + "\n")


def state(out, stem, branch, e, dp, ds, v0p=1000.0, v0s=600.0):
    d = out / "n1000" / "states" / stem
    write_csv(d / "summary.csv",
              ["branch [1]", "axial_strain [1]", "p [Pa]", "mean_diameter [m]",
               "axial_zz_modulus [Pa]", "axial_zz_velocity [m/s]", "shear_xz_velocity [m/s]",
               "p_impulse_11_v0 [m/s]", "s_impulse_11_v0 [m/s]", "wall_s [s]"],
              [[branch, e, 6e6, 4.6e-5, 3e9, 0.9 * v0p, 0.9 * v0s, v0p, v0s, 10]])
    for probe, v0, dmax in (("p_impulse_11", v0p, dp), ("s_impulse_11", v0s, ds)):
        # Acoustic branch: v falls linearly in k to (1 − dmax) v⁰; an optical point (branch 1)
        # far below must not count.
        rows = [[0, n, 1000.0 * n, v0 * (1 - dmax * n / 10)] for n in range(1, 11)]
        # One acoustic point on an optical line (8 % below its neighbours): the running median
        # of 3 must drop it, or finding 4 at 4.5 % would read ≈ 12 %.
        rows[4][3] *= 0.92
        rows.append([1, 3, 3000.0, 0.1 * v0])
        write_csv(d / stem / f"{probe}_dispersion.csv",
                  ["branch [1]", "mode [1]", "k [1/m]", "phase_velocity [m/s]"], rows)


with tempfile.TemporaryDirectory() as tmp:
    tmp = Path(tmp)
    bad = tmp / "bad.yaml"
    bad.write_text("name: x\nsizes: []\nstate_probe: {}\n")
    r = run([str(HERE / "reproduce.py"), "--plan", str(bad), "--granwave", "/bin/true"])
    check(r.returncode == 2, f"bad plan: exit {r.returncode}, expected 2")
    check(len(r.stderr.strip().splitlines()) == 1 and "state_probe" in r.stderr and str(bad) in r.stderr,
          f"bad plan: one line naming file and key, got {r.stderr!r}")

    r = run([str(HERE / "reproduce.py"), "--plan", str(HERE / "plan_quick.yaml"), "--granwave",
             "/bin/true", "--list", "--no-docs"])
    check(r.returncode == 0, f"--list exit {r.returncode}: {r.stderr}")
    listed = [l for l in r.stdout.splitlines() if l.startswith("  [")]
    check(len(listed) == 14, f"quick plan: {len(listed)} units, expected 14")
    kinds = [l.split("]")[1].split()[0] for l in listed]
    check(kinds.count("state") == 8 and kinds.count("column") == 3 and kinds.count("reference") == 1,
          f"quick plan kinds {kinds}")

    # The quick plan's 22 × RV P unit: three signals in one case (shared controls); the impulse
    # split into a time-domain probe and a frequency-domain one of 4 transits,
    # 4 × 22 × 4.434e-4 m / 1389 m/s = 2.8092e-5 s.
    import importlib.util
    import yaml
    spec = importlib.util.spec_from_file_location("reproduce", HERE / "reproduce.py")
    rep = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(rep)
    plan = HERE / "plan_quick.yaml"
    os.chdir(REPO)  # the plan's case paths are relative to the repository root
    units = rep.build_units(plan, yaml.safe_load(plan.read_text()), "gw", tmp / "absent")[1]
    col = [u for u in units if u.kind == "column" and u.copies == 22]
    check(len(col) == 1, f"one 22 × RV column unit, got {len(col)}")
    if col:
        dyn = {d["name"]: d for d in yaml.safe_load(col[0].case_text)["dynamic"]}
        check(sorted(dyn) == ["p_cosine_380kHz_22", "p_impulse_22", "p_impulse_22_fd",
                              "p_sine_380kHz_22"], f"22 × RV probes {sorted(dyn)}")
        fd = dyn.get("p_impulse_22_fd", {})
        check(fd.get("analyses") == ["dispersion"] and
              abs(fd.get("duration", 0) / (4 * 22 * 4.434e-4 / 1389.0) - 1) < 1e-5,
              f"frequency-domain probe {fd}")
        check("duration" not in dyn.get("p_impulse_22", {"duration": 1}),
              "the time-domain probe keeps granwave's run length")
    ref = [u for u in units if u.kind == "reference"]
    check(len(ref) == 1 and all("duration" not in d for d in
                                yaml.safe_load(ref[0].case_text)["dynamic"]) and
          "static" not in yaml.safe_load(ref[0].case_text),
          "the run-length reference runs the impulses at granwave's default length, no static")

    # The scheduler, with units whose child processes only touch files.
    sched = tmp / "sched"
    sched.mkdir()
    def fake(name, wait_for=None, burn=False, make=True):
        code = ("import sys, time, pathlib\n"
                "d = pathlib.Path(sys.argv[1]); (d / (sys.argv[2] + '.start')).touch()\n"
                "if sys.argv[3] != '-':\n"
                "    t = time.monotonic()\n"
                "    while not (d / (sys.argv[3] + '.start')).exists():\n"
                "        if time.monotonic() - t > 20: sys.exit(3)\n"
                "        time.sleep(0.01)\n"
                "if sys.argv[4] == 'burn':\n"
                "    t = time.process_time()\n"
                "    while time.process_time() - t < 0.3: pass\n"
                "if sys.argv[5] == 'make': (d / (sys.argv[2] + '.done')).touch()\n")
        (sched / "fake.py").write_text(code)
        return ["/usr/bin/python3", str(sched / "fake.py"), str(sched), name, wait_for or "-",
                "burn" if burn else "idle", "make" if make else "none"]
    U = lambda name, argv, needs=(): rep.Unit("fake", name, argv, [sched / f"{name}.done"],
                                              [sched / f"{n}.done" for n in needs], 1.0)
    rep.PRIOR_RATE["fake"] = 1.0
    todo = [U("a", fake("a", wait_for="b", burn=True)), U("b", fake("b", wait_for="a")),
            U("c", fake("c"), needs=["a", "b"]), U("d", fake("d", make=False)),
            U("e", fake("e"), needs=["d"])]
    costs = sched / "costs.csv"
    failed = rep.run_units(todo, sched, costs, jobs=2)
    check(failed == ["d"], f"scheduler: failed units {failed}, expected ['d'] (it makes no output)")
    for name in "abc":
        check((sched / f"{name}.done").is_file(), f"scheduler: unit {name} did not finish")
    check(not (sched / "e.start").exists(), "scheduler: unit e ran without its input")
    check((sched / "c.start").stat().st_mtime_ns >= max(
        (sched / f"{n}.done").stat().st_mtime_ns for n in "ab"), "scheduler: c started before its inputs")
    import csv as _csv
    cpu = {r["label"]: float(r["cpu_s"]) for r in _csv.DictReader(costs.open())}
    # a burns 0.3 s of its own CPU; b only polls and sleeps (python start-up ≈ 0.02–0.1 s).
    check(cpu.get("a", 0) >= 0.3 and cpu.get("b", 1) < cpu.get("a", 0) - 0.15,
          f"scheduler: per-unit CPU {cpu}")

    # The full plan priced with the priors only: an empty output root (no costs.csv).
    full = tmp / "plan_full.yaml"
    full.write_text((HERE / "plan_full.yaml").read_text().replace("out: out/paper", f"out: {tmp / 'fresh'}"))
    r = run([str(HERE / "reproduce.py"), "--plan", str(full), "--granwave", "/bin/true", "--list",
             "--no-docs"])
    # The summary line (a note on an absent measured record may come first).
    summary = [line for line in r.stdout.splitlines() if " ETA " in line]
    eta = summary[0].split("ETA ")[1].split(" CPU")[0] if r.returncode == 0 and summary else "?"
    hours = float(eta.split()[0]) * (1 if eta.endswith(" h") else 1 / 60) if eta != "?" else 99
    check(hours <= 8.0, f"full plan ETA with priors {eta}, expected ≤ 8 h")

    out = tmp / "out"
    state(out, "state_b1_e0.0011", 1, 0.0011, 0.065, 0.20)
    state(out, "state_b1_e0.0169", 1, 0.0169, 0.045, 0.13)
    doc = tmp / "doc" / "paper_reproduction.md"
    r = run([str(HERE / "findings.py"), "--out", str(out), "--record", str(tmp / "absent.dat"),
             "--doc", str(doc)])
    check(r.returncode == 0, f"findings.py exit {r.returncode}: {r.stderr}")
    text = doc.read_text()
    row = lambda k: next(l for l in text.splitlines() if l.startswith(f"| {k} |")).split(" | ")
    r4, r3 = row(4), row(3)
    check(r4[5] == "Not run" and r4[6].startswith("Reproduced (fall); collapse after cycling: not run"),
          f"finding 4 verdicts {r4[5:7]}")
    check("6.5 %" in r4[4] and "4.5 %" in r4[4] and "20.0 %" in r4[4] and "13.0 %" in r4[4],
          f"finding 4 numbers {r4[4]}")
    check(r3[6] == "Reproduced" and "0.900–0.900" in r3[4], f"finding 3 {r3[4:7]}")
    check("Not run: the record" in text, "absent record not reported")
    for k in (1, 2, 5):
        check(row(k)[5] == "Not run" and row(k)[6] == "Not run", f"finding {k} should be Not run")

    state(out, "state_b1_e0.0011", 1, 0.0011, 0.09, 0.20)
    run([str(HERE / "findings.py"), "--out", str(out), "--record", str(tmp / "absent.dat"),
         "--doc", str(doc)])
    check(doc.read_text().split("| 4 |")[1].split(" | ")[5].startswith("Not reproduced"),
          "finding 4 with P 9 % → 4.5 % should not reproduce")

    # far_end_check on a synthetic 11 × RV P impulse (h = 1 mm, L = 11 mm, v⁰ = 1000 m/s): the
    # direct peak at 500 m/s up to 8 mm; from 9 mm on the picked arrival is the reflection,
    # t = (2L − x)/v⁰: at 9 mm t = 13 µs, v = x/t = 692 m/s, +38 % against the 500 m/s before.
    spec = importlib.util.spec_from_file_location("findings", HERE / "findings.py")
    fnd = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(fnd)
    far = tmp / "far"
    col = far / "n1000" / "column" / "p_11_3signals"
    write_csv(col / "summary.csv", ["p_impulse_11_v0 [m/s]", "rv_height [m]"], [[1000.0, 1.0e-3]])
    t_of = lambda x: x / 500.0 if x < 9e-3 else (22e-3 - x) / 1000.0
    travel = [[x * 1e-3, t_of(x * 1e-3), x * 1e-3 / t_of(x * 1e-3)] for x in range(1, 11)]
    write_csv(col / "state_b1_e0.0011" / "p_impulse_11_travel.csv",
              ["distance [m]", "travel_time [s]", "velocity [m/s]"], travel)
    f = (fnd.far_end_check(fnd.Outputs(far), 1000) or {}).get("P", {})
    near = lambda a, b: a is not None and abs(a - b) < 1e-9  # one receiver is 1e-3 m
    check(near(f.get("jump"), 9e-3) and near(f.get("match"), 0.0) and f.get("receivers") == 2,
          f"far_end_check: jump {f.get('jump')} (expected 9e-3 m), match {f.get('match')} "
          f"(expected 0), receivers {f.get('receivers')} (expected 2)")
    # The direct peak all along (no reflection picked): no jump.
    write_csv(col / "state_b1_e0.0011" / "p_impulse_11_travel.csv",
              ["distance [m]", "travel_time [s]", "velocity [m/s]"],
              [[x * 1e-3, x * 1e-3 / 500.0, 500.0] for x in range(1, 11)])
    f = (fnd.far_end_check(fnd.Outputs(far), 1000) or {}).get("P", {})
    check(f.get("jump", 1) is None, f"far_end_check: a jump {f.get('jump')} on a smooth profile")

print("paper_scripts: " + ("ok" if not failures else f"{len(failures)} failures"))
sys.exit(1 if failures else 0)
