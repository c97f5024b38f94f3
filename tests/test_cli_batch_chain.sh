#!/usr/bin/env bash
# Chains of crossings in batch problem files (README "Problem files", docs/chains.md): a chain
# problem runs through the same chain job as `fivebar-plan --singular P1 --via V --singular P2`
# (byte-identical CSV and sidecar), is refused alone with the key and index, gives the same outputs
# on 1 and 2 jobs, and --resume redoes a row whose via changed. Usage: test_cli_batch_chain.sh PLAN_BIN SIM_BIN DATA_DIR
set -uo pipefail
plan=$1 sim=$2 data=$3
source "$(dirname "$0")/cli_lib.sh"
P1='[0.0553109645, 0.2]' P2='[0, -0.028738366462]'  # the docs' cycle: upper arc, then lower arc on x = 0
cat > chains.yaml <<Y
problems:
  - {id: single, start: [0.1, 0.3], singular: $P1, end: [0, 0.1]}
  - {id: one, start: [0.1, 0.3], singular: [$P1], end: [0, 0.1]}
  - {id: cycle, start: [0.1, 0.3], singular: [$P1, $P2], via: [[0, 0.1]], end: [0, -0.1]}
  - {id: timed, start: [0.1, 0.3], singular: [$P1, $P2], via: [[0, 0.1]], via_time: [1.2], t_cross: [0.6, 1.9], duration: 2.5, end: [0, -0.1]}
  - {id: badvia, start: [0.1, 0.3], singular: [$P1, $P2], via: [[0.5, 0.5]], end: [0, -0.1]}
  - {id: latevia, start: [0.1, 0.3], singular: [$P1, $P2], via: [[0, 0.1]], via_time: [2.5], end: [0, -0.1]}
Y
check "chain batch" 1 "4 ok, 2 failed" "$plan" --batch chains.yaml --out-dir b2 --jobs 2 --simulate
# The row of a chain: the first crossing point and time, the chain's duration, the peaks over the
# chain (16.647, 16.628 N·m: segment 2's, as fivebar-plan's chain summary prints them), on the
# checker's 10 kHz grid, not the 250 Hz rows' (issue 33).
ok "cycle row" 'grep -qx "cycle,ok,,0.1,0.3,0.0553109645,0.2,0,-0.1,0.5,2,16.6468679,16.6280139,,,validated,1,cycle.csv" b2/summary.csv'
ok "timed row: first crossing at 0.6 s of 2.5 s" 'grep -q "^timed,ok,,0.1,0.3,0.0553109645,0.2,0,-0.1,0.6,2.5,.*,validated,1,timed.csv$" b2/summary.csv'
# The same motion as one crossing: a chain of one point with the single's defaults (1 s, crossing at 0.5 s).
ok "single row" 'grep -q "^single,ok,,0.1,0.3,0.0553109645,0.2,0,0.1,0.5,1,10.1733089,11.8364003,,,validated,1,single.csv$" b2/summary.csv'
ok "a chain of one == the single crossing" 'cmp -s b2/one.csv b2/single.csv && [ -e b2/one.meta.yaml ] && [ ! -e b2/single.meta.yaml ]'
ok "bad via refused alone, named by key and index" 'grep -q "^badvia,unreachable,\"via\[0\]: via 1: (0.5, 0.5) is unreachable in working mode +-: |C - A| = 0.81302 m > l1 + l2 = 0.40180 m" b2/summary.csv'
ok "late via time refused alone" 'grep -q "^latevia,bad_input,via_time\[0\]: via 1 at 2.5 s: the via times must increase strictly from 0 (start) and stay below the duration 2 s," b2/summary.csv'
ok "no files for refused problems" '[ ! -e b2/badvia.csv ] && [ ! -e b2/badvia.meta.yaml ] && [ ! -e b2/latevia.csv ]'

# One implementation: the batch's chain output is the command line's, byte for byte (the sidecar
# differs only in the name of its CSV).
mkdir cli && (cd cli && "$plan" --start 0.1,0.3 --singular 0.0553109645,0.2 --via 0,0.1 --singular 0,-0.028738366462 --end 0,-0.1 -o cycle.csv -q)
ok "batch cycle.csv == fivebar-plan's" 'cmp -s b2/cycle.csv cli/cycle.csv'
ok "batch sidecar == fivebar-plan's" 'cmp -s b2/cycle.meta.yaml cli/cycle.meta.yaml'
ok "sidecar lists both crossings and the via" '[ "$(grep -c "^  - {time: .*start_assembly" b2/cycle.meta.yaml)" = 2 ] && grep -qF "  - {time: 1, pose: [0, 0.10000000000000001]}" b2/cycle.meta.yaml'
check "fivebar-sim replays the batch's chain" 0 "VALIDATED: crossings 2 of 2 planned" "$sim" b2/cycle.csv
check "timed chain replays" 0 "VALIDATED: crossings 2 of 2 planned" "$sim" b2/timed.csv
ok "crossings at the planned 0.6 and 1.9 s" 'grep -q "monitor: crossed at 0.6[0-9]* s, crossed at 1.9[0-9]* s$" err.txt'

# --jobs does not change a byte.
check "one job" 1 "4 ok, 2 failed" "$plan" --batch chains.yaml --out-dir b1 --jobs 1 --simulate
ok "jobs 1 == jobs 2" 'diff -r b1 b2 >/dev/null'

# --resume: unchanged rows reused; a changed via (or a lost sidecar) redoes that row alone.
check "resume, unchanged" 1 "6 reused" "$plan" --batch chains.yaml --out-dir b1 --jobs 2 --simulate --resume
sed 's/via: \[\[0, 0.1\]\], via_time: \[1.2\]/via: [[0.01, 0.1]], via_time: [1.2]/' chains.yaml > moved.yaml
ok "the edit moved one via" '[ "$(diff chains.yaml moved.yaml | grep -c "^>")" = 1 ]'
cp b1/timed.csv timed.before.csv
check "resume after a changed via" 1 "5 reused" "$plan" --batch moved.yaml --out-dir b1 --jobs 2 --simulate --resume
ok "the moved via's row is redone" '! cmp -s b1/timed.csv timed.before.csv && grep -qF "pose: [0.01, 0.10000000000000001]" b1/timed.meta.yaml'
check "fresh run of the moved file" 1 "0 reused" "$plan" --batch moved.yaml --out-dir fresh --jobs 1 --simulate
ok "resumed == fresh" 'diff -r b1 fresh >/dev/null'
rm b1/cycle.meta.yaml
check "resume after a lost sidecar" 1 "5 reused" "$plan" --batch moved.yaml --out-dir b1 --simulate --resume
ok "sidecar written again" 'diff -r b1 fresh >/dev/null'

# --format yaml: a chain is CSV only; it is refused alone.
check "YAML format" 1 "1 ok, 5 failed" "$plan" --batch chains.yaml --out-dir by --format yaml
ok "chain refused under --format yaml" 'grep -q "^cycle,bad_input,--format yaml: a chain of crossings is written as CSV only (with its sidecar)" by/summary.csv' 
ok "no YAML for a chain" '[ ! -e by/cycle.yaml ] && [ -e by/single.yaml ]'

# Bad files: exit 2 naming file, line, problem and key; nothing run, nothing written.
printf 'problems:\n  - {id: c, start: [0.1, 0.3], singular: [%s, %s], end: [0, -0.1]}\n' "$P1" "$P2" > novia.yaml
check "vias missing" 2 "--batch: novia.yaml:2: problem 'c'.via: 2 crossing point(s) need exactly 1 via(s), one between each two crossings; got 0" \
  "$plan" --batch novia.yaml --out-dir nv
ok "nothing written" '[ ! -e nv ]'
printf 'id,start_x,start_y,singular_x,singular_y,end_x,end_y,via\n' > chain.csv
check "CSV has no chain columns" 2 "chain.csv:1: column 'via': a chain of crossings (several crossing points with vias) is written in a YAML problem file only" \
  "$plan" --batch chain.csv --out-dir nc
mkdir -p blocked/cycle.meta.yaml
check "a directory where a sidecar goes" 2 "--out-dir: blocked/cycle.meta.yaml: is a directory where problem 'cycle' writes its trajectory's sidecar" \
  "$plan" --batch chains.yaml --out-dir blocked
ok "refused before any problem ran" '[ ! -e blocked/single.csv ] && [ ! -e blocked/summary.csv ]'
finish
