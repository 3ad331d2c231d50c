#!/usr/bin/env bash
# The probe pipeline's numbers against committed reference tables (probes/golden/), so that a
# change of the code that is not meant to change results (a move, a refactoring) is seen:
#   test_probe_golden.sh GRANWAVE GOLDEN_DIR [--write]
# A 120-sphere RV made here (as in test_probe_cli.sh) is probed with static probes (M_z, G_xz),
# P and S impulses (dispersion, vDOS) and a cosine (time domain) on 3 × RV columns. Every number
# of summary.csv except wall times and cost fractions, and every number of the dispersion and
# travel tables, must equal the reference as text (17 significant digits: bit for bit). The
# references were written by the generic Release build (the one `make test` builds); other
# builds (-march=native, sanitizers) may round differently, so this test carries the label
# `golden`, not `unit`. --write replaces the references after an intended change.
set -euo pipefail
granwave=$1
here=$(cd "$(dirname "$0")" && pwd)
golden=$(cd "$2" && pwd)
write=${3:-}
work=$(mktemp -d "${TMPDIR:-/tmp}/granwave_probe_golden.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work"

cp "$here/test_rv120.yaml" rv.yaml
"$granwave" run rv.yaml --out rv > rv.log
cat > probes.yaml <<'EOF'
name: golden
scene: rv.yaml
checkpoints: [rv/rv.h5]
relax: {unbalanced_force: 1.0e-7, damping: 0.7, max_steps: 200000}
static:
  modes: [axial_zz, shear_xz]
  magnitudes: {from: 1.0e-6, to: 1.0e-5, per_decade: 1}
  relax: {unbalanced_force: 1.0e-6, damping: 0.7, max_steps: 100000}
dynamic:
  - {name: p_impulse, copies: 3, signal: {shape: impulse, polarisation: P}, analyses: [dispersion, vdos]}
  - {name: s_impulse, copies: 3, signal: {shape: impulse, polarisation: S}, analyses: [dispersion]}
  - {name: p_cosine, copies: 3, signal: {shape: cosine, frequency: 3.8e5, polarisation: P},
     analyses: [time_domain]}
EOF
"$granwave" probe probes.yaml --out out > probe.log

# The tables compared: the summary without times, the state's dispersion and travel tables.
tables=(summary.csv rv/p_impulse_dispersion.csv rv/s_impulse_dispersion.csv rv/p_cosine_travel.csv
        rv/static_axial_zz.csv rv/static_shear_xz.csv)
/usr/bin/python3 - "$golden" "$write" "${tables[@]}" <<'EOF'
import csv, os, re, sys
golden, write, tables = sys.argv[1], sys.argv[2] == "--write", sys.argv[3:]
timing = re.compile(r"(_s|_cost_fraction) \[")  # wall and CPU times [s], cost fractions
def kept(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    keep = [i for i, c in enumerate(rows[0]) if not timing.search(c)]
    return [[r[i] for i in keep] for r in rows]
bad = 0
for t in tables:
    got = kept(os.path.join("out", t))
    ref_file = os.path.join(golden, t.replace("/", "__"))
    if write:
        with open(ref_file, "w", newline="") as f:
            csv.writer(f, lineterminator="\n").writerows(got)
        continue
    with open(ref_file) as f:
        ref = list(csv.reader(f))
    if ref[0] != got[0]:
        print("%s: columns differ:\n  reference %s\n  now       %s" % (t, ref[0], got[0])); bad += 1; continue
    if len(ref) != len(got):
        print("%s: %d rows, reference %d" % (t, len(got) - 1, len(ref) - 1)); bad += 1; continue
    for r, (a, b) in enumerate(zip(ref[1:], got[1:])):
        for c, (x, y) in enumerate(zip(a, b)):
            if x != y:
                print("%s row %d %s: %s, reference %s" % (t, r + 1, ref[0][c], y, x)); bad += 1
print(("wrote %d reference tables" % len(tables)) if write else
      "%d tables: %s" % (len(tables), "equal to the references" if not bad else "%d differences" % bad))
sys.exit(1 if bad else 0)
EOF
