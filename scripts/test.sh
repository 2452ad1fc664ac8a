#!/usr/bin/env bash
# Every test: C++ (ctest), the examples against an installed surfctl, Python (pytest).
# Sets everything up first. Idempotent.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-2}
bash scripts/install-system-deps.sh

echo "== C++: configure, build, ctest"
cmake -S . -B build/ctest -DCMAKE_BUILD_TYPE=Release -DSURFCTL_BUILD_TESTS=ON -DSURFCTL_BUILD_EXAMPLES=ON \
  -DSURFCTL_WARNINGS_AS_ERRORS=ON -DCMAKE_INSTALL_PREFIX="$PWD/build/install"
cmake --build build/ctest -j"$JOBS"
ctest --test-dir build/ctest --output-on-failure -j"$JOBS"

echo "== C++: install, then build and run the examples against the installed package"
cmake --install build/ctest > /dev/null
cmake -S examples/installed -B build/examples-installed -DCMAKE_PREFIX_PATH="$PWD/build/install"
cmake --build build/examples-installed -j"$JOBS"
for exe in build/examples-installed/[0-9]*; do
  [ -x "$exe" ] || continue
  echo "-- $exe"; "$exe" > /dev/null
done

echo "== Python: install, examples, pytest"
bash scripts/setup-python.sh
for ex in examples/[0-9]*.py; do
  echo "-- $ex"; MPLBACKEND=Agg .venv/bin/python "$ex" > /dev/null
done
.venv/bin/python -m pytest -q
