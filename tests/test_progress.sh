#!/usr/bin/env bash
# Progress of the long jobs (README "Progress"): under a terminal (script) one line fitted to its
# width, off a terminal plain lines, nothing with --quiet, and the same outputs either way.
# Usage: test_progress.sh PLAN_BIN SIM_BIN SCRIPTS_DIR. No timing is asserted: a job that took
# under 2 s may show no progress at all.
set -uo pipefail
plan=$1 sim=$2 scripts=$3
ex=(--start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1)
source "$(dirname "$0")/cli_lib.sh"
"$plan" "${ex[@]}" -o t.yaml -q || { echo "FAIL planning"; exit 1; }

# Runs CMD... on a terminal of COLS columns; its stdout and stderr (\r\n lines) in tty.txt,
# the milliseconds it took in $took.
on_tty() {
  local cols=$1; shift
  local t0; t0=$(date +%s%N)
  script -qec "stty cols $cols; $(printf '%q ' "$@")" /dev/null >tty.txt 2>&1 </dev/null
  took=$(( ($(date +%s%N) - t0) / 1000000 ))
}
# The progress segments of tty.txt (between \r and \n, starting with a bar or a count) that contain
# TEXT: each at most COLS - 1 characters, at least one when the run took 2 s or more.
fits() {
  python3 - "$1" "$2" "$took" <<'PY'
import re, sys
cols, text, took = int(sys.argv[1]), sys.argv[2], float(sys.argv[3])
segs = [s for s in re.split(r"[\r\n]", open("tty.txt", errors="replace").read()) if text in s and re.match(r"[\[0-9]", s)]
long = [s for s in segs if len(s) > cols - 1]
assert not long, f"{len(long)} lines over {cols - 1} columns: {long[0]!r}"
assert segs or took < 2000, f"no progress line in {took} ms"
PY
}

mc=(t.yaml --plant sampled --trials 1000 --seed 3 --jobs 1)
"$sim" "${mc[@]}" --report quiet.yaml -q 2>err.txt
ok "trials --quiet: nothing on stderr" '[ ! -s err.txt ]'
t0=$(date +%s%N)
"$sim" "${mc[@]}" --report plain.yaml 2>err.txt
took=$(( ($(date +%s%N) - t0) / 1000000 ))
ok "trials off a terminal: plain lines" '! grep -q $'"'"'\r'"'"' err.txt && tail -1 err.txt | grep -q "/1000 validated ("'
ok "trials off a terminal: one line each 10 s at most" '[ "$(grep -c " trials, " err.txt)" -le $((took / 10000 + 1)) ]'
ok "trials report the same without progress" 'cmp -s quiet.yaml plain.yaml'
for cols in 40 200; do
  on_tty "$cols" "$sim" "${mc[@]}" --report "tty$cols.yaml"
  ok "trials at $cols columns: fitted" 'fits '"$cols"' "/1000 trials"'
  ok "trials at $cols columns: same report" 'cmp -s quiet.yaml tty'"$cols"'.yaml'
done
ok "trials at 200 columns: a bar, the successes" 'grep -q "\] [0-9]*/1000 trials  [0-9]* validated  ETA" tty.txt || [ "$took" -lt 2000 ]'
on_tty 40 "$sim" "${mc[@]}" --report q.yaml -q
ok "trials --quiet on a terminal: nothing" '! grep -q "trials" tty.txt'

"$plan" --workspace --resolution 2e-4 -o ws-quiet.yaml -q 2>err.txt
ok "workspace --quiet: nothing on stderr" '[ ! -s err.txt ]'
on_tty 60 "$plan" --workspace --resolution 2e-4 -o ws-tty.yaml
ok "workspace at 60 columns: fitted" 'fits 60 "grid rows"'
ok "workspace: the same YAML" 'cmp -s ws-quiet.yaml ws-tty.yaml'

opt=("${ex[@]}" --optimize torque --free-ts)
"$plan" "${opt[@]}" -o o-quiet.csv -q 2>err.txt
ok "optimize --quiet: nothing on stderr" '[ ! -s err.txt ]'
for cols in 30 120; do
  on_tty "$cols" "$plan" "${opt[@]}" -o "o-tty$cols.csv"
  ok "optimize at $cols columns: fitted" 'fits '"$cols"' " iterations"'
  ok "optimize at $cols columns: the same trajectory" 'cmp -s o-quiet.csv o-tty'"$cols"'.csv'
done
on_tty 120 "$plan" "${opt[@]}" -o - -q
ok "optimize -o - on a terminal with --quiet: only the CSV" '! grep -q "iterations" tty.txt && [ -s tty.txt ]'

# scripts/sweep-robustness: the same line (its formatter, at every width) and --quiet.
ok "sweep line fits every width" 'python3 - "$scripts/sweep-robustness" <<PY
import importlib.machinery, importlib.util, sys
loader = importlib.machinery.SourceFileLoader("sweep", sys.argv[1])
m = importlib.util.module_from_spec(importlib.util.spec_from_loader("sweep", loader)); loader.exec_module(m)
p = m.Progress(99999, "replays", False)
for done in (0, 17, 99999):
    p.done, p.details = done, ["point 3/32"]
    for w in range(20, 301):
        s = p.line(w, True, 12.5)
        assert len(s) <= w - 1 and f"{done}/99999" in s, (w, s)
    assert "\r" not in p.line(0, False, 12.5)
PY'
export FIVEBAR_PLAN=$plan FIVEBAR_SIM=$sim
python3 "$scripts/sweep-robustness" --problems 2 --jobs 2 -q -o sq.csv 2>err.txt
ok "sweep --quiet: nothing on stderr" '[ ! -s err.txt ] && [ -s sq.csv ]'
python3 "$scripts/sweep-robustness" --problems 2 --jobs 2 -o sp.csv 2>err.txt
ok "sweep off a terminal: plain lines, the same curves" '! grep -q $'"'"'\r'"'"' err.txt && cmp -s sq.csv sp.csv'

finish
