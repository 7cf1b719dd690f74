#!/usr/bin/env bash
# Installs every Debian package the project needs to build, run and test.
# Idempotent: when everything is present it only says so. As root it runs apt-get itself;
# otherwise it prints the exact apt-get line to run and stops with exit code 1.
set -euo pipefail

packages=(
  # toolchain
  g++ cmake make pkg-config
  # core and app libraries
  libeigen3-dev libmujoco-dev liburdfdom-dev libyaml-cpp-dev libcli11-dev
  # MuJoCo's CMake package config asks for OpenGL even for physics-only use
  libgl-dev libopengl-dev
  # off-screen rendering (software GL) and video encoding
  libosmesa6-dev ffmpeg
  # the live window of `teleop run --view` (GLFW; TELEOP_WITH_VIEWER)
  libglfw3-dev
  # the viewer's tests (tests/viewer): a virtual X server (its benchmark's xvfb-run needs xauth),
  # synthetic keys and mouse drags, and Xlib to find, capture and close the window from outside
  # the program (libx11-dev is only a recommendation of libglfw3-dev)
  xvfb xauth xdotool libx11-dev
  # the run's plots (app/report/plots): gnuplot 5.4 with the pngcairo terminal, no X11
  gnuplot-nox
  # tests and benchmarks (KDL is the speed and correctness reference; Ipopt the QP solver's,
  # whose pkg-config links -llapack -lblas without depending on their dev packages)
  libgtest-dev libgmock-dev libbenchmark-dev liborocos-kdl-dev
  coinor-libipopt-dev liblapack-dev libblas-dev
  # the fuzz targets (tests/fuzz) and the sanitized builds (tests/sanitize): clang++ builds them,
  # libFuzzer's and the sanitizers' runtimes ship in libclang-rt-14-dev on bookworm (the
  # compiler-rt of clang 14), llvm-symbolizer (file and line in a report) in llvm-14
  clang libclang-rt-14-dev llvm-14
  # the Slurm launcher's tests (label slurm) run a real single-node cluster:
  # tests/support/slurm_cluster.sh starts munged, slurmctld and slurmd itself (no systemd needed;
  # apt does not start them in containers, where policy-rc.d refuses it)
  slurm-wlm munge
  # the run's MCAP (app/report/mcap_writer): its chunks are compressed with zstd or lz4, its
  # CRC-32 is zlib's
  libzstd-dev liblz4-dev zlib1g-dev
  # the run's and the study's report.html inline Chart.js from Debian; the browser tests load
  # the reports in headless Chromium
  libjs-chart.js chromium
  # the independent readers of the outputs (tests/js: Foxglove's MCAP and ROS 2 packages, from
  # the npm registry with a committed lock file)
  nodejs
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done
# npm: Debian's package, unless the installed Node.js brings its own (NodeSource's nodejs
# conflicts with Debian's npm)
if ! command -v npm >/dev/null 2>&1; then missing+=(npm); fi

# the JavaScript test readers, installed exactly as tests/js/package-lock.json pins them; again
# only when the lock file changed since the last install
install_js() {
  local dir
  dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/tests/js"
  if [ -f "$dir/node_modules/.package-lock.json" ] &&
    [ "$dir/node_modules/.package-lock.json" -nt "$dir/package-lock.json" ]; then
    echo "setup: tests/js packages present"
    return
  fi
  echo "setup: installing tests/js packages (npm ci)"
  (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
}

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  install_js
  exit 0
fi

line="apt-get install -y --no-install-recommends ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "setup: missing packages; run as root:" >&2
  echo "  apt-get update && $line" >&2
  exit 1
fi

echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
install_js
