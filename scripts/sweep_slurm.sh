#!/usr/bin/env bash
# An ftlab sweep as a Slurm job array: array task K of N runs `ftlab sweep --shard K/N`, writing
# OUT_DIR/part-K-of-N.json; a job that depends on the whole array (afterok) then runs
# `ftlab sweep --merge OUT_DIR`, which writes OUT_DIR/sweep.csv - the same table an unsharded
# sweep gives. OUT_DIR must be on a file system all nodes share.
#
#   Submit (on the login node, from the repository):
#     scripts/sweep_slurm.sh submit N OUT_DIR SCENARIO --vary KEY=V1,V2,... [sweep options]
#   Each array task runs (Slurm sets SLURM_ARRAY_TASK_ID/_MIN/_COUNT):
#     scripts/sweep_slurm.sh task OUT_DIR SCENARIO --vary ... [sweep options]
#
# Environment: FTLAB (the binary; default build/ftlab of this repository), CPUS (cores per task,
# default 2: each task runs its variants on that many threads), SBATCH_ARGS (more sbatch
# options, e.g. "--partition=short --time=01:00:00"). submit resolves FTLAB and OUT_DIR to
# absolute paths and hands FTLAB to the jobs (sbatch runs a spooled copy of this script, whose
# folder is not the repository's); the jobs run in the folder submit was called from.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
FTLAB=${FTLAB:-$here/build/ftlab}
usage() { sed -n '2,16p' "$0" >&2; exit 2; }
case "${1:-}" in -h | --help) sed -n '2,16p' "$0"; exit 0 ;; esac
[ $# -ge 1 ] || usage
mode=$1
shift
case "$mode" in
  submit)
    [ $# -ge 4 ] || usage
    n=$1 out=$2
    shift 2
    [[ "$n" =~ ^[1-9][0-9]*$ ]] || { echo "sweep_slurm.sh: N must be a positive integer, got '$n'" >&2; exit 2; }
    command -v sbatch >/dev/null || { echo "sweep_slurm.sh: sbatch not found (not a Slurm login node?)" >&2; exit 2; }
    [ -x "$FTLAB" ] || { echo "sweep_slurm.sh: FTLAB '$FTLAB' is no executable (build first, or export FTLAB)" >&2; exit 2; }
    FTLAB=$(realpath "$FTLAB")
    mkdir -p "$out"
    out=$(realpath "$out")
    # Fail here, not on the cluster, if the scenario or the axes are wrong.
    "$FTLAB" validate "$1" >/dev/null
    cpus=${CPUS:-2}
    # shellcheck disable=SC2086
    jid=$(sbatch --parsable --job-name=ftlab-sweep --array="1-$n" --cpus-per-task="$cpus" \
            --chdir="$PWD" --export="ALL,FTLAB=$FTLAB" \
            --output="$out/slurm-%A_%a.log" ${SBATCH_ARGS:-} "$0" task "$out" "$@")
    jid=${jid%%;*}
    # shellcheck disable=SC2086
    mid=$(sbatch --parsable --job-name=ftlab-merge --dependency="afterok:$jid" \
            --chdir="$PWD" --output="$out/slurm-merge-%j.log" ${SBATCH_ARGS:-} \
            --wrap="'$FTLAB' sweep --merge '$out'")
    echo "submitted array job $jid ($n tasks) and merge job ${mid%%;*}; results: $out/sweep.csv"
    ;;
  task)
    [ $# -ge 3 ] || usage
    out=$1
    shift
    : "${SLURM_ARRAY_TASK_ID:?task mode runs inside a Slurm array job}"
    count=${SLURM_ARRAY_TASK_COUNT:?}
    k=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-1} + 1))
    exec "$FTLAB" sweep "$@" --out "$out" --shard "$k/$count" --jobs "${SLURM_CPUS_PER_TASK:-1}"
    ;;
  *) usage ;;
esac
