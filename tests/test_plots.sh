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
is_pdf() { ok "$1 is a PDF" "[ -s '$1' ] && head -c 5 '$1' | grep -q '^%PDF-' && tail -c 32 '$1' | grep -q '%%EOF'"; }
is_svg() { ok "$1 is an SVG" "[ -s '$1' ] && grep -q '<svg' '$1' && grep -q '</svg>' '$1'"; }
drop_col() {  # drop_col FILE COLUMN > OUT: FILE without the column of that name (not by position)
  /usr/bin/python3 -c 'import csv,sys
rows = list(csv.reader(open(sys.argv[1], newline="")))
i = rows[0].index(sys.argv[2])
csv.writer(sys.stdout, lineterminator="\n").writerows(r[:i] + r[i + 1:] for r in rows)' "$1" "$2"
}

# Inputs made by the tools in this run: the workspace, the example, its closed-loop replay on a
# plant with model errors, and a small simulated batch (some problems fail on some plants).
"$bin" --workspace -q -o ws.yaml --curves ws.csv || { echo "FAIL fivebar-plan --workspace"; exit 1; }
"$bin" -q --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1 --rate 1000 -o traj.csv || { echo "FAIL plan"; exit 1; }
"$sim" -q traj.csv --plant scaled:m3=1.1,zz=1.05,fs=1.05,fv=1.05 --log sim.csv || { echo "FAIL fivebar-sim"; exit 1; }
"$sim" -q traj.csv --log nominal.csv || { echo "FAIL fivebar-sim nominal"; exit 1; }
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
# A --trials summary has success rates: the points are coloured by them (the colour bar's label is
# in the SVG as a comment); without the column, by verdict.
ok "summary has success rates" "/usr/bin/python3 -c 'import csv,sys; sys.exit(not any(r[\"success_rate\"] for r in csv.DictReader(open(\"batch/summary.csv\"))))'"
ok "batch by success rate: colour bar" "grep -q 'success rate over the trials' batch.svg && ! grep -q '<!-- validated (' batch.svg"
drop_col batch/summary.csv success_rate > no_rate.csv
check "batch without success_rate" 0 "" "$scripts/plot-batch" no_rate.csv --workspace ws.yaml -o norate.svg
ok "without success_rate: verdict colours" "grep -q '<!-- validated (' norate.svg && ! grep -q 'success rate' norate.svg"

# --paper: Fig. 3 at single width (3.5 x 6.2 in at the default 300 dpi); both figures at double
# width (7.16 x 3.3 and 7.16 x 3.6 in at 100 dpi, PDF and PNG) from a trajectory with extra columns
# (an index first, friction torques, a text column: read by name, unused ones ignored); Fig. 4 with two logs overlaid, named by
# --label and by the file stem (SVG text is text, so the names are in it).
check "paper fig 3 single" 0 "" "$scripts/plot-trajectory" traj.csv --paper --figure 3 --workspace ws.yaml -o f3s.png
is_png f3s.png 1050x1860
/usr/bin/python3 -c 'import csv
rows = list(csv.reader(open("traj.csv", newline="")))
out = [["k"] + rows[0] + ["tau1_friction", "tau2_friction", "note"]] + [[str(i)] + r + ["0", "0", "text"] for i, r in enumerate(rows[1:])]
csv.writer(open("traj_k.csv", "w", newline=""), lineterminator="\n").writerows(out)'
check "paper figs 3 and 4 double" 0 "" "$scripts/plot-trajectory" traj_k.csv --paper --width double --dpi 100 \
  --sim sim.csv nominal.csv --workspace ws.yaml -o paper.pdf -o paper.png
is_pdf paper-3.pdf
is_pdf paper-4.pdf
is_png paper-3.png 716x330
is_png paper-4.png 716x360
check "paper fig 4, two logs" 0 "" "$scripts/plot-trajectory" traj.csv --paper --figure 4 --sim sim.csv --sim nominal.csv \
  --label "m3 +10 %" -o f4s.svg
is_svg f4s.svg
ok "fig 4 names both runs" "grep -q 'm3 +10 %' f4s.svg && grep -q '>nominal<' f4s.svg"
ok "--figure 4 writes only -o" "[ ! -e f4s-4.svg ] && [ ! -e f4s-3.svg ]"
fi
if [ "$part" = figures ]; then finish; exit; fi

# Bad input: exit 2, a message naming the file and the column, no figure left.
drop_col traj.csv ydd > no_ydd.csv
check "traj column" 2 "no_ydd.csv: missing column(s) ydd" "$scripts/plot-trajectory" no_ydd.csv --workspace ws.yaml -o e1.png
ok "no e1.png" "[ ! -e e1.png ]"
drop_col sim.csv e_cart > no_ecart.csv
check "sim column" 2 "no_ecart.csv: missing column(s) e_cart" "$scripts/plot-trajectory" traj.csv --sim no_ecart.csv --workspace ws.yaml -o e2.png
ok "no e2.png" "[ ! -e e2.png ]"
drop_col batch/summary.csv verdict > no_verdict.csv
check "summary column" 2 "no_verdict.csv: missing column(s) verdict" "$scripts/plot-batch" no_verdict.csv --workspace ws.yaml -o e3.png
drop_col ws.csv y > no_y.csv
check "curves column" 2 "no_y.csv: missing column(s) y" "$scripts/plot-workspace" ws.yaml --curves no_y.csv -o e4.png
# --paper: a log without a column (the other one is fine), a bad width, option mistakes; no figure.
drop_col nominal.csv tau2_cmd > no_tau2cmd.csv
check "paper log column" 2 "no_tau2cmd.csv: missing column(s) tau2_cmd" "$scripts/plot-trajectory" traj.csv --paper \
  --sim sim.csv no_tau2cmd.csv --workspace ws.yaml -o e9.png
check "paper width" 2 "argument --width: invalid choice: 'bogus'" "$scripts/plot-trajectory" traj.csv --paper \
  --width bogus --workspace ws.yaml -o e10.png
check "paper fig 4 without a log" 2 "--figure 4: needs --sim" "$scripts/plot-trajectory" traj.csv --paper --figure 4 -o e11.png
check "paper labels" 2 "--label: 2 labels for 1 --sim log(s)" "$scripts/plot-trajectory" traj.csv --paper --sim sim.csv \
  --label a b -o e12.png
check "width without --paper" 2 "--width 'double': only with --paper" "$scripts/plot-trajectory" traj.csv --width double -o e13.png
check "two logs without --paper" 2 "--sim: 2 logs given" "$scripts/plot-trajectory" traj.csv --sim sim.csv nominal.csv -o e14.png
check "paper bad extension" 2 "-o: 'e15.eps': expected a .png, .svg or .pdf file" "$scripts/plot-trajectory" traj.csv \
  --paper --sim sim.csv -o e15.png -o e15.eps
drop_col batch/summary.csv success_rate > no_rate.csv
check "batch --colour success without rates" 2 "no_rate.csv: missing column(s) success_rate" "$scripts/plot-batch" \
  no_rate.csv --colour success --workspace ws.yaml -o e16.png
ok "no paper figures from errors" "[ -z \"\$(ls -d e9* e1[0-6]* tmp*.png tmp*.svg tmp*.pdf 2>/dev/null)\" ]"
check "missing file" 2 "nope.csv: no such trajectory file" "$scripts/plot-trajectory" nope.csv -o e5.png
check "not a workspace" 2 "traj.csv: " "$scripts/plot-workspace" traj.csv -o e6.png
check "bad extension" 2 "-o: 'e7.jpg': expected a .png, .svg or .pdf file" "$scripts/plot-workspace" ws.yaml -o e7.jpg
mkdir -p alone && cp "$scripts/plot-batch" "$scripts/fivebar_plot.py" alone/  # no ../build/apps next to it
check "no fivebar-plan" 2 "fivebar-plan not found" env FIVEBAR_PLAN= PATH=/usr/bin:/bin alone/plot-batch batch/summary.csv -o e8.png
ok "no figures from errors" "[ -z \"\$(ls -d e*.png e*.jpg 2>/dev/null)\" ]"  # ls of several globs fails if one is missing

finish
