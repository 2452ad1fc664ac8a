#!/usr/bin/env bash
# Installs the Debian packages surfctl builds against; does nothing when all are there.
set -euo pipefail
packages=(build-essential cmake pkg-config libeigen3-dev liborocos-kdl-dev liburdfdom-dev libode-dev libtomlplusplus-dev libassimp-dev libgtest-dev libbenchmark-dev
          chromium)  # chromium: the replay's browser tests (tests/python/test_replay.py)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "system dependencies: all present"
  exit 0
fi
echo "system dependencies: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
