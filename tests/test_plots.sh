#!/usr/bin/env bash
# The plot scripts run headless on files the tools make in this run, write images of the expected
# pixel size, and fail clearly (exit 2, the column named, no figure) on bad input.
# Usage: test_plots.sh FIVEBAR_PLAN FIVEBAR_SIM figures|errors (two CTest entries, so that they run
# in parallel)
set -uo pipefail
bin=$1 sim=$2 part=${3:-all}
here=$(cd "$(dirname "$0")" && pwd)
scripts="$here/../scripts"
source "$here/cli_lib.sh"
export MPLBACKEND=Agg FIVEBAR_PLAN="$bin" MPLCONFIGDIR="$tmp/mpl"
unset DISPLAY
png_size() {  # prints WIDTHxHEIGHT of a PNG (IHDR), or nothing
  /usr/bin/python3 -c 'import struct,sys
d=open(sys.argv[1],"rb").read(24)
print("%dx%d" % struct.unpack(">II", d[16:24]) if d[:8] == b"\x89PNG\r\n\x1a\n" else "")' "$1" 2>/dev/null
}
is_png() { ok "$1 is a ${2} PNG" "[ -s '$1' ] && [ \"\$(png_size '$1')\" = '$2' ]"; }

# Inputs made by the tools in this run: the workspace, the example, its closed-loop replay on a
# plant with model errors, and a small simulated batch (some problems fail on some plants).
"$bin" --workspace -q -o ws.yaml --curves ws.csv || { echo "FAIL fivebar-plan --workspace"; exit 1; }
"$bin" -q --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1 --rate 1000 -o traj.csv || { echo "FAIL plan"; exit 1; }
"$sim" -q traj.csv --plant scaled:m3=1.1,zz=1.05,fs=1.05,fv=1.05 --log sim.csv || { echo "FAIL fivebar-sim"; exit 1; }
"$bin" -q --generate 12 --seed 2 -o problems.yaml || { echo "FAIL generate"; exit 1; }
"$bin" -q --batch problems.yaml --out-dir batch --simulate --trials 10
[ -s batch/summary.csv ] || { echo "FAIL batch"; exit 1; }

if [ "$part" != errors ]; then
check "workspace" 0 "" "$scripts/plot-workspace" ws.yaml -o ws.png
is_png ws.png 800x900
check "trajectory" 0 "" "$scripts/plot-trajectory" traj.csv --workspace ws.yaml --curves ws.csv -o traj.png
is_png traj.png 1400x700
check "trajectory+sim" 0 "" "$scripts/plot-trajectory" traj.csv --sim sim.csv -o sim.png  # runs fivebar-plan itself
is_png sim.png 1400x1300
check "batch svg" 0 "" "$scripts/plot-batch" batch/summary.csv --workspace ws.yaml -o batch.svg
ok "batch.svg is an SVG" "[ -s batch.svg ] && grep -q '<svg' batch.svg"
fi
if [ "$part" = figures ]; then finish; exit; fi

# Bad input: exit 2, a message naming the file and the column, no figure left.
cut -d, -f1-6,8- traj.csv > no_ydd.csv
check "traj column" 2 "no_ydd.csv: missing column(s) ydd" "$scripts/plot-trajectory" no_ydd.csv --workspace ws.yaml -o e1.png
ok "no e1.png" "[ ! -e e1.png ]"
cut -d, -f1-11,13- sim.csv > no_ecart.csv
check "sim column" 2 "no_ecart.csv: missing column(s) e_cart" "$scripts/plot-trajectory" traj.csv --sim no_ecart.csv --workspace ws.yaml -o e2.png
ok "no e2.png" "[ ! -e e2.png ]"
cut -d, -f1-15,17- batch/summary.csv > no_verdict.csv
check "summary column" 2 "no_verdict.csv: missing column(s) verdict" "$scripts/plot-batch" no_verdict.csv --workspace ws.yaml -o e3.png
cut -d, -f1-5,7- ws.csv > no_y.csv
check "curves column" 2 "no_y.csv: missing column(s) y" "$scripts/plot-workspace" ws.yaml --curves no_y.csv -o e4.png
check "missing file" 2 "nope.csv: no such trajectory file" "$scripts/plot-trajectory" nope.csv -o e5.png
check "not a workspace" 2 "traj.csv: " "$scripts/plot-workspace" traj.csv -o e6.png
check "bad extension" 2 "-o: 'e7.jpg': expected a .png, .svg or .pdf file" "$scripts/plot-workspace" ws.yaml -o e7.jpg
mkdir -p alone && cp "$scripts/plot-batch" "$scripts/fivebar_plot.py" alone/  # no ../build/apps next to it
check "no fivebar-plan" 2 "fivebar-plan not found" env FIVEBAR_PLAN= PATH=/usr/bin:/bin alone/plot-batch batch/summary.csv -o e8.png
ok "no figures from errors" "! ls e*.png e*.jpg >/dev/null 2>&1"

finish
