#!/usr/bin/env bash
# Installs what is missing, builds with warnings as errors, runs every test.
# FIVEBAR_SANITIZE=1 builds and tests under AddressSanitizer + UndefinedBehaviorSanitizer instead.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
if [ "${FIVEBAR_SANITIZE:-0}" = 1 ]; then
  dir=build-asan; extra=(-DFIVEBAR_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFIVEBAR_BUILD_BENCH=OFF)
else
  dir=build-test; extra=()
fi
cmake -S . -B "$dir" -DFIVEBAR_WERROR=ON "${extra[@]}" >/dev/null
cmake --build "$dir" -j"$(nproc)"
ctest --test-dir "$dir" --output-on-failure -j"$(nproc)"
# The readers under libFuzzer (README "Bad input"), FIVEBAR_FUZZ_SECONDS per harness (default 60;
# 0 skips). Needs clang with libFuzzer; says SKIPPED without it.
if [ "${FIVEBAR_SANITIZE:-0}" != 1 ] && [ "${FIVEBAR_FUZZ_SECONDS:-60}" != 0 ]; then
  bash scripts/fuzz.sh "${FIVEBAR_FUZZ_SECONDS:-60}"
fi
# The batch's Slurm path on a one-node cluster started here (root only; ~20 s plus installing
# slurm-wlm and munge once). FIVEBAR_SLURM_CHECK=0 skips it.
if [ "${FIVEBAR_SANITIZE:-0}" != 1 ] && [ "${FIVEBAR_SLURM_CHECK:-1}" = 1 ] && [ "$(id -u)" = 0 ]; then
  bash scripts/slurm/check-cluster.sh "$dir" 200
fi
