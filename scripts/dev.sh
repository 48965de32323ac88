#!/usr/bin/env bash
# crowdik's one entry point on a fresh Debian 12 machine:
#   scripts/dev.sh run    install what is missing, build, run the main job (crowdik crowd)
#   scripts/dev.sh test   install what is missing, build, run the whole test suite (ctest); then
#                         build it all again under AddressSanitizer and UndefinedBehaviorSanitizer,
#                         run the suite there but the two tests labelled slow_under_asan, and
#                         each fuzz target for CROWDIK_FUZZ_SECONDS (default 60)
#   scripts/dev.sh sanitize  the sanitizer build's run of the whole suite, slow_under_asan
#                         tests included
#   scripts/dev.sh bench  install what is missing, build, run the benchmark
#   scripts/dev.sh fuzz [seconds]  build the fuzz targets, run each (default 600 s)
# Idempotent: packages already installed are not fetched again, the build is incremental.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config
  mesa-vulkan-drivers libvulkan-dev libvulkan-volk-dev vulkan-tools vulkan-validationlayers
  glslang-tools glslang-dev spirv-tools
  libglm-dev catch2 libcli11-dev nlohmann-json3-dev libcairo2-dev libfontconfig-dev
  clang libclang-rt-14-dev clang-format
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

build_fuzz() {
  # The whole project (tests, tools, the benchmark) and the fuzz targets of tests/fuzz, built
  # with clang under AddressSanitizer and UndefinedBehaviorSanitizer (any report stops the run),
  # in a tree of its own.
  cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCROWDIK_FUZZ=ON \
    "-DCMAKE_CXX_FLAGS=-fsanitize=address,undefined -fno-sanitize-recover=all -fsanitize=fuzzer-no-link" \
    >/dev/null
  cmake --build build-fuzz -j "$(nproc)"
}

# Leaks: only the Vulkan driver's own allocations are suppressed (tests/lsan.supp).
export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp"

# The ctest suite in the sanitizer tree (arguments: ctest's, e.g. a label to leave out). Under
# AddressSanitizer lavapipe builds a humanoid kernel in 25-60 s instead of 3-13 s (the
# sanitizer's allocator serves the driver's compiler too, and maps and unmaps its large blocks):
# `test` leaves the two tests that build a dozen each (label slow_under_asan) to `sanitize`.
run_sanitized_suite() {
  UBSAN_OPTIONS=print_stacktrace=1 ctest --test-dir build-fuzz -j "$(nproc)" --output-on-failure "$@"
}

# Each fuzz target for $1 seconds (its start included), from the committed seeds
# (tests/fuzz/corpus, read only) and what earlier runs found (build-fuzz/corpus). Fails on a
# crash, a hang, a leak outside the Vulkan driver (tests/lsan.supp), a sanitizer report or
# a CPU/kernel difference; the input that did it is left in build-fuzz/crashes.
run_fuzz() {
  mkdir -p build-fuzz/crashes
  for target in rig chains humanoids; do
    mkdir -p "build-fuzz/corpus/$target"
    echo "fuzz_$target: $1 s"
    "build-fuzz/tests/fuzz/fuzz_$target" \
      -max_total_time="$1" -timeout=60 -print_final_stats=1 -artifact_prefix=build-fuzz/crashes/ \
      "build-fuzz/corpus/$target" "tests/fuzz/corpus/$target"
  done
}

case "${1:-}" in
  run)
    install_missing && build
    shift
    build/tools/crowdik crowd "$@"
    ;;
  test)
    install_missing && build
    ctest --test-dir build -j "$(nproc)" --output-on-failure
    build_fuzz
    run_sanitized_suite --label-exclude slow_under_asan
    run_fuzz "${CROWDIK_FUZZ_SECONDS:-60}"
    ;;
  sanitize)
    install_missing && build_fuzz
    run_sanitized_suite
    ;;
  fuzz)
    install_missing && build_fuzz
    run_fuzz "${2:-600}"
    ;;
  bench)
    install_missing && build
    shift
    build/bench/crowdik_bench "$@"
    ;;
  *)
    echo "usage: scripts/dev.sh run|test|sanitize|bench|fuzz [args]" >&2
    exit 2
    ;;
esac
