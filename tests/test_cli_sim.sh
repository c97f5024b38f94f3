#!/usr/bin/env bash
# End-to-end checks of fivebar-sim and fivebar-plan --simulate: verdicts, exit codes, log and
# report files, bad input. Usage: test_cli_sim.sh PLAN_BIN SIM_BIN DATA_DIR
set -uo pipefail
plan=$1 sim=$2 data=$3
ex=(--start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1)
source "$(dirname "$0")/cli_lib.sh"

"$plan" "${ex[@]}" -o t.csv -q && "$plan" "${ex[@]}" -o t.yaml -q && "$plan" "${ex[@]}" --rate 1000 -o t1k.csv -q || { echo "FAIL planning"; exit 1; }

# --- verdicts ---
check "csv validated" 0 "fivebar-sim: VALIDATED: crossings 1 of 1 planned" "$sim" t.csv --log log.csv --report rep.yaml
ok "log header" '[ "$(head -1 log.csv)" = "t,x_des,y_des,x,y,q1_des,q2_des,q1,q2,e_q1,e_q2,e_cart,tau1_cmd,tau2_cmd,tau1,tau2,cond_a,model,assembly,assembly_des" ]'
ok "log rows: 1 s + 0.5 s hold at 1 kHz" '[ "$(wc -l < log.csv)" = 1502 ]'
ok "log has both models" 'cut -d, -f18 log.csv | sort -u | tr "\n" " " | grep -q "1 2"'
ok "log assembly goes +1 -> -1" '[ "$(sed -n 2p log.csv | cut -d, -f19)" = 1 ] && [ "$(tail -1 log.csv | cut -d, -f19)" = -1 ]'
ok "report" 'grep -q "^format: fivebar-sim-report" rep.yaml && grep -q "validated: true" rep.yaml && grep -q "crossed: true" rep.yaml'
check "yaml validated" 0 "VALIDATED" "$sim" t.yaml
check "1 kHz csv validated" 0 "VALIDATED" "$sim" t1k.csv
# A name without extension (a pipe) is read by content: a CSV header starts with its t column.
check "csv through a pipe" 0 "VALIDATED" "$sim" <(cat t.csv)
check "yaml through a pipe" 0 "VALIDATED" "$sim" <(cat t.yaml)
check "cut csv through a pipe" 2 ":11: row has 18 fields, expected 20" "$sim" <(head -n 11 t.csv | sed '$ s/,[^,]*,[^,]*$//')
# A user's own CSV: task columns only, 100 Hz (interpolated, joints from the robot model).
cut -d, -f2-8 t1k.csv | awk 'NR == 1 || (NR - 2) % 10 == 0' > user.csv
check "task-only 100 Hz csv" 0 "VALIDATED" "$sim" user.csv
check "single model, model errors" 1 "NOT VALIDATED (not_crossed)" "$sim" t.csv --controller single-model --plant scaled:m3=1.1,zz=1.05,fs=1.05,fv=1.05
check "multi model, model errors" 0 "VALIDATED" "$sim" t.csv --plant scaled:m3=1.1,zz=1.05,fs=1.05,fv=1.05
check "strict: saturation fails" 1 "NOT VALIDATED (saturated)" "$sim" t.csv --plant scaled:m3=1.1,zz=1.05,fs=1.05,fv=1.05 --strict
check "tight tolerance" 1 "NOT VALIDATED (final_error)" "$sim" t.csv --tolerance 1e-5
check "a torque jump above --max-torque-jump fails effort and --strict" 1 "NOT VALIDATED (saturated)" "$sim" t.csv --max-torque-jump 0.01 --strict
check "the same run without --strict passes, effort no" 0 "effort no" "$sim" t.csv --max-torque-jump 0.01
check "verdict parts apart" 1 "; crossed yes, accurate no, safe yes, effort yes" "$sim" t.csv --tolerance 1e-5
check "realistic profile crosses" 1 "crossed yes, accurate no, safe yes" "$sim" t.csv --plant-profile realistic
ok "--no-delay overrides the realistic profile's delay" '"$sim" t.csv --plant-profile realistic --no-delay --report nd.yaml 2>/dev/null; grep -q "delay: false" nd.yaml && "$sim" t.csv --plant-profile realistic --report d.yaml 2>/dev/null; grep -q "delay: true" d.yaml' 
check "realistic, desired+error, ki 10000" 0 "VALIDATED" "$sim" t.csv --plant realistic --friction-compensation desired+error --ki 10000
check "trials give each part" 1 "; crossed 40 (100.0 %, [91.2, 100.0]), accurate" "$sim" t.csv --plant realistic+sampled --trials 40 --seed 2
ok "report parts" '"$sim" t.csv --plant-profile realistic --report real.yaml 2>/dev/null; grep -q "parts: {crossed: true, accurate: false, safe: true, effort: false}" real.yaml && grep -q "plant_friction: coulomb" real.yaml && grep -q "profile: realistic" real.yaml'
check "engine mujoco refuses tanh" 2 "--plant-friction: tanh is not MuJoCo's" "$sim" t.csv --engine mujoco --plant-friction tanh
check "smoothing does not apply to coulomb" 2 "--plant-friction-smoothing: does not apply to --plant-friction coulomb" "$sim" t.csv --plant-friction coulomb --plant-friction-smoothing 0.01
check "unknown friction model" 2 "--plant-friction: 'viscous' is not one of tanh, coulomb, stribeck" "$sim" t.csv --plant-friction viscous
check "unknown compensation" 2 "--friction-compensation: 'both' is not one of" "$sim" t.csv --friction-compensation both
check "negative ki" 2 "--ki: -1 1/s³ must be in [0, 1e9]" "$sim" t.csv --ki -1
check "velocity noise out of range" 2 "--velocity-noise: 11 rad/s must be in [0, 10]" "$sim" t.csv --velocity-noise 11
check "profile contradicts plant" 2 "--plant-profile: 'ideal' contradicts --plant realistic" "$sim" t.csv --plant realistic --plant-profile ideal
check "plan --simulate" 0 "fivebar-sim: VALIDATED" "$plan" "${ex[@]}" --simulate
check "delay, quantisation" 0 "VALIDATED" "$sim" t.csv --delay --encoder-resolution 1e-4
# Optimised trajectories (issue 5) replayed with the multi-model law on the nominal plant.
"$plan" "${ex[@]}" --optimize torque --solver nlopt -o opt_torque.yaml -q || { echo "FAIL optimise"; exit 1; }
check "torque-optimal validated" 0 "VALIDATED: crossings 1 of 1" "$sim" opt_torque.yaml
"$plan" "${ex[@]}" --optimize time --solver nlopt -o opt_time.yaml -q || { echo "FAIL optimise time"; exit 1; }
check "time-optimal validated (it saturates)" 0 "VALIDATED: crossings 1 of 1" "$sim" opt_time.yaml

# --- Monte Carlo: deterministic whatever --jobs ---
"$sim" t.yaml --trials 40 --seed 3 --jobs 1 --report mc1.yaml 2>mc1.txt; c1=$?
"$sim" t.yaml --trials 40 --seed 3 --jobs 2 --report mc2.yaml 2>mc2.txt; c2=$?
ok "trials exit codes agree" '[ $c1 = $c2 ] && { [ $c1 = 0 ] || [ $c1 = 1 ]; }'
ok "trials line" 'grep -q "/40 validated (" mc1.txt && grep -q "Wilson 95 %" mc1.txt'
ok "trials reports identical" 'diff <(grep -v "^  jobs:" mc1.yaml) <(grep -v "^  jobs:" mc2.yaml) >/dev/null'
check "replay one trial" "$c1" "" "$sim" t.yaml --trial 7 --seed 3 --log trial7.csv

# --- bad input: exit 2, file and reason named, no output left ---
check "missing file" 2 "nope.csv" "$sim" nope.csv --log l.csv --report r.yaml
no_file "missing file log" l.csv; no_file "missing file report" r.yaml
check "extension" 2 "unknown extension" "$sim" t.txt
head -c 3000 t.csv > trunc.csv
check "truncated" 2 "trunc.csv:" "$sim" trunc.csv --report r.yaml
no_file "truncated report" r.yaml
cut -d, -f1-7 t.csv > cols.csv
check "missing column" 2 "ydd" "$sim" cols.csv
sed '5s/^\([^,]*,[^,]*\),[^,]*,/\1,nan,/' t.csv > nan.csv  # x
check "nan" 2 "nan.csv:5" "$sim" nan.csv
awk -F, 'NR == 6 { $2 = "0.001" } 1' OFS=, t.csv > time.csv
check "time not increasing" 2 "time.csv:6" "$sim" time.csv
awk -F, 'NR == 2 { $5 = "0.02" } 1' OFS=, t.csv > moving.csv  # xd
check "not at rest" 2 "moving.csv:2: the trajectory does not start at rest" "$sim" moving.csv
head -151 t.csv > cut.csv
check "not at rest at the end" 2 "cut.csv:151: the trajectory does not end at rest" "$sim" cut.csv
check "report over the input" 2 "--report: 't.csv' is the trajectory file; refusing to write over an input" "$sim" t.csv --report t.csv
check "negative trial" 2 "--trial" "$sim" t.csv --trial -5
check "duplicate scale factor" 2 "is given twice" "$sim" t.csv --plant scaled:m3=1.1,m3=0.9
check "another robot" 2 "planned for another robot or working mode" "$sim" t.csv --robot "$data/fivebar_small.yaml"
check "bad plant" 2 "--plant: unknown parameter 'm4'" "$sim" t.csv --plant scaled:m4=1.1
check "bad controller" 2 "--controller: 'pid' is not one of" "$sim" t.csv --controller pid
check "trials 0" 2 "--trials" "$sim" t.csv --trials 0
check "trials nominal" 2 "need --plant sampled" "$sim" t.csv --trials 5 --plant nominal
check "log with trials" 2 "--log" "$sim" t.csv --trials 5 --log l.csv
no_file "log with trials" l.csv
check "tolerance" 2 "--tolerance" "$sim" t.csv --tolerance -1
check "no trajectory" 2 "trajectory" "$sim"
check "another working mode" 2 "was planned in working mode +-, but IFMA five-bar is in working mode -+" "$sim" t.yaml --working-mode -+
check "cond threshold below 1" 2 "--cond-threshold: 0.5 must be > 1" "$sim" t.csv --cond-threshold 0.5
cp t.csv T.CSV
check "extension in any case" 0 "VALIDATED" "$sim" T.CSV
check "help" 0 "" "$sim" --help
ok "help example" 'grep -q "fivebar-sim traj.yaml --plant sampled --trials 200" out.txt'

# --- The robot a trajectory records, '-' for every file (README "Trajectory metadata") ---
mkdir -p bundle && cp "$data/fivebar_ifma.yaml" bundle/robot.yaml
(cd bundle && "$plan" "${ex[@]}" --robot robot.yaml -q -o b.csv && "$plan" "${ex[@]}" --robot robot.yaml -q -o b.yaml) || echo "FAIL bundle plan"
ok "recorded paths are relative to the trajectory" 'grep -qx "  file: robot.yaml" bundle/b.meta.yaml && grep -qx "  file: robot.yaml" bundle/b.yaml'
mv bundle moved
check "robot from the sidecar" 0 "robot IFMA five-bar from moved/robot.yaml (recorded in moved/b.meta.yaml, SHA-256 checked)" "$sim" moved/b.csv
check "robot from the yaml" 0 "robot IFMA five-bar from moved/robot.yaml (recorded in moved/b.yaml, SHA-256 checked)" "$sim" moved/b.yaml
check "--robot overrides" 0 "VALIDATED" "$sim" moved/b.yaml --robot "$data/fivebar_ifma.yaml"
ok "no robot line with --robot" '! grep -q "fivebar-sim: robot" err.txt'
echo "# edited" >> moved/robot.yaml
check "changed robot file" 2 "moved/b.yaml records robot file 'moved/robot.yaml' with SHA-256" "$sim" moved/b.yaml
ok "changed: says so and the fix" 'grep -q "(changed since planning); pass --robot FILE" err.txt'
rm moved/robot.yaml
check "missing robot file" 2 "moved/b.meta.yaml records robot file 'robot.yaml', which cannot be read" "$sim" moved/b.csv
check "stdin trajectory" 0 "VALIDATED" "$sim" - < t.csv
ok "stdin: bundled robot, said" 'grep -q "bundled; the trajectory records no robot file" err.txt'
"$sim" - -q --log - < t.yaml > piped_log.csv 2>err.txt; code=$?
ok "--log - writes the log to stdout" '[ "$code" = 0 ] && [ "$(head -1 piped_log.csv | cut -d, -f1-3)" = "t,x_des,y_des" ] && [ "$(wc -l < piped_log.csv)" = 1502 ]'
"$sim" t.yaml -q --report - --log l2.csv > piped_rep.yaml 2>err.txt; code=$?
ok "--report - writes the report to stdout" '[ "$code" = 0 ] && head -1 piped_rep.yaml | grep -qx "format: fivebar-sim-report" && [ -s l2.csv ]'
"$plan" "${ex[@]}" -q -o - | "$sim" - -q --report - > pipe2.yaml; code=$?
ok "plan | sim" '[ "$code" = 0 ] && grep -q "validated: true" pipe2.yaml'
check "stdin garbage" 2 "<stdin>" "$sim" - <<< "hello"
check "stdin twice" 2 "--robot: '-': standard input is already read by trajectory" "$sim" - --robot - < t.csv
# A robot read from standard input is no file: the bundled robot when it is that one by its SHA-256
# (issue 33), else refused with the fix.
"$plan" "${ex[@]}" -q --robot - -o robot_stdin.yaml < "$data/fivebar_ifma.yaml"
check "robot from stdin: the bundled one by its SHA-256" 0 "(bundled; robot_stdin.yaml records '-' with the same SHA-256)" "$sim" robot_stdin.yaml
sed 's/^name: .*/name: another/' "$data/fivebar_ifma.yaml" | "$plan" "${ex[@]}" -q --robot - -o robot_stdin2.yaml
check "another robot from stdin is not replayed blindly" 2 "robot_stdin2.yaml was planned with a robot read from standard input, and that robot is not the bundled one (SHA-256" "$sim" robot_stdin2.yaml
ok "... the fix named" 'grep -q "; pass --robot FILE to choose the robot$" err.txt'
check "... and with --robot it is" 0 "VALIDATED" "$sim" robot_stdin.yaml --robot "$data/fivebar_ifma.yaml"
cp t.csv side.csv && printf 'format: fivebar-trajectory-meta\nrobot: {file: r.yaml, sha: 1}\n' > side.meta.yaml
check "bad sidecar named" 2 "side.meta.yaml:2: robot.sha: unknown key 'sha'" "$sim" side.csv
check "bad sidecar: --robot does not skip reading it" 2 "side.meta.yaml" "$sim" side.csv --robot "$data/fivebar_ifma.yaml"
# --- crossing monitor (README "Crossing monitor") ---
check "monitor in the verdict" 0 "; monitor: crossed at 0.502 s" "$sim" t.yaml --report mon.yaml
ok "monitor block in the report" 'grep -q "^  monitor:" mon.yaml && grep -q "decision: crossed" mon.yaml && grep -q "plant: crossed" mon.yaml && grep -q "correct: true" mon.yaml && grep -q "alarm: false" mon.yaml'
check "turn-back alarm" 1 "; monitor: turned_back at 0.509 s, ALARM" "$sim" t.yaml --controller single-model --plant scaled:m3=1.1,zz=1.05,fs=1.05,fv=1.05
check "hold on alarm" 1 "crossed no, accurate no, safe yes" "$sim" t.yaml --controller single-model --plant scaled:m3=1.1,zz=1.05,fs=1.05,fv=1.05 --tracked-branch --on-alarm hold
check "bad --on-alarm" 2 "--on-alarm: 'stop' is not one of carry-on, hold" "$sim" t.yaml --on-alarm stop
check "monitor counts in a Monte Carlo" 1 "; monitor: 50 passages, 0 wrong, 0 ambiguous; 0 of 0 failed crossings missed, 0 false alarms" "$sim" t.yaml --trials 50 --report monmc.yaml
check "--require-confirmation keeps a confirmed crossing" 0 "; monitor: crossed at 0.502 s" "$sim" t.yaml --require-confirmation
check "--require-confirmation counts an unconfirmed one ambiguous" 1 "; monitor: 50 passages, 0 wrong, 1 ambiguous; 0 of 0 failed crossings missed, 1 false alarms" "$sim" t.yaml --trials 50 --require-confirmation
ok "Monte Carlo monitor block" 'grep -q "^    missed_failures: 0" monmc.yaml && grep -q "^    wrong_wilson95: \[0, " monmc.yaml'
# A sidecar that describes another CSV is refused, not trusted.
"$plan" "${ex[@]}" -q -o s1.csv && "$plan" "${ex[@]}" -q -o s2.csv --rate 100 && cp s2.meta.yaml s1.meta.yaml
check "stale sidecar" 2 "s1.meta.yaml:3: trajectory: describes 's2.csv', not 's1.csv' (a sidecar left from another CSV: remove it)" "$sim" s1.csv
sed 's/^trajectory: s2.csv/trajectory: s1.csv/' s2.meta.yaml > s1.meta.yaml
check "stale sidecar rows" 2 "says 101 rows, but 's1.csv' has 251" "$sim" s1.csv
# A YAML on stdin that records a relative robot path: relative to what is not known; the bundled
# robot when the record is its SHA-256 (moved/robot.yaml is a copy of it), else the fix (issue 33).
check "relative robot on stdin: the bundled one by its SHA-256" 0 "(bundled; <stdin> records 'robot.yaml' with the same SHA-256)" "$sim" - < moved/b.yaml
sed 's/^name: .*/name: another/' "$data/fivebar_ifma.yaml" > moved/other.yaml && "$plan" "${ex[@]}" -q --robot moved/other.yaml -o moved/o.yaml
check "another relative robot on stdin" 2 "<stdin> records robot file 'other.yaml' relative to a trajectory file, but was read from standard input, and that robot is not the bundled one (SHA-256" "$sim" - < moved/o.yaml
ok "... the fix named" 'grep -q "; pass --robot FILE to choose the robot$" err.txt'
check "absolute robot on stdin" 0 "robot IFMA five-bar from" "$sim" - < t.yaml
finish
