#!/usr/bin/env bash
# Fuzzes the readers (README "Bad input") with libFuzzer: the robot file, the trajectory (CSV and
# YAML) and the problem file, each for SECONDS (default 60), from seed corpora made of tests/data,
# data/ and tool outputs. Builds with Debian's clang (-fsanitize=fuzzer,address,undefined) in
# build-fuzz/. A crash, a timeout (10 s) or more than 2 GB of memory fails the run; the input is
# kept in build-fuzz/findings/<harness>/ (copy it to tests/fuzz/regressions/<harness>/ once fixed:
# CTest replays those). Prints the executions of each harness.
# Usage: bash scripts/fuzz.sh [SECONDS] [HARNESS...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(robot trajectory problems)
if ! command -v clang++ >/dev/null; then
  echo "fuzz: SKIPPED: clang++ not found (scripts/setup.sh installs clang and libclang-rt-14-dev)" >&2
  exit 0
fi
dir=build-fuzz
CC=clang CXX=clang++ cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFIVEBAR_SANITIZE=ON -DFIVEBAR_FUZZ=ON \
  -DFIVEBAR_BUILD_BENCH=OFF -DFIVEBAR_BUILD_EXAMPLES=OFF >/dev/null
if ! grep -q "FIVEBAR_FUZZ:BOOL=ON" "$dir/CMakeCache.txt" || ! grep -q "FIVEBAR_HAVE_LIBFUZZER:INTERNAL=1" "$dir/CMakeCache.txt"; then
  echo "fuzz: SKIPPED: clang has no libFuzzer here (scripts/setup.sh installs libclang-rt-14-dev)" >&2
  exit 0
fi
cmake --build "$dir" -j"$(nproc)" --target "${harnesses[@]/#/fuzz_}" >/dev/null

# Seed corpora: the files the project reads and writes, with the harness's format byte in front
# (trajectory and problems: 0 = CSV, 1 = YAML).
seeds=$dir/seeds
rm -rf "$seeds" && mkdir -p "$seeds"/{robot,trajectory,problems}
cp tests/data/*.yaml data/fivebar_*.yaml "$seeds/robot/"
plan=""  # seeds from the tool's own outputs, if a build is there
for b in build build-test; do [ -x "$b/apps/fivebar-plan" ] && { plan=$b/apps/fivebar-plan; break; }; done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if [ -n "$plan" ]; then
  "$plan" --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1 --rate 50 -o "$tmp/t.csv" -q
  "$plan" --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1 --rate 50 -o "$tmp/t.yaml" -q
  "$plan" --generate 3 --seed 1 -o "$tmp/g.yaml" -q && "$plan" --generate 3 --seed 1 -o "$tmp/g.csv" -q
fi
i=0
for f in "$tmp"/t.csv; do [ -f "$f" ] && { printf '\0'; cat "$f"; } > "$seeds/trajectory/$((i++))"; done
for f in "$tmp"/t.yaml; do [ -f "$f" ] && { printf '\1'; cat "$f"; } > "$seeds/trajectory/$((i++))"; done
printf '\0t,x,y,xd,yd,xdd,ydd\n0,0,0.25,0,0,0,0\n1,0,0.25,0,0,0,0\n' > "$seeds/trajectory/$((i++))"
for f in "$tmp"/t.meta.yaml; do [ -f "$f" ] && { printf '\4'; cat "$f"; } > "$seeds/trajectory/$((i++))"; done  # the sidecar
printf '\1format: fivebar-trajectory\nversion: x\ncolumns: [t, x, y, xd, yd, xdd, ydd]\nsamples:\n  - [0, 0, 0, 0, 0, 0, 0]\n  - [1, 0, 0, 0, 0, 0, 0]\n' > "$seeds/trajectory/$((i++))"
for f in tests/data/problems/*.csv "$tmp"/g.csv; do [ -f "$f" ] && { printf '\0'; cat "$f"; } > "$seeds/problems/$((i++))"; done
for f in tests/data/problems/*.yaml data/problems_example.yaml "$tmp"/g.yaml; do [ -f "$f" ] && { printf '\1'; cat "$f"; } > "$seeds/problems/$((i++))"; done
for h in "${harnesses[@]}"; do cp tests/fuzz/regressions/"$h"/* "$seeds/$h/" 2>/dev/null || true; done

status=0
for h in "${harnesses[@]}"; do
  corpus=$dir/corpus/$h findings=$dir/findings/$h
  mkdir -p "$corpus" "$findings"
  log=$dir/fuzz_$h.log
  set +e
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    "$dir/tests/fuzz/fuzz_$h" "$corpus" "$seeds/$h" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$findings/" >"$log" 2>&1
  code=$?
  set -e
  runs=$(grep -oE "stat::number_of_executed_units: *[0-9]+" "$log" | grep -oE "[0-9]+$" || echo "?")
  found=$(find "$findings" -type f | wc -l)
  echo "fuzz_$h: $runs executions in ${seconds} s, exit $code, $found finding(s) (log $log)"
  [ "$code" = 0 ] && [ "$found" = 0 ] || { status=1; tail -30 "$log" >&2; }
done
exit $status
