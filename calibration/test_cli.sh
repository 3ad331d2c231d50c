#!/usr/bin/env bash
# End-to-end checks of `granwave calibrate` on the linear forward model (closed-form, cheap):
#   test_cli.sh mpi  GRANWAVE GRANWAVE_MPI  — 2 MPI ranks give bit-identical outputs to 1 process
#   test_cli.sh kill GRANWAVE               — SIGKILL mid-iteration, --resume: same outputs, no
#                                             finished run repeated
#   test_cli.sh mixed GRANWAVE              — mixed mode: iteration 0 read offline from the
#                                             GrainLearning layout the online call wrote, then own
#                                             iterations 1–3: bit-identical to the online call
# Exit 77 (ctest: skipped) when mpirun or granwave-mpi is absent.
set -euo pipefail
mode=$1
granwave=$2
if [ "$mode" = mpi ]; then
  mpi=$3
  if ! command -v mpirun > /dev/null; then echo "skipped: mpirun not found"; exit 77; fi
  if [ ! -x "$mpi" ]; then echo "skipped: $mpi not built (MPI not found by CMake)"; exit 77; fi
fi
work=$(mktemp -d "${TMPDIR:-/tmp}/granwave_calibration_cli_${mode}.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work"

# Two parameters, two observables at four points: y = A θ (A below), data A θ* + an offset, so
# that the posterior is a proper 2-d Gaussian inside the box.
cat > data.txt <<'DATA'
x y z
0 1.10 0.52
1 0.80 1.51
2 1.95 1.02
3 1.48 2.49
DATA
cat > case.yaml <<'CASE'
name: linear_check
seed: 7
threads: 1
data: {file: data.txt, control: x, observables: [y, z], units: {y: "1", z: "1"}, covariance_factors: {y: 1, z: 1}}
parameters:
  - {name: a, lower: 0.0, upper: 2.0}
  - {name: b, lower: 0.0, upper: 2.0}
filter: {samples: 40, target_ess: 0.3, max_iterations: 4, sigma_min: 1.0e-12, max_runs: 1000, mean_tolerance: 1.0e-12, cov_tolerance: 1.0e-12}
model:
  type: linear
  matrix: [[1.0, 0.1], [0.5, 0.0], [0.8, 0.0], [0.0, 1.5], [1.0, 1.0], [1.0, 0.0], [1.5, 0.0], [0.0, 2.5]]
CASE
total_runs=160   # 4 iterations × 40 samples (tolerances that cannot be met: all 4 iterations run)

# Every output that the filter computes: run files (hex floats), per-iteration tables (CSV).
compare() {
  diff -r "$1/runs" "$2/runs"
  diff "$1/iterations.csv" "$2/iterations.csv"
  for it in "$1"/iter_*/; do
    name=$(basename "$it")
    diff "$1/$name/samples.csv" "$2/$name/samples.csv"
    diff "$1/$name/observables.csv" "$2/$name/observables.csv"
  done
  [ "$(ls -d "$1"/iter_* | wc -l)" = 4 ] || { echo "expected 4 iterations in $1"; exit 1; }
}

"$granwave" calibrate case.yaml --out one > one.log
cat one.log
grep -q "4 iterations, $total_runs new runs, 0 read back" one.log

case $mode in
mpi)
  # Running as root in a container: OpenMPI refuses root and counts cores unless told otherwise.
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
  export OMPI_MCA_btl=self,vader OMPI_MCA_btl_vader_single_copy_mechanism=none
  mpirun -np 2 "$mpi" calibrate case.yaml --out two > two.log
  cat two.log
  # Rank 0 ran half of the samples (index mod 2): the runs were shared out.
  grep -q "4 iterations, $((total_runs / 2)) new runs on rank 0, 0 read back" two.log
  compare one two
  echo "2 MPI ranks: bit-identical to 1 process"
  ;;
kill)
  killed_after=57   # iteration 1 (the first GMM proposal), 17 of its 40 runs finished
  set +e
  GRANWAVE_CALIBRATE_KILL_AFTER_RUNS=$killed_after "$granwave" calibrate case.yaml --out resumed > killed.log 2>&1
  status=$?
  set -e
  [ $status = 137 ] || { echo "expected SIGKILL (137), got $status"; cat killed.log; exit 1; }
  finished=$(find resumed/runs -name 'run_*.txt' | wc -l)
  [ "$finished" = $killed_after ] || { echo "expected $killed_after run files, found $finished"; exit 1; }
  [ "$(tail -n +2 resumed/iterations.csv | wc -l)" = 1 ] || { echo "expected iteration 0 only"; exit 1; }
  # Without --resume the earlier runs are protected.
  if "$granwave" calibrate case.yaml --out resumed > refused.log 2>&1; then echo "rerun without --resume accepted"; exit 1; fi
  grep -q "pass --resume" refused.log
  "$granwave" calibrate case.yaml --out resumed --resume > resume.log
  cat resume.log
  grep -q "4 iterations, $((total_runs - killed_after)) new runs, $killed_after read back" resume.log
  compare one resumed
  echo "killed after $killed_after runs and resumed: identical, no finished run repeated"
  ;;
mixed)
  # The online call's iteration 0 as a foreign ensemble (its GrainLearning layout), continued by
  # the linear model: the same proposal fit, seeds and runs, so the same files from iteration 1 on.
  sed -e 's/^name: linear_check/name: linear_mixed/' -e '/^model:/,$d' case.yaml > mixed.yaml
  matrix=$(grep 'matrix:' case.yaml)
  cat >> mixed.yaml <<MIXED
model:
  type: offline
  continue: linear
$matrix
  iterations:
    - {parameter_table: one/grainlearning/iter0/linear_check_Iter0_Samples.txt,
       observables: "one/grainlearning/iter0/linear_check_Iter0_Sample{sample}_sim.txt"}
MIXED
  "$granwave" calibrate mixed.yaml --out mixed > mixed.log
  cat mixed.log
  grep -q "4 iterations, $((total_runs - 40)) new runs, 0 read back" mixed.log
  diff one/iterations.csv mixed/iterations.csv
  for it in 1 2 3; do
    diff one/iter_00$it/samples.csv mixed/iter_00$it/samples.csv
    diff -r one/runs/iter_00$it mixed/runs/iter_00$it
  done
  diff one/iter_000/samples.csv mixed/iter_000/samples.csv
  grep -q "proposal: none" mixed/provenance.yaml
  echo "mixed mode (offline iteration 0, own iterations 1-3): identical to the online calibration"
  ;;
*) echo "unknown mode $mode"; exit 2 ;;
esac
