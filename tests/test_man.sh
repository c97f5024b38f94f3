#!/usr/bin/env bash
# The man pages (built by help2man from --help, cmake/fivebar_package.cmake): every option of each
# tool's --help appears in its page, with the EXAMPLES and EXIT STATUS sections.
# Usage: test_man.sh MAN_DIR FIVEBAR_PLAN FIVEBAR_SIM
set -uo pipefail
man_dir=$(realpath "$1") plan=$(realpath "$2") sim=$(realpath "$3")
source "$(dirname "$0")/cli_lib.sh"
for tool in plan sim; do
  bin=$plan; [ $tool = sim ] && bin=$sim
  page=$man_dir/fivebar-$tool.1
  ok "fivebar-$tool.1 built" "[ -s '$page' ] && [ -s '$page.gz' ] && zcmp -s '$page.gz' '$page'"
  # The page as text: groff's escapes of '-' removed.
  sed 's/\\-/-/g; s/\\(em/-/g' "$page" > page_$tool.txt
  "$bin" --help | grep -oE '^  (-[a-z],)?--[a-z][a-z0-9-]*(,--[a-z][a-z0-9-]*)?' | tr ',' '\n' | sed 's/^ *//' | sort -u > opts_$tool.txt
  missing=""
  while read -r o; do grep -qE -- "(^|[^a-z-])$o([^a-z-]|$)" page_$tool.txt || missing+="$o "; done < opts_$tool.txt
  ok "fivebar-$tool.1: all $(wc -l < opts_$tool.txt) options of --help (missing: $missing)" '[ -z "$missing" ]'
  for s in NAME SYNOPSIS DESCRIPTION EXAMPLES "EXIT STATUS" "SEE ALSO"; do
    ok "fivebar-$tool.1: section $s" "grep -q '^\.SH \"*$s\"*' '$page'"
  done
  ok "fivebar-$tool.1: no build path" "! grep -q '$(dirname "$bin")' '$page'"
  ok "fivebar-$tool.1: man renders it" "MANWIDTH=80 man -l '$page' 2>/dev/null | grep -q 'EXIT STATUS' || ! command -v man >/dev/null"
done
finish
