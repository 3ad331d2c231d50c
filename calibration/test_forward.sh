#!/usr/bin/env bash
# End-to-end `granwave forward` on the linear model (y = A θ, closed form): a GrainLearning
# parameter table (`!` header, text column, 3 rows) run through the case's forward model; the
# observables of both layouts equal A θ (computed here with awk), both layouts read back as
# offline calibrations (one command each) with the same σ, mean and CoV, --resume reruns nothing,
# bad input exits 2 with one line; then two rows of GrainLearning's oedometric table through the
# DEM adapter (both layouts identical, the rows' parameters reach the scene, k_r's unit kept).
#   test_forward.sh GRANWAVE
set -euo pipefail
granwave=$1
work=$(mktemp -d "${TMPDIR:-/tmp}/granwave_forward.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work"
cat > data.txt <<'DATA'
x y z
0 1.10 0.52
1 0.80 1.51
DATA
cat > case.yaml <<'CASE'
name: fwd
threads: 1
data: {file: data.txt, control: x, observables: [y, z], units: {y: "1", z: "1"}, covariance_factors: {y: 1, z: 1}}
parameters:
  - {name: a, lower: 0.0, upper: 2.0}
  - {name: b, lower: 0.0, upper: 2.0, column: b_nano, table_factor: 1.0e-9}
model: {type: linear, matrix: [[1.0, 0.1], [0.5, 0.0], [0.8, 0.0], [0.0, 1.5]]}
CASE
cat > smcTable0.txt <<'TABLE'
!OMP_NUM_THREADS description key a b_nano
 1 Iter0_Sample0         0     5.0000000000e-01     3.3333333333e+08
 1 Iter0_Sample1         1     2.5000000000e-01     6.6666666667e+08
 1 Iter0_Sample2         2     1.2500000000e+00     1.2000000000e+09
TABLE
"$granwave" forward case.yaml smcTable0.txt --out fwd > fwd.log
cat fwd.log
grep -q "3 rows of smcTable0.txt, 3 run, 0 read back, 0 failed" fwd.log
# y_0 = a + 0.1 b, z_0 = 0.5 a, y_1 = 0.8 a, z_1 = 1.5 b with b = b_nano × 1e-9.
check() {  # file, a, b: compares rows 2, 3 of a granwave or GrainLearning run file to A θ
  awk -v a="$2" -v b="$3" 'NR == 2 { e = ($2 - (a + 0.1 * b))^2 + ($3 - 0.5 * a)^2 }
    NR == 3 { e += ($2 - 0.8 * a)^2 + ($3 - 1.5 * b)^2 }
    END { if (e > 1e-28) { print FILENAME ": off by " e; exit 1 } }' "$1"
}
rows=("0.5 0.33333333333" "0.25 0.66666666667" "1.25 1.2")
for i in 0 1 2; do
  check "fwd/run_$i.txt" ${rows[$i]}
  check "fwd/grainlearning/iter0/fwd_Iter0_Sample${i}_sim.txt" ${rows[$i]}
done
[ -f fwd/grainlearning/iter0/fwd_Iter0_Samples.txt ] && [ -f fwd/grainlearning/iter0/fwd_Iter0_sim.npy ]
# Resume: nothing rerun.
"$granwave" forward case.yaml smcTable0.txt --out fwd --resume | grep -q "0 run, 3 read back"
# The GrainLearning layout as an offline calibration, and granwave's own layout: the same σ.
for layout in "grainlearning/iter0/fwd_Iter0_Samples.txt fwd/grainlearning/iter0/fwd_Iter0_Sample{sample}_sim.txt" \
              "smcTable0.txt fwd/run_{index}.txt"; do
  set -- $layout
  sed -e "s|model: .*|model: {type: offline, parameter_table: ${1/grainlearning/fwd\/grainlearning}, observables: \"$2\"}|" \
      case.yaml > offline.yaml
  sed -i 's/name: fwd/name: fwd_offline/' offline.yaml
  echo "filter: {target_ess: 0.5}" >> offline.yaml   # reachable for N = 3: a real σ search
  "$granwave" calibrate offline.yaml --out "cal_${1//\//_}" > cal.log
  grep -A2 "offline iteration 0" cal.log | sed 's/.*sigma//' | tr '\n' ' ' >> sigmas.txt
  echo >> sigmas.txt
done
cat sigmas.txt
[ "$(sort -u sigmas.txt | wc -l)" = 1 ] || { echo "the two layouts gave different σ"; exit 1; }
[ -f "cal_grainlearning_iter0_fwd_Iter0_Samples.txt/provenance.yaml" ]
grep -q "sha256: " "cal_grainlearning_iter0_fwd_Iter0_Samples.txt/provenance.yaml"
# Bad input: exit 2, one line.
set +e
"$granwave" forward case.yaml missing.txt --out bad > bad.log 2>&1
status=$?
set -e
[ $status = 2 ] && [ "$(wc -l < bad.log)" = 1 ] || { echo "expected exit 2 and one line, got $status:"; cat bad.log; exit 1; }
# The DEM forward model (dem_oedometer) on the first two rows of GrainLearning's oedometric table
# (k_r in nN·m/rad): a 120-sphere RV and a 4-point record made here (as test_propagate.sh);
# ≈ 7 s CPU, 20 s wall on the loaded 2-core machine.
contact() {  # E μ k_m η_m
  printf '%s\n' "material: {density: 2465.9, young_modulus: $1, poisson_ratio: 0.2}" "contact:" "  normal: hertz" \
    "  tangential: {model: mindlin, friction_angle: $2}" \
    "  rolling: {model: elastic_plastic, rolling_stiffness: $3, rolling_friction: $4}" \
    "  twisting: {model: elastic, twisting_stiffness: $3}" "damping: {model: cundall, coefficient: 0.2}" \
    "timestep: {estimate: p_wave, fraction: 0.3}" "neighbors: {skin: 4.0e-6}"
}
{
  printf '%s\n' "name: forward_test_rv" "seed: 3" "packing:" "  generate:" "    count: 120" "    solid_fraction: 0.3" \
    "    diameter: {distribution: lognormal, min: 40.0e-6, max: 80.0e-6, number_mean: 45.9e-6}"
  contact 1.37e11 0.36 2.46e-6 0.4
  printf '%s\n' "stages:" \
    "  - {stage: compress, target_stress: [5.0e6, 5.0e6, 5.0e6], strain_rate: 2.0e4, tolerance: 0.01," \
    "     unbalanced_force: 1.0e-3, damping: 0.2, max_steps: 200000}" \
    "  - {stage: relax, unbalanced_force: 1.0e-5, damping: 0.9, max_steps: 100000}" \
    "  - {stage: checkpoint, name: rv}" "output: {every: 0, snapshots: none}"
} > rv.yaml
"$granwave" run rv.yaml --out rv > rv.log
printf '%s\n' "# e_a p q n" "0.0 5.0 0.0 0.44" "0.002 6.0 0.5 0.44" "0.001 5.5 0.3 0.44" "0.0016 5.8 0.4 0.44" > record.dat
{
  echo "name: forward_test_path"
  echo "packing: {checkpoint: {file: rv/rv.h5}}"
  contact 1.37e11 0.36 2.46e-6 0.4
  printf '%s\n' "stages:" "  - {stage: strain_path, strain_file: record.dat, strain_rate: 1.0e3, straining_damping: 0.2," \
    "     relaxing_damping: 0.9, unbalanced_force: 1.0e-5, max_relax_steps: 100000}" "output: {every: 0, snapshots: none}"
} > scene.yaml
cat > dem.yaml <<'CASE'
name: dem
threads: 1
data: {file: record.dat, control: e_a, observables: [p, q, n], units: {p: MPa, q: MPa, n: "1"}}
parameters:
  - {name: young_modulus, lower: 1.0e11, upper: 2.0e11, unit: Pa, column: E}
  - {name: friction_angle, lower: 0.3, upper: 0.5, unit: rad, column: mu}
  - {name: rolling_stiffness, lower: 0.0, upper: 1.0e-5, unit: N·m/rad, column: k_r, table_factor: 1.0e-9}
  - {name: rolling_friction, lower: 0.1, upper: 0.5, column: mu_r}
model: {type: dem_oedometer, scene: scene.yaml}
CASE
cat > oedo_table.txt <<'TABLE'
!OMP_NUM_THREADS description key E mu k_r mu_r
 8 Iter0_Sample000         0     1.5000000000e+11     4.3333000000e-01     8.0000000000e+03     4.4286000000e-01
 8 Iter0_Sample001         1     1.2500000000e+11     3.6667000000e-01     6.0000000000e+03     3.8571000000e-01
TABLE
"$granwave" forward dem.yaml oedo_table.txt --out dem > dem.log
cat dem.log
grep -q "2 rows of oedo_table.txt, 2 run, 0 read back, 0 failed" dem.log
for i in 0 1; do
  diff "dem/run_$i.txt" "dem/grainlearning/iter0/dem_Iter0_Sample${i}_sim.txt"
  [ "$(wc -l < "dem/run_$i.txt")" = 5 ]
done
# Different parameters, different stress paths (the table's rows reached the scene).
! diff -q dem/run_0.txt dem/run_1.txt > /dev/null
# k_r is written back in the table's unit (nN·m/rad): 8000 within the 2 roundings of × and ÷ 1e-9.
awk 'NR == 2 { if ($3 < 7999.999999 || $3 > 8000.000001) { print "k_r written as " $3; exit 1 } }' \
  dem/grainlearning/iter0/dem_Iter0_Sample0_param.txt
echo "forward: both layouts equal A θ, read back as an offline calibration, resume reruns nothing; DEM rows of a GrainLearning table run"
