#!/usr/bin/env bash
# Installs what is missing, builds, and plans the bundled example crossing on the bundled robot:
# start (0.1, 0.3) -> Type 2 locus at (0.0553109645, 0.2) at t = 0.5 s -> end (0, 0.1) at t = 1 s.
# then replays it in closed loop (multi-model CTC) and prints the verdict.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build >/dev/null
cmake --build build -j"$(nproc)" --target fivebar-plan fivebar-sim
mkdir -p out
./build/apps/fivebar-plan --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1 -o out/example.csv --simulate
