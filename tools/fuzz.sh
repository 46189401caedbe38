#!/usr/bin/env bash
# Fuzzes the scene parser for SECONDS seconds (default 60) with libFuzzer: configures a clang
# build of the scene library in build-fuzz/ (tests/fuzz, BUBBLESIM_FUZZ=ON), seeds a temporary
# corpus with every file under configs/ and tests/fuzz/seeds/, and fails on any crash, leak,
# sanitizer report, non-SceneError exception or input slower than 5 s (docs/reliability.md).
#
#   bash tools/fuzz.sh [SECONDS] [extra libFuzzer flags...]
#   FUZZ_KEEP=DIR keeps the grown corpus in DIR (and the log in DIR.log); FUZZ_JOBS: build jobs.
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
clangxx=${CLANGXX:-$(command -v clang++ || true)}
if [[ -z $clangxx ]]; then
  echo "fuzz: clang++ not found (Debian: apt-get install clang libclang-rt-dev; tools/setup.sh)" >&2
  exit 69
fi

cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$clangxx" \
  -DBUBBLESIM_FUZZ=ON -DBUBBLESIM_CUDA=OFF -DBUBBLESIM_TESTS=OFF -DBUBBLESIM_WERROR=ON >/dev/null
cmake --build build-fuzz -j "${FUZZ_JOBS:-$(nproc)}" --target fuzz_scene_parser
fuzzer=./build-fuzz/fuzz_scene_parser
timeout_s=5

work=$(mktemp -d "${TMPDIR:-/tmp}/bubblesim-fuzz.XXXXXX")
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/corpus" "$work/artifacts"
n=0
while IFS= read -r -d '' f; do
  cp "$f" "$work/corpus/seed_$n" # flat names: configs/ may hold files of the same name
  n=$((n + 1))
done < <(find configs tests/fuzz/seeds -type f -print0 2>/dev/null)
echo "fuzz: $n seed files, ${seconds} s"

start=$SECONDS
executions=0
segments=0
stalls=0
failed=0
: >"$work/log"
while true; do
  left=$((seconds - (SECONDS - start)))
  ((left >= 1)) || break
  segments=$((segments + 1))
  mkdir -p "$work/segment"
  rm -f "$work/segment"/*
  # -rss_limit_mb: a memory blow-up is a finding too.
  set +e
  "$fuzzer" "$work/corpus" -max_total_time="$left" -timeout="$timeout_s" -rss_limit_mb=2048 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$work/segment/" "$@" \
    >"$work/segment.log" 2>&1
  code=$?
  set -e
  cat "$work/segment.log" >>"$work/log"
  grep -E '^(INFO: seed corpus|Done|stat::number_of_executed_units)' "$work/segment.log" || true
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/segment.log" | tail -n 1)
  executions=$((executions + ${runs:-0}))
  ((code == 0)) && [[ -z $(ls -A "$work/segment") ]] && break
  # Only timeouts that do not reproduce on their own are stalls; anything else is a finding.
  real=0
  for artifact in "$work/segment"/*; do
    name=$(basename "$artifact")
    cp "$artifact" "$work/artifacts/"
    if [[ $name == timeout-* ]] && "$fuzzer" -timeout="$timeout_s" "$artifact" >/dev/null 2>&1; then
      echo "fuzz: $name did not reproduce on its own (the machine stalled); resuming" >&2
      rm "$work/artifacts/$name"
      stalls=$((stalls + 1))
    else
      real=1
    fi
  done
  if ((real || $(ls -A "$work/segment" | wc -l) == 0)); then
    failed=1
    break
  fi
done

echo "fuzz: $executions executions in $((SECONDS - start)) s ($segments segment(s), $stalls stall(s));" \
  "corpus grew from $n to $(find "$work/corpus" -type f | wc -l) inputs"
if [[ -n ${FUZZ_KEEP:-} ]]; then
  mkdir -p "$FUZZ_KEEP"
  cp -r "$work/corpus/." "$FUZZ_KEEP/"
  cp "$work/log" "$FUZZ_KEEP.log"
fi
if ((failed)); then
  mkdir -p build-fuzz/findings
  cp "$work"/artifacts/* build-fuzz/findings/ 2>/dev/null || true
  tail -n 80 "$work/segment.log" >&2
  echo "fuzz: FAILED (libFuzzer exit $code); reproducers in build-fuzz/findings/:" >&2
  ls build-fuzz/findings >&2 || true
  exit 1
fi
echo "fuzz: ok, no crash, leak or hang in $((SECONDS - start)) s"
