#!/usr/bin/env bash
# The bad-input corpus: each entry runs granwave on a malformed input and checks the exit code,
# the one-line error message (an extended regex) and that the working folder holds exactly the
# files it held before (nothing half-written; the output folder's .granwave.lock excepted).
# Usage: run_corpus.sh GRANWAVE SOURCE_DIR. Exit 77 (ctest: skipped) without /usr/bin/python3 +
# h5py, which damage the checkpoints.
set -u
granwave=$(realpath "$1")
source_dir=$(realpath "$2")
here=$source_dir/tests/bad_inputs
/usr/bin/python3 -c "import h5py" 2> /dev/null || { echo "skipped: /usr/bin/python3 with h5py needed"; exit 77; }
work=$(mktemp -d)
trap 'chmod -R u+w "$work"; rm -rf "$work"' EXIT
cd "$work" || exit 1

failures=0
entries=0
# Files (with checksums) under the working folder, the lock files left out.
snapshot() { find . -type f ! -name .granwave.lock ! -name 'expect_*.log' -print0 | sort -z | xargs -0 -r md5sum; }

# expect CODE PATTERN ARGS...: granwave ARGS exits with CODE, stderr has exactly one line starting
# "granwave: error:" (or "granwave: stability guard" for code 3) and it matches PATTERN, and
# the files are as before.
expect() {
  local code=$1 pattern=$2
  shift 2
  entries=$((entries + 1))
  local before after rc
  before=$(snapshot)
  "$granwave" "$@" > expect_out.log 2> expect_err.log
  rc=$?
  after=$(snapshot)
  local errors
  errors=$(grep -E '^granwave: (error|stability guard)' expect_err.log)
  local why=""
  [ "$rc" -eq "$code" ] || why="exit $rc, expected $code"
  [ -z "$why" ] && [ "$(printf '%s\n' "$errors" | grep -c .)" -ne 1 ] && why="not exactly one error line"
  [ -z "$why" ] && ! printf '%s\n' "$errors" | grep -Eq -- "$pattern" && why="message does not match /$pattern/"
  [ -z "$why" ] && [ "$before" != "$after" ] && why="files changed: $(diff <(echo "$before") <(echo "$after") | head -5 | tr '\n' ' ')"
  if [ -n "$why" ]; then
    failures=$((failures + 1))
    echo "FAIL [$*]: $why"
    sed 's/^/    stderr: /' expect_err.log | head -5
  else
    echo "ok   [$*] -> $rc: $errors"
  fi
}

# ---- a valid checkpoint to damage, and the scene that wrote it -------------------------------
cp "$here/tiny.yaml" tiny.yaml
"$granwave" run tiny.yaml --out made > made.log 2>&1 || { echo "cannot run tiny.yaml"; cat made.log; exit 1; }
mkdir -p inputs && cp made/state.h5 inputs/good.h5 && rm -rf made made.log
from_checkpoint() {  # a scene starting from checkpoint $1, written to $2
  sed -e "s|^packing:|packing: {checkpoint: {file: $1}}\nold_packing:|" tiny.yaml |
    awk '/^old_packing:/{skip=1; next} skip && /^  /{next} {skip=0; print}' > "$2"
}
for kind in offset offset_decreasing contact_of contact_j shift cell_zero cell_nan cell_thin zero_particles \
            radius_negative mass_zero velocity_huge position_nan fingerprint_other; do
  /usr/bin/python3 "$here/damage.py" inputs/good.h5 "inputs/$kind.h5" "$kind" || exit 1
  from_checkpoint "inputs/$kind.h5" "inputs/from_$kind.yaml"
done
printf 'not an HDF5 file\n' > inputs/garbage.h5
from_checkpoint inputs/garbage.h5 inputs/from_garbage.yaml
from_checkpoint inputs/good.h5 inputs/from_good.yaml

# ---- commands and their options --------------------------------------------------------------
expect 2 "unknown command 'frobnicate'" frobnicate
expect 2 "unknown command '--bogus'" --bogus
expect 2 "expected one case file" run
expect 2 "unknown option '--bogus'" run tiny.yaml --bogus
expect 2 "option '--out' needs a value" run tiny.yaml --out
expect 2 "missing.yaml" run missing.yaml
expect 2 "option '--steps': expected an integer >= 1, got 'abc'" bench --steps abc
expect 2 "option '--steps': expected an integer >= 1, got '-5'" bench --steps -5
expect 2 "option '--steps': expected an integer >= 1, got '1e3'" bench --steps 1e3
expect 2 "unknown check 'nope'" verify --only nope
expect 2 "unknown option '--bogus'" verify --bogus
expect 2 "option '--only' needs a value" verify --only
expect 2 "expected one" probe
expect 2 "missing_probes.yaml" probe missing_probes.yaml
expect 2 "unknown option '--bogus'" probe x.yaml --bogus
expect 2 "expected one case file" calibrate
expect 2 "missing_case.yaml" calibrate missing_case.yaml
expect 2 "unknown option '--bogus'" calibrate x.yaml --bogus
expect 2 "expected CALIBRATION_DIR PROBES.yaml" propagate
expect 2 "--samples: expected an integer >= 1, got 'x'" propagate a b --samples x
expect 2 "unknown option '--bogus'" propagate a b --bogus

# ---- case files (scene YAML) -----------------------------------------------------------------
sed 's/^name: tiny /name: ..\/..\/x /' tiny.yaml > inputs/name_dotdot.yaml
expect 2 "key 'name'.*plain file name.*'\.\./\.\./x'" run inputs/name_dotdot.yaml
sed 's/^name: tiny /name: a\/b /' tiny.yaml > inputs/name_slash.yaml
expect 2 "key 'name'.*plain file name" run inputs/name_slash.yaml
sed 's/^name: tiny /name: ".." /' tiny.yaml > inputs/name_dots.yaml
expect 2 "key 'name'.*plain file name" run inputs/name_dots.yaml
sed 's/count: 40 /count: 1e12 /' tiny.yaml > inputs/count_huge.yaml
expect 2 "packing.generate.count.*1000000000000 particles need about 2.3e\+06 GB" run inputs/count_huge.yaml
sed 's/count: 40 /count: abc /' tiny.yaml > inputs/count_text.yaml
expect 2 "packing.generate.count.*expected an integer, got 'abc'" run inputs/count_text.yaml
sed 's/^seed: 3 /sede: 3 /' tiny.yaml > inputs/unknown_key.yaml
expect 2 "sede" run inputs/unknown_key.yaml
printf 'name: [unclosed\nseed: 3\n' > inputs/malformed.yaml
expect 2 "malformed.yaml" run inputs/malformed.yaml

# ---- packing text (packing.import) -----------------------------------------------------------
import_case() {  # a scene importing packing file $1, written to $2
  sed -e "s|^packing:|packing: {import: {file: $1}}\nold_packing:|" tiny.yaml |
    awk '/^old_packing:/{skip=1; next} skip && /^  /{next} {skip=0; print}' > "$2"
}
cell='1e-3 0 0\n0 1e-3 0\n0 0 1e-3\n'
printf "$cell"'1e-4 1e-4 1e-4 2.5e-5\n1.3e-4 1e-4 1e-4 2.5e-5\n' > inputs/overlap40.txt   # 40 % of R
import_case inputs/overlap40.txt inputs/import_overlap40.yaml
expect 2 "overlap40.txt:5: sphere overlaps the sphere at line 4 by 2e-05 m, more than max_overlap 0.05" run inputs/import_overlap40.yaml
printf "$cell"'1e-4 1e-4 1e-4 2.5e-5\n1e6 1e-4 1e-4 2.5e-5\n' > inputs/far.txt          # 1e9 cell lengths away
import_case inputs/far.txt inputs/import_far.yaml
expect 2 "far.txt:5: sphere at 1e\+09 cell lengths from the cell, beyond the bound 1000" run inputs/import_far.yaml
printf "$cell"'1e-4 nan 1e-4 2.5e-5\n' > inputs/nan.txt
import_case inputs/nan.txt inputs/import_nan.yaml
expect 2 "nan.txt:4: column 2: non-finite value 'nan'" run inputs/import_nan.yaml
printf "$cell"'1e-4 1e-4 2.5e-5\n' > inputs/columns.txt
import_case inputs/columns.txt inputs/import_columns.yaml
expect 2 "columns.txt:4: expected 4 columns" run inputs/import_columns.yaml
printf "$cell"'1e-4 1e-4 1e-4 -2.5e-5\n' > inputs/radius.txt
import_case inputs/radius.txt inputs/import_radius.yaml
expect 2 "radius.txt:4: radius must be > 0" run inputs/import_radius.yaml

# ---- checkpoints (run from a checkpoint, probe) ----------------------------------------------
expect 2 "dataset '/neighbors/offset' index 3: value 1073741824" run inputs/from_offset.yaml
expect 2 "dataset '/neighbors/offset' index 5: value 0: offsets must not decrease" run inputs/from_offset_decreasing.yaml
expect 2 "dataset '/neighbors/contact_of' index 0: value -7" run inputs/from_contact_of.yaml
expect 2 "dataset '/contacts/j' index 0: value 1000000" run inputs/from_contact_j.yaml
expect 2 "dataset '/contacts/shift' index 0: value 1073741824" run inputs/from_shift.yaml
expect 2 "dataset '/cell/h' index 0: value det h = 0 m\^3: the cell must have a positive volume" run inputs/from_cell_zero.yaml
expect 2 "dataset '/cell/h' index 4: value nan m: not finite" run inputs/from_cell_nan.yaml
expect 2 "dataset '/cell/h' index 2: value perpendicular width .* below 1 x the largest radius" run inputs/from_cell_thin.yaml
expect 2 "dataset '/particles/position': length 0: a state needs at least one particle" run inputs/from_zero_particles.yaml
expect 2 "dataset '/particles/radius' index 4: value -2e-05 m: must be finite and > 0" run inputs/from_radius_negative.yaml
expect 2 "dataset '/particles/mass' index 2: value 0 kg" run inputs/from_mass_zero.yaml
expect 2 "dataset '/particles/velocity' index 6: value \|v\| = 1e\+200 m/s: above the physical limit 1e\+05 m/s" run inputs/from_velocity_huge.yaml
expect 2 "dataset '/particles/position' index 1: value \(.*nan\) m: not finite" run inputs/from_position_nan.yaml
expect 2 "garbage.h5' is not an HDF5 file" run inputs/from_garbage.yaml
cat > inputs/probes_offset.yaml <<PROBE
name: probes_offset
scene: tiny.yaml
checkpoints: [inputs/offset.h5]
static: {modes: [axial_zz], magnitudes: {from: 1.0e-6, to: 1.0e-6, per_decade: 1}}
PROBE
expect 2 "checkpoints\[0\].*dataset '/neighbors/offset' index 3" probe inputs/probes_offset.yaml --out probes_out
sed 's/offset.h5/cell_nan.h5/; s/probes_offset/probes_cell/' inputs/probes_offset.yaml > inputs/probes_cell.yaml
expect 2 "checkpoints\[0\].*dataset '/cell/h' index 4" probe inputs/probes_cell.yaml --out probes_out
sed 's/offset.h5/garbage.h5/; s/probes_offset/probes_garbage/' inputs/probes_offset.yaml > inputs/probes_garbage.yaml
expect 2 "checkpoints\[0\].*not an HDF5 file" probe inputs/probes_garbage.yaml --out probes_out

# ---- resume ----------------------------------------------------------------------------------
"$granwave" run tiny.yaml --out resumed > /dev/null 2>&1 || { echo "cannot run tiny.yaml"; exit 1; }
printf 'garbage\n' > resumed/resume/stage.txt
expect 2 "stage.txt: line 1: value 'garbage'.*resume marker is damaged" run tiny.yaml --out resumed --resume
printf '99\n' > resumed/resume/stage.txt
expect 2 "stage.txt: line 1: value '99': stage 99 is beyond the 3 stages" run tiny.yaml --out resumed --resume
printf '1 steps 5 pass 0\n' > resumed/resume/stage.txt
expect 2 "stage.txt: line 1: .*resume marker is damaged" run tiny.yaml --out resumed --resume
printf '1\n' > resumed/resume/stage.txt
sed 's/max_steps: 300 /max_steps: 301 /' tiny.yaml > inputs/tiny_changed.yaml
expect 2 "resume/state.h5: key 'scene_fingerprint': [0-9a-f]{16} \(scene 'tiny'\) differs from [0-9a-f]{16}" \
  run inputs/tiny_changed.yaml --out resumed --resume
cp inputs/fingerprint_other.h5 resumed/resume/state.h5
expect 2 "key 'scene_fingerprint': 0123456789abcdef" run tiny.yaml --out resumed --resume

# ---- output folders --------------------------------------------------------------------------
printf 'a file\n' > a_file
expect 2 "--out 'a_file': 'a_file' is a file, not a folder" run tiny.yaml --out a_file
expect 2 "--out 'a_file/sub': 'a_file' is a file, not a folder" run tiny.yaml --out a_file/sub
if [ "$(id -u)" -ne 0 ]; then
  mkdir read_only && chmod 555 read_only
  expect 2 "--out 'read_only/x': cannot create the folder" run tiny.yaml --out read_only/x
else
  echo "note: read-only folder entry skipped (root ignores permissions)"
fi

# ---- calibration data ------------------------------------------------------------------------
cat > inputs/calibration.yaml <<CAL
name: cal
data: {file: inputs/obs.txt, control: x, observables: [y], units: {y: "1"}, covariance_factors: {y: 1}}
parameters:
  - {name: a, lower: 0.0, upper: 2.0}
filter: {samples: 8, max_iterations: 1}
model: {type: linear, matrix: [[1.0], [2.0]]}
CAL
printf 'x y\n0 1\n1 nan\n' > inputs/obs.txt
expect 2 "obs.txt:3: column 2 \(y\): not a finite number: 'nan'" calibrate inputs/calibration.yaml --out cal_out
printf 'x y\n0 1\n1 inf\n' > inputs/obs.txt
expect 2 "obs.txt:3: column 2 \(y\): not a finite number: 'inf'" calibrate inputs/calibration.yaml --out cal_out
printf 'x y\n0 1\n1\n' > inputs/obs.txt
expect 2 "obs.txt:3: row 2 has 1 values, header has 2" calibrate inputs/calibration.yaml --out cal_out
rm inputs/obs.txt
expect 2 "calibration.yaml: key 'data.file': no such file 'inputs/obs.txt'" calibrate inputs/calibration.yaml --out cal_out

# ---- no shell: hostile names reach the plot scripts as plain arguments ------------------------
# The scene name and the output folder carry a quote, $(...), `...`, ';', spaces, a newline and
# non-ASCII; through a shell any of them would run `touch INJECTED` or break the plot call.
hostile=$'it\'s $(touch INJECTED) `touch INJECTED`; touch INJECTED \n ünï 粒子'
sed "s/^name: tiny /name: \"it's \$(touch INJECTED); ü\" /" tiny.yaml > inputs/hostile_name.yaml
entries=$((entries + 1))
if "$granwave" run inputs/hostile_name.yaml --out "out/$hostile" > hostile.log 2>&1 &&
   [ -s "out/$hostile/timeseries.png" ] && [ -z "$(find . -name INJECTED)" ]; then
  echo "ok   hostile name and --out: exit 0, timeseries.png written, nothing injected"
else
  failures=$((failures + 1))
  echo "FAIL hostile name and --out: $(tail -3 hostile.log); injected: $(find . -name INJECTED)"
fi

echo "$entries entries, $failures failed"
[ "$failures" -eq 0 ]
