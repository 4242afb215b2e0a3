#!/usr/bin/env bash
# Memory of long runs: Fig. 5's torque phase held for D simulated seconds (1 ms step, the time
# series logged every 100th sample), for D = 36, 360 and 3600 s. Prints the process's peak RSS
# (VmHWM, from metrics.json) and the loop's speed for each; flat memory means the peak does not
# grow with D.   scripts/long_run_rss.sh [BUILD_DIR] [DURATIONS...]
case "${1:-}" in -h | --help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;; esac
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
shift || true
durations=("$@")
[ ${#durations[@]} -gt 0 ] || durations=(36 360 3600)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf '%10s %12s %14s %14s %12s\n' "sim s" "steps" "peak RSS MB" "loop s" "realtime x"
for D in "${durations[@]}"; do
  "$build/ftlab" run scenarios/fig5_torque.yaml --out "$out/run" --set duration="$D" \
    --set physics.timestep=0.001 --set outputs.log_decimation=100 >/dev/null
  /usr/bin/python3 - "$out/run/metrics.json" "$D" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))["run"]
print("%10s %12d %14.1f %14.2f %12.0f" % (sys.argv[2], r["steps"], r["peak_rss_mb"], r["loop_time_s"],
                                          r["sim_time_s"] / r["loop_time_s"]))
PY
done
