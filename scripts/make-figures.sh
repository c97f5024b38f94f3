#!/usr/bin/env bash
# Regenerates the README's figures in docs/figures/ from the bundled robot and example crossing:
# the workspace map (fivebar-plan --workspace + plot-workspace) and the example trajectory
# (fivebar-plan + plot-trajectory). Usage: bash scripts/make-figures.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
bash scripts/setup.sh
cmake -S . -B "$build" >/dev/null
cmake --build "$build" -j2 --target fivebar-plan
bin="$build/apps/fivebar-plan"
out=docs/figures
mkdir -p "$out" out
"$bin" --workspace -o out/workspace.yaml --curves out/workspace.csv
"$bin" --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1 --rate 1000 -o out/example.csv
scripts/plot-workspace out/workspace.yaml -o "$out/workspace_ifma.png"
scripts/plot-trajectory out/example.csv --workspace out/workspace.yaml -o "$out/example_trajectory.png"
echo "wrote $out/workspace_ifma.png $out/example_trajectory.png"
