#!/usr/bin/env bash
# Set up (packages + build), then run the whole test suite.
case "${1:-}" in -h | --help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;; esac
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
cd "$here/${FTLAB_BUILD_DIR:-build}"
ctest --output-on-failure -j "$(nproc)" --timeout 600
