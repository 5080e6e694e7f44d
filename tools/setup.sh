#!/usr/bin/env bash
# Installs what xcsrr needs on Debian 12 (system libraries, then the package with pip).
# Usage: tools/setup.sh [extra]   extra: "experiment" (default) or "test".
set -euo pipefail
extra="${1:-experiment}"
cd "$(dirname "$0")/.."
SUDO=""
if [ "$(id -u)" != "0" ] && command -v sudo >/dev/null; then SUDO="sudo"; fi
pkgs="libeigen3-dev libode-dev libosmesa6-dev pkg-config g++ cmake doctest-dev clang-format"
if ! dpkg -s $pkgs >/dev/null 2>&1; then
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq $pkgs
fi
python3 -m pip install -q --upgrade pip
python3 -m pip install -q ".[${extra}]"
