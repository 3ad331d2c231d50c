#!/usr/bin/env bash
# Line coverage of the validators reached by the fuzzers' corpora (llvm-cov): builds each target
# with clang's source-based coverage, replays CORPUS_DIR/corpus_<target> and prints the line
# coverage of the validator's source. Usage: tests/fuzz/coverage.sh CORPUS_DIR (e.g. build-fuzz
# after `make fuzz`).
set -euo pipefail
cd "$(dirname "$0")/../.."
corpora=$(realpath "$1")
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for entry in checkpoint_validation:src/checkpoint_validation.cpp packing_text:src/packing.cpp; do
  t=${entry%%:*}
  src=${entry#*:}
  clang++ -std=c++20 -O0 -g -fsanitize=fuzzer -fprofile-instr-generate -fcoverage-mapping \
    -I. -I/usr/include/eigen3 "tests/fuzz/fuzz_$t.cpp" "$src" -o "$out/cov_$t"
  LLVM_PROFILE_FILE="$out/$t.profraw" "$out/cov_$t" -runs=0 "$corpora/corpus_$t" tests/fuzz/regressions/$t > /dev/null 2>&1
  llvm-profdata merge -sparse "$out/$t.profraw" -o "$out/$t.profdata"
  echo "fuzz_$t over $src:"
  # Per function: the reader is one function of packing.cpp (sampling and generation are not input).
  llvm-cov report "$out/cov_$t" -instr-profile="$out/$t.profdata" -show-functions "$src" |
    grep -E 'validate_state|read_packing_text|^TOTAL' | awk '{print "  " $1 ": lines " $(NF-3) " of " $(NF-4)+0 " missed, " $(NF-2)}' || true
done
