#!/usr/bin/env bash
# Batch benchmark of the issue (bench/README.md): 10,000 generated problems planned with 1 and 2
# jobs, then with --simulate (one nominal replay each); wall time, CPU time and peak memory from
# /usr/bin/time. Usage: bash bench/batch_bench.sh [BUILD_DIR] [N]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
n=${2:-10000}
bin=$PWD/$build/apps/fivebar-plan
work=${TMPDIR:-/tmp}/fivebar-batch-bench
mkdir -p "$work"
cd "$work"
[ -s "p$n.csv" ] || "$bin" --generate "$n" --seed 1 -o "p$n.csv" -q
[ -s "p$n.yaml" ] || "$bin" --generate "$n" --seed 1 -o "p$n.yaml" -q
run() {  # label, args...
  local label=$1; shift
  rm -rf out
  /usr/bin/time -f "$label: %e s wall, %U s user, %S s sys, %M KB peak" "$bin" "$@" --out-dir out -q || [ $? = 1 ]
}
run "plan, csv problems, 1 job " --batch "p$n.csv" --jobs 1
run "plan, csv problems, 2 jobs" --batch "p$n.csv" --jobs 2
run "plan, yaml problems, 2 jobs" --batch "p$n.yaml" --jobs 2
run "plan + simulate, 2 jobs    " --batch "p$n.csv" --jobs 2 --simulate
