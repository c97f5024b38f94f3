#!/usr/bin/env bash
# End-to-end checks of fivebar-plan: exit codes, messages, atomic output. Usage: test_cli.sh BIN
set -uo pipefail
bin=$1
ex=(--start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1)
source "$(dirname "$0")/cli_lib.sh"

check "plans the example" 0 "crossing planned and validated" "$bin" "${ex[@]}" -o a.csv
[ "$(head -1 a.csv)" = "k,t,x,y,xd,yd,xdd,ydd,q1,q2,q1d,q2d,q1dd,q2dd,tau1,tau2,tau1_friction,tau2_friction,cond_a,model" ] && pass=$((pass+1)) || { echo "FAIL header"; fail=$((fail+1)); }
[ "$(wc -l < a.csv)" = 252 ] && pass=$((pass+1)) || { echo "FAIL rows: $(wc -l < a.csv)"; fail=$((fail+1)); }
check "yaml" 0 "wrote" "$bin" "${ex[@]}" -o a.yaml
grep -q "^polynomial:" a.yaml && pass=$((pass+1)) || { echo "FAIL yaml polynomial"; fail=$((fail+1)); }
check "stdout csv" 0 "" "$bin" "${ex[@]}" -o - -q
[ "$(head -1 out.txt | cut -d, -f2)" = t ] && [ ! -s err.txt ] && pass=$((pass+1)) || { echo "FAIL -o - / --quiet"; fail=$((fail+1)); }
check "rate" 0 "1001 samples at 1000 Hz" "$bin" "${ex[@]}" --rate 1000 -o r.csv
check "extension in any case" 0 "wrote          X.CSV (251 samples at 250 Hz, csv)" "$bin" "${ex[@]}" -o X.CSV
ok "X.CSV is the CSV" 'cmp -s X.CSV a.csv'
check "fix named by its flag" 2 "pass --snap to move there" "$bin" --start 0.1,0.3 --singular 0.05475,0.2 --end 0,0.1

# Bad input: exit 2, the input named, no file written.
check "eq. 26 start" 2 "--start: (0.1, 0.34) is unreachable in working mode +-: |C - A| = 0.41681 m > l1 + l2 = 0.40180 m, out of reach by 15.008 mm" \
  "$bin" --start 0.1,0.34 --singular 0.05475,0.2 --end 0,0.1 -o e.csv
no_file "eq. 26 start" e.csv
check "paper singular" 2 "is 0.1538 mm from the Type 2 locus" "$bin" --start 0.1,0.3 --singular 0.05475,0.2 --end 0,0.1 -o e.csv
no_file "paper singular" e.csv
check "snap" 0 "snapped        singular point moved 0.1538 mm" "$bin" --start 0.1,0.3 --singular 0.05475,0.2 --snap --end 0,0.1 -o s.csv
check "same side" 2 "--end: start (0.1, 0.3) and end (0.1, 0.25) are in the same assembly mode" "$bin" --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0.1,0.25 -o e.csv
no_file "same side" e.csv
check "bad pair" 2 "--start: '0.1;0.3' is not a pair X,Y" "$bin" --start '0.1;0.3' --singular 0.05,0.2 --end 0,0.1
check "nan" 2 "--end: 'nan,0.1' is not finite" "$bin" --start 0.1,0.3 --singular 0.05,0.2 --end nan,0.1
check "t-cross" 2 "--t-cross: 1.5 s must lie strictly between 0 and the duration 1 s" "$bin" "${ex[@]}" --t-cross 1.5 -o e.csv
no_file "t-cross" e.csv
check "degree" 2 "--degree: 9 must be in 10..15" "$bin" "${ex[@]}" --degree 9
check "paper degree" 2 "--degree: 7 must be in 8..15" "$bin" "${ex[@]}" --paper-ends --degree 7
check "criterion" 2 "--criterion: 'foo' is not one of" "$bin" "${ex[@]}" --criterion foo
check "format" 2 "cannot tell the format of 'x.txt'" "$bin" "${ex[@]}" -o x.txt
no_file "format" x.txt
check "robot file" 2 "--robot: " "$bin" "${ex[@]}" --robot /nonexistent.yaml
check "missing option" 2 "--end is required" "$bin" --start 0.1,0.3 --singular 0.05,0.2
check "unwritable" 2 "-o: " "$bin" "${ex[@]}" -o /nonexistent-dir/x.csv

# A failed run never overwrites a good file.
cp a.csv keep.csv
check "no overwrite" 2 "unreachable" "$bin" --start 0.1,0.34 --singular 0.05475,0.2 --end 0,0.1 -o a.csv
cmp -s a.csv keep.csv && pass=$((pass+1)) || { echo "FAIL good file overwritten"; fail=$((fail+1)); }

# --help carries a worked example that runs; --version.
"$bin" --help > help.txt; [ $? = 0 ] && pass=$((pass+1)) || { echo "FAIL --help exit"; fail=$((fail+1)); }
example=$(grep -m1 '^  fivebar-plan ' help.txt | sed 's/^  fivebar-plan //')
[ -n "$example" ] || { echo "FAIL no example in --help"; fail=$((fail+1)); }
# shellcheck disable=SC2086
check "help example" 0 "crossing planned" "$bin" $example
check "version" 0 "" "$bin" --version
grep -q "fivebar-plan 0" out.txt && pass=$((pass+1)) || { echo "FAIL version text"; fail=$((fail+1)); }

# A 255-byte name (the file system's limit) has no room for ".tmp.<pid>": its temporary is named by hash.
long_name=$(printf 'a%.0s' $(seq 251)).csv
check "255-byte name: no room for the sidecar" 2 "--sidecar: the metadata file's default name '${long_name%.csv}.meta.yaml' has 261 bytes, more than the 255 of a file name; pass --sidecar FILE or --no-sidecar" "$bin" "${ex[@]}" -o "$long_name" -q
no_file "255-byte name refused" "$long_name"
check "255-byte output name" 0 "" "$bin" "${ex[@]}" -o "$long_name" -q --no-sidecar
ok "255-byte name written, no temporary left" '[ -s "$long_name" ] && ! ls -a | grep -q "\.tmp\."'
# A closed pipe ends the run quietly with exit 141 (README "Exit codes", issue 33), not a death by
# SIGPIPE, not a "Broken pipe" error; no temporary is left.
"$bin" "${ex[@]}" -o - -q 2>pipe_err.txt | head -c 10 >/dev/null; code=${PIPESTATUS[0]}
ok "closed pipe: exit 141, quietly ($code)" '[ "$code" = 141 ] && [ ! -s pipe_err.txt ] && ! ls -a | grep -q "\.tmp\."'
# SIGINT while a long trajectory is written: exit 130 and no temporary left behind.
"$bin" "${ex[@]}" --rate 1e6 -o interrupted.csv -q & pid=$!  # 10^6 samples: the temporary lives ~1 s
for _ in $(seq 1000); do ls interrupted.csv.tmp.* >/dev/null 2>&1 && break; sleep 0.02; done
kill -INT $pid; wait $pid; code=$?
ok "SIGINT: exit 130" '[ "$code" = 130 ]'
no_file "SIGINT" interrupted.csv
# --- The trajectory file a controller takes (README "Trajectory ends", "CSV columns", "Trajectory metadata") ---
# A column by name: col FILE NAME ROW (ROW 1 = first sample; 0 = last).
col() { awk -F, -v n="$2" -v r="$3" 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == n) c = i; next }
  { last = $c } NR - 1 == r { print $c; found = 1 } END { if (!found && r == 0) print last }' "$1"; }
small() { awk -v x="$1" -v b="$2" 'BEGIN { exit !(x + 0 <= b && x + 0 >= -b) }'; }
check "default ends" 0 "zero end accelerations" "$bin" "${ex[@]}" -o ends.csv
ok "summary names the sidecar" 'grep -q "metadata       ends.meta.yaml" err.txt'
for c in xdd ydd q1dd q2dd tau1 tau2 tau1_friction tau2_friction; do
  ok "first $c ~ 0" "small $(col ends.csv $c 1) 1e-9" && ok "last $c ~ 0" "small $(col ends.csv $c 0) 1e-9"
done
check "paper ends" 0 "degree 8" "$bin" "${ex[@]}" --paper-ends -o paper.csv
ok "paper ends: an acceleration step at t = 0" "! small $(col paper.csv xdd 1) 0.1"
ok "k is the row index" '[ "$(col ends.csv k 1)" = 0 ] && [ "$(col ends.csv k 0)" = 250 ]'
ok "friction is most of tau1 at mid-path" "awk -v t=$(col ends.csv tau1 100) -v f=$(col ends.csv tau1_friction 100) 'BEGIN { exit !(f * t > 0 && f / t > 0.5) }'"
ok "sidecar written" '[ -s ends.meta.yaml ] && grep -qx "format: fivebar-trajectory-meta" ends.meta.yaml'
robot_sha=$(sha256sum "$(dirname "$bin")/../../data/fivebar_ifma.yaml" | cut -d" " -f1)
ok "sidecar robot hash is the file's" "grep -qx '  sha256: $robot_sha' ends.meta.yaml"
ok "sidecar rate, rows, crossing" 'grep -qx "rate: 250" ends.meta.yaml && grep -qx "rows: 251" ends.meta.yaml && grep -qx "  time: 0.5" ends.meta.yaml && grep -qx "ends: rest-acceleration" ends.meta.yaml'
check "joint columns" 0 "" "$bin" "${ex[@]}" -q --columns joints -o j.csv
ok "joint header" '[ "$(head -1 j.csv)" = "k,t,q1,q2,q1d,q2d,q1dd,q2dd,tau1,tau2,tau1_friction,tau2_friction" ] && grep -q "^columns: \[k, t, q1," j.meta.yaml'
mkdir -p meta
check "custom columns" 0 "" "$bin" "${ex[@]}" -q --columns t,tau2,tau1 -o c.csv --sidecar meta/c.yaml
ok "custom header, sidecar where asked" '[ "$(head -1 c.csv)" = "t,tau2,tau1" ] && [ -s meta/c.yaml ] && [ ! -e c.meta.yaml ]'
check "no sidecar" 0 "" "$bin" "${ex[@]}" -q -o n.csv --no-sidecar
no_file "no sidecar" n.meta.yaml
check "stdout has no sidecar" 0 "" "$bin" "${ex[@]}" -q -o -
no_file "stdout sidecar" -.meta.yaml
check "yaml on stdout" 0 "" "$bin" "${ex[@]}" -q -o - --format yaml
ok "yaml on stdout records rate and hash" 'grep -qx "rate: 250" out.txt && grep -qx "  sha256: $robot_sha" out.txt'
check "bad columns" 2 "--columns: 'q3' is not a column" "$bin" "${ex[@]}" -o bc.csv --columns t,q3
no_file "bad columns" bc.csv
check "sidecar unwritable" 2 "--sidecar: " "$bin" "${ex[@]}" -o sw.csv --sidecar /nonexistent-dir/m.yaml
no_file "sidecar unwritable: no csv either" sw.csv
# --- Without --singular: where the straight segment meets the locus (README "Choosing the crossing point") ---
check "auto crossing point" 0 "crossing point (0.0506387365, 0.201277473), where the straight segment meets the locus (49.4 % along it)" "$bin" --start 0.1,0.3 --end 0,0.1 -o auto.csv
ok "auto: planned and written" '[ -s auto.csv ]'
check "segment meets twice" 2 "--singular: not given, and the straight segment (-0.16, 0.15) -> (0.16, 0.15) meets the Type 2 locus 2 times (at (-0.139023767, 0.15), (0.139794205, 0.15)): start and end are in the same assembly mode" "$bin" --start -0.16,0.15 --end 0.16,0.15 -o e.csv
no_file "segment meets twice" e.csv
check "segment leaves the workspace" 2 "--singular: not given, and the straight segment (0.1, 0.3) -> (0.3, 0.1) leaves the workspace of working mode +- at (0.216211, 0.183789)" "$bin" --start 0.1,0.3 --end 0.3,0.1 -o e.csv
check "segment never meets" 2 "does not meet the Type 2 locus: start and end are in the same assembly mode" "$bin" --start 0.1,0.3 --end 0.1,0.25 -o e.csv
no_file "segment never meets" e.csv

# --- --robot - (the robot file from standard input) ---
robot_file="$(dirname "$bin")/../../data/fivebar_ifma.yaml"
"$bin" "${ex[@]}" --robot - -q -o from_stdin.yaml < "$robot_file"; code=$?
ok "--robot -: planned" '[ "$code" = 0 ] && grep -qx "  file: \"-\"" from_stdin.yaml && grep -qx "  sha256: $robot_sha" from_stdin.yaml'
"$bin" "${ex[@]}" -q -o from_file.yaml
ok "--robot -: same trajectory as from the file" '[ "$(grep -A3 "^polynomial:" from_stdin.yaml)" = "$(grep -A3 "^polynomial:" from_file.yaml)" ]'
check "--robot - bad" 2 "--robot: <stdin>" "$bin" "${ex[@]}" --robot - -o e.csv <<< "robot: 5"
no_file "--robot - bad" e.csv
# --- a sidecar left from another run ---
check "sidecar with -o -" 2 "--sidecar: does not apply to -o -" "$bin" "${ex[@]}" -o - --sidecar s.yaml
"$bin" "${ex[@]}" -q -o stale.csv && "$bin" "${ex[@]}" -q -o stale.csv --no-sidecar 2>err.txt
ok "--no-sidecar removes the sidecar of the CSV it replaces" '[ ! -e stale.meta.yaml ] && [ -s stale.csv ]'
finish
