#!/usr/bin/env bash
# Sets up a fresh Debian machine, builds bubblesim (CUDA backend when nvcc is found, plus a
# CPU-only compile check), runs the test suite with ctest, then fuzzes the scene parser and
# `info` for 45 s each (clang build in build-fuzz/). Used by .ci/run.
set -euo pipefail
cd "$(dirname "$0")/.."

bash tools/setup.sh
jobs=$(nproc)

echo "== build (BUBBLESIM_CUDA=AUTO)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DBUBBLESIM_WERROR=ON
cmake --build build -j "$jobs"

echo "== build (BUBBLESIM_CUDA=OFF, compile check and smoke test)"
cmake -S . -B build-cpu -DCMAKE_BUILD_TYPE=Release -DBUBBLESIM_CUDA=OFF -DBUBBLESIM_TESTS=OFF \
  -DBUBBLESIM_WERROR=ON
cmake --build build-cpu -j "$jobs" --target bubblesim
./build-cpu/bubblesim validate >/dev/null
set +e
./build-cpu/bubblesim run --backend cuda --out build-cpu/smoke 2>/dev/null
code=$?
set -e
if [[ $code -ne 69 || -e build-cpu/smoke ]]; then
  echo "CPU-only build: --backend cuda should exit 69 and write nothing (got $code)" >&2
  exit 1
fi

echo "== tests"
ctest --test-dir build --output-on-failure -j "$jobs"

echo "== fuzz the scene parser and info for 45 s each (tools/fuzz.sh, docs/reliability.md)"
bash tools/fuzz.sh 45
