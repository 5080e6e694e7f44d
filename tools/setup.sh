#!/usr/bin/env bash
# Sets xcsrr up on Debian 12: the system libraries (apt-get, with sudo when not root),
# then a project virtual environment .venv (Debian's Python refuses pip outside one,
# PEP 668) holding the package and its extra. The README's commands then run .venv's
# Python.
# Usage: tools/setup.sh [extra]   extra: "experiment" (default), "test", "rl" or "sim".
set -euo pipefail
extra="${1:-experiment}"
cd "$(dirname "$0")/.."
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
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq $missing
fi
PY="${XCSRR_PYTHON:-python3}"
if [ ! -x .venv/bin/python ]; then
  "$PY" -m venv .venv
fi
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q ".[${extra}]"
echo "setup: done; run with .venv/bin/python (or: source .venv/bin/activate)"
