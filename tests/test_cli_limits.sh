#!/usr/bin/env bash
# README "Limits" end to end: the robot file's limits section, the command-line overrides, the
# refusal (exit 2, the time, joint, value and limit, no file), the slower duration it suggests,
# the YAML's record of the limits, fivebar-sim on it, and limits in batch problem files.
# Usage: test_cli_limits.sh PLAN_BIN SIM_BIN DATA_DIR
set -uo pipefail
plan=$1 sim=$2 data=$3
source "$(dirname "$0")/cli_lib.sh"
ex=(--start 0.1,0.3 --end 0,0.1)

# --- command-line limits ---
check "limits met" 0 "limits         |qd| 1.107, 1.254 rad/s (limits 3, 3)" "$plan" "${ex[@]}" --joint-velocity-limit 3 --joint-acceleration-limit 100 -o ok.csv
ok "file written" '[ -s ok.csv ]'
check "velocity limit" 2 "joint 2 velocity |q2d| = 1.25423 rad/s exceeds its limit 1.2 rad/s (limits.joint_velocity)" \
  "$plan" "${ex[@]}" --joint-velocity-limit 2,1.2 -o v.csv
no_file "velocity limit" v.csv
no_file "velocity limit sidecar" v.meta.yaml
ok "the refusal names the time" 'grep -qF "at t = 0.7453 s" err.txt'
t_f=$(sed -n 's/.*over t_f = \([0-9.]*\) s (t_s = \([0-9.]*\) s).*/\1/p' err.txt)
t_s=$(sed -n 's/.*over t_f = \([0-9.]*\) s (t_s = \([0-9.]*\) s).*/\2/p' err.txt)
check "the suggested duration meets it" 0 "" "$plan" "${ex[@]}" --joint-velocity-limit 2,1.2 --duration "$t_f" --t-cross "$t_s" -q
check "acceleration limit" 2 "joint 1 acceleration |q1dd| = 8.80113 rad/s² exceeds its limit 8 rad/s²" "$plan" "${ex[@]}" --joint-acceleration-limit 8
# Without limits too, the summary's peaks are the checker's grid's, not the output rows' (issue 33):
# a 1 ms plan has 2 rows at 250 Hz, both at rest, but a feedforward torque of 2.9e5 N·m.
check "1 ms plan: the checker's peaks" 0 "peak |tau|     219331.059 N·m (joint 1), 286113.510 N·m (joint 2); limit 20 N·m" \
  "$plan" --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1 --duration 0.001 --t-cross 0.0005 -o short.csv
ok "1 ms plan: the torque warning" 'grep -q "WARNING        the feedforward torque exceeds the robot" err.txt && grep -q "peak |qd|      1059.140 rad/s" err.txt'
ok "1 ms plan: its grid, 1000 intervals" 'grep -q "^fivebar-plan: crossing planned and validated on a 1000 kHz grid$" err.txt'
check "1 ms chain: the checker's peaks" 0 "segment 1      t = 0 .. 0.001 s: crossing at t = 0.0005 s (planned 0.0005 s), assembly +1 -> -1, peak |tau| 219331.059, 286113.510 N·m" \
  "$plan" --start 0.1,0.3 --singular 0.0553109645,0.2 --via 0,0.1 --singular 0,-0.028738366462 --end 0,-0.1 --duration 0.002 \
  --t-cross 0.0005 --t-cross 0.0015 -o short_chain.csv
ok "1 ms chain: the torque warning" 'grep -q "WARNING        the feedforward torque exceeds the robot" err.txt'
check "task speed limit" 2 "end-effector speed |v| = 0.316829 m/s exceeds the task-space speed limit 0.3 m/s" "$plan" "${ex[@]}" --task-speed-limit 0.3
for bad in nan 0 -1 inf 1,0 abc 1,2,3; do
  check "bad velocity limit '$bad'" 2 "--joint-velocity-limit: " "$plan" "${ex[@]}" --joint-velocity-limit "$bad" -o bad.csv
  no_file "bad limit" bad.csv
done
check "bad speed limit" 2 "--task-speed-limit: 0 m/s must be > 0" "$plan" "${ex[@]}" --task-speed-limit 0

# --- the robot file's limits section ---
{ cat "$data/fivebar_ifma.yaml"; printf 'limits:\n  joint_velocity: [1.2, 1.2]\n  joint_range: [[0, 3], [-3, 3]]\n'; } > limited.yaml
check "robot file limit" 2 "exceeds its limit 1.2 rad/s (limits.joint_velocity)" "$plan" "${ex[@]}" --robot limited.yaml
check "the command line overrides the file" 0 "" "$plan" "${ex[@]}" --robot limited.yaml --joint-velocity-limit 2 -o y.yaml -q
ok "the YAML records the limits it was checked with" 'grep -qF "joint_velocity: [2, 2]" y.yaml && grep -qF "joint_range: [[0, 3], [-3, 3]]" y.yaml'
check "fivebar-sim replays it" 0 "crossed yes" "$sim" y.yaml
# The plant against the limits (README "Limits"): the recorded limits, or --joint-velocity-limit.
check "plan at a limit the plant will pass" 0 "" "$plan" "${ex[@]}" --joint-velocity-limit 1.26 -o at.csv -q
ok "the sidecar records the limits" 'grep -qF "joint_velocity: [1.26, 1.26]" at.meta.yaml'
check "the plant exceeds it in closed loop" 0 "effort no (the plant exceeds a joint velocity limit)" "$sim" at.csv
check "fivebar-sim's own limit" 0 "effort yes" "$sim" at.csv --joint-velocity-limit 2
check "a bad limit in fivebar-sim" 2 "--joint-velocity-limit: '-2' rad/s must be > 0" "$sim" at.csv --joint-velocity-limit -2
{ cat "$data/fivebar_ifma.yaml"; printf 'limits:\n  joint_range: [[1.5, 3], [-3, 3]]\n'; } > ranged.yaml
check "joint range" 2 "joint 1 is at q1 = " "$plan" "${ex[@]}" --robot ranged.yaml
ok "by how much" 'grep -qF "outside its range [1.5, 3] rad by" err.txt'

# --- batch problem files ---
cat > p.yaml <<'Y'
problems:
  - {id: free, start: [0.1, 0.3], end: [0.0, 0.1]}
  - {id: slow, start: [0.1, 0.3], end: [0.0, 0.1], joint_velocity_limit: 1.0}
  - {id: slower, start: [0.1, 0.3], end: [0.0, 0.1], joint_velocity_limit: 1.0, duration: 1.3, t_cross: 0.65}
  - {id: bad, start: [0.1, 0.3], end: [0.0, 0.1], joint_acceleration_limit: -3}
Y
check "batch with limits" 1 "2 ok, 2 failed" "$plan" --batch p.yaml --out-dir b
ok "the limited problem fails with the reason" 'grep -q "^slow,validation_failed,.*joint 2 velocity" b/summary.csv'
ok "the bad limit is named" 'grep -qF "bad,bad_input,joint_acceleration_limit: -3 must be > 0" b/summary.csv'
ok "no file for the failures" '[ ! -e b/slow.csv ] && [ ! -e b/bad.csv ] && [ -e b/slower.csv ]'
check "a limit for the whole batch" 1 "1 ok, 3 failed" "$plan" --batch p.yaml --out-dir b2 --task-speed-limit 0.3
check "resume after a changed limit redoes the rows" 1 "" "$plan" --batch p.yaml --out-dir b --resume --task-speed-limit 0.3 -q
ok "resumed rows follow the new limit" 'grep -q "^free,validation_failed,.*task-space speed" b/summary.csv'
finish
