#!/usr/bin/env bash
# End-to-end checks of fivebar-plan --workspace: outputs, formats, bad input. Usage: test_workspace_cli.sh BIN
set -uo pipefail
bin=$1
data=$(cd "$(dirname "$0")/../data" && pwd)
source "$(dirname "$0")/cli_lib.sh"

check "workspace" 0 "with crossing  aspects #0 #1 #2" "$bin" --workspace -o ws.yaml --curves ws.csv
ok "yaml format" "grep -q '^format: fivebar-workspace' ws.yaml"
ok "yaml gain" "grep -q '^  gain_percent: 31\.' ws.yaml"
ok "yaml map" "grep -q '^  rows:' ws.yaml"
ok "csv header" "[ \"\$(head -1 ws.csv)\" = 'curve,kind,closed,index,x,y,crossable' ]"
ok "csv kinds" "grep -q ',type1,' ws.csv && grep -q ',type2,' ws.csv"
check "stdout" 0 "" "$bin" --workspace -o - -q --resolution 0.004
ok "stdout yaml" "head -1 out.txt | grep -q '^format: fivebar-workspace' && [ ! -s err.txt ]"
check "mode" 0 "working mode -+" "$bin" --workspace --working-mode elbows-in --resolution 0.004
check "small robot" 0 "aspects" "$bin" --workspace --robot "$data/fivebar_small.yaml" --resolution 0.002

# Bad input: exit 2, the input named, no file written.
check "yaml only" 2 "-o: 'w.csv': the workspace analysis is written as YAML" "$bin" --workspace -o w.csv
no_file "yaml only" w.csv
check "plan option" 2 "--start: does not apply to --workspace" "$bin" --workspace --start 0.1,0.3 -o w.yaml
no_file "plan option" w.yaml
check "resolution" 2 "--resolution: 0 m must be in [1e-5, 0.1]" "$bin" --workspace --resolution 0 -o w.yaml
check "refine" 2 "--refine: 100 must be in 1..64" "$bin" --workspace --refine 100 -o w.yaml
no_file "refine" w.yaml
check "curves ext" 2 "--curves: 'c.txt': expected a .csv file" "$bin" --workspace --curves c.txt
check "curves dir" 2 "--curves: /nonexistent-dir/c.csv: cannot create temporary file" "$bin" --workspace --curves /nonexistent-dir/c.csv -o w.yaml
no_file "curves dir" w.yaml
check "mode name" 2 "--working-mode: 'foo' is not one of" "$bin" --workspace --working-mode foo
check "robot" 2 "--robot: " "$bin" --workspace --robot /nonexistent.yaml -o w.yaml
no_file "robot" w.yaml
check "plan still needs poses" 2 "--start is required (or --workspace" "$bin" --end 0,0.1


# --- '-' for standard output ---
check "curves to stdout" 0 "" "$bin" --workspace -q -o ws_side.yaml --curves -
ok "curves on stdout" '[ "$(head -1 out.txt)" = "curve,kind,closed,index,x,y,crossable" ] && [ -s ws_side.yaml ]'
check "both to stdout" 2 "--curves: '-' is also the -o stream; give one of them a file name" "$bin" --workspace -q -o - --curves -
finish
