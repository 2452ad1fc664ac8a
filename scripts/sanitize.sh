#!/usr/bin/env bash
# The C++ tests built with AddressSanitizer (+ LeakSanitizer) and UndefinedBehaviorSanitizer;
# any report fails the run. The allocation-counting assertions are skipped in this build
# (ASan owns malloc). Called by .ci/run after the test command.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-2}
bash scripts/install-system-deps.sh
cmake -S . -B build/sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSURFCTL_SANITIZE=ON \
  -DSURFCTL_BUILD_EXAMPLES=OFF -DSURFCTL_BUILD_TESTS=ON
cmake --build build/sanitize -j"$JOBS"
# Third-party leaks we cannot fix are suppressed by name, each with its reason, in lsan.supp.
UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ASAN_OPTIONS=detect_leaks=1 \
  LSAN_OPTIONS=suppressions="$PWD/scripts/lsan.supp":print_suppressions=0 \
  ctest --test-dir build/sanitize --output-on-failure -j"$JOBS"
