#!/usr/bin/env bash
# ftlab set-up: installs the Debian packages the project needs (as root, on Debian 12) and builds
# into build/ (Release). Idempotent: packages already present are not reinstalled and an up-to-date
# build does nothing.
case "${1:-}" in -h | --help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;; esac
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"

packages=(
  build-essential cmake pkg-config git
  libmujoco-dev libmujoco-samples libqhull-dev      # physics (Debian's mujocoConfig needs qhull)
  libeigen3-dev libceres-dev                        # math, bounded least squares (IK)
  libcli11-dev libyaml-cpp-dev nlohmann-json3-dev   # CLI, scenario files, JSON outputs
  libssl-dev                                        # SHA-256 of the output manifests
  libosmesa6-dev                                    # offscreen rendering
  libgtest-dev libgmock-dev libbenchmark-dev        # tests, benchmarks
  liborocos-kdl-dev                                 # IK benchmark reference (KDL NR_JL)
  ffmpeg python3 python3-matplotlib python3-numpy   # video, plots
  python3-yaml                                      # tests: metrics recomputed from the CSV
  pybind11-dev python3-dev python3-pytest           # the Python package and its tests
  slurm-wlm munge                                   # a real single-node Slurm for the sweep test
  mkdocs mkdocs-material                            # the manual (docs/, built --strict by the tests)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup.sh: missing packages: ${missing[*]}; run as root (apt-get install) first" >&2
    exit 2
  fi
  echo "setup.sh: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

build_type="${FTLAB_BUILD_TYPE:-Release}"
build_dir="${FTLAB_BUILD_DIR:-build}"
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE="$build_type" ${FTLAB_CMAKE_ARGS:-} >/dev/null
cmake --build "$build_dir" -j "$(nproc)"
