#!/usr/bin/env bash
# Builds the scene fuzzer (clang, libFuzzer + ASan + UBSan) in build-fuzz/ and runs it for
# SECONDS (default 60) on a copy of fuzz/corpus/, so the repository is never modified.
# Exits non-zero on any finding (crash, uncaught non-InputError exception, sanitizer report,
# leak, timeout, out-of-memory) and leaves the reproducer in the printed artifact folder.
#
#   bash fuzz/run.sh [SECONDS]          (needs clang and libclang-rt-14-dev)
#
# FUZZ_SEED=N FUZZ_RUNS=M run M inputs from a fixed seed (still capped at SECONDS): what CI
# does, so that runs start alike (libFuzzer is not fully deterministic: its corpus pruning
# sees timing) and CI does not depend on luck; a finding is replayed from its reproducer.
# Without them every run explores new inputs (random seed, until SECONDS).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
build=${ANCF_FUZZ_BUILD:-build-fuzz}
compiler=$(command -v clang++-14 || command -v clang++ || true)
if [[ -z $compiler ]]; then
  echo "fuzz: no clang++ (install clang and libclang-rt-14-dev: scripts/install_deps.sh)" >&2
  exit 1
fi

echo "+ fuzz build ($compiler) in $build"
cmake -S fuzz -B "$build" -DCMAKE_CXX_COMPILER="$compiler" >"$build.configure.log" 2>&1 ||
  { cat "$build.configure.log"; exit 1; }
cmake --build "$build" -j2 --target scene_fuzzer

# The reproducers of past findings first: each must now run clean.
if compgen -G "fuzz/crashes/*" >/dev/null; then
  echo "+ fuzz: replaying fuzz/crashes/ ($(ls fuzz/crashes | wc -l) reproducers)"
  "$build/scene_fuzzer" -timeout=10 -rss_limit_mb=2048 fuzz/crashes/* >"$build.replay.log" 2>&1 ||
    { tail -n 60 "$build.replay.log"; echo "fuzz: a past finding is back (fuzz/crashes/)" >&2; exit 1; }
fi

work=$(mktemp -d /tmp/ancf-fuzz.XXXXXX)
mkdir -p "$work/corpus" "$work/artifacts"
cp fuzz/corpus/* "$work/corpus/"
echo "+ fuzz: scene_fuzzer for ${seconds} s${FUZZ_RUNS:+ or $FUZZ_RUNS inputs (seed ${FUZZ_SEED:-0})} on a copy of fuzz/corpus ($(ls "$work/corpus" | wc -l) seeds) in $work"
status=0
started=$(date +%s)
# One worker (the machine has 2 cores, shared); -timeout: seconds per input; -rss_limit_mb
# also caps single allocations (malloc_limit_mb defaults to it). -max_len: scenes up to
# 64 KiB, deep enough to reach nesting and size limits.
UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ASAN_OPTIONS=detect_leaks=1 \
  "$build/scene_fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
  -dict=fuzz/scene.dict -print_final_stats=1 -artifact_prefix="$work/artifacts/" \
  -seed="${FUZZ_SEED:-0}" -runs="${FUZZ_RUNS:--1}" \
  "$work/corpus" >"$work/log" 2>&1 || status=$?

grep -E '^(INFO: Seed|#[0-9]+[[:space:]]+(INITED|DONE))' "$work/log" || true
executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log")
rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$work/log")
elapsed=$(( $(date +%s) - started ))
echo "fuzz: ${executions:-?} executions in ${elapsed} s (${rate:-?}/s), corpus grew to $(ls "$work/corpus" | wc -l) inputs"
findings=$(ls "$work/artifacts")
if [[ $status -ne 0 || -n $findings ]]; then
  tail -n 80 "$work/log"
  echo "fuzz: FINDING (libFuzzer exit $status); reproducers: ${findings:-none written}" >&2
  echo "fuzz: in $work/artifacts/; rerun one with $build/scene_fuzzer FILE" >&2
  exit 1
fi
echo "fuzz: no findings"
rm -rf "$work"
