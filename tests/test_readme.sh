#!/usr/bin/env bash
# The README as a front page (issue 30): at most 300 lines; every relative link of the README and
# of docs/ points to a file that exists (and, with #anchor, to a heading there); the quick-start
# output block is what the example prints; the 60-second tour runs as written; the library's C++
# snippet compiles.
# Usage: test_readme.sh SOURCE_DIR FIVEBAR_PLAN FIVEBAR_SIM
set -uo pipefail
src=$(realpath "$1") plan=$(realpath "$2") sim=$(realpath "$3")
source "$(dirname "$0")/cli_lib.sh"
readme=$src/README.md

lines=$(wc -l < "$readme")
ok "README has $lines lines, at most 300" '[ "$lines" -le 300 ]'

# Links: [text](target) and ![alt](target), relative ones only, checked against the file system
# and, for #anchor, against the GitHub-style slugs of the target's headings.
links=$(python3 - "$src" <<'PY'
import re, sys, pathlib
src = pathlib.Path(sys.argv[1])
def slugs(p):
    out, code = set(), False
    for ln in p.read_text().splitlines():
        if ln.startswith('```'): code = not code
        if not code and re.match(r'^#{1,6} ', ln):
            h = re.sub(r'[^\w\- ]', '', ln.lstrip('#').strip().lower())
            out.add(h.replace(' ', '-'))
    return out
bad = 0
for md in [src / 'README.md'] + sorted((src / 'docs').glob('*.md')):
    text = re.sub(r'```.*?```', '', md.read_text(), flags=re.S)
    for target in re.findall(r'\]\(([^)\s]+)\)', text):
        if re.match(r'^[a-z]+:', target): continue
        path, _, anchor = target.partition('#')
        dest = (md.parent / path).resolve() if path else md
        if not dest.exists():
            print('%s: link to %s: no such file' % (md.relative_to(src), target)); bad += 1
        elif anchor and dest.suffix == '.md' and anchor not in slugs(dest):
            print('%s: link to %s: no such heading' % (md.relative_to(src), target)); bad += 1
print('bad links:', bad)
PY
)
echo "$links"
ok "every relative link resolves" '[ "$(tail -1 <<< "$links")" = "bad links: 0" ]'

# The quick start's output block: the lines between "and prints:" and the next fence, against the
# example's own output (the robot file's directory shortened to "...", as the README shows it).
want=$(awk '/and prints:/ { f = 1; next } f && /^```$/ { if (n++) exit; next } f && n' "$readme")
mkdir -p out
"$plan" --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1 -o out/example.csv --simulate 2> got.txt
got=$(sed -E 's#\(/[^ ]*/(data|share/fivebar-plan)/fivebar_ifma.yaml\)#(.../data/fivebar_ifma.yaml)#' got.txt)
ok "quick-start output as in the README" '[ "$got" = "$want" ] || { diff <(echo "$want") <(echo "$got"); false; }'

# The tour, as written, from a directory laid out as the repository after run-example.sh.
rm -rf out && mkdir -p out build/apps && ln -s "$plan" build/apps/fivebar-plan && ln -s "$sim" build/apps/fivebar-sim
ln -s "$src/scripts" scripts
awk '/^<!-- tour -->$/ { f = 1; next } /^<!-- \/tour -->$/ { f = 0 } f && !/^```/' "$readme" > tour.sh
ok "tour block found" '[ "$(grep -c . tour.sh)" -ge 4 ]'
check "the tour runs" 0 "" bash -e tour.sh
ok "the tour wrote the plan, its sidecar, the log and the figure" '[ -s out/tour.csv ] && [ -s out/tour.meta.yaml ] && [ -s out/tour-log.csv ] && [ -s out/tour.png ]'
# "The library in 20 lines": the C++ block compiles against the headers, as the body of a main().
awk '/^```cpp$/ { f = 1; next } /^```$/ { f = 0 } f' "$readme" > snippet.txt
{ grep '^#include' snippet.txt; echo '#include <cstdio>'; echo 'int main() {'; grep -v '^#include' snippet.txt
  echo '  return report.ok() ? 0 : 1;'; echo '}'; } > snippet.cpp
# shellcheck disable=SC2046
check "the library snippet compiles" 0 "" g++ -std=c++17 -fsyntax-only -Wall -Wextra -I"$src/include" $(pkg-config --cflags eigen3) snippet.cpp
finish
