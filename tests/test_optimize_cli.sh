#!/usr/bin/env bash
# End-to-end checks of fivebar-plan --optimize: exit codes, messages, no file on failure, YAML record.
set -uo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail=0 pass=0
ex=(--start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1)
check() {  # name, expected exit code, expected stderr text, command...
  local name=$1 code=$2 text=$3; shift 3
  "$@" >out.txt 2>err.txt; local got=$?
  if [ "$got" != "$code" ] || { [ -n "$text" ] && ! grep -qF -- "$text" err.txt; }; then
    echo "FAIL $name: exit $got (want $code), stderr:"; cat err.txt; fail=$((fail + 1))
  else pass=$((pass + 1)); fi
}
ok() { if eval "$2"; then pass=$((pass + 1)); else echo "FAIL $1"; fail=$((fail + 1)); fi; }
no_file() {  # name, file
  if [ -e "$2" ] || ls "$2".tmp.* >/dev/null 2>&1; then echo "FAIL $1: $2 left behind"; fail=$((fail + 1)); else pass=$((pass + 1)); fi
}

check "torque nlopt" 0 "optimum meets every limit on the validation grid" "$bin" "${ex[@]}" --optimize torque --solver nlopt -o t.yaml
grep -q "^optimization:" t.yaml && grep -q "objective_final:" t.yaml && grep -q "nlopt.algorithm: LD_SLSQP" t.yaml \
  && pass=$((pass+1)) || { echo "FAIL yaml optimization block"; fail=$((fail+1)); }
grep -q "degree: 10" t.yaml && pass=$((pass+1)) || { echo "FAIL yaml degree"; fail=$((fail+1)); }
check "torque ipopt csv" 0 "ipopt (Solve" "$bin" "${ex[@]}" --optimize torque -o t.csv
[ "$(wc -l < t.csv)" = 252 ] && pass=$((pass+1)) || { echo "FAIL rows: $(wc -l < t.csv)"; fail=$((fail+1)); }
check "free ts" 0 "optimum meets every limit" "$bin" "${ex[@]}" --optimize torque --free-ts --solver nlopt -o ts.yaml
grep -q "free_ts: true" ts.yaml && pass=$((pass+1)) || { echo "FAIL yaml free_ts"; fail=$((fail+1)); }
check "ipopt option" 0 "" "$bin" "${ex[@]}" --optimize torque --solver ipopt --ipopt-option mu_strategy=adaptive -q

# Infeasible: exit 3, solver status and the most violated constraint, no file.
check "below friction" 3 "most violated constraint: torque limit of joint" "$bin" "${ex[@]}" --optimize torque --solver nlopt --torque-limit 2 -o f.csv
grep -qF "below the Coulomb friction" err.txt && pass=$((pass+1)) || { echo "FAIL friction hint"; fail=$((fail+1)); }
no_file "below friction" f.csv
check "below friction ipopt" 3 "the torque limit 2 N·m is below the Coulomb friction max(fs1, fs2) = 2.95 N·m" "$bin" "${ex[@]}" --optimize torque --torque-limit 2 -o f.csv
no_file "below friction ipopt" f.csv

# Bad input: exit 2.
check "objective" 2 "--optimize: 'speed' is not one of torque, peak, time" "$bin" "${ex[@]}" --optimize speed
check "solver" 2 "--solver: 'cplex' is not one of ipopt, nlopt" "$bin" "${ex[@]}" --optimize torque --solver cplex
check "option form" 2 "--ipopt-option: 'tol' is not NAME=VALUE" "$bin" "${ex[@]}" --optimize torque --ipopt-option tol
check "unknown option" 2 "'no_such=1': no_such is not an Ipopt option" "$bin" "${ex[@]}" --optimize torque --ipopt-option no_such=1 -o g.csv
no_file "unknown option" g.csv
check "torque limit" 2 "--torque-limit" "$bin" "${ex[@]}" --optimize torque --torque-limit -5
check "degree" 2 "--degree: 9 must be in 10..15" "$bin" "${ex[@]}" --optimize torque --degree 9
check "singular auto needs optimize" 2 "--singular: 'auto' needs --optimize" "$bin" --start 0.1,0.3 --singular auto --end 0,0.1
check "singular auto" 0 "optimum meets every limit" "$bin" --start 0.1,0.3 --singular auto --end 0,0.1 --optimize torque --solver nlopt -o a.yaml
grep -q "singular_auto: true" a.yaml && pass=$((pass+1)) || { echo "FAIL yaml singular_auto"; fail=$((fail+1)); }

# Diagnostics never reach standard output: -o - pipelines get the CSV and nothing else.
for kv in mu_strategy=wild tol=-1 acceptable_iter=2.5 linear_solver=ma27; do
  check "ipopt option $kv with -o -" 2 "--ipopt-option" "$bin" "${ex[@]}" --optimize torque --ipopt-option "$kv" -o -
  ok "no Ipopt text on stdout ($kv)" '[ ! -s out.txt ]'
done
check "optimised CSV on stdout" 0 "" "$bin" "${ex[@]}" --optimize torque --solver nlopt -o -
ok "stdout is the CSV alone" '[ "$(head -1 out.txt | cut -d, -f1-2)" = "k,t" ] && [ "$(wc -l < out.txt)" = 252 ] && [ -z "$(cut -d, -f1 out.txt | sed 1d | grep -v "^[0-9]*$")" ]'
echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
