#!/usr/bin/env bash
# Fuzzes each target for SECONDS seconds (default 60) with libFuzzer: configures a clang build in
# build-fuzz/ (tests/fuzz, BUBBLESIM_FUZZ=ON), seeds a temporary corpus and fails on any crash,
# leak, sanitizer report, allocation over 2 GiB, input slower than 5 s (vdb_info: 10 s) or
# harness finding (docs/reliability.md). The targets:
#   scene_parser  the scene text with --set/--vary lines; seeds: configs/, tests/fuzz/seeds/
#   vdb_info      `bubblesim info` on any bytes; seeds: tests/fuzz/vdb_seeds/ (frames we write)
#                 and tests/fuzz/vdb_findings/ (what it found)
#
#   bash tools/fuzz.sh [SECONDS] [extra libFuzzer flags...]
#   FUZZ_TARGETS="scene_parser vdb_info" (the default) picks the targets, each fuzzed SECONDS.
#   FUZZ_KEEP=DIR keeps each grown corpus in DIR/TARGET (and its log in DIR/TARGET.log);
#   FUZZ_JOBS: build jobs.
#
# libFuzzer's -timeout is wall-clock time, and on a busy shared machine an ordinary input can
# stall past it. A timeout input is therefore run again on its own: if it finishes within the
# limit, the stall is reported, fuzzing resumes with the corpus so far for the time that is left,
# and only a timeout that reproduces fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
if ! [[ $seconds =~ ^[0-9]+$ ]] || ((seconds < 1)); then
  echo "usage: tools/fuzz.sh [SECONDS] [libFuzzer flags...]" >&2
  exit 64
fi
targets=${FUZZ_TARGETS:-scene_parser vdb_info}
clangxx=${CLANGXX:-$(command -v clang++ || true)}
if [[ -z $clangxx ]]; then
  echo "fuzz: clang++ not found (Debian: apt-get install clang libclang-rt-dev; tools/setup.sh)" >&2
  exit 69
fi

cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$clangxx" \
  -DBUBBLESIM_FUZZ=ON -DBUBBLESIM_CUDA=OFF -DBUBBLESIM_TESTS=OFF -DBUBBLESIM_WERROR=ON >/dev/null
build_targets=()
for target in $targets; do build_targets+=(--target "fuzz_$target"); done
cmake --build build-fuzz -j "${FUZZ_JOBS:-$(nproc)}" "${build_targets[@]}"

# Seconds an input may take. vdb_info's reader process stops at 1 s of CPU time (2 s hard) plus
# the time to fork an ASan process; on a loaded 2-core machine that reaches 5 s of wall time.
timeout_for() {
  case $1 in
    vdb_info) echo 10 ;;
    *) echo 5 ;;
  esac
}

seed_folders() {
  case $1 in
    scene_parser) echo configs tests/fuzz/seeds ;;
    vdb_info) echo tests/fuzz/vdb_seeds tests/fuzz/vdb_findings ;;
    *) echo "fuzz: unknown target '$1' (scene_parser, vdb_info)" >&2; exit 64 ;;
  esac
}

# vdb_info reads through OpenVDB in a child process (core/io/isolated_call.h), where the memory
# limit of ordinary builds does not apply under ASan: allocations over 1 GiB fail there instead
# (the parent's malloc limit stays above that), and OpenVDB's leaks on a damaged file are
# suppressed (tests/fuzz/lsan_openvdb.supp). The same environment for a fuzzing run and a re-run.
run_fuzzer() {
  ASAN_OPTIONS=max_allocation_size_mb=1024:allocator_may_return_null=1 \
    LSAN_OPTIONS=suppressions=$PWD/tests/fuzz/lsan_openvdb.supp:print_suppressions=0 "$@"
}

# fuzz_one TARGET [libFuzzer flags...]: returns 1 on a finding.
fuzz_one() {
  local target=$1
  shift
  local fuzzer=./build-fuzz/fuzz_$target
  local timeout_s
  timeout_s=$(timeout_for "$target")
  local work
  work=$(mktemp -d "${TMPDIR:-/tmp}/bubblesim-fuzz.XXXXXX")
  mkdir -p "$work/corpus" "$work/artifacts"
  local n=0 f
  while IFS= read -r -d '' f; do
    [[ $(basename "$f") == README.md ]] && continue
    cp "$f" "$work/corpus/seed_$n" # flat names: configs/ may hold files of the same name
    n=$((n + 1))
  done < <(find $(seed_folders "$target") -type f -print0 2>/dev/null)
  echo "fuzz $target: $n seed files, ${seconds} s"

  local start=$SECONDS executions=0 segments=0 stalls=0 failed=0 left code runs real artifact name
  local findings
  : >"$work/log"
  while true; do
    left=$((seconds - (SECONDS - start)))
    ((left >= 1)) || break
    segments=$((segments + 1))
    mkdir -p "$work/segment"
    rm -f "$work/segment"/*
    # -rss_limit_mb (and with it -malloc_limit_mb): a memory blow-up is a finding too.
    set +e
    run_fuzzer "$fuzzer" "$work/corpus" -max_total_time="$left" -timeout="$timeout_s" \
      -rss_limit_mb=2048 -malloc_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
      -artifact_prefix="$work/segment/" "$@" >"$work/segment.log" 2>&1
    code=$?
    set -e
    cat "$work/segment.log" >>"$work/log"
    grep -E '^(INFO: seed corpus|Done|stat::number_of_executed_units)' "$work/segment.log" || true
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/segment.log" | tail -n 1)
    executions=$((executions + ${runs:-0}))
    ((code == 0)) && break  # the time is up (slow-unit-* notes may lie beside it)
    # Only timeouts that do not reproduce on their own are stalls; anything else is a finding.
    real=0
    for artifact in "$work/segment"/*; do
      name=$(basename "$artifact")
      # slow-unit-*: libFuzzer's note of an input slower than -report_slow_units, not a finding.
      [[ $name == slow-unit-* ]] && continue
      cp "$artifact" "$work/artifacts/"
      if [[ $name == timeout-* ]] && run_fuzzer "$fuzzer" -timeout="$timeout_s" "$artifact" \
        >/dev/null 2>&1; then
        echo "fuzz $target: $name did not reproduce on its own (the machine stalled); resuming" >&2
        rm "$work/artifacts/$name"
        stalls=$((stalls + 1))
      else
        real=1
      fi
    done
    findings=$(ls "$work/segment" | grep -vc '^slow-unit-' || true)
    if ((real || findings == 0)); then
      failed=1
      break
    fi
  done

  echo "fuzz $target: $executions executions in $((SECONDS - start)) s ($segments segment(s)," \
    "$stalls stall(s)); corpus grew from $n to $(find "$work/corpus" -type f | wc -l) inputs"
  if [[ -n ${FUZZ_KEEP:-} ]]; then
    mkdir -p "$FUZZ_KEEP/$target"
    cp -r "$work/corpus/." "$FUZZ_KEEP/$target/"
    cp "$work/log" "$FUZZ_KEEP/$target.log"
  fi
  if ((failed)); then
    mkdir -p "build-fuzz/findings/$target"
    cp "$work"/artifacts/* "build-fuzz/findings/$target/" 2>/dev/null || true
    tail -n 80 "$work/segment.log" >&2
    echo "fuzz $target: FAILED (libFuzzer exit $code); reproducers in build-fuzz/findings/$target/:" >&2
    ls "build-fuzz/findings/$target" >&2 || true
  else
    echo "fuzz $target: ok, no crash, leak or hang in $((SECONDS - start)) s"
  fi
  rm -rf "$work"
  return $failed
}

status=0
for target in $targets; do
  fuzz_one "$target" "$@" || status=1
done
exit $status
