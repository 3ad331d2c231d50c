#!/usr/bin/env bash
# End-to-end check of `granwave propagate` on a cheap setup: a 120-sphere RV made here, a
# 4-point strain path (3 branches), static probes on a coarse ξ grid at 2 states, and a
# hand-made final iteration of 3 samples of which one carries all the posterior weight.
#   test_propagate.sh GRANWAVE
# Checks: (1) every interval collapses onto the heavy sample, whose values equal those of an
# independent `granwave run` + `granwave probe` of a scene written here with its parameters
# (and differ from the other samples', so the check can fail); (2) a partial call (2 samples,
# one of them then unmarked as if killed mid-sample) resumed to 3 samples gives the same files
# as the one-go call and repeats only the unfinished samples; (3) bad input exits 2 with one
# line and writes nothing; (4) a changed probe case reruns only the probes on the kept stress
# paths; (5) a changed calibration sample is refused.
set -euo pipefail
granwave=$1
work=$(mktemp -d "${TMPDIR:-/tmp}/granwave_propagate.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work"

contact() {  # E μ k_m η_m
  cat <<EOF
material: {density: 2465.9, young_modulus: $1, poisson_ratio: 0.2}
contact:
  normal: hertz
  tangential: {model: mindlin, friction_angle: $2}
  rolling: {model: elastic_plastic, rolling_stiffness: $3, rolling_friction: $4}
  twisting: {model: elastic, twisting_stiffness: $3}
damping: {model: cundall, coefficient: 0.2}
timestep: {estimate: p_wave, fraction: 0.3}
neighbors: {skin: 4.0e-6}
EOF
}
{
  cat <<'EOF'
name: propagate_test_rv
seed: 3
packing:
  generate:
    count: 120
    solid_fraction: 0.3
    diameter: {distribution: lognormal, min: 40.0e-6, max: 80.0e-6, number_mean: 45.9e-6}
EOF
  contact 1.37e11 0.36 2.46e-6 0.4
  cat <<'EOF'
stages:
  - {stage: compress, target_stress: [5.0e6, 5.0e6, 5.0e6], strain_rate: 2.0e4, tolerance: 0.01,
     unbalanced_force: 1.0e-3, damping: 0.2, max_steps: 200000}
  - {stage: relax, unbalanced_force: 1.0e-5, damping: 0.9, max_steps: 100000}
  - {stage: checkpoint, name: rv}
output: {every: 0, snapshots: none}
EOF
} > rv.yaml
"$granwave" run rv.yaml --out rv > rv.log

# The "record": e_a 0 → 0.2 % → 0.1 % → 0.16 % (p, q in MPa; only e_a drives the path).
cat > record.dat <<'EOF'
# e_a p q n
0.0 5.0 0.0 0.44
0.002 6.0 0.5 0.44
0.001 5.5 0.3 0.44
0.0016 5.8 0.4 0.44
EOF
path_stage='stages:
  - stage: strain_path
    strain_file: record.dat
    strain_rate: 1.0e3
    straining_damping: 0.2
    relaxing_damping: 0.9
    unbalanced_force: 1.0e-5
    max_relax_steps: 100000'
{
  echo "name: propagate_test_path"
  echo "packing: {checkpoint: {file: rv/rv.h5}}"
  contact 1.37e11 0.36 2.46e-6 0.4
  echo "$path_stage"
  echo "output: {every: 0, snapshots: none}"
} > scene.yaml

mkdir -p cal/iter_000
cat > cal/case.yaml <<'EOF'
name: propagate_test
seed: 1
data: {file: record.dat, control: e_a, observables: [p, q, n], units: {p: MPa, q: MPa, n: "1"}}
parameters:
  - {name: young_modulus, lower: 0.7e11, upper: 2.1e11, unit: Pa}
  - {name: friction_angle, lower: 0.2, upper: 0.6, unit: rad}
  - {name: rolling_stiffness, lower: 1.0e-6, upper: 5.0e-6, unit: N·m/rad}
  - {name: rolling_friction, lower: 0.2, upper: 0.8, unit: "1"}
filter: {samples: 4}
model: {type: dem_oedometer, scene: scene.yaml}
EOF
echo "iteration [1],samples [1]" > cal/iterations.csv
echo "0,4" >> cal/iterations.csv
# Sample 1 carries all the weight; sample 3 failed (never chosen). Samples 0 and 2 differ from
# 1 by 30 % in E_c: their moduli differ by ≈ 10 %.
cat > cal/iter_000/samples.csv <<'EOF'
sample [1],young_modulus [Pa],friction_angle [rad],rolling_stiffness [N·m/rad],rolling_friction [1],ok [1],weight [1]
0,100000000000,0.3,2.0e-06,0.5,1,0
1,130000000000.12345,0.37917996817428051,1.0286708209087184e-06,0.53408797787331319,1,1
2,170000000000,0.45,3.0e-06,0.3,1,0
3,150000000000,0.4,2.0e-06,0.4,0,0
EOF
cat > probes.yaml <<'EOF'
name: propagate_test_probes
scene: unused.yaml            # propagate replaces scene and checkpoints per sample
checkpoints: [state_b1_e0.0011.h5, state_b3_e0.0013.h5]
threads: 1
relax: {unbalanced_force: 1.0e-6, damping: 0.7, max_steps: 200000}
static:
  modes: [axial_zz, shear_xz]
  magnitudes: {from: 1.0e-7, to: 1.0e-5, per_decade: 1}
  relax: {unbalanced_force: 1.0e-6, damping: 0.7, max_steps: 100000}
  plateau: {tolerance: 0.05, min_points: 2}
EOF

# (3) Bad input: one line, exit 2, no output folder.
expect_bad() {
  local rc=0
  "$granwave" propagate "$@" --out bad > bad.log 2>&1 || rc=$?
  [ "$rc" = 2 ] || { echo "expected exit 2 for '$*', got $rc"; cat bad.log; exit 1; }
  [ "$(wc -l < bad.log)" = 1 ] || { echo "expected one line for '$*'"; cat bad.log; exit 1; }
  [ ! -e bad ] || { echo "'$*' wrote output"; exit 1; }
  cat bad.log
}
expect_bad missing_dir probes.yaml
expect_bad cal probes.yaml --samples 0
expect_bad cal probes.yaml --samples 4   # only 3 successful samples
mkdir -p empty && cp cal/case.yaml empty/ && echo "iteration [1],samples [1]" > empty/iterations.csv
expect_bad empty probes.yaml

# (1) All weight on sample 1.
"$granwave" propagate cal probes.yaml --samples 3 --out full > full.log
grep -q "3 new samples, 0 probed again, 0 read back" full.log

# The independent path: sample 1's scene written here, run, probed.
{
  echo "name: propagate_test_path"
  echo "packing: {checkpoint: {file: rv/rv.h5}}"
  contact 130000000000.12345 0.37917996817428051 1.0286708209087184e-06 0.53408797787331319
  echo "$path_stage"
  echo "    checkpoints:"
  echo "      - {branch: 1, axial_strain: 0.0011, name: state_b1_e0.0011}"
  echo "      - {branch: 3, axial_strain: 0.0013, name: state_b3_e0.0013}"
  echo "output: {every: 0, snapshots: none}"
} > direct_scene.yaml
"$granwave" run direct_scene.yaml --out direct_run > direct_run.log
sed -e 's|^scene:.*|scene: direct_scene.yaml|' \
    -e 's|^checkpoints:.*|checkpoints: [direct_run/state_b1_e0.0011.h5, direct_run/state_b3_e0.0013.h5]|' \
    probes.yaml > direct_probes.yaml
"$granwave" probe direct_probes.yaml --out direct > direct.log

/usr/bin/python3 - <<'EOF'
import csv, math
def rows(path):
    with open(path) as f:
        r = list(csv.reader(f))
    names = [c.rsplit(" [", 1)[0] for c in r[0]]
    return [dict(zip(names, map(float, row))) for row in r[1:]]
direct = rows("direct/summary.csv")
prop = rows("full/propagation.csv")
values = rows("full/values.csv")
checked = 0
for name in ["p", "q", "axial_zz_modulus", "axial_zz_affine_modulus", "shear_xz_modulus",
             "shear_xz_affine_modulus", "axial_zz_velocity", "shear_xz_velocity"]:
    for k in range(2):
        ref = direct[k][name]
        if not math.isfinite(ref):
            continue  # no plateau found at this state: nothing to compare
        for s in ("_mean", "_q05", "_q95"):
            got = prop[k][name + s]
            # The same deterministic runs from the same decimal parameters: equal to round-off
            # of the CSV text (17 digits: exact); 1e-12 leaves room for nothing else.
            assert abs(got - ref) <= 1e-12 * abs(ref), (name, k, s, got, ref)
        others = [v[name] for v in values if v["state_index"] == k and v["sample"] != 1]
        others = [o for o in others if math.isfinite(o)]  # a sample may find no plateau
        # E_c 30 % away: moduli ≈ 10 %, p by the same path only ≈ 1e-3 or more apart.
        assert others and all(abs(o - ref) > 1e-4 * abs(ref) for o in others), (name, k, others, ref)
        checked += 1
assert checked >= 8, checked
print("interval collapse on the heavy sample: %d values equal to granwave probe's" % checked)
EOF

# (2) Partial run, then resume.
"$granwave" propagate cal probes.yaml --samples 2 --out part > part.log
grep -q "2 new samples, 0 probed again, 0 read back" part.log
rc=0; "$granwave" propagate cal probes.yaml --samples 3 --out part > again.log 2>&1 || rc=$?
[ "$rc" = 2 ] || { echo "a second call without --resume must be refused"; cat again.log; exit 1; }
rm part/samples/sample_00000/done.txt   # as if killed while sample 0 ran
"$granwave" propagate cal probes.yaml --samples 3 --out part --resume > resume.log
grep -q "2 new samples, 0 probed again, 1 read back" resume.log || { cat resume.log; exit 1; }
for f in propagation.csv values.csv; do
  diff "full/$f" "part/$f"
done
for s in sample_00000 sample_00001 sample_00002; do
  for st in state_b1_e0.0011 state_b3_e0.0013; do
    diff "full/samples/$s/probes/$st/static_axial_zz.csv" "part/samples/$s/probes/$st/static_axial_zz.csv"
    diff "full/samples/$s/probes/$st/static_shear_xz.csv" "part/samples/$s/probes/$st/static_shear_xz.csv"
  done
done
echo "propagate: resume after a partial call gives the same files"

# (4) A changed probe case (axial mode only) on the 2 kept stress paths: the resume reruns only the
# probes. Seen by the log and by modification times: nothing under run/ nor stress_path.txt is newer
# than a marker touched before the call, the probe files are; the axial results equal the
# one-go call's (same deterministic probe from the same checkpoints), the shear ones are gone.
sed -e 's|modes: \[axial_zz, shear_xz\]|modes: [axial_zz]|' probes.yaml > probes_axial.yaml
touch marker
"$granwave" propagate cal probes_axial.yaml --samples 2 --out part --resume > axial.log
grep -q "0 new samples, 2 probed again, 0 read back" axial.log || { cat axial.log; exit 1; }
newer=$(find part/samples/*/run part/samples/*/stress_path.txt -newer marker)
[ -z "$newer" ] || { echo "stress path rewritten: $newer"; exit 1; }
for s in sample_00000 sample_00001; do
  for st in state_b1_e0.0011 state_b3_e0.0013; do
    [ -n "$(find "part/samples/$s/probes/$st/static_axial_zz.csv" -newer marker)" ] || { echo "$s not probed again"; exit 1; }
    diff "full/samples/$s/probes/$st/static_axial_zz.csv" "part/samples/$s/probes/$st/static_axial_zz.csv"
    [ ! -e "part/samples/$s/probes/$st/static_shear_xz.csv" ] || { echo "$s: old shear probe kept"; exit 1; }
  done
done
"$granwave" propagate cal probes_axial.yaml --samples 2 --out part --resume > axial_again.log
grep -q "0 new samples, 0 probed again, 2 read back" axial_again.log || { cat axial_again.log; exit 1; }
echo "propagate: a changed probe case reruns the probes only"

# (5) A changed calibration sample (E_c of sample 0 one unit off) is refused: exit 2, one line,
# nothing written.
cp cal/iter_000/samples.csv samples.bak
sed -i 's/^0,100000000000,/0,100000000001,/' cal/iter_000/samples.csv
touch marker
rc=0; "$granwave" propagate cal probes_axial.yaml --samples 2 --out part --resume > changed.log 2>&1 || rc=$?
[ "$rc" = 2 ] && [ "$(wc -l < changed.log)" = 1 ] && grep -q "another calibration sample" changed.log ||
  { echo "a changed calibration sample must be refused (exit $rc)"; cat changed.log; exit 1; }
[ -z "$(find part -newer marker)" ] || { echo "the refused call wrote output"; exit 1; }
cat changed.log
cp samples.bak cal/iter_000/samples.csv
[ -f full/bands.png ] || echo "note: no bands.png (matplotlib missing?)"
