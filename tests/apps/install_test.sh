#!/usr/bin/env bash
# `cmake --install` into a scratch prefix puts every tool in bin/, its
# manual page (made from its --help by help2man) in share/man/man1/ and
# its bash completion in share/bash-completion/completions/; the installed
# completion completes an option and a choice of the installed tool.
set -euo pipefail
build=$1
prefix=$(mktemp -d /tmp/tsp-install-test.XXXXXX)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
fail=0
check() { "$@" || { echo "install_test: failed: $*" >&2; fail=1; }; }
for t in tsp-filter tsp-tune tsp-report tsp-ingest tsp-simulate; do
  check test -x "$prefix/bin/$t"
  check test -f "$prefix/share/bash-completion/completions/$t"
  if command -v help2man >/dev/null; then
    page=$prefix/share/man/man1/$t.1
    check test -s "$page"
    check grep -q "^\.TH \"\?$(echo "$t" | tr a-z A-Z)" "$page"
    check grep -q -- '\\-\\-output' "$page"
  fi
done
command -v help2man >/dev/null && check grep -q -- '\\-\\-jobs' "$prefix/share/man/man1/tsp-filter.1"
got=$(PATH=$prefix/bin:$PATH bash -c "source '$prefix/share/bash-completion/completions/tsp-filter'
  COMP_WORDS=(tsp-filter --jo); COMP_CWORD=1; _tsp_tool; echo \"\${COMPREPLY[*]}\"
  COMP_WORDS=(tsp-filter --model c); COMP_CWORD=2; _tsp_tool; echo \"\${COMPREPLY[*]}\"")
check test "$got" = $'--jobs\ncircle cv ctrv'
# The installed tsp-report runs the installed plot script (share/tsp), with
# the installed Chart.js, not the checkout's: a stand-in script that says
# what it was given shows which ran.
check test -x "$prefix/share/tsp/plot-report"
run=$prefix/run
"$prefix/bin/tsp-simulate" --duration 20 --seed 1 -o "$prefix/log.csv" -q
"$prefix/bin/tsp-filter" "$prefix/log.csv" -o "$run" -q
# (tsp-report runs it with Debian's python3)
printf 'import sys\nsys.exit("stand-in plot script ran with " + " ".join(sys.argv[1:]))\n' \
  >"$prefix/share/tsp/plot-report"
if "$prefix/bin/tsp-report" "$run" -o "$prefix/report" -q 2>"$prefix/err"; then
  echo "install_test: tsp-report succeeded with a failing plot script" >&2
  fail=1
fi
check grep -q "plotting failed ($prefix/share/tsp/plot-report): stand-in plot script ran" "$prefix/err"
if [ -f "$prefix/share/tsp/chart.min.js" ]; then
  check grep -q -- "--chart-js $prefix/share/tsp/chart.min.js" "$prefix/err"
fi
check test ! -e "$prefix/report"
[ $fail -eq 0 ] && echo "install_test: bin, man1 and completions of 5 tools installed and working; tsp-report plots with share/tsp's script"
exit $fail
