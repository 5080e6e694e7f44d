#!/usr/bin/env bash
# Sets xcsrr up on Debian 12: the system libraries (apt-get, with sudo when not root),
# then a project virtual environment .venv (Debian's Python refuses pip outside one,
# PEP 668) holding the package and its extra. The README's commands then run .venv's
# Python. The build's progress shows as it goes (ninja's [n/N] steps); pip's whole
# output is kept in .venv/setup.log.
# Usage: tools/setup.sh [extra]   extra: "experiment" (default), "test", "sim", "sac" or "bench"
# (pyproject.toml's [project.optional-dependencies]).
set -euo pipefail
extra="${1:-experiment}"
cd "$(dirname "$0")/.."
extras="experiment test sim sac bench"
case " $extras " in
  *" $extra "*) ;;
  *) echo "setup: unknown extra '$extra' (one of: $extras)" >&2; exit 2 ;;
esac
SUDO=""
if [ "$(id -u)" != "0" ]; then
  if command -v sudo >/dev/null; then SUDO="sudo"; else
    echo "setup: not root and no sudo: install the Debian packages by hand" >&2
  fi
fi
pkgs="libeigen3-dev libode-dev libosmesa6-dev pkg-config g++ cmake ninja-build doctest-dev
      clang-format python3 python3-venv python3-dev python3-pip git"
missing=""
for p in $pkgs; do dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"; done
if [ -n "$missing" ]; then
  echo "setup: installing the Debian packages$missing"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq $missing
fi
PY="${XCSRR_PYTHON:-python3}"
if [ ! -x .venv/bin/python ]; then
  "$PY" -m venv .venv
fi
.venv/bin/python -m pip install -q --upgrade pip
log=.venv/setup.log
echo "setup: installing xcsrr[$extra] and building its C++ core (a few minutes on 2 cores)"
# ninja's steps, as a line that rewrites itself on a terminal, else every tenth.
progress() {
  local tty="$1" last=0 shown=0 line n m
  while IFS= read -r line; do
    if [[ $line =~ ^\ *\[([0-9]+)/([0-9]+)\]\  ]]; then
      n=${BASH_REMATCH[1]} m=${BASH_REMATCH[2]}
      if [ "$tty" = 1 ]; then
        printf '\rsetup: build step %d/%d' "$n" "$m"
        shown=1
      elif (( m > 0 && 10 * n / m > last )); then
        last=$(( 10 * n / m ))
        echo "setup: build step $n/$m"
      fi
    elif [[ $line == "Successfully installed"* ]]; then
      if [ "$shown" = 1 ]; then printf '\n'; fi
      echo "setup: $line"
    fi
  done
}
tty=0
[ -t 1 ] && tty=1
if ! .venv/bin/python -m pip install -v ".[${extra}]" --config-settings=build.verbose=true \
    2>&1 | tee "$log" | progress "$tty"; then
  echo "setup: pip install failed; the end of $log:" >&2
  tail -n 40 "$log" >&2
  exit 1
fi
echo "setup: done; run with .venv/bin/python (or: source .venv/bin/activate)"
