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
check "255-byte output name" 0 "" "$bin" "${ex[@]}" -o "$long_name" -q
ok "255-byte name written, no temporary left" '[ -s "$long_name" ] && ! ls -a | grep -q "\.tmp\."'
# A closed pipe is a write error (exit 2 with the reason), not a death by SIGPIPE (exit 141).
"$bin" "${ex[@]}" -o - 2>pipe_err.txt | head -c 10 >/dev/null; code=${PIPESTATUS[0]}
ok "closed pipe: exit 2" '[ "$code" = 2 ] && grep -q "^fivebar-plan: error: -o: standard output: writing failed: Broken pipe" pipe_err.txt'
# SIGINT while a long trajectory is written: exit 130 and no temporary left behind.
"$bin" "${ex[@]}" --rate 1e6 -o interrupted.csv -q & pid=$!  # 10^6 samples: the temporary lives ~1 s
for _ in $(seq 1000); do ls interrupted.csv.tmp.* >/dev/null 2>&1 && break; sleep 0.02; done
kill -INT $pid; wait $pid; code=$?
ok "SIGINT: exit 130" '[ "$code" = 130 ]'
no_file "SIGINT" interrupted.csv
finish
