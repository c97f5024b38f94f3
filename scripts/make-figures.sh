#!/usr/bin/env bash
# Regenerates the README's figures in docs/figures/ from the bundled robot and example crossing:
# the workspace map (fivebar-plan --workspace + plot-workspace) and the example trajectory
# (fivebar-plan + fivebar-sim on a plant with model errors + plot-trajectory, and the --paper
# figures with the nominal plant overlaid) and a simulated batch
# (fivebar-plan --generate/--batch --simulate + plot-batch). Usage: bash scripts/make-figures.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
bash scripts/setup.sh
cmake -S . -B "$build" >/dev/null
cmake --build "$build" -j2 --target fivebar-plan fivebar-sim
bin="$build/apps/fivebar-plan"
sim="$build/apps/fivebar-sim"
out=docs/figures
mkdir -p "$out" out
"$bin" --workspace -o out/workspace.yaml --curves out/workspace.csv
"$bin" --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1 --rate 1000 -o out/example.csv
scripts/plot-workspace out/workspace.yaml -o "$out/workspace_ifma.png"
"$sim" out/example.csv --plant scaled:m3=1.1,zz=1.05,fs=1.05,fv=1.05 --log out/example_sim.csv
scripts/plot-trajectory out/example.csv --sim out/example_sim.csv --workspace out/workspace.yaml -o "$out/example_trajectory.png"
# The paper's Fig. 3 and 4 (--paper, double column): the nominal plant and the one with model errors.
"$sim" out/example.csv --log out/example_nominal.csv
scripts/plot-trajectory out/example.csv --paper --width double --dpi 150 --sim out/example_nominal.csv out/example_sim.csv \
  --label nominal "m3 +10 %, zz +5 %, friction +5 %" --workspace out/workspace.yaml -o "$out/paper_fig.png"
"$bin" --generate 200 --seed 7 -o out/problems.yaml
"$bin" --batch out/problems.yaml --out-dir out/batch --simulate --trials 20 || true  # exit 1: some plants fail
scripts/plot-batch out/batch/summary.csv --workspace out/workspace.yaml -o "$out/batch_ifma.png"
echo "wrote $out/workspace_ifma.png $out/example_trajectory.png $out/paper_fig-3.png $out/paper_fig-4.png $out/batch_ifma.png"
