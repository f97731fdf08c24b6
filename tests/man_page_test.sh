#!/usr/bin/env bash
# The man page does not drift from the program. For `vds --help` and for each command that it
# lists under "Commands:", `vds CMD --help`:
#   - every option on its option lines (two spaces, then "--") is a tagged option (.TP) of the
#     command's section (.SS CMD; the top-level ones under .SH OPTIONS), and every tagged
#     option there is printed by the help;
#   - the options of its usage lines are those of the man page's synopsis of the command (.SY);
#   - the man page has a section for each command and none for a command the program lacks.
# Options are extracted from the help text generically, so rewording it does not break this.
# Usage: man_page_test.sh VDS_BINARY MAN_PAGE
set -euo pipefail
vds=$1 page=$2
failures=0
problem() { echo "FAIL: $*"; failures=$((failures + 1)); }

options() { grep -oE -- '--[A-Za-z0-9][A-Za-z0-9-]*' | sort -u; }
# roff source without escapes that hide an option: \- is "-", \% and \& are nothing
src=$(sed -e 's/\\-/-/g' -e 's/\\[%&]//g' -e 's/\\f[BIRP]//g' -- "$page")
plain() { printf '%s\n' "$src"; }
# help_text [CMD]: the help text (read whole, so no reader stops the program mid-write)
help_text() { local text; text=$("$vds" "$@" --help) || { echo "FAIL: vds $* --help exits with $?" >&2; exit 1; }; printf '%s\n' "$text"; }
# help_options [CMD]: the options on the help's option lines
help_options() { help_text "$@" | awk '/^  --/' | options; }
# usage_options CMD: the options of the usage lines (from "usage:" to the first blank line)
usage_options() { help_text "$1" | awk 'tolower($0) ~ /^usage:/ { u = 1 } u && /^$/ { u = 0 } u' | options; }
# section_tags TITLE_LINE: the options tagged with .TP in the section that starts with that line
section_tags() {
  plain | awk -v start="$1" '
    $0 == start { s = 1; next }
    s && /^\.S[HS]( |$)/ { s = 0 }
    s && tag { print; tag = 0 }
    s && /^\.TP/ { tag = 1 }' | options
}
synopsis_options() {
  plain | awk -v start=".SY \"vds $1\"" '$0 == start { s = 1; next } s && /^\.YS/ { s = 0 } s' | options
}
# compare WHAT EXPECTED_LIST ACTUAL_LIST (newline-separated option lists)
compare() {
  local what=$1 missing extra
  missing=$(comm -23 <(printf '%s\n' "$2") <(printf '%s\n' "$3") | paste -sd ' ')
  extra=$(comm -13 <(printf '%s\n' "$2") <(printf '%s\n' "$3") | paste -sd ' ')
  [ -z "$missing" ] || problem "$what: in the program's help, not in the man page: $missing"
  [ -z "$extra" ] || problem "$what: in the man page, not in the program's help: $extra"
  [ -n "$missing$extra" ] || echo "ok: $what ($(printf '%s\n' "$2" | wc -l) options)"
}

top=$(help_text)
commands=$(awk '/^Commands:/ { c = 1; next } c && /^$/ { c = 0 } c && /^  [a-z]/ { print $1 }' <<<"$top")
[ -n "$commands" ] || { echo "FAIL: vds --help lists no commands under 'Commands:'"; exit 1; }
[ -n "$(help_options)" ] || { echo "FAIL: vds --help prints no option lines"; exit 1; }

compare "vds --help / OPTIONS" "$(help_options)" "$(section_tags .SH\ OPTIONS)"
for cmd in $commands; do
  if ! grep -qxF ".SS $cmd" <<<"$src"; then
    problem "vds $cmd: no section '.SS $cmd' in the man page"
    continue
  fi
  [ -n "$(help_options "$cmd")" ] || problem "vds $cmd --help prints no option lines"
  compare "vds $cmd --help / .SS $cmd" "$(help_options "$cmd")" "$(section_tags ".SS $cmd")"
  compare "vds $cmd usage / .SY" "$(usage_options "$cmd")" "$(synopsis_options "$cmd")"
done
# every command section of the man page is a command of the program
for sec in $(plain | awk '/^\.SH COMMANDS/ { c = 1; next } c && /^\.SH/ { c = 0 } c && /^\.SS / { print $2 }'); do
  grep -qxF "$sec" <<<"$commands" || problem "the man page has '.SS $sec', vds --help lists no such command"
done

[ "$failures" -eq 0 ] || { echo "$failures mismatches between the program and $page"; exit 1; }
echo "man page test passed: $(wc -w <<<"$commands") commands"
