#!/usr/bin/env bash
# Hostile input, table-driven (README "Bad input"): every case must exit with its code (2 for bad
# input), print "<tool>: error: " with its pattern on stderr, leave the good output files that were
# there before byte for byte, and leave no new file behind. Usage: test_hostile.sh PLAN SIM DATA
set -uo pipefail
plan=$1 sim=$2 data=$3
source "$(dirname "$0")/cli_lib.sh"

ex=(--start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1)
# --- the good files every case may point at, and the outputs that must survive ---
cp "$data/fivebar_ifma.yaml" robot.yaml
"$plan" "${ex[@]}" -o good.csv -q && "$plan" "${ex[@]}" -o good.yaml -q || { echo "FAIL setup"; exit 1; }
"$plan" --generate 3 --seed 1 -o probs.yaml -q && "$plan" --generate 3 --seed 1 -o probs.csv -q || { echo "FAIL setup"; exit 1; }
mkdir -p dir.csv dir.yaml emptydir
echo "GOOD" > keep.csv; echo "GOOD" > keep.yaml; echo "GOOD" > keep.log; echo "GOOD" > keep.rep
mkfifo fifo 2>/dev/null || true
# A full disk: as root, a private copy of /dev/full (a tool that replaced it by mistake would then
# replace this one, not the machine's); otherwise /dev/full itself, which only root could replace.
full=/dev/full
if [ "$(id -u)" = 0 ] && mknod full c 1 7 2>/dev/null; then full=$PWD/full; fi
ln -sf robot.yaml robot_link.yaml
# A chain, whose sidecar lists its crossings (docs/chains.md).
"$plan" --start 0.1,0.3 --singular 0.0553109645,0.2 --via 0,0.1 --singular 0,-0.028738366462 --end 0,-0.1 -o chain.csv -q ||
  { echo "FAIL setup"; exit 1; }
snapshot() { find . -path ./out.txt -prune -o -path ./err.txt -prune -o -print | sort; cat keep.* robot.yaml good.csv good.yaml good.meta.yaml chain.meta.yaml probs.yaml probs.csv | md5sum; }
# Files of hostile content, made once.
printf ',' > comma.yaml; printf ', ,\n' > comma2.yaml; : > empty.yaml; printf '\xEF\xBB\xBF' > bom.yaml
printf 'format: [\n' > open.yaml; printf 'a: 1\n---\nb: 2\n' > twodoc.yaml; printf '{:' > brace.yaml
python3 -c "print('a: ' + '[' * 100000 + ']' * 100000)" > deep.yaml  # yaml-cpp's depth guard, not a stack overflow
head -c 3000 good.csv > trunc.csv; : > empty.csv; printf 't,x,y\n' > headonly.csv
printf 't,x,y,xd,yd,xdd,ydd\n0,0,0.25,0,0,0,0\n1e-300,0,0.25,0,0,0,0\n' > tiny.csv
printf 't,x,y,xd,yd,xdd,ydd\n0,0,0.25,0,0,0,0\n1,nan,0.25,0,0,0,0\n' > nan.csv
printf 't,x,y,xd,yd,xdd,ydd\n0,9,9,0,0,0,0\n1,9,9,0,0,0,0\n' > far.csv
printf 't,x,y,xd,yd,xdd,ydd\n0,0,0.25,0,0,0,0\n0,0,0.25,0,0,0,0\n' > sametime.csv
printf 't,x,y,xd,yd,xdd,ydd\n0,0,0.25,1,0,0,0\n1,0,0.25,0,0,0,0\n' > moving.csv
printf 't,x,y,xd,yd,xdd,ydd\n0,0,0.25,0,0,0,0\n4000,0,0.25,0,0,0,0\n' > long.csv
sed 's/^  - \[0, /  - [x, /' good.yaml > badrow.yaml
head -c 40000 good.yaml > cut.yaml
sed 's/^format: fivebar-trajectory/format: other/' good.yaml > otherformat.yaml
sed 's/^  working_mode: +-/  working_mode: sideways/' good.yaml > badmode.yaml
sed 's/^  start_assembly: 1/  start_assembly: 5/' good.yaml > badsign.yaml
sed 's/^  tf: 1$/  tf: -1/' good.yaml > badtf.yaml
python3 -c "import sys; sys.stdout.write('# ' + 'x' * 1100000 + '\n')" > huge.yaml
cat robot.yaml huge.yaml > bigrobot.yaml
sed 's/m3:  {value: 0.40,/m3:  {value: .nan,/' robot.yaml > nanrobot.yaml
sed 's/m3:  {value: 0.40,/m3:  {value: 4000,/' robot.yaml > heavyrobot.yaml
sed 's/m3:  {value: 0.40,    uncertainty: 0.02}/m3:  {value: 0.40,    uncertainty: 0.2}/' robot.yaml > spreadrobot.yaml
sed 's/^  l1: {value: 0.2130/  l1: {value: -0.2130/' robot.yaml > neglength.yaml
sed 's/^  control_rate: 250/  control_rate: 1e9/' robot.yaml > fastrobot.yaml
sed 's/^  cond_threshold: 30/  cond_threshold: 1/' robot.yaml > condrobot.yaml
sed 's/^  sensing_rate: 1000/  sensing_rate: 1100/' robot.yaml > ratiorobot.yaml
sed 's/^  sensing_rate: 1000/  sensing_rate: 100000/' robot.yaml > ratio64robot.yaml
sed 's/^working_mode: elbows-out/working_mode: sideways/' robot.yaml > moderobot.yaml
sed 's/^name: .*/name: [a, b]/' robot.yaml > namerobot.yaml
sed '/^  kp:/d' robot.yaml | sed 's/^  kd:/  kx:/' > keyrobot.yaml
grep -v "^  m3:" robot.yaml > nom3robot.yaml
sed 's/^  torque_limit: 20 /  torque_limit: 0.01 /' robot.yaml > weakrobot.yaml  # no crossing within 0.01 N·m
sed 's/^  control_rate: 250/  control_rate: 20000/; s/^  sensing_rate: 1000/  sensing_rate: 1000000/' robot.yaml > mhzrobot.yaml
"$plan" "${ex[@]}" --robot mhzrobot.yaml -o mhz.csv -q || { echo "FAIL setup"; exit 1; }
printf 'problems: ,\n' > p_comma.yaml; printf 'problems: []\n' > p_none.yaml
printf 'problems:\n  - {id: a, start: [0.1, 0.3], singular: [0.05, 0.2], end: [0, 0.1], speed: 3}\n' > p_key.yaml
printf 'problems:\n  - {id: a, start: [0.1], singular: [0.05, 0.2], end: [0, 0.1]}\n' > p_pair.yaml
printf 'problems:\n  - {id: a, start: [0.1, 0.3], singular: [0.05, 0.2], end: [0, .inf]}\n' > p_inf.yaml
printf 'problems:\n  - {id: a, start: [0.1, 0.3], singular: [0.05, 0.2], end: [0, 0.1], vanish: 1.5}\n' > p_int.yaml
printf 'problems:\n  - {id: a, start: [0.1, 0.3], singular: [0.05, 0.2], end: [0, 0.1], snap: yes}\n' > p_bool.yaml
printf 'problems:\n  - {id: a, start: [0.1, 0.3], singular: [0.05, 0.2], end: [0, 0.1]}\n  - {id: A, start: [0.1, 0.3], singular: [0.05, 0.2], end: [0, 0.1]}\n' > p_dup.yaml
printf 'problems:\n  - {id: ../x, start: [0.1, 0.3], singular: [0.05, 0.2], end: [0, 0.1]}\n' > p_path.yaml
printf 'problems:\n  - {id: summary, start: [0.1, 0.3], singular: [0.05, 0.2], end: [0, 0.1]}\n' > p_summary.yaml
python3 -c "print('problems:\n  - {id: ' + 'a' * 100000 + ', start: [0.1, 0.3], singular: [0.05, 0.2], end: [0, 0.1]}')" > p_longid.yaml
printf 'id,start_x,start_y,singular_x,singular_y,end_x,end_y,speed\n' > p_col.csv
printf 'id,start_x,start_y,singular_x,singular_y,end_x,end_y\na,0.1,0.3,0.05,0.2,zero,0.1\n' > p_num.csv
printf 'id,start_x,start_y,singular_x,singular_y,end_x,end_y\na,0.1,0.3\n' > p_short.csv
printf 'id,start_y,singular_x,singular_y,end_x,end_y\n' > p_missing.csv
: > p_empty.csv
printf 'format: fivebar-problems\ndefaults:\n  rate: [1]\nproblems:\n  - {id: a, start: [0.1, 0.3], singular: [0.05, 0.2], end: [0, 0.1]}\n' > p_defmap.yaml
mkdir -p shards && "$plan" --batch probs.yaml --out-dir shards --shard 1/2 -q; "$plan" --batch probs.yaml --out-dir shards --shard 2/2 -q
# Damaged shards for --merge: a status no batch writes, an id twice (shards of different runs).
cp -r shards bad_status && sed -i 's/^p0,ok,/p0,weird,/' bad_status/summary-1-of-2.csv
cp -r shards bad_dup && sed -i 's/^p1,/P0,/' bad_dup/summary-2-of-2.csv
cp -r shards bad_dev && rm bad_dev/summary-2-of-2.csv && ln -s /dev/zero bad_dev/summary-2-of-2.csv

base=$(snapshot)
cases=0
# hostile CODE PATTERN CMD...: exit CODE, stderr has "<tool>: error: " and PATTERN, nothing changed.
hostile() {
  local code=$1 text=$2; shift 2
  cases=$((cases + 1))
  local name="#$cases ${*:1:8}"
  timeout 60 "$@" >out.txt 2>err.txt </dev/null; local got=$?  # a reader that loops is a failure, not a hang
  local tool; tool=$(basename "$1")
  if [ "$got" != "$code" ] || ! grep -qF -- "$text" err.txt || { [ "$code" = 2 ] && ! grep -q "^$tool: error: " err.txt; }; then
    echo "FAIL $name: exit $got (want $code, \"$text\"), stderr:"; head -c 600 err.txt; echo; fail=$((fail + 1))
  elif [ "$(snapshot)" != "$base" ]; then
    echo "FAIL $name: changed the files:"; diff <(echo "$base") <(snapshot) | head -5; fail=$((fail + 1))
    rm -rf cluster_out; base=$(snapshot)
  else pass=$((pass + 1)); fi
}

P=("$plan" "${ex[@]}" -o keep.csv -q)
# --- fivebar-plan: every numeric option with values it must refuse ---
for v in nan inf -inf -1 0 1e308 abc ''; do hostile 2 "--t-cross" "${P[@]}" --t-cross "$v"; done
for v in nan inf -inf -1 0 3601 abc; do hostile 2 "--duration" "${P[@]}" --duration "$v"; done
for v in nan inf -1 0 1e7 abc; do hostile 2 "--rate" "${P[@]}" --rate "$v"; done
for v in nan inf -1 0 abc; do hostile 2 "--locus-tolerance" "${P[@]}" --locus-tolerance "$v"; done
for v in -1 7 1.5 nan abc 99999999999; do hostile 2 "--vanish" "${P[@]}" --vanish "$v"; done
for v in -1 3 16 1.5 nan abc; do hostile 2 "--degree" "${P[@]}" --degree "$v"; done
for v in '0.1;0.3' '0.1,' ',0.3' 'nan,0.3' '0.1,inf' 'a,b' '0.1,0.3,0.5' ''; do hostile 2 "--start" "$plan" --start "$v" --singular 0.0553109645,0.2 --end 0,0.1 -o keep.csv; done
hostile 2 "--start: (0.1, 0.34) is unreachable" "$plan" --start 0.1,0.34 --singular 0.05475,0.2 --end 0,0.1 -o keep.csv
hostile 2 "0.1538 mm from the Type 2 locus" "$plan" --start 0.1,0.3 --singular 0.05475,0.2 --end 0,0.1 -o keep.csv
hostile 2 "same assembly mode" "$plan" --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0.1,0.25 -o keep.csv
hostile 2 "crosses the Type 2 locus" "${P[@]}" --t-cross 0.05
hostile 2 "--criterion" "${P[@]}" --criterion wp_zero
hostile 2 "--working-mode" "${P[@]}" --working-mode sideways
for o in "--solver nlopt" "--max-iter 5" "--free-ts" "--ipopt-option tol=1" "--torque-limit 5"; do
  # shellcheck disable=SC2086
  hostile 2 "does not apply without --optimize" "${P[@]}" $o
done
for v in nan inf -1 0 abc; do hostile 2 "--torque-limit" "${P[@]}" --optimize torque --torque-limit "$v"; done
for v in 0 -1 100001 abc; do hostile 2 "--max-iter" "${P[@]}" --optimize torque --max-iter "$v"; done
hostile 2 "--optimize" "${P[@]}" --optimize speed
hostile 2 "--solver" "${P[@]}" --optimize torque --solver cplex
hostile 2 "--ipopt-option" "${P[@]}" --optimize torque --ipopt-option tol
hostile 2 "--ipopt-option" "${P[@]}" --optimize torque --solver nlopt --ipopt-option tol=1
hostile 2 "--ipopt-option" "${P[@]}" --optimize torque --ipopt-option no_such_option=1
# Ipopt options are checked against Ipopt's registry before they are set (a failed set prints on
# standard output); options that write files or the console, and duplicates, are refused.
for kv in output_file=keep.csv option_file_name=keep.csv file_print_level=5 print_level=5 sb=no; do
  hostile 2 "'$kv' is refused: Ipopt's own output" "${P[@]}" --optimize torque --ipopt-option "$kv"
done
hostile 2 "'max_iter=10' is refused: set it with --max-iter" "${P[@]}" --optimize torque --ipopt-option max_iter=10
for kv in tol=nan tol=inf; do hostile 2 "'$kv' is not a finite number" "${P[@]}" --optimize torque --ipopt-option "$kv"; done
for kv in tol=0x1p-3 tol=abc; do hostile 2 "'$kv': tol needs a finite decimal number" "${P[@]}" --optimize torque --ipopt-option "$kv"; done
hostile 2 "'tol=-1': tol is outside the option's range" "${P[@]}" --optimize torque --ipopt-option tol=-1
hostile 2 "acceptable_iter needs a whole number" "${P[@]}" --optimize torque --ipopt-option acceptable_iter=2.5
hostile 2 "mu_strategy is not one of the option's values" "${P[@]}" --optimize torque --ipopt-option mu_strategy=wild
hostile 2 "sets tol a second time" "${P[@]}" --optimize torque --ipopt-option tol=1e-7 --ipopt-option tol=1e-8
hostile 2 "a linear solver that is not installed" "${P[@]}" --optimize torque --ipopt-option linear_solver=ma27
ok "no Ipopt text on stdout" '[ ! -s out.txt ]'
hostile 2 "--singular: 'auto' needs --optimize" "$plan" --start 0.1,0.3 --singular auto --end 0,0.1 -o keep.csv
hostile 2 "--format: 'yaml' contradicts the extension" "$plan" "${ex[@]}" -o keep.csv --format yaml
hostile 2 "--format: 'xml'" "$plan" "${ex[@]}" -o keep.csv --format xml
hostile 0 "crossing planned" "$plan" "${ex[@]}" -o - --format yaml  # a YAML on standard output
ok "-o - --format yaml writes the YAML" 'head -1 out.txt | grep -qx "format: fivebar-trajectory"'
hostile 2 "--columns: applies to CSV output only" "$plan" "${ex[@]}" -o - --format yaml --columns joints
hostile 2 "--columns: 'speed' is not a column" "${P[@]}" --columns t,speed
hostile 2 "--sidecar: 'keep.csv' must be a .yaml file" "${P[@]}" --sidecar keep.csv
hostile 2 "--no-sidecar: contradicts --sidecar" "${P[@]}" --sidecar m.yaml --no-sidecar
hostile 2 "--format: needs -o FILE" "$plan" "${ex[@]}" --format csv
hostile 2 "cannot tell the format" "$plan" "${ex[@]}" -o keep.txt
for o in --t-cross --duration --locus-tolerance --rate; do hostile 2 "$o: '0x1' is not a decimal number" "${P[@]}" "$o" 0x1; done
for o in --vanish --degree; do hostile 2 "$o: '2.0' is not a whole number" "${P[@]}" "$o" 2.0; done
hostile 2 "--start: '0x1,0.3' is not a pair X,Y: '0x1' is not a number" "$plan" --start 0x1,0.3 --singular 0.0553109645,0.2 --end 0,0.1
hostile 2 "--resolution: '' is not a decimal number" "$plan" --workspace --resolution '' -o keep.yaml
hostile 2 "--generate: '3.0' is not a whole number" "$plan" --generate 3.0 -o keep.yaml
hostile 2 "--degree: 0 is not a degree" "${P[@]}" --degree 0
for o in "--snap" "--locus-tolerance 0.001"; do
  # shellcheck disable=SC2086
  hostile 2 "does not apply to --singular auto" "$plan" --start 0.1,0.3 --singular auto --end 0,0.1 --optimize torque -o keep.csv $o
done
# A very short plan is checked on a grid that resolves it (issue 33): its limits are not skipped.
hostile 2 "at t = 0.0001 s joint 2 velocity |q2d| = 13238.2 rad/s exceeds its limit 3 rad/s (limits.joint_velocity); the same path over t_f = 0.441278 s" \
  "${P[@]}" --duration 0.0001 --t-cross 0.00005 --joint-velocity-limit 3
hostile 2 "segment 1 of 2" "$plan" --start 0.1,0.3 --singular 0.0553109645,0.2 --via 0,0.1 --singular 0,-0.028738366462 --end 0,-0.1 \
  --duration 0.0002 --t-cross 0.00005 --t-cross 0.00015 --joint-velocity-limit 3 -o keep.csv -q
ok "#$cases a chain's short segment: its velocity limit" 'grep -q "velocity |q[12]d| = [0-9.]*e*[0-9]* rad/s exceeds its limit 3 rad/s" err.txt'
hostile 2 "samples, more than 1e+07 (lower the rate)" "${P[@]}" --rate 1e6 --duration 100
hostile 2 "20000 Hz (the robot's control_rate) over 1000 s is 2e+07 samples" "${P[@]}" --robot mhzrobot.yaml --duration 1000 --t-cross 500
for o in --output --robot; do hostile 2 "$o: '' is empty" "$plan" "${ex[@]}" "$o" ''; done
# Control characters from an argument are shown escaped: every message is one printable line.
hostile 2 "'wp\\nzero\\x1b[31m' is not one of" "${P[@]}" --criterion $'wp\nzero\x1b[31m'
ok "one line" '[ "$(wc -l < err.txt)" = 1 ]'
# --- outputs that are not regular files, or are inputs ---
hostile 2 "is a directory" "$plan" "${ex[@]}" -o dir.csv
hostile 2 "is a directory" "$plan" "${ex[@]}" -o dir.yaml
hostile 2 "cannot create temporary file" "$plan" "${ex[@]}" -o no/such/dir/x.csv
hostile 2 "No space left on device" "$plan" "${ex[@]}" -o "$full" --format csv
hostile 2 "is the --robot file" "$plan" "${ex[@]}" --robot robot.yaml -o robot.yaml --format yaml
hostile 2 "is the --robot file" "$plan" "${ex[@]}" --robot robot_link.yaml -o robot.yaml --format yaml
hostile 2 "is the --robot file" "$plan" --workspace --robot robot.yaml -o robot.yaml
hostile 2 "is the --robot file" "$plan" --generate 2 --robot robot.yaml -o robot.yaml
cp probs.csv p0.csv  # its first problem's output would be ./p0.csv: the problem file itself
base=$(snapshot)
hostile 2 "is the --batch file" "$plan" --batch p0.csv --out-dir . --robot robot.yaml
hostile 2 "--merge shard" "$plan" --merge shards -o shards/summary-1-of-2.csv
hostile 2 "--curves: 'w.yaml': expected a .csv file" "$plan" --workspace -o w.yaml --curves w.yaml
# --- robot files ---
for f in comma.yaml comma2.yaml open.yaml twodoc.yaml brace.yaml deep.yaml empty.yaml bom.yaml bigrobot.yaml nanrobot.yaml \
         heavyrobot.yaml spreadrobot.yaml neglength.yaml fastrobot.yaml condrobot.yaml ratiorobot.yaml \
         ratio64robot.yaml moderobot.yaml namerobot.yaml keyrobot.yaml nom3robot.yaml dir.yaml missing.yaml; do
  hostile 2 "--robot: " "${P[@]}" --robot "$f"
  hostile 2 "--robot" "$sim" good.csv --robot "$f" --report keep.rep
done
# --- fivebar-sim: numeric options, files, outputs ---
S=("$sim" good.csv --report keep.rep -q)
for v in nan inf -inf -1 0 1 0.5 abc; do hostile 2 "--cond-threshold" "${S[@]}" --cond-threshold "$v"; done
for v in nan inf -1 abc; do hostile 2 "--torque-limit" "${S[@]}" --torque-limit "$v"; done
for v in nan inf -1 0 abc; do hostile 2 "--tolerance" "${S[@]}" --tolerance "$v"; done
for v in nan inf -1 3601 abc; do hostile 2 "--hold" "${S[@]}" --hold "$v"; done
for v in -1 1001 1.5 abc; do hostile 2 "--substeps" "${S[@]}" --substeps "$v"; done
for v in nan inf -1 100 abc; do hostile 2 "--plant-friction-smoothing" "${S[@]}" --plant-friction-smoothing "$v"; done
for v in nan inf -1 0.5 abc; do hostile 2 "--encoder-resolution" "${S[@]}" --encoder-resolution "$v"; done
for v in 0 -1 2000000 1.5 abc; do hostile 2 "--trials" "${S[@]}" --trials "$v"; done
for v in -1 abc; do hostile 2 "--trial" "${S[@]}" --trial "$v"; done
for v in 0 -1 abc; do hostile 2 "--jobs" "${S[@]}" --trials 3 --jobs "$v"; done
for v in -1 abc 1e3 99999999999999999999999 ''; do hostile 2 "--seed" "${S[@]}" --trials 3 --seed "$v"; done
# Numbers are read as in the files: decimal only, whole for integer options ('' is not 0, 0x10 not 16).
for o in --cond-threshold --torque-limit --tolerance --hold --plant-friction-smoothing --encoder-resolution; do
  for v in '' 0x10 1_0 1e 0.5m; do hostile 2 "$o: '$v' is not a decimal number" "${S[@]}" "$o" "$v"; done
done
for o in --trials --substeps --trial --jobs; do
  for v in '' 0x2 1e1 2.0 inf; do hostile 2 "$o: '$v' is not a whole number" "${S[@]}" "$o" "$v"; done
done
hostile 2 "--trials: '99999999999' is out of range" "${S[@]}" --trials 99999999999
hostile 2 "--hold: '1e999' is out of range" "${S[@]}" --hold 1e999
hostile 2 "--plant" "${S[@]}" --plant scaled:m4=1.1
hostile 2 "--plant" "${S[@]}" --plant scaled:m3=-1
hostile 2 "--plant" "${S[@]}" --plant scaled:m3=nan
hostile 2 "--plant" "${S[@]}" --plant gaussian
hostile 2 "need --plant sampled" "${S[@]}" --trials 3 --plant nominal
hostile 2 "--trial" "${S[@]}" --trials 3 --trial 1
hostile 2 "--log" "$sim" good.csv --trials 3 --log keep.log
hostile 2 "--controller" "${S[@]}" --controller pid
hostile 2 "is the trajectory file" "$sim" good.csv --report good.csv
hostile 2 "is the trajectory file" "$sim" good.yaml --log good.yaml
hostile 2 "is the --robot file" "$sim" good.csv --robot robot.yaml --report robot.yaml
hostile 2 "is the --log file" "$sim" good.csv --log keep.log --report keep.log
hostile 2 "is a directory" "$sim" good.csv --report dir.yaml
# The sidecar is an input of the replay (issue 33): refused by name and by device and inode
# (a link to it, a chain's, with --log), never replaced.
ln -sf good.meta.yaml side_link.yaml; ln -sf good.meta.yaml side_link.csv; ln -sf chain.meta.yaml chain_link.csv; base=$(snapshot)
hostile 2 "--report: 'good.meta.yaml' is the sidecar file; refusing to write over an input" "$sim" good.csv --report good.meta.yaml
hostile 2 "--report: 'side_link.yaml' is the sidecar file 'good.meta.yaml'" "$sim" good.csv --report side_link.yaml
hostile 2 "--log: 'side_link.csv' is the sidecar file 'good.meta.yaml'" "$sim" good.csv --log side_link.csv
hostile 2 "--report: 'chain.meta.yaml' is the sidecar file" "$sim" chain.csv --report chain.meta.yaml
hostile 2 "--log: 'chain_link.csv' is the sidecar file 'chain.meta.yaml'" "$sim" chain.csv --log chain_link.csv
hostile 0 "VALIDATED" "$sim" good.csv  # the sidecar still reads
# A directory or a FIFO where the sidecar should be: refused with the reason, not skipped for the
# bundled robot (issue 33).
cp good.csv side_dir.csv; mkdir side_dir.meta.yaml; cp good.csv side_fifo.csv; mkfifo side_fifo.meta.yaml; base=$(snapshot)
hostile 2 "side_dir.meta.yaml: is a directory where the sidecar of 'side_dir.csv' should be" "$sim" side_dir.csv --report keep.rep
hostile 2 "side_fifo.meta.yaml: is a FIFO where the sidecar of 'side_fifo.csv' should be" "$sim" side_fifo.csv --report keep.rep
# A closed pipe (`| head`) ends the replay quietly with exit 141, no temporary left (issue 33).
cases=$((cases + 1))
{ "$sim" good.csv --log - --report pipe.rep -q 2>err.txt; echo $? > pipe.rc; } | head -3 > out.txt
ok "#$cases --log - | head: exit 141 ($(cat pipe.rc))" '[ "$(cat pipe.rc)" = 141 ] && [ ! -s err.txt ] && [ "$(wc -l < out.txt)" = 3 ]'
rm -f pipe.rc
ok "#$cases --log - | head: no report, no temporary" '[ "$(snapshot)" = "$base" ]'
# Standard input has no directory for a relative robot path it records: the bundled robot when
# the record is the bundled robot's by its SHA-256, else the fix --robot FILE (issue 33).
cases=$((cases + 1))
"$plan" "${ex[@]}" --robot robot.yaml -o stdin_rel.yaml -q
sed 's/^name: .*/name: another/' robot.yaml > other_robot.yaml
"$plan" "${ex[@]}" --robot other_robot.yaml -o stdin_other.yaml -q; base=$(snapshot)
ok "#$cases - < a plan of a relative --robot (the bundled robot's copy)" \
  '"$sim" - < stdin_rel.yaml > out.txt 2> err.txt && grep -q "bundled; <stdin> records .robot.yaml. with the same SHA-256" err.txt'
ok "#$cases - < a plan of another robot by a relative path: exit 2, the fix --robot FILE" \
  '"$sim" - < stdin_other.yaml > out.txt 2> err.txt; [ $? = 2 ] && [ "$(wc -l < err.txt)" = 1 ] &&
   grep -q "^fivebar-sim: error: <stdin> records robot file .other_robot.yaml. relative to a trajectory file, but was read from standard input, and that robot is not the bundled one (SHA-256 [0-9a-f]*...); pass --robot FILE to choose the robot$" err.txt'
ok "#$cases nothing written" '[ "$(snapshot)" = "$base" ]'
hostile 2 "No space left on device" "$sim" good.csv --log "$full"
# Both outputs are staged, then committed: the report failing leaves the old log as it was.
hostile 2 "No space left on device" "$sim" good.csv --log keep.log --report "$full"
for o in --log --report; do hostile 0 "VALIDATED" "$sim" good.csv "$o" -; done  # standard output
hostile 2 "--report: '-': standard output already takes --log -" "$sim" good.csv --log - --report -
hostile 2 "--log: 'keep.yaml' names a .yaml file, but --log writes CSV" "$sim" good.csv --log keep.yaml
hostile 2 "--report: 'keep.csv' names a .csv file, but --report writes YAML" "$sim" good.csv --report keep.csv
hostile 2 "--seed: does not apply to --plant nominal" "${S[@]}" --seed 3
hostile 2 "--trial: does not apply to --plant nominal" "${S[@]}" --plant nominal --trial 1
hostile 2 "--cond-threshold: does not apply to --controller single-model" "${S[@]}" --controller single-model --cond-threshold 50
hostile 2 "must be 0 (ideal) or in [1e-9, 0.1)" "${S[@]}" --encoder-resolution 1e-320
hostile 2 "factor '0x1p0' for m3" "${S[@]}" --plant scaled:m3=0x1p0
# A replay is at most 1e8 sensing periods, a log at most 1e7 rows.
hostile 2 "--hold: 201 s (trajectory 1 s + hold 200 s) at sensing_rate 1e+06 Hz is 2.01e+08 sensing periods" "$sim" mhz.csv --robot mhzrobot.yaml --hold 200
hostile 2 "--hold: 201 s (trajectory 1 s + hold 200 s)" "$sim" mhz.csv --robot mhzrobot.yaml --hold 200 --trials 3 --report keep.rep
hostile 2 "--log: 21 s (trajectory 1 s + hold 20 s) at sensing_rate 1e+06 Hz is 2.1e+07 sensing periods, more than 1e+07 rows of log" "$sim" mhz.csv --robot mhzrobot.yaml --hold 20 --log new.csv
for f in comma.yaml comma2.yaml open.yaml twodoc.yaml brace.yaml deep.yaml empty.yaml trunc.csv empty.csv headonly.csv tiny.csv \
         nan.csv far.csv sametime.csv moving.csv long.csv badrow.yaml cut.yaml otherformat.yaml badmode.yaml badsign.yaml \
         badtf.yaml huge.yaml missing.csv dir.csv keep.txt; do
  hostile 2 "$f" "$sim" "$f" --report keep.rep
done
hostile 2 "deep.yaml:1: YAML syntax error: collections nested too deeply" "$sim" deep.yaml --report keep.rep
hostile 2 "was planned in working mode +-" "$sim" good.yaml --working-mode -+ --report keep.rep
hostile 2 "planned for another robot" "$sim" good.csv --robot "$data/fivebar_small.yaml" --report keep.rep
# --- problem files and batch options ---
for f in p_comma.yaml p_none.yaml p_key.yaml p_pair.yaml p_inf.yaml p_int.yaml p_bool.yaml p_dup.yaml p_path.yaml \
         p_summary.yaml p_col.csv p_num.csv p_short.csv p_missing.csv p_empty.csv p_defmap.yaml comma.yaml deep.yaml \
         empty.yaml missing.yaml dir.yaml; do
  hostile 2 "--batch: " "$plan" --batch "$f" --out-dir out_batch
done
hostile 2 "id of 100000 characters" "$plan" --batch p_longid.yaml --out-dir out_batch
ok "long ids are not echoed" '[ "$(wc -c < err.txt)" -lt 400 ]'
for v in 0 -1 abc 1e9 99999999999; do hostile 2 "--generate" "$plan" --generate "$v" -o keep.yaml; done
for v in 0 -1 abc 1025; do hostile 2 "--jobs" "$plan" --generate 3 --jobs "$v" -o keep.yaml; done
hostile 2 "--jobs: 100000 threads is more than 1024" "$plan" --batch probs.yaml --out-dir out_batch --jobs 100000
hostile 2 "--jobs: 100000 threads is more than 1024" "${S[@]}" --trials 3 --jobs 100000
for v in -1 abc; do hostile 2 "--seed" "$plan" --generate 3 --seed "$v" -o keep.yaml; done
hostile 2 "problem files are" "$plan" --generate 3 -o keep.txt
hostile 1 "only 0 of 2 problems found (20000 random tries each" "$plan" --generate 2 --robot weakrobot.yaml -o new.yaml
for v in 0/2 3/2 1/0 x 1-2 / 1/100001 1/99999999999 +1/2 ' 1/2' 1/2/3; do hostile 2 "--shard" "$plan" --batch probs.yaml --out-dir out_batch --shard "$v"; done
for v in 0 -1 abc; do hostile 2 "--trials" "$plan" --batch probs.yaml --out-dir out_batch --simulate --trials "$v"; done
hostile 2 "--trials: needs --simulate" "$plan" --batch probs.yaml --out-dir out_batch --trials 3
hostile 2 "--out-dir" "$plan" --batch probs.yaml
ln -sf nowhere dangling_dir; base=$(snapshot)
hostile 2 "dangling_dir: cannot create the output directory: it is a symbolic link to 'nowhere', which does not exist" "$plan" --batch probs.yaml --out-dir dangling_dir
hostile 2 "keep.csv: cannot create the output directory: it exists and is not a directory" "$plan" --batch probs.yaml --out-dir keep.csv
hostile 2 "--duration: 3600.0001 s must be a time in (0, 3600] s" "${P[@]}" --duration 3600.0001
hostile 2 "|C - A| = 1e+300 m > l1 + l2 = 0.40180 m, out of reach by 1e+303 mm" "$plan" --start 1e300,0.3 --singular 0.0553109645,0.2 --end 0,0.1 -o keep.csv
hostile 2 "--format" "$plan" --batch probs.yaml --out-dir out_batch --format xml
hostile 2 "--generate and --batch: " "$plan" --generate 3 --batch probs.yaml --out-dir out_batch
hostile 2 "--batch and --merge: " "$plan" --batch probs.yaml --merge shards --out-dir out_batch
hostile 2 "--seed: seeds the sampled plants" "$plan" --batch probs.yaml --out-dir out_batch --seed 3
hostile 2 "the merged summary is CSV" "$plan" --merge shards -o merged.yaml
hostile 2 "summary-1-of-2.csv:2: status 'weird' is not one a batch writes" "$plan" --merge bad_status -o merged.csv
hostile 2 "summary-2-of-2.csv:2: id 'P0' also at" "$plan" --merge bad_dup -o merged.csv
hostile 2 "summary-2-of-2.csv: not a regular file" "$plan" --merge bad_dev -o merged.csv
hostile 2 "--merge" "$plan" --merge emptydir -o merged.csv
hostile 2 "does not apply to --merge" "$plan" --merge shards --robot robot.yaml
hostile 2 "does not apply to --generate" "$plan" --generate 3 --t-cross 0.4 -o keep.yaml
hostile 2 "does not apply to --batch" "$plan" --batch probs.yaml --out-dir out_batch --rate 100
# --- readers: devices, NUL bytes, duplicate keys, strict trajectory YAML ---
# Files of this block are made here, then the snapshot is taken again.
ln -sf /dev/zero zero.yaml; ln -sf /dev/urandom urandom.yaml; mkfifo traj_fifo.csv
ln -sf /dev/zero zero.csv; ln -sf /dev/urandom urandom.csv
truncate -s 1100M sparse.csv; truncate -s 1025M sparse2.csv  # over the 1 GiB cap, on no disk space
{ head -c 20000 good.csv; printf '\0'; tail -c +20001 good.csv; } > nul.csv
printf 'id,start_x,start_y,singular_x,singular_y,end_x,end_y\na\033[2J,0.1,0.3,0.05,0.2,0,0.1\n' > p_esc.csv
sed 's/^working_mode: elbows-out/working_mode: "out\\e[2J\\n"/' robot.yaml > escrobot.yaml
{ cat robot.yaml; echo 'working_mode: elbows-in'; } > duprobot.yaml
sed 's/^  start_assembly: 1$/  start_assembly: 1\n  time: 0.7/' good.yaml > dupcross.yaml
sed 's/^peaks:/speed: 3\npeaks:/' good.yaml > topkey.yaml
sed 's/^    l2: .*/    l2: -0.1888/' good.yaml > trajrobot.yaml
awk '/^samples:/ {s = 1} s && /^  - \[/ && ++n == 3 {n_ = split($0, a, ", "); a[3] = "0.5"; $0 = a[1]; for (i = 2; i <= n_; ++i) $0 = $0 ", " a[i]} {print}' good.yaml > polyoff.yaml  # x of samples[2]
printf 'problems:\n  - {id: a, start: [0.1, 0.3], singular: [0.05, 0.2], end: [0, 0.1], degree: 9.0}\n' > p_whole.yaml
printf 'id,start_x,start_y,singular_x,singular_y,end_x,end_y,vanish\na,0.1,0.3,0.05,0.2,0,0.1,2e0\n' > p_whole.csv
printf 't,x,y,xd,yd,xdd,ydd\n0,0,0.25,0,0,0,0\n1,0,0.25,1e-400,0,0,0\n' > under.csv
sed 's/m3:  {value: 0.40,/m3:  {value: 1e400,/' robot.yaml > overrobot.yaml
base=$(snapshot)
# Devices are read at most to the reader's cap + 1 byte; a pipe is read like a file.
hostile 2 "--robot: /dev/zero:1: NUL byte (column 1); not a text file" "${P[@]}" --robot /dev/zero
hostile 2 "; not a text file" "${P[@]}" --robot /dev/urandom
hostile 2 "; not a text file" "$plan" --batch urandom.yaml --out-dir out_batch
ok "a robot file through a pipe" '"$plan" "${ex[@]}" --robot <(cat robot.yaml) -o /dev/null --format csv -q 2>err.txt'
hostile 2 "sparse.csv: is 1.1 GiB, more than the 1.0 GiB a trajectory file may be" "$sim" sparse.csv --report keep.rep
hostile 2 "sparse2.csv: is 1.0 GiB (1074790400 bytes, the cap 1073741824), more than the 1.0 GiB" "$sim" sparse2.csv --report keep.rep
# Bytes no text has (NUL, control characters but tab, CR, LF): the line and the column.
hostile 2 "zero.csv:1: NUL byte (column 1); not a text file" "$sim" zero.csv --report keep.rep
hostile 2 "; not a text file" "$sim" urandom.csv --report keep.rep
hostile 2 "nul.csv:$(($(head -c 20000 good.csv | wc -l) + 1)): NUL byte (column" "$sim" nul.csv --report keep.rep
hostile 2 "p_esc.csv:2: control character \x1b (column 2); not a text file" "$plan" --batch p_esc.csv --out-dir out_batch
# Control characters a YAML escape puts in a value are shown escaped: one printable line.
hostile 2 "working_mode: unknown working mode 'out\x1b[2J\n' (accepted:" "${P[@]}" --robot escrobot.yaml
ok "an escaped value stays one line" '[ "$(wc -l < err.txt)" = 1 ] && ! grep -q "$(printf "\033")" err.txt'
# Duplicate keys, at any level: the second is named with the line of the first.
hostile 2 "working_mode: duplicate key 'working_mode' (first on line" "${P[@]}" --robot duprobot.yaml
hostile 2 "crossing.time: duplicate key 'time' (first on line" "$sim" dupcross.yaml --report keep.rep
# Trajectory YAML: known keys only, the robot checked as a robot file, the polynomial agrees with the samples.
hostile 2 "speed: unknown key 'speed' (allowed: format, version, robot," "$sim" topkey.yaml --report keep.rep
hostile 2 "robot.geometry.l2: must be > 0, got '-0.1888'" "$sim" trajrobot.yaml --report keep.rep
hostile 2 "samples[2]: x = 0.5 m at t = 0.0080000000000000002 s, but the polynomial gives" "$sim" polyoff.yaml --report keep.rep
# Integer options of problem files are whole numbers as written, as on the command line.
hostile 2 "p_whole.yaml:2: problem 'a'.degree: expected a whole number, got '9.0'" "$plan" --batch p_whole.yaml --out-dir out_batch
hostile 2 "p_whole.csv:2: problem 'a': vanish: expected a whole number, got '2e0'" "$plan" --batch p_whole.csv --out-dir out_batch
# A quoted value is not a number, in robot files and problem files alike (issue 33): quoted, or
# tagged !!str, at every key that takes a number, a whole number or a boolean.
{ cat robot.yaml; printf "limits:\n  task_speed: '1.0'\n"; } > q_speed.yaml
{ cat robot.yaml; printf "limits:\n  task_speed: !!str 1.0\n"; } > q_strspeed.yaml
{ cat robot.yaml; printf "limits:\n  joint_velocity: [!!str .inf, 3]\n"; } > q_strinf.yaml
q_problem() { printf 'problems:\n  - {id: a, start: [0.1, 0.3], singular: [0.0553109645, 0.2], end: [0, 0.1], %s}\n' "$1"; }
q_problem "duration: '2'" > p_qdur.yaml; q_problem 'degree: "9"' > p_qdeg.yaml; q_problem "snap: 'true'" > p_qsnap.yaml
q_problem "duration: !!str 2" > p_strdur.yaml
printf "defaults:\n  rate: '500'\nproblems:\n  - id: a\n    start: [0.1, 0.3]\n    singular: [0.0553109645, 0.2]\n    end: [0, 0.1]\n    t_cross: '0.4'\n" > p_qblock.yaml
base=$(snapshot)
hostile 2 "q_speed.yaml:$(($(wc -l < robot.yaml) + 2)): limits.task_speed: expected a number, got a quoted string '1.0' (a quoted value is not a number)" "${P[@]}" --robot q_speed.yaml
hostile 2 "limits.task_speed: expected a number, got a value tagged 'tag:yaml.org,2002:str' '1.0'" "${P[@]}" --robot q_strspeed.yaml
hostile 2 "limits.joint_velocity[0]: expected a number, got a value tagged 'tag:yaml.org,2002:str' '.inf'" "${P[@]}" --robot q_strinf.yaml
hostile 2 "p_qdur.yaml:2: problem 'a'.duration: expected a number, got a quoted string '2' (a quoted value is not a number)" "$plan" --batch p_qdur.yaml --out-dir out_batch
hostile 2 "p_qdeg.yaml:2: problem 'a'.degree: expected a whole number, got a quoted string '9'" "$plan" --batch p_qdeg.yaml --out-dir out_batch
hostile 2 "p_qsnap.yaml:2: problem 'a'.snap: expected true or false, got a quoted string 'true' (a quoted value is not a boolean)" "$plan" --batch p_qsnap.yaml --out-dir out_batch
hostile 2 "problem 'a'.duration: expected a number, got a value tagged 'tag:yaml.org,2002:str' '2'" "$plan" --batch p_strdur.yaml --out-dir out_batch
hostile 2 "p_qblock.yaml:2: defaults.rate: expected a number, got a quoted string '500'" "$plan" --batch p_qblock.yaml --out-dir out_batch
# Underflow and overflow: out of range for a double, not "not finite".
hostile 2 "under.csv:3: column 'xd': out of range for a double" "$sim" under.csv --report keep.rep
hostile 2 "dynamics.m3.value: out of range for a double (magnitudes 4.9e-324 to 1.8e308, or 0), got '1e400'" "${P[@]}" --robot overrobot.yaml
ok "a trajectory through a FIFO" '{ cat good.csv > traj_fifo.csv & } && "$sim" traj_fifo.csv --report /dev/null -q 2>err.txt'
# --- readers: aliases, wide rows, node counts ---
# Nested aliases ("billion laughs", 11 levels of 10): the readers walk each node once.
python3 -c "
L=['a0: &a0 [x,x,x,x,x,x,x,x,x,x]']
for i in range(1,12): L.append(f'a{i}: &a{i} ['+','.join([f'*a{i-1}']*10)+']')
open('laughs.txt','w').write('\\n'.join(L)+'\\n')"
cp laughs.txt laughs_robot.yaml; cat laughs.txt good.yaml > laughs_traj.yaml
{ echo 'format: fivebar-problems'; sed 's/^/x/' laughs.txt; echo 'problems: []'; } > laughs_probs.yaml
python3 -c "open('wide_row.csv','w').write(open('good.csv').readline() + '0' + ',' * 1000000 + '\\n')"
python3 -c "open('wide_head.csv','w').write('t,x,y' + ',a' * 1000000 + '\\n')"
python3 -c "open('wide_probs.csv','w').write('id,start_x,start_y,singular_x,singular_y,end_x,end_y\\na' + ',0' * 1000000 + '\\n')"
python3 -c "open('entries.yaml','w').write('format: fivebar-problems\\nxx: [' + '0,' * 4300000 + '0]\\n')"
mkdir -p out_fifo out_dir/p1.csv && mkfifo out_fifo/p2.csv 2>/dev/null
base=$(snapshot)
hostile 2 "laughs_robot.yaml:1: a0: unknown key 'a0'" "${P[@]}" --robot laughs_robot.yaml
hostile 2 "laughs_traj.yaml:1: a0: unknown key 'a0'" "$sim" laughs_traj.yaml --report keep.rep
hostile 2 "laughs_probs.yaml:2: xa0: unknown key 'xa0'" "$plan" --batch laughs_probs.yaml --out-dir out_batch
hostile 2 "wide_row.csv:2: row has 1000001 fields, expected 20" "$sim" wide_row.csv --report keep.rep
hostile 2 "wide_head.csv:1: header has 1000003 fields, more than 64" "$sim" wide_head.csv --report keep.rep
hostile 2 "wide_probs.csv:2: row has 1000001 fields, expected 7" "$plan" --batch wide_probs.csv --out-dir out_batch
hostile 2 "entries.yaml: holds 4300005 YAML entries" "$plan" --batch entries.yaml --out-dir out_batch
# A directory or a FIFO where a problem's trajectory goes: refused before any problem runs.
hostile 2 "out_dir/p1.csv: is a directory where problem 'p1' writes its trajectory" "$plan" --batch probs.yaml --out-dir out_dir
hostile 2 "out_fifo/p2.csv: is not a regular file where problem 'p2' writes its trajectory" "$plan" --batch probs.yaml --out-dir out_fifo
# FIVEBAR_DATA_DIR holding a directory where the bundled robot file goes: said, not skipped.
mkdir -p datadir/fivebar_ifma.yaml; base=$(snapshot)
FIVEBAR_DATA_DIR="$PWD/datadir" hostile 2 "datadir/fivebar_ifma.yaml: is a directory, not a robot file" "${P[@]}"
# --- workspace ---
for v in nan inf -1 0 1 abc 1e-6; do hostile 2 "--resolution" "$plan" --workspace --resolution "$v" -o keep.yaml; done
for v in 0 -1 65 abc; do hostile 2 "--refine" "$plan" --workspace --refine "$v" -o keep.yaml; done
hostile 2 "written as YAML" "$plan" --workspace -o keep.csv
hostile 2 "expected a .csv file" "$plan" --workspace --curves keep.yaml -o w.yaml
hostile 2 "does not apply to --workspace" "$plan" --workspace --start 0.1,0.3
# --- CLI11's own errors ---
hostile 2 "--nonsense" "$plan" --nonsense
ok "parse errors are one line" '[ "$(wc -l < err.txt)" = 1 ] && grep -q "(see --help)$" err.txt'
hostile 2 "--start" "$plan" --start 0.1,0.3 --start 0.1,0.3 --singular 0.05,0.2 --end 0,0.1
hostile 2 "--nonsense" "$sim" good.csv --nonsense
hostile 2 "trajectory" "$sim"

ok "at least 150 cases" "[ $cases -ge 150 ]"
echo "$cases hostile cases"
finish
