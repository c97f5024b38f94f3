# Shared by the CLI test scripts (sourced): a scratch directory and pass/fail bookkeeping.
#   check NAME CODE TEXT CMD...  runs CMD; passes if it exits CODE and stderr contains TEXT
#   ok NAME EXPR                 passes if EXPR (evaluated) succeeds
#   no_file NAME FILE            passes if neither FILE nor a temporary FILE.tmp.* exists
#   finish                       prints the counts; exit status 0 iff nothing failed
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail=0 pass=0
check() {
  local name=$1 code=$2 text=$3; shift 3
  "$@" >out.txt 2>err.txt; local got=$?
  if [ "$got" != "$code" ] || { [ -n "$text" ] && ! grep -qF -- "$text" err.txt; }; then
    echo "FAIL $name: exit $got (want $code), stderr:"; cat err.txt; fail=$((fail + 1))
  else pass=$((pass + 1)); fi
}
ok() { if eval "$2"; then pass=$((pass + 1)); else echo "FAIL $1"; fail=$((fail + 1)); fi; }
no_file() { ok "$1: $2 left behind" "[ ! -e '$2' ] && ! ls '$2'.tmp.* >/dev/null 2>&1"; }
finish() { echo "$pass passed, $fail failed"; [ "$fail" = 0 ]; }
