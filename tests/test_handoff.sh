#!/usr/bin/env bash
# The hand-off recipes of README "Hand-off to a controller" on a freshly planned CSV (the quick-start plan).
# Usage: test_handoff.sh cpp FIVEBAR_PLAN HANDOFF_CONTROLLER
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
  check "a task-only CSV is refused" 2 "--columns all or joints" sh -c "'$plan' -q --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1 --columns task -o task.csv && '$arg' task.csv"
fi
finish
