#!/usr/bin/env bash
# End-to-end check of `granwave probe` on a 120-sphere RV made here (about 10 s):
#   test_probe_cli.sh GRANWAVE
# (1) a P impulse on a 3 × RV column passes the no-signal control (free-particle speed below
#     1e-2 × the source's peak speed, SCIENCE §6) and gives a positive v⁰; a cosine at 0.9 × the
#     mean overlap opens or closes contacts and is reported with the count on one warning line;
# (2) a missing checkpoint, a checkpoint of another scene, N = 0 copies and a frequency above the
#     Nyquist frequency of the time step each exit 2 with one error line naming the file and key,
#     and write no output folder;
# (3) a probe into a folder another process holds exits 2.
set -euo pipefail
granwave=$1
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/granwave_probe_cli.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work"

cp "$here/test_rv120.yaml" rv.yaml
"$granwave" run rv.yaml --out rv > rv.log
sed 's/^name: probe_test_rv/name: other_scene/' rv.yaml > other.yaml

fail() { echo "FAIL: $*" >&2; exit 1; }

# (1) a good case
cat > good.yaml <<'EOF'
name: good
scene: rv.yaml
checkpoints: [rv/rv.h5]
dynamic:
  - {name: p3, copies: 3, signal: {shape: impulse, polarisation: P}, analyses: [dispersion]}
  - {name: big, copies: 3, signal: {shape: cosine, frequency: 3.8e5, polarisation: P, amplitude: 0.9},
     analyses: [time_domain]}
EOF
"$granwave" probe good.yaml --out good > good.log 2> good.err || fail "good case exited $?: $(cat good.err)"
# The column of one summary.csv row by its name (units in brackets after it).
column() {
  awk -F, -v name="$1" 'NR == 1 { for (i = 1; i <= NF; ++i) if (index($i, name " [") == 1) c = i }
                        NR == 2 && c { print $c }' good/summary.csv
}
ratio=$(column p3_rest_ratio)
v0=$(column p3_v0)
[[ -n $ratio && -n $v0 ]] || fail "summary.csv lacks p3_rest_ratio or p3_v0"
awk -v r="$ratio" 'BEGIN { exit !(r >= 0 && r < 1e-2) }' || fail "no-signal control ratio $ratio"
# v⁰ of a 5 MPa glass packing: between the S speed and c of glass (~6000 m/s); a broken fit or
# unit gives 0, NaN or orders of magnitude off.
awk -v v="$v0" 'BEGIN { exit !(v > 300 && v < 6000) }' || fail "v0 $v0 m/s"
[[ $(grep -c 'warning: rv: big: [0-9]* of [0-9]* contacts opened or closed during the probe, [0-9]* without signal' good.err) == 1 ]] ||
  fail "no warning with the count of changed contacts: $(cat good.err)"
grep -q 'warning: rv: p3:' good.err && fail "the small impulse was reported as nonlinear"

# (2) bad input: exit 2, one line naming file and key, no output folder
expect_error() {  # name pattern, the case on stdin
  cat > "$1.yaml"
  set +e
  "$granwave" probe "$1.yaml" --out "out_$1" > /dev/null 2> "$1.err"
  local rc=$?
  set -e
  [[ $rc == 2 ]] || fail "$1: exit $rc, expected 2: $(cat "$1.err")"
  [[ $(wc -l < "$1.err") == 1 ]] || fail "$1: not one line: $(cat "$1.err")"
  grep -q -- "$2" "$1.err" || fail "$1: '$(cat "$1.err")' does not match '$2'"
  [[ ! -e "out_$1" ]] || fail "$1: wrote an output folder"
}
probe='dynamic:
  - {name: p3, copies: 3, signal: {shape: impulse}, analyses: [dispersion]}'
printf 'name: missing\nscene: rv.yaml\ncheckpoints: [rv/nope.h5]\n%s\n' "$probe" |
  expect_error missing "missing.yaml: key 'checkpoints\[0\]': checkpoint file 'rv/nope.h5' not found"
printf 'name: foreign\nscene: other.yaml\ncheckpoints: [rv/rv.h5]\n%s\n' "$probe" |
  expect_error foreign "rv/rv.h5: checkpoint of scene 'probe_test_rv', not of 'other_scene'.*key 'scene' of foreign.yaml"
printf 'name: none\nscene: rv.yaml\ncheckpoints: [rv/rv.h5]\ndynamic:\n  - {name: p, copies: 0, signal: {shape: impulse}, analyses: [vdos]}\n' |
  expect_error none "none.yaml: key 'dynamic\[0\].copies': must be > 0, got '0'"
printf 'name: nyquist\nscene: rv.yaml\ncheckpoints: [rv/rv.h5]\ndynamic:\n  - {name: p, copies: 3, signal: {shape: cosine, frequency: 1e9}, analyses: [time_domain]}\n' |
  expect_error nyquist "nyquist.yaml: key 'dynamic\[0\].signal.frequency': 1e+09 Hz is above the Nyquist frequency"
# (3) the output folder is locked while a probe writes it: a second probe into it exits 2 naming
# the lock (flock(1) holds the same flock(2) lock granwave takes).
set +e
flock good/.granwave.lock "$granwave" probe good.yaml --out good > /dev/null 2> locked.err
rc=$?
set -e
[[ $rc == 2 ]] || fail "probe into a locked folder: exit $rc, expected 2: $(cat locked.err)"
grep -q "granwave.lock\|locked\|in use" locked.err || fail "locked folder: message '$(cat locked.err)'"
echo "probe CLI: good case (control ratio $ratio, v0 $v0 m/s, nonlinear warning) 4 bad inputs and the folder lock checked"
