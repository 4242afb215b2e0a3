#!/usr/bin/env bash
# The test suite built with AddressSanitizer + UndefinedBehaviorSanitizer (into build-asan/).
# Run after scripts/setup.sh (packages); CI runs it after scripts/test.sh.
case "${1:-}" in -h | --help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;; esac
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFTLAB_SANITIZE=ON -DFTLAB_BUILD_PYTHON=OFF \
      -DFTLAB_BUILD_BENCH=OFF >/dev/null
cmake --build build-asan -j "$(nproc)"
cd build-asan
# Leak checking needs ptrace, which sandboxes may forbid; memory errors and UB still abort.
ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --output-on-failure -j "$(nproc)" --timeout 900
