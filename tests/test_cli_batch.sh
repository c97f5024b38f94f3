#!/usr/bin/env bash
# End-to-end checks of fivebar-plan --generate, --batch and --merge: only valid generated problems,
# outputs independent of --jobs, shards that merge into the whole, resume after an interrupt equal
# to an uninterrupted run, failing problems reported without stopping the batch, bad input.
# Usage: test_cli_batch.sh PLAN_BIN DATA_DIR
set -uo pipefail
plan=$1 data=$2
source "$(dirname "$0")/cli_lib.sh"

# --- generate: valid problems only, deterministic ---
check "generate" 0 "wrote 60 problems" "$plan" --generate 60 --seed 5 -o gen.yaml
check "generate again, 1 job" 0 "" "$plan" --generate 60 --seed 5 --jobs 1 -o gen1.yaml
ok "generate is deterministic" 'cmp -s gen.yaml gen1.yaml'
check "generate csv" 0 "" "$plan" --generate 5 --seed 5 -o gen.csv
ok "csv is a prefix-stable subset" '[ "$(sed -n 2p gen.csv | cut -d, -f1)" = p0 ]'
check "every generated problem plans" 0 "60 ok, 0 failed" "$plan" --batch gen.yaml --out-dir all --jobs 2
ok "summary rows" '[ "$(wc -l < all/summary.csv)" = 61 ]'
ok "summary header" '[ "$(head -1 all/summary.csv)" = "id,status,message,start_x,start_y,singular_x,singular_y,end_x,end_y,t_cross,duration,peak_tau1,peak_tau2,objective,solver_status,verdict,success_rate,file" ]'
ok "60 trajectories" '[ "$(ls all/*.csv | grep -vc summary)" = 60 ]'

# --- jobs: identical outputs ---
check "one job" 0 "" "$plan" --batch gen.yaml --out-dir one --jobs 1 -q
ok "jobs 1 == jobs 2" 'diff -r one all >/dev/null'

# --- shards merge into the whole ---
for k in 1 2 3; do check "shard $k" 0 "" "$plan" --batch gen.yaml --out-dir sh --shard $k/3 -q; done
check "merge" 0 "merged" "$plan" --merge sh
ok "merged == whole" 'cmp -s sh/summary.csv all/summary.csv'
ok "shard files == whole" 'for f in all/p*.csv; do cmp -s "$f" "sh/${f#all/}" || exit 1; done'
"$plan" --generate 60 --seed 6 -o other.yaml -q
check "shard of another run" 0 "" "$plan" --batch other.yaml --out-dir sh_other --shard 2/3 -q

mkdir -p mix/.fivebar-batch
for k in 1 3; do cp sh/summary-$k-of-3.csv mix/; cp sh/.fivebar-batch/summary-$k-of-3.csv.run mix/.fivebar-batch/; done
cp sh_other/summary-2-of-3.csv mix/; cp sh_other/.fivebar-batch/summary-2-of-3.csv.run mix/.fivebar-batch/
check "merge refuses another run's shard" 2 "from another run" "$plan" --merge mix -o mixed.csv
check "one-shard run" 0 "" "$plan" --batch gen.yaml --out-dir single --shard 1/1 -q
check "one-shard merge" 0 "merged" "$plan" --merge single
ok "one shard == whole" 'cmp -s single/summary.csv all/summary.csv'
printf 'id,start_x,start_y,singular_x,singular_y,end_x,end_y\nsummary-1-of-2,0.1,0.3,0.0553109645,0.2,0,0.1\n' > coll.csv
check "id that names a summary" 2 "not start with '.' or 'summary'" "$plan" --batch coll.csv --out-dir coll
rm sh/summary-2-of-3.csv
check "merge with a missing shard" 2 "shard(s) 2 of 3 missing" "$plan" --merge sh -o m.csv
ok "no merged file" '[ ! -e m.csv ]'

# --- a failing problem is reported and does not stop the others ---
cat > mixed.yaml <<'Y'
problems:
  - {id: good, start: [0.1, 0.3], singular: [0.0553109645, 0.2], end: [0, 0.1]}
  - {id: paper, start: [0.1, 0.34], singular: [0.05475, 0.2], end: [0, 0.1]}
  - {id: snapped, start: [0.1, 0.3], singular: [0.05475, 0.2], end: [0, 0.1], snap: true}
Y
check "mixed batch" 1 "2 ok, 1 failed" "$plan" --batch mixed.yaml --out-dir mixed --simulate
ok "failure row names the problem-file key" 'grep -q "^paper,unreachable,\"start: (0.1, 0.34) is unreachable" mixed/summary.csv'
ok "no file for the failure" '[ ! -e mixed/paper.csv ] && [ -e mixed/good.csv ] && [ -e mixed/snapped.csv ]'
ok "verdict columns" 'grep -q "^good,ok,.*,validated,1,good.csv$" mixed/summary.csv'
cat > refused.yaml <<'Y'
problems:
  - {id: good, start: [0.1, 0.3], singular: [0.0553109645, 0.2], end: [0, 0.1]}
  - {id: late, start: [0.1, 0.3], singular: [0.0553109645, 0.2], end: [0, 0.1], t_cross: 1.5}
  - {id: fast, start: [0.1, 0.3], singular: [0.0553109645, 0.2], end: [0, 0.1], rate: 1e9}
Y
check "a refused value refuses its problem only" 1 "1 ok, 2 failed" "$plan" --batch refused.yaml --out-dir refused
ok "refusal row" 'grep -q "^late,bad_input,t_cross: 1.5 s must lie strictly between 0 and the duration 1 s," refused/summary.csv'
ok "rate refusal row" 'grep -q "^fast,bad_input,\"rate: 1e+09 Hz must be in (0, 1 MHz\]\"" refused/summary.csv || grep -q "^fast,bad_input,rate: 1e+09 Hz" refused/summary.csv'
ok "no file for a refused problem" '[ ! -e refused/late.csv ] && [ -e refused/good.csv ]'

# --- problems that ask for the optimiser ---
cat > opt.yaml <<'Y'
problems:
  - {id: torque, start: [0.1, 0.3], singular: [0.0553109645, 0.2], end: [0, 0.1], optimize: torque, solver: nlopt}
  - {id: auto, start: [0.1, 0.3], singular: auto, end: [0, 0.1], optimize: peak, solver: nlopt}
  - {id: infeasible, start: [0.1, 0.3], singular: [0.0553109645, 0.2], end: [0, 0.1], optimize: torque, solver: nlopt, torque_limit: 2}
  - {id: auto-closed, start: [0.1, 0.3], singular: auto, end: [0, 0.1]}
Y
check "optimiser batch" 1 "2 ok, 2 failed" "$plan" --batch opt.yaml --out-dir opt --format yaml
ok "objective and solver status" 'grep -q "^torque,ok,.*,86\.61[0-9]*,XTOL_REACHED,,,torque.yaml$" opt/summary.csv'
ok "auto crossing point chosen" 'grep "^auto,ok," opt/summary.csv | cut -d, -f6 | grep -qv auto'
ok "infeasible limit" 'grep -q "^infeasible,solver_failed,.*below the Coulomb friction" opt/summary.csv'
ok "auto needs an objective" 'grep -q "^auto-closed,bad_input,\"singular: auto needs an optimize objective" opt/summary.csv'
ok "optimization block" 'grep -q "^optimization:" opt/torque.yaml && ! grep -q "^    time:" opt/torque.yaml'
# Ipopt solves on two threads: Debian's MUMPS is not reentrant (two at once crashed the run), so
# they take turns; the outputs equal one job's, byte for byte.
cat > ipopt.yaml <<'Y'
problems:
  - {id: o1, start: [0.1, 0.3], singular: [0.0553109645, 0.2], end: [0, 0.1], optimize: torque}
  - {id: o2, start: [0.1, 0.3], singular: [0.0553109645, 0.2], end: [0, 0.1], optimize: peak}
  - {id: o3, start: [0.1, 0.3], singular: [0.0553109645, 0.2], end: [0, 0.1], optimize: torque, degree: 11}
  - {id: o4, start: [0.1, 0.3], singular: [0.0553109645, 0.2], end: [0, 0.1], optimize: time, torque_limit: 15}
Y
for i in 1 2 3; do check "ipopt batch, 2 jobs ($i)" 0 "4 ok, 0 failed" "$plan" --batch ipopt.yaml --out-dir ip2_$i --jobs 2; done
check "ipopt batch, 1 job" 0 "4 ok, 0 failed" "$plan" --batch ipopt.yaml --out-dir ip1 --jobs 1
ok "ipopt: jobs 2 == jobs 1" 'for i in 1 2 3; do diff -r ip1 ip2_$i >/dev/null || exit 1; done'

# --- interrupt, then resume == uninterrupted ---
"$plan" --generate 40 --seed 9 -o slow.yaml -q
"$plan" --batch slow.yaml --out-dir ref --simulate --trials 40 --jobs 2 -q; ref_code=$?
ok "reference run: 0 or 1 (some problems may not validate on every plant)" '[ $ref_code = 0 ] || [ $ref_code = 1 ]'
"$plan" --batch slow.yaml --out-dir cut --simulate --trials 40 --jobs 1 -q 2>cut.err &
pid=$!
sleep 0.7
kill -INT $pid
wait $pid; code=$?
ok "interrupted exit 130" '[ $code = 130 ]'
ok "interrupt message" 'grep -q "interrupted: .* run again with --resume" cut.err'
ok "no summary after interrupt" '[ ! -e cut/summary.csv ]'
ok "no temporary files" '! ls cut | grep -q "\.tmp\."'
check "resume" "$ref_code" "reused" "$plan" --batch slow.yaml --out-dir cut --simulate --trials 40 --jobs 2 --resume
ok "resumed == uninterrupted" 'diff -r ref cut >/dev/null'
ok "resume reused something" 'grep "problems (shard" err.txt | grep -vq " 0 reused,"'
echo garbage > cut/p05.csv
check "resume redoes a damaged output" "$ref_code" "" "$plan" --batch slow.yaml --out-dir cut --simulate --trials 40 --resume -q
ok "damaged output rebuilt" 'diff -r ref cut >/dev/null'
# A saved row edited (a forged peak) or swapped to another problem's id is redone, not trusted.
sed -i '4s/^p03,\([a-z_]*\),,/p02,\1,,/' cut/.fivebar-batch/p03.row
sed -i '4s/,[0-9.]*,\([0-9.]*\),,,/,0.0000001,\1,,,/' cut/.fivebar-batch/p04.row
check "resume redoes edited rows" "$ref_code" "" "$plan" --batch slow.yaml --out-dir cut --simulate --trials 40 --resume
ok "edited rows redone" 'grep "problems (shard" err.txt | grep -q " 38 reused," && diff -r ref cut >/dev/null'
# SIGKILL leaves temporaries (a killed run cleans nothing up); the resumed run removes them.
"$plan" --batch slow.yaml --out-dir killed --simulate --trials 40 --jobs 1 -q 2>/dev/null &
pid=$!
sleep 0.7
kill -KILL $pid
wait $pid 2>/dev/null
printf 'partial' > killed/summary.csv.tmp.999999; printf 'partial' > killed/p07.csv.tmp.999999
printf 'partial' > killed/.fivebar-batch/p07.row.tmp.999999
check "resume after SIGKILL" "$ref_code" "" "$plan" --batch slow.yaml --out-dir killed --simulate --trials 40 --jobs 2 --resume -q
ok "stale temporaries removed, the rest == uninterrupted" 'diff -r ref killed >/dev/null'
# A resume straight after the SIGKILL, the killed run not yet reaped (a zombie, or still being torn
# down): its temporaries are stale, not a live writer's (issue 33). Python's Popen does not reap
# until asked, so the killed process is a zombie while the resume runs; its temporary summary is
# made by name if the kill came before the run wrote it.
python3 - "$plan" "$ref_code" <<'PY' > zombie.txt 2>&1
import os, signal, subprocess, sys, time
plan, want = sys.argv[1], int(sys.argv[2])
args = [plan, "--batch", "slow.yaml", "--out-dir", "zombie", "--simulate", "--trials", "40", "--jobs", "2", "-q"]
p = subprocess.Popen(args, stderr=subprocess.DEVNULL)
for _ in range(2000):  # the run has made its directory (a loaded machine may take a while)
    if os.path.isdir("zombie/.fivebar-batch"): break
    time.sleep(0.01)
time.sleep(0.3)
os.kill(p.pid, signal.SIGKILL)
time.sleep(0.2)  # the kill has landed: the process is a zombie (not reaped)
state = open(f"/proc/{p.pid}/stat").read().rsplit(")", 1)[1].split()[0]
open(f"zombie/summary.csv.tmp.{p.pid}", "a").close()
r = subprocess.run(args + ["--resume"], stderr=subprocess.DEVNULL)
print(f"state {state} resume {r.returncode} want {want}")
p.wait()
PY
ok "resume straight after SIGKILL (zombie): == uninterrupted ($(cat zombie.txt))" \
  'grep -q "^state Z resume $ref_code want" zombie.txt && diff -r ref zombie >/dev/null'

# --- bad input: exit 2, named ---
check "missing file" 2 "--batch: nope.yaml: cannot open file" "$plan" --batch nope.yaml --out-dir x
check "no out dir" 2 "--out-dir" "$plan" --batch gen.yaml
check "bad shard" 2 "--shard: '4/3' is not K/N" "$plan" --batch gen.yaml --out-dir x --shard 4/3
check "trials without simulate" 2 "--trials: needs --simulate" "$plan" --batch gen.yaml --out-dir x --trials 3
check "planning option" 2 "--t-cross: does not apply to --batch" "$plan" --batch gen.yaml --out-dir x --t-cross 0.3
check "generate zero" 2 "--generate" "$plan" --generate 0
check "duplicate ids" 2 "duplicate id, ignoring case (first defined on line 2)" "$plan" --batch "$data/../tests/data/problems/duplicate_id.yaml" --out-dir x
check "unwritable out dir" 2 "--out-dir" "$plan" --batch gen.yaml --out-dir /proc/nope


# --- '-' for standard input and output ---
(cd single && "$plan" --merge . -o - -q) > merged_stdout.csv; code=$?
ok "merge -o -: the summary on stdout, file column relative to the working directory" '[ "$code" = 0 ] && cmp -s merged_stdout.csv single/summary.csv'
"$plan" --generate 3 --seed 5 -q -o - | "$plan" -q --batch - --out-dir from_stdin; code=$?
ok "--batch - reads the problems from stdin" '[ "$code" = 0 ] && [ "$(wc -l < from_stdin/summary.csv)" = 4 ]'
"$plan" --generate 3 --seed 5 -q -o g5.csv && "$plan" -q --batch - --out-dir from_stdin_csv < g5.csv; code=$?
ok "--batch - takes a CSV problem file too" '[ "$code" = 0 ] && cmp -s from_stdin/summary.csv from_stdin_csv/summary.csv'
check "--batch - garbage" 2 "--batch: <stdin>" "$plan" --batch - --out-dir bad_stdin <<< "problems: 5"
# --- a problem without singular: where the segment meets the locus (README "Problem files") ---
printf 'problems:\n  - {id: seg, start: [0.1, 0.3], end: [0, 0.1]}\n  - {id: twice, start: [-0.16, 0.15], end: [0.16, 0.15]}\n' > seg.yaml
check "segment points" 1 "1 ok, 1 failed" "$plan" --batch seg.yaml --out-dir seg
ok "segment point chosen and recorded" 'grep -q "^seg,ok,,0.1,0.3,0.0506387365,0.201277473,0,0.1," seg/summary.csv'
ok "two meetings refused alone" 'grep -q "^twice,bad_input,\"singular: not given, and the straight segment (-0.16, 0.15) -> (0.16, 0.15) meets the Type 2 locus 2 times" seg/summary.csv'
printf 'id,start_x,start_y,singular_x,singular_y,end_x,end_y\nseg,0.1,0.3,segment,segment,0,0.1\n' > seg.csv
check "segment in a CSV problem file" 0 "1 ok" "$plan" --batch seg.csv --out-dir segc
ok "same point from the CSV" '[ "$(sed -n 2p segc/summary.csv | cut -d, -f6,7)" = "0.0506387365,0.201277473" ]'
finish
