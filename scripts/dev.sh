#!/usr/bin/env bash
# crowdik's one entry point on a fresh Debian 12 machine:
#   scripts/dev.sh run    install what is missing, build (the Python package crowdik installed
#                         for python3 too), run the main job: the shipped scene
#                         (crowdik run scenes/hills.json: 1,000 walkers over a PNG
#                         heightfield, crowd.glb with its viewer page, walker.bvh, stats.json
#                         in crowdik_out/)
#   scripts/dev.sh test   install what is missing, build, run the whole test suite (ctest); then
#                         build it all again under AddressSanitizer and UndefinedBehaviorSanitizer,
#                         run the suite there (the largest crowds and batches at a quarter of
#                         their size, CROWDIK_TEST_SCALE; all but four tests, below), and each
#                         fuzz target for CROWDIK_FUZZ_SECONDS (default 12), one per core at once
#   scripts/dev.sh sanitize  the sanitizer build's run of the whole suite at full size
#   scripts/dev.sh bench  install what is missing, build, run the benchmark
#   scripts/dev.sh fuzz [seconds]  build the fuzz targets, run each (default 600 s)
# Idempotent: packages already installed are not fetched again, the build is incremental.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config
  mesa-vulkan-drivers libvulkan-dev libvulkan-volk-dev vulkan-tools vulkan-validationlayers
  glslang-tools glslang-dev spirv-tools
  libglm-dev catch2 libcli11-dev nlohmann-json3-dev libcairo2-dev libfontconfig-dev libtinygltf-dev
  libstb-dev
  clang libclang-rt-14-dev clang-format
  chromium assimp-utils
  python3-dev python3-numpy python3-pybind11 python3-pytest python3-dask python3-distributed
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

# The npm packages, as each package-lock.json pins them, from the npm registry: the viewer
# page's (tools/viewer: three.js, esbuild) and the web checks' (tests/web: the Khronos glTF
# validator, pngjs).
install_npm() {
  if ! command -v npm >/dev/null; then
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends nodejs npm
  fi
  for dir in tools/viewer tests/web; do
    npm ci --prefix "$dir" --no-audit --no-fund --loglevel=error >/dev/null
  done
}

build() {
  # CI builds with warnings as errors; a developer's build warns.
  local werror=OFF
  [ "${CI:-}" = "true" ] && werror=ON
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCROWDIK_WARNINGS_AS_ERRORS=$werror \
    -DCROWDIK_PYTHON=ON >/dev/null
  cmake --build build -j "$(nproc)"
  install_python
}

# The Python package crowdik (python/, docs/PYTHON.md) where Debian's python3 finds it:
# /usr/local/lib/python3.X/dist-packages.
install_python() {
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo cmake --install build --component python --prefix /usr/local >/dev/null
}

build_fuzz() {
  # The whole project (tests, tools, the benchmark unless $1 is OFF: `test` leaves bench_smoke,
  # its one test, to the release suite) and the fuzz targets of tests/fuzz, built with clang
  # under AddressSanitizer and UndefinedBehaviorSanitizer (any report stops the run), in a tree
  # of its own. -O1 and line tables only, not RelWithDebInfo's -O2 -g: the reports'
  # stack traces keep their files and lines, the suite runs as fast, and the tree compiles in
  # less time, its objects 40 % smaller.
  cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only -DNDEBUG" \
    -DCROWDIK_FUZZ=ON -DCROWDIK_PYTHON=ON -DCROWDIK_BUILD_BENCH="${1:-ON}" \
    "-DCMAKE_CXX_FLAGS=-fsanitize=address,undefined -fno-sanitize-recover=all -fsanitize=fuzzer-no-link" \
    >/dev/null
  cmake --build build-fuzz -j "$(nproc)"
}

# Leaks: only the Vulkan driver's own allocations are suppressed (tests/lsan.supp). The Vulkan
# loader unloads lavapipe when the last instance is destroyed, before LeakSanitizer reports at
# exit, and a leak from an unloaded module has no module name for a suppression to match: the
# sanitizer runs preload lavapipe (sanitizer_preload) so that it stays mapped and named.
export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp"
sanitizer_preload=$(ls /usr/lib/*/libvulkan_lvp.so 2>/dev/null | head -n 1 || true)

# What `test` leaves to the release suite (`sanitize` runs them too), for CI's 20 minutes: the
# suites whose time under the sanitizers is lavapipe's compiler and kernels, not crowdik's
# host code, which other tests run there. humanoid_rig_shapes builds the kernels of eight
# other rigs (5 minutes under ASan's allocator); equivalence compares the chain kernel and the
# CPU reference on large batches (fuzz_chains and the corpus's kernel rows compare them under
# the sanitizers); bench_smoke builds the benchmark's ten chain kernels; find_package builds
# and installs a consumer project, packaging rather than code.
sanitized_suite_leaves_out='^(humanoid_rig_shapes|equivalence|bench_smoke|find_package)$'

# The ctest suite in the sanitizer tree (arguments: ctest's). Under AddressSanitizer lavapipe
# builds a humanoid kernel in 11-35 s instead of 1.5-6 s (the sanitizer's allocator serves the
# driver's compiler too, and maps fresh pages for each of its blocks over 128 KiB), and the
# CPU reference runs 5-10x slower: `test` runs it with CROWDIK_TEST_SCALE=0.25, which the
# tests of large crowds read (tests/test_support.h, Scaled), to keep CI under 20 minutes.
run_sanitized_suite() {
  LD_PRELOAD="$sanitizer_preload" UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-fuzz -j "$(nproc)" --output-on-failure "$@"
}

# Each fuzz target for $1 seconds (its start included), from the committed seeds
# (tests/fuzz/corpus, read only) and what earlier runs found (build-fuzz/corpus). Fails on a
# crash, a hang, a leak outside the Vulkan driver (tests/lsan.supp), a sanitizer report or
# a CPU/kernel difference; the input that did it is left in build-fuzz/crashes. A target runs
# on one thread: as many run at once as there are cores, each printing its log when done.
fuzz_one() {
  local target=$1 seconds=$2
  mkdir -p "build-fuzz/corpus/$target"
  # The character and clip targets' seeds are also the test characters (scenes/characters).
  local seeds=("tests/fuzz/corpus/$target")
  if [ "$target" = character ] || [ "$target" = clip ]; then seeds+=(scenes/characters); fi
  local status=0
  # Inputs up to 1 MiB: the glTF seeds of deep nesting are 200 kB.
  LD_PRELOAD="$sanitizer_preload" "build-fuzz/tests/fuzz/fuzz_$target" \
    -max_total_time="$seconds" -timeout=60 -max_len=1048576 -print_final_stats=1 \
    -artifact_prefix=build-fuzz/crashes/ \
    "build-fuzz/corpus/$target" "${seeds[@]}" >"build-fuzz/fuzz_$target.log" 2>&1 || status=$?
  echo "fuzz_$target: $seconds s, exit $status"
  cat "build-fuzz/fuzz_$target.log"
  return "$status"
}

run_fuzz() {
  mkdir -p build-fuzz/crashes
  local targets=(rig chains humanoids scene heightfield mesh_heightfield character clip)
  local cores failed=0 i
  cores=$(nproc)
  for ((i = 0; i < ${#targets[@]}; i += cores)); do
    local pids=()
    for target in "${targets[@]:i:cores}"; do
      fuzz_one "$target" "$1" &
      pids+=($!)
    done
    for pid in "${pids[@]}"; do wait "$pid" || failed=1; done
  done
  return "$failed"
}

case "${1:-}" in
  run)
    install_missing && install_npm && build
    shift
    build/tools/crowdik run scenes/hills.json "$@"
    ;;
  test)
    install_missing && install_npm && build
    ctest --test-dir build -j "$(nproc)" --output-on-failure
    build_fuzz OFF
    CROWDIK_TEST_SCALE=0.25 run_sanitized_suite -E "$sanitized_suite_leaves_out"
    run_fuzz "${CROWDIK_FUZZ_SECONDS:-12}"
    ;;
  sanitize)
    install_missing && install_npm && build_fuzz
    run_sanitized_suite
    ;;
  fuzz)
    install_missing && install_npm && build_fuzz
    run_fuzz "${2:-600}"
    ;;
  bench)
    install_missing && install_npm && build
    shift
    build/bench/crowdik_bench "$@"
    ;;
  *)
    echo "usage: scripts/dev.sh run|test|sanitize|bench|fuzz [args]" >&2
    exit 2
    ;;
esac
