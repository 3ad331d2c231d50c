#!/usr/bin/env bash
# End-to-end `granwave forward` on the linear model (y = A θ, closed form): a GrainLearning
# parameter table (`!` header, text column, 3 rows) run through the case's forward model; the
# observables of both layouts equal A θ (computed here with awk), the GrainLearning layout reads
# back as an offline calibration (one command) with the same σ as the online filter would give,
# --resume reruns nothing, and bad input exits 2 with one line.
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
echo "forward: both layouts equal A θ, read back as an offline calibration, resume reruns nothing"
