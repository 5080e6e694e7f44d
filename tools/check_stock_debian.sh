#!/usr/bin/env bash
# Runs the README's two commands the way a user of a stock Debian 12 would: in a fresh
# clone of this repository's HEAD, with the system Python only (PATH=/usr/bin:/bin, no
# pyenv, no preinstalled packages). Prints each command's wall time and exit status.
# Usage: tools/check_stock_debian.sh [--test-only | --experiment-only] [WORKDIR]
set -uo pipefail
test_only=0
experiment_only=0
if [ "${1:-}" = "--test-only" ]; then test_only=1; shift; fi
if [ "${1:-}" = "--experiment-only" ]; then experiment_only=1; shift; fi
repo="$(cd "$(dirname "$0")/.." && pwd)"
work="${1:-$(mktemp -d /tmp/xcsrr-stock.XXXXXX)}"
git clone -q "$repo" "$work/xcsrr" || exit 1
cd "$work/xcsrr"
run() {
  local name="$1"; shift
  local t0=$SECONDS
  env -i HOME="$HOME" PATH=/usr/bin:/bin LANG=C.UTF-8 bash -c "$*" > "$work/$name.log" 2>&1
  local rc=$?
  echo "$name: exit $rc in $((SECONDS - t0)) s (log: $work/$name.log)"
  tail -n 3 "$work/$name.log"
  return $rc
}
status=0
if [ "$experiment_only" = "0" ]; then
  run test "$(grep -m1 '^bash tools/setup.sh test' README.md)" || status=1
fi
if [ "$test_only" = "0" ]; then
  run experiment "$(grep -m1 '^bash tools/setup.sh experiment' README.md)" || status=1
fi
exit $status
