#!/usr/bin/env bash
# The hand-off recipes of README "Hand-off to a controller" on a freshly planned CSV (the quick-start plan).
# Usage: test_handoff.sh cpp FIVEBAR_PLAN HANDOFF_CONTROLLER | python FIVEBAR_PLAN SOURCE_DIR
# The python mode exits 77 (CTest SKIP_RETURN_CODE) when python3-pandas is missing.
set -uo pipefail
mode=$1 plan=$(realpath "$2") arg=$(realpath "$3")
source "$(dirname "$0")/cli_lib.sh"
check "plan the quick-start CSV" 0 "" "$plan" -q --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1 -o ex.csv
if [ "$mode" = cpp ]; then
  check "handoff_controller on the CSV" 0 "" "$arg" ex.csv
  ok "summary line" "grep -qE '^handoff_controller: 251 rows at 250 Hz, .* 0 allocations in the loop$' out.txt"
  check "handoff_controller on the YAML" 0 "" sh -c "'$plan' -q --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1 -o ex.yaml && '$arg' ex.yaml"
  check "paper ends" 0 "" sh -c "'$plan' -q --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1 --paper-ends -o pe.csv && '$arg' pe.csv"
  # Off the controller's grid: refused, naming the row.
  check "a 100 Hz CSV is refused" 2 "is not at t = k / 250 Hz" sh -c "'$plan' -q --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1 --rate 100 -o r100.csv && '$arg' r100.csv"
  check "a task-only CSV is refused" 2 "--columns all, the default" sh -c "'$plan' -q --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1 --columns task -o task.csv && '$arg' task.csv"
else
  /usr/bin/python3 -c "import pandas" 2>/dev/null || { echo "SKIPPED: python3-pandas not installed"; exit 77; }
  check "handoff.py --compare-parsers" 0 "" /usr/bin/python3 "$arg/examples/handoff.py" ex.csv --compare-parsers
  cat out.txt
  ok "round_trip reads every time exactly" "grep -q '^round_trip    : 0 of 251 grid times differ from k/250 (0 below), floor(t\*250) picks the wrong row for 0$' out.txt"
  ok "the friction split" "grep -qE '^handoff.py: 251 rows at 250 Hz, .*own friction vs tau_friction [0-9.e-]+ N·m$' out.txt"
  check "handoff.py without a sidecar" 0 "" sh -c "'$plan' -q --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1 --no-sidecar -o ns.csv && /usr/bin/python3 '$arg/examples/handoff.py' ns.csv"
  ok "no sidecar said" "grep -q 'no sidecar' out.txt"
fi
finish
