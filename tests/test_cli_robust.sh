#!/usr/bin/env bash
# README "Robust crossings" end to end: fivebar-plan --optimize robustness on the bundled example
# (a short search), its summary and the YAML's robustness and controller records, fivebar-sim
# replaying with the recorded cond threshold (and --cond-threshold over it), the CSV sidecar's
# record, and bad input (exit 2, the option, the value and the reason, no file).
# Usage: test_cli_robust.sh PLAN_BIN SIM_BIN
set -uo pipefail
plan=$1 sim=$2
source "$(dirname "$0")/cli_lib.sh"
ex=(--start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1)
short=(--optimize robustness --errors box:m3=0.10,zz=0.05,fs=0.05,fv=0.05 --trials 20 --max-evaluations 8)

# The bundled example: the closed form already crosses every box plant of a short search.
check "no gain" 0 "closed form kept: no improvement found" "$plan" "${ex[@]}" "${short[@]}" --jobs 2 -o k.yaml
ok "the summary says what it searched" 'grep -qF "search         8 variables, 8 candidates" err.txt'
ok "the in-sample figure is labelled as such" 'grep -qF "(not the result)" err.txt'
ok "the closed form is still certified" 'grep -qF "certification:" k.yaml && grep -qF "box_corners: 16" k.yaml && grep -qF "result: closed_form" k.yaml'
ok "the closed form kept records no threshold" '! grep -qF "controller:" k.yaml'

# A generated crossing (--generate 1 --seed 14) whose closed form turns back on 3.6 % of the box.
g=(--start -0.12178922992718727,0.091659727357006296 --singular -0.090401377982997216,0.18580136201929109
   --end -0.034497492939945695,0.35347397406305614 --t-cross 0.35934070143473512 --duration 0.99935076966163494)
gs=(--optimize robustness --errors box:m3=0.10,zz=0.05,fs=0.05,fv=0.05 --trials 40 --max-evaluations 10)
check "robust design" 0 "robust design: certified on 1000 fresh plants" "$plan" "${g[@]}" "${gs[@]}" --jobs 2 -o r.yaml
ok "both designs certified on the same plants" 'grep -qF "    closed form  crossed and safe" err.txt && grep -qF "    candidate    crossed and safe" err.txt'
ok "the YAML records the search and the certification" \
  'grep -qF "result: robust" r.yaml && grep -qF "certification:" r.yaml && grep -qF "  trials: 1000" r.yaml'
ok "the candidate and the paired test" 'grep -qF "  candidate:" r.yaml && grep -qF "paired: {gained: " r.yaml'
threshold=$(sed -n '/^controller:/,/^[a-z]/s/^  cond_threshold: \(.*\)/\1/p' r.yaml)
ok "a robust result records its threshold for the controller" '[ -n "$threshold" ]'
check "fivebar-sim replays it" 0 "crossed yes" "$sim" r.yaml --report rep.yaml
ok "with the recorded threshold" "grep -qF \"cond_threshold: $threshold\" rep.yaml"
check "--cond-threshold overrides it" 0 "" "$sim" r.yaml --cond-threshold 30 --report rep30.yaml
ok "the override is what ran" 'grep -qF "cond_threshold: 30" rep30.yaml'
check "robust design, CSV" 0 "" "$plan" "${g[@]}" "${gs[@]}" --jobs 2 -o r.csv -q
ok "the sidecar records the threshold" "grep -qF \"cond_threshold: $threshold\" r.meta.yaml"
check "the sidecar's threshold reaches fivebar-sim" 0 "" "$sim" r.csv --report repc.yaml
ok "from the sidecar" "grep -qF \"cond_threshold: $threshold\" repc.yaml"
check "the same with 1 job" 0 "" "$plan" "${g[@]}" "${gs[@]}" --jobs 1 -o r1.csv -q
ok "results do not depend on --jobs" 'cmp -s r.csv r1.csv'

# --- bad input: exit 2, the option named, nothing written ---
for args in "--errors box:m3=0.6" "--errors box:m3=-0.1" "--errors nominal" "--trials 19" "--budget 0" \
            "--certify-trials 999" "--ts-bounds 0.9,0.1" "--cond-threshold-bounds 0.5,40" "--duration-bounds 2,3" \
            "--plant-profile real" "--max-evaluations 0"; do
  read -r -a a <<<"$args"
  check "bad: $args" 2 "${a[0]}" "$plan" "${ex[@]}" --optimize robustness "${a[@]}" -o bad.yaml
  no_file "bad: $args" bad.yaml
done
check "bounds that admit no design" 2 "--optimize: no design within the searched bounds (t_s/t_f 0.001..0.01, cond threshold 10..90) passes the planner's checks: all 19 candidates refused" \
  "$plan" "${ex[@]}" --optimize robustness --ts-bounds 0.001,0.01 --trials 20 --max-evaluations 20 -o bad.yaml
no_file "bounds that admit no design" bad.yaml
check "a search cut short before it could tell" 0 "(the search was cut short and every candidate it ran was refused); writing the closed form" \
  "$plan" "${ex[@]}" --optimize robustness --ts-bounds 0.001,0.01 --trials 20 --max-evaluations 6 -o cut.yaml
ok "it wrote the closed form" 'grep -qF "result: closed_form" cut.yaml'
check "a solver option" 2 "--solver: does not apply to --optimize robustness" "$plan" "${ex[@]}" --optimize robustness --solver nlopt -o bad.yaml
check "a robustness option alone" 2 "--budget: applies to --optimize robustness only" "$plan" "${ex[@]}" --budget 5 -o bad.yaml
check "--trials without robustness" 2 "--trials: does not apply to planning one crossing" "$plan" "${ex[@]}" --trials 5
no_file "refused" bad.yaml
check "box plants in fivebar-sim" 0 "" "$sim" k.yaml --plant box:m3=0.1 --trials 20 -q
check "a bad box in fivebar-sim" 2 "--plant: error '0.7' for m3 must be a relative error in [0, 0.5]" "$sim" r.yaml --plant box:m3=0.7
finish
