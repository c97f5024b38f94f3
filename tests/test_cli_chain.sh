#!/usr/bin/env bash
# Chains of crossings on the command line (docs/chains.md): the flags, the CSV and its sidecar, bad
# input (exit 2, nothing written), and the fivebar-sim replay. Usage: test_cli_chain.sh PLAN_BIN SIM_BIN DATA_DIR
set -uo pipefail
plan=$1 sim=$2 data=$3
source "$(dirname "$0")/cli_lib.sh"
# The docs' cycle: large aspect -> upper locus arc -> inner oval (via) -> lower arc -> large aspect.
cyc=(--start 0.1,0.3 --singular 0.0553109645,0.2 --via 0,0.1 --singular 0,-0.028738366462 --end 0,-0.1)

check "cycle planned" 0 "fivebar-plan: chain of 2 crossings planned and validated" "$plan" "${cyc[@]}" -o cyc.csv
ok "summary: assembly sequence" 'grep -qF "assembly       +1 -> -1 -> +1" err.txt'
ok "summary: segment 1" 'grep -qF "segment 1      t = 0 .. 1 s: crossing at t = 0.5000 s (planned 0.5000 s), assembly +1 -> -1" err.txt'
ok "summary: segment 2" 'grep -qF "segment 2      t = 1 .. 2 s: crossing at t = 1.5000 s (planned 1.5000 s), assembly -1 -> +1" err.txt'
ok "1 s per crossing by default: 501 rows at 250 Hz" '[ "$(wc -l < cyc.csv)" = 502 ]'
ok "k and t continuous, no duplicated join row" 'awk -F, "NR > 1 && (\$1 != NR - 2 || (NR > 2 && \$2 <= t)) {bad = 1} {t = \$2} END {exit bad}" cyc.csv'
# (the polynomial evaluated at its end: the via and rest to rounding, 1e-12 as in tests/test_chain.cpp)
ok "the join row is the via at rest" 'awk -F, "function a(v) {return v < 0 ? -v : v} \$1 == 250 {f = 1; exit !(\$2 == 1 && a(\$3) < 1e-12 && a(\$4 - 0.1) < 1e-12 && a(\$5) + a(\$6) + a(\$7) + a(\$8) < 1e-12)} END {exit !f}" cyc.csv'
ok "sidecar lists both crossings" '[ "$(grep -c "^  - {time: .*start_assembly" cyc.meta.yaml)" = 2 ] && grep -qF "  - {time: 0.5, point: [0.055310964499999997, 0.20000000000000001], start_assembly: 1, end_assembly: -1}" cyc.meta.yaml && grep -qF "  - {time: 1.5, point: [0, -0.028738366461999999], start_assembly: -1, end_assembly: 1}" cyc.meta.yaml'
ok "sidecar lists the via" 'grep -qF "  - {time: 1, pose: [0, 0.10000000000000001]}" cyc.meta.yaml && ! grep -q "^crossing:" cyc.meta.yaml && grep -qF "rows: 501" cyc.meta.yaml'

# The replay: the simulator counts the CSV's own det A sign changes.
check "fivebar-sim replays the chain" 0 "fivebar-sim: VALIDATED: crossings 2 of 2 planned, assembly +1 (planned +1)" "$sim" cyc.csv
ok "the monitor sees both crossings, no alarm" 'grep -q "monitor: crossed at 0.5[0-9]* s, crossed at 1.5[0-9]* s$" err.txt'
check "plan --simulate" 0 "fivebar-sim: VALIDATED: crossings 2 of 2 planned" "$plan" "${cyc[@]}" --simulate
check "task columns replay too" 0 "VALIDATED: crossings 2 of 2" bash -c "'$plan' ${cyc[*]} --columns task -o task.csv -q && '$sim' task.csv"

# Times and limits.
check "via time and crossing times" 0 "segment 2      t = 1.2 .. 2.5 s: crossing at t = 1.9000 s (planned 1.9000 s)" \
  "$plan" --start 0.1,0.3 --singular 0.0553109645,0.2 --via 0,0.1@1.2 --singular 0,-0.028738366462 --end 0,-0.1 --duration 2.5 --t-cross 0.6 --t-cross 1.9
check "limits that hold" 0 "|qd| 2.028, 2.026 rad/s (limits 3, 3)" "$plan" "${cyc[@]}" --joint-velocity-limit 3 --joint-acceleration-limit 50
check "-o - writes the CSV to stdout" 0 "" "$plan" "${cyc[@]}" -o - -q
ok "stdout CSV" '[ "$(wc -l < out.txt)" = 502 ] && [ ! -e -.meta.yaml ]'

# Bad input: exit 2, the input named, no file left.
bad() {  # NAME TEXT ARGS...: exit 2 with TEXT, and neither bad.csv nor its sidecar written
  local name=$1 text=$2; shift 2
  check "$name" 2 "$text" "$plan" "$@" -o bad.csv
  no_file "$name" bad.csv
  no_file "$name" bad.meta.yaml
}
bad "vias missing" "fivebar-plan: error: --via: 2 crossing point(s) need exactly 1 via(s), one between each two crossings; got 0" \
  --start 0.1,0.3 --singular 0.0553109645,0.2 --singular 0,-0.028738366462 --end 0,-0.1
bad "a via too many" "--via: 2 crossing point(s) need exactly 1 via(s), one between each two crossings; got 2" "${cyc[@]}" --via 0,0.05
bad "unreachable via" "--via #1: via 1: (0.5, 0.5) is unreachable in working mode +-: |C - A| = 0.81302 m > l1 + l2 = 0.40180 m, out of reach by 411.225 mm (leg 1)" \
  --start 0.1,0.3 --singular 0.0553109645,0.2 --via 0.5,0.5 --singular 0,-0.028738366462 --end 0,-0.1
bad "via on the start's side" "--via #1: segment 1 of 2 (start (0.1, 0.3) -> crossing point 1 (0.055311, 0.2) -> via 1 (-0.1, 0.3), t = 0 .. 1 s): start and via 1 are in the same assembly mode (+1)" \
  --start 0.1,0.3 --singular 0.0553109645,0.2 --via -0.1,0.3 --singular 0,-0.028738366462 --end 0,-0.1
bad "crossing time outside its segment" "--t-cross #2: the 2nd crossing time 0.9 s lies outside its segment: crossing 2 must come strictly between 1 s (via 1) and 2 s (end)" \
  "${cyc[@]}" --t-cross 0.5 --t-cross 0.9
bad "one --t-cross for two crossings" "--t-cross: has 1 time(s) for 2 crossing point(s)" "${cyc[@]}" --t-cross 0.5
bad "via time past the end" "--via #1: via 1 at 2.5 s: the via times must increase strictly from 0 (start) and stay below the duration 2 s" \
  --start 0.1,0.3 --singular 0.0553109645,0.2 --via 0,0.1@2.5 --singular 0,-0.028738366462 --end 0,-0.1
bad "via time not a number" "--via: '0,0.1@soon': 'soon' after @ is not a time (s)" \
  --start 0.1,0.3 --singular 0.0553109645,0.2 --via 0,0.1@soon --singular 0,-0.028738366462 --end 0,-0.1
bad "off-locus second crossing" "--singular #2: segment 2 of 2 (via 1 (0, 0.1) -> crossing point 2 (0.05, -0.03) -> end (0, -0.1), t = 1 .. 2 s): (0.05, -0.03) is 7.9931 mm from the Type 2 locus" \
  --start 0.1,0.3 --singular 0.0553109645,0.2 --via 0,0.1 --singular 0.05,-0.03 --end 0,-0.1
bad "a limit the chain breaks" "trajectory: segment 2 of 2 (via 1 (0, 0.1) -> crossing point 2 (0, -0.0287384) -> end (0, -0.1), t = 1 .. 2 s) (times from the segment's start): at t = 0.4496 s joint 1 velocity |q1d| = 2.02758 rad/s exceeds its limit 1.5 rad/s" \
  "${cyc[@]}" --joint-velocity-limit 1.5
bad "--optimize refused" "--optimize: does not apply to a chain of crossings (2 --singular, 1 --via): optimising a chain is not in scope" "${cyc[@]}" --optimize torque
bad "--singular auto refused" "--singular: 'auto' needs --optimize, which a chain does not take" \
  --start 0.1,0.3 --singular auto --via 0,0.1 --singular 0,-0.028738366462 --end 0,-0.1
check "YAML refused" 2 "-o: a chain of crossings is written as CSV only (with its sidecar): the YAML format records one crossing polynomial" "$plan" "${cyc[@]}" -o bad.yaml
no_file "YAML refused" bad.yaml
check "one crossing, two --t-cross" 2 "--t-cross: is given 2 times for one crossing" \
  "$plan" --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1 --t-cross 0.4 --t-cross 0.6
# A failed run leaves a good file as it was.
cp cyc.csv keep.csv && cp cyc.meta.yaml keep.meta.yaml
check "failure over a good file" 2 "--via #1" "$plan" --start 0.1,0.3 --singular 0.0553109645,0.2 --via 0.5,0.5 --singular 0,-0.028738366462 --end 0,-0.1 -o cyc.csv
ok "good file untouched" 'cmp -s cyc.csv keep.csv && cmp -s cyc.meta.yaml keep.meta.yaml'
# One --singular is the single crossing, as before.
check "single crossing unchanged" 0 "fivebar-plan: crossing planned and validated" "$plan" --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1 -o one.csv
ok "single sidecar has crossing, no crossings" 'grep -qx "crossing:" one.meta.yaml && grep -qx "  time: 0.5" one.meta.yaml && ! grep -q "^crossings:" one.meta.yaml'
finish
