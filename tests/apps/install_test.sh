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
[ $fail -eq 0 ] && echo "install_test: bin, man1 and completions of 5 tools installed and working"
exit $fail
