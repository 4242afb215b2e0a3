#!/usr/bin/env bash
# Set up (packages + build), then run one scenario and say where its results are.
#   scripts/run.sh [SCENARIO] [ftlab run options...]     (default: scenarios/fig4_force.yaml)
case "${1:-}" in -h | --help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;; esac
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
scenario="${1:-scenarios/fig4_force.yaml}"
[ $# -gt 0 ] && shift
cd "$here"
set +e
"${FTLAB_BUILD_DIR:-build}/ftlab" run "$scenario" "$@"
code=$?
set -e
case $code in
  0) echo "run.sh: done; results are in the folder printed above (by default a new runs/<scenario name>/<timestamp>/, linked as runs/<scenario name>/latest)" ;;
  1) echo "run.sh: the run finished but an expect: bound failed (see above)" >&2 ;;
  2) echo "run.sh: bad input or usage (see above)" >&2 ;;
  3) echo "run.sh: the simulation diverged (see above)" >&2 ;;
esac
exit $code
