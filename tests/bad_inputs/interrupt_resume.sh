#!/usr/bin/env bash
# Two runs into one folder and SIGTERM inside a stage (issue 15 "Done when"):
#  1. a reference run of long.yaml without interruption;
#  2. run A into another folder; while it runs, run B into the same folder must exit 2 naming A's
#     pid (the folder lock);
#  3. SIGTERM to A inside its 300,000-step run stage: exit 143, a mid-stage resume marker, no
#     temporary file left;
#  4. --resume: final.h5 (every dataset, bit for bit) and timeseries.csv equal the reference's.
# Usage: interrupt_resume.sh GRANWAVE SOURCE_DIR. Exit 77 without /usr/bin/python3 + h5py.
set -u
granwave=$(realpath "$1")
here=$(realpath "$2")/tests/bad_inputs
/usr/bin/python3 -c "import h5py" 2> /dev/null || { echo "skipped: /usr/bin/python3 with h5py needed"; exit 77; }
work=$(mktemp -d)
# Only run A, by its pid, and only while it runs (an empty pid would make `kill` signal the
# whole process group, ctest included).
trap '[ -n "${pid_a:-}" ] && kill "$pid_a" 2> /dev/null && kill -CONT "$pid_a" 2> /dev/null; rm -rf "$work"' EXIT
cd "$work" || exit 1
fail() { echo "FAIL: $*"; exit 1; }

"$granwave" run "$here/long.yaml" --out ref > ref.log 2>&1 || fail "reference run: $(tail -3 ref.log)"

"$granwave" run "$here/long.yaml" --out shared > a.log 2>&1 &
pid_a=$!
# Wait until A is inside stage 2 (the long run stage): its relax stage has finished.
for _ in $(seq 1 600); do
  grep -q '^\[relax\]' a.log && break
  kill -0 "$pid_a" 2> /dev/null || fail "run A ended early: $(tail -3 a.log)"
  sleep 0.05
done
grep -q '^\[relax\]' a.log || fail "run A never reached its run stage"
# A is held (SIGSTOP) inside its run stage from here until the SIGTERM: on a quiet machine the
# stage's 300,000 steps take about 2 s, less than run B and a fixed sleep could be relied on
# to leave. A stopped process keeps its lock, and a SIGTERM sent while it is stopped is handled
# as soon as it continues.
kill -STOP "$pid_a"

"$granwave" run "$here/long.yaml" --out shared > b.log 2>&1
rc_b=$?
[ "$rc_b" -eq 2 ] || fail "run B into the locked folder: exit $rc_b, expected 2"
grep -Eq "^granwave: error: granwave run: --out 'shared': the folder is in use by another run \(pid $pid_a on .*granwave run" b.log ||
  fail "run B's message does not name A (pid $pid_a): $(cat b.log)"
echo "ok   second run refused: $(grep error b.log)"

kill -TERM "$pid_a"
kill -CONT "$pid_a"
wait "$pid_a"
rc_a=$?
pid_a=""
[ "$rc_a" -eq 143 ] || fail "SIGTERM: exit $rc_a, expected 143 ($(tail -3 a.log))"
grep -Eq '^2 steps [0-9]+ pass 0 pass_start 0 converged 1$' shared/resume/stage.txt ||
  fail "no mid-stage marker: '$(cat shared/resume/stage.txt)'"
[ -z "$(find shared -name '*.tmp')" ] || fail "temporary files left: $(find shared -name '*.tmp')"
echo "ok   SIGTERM -> 143, marker '$(cat shared/resume/stage.txt)'"

"$granwave" run "$here/long.yaml" --out shared --resume > resume.log 2>&1 || fail "resume: $(tail -3 resume.log)"
grep -q "after [0-9]* of its steps" resume.log || fail "the resume did not continue inside the stage"
cmp -s ref/timeseries.csv shared/timeseries.csv || fail "timeseries.csv differs: $(diff ref/timeseries.csv shared/timeseries.csv | head -4)"
/usr/bin/python3 - ref/final.h5 shared/final.h5 <<'PY' || fail "final.h5 differs"
import sys
import h5py
import numpy as np
a, b = h5py.File(sys.argv[1]), h5py.File(sys.argv[2])
names = []
a.visit(lambda n: names.append(n) if isinstance(a[n], h5py.Dataset) else None)
bad = [n for n in names if a[n][()].tobytes() != b[n][()].tobytes()]
print(f"{len(names)} datasets compared bit for bit, {len(bad)} differ: {bad[:5]}")
sys.exit(1 if bad or not names else 0)
PY
echo "ok   resumed run bit-identical to the uninterrupted one"
