#!/usr/bin/env bash
# scripts/sweep-robustness and scripts/plot-robustness on 2 generated crossings (README
# "Robustness curves"): the CSV's shape, rates that agree with their counts, a figure, bad input.
set -uo pipefail
export FIVEBAR_PLAN=$1 FIVEBAR_SIM=$2
src=$(cd "$(dirname "$0")/.." && pwd)
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT; cd "$dir"
fail=0
ok() { if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; fail=1; fi; }
/usr/bin/python3 "$src/scripts/sweep-robustness" --problems 2 --jobs 2 -o c.csv 2>sweep.log
ok "sweep exits 0" '[ $? -eq 0 ]'
ok "header" '[ "$(head -1 c.csv)" = "variable,value,controller,part,passed,trials,rate,wilson_lo,wilson_hi" ]'
# 7 error sizes x 2 laws + 4 friction + 2 delay + 6 thresholds + 6 limits = 32 points, 5 parts each.
ok "rows" '[ "$(tail -n +2 c.csv | wc -l)" = 160 ]'
ok "rates and Wilson bounds agree with the counts" '/usr/bin/python3 - c.csv <<PY
import csv, sys
for r in csv.DictReader(open(sys.argv[1])):
    k, n, p, lo, hi = int(r["passed"]), int(r["trials"]), float(r["rate"]), float(r["wilson_lo"]), float(r["wilson_hi"])
    assert n == 2 and 0 <= k <= n and abs(p - k / n) < 1e-6 and lo <= p <= hi, r
PY'
ok "validated implies every part it needs" '/usr/bin/python3 - c.csv <<PY
import csv, sys, collections
g = collections.defaultdict(dict)
for r in csv.DictReader(open(sys.argv[1])): g[(r["variable"], r["value"], r["controller"])][r["part"]] = int(r["passed"])
for key, p in g.items(): assert p["validated"] <= min(p["crossed"], p["accurate"], p["safe"]), key
PY'
/usr/bin/python3 "$src/scripts/plot-robustness" c.csv -o fig.png
ok "figure" '[ -s fig.png ] && [ "$(head -c 4 fig.png | tail -c 3)" = PNG ]'
/usr/bin/python3 "$src/scripts/sweep-robustness" --problems 0 -o bad.csv 2>err.txt; code=$?
ok "--problems 0 refused, exit 2" '[ $code -eq 2 ] && grep -q "problems: 0 must be in 1..100000" err.txt && [ ! -e bad.csv ]'
echo "not,a,sweep" > bad.csv
/usr/bin/python3 "$src/scripts/plot-robustness" bad.csv -o x.png 2>err.txt; code=$?
ok "not a sweep CSV refused, exit 2" '[ $code -eq 2 ] && grep -q "not a sweep-robustness CSV" err.txt && [ ! -e x.png ]'
exit $fail
