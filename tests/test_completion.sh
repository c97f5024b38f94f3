#!/usr/bin/env bash
# Bash completion (completions/fivebar.bash): sourced, then its functions called as bash-completion
# calls them. Every option of each tool's --help is offered; files where a file is read or written
# (filtered by extension); the values of every enumerated option.
# Usage: test_completion.sh COMPLETION_FILE FIVEBAR_PLAN FIVEBAR_SIM
set -uo pipefail
comp=$(realpath "$1") plan=$(realpath "$2") sim=$(realpath "$3")
source "$(dirname "$0")/cli_lib.sh"
# shellcheck disable=SC1090
source "$comp"
# complete FUNCTION WORD...: the words of a command line, the last one being completed
complete_words() {
  local fn=$1; shift
  COMP_WORDS=("$@"); COMP_CWORD=$((${#COMP_WORDS[@]} - 1)); COMPREPLY=()
  "$fn" 2>/dev/null
  printf '%s\n' "${COMPREPLY[@]}" | sort
}
ok "fivebar-plan is bound" 'complete -p fivebar-plan | grep -q _fivebar_plan'
ok "fivebar-sim is bound" 'complete -p fivebar-sim | grep -q _fivebar_sim'
for tool in plan sim; do
  bin=$plan fn=_fivebar_plan; [ $tool = sim ] && bin=$sim fn=_fivebar_sim
  "$bin" --help | grep -oE '^  (-[a-z],)?--[a-z][a-z0-9-]*(,--[a-z][a-z0-9-]*)?' | tr ',' '\n' | sed 's/^ *//' | sort -u > help_$tool.txt
  complete_words $fn fivebar-$tool - > offered_$tool.txt
  missing=$(comm -23 help_$tool.txt offered_$tool.txt | tr '\n' ' ')
  ok "fivebar-$tool: all $(wc -l < help_$tool.txt) options of --help offered (missing: $missing)" '[ -z "$missing" ]'
  extra=$(comm -13 help_$tool.txt offered_$tool.txt | tr '\n' ' ')
  ok "fivebar-$tool: no option that --help lacks (extra: $extra)" '[ -z "$extra" ]'
done
ok "a prefix narrows the options" '[ "$(complete_words _fivebar_plan fivebar-plan --opt)" = "--optimize" ]'

# Files: by extension, directories always (to descend into them).
mkdir -p sub && touch robot.yaml traj.csv notes.txt sub/x.yaml
ok "--robot: yaml files" '[ "$(complete_words _fivebar_plan fivebar-plan --robot "")" = "$(printf "robot.yaml\nsub")" ]'
ok "-o: csv and yaml" '[ "$(complete_words _fivebar_plan fivebar-plan -o "")" = "$(printf "robot.yaml\nsub\ntraj.csv")" ]'
ok "--batch: problem files" '[ "$(complete_words _fivebar_plan fivebar-plan --batch "")" = "$(printf "robot.yaml\nsub\ntraj.csv")" ]'
ok "--curves: csv" '[ "$(complete_words _fivebar_plan fivebar-plan --workspace --curves "")" = "$(printf "sub\ntraj.csv")" ]'
ok "--out-dir: directories" '[ "$(complete_words _fivebar_plan fivebar-plan --out-dir "")" = "sub" ]'
ok "fivebar-sim: the trajectory" '[ "$(complete_words _fivebar_sim fivebar-sim "")" = "$(printf "robot.yaml\nsub\ntraj.csv")" ]'
ok "fivebar-sim --log: csv" '[ "$(complete_words _fivebar_sim fivebar-sim t.csv --log "")" = "$(printf "sub\ntraj.csv")" ]'
ok "fivebar-sim --report: yaml" '[ "$(complete_words _fivebar_sim fivebar-sim t.csv --report "")" = "$(printf "robot.yaml\nsub")" ]'
ok "into a directory" '[ "$(complete_words _fivebar_sim fivebar-sim --robot sub/)" = "sub/x.yaml" ]'

# Enumerated values (the words --help names for each).
values() { complete_words "$@" | tr '\n' ' ' | sed 's/ $//'; }
ok "--optimize" '[ "$(values _fivebar_plan fivebar-plan --optimize "")" = "peak robustness time torque" ]'
ok "--solver" '[ "$(values _fivebar_plan fivebar-plan --solver "")" = "ipopt nlopt" ]'
ok "--criterion" '[ "$(values _fivebar_plan fivebar-plan --criterion "")" = "reciprocal wp-zero" ]'
ok "--format" '[ "$(values _fivebar_plan fivebar-plan --format "")" = "csv yaml" ]'
ok "--columns" '[ "$(values _fivebar_plan fivebar-plan --columns "")" = "all joints task" ]'
ok "--errors" '[ "$(values _fivebar_plan fivebar-plan --errors "")" = "box: sampled" ]'
ok "--singular" '[ "$(values _fivebar_plan fivebar-plan --singular "")" = "auto" ]'
ok "plan --plant-profile" '[ "$(values _fivebar_plan fivebar-plan --plant-profile "")" = "ideal realistic" ]'
ok "plan --working-mode" '[ "$(values _fivebar_plan fivebar-plan --working-mode "")" = "++ +- -+ -- elbows-in elbows-out" ]'
ok "sim --working-mode" '[ "$(values _fivebar_sim fivebar-sim --working-mode "")" = "++ +- -+ -- elbows-in elbows-out" ]'
ok "--controller" '[ "$(values _fivebar_sim fivebar-sim --controller "")" = "multi-model single-model" ]'
ok "--plant" '[ "$(values _fivebar_sim fivebar-sim --plant "")" = "box: nominal realistic realistic+box: realistic+sampled realistic+scaled: sampled scaled:" ]'
ok "sim --plant-profile" '[ "$(values _fivebar_sim fivebar-sim --plant-profile "")" = "ideal realistic" ]'
ok "--engine" '[ "$(values _fivebar_sim fivebar-sim --engine "")" = "mujoco native" ]'
ok "--plant-friction" '[ "$(values _fivebar_sim fivebar-sim --plant-friction "")" = "coulomb stribeck tanh" ]'
ok "--friction-compensation" '[ "$(values _fivebar_sim fivebar-sim --friction-compensation "")" = "desired desired+error measured none" ]'
ok "--on-alarm" '[ "$(values _fivebar_sim fivebar-sim --on-alarm "")" = "carry-on hold" ]'
ok "a number: nothing offered" '[ -z "$(values _fivebar_sim fivebar-sim --trials "")" ]'
# The enumerations are the tools' own: each value offered is accepted (exit 0 or 1, not 2).
"$plan" --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1 -q -o t.csv
for v in multi-model single-model; do
  "$sim" t.csv -q --controller $v; code=$?; ok "--controller $v accepted (exit $code)" '[ "$code" != 2 ]'; done
for v in tanh coulomb stribeck; do
  "$sim" t.csv -q --plant-friction $v; code=$?; ok "--plant-friction $v accepted (exit $code)" '[ "$code" != 2 ]'; done
for v in measured desired desired+error none; do
  "$sim" t.csv -q --friction-compensation $v; code=$?; ok "--friction-compensation $v accepted (exit $code)" '[ "$code" != 2 ]'; done
for v in carry-on hold; do
  "$sim" t.csv -q --on-alarm $v; code=$?; ok "--on-alarm $v accepted (exit $code)" '[ "$code" != 2 ]'; done
for v in elbows-out +-; do check "--working-mode $v accepted" 0 "" "$plan" --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1 -q --working-mode $v; done
for v in wp-zero reciprocal; do check "--criterion $v accepted" 0 "" "$plan" --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1 -q --criterion $v; done
finish
