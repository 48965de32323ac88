#!/usr/bin/env bash
# crowdik's one entry point on a fresh Debian 12 machine:
#   scripts/dev.sh run    install what is missing, build, run the main job (crowdik crowd)
#   scripts/dev.sh test   install what is missing, build, run the whole test suite (ctest)
#   scripts/dev.sh bench  install what is missing, build, run the benchmark
# Idempotent: packages already installed are not fetched again, the build is incremental.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config
  mesa-vulkan-drivers libvulkan-dev libvulkan-volk-dev vulkan-tools vulkan-validationlayers
  glslang-tools glslang-dev spirv-tools
  libglm-dev catch2 libcli11-dev nlohmann-json3-dev libcairo2-dev
)

install_missing() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return
  echo "installing: ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

build() {
  # CI builds with warnings as errors; a developer's build warns.
  local werror=OFF
  [ "${CI:-}" = "true" ] && werror=ON
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCROWDIK_WARNINGS_AS_ERRORS=$werror >/dev/null
  cmake --build build -j "$(nproc)"
}

case "${1:-}" in
  run)
    install_missing && build
    shift
    build/tools/crowdik crowd "$@"
    ;;
  test)
    install_missing && build
    ctest --test-dir build --output-on-failure
    ;;
  bench)
    install_missing && build
    shift
    build/bench/crowdik_bench "$@"
    ;;
  *)
    echo "usage: scripts/dev.sh run|test|bench [args]" >&2
    exit 2
    ;;
esac
