#!/usr/bin/env bash
# Fails when a lower layer includes a higher one: core < ocp < solvers < io < (apps, experiments).
set -u
root=${1:-.}
status=0
check() {  # check DIR FORBIDDEN_PATTERN...
  local dir=$1; shift
  for pattern in "$@"; do
    hits=$(grep -rnE "#include [<\"]($pattern)" "$root/$dir" 2>/dev/null || true)
    if [ -n "$hits" ]; then
      echo "upward include from $dir:"; echo "$hits"; status=1
    fi
  done
}
check include/tron/core 'tron/(ocp|solvers|io)/' 'nlohmann' 'CLI/'
check src/core 'tron/(ocp|solvers|io)/' 'nlohmann' 'CLI/'
check include/tron/ocp 'tron/(solvers|io)/' 'nlohmann' 'CLI/'
check src/ocp 'tron/(solvers|io)/' 'nlohmann' 'CLI/'
check include/tron/solvers 'tron/io/' 'nlohmann' 'CLI/'
check src/solvers 'tron/io/' 'nlohmann' 'CLI/'
check include/tron/io 'nlohmann' 'CLI/'
[ $status -eq 0 ] && echo "layering: every include points down"
exit $status
