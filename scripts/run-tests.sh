#!/usr/bin/env bash
# Leaven tests: installs the packages, then runs the test jobs, each in its own
# build folder, and exits non-zero when any of them fails (the others still run):
#
#   main   Release build of everything, the project's code with -Wall -Wextra
#          -Werror (LEAVEN_WERROR=OFF: warnings only), then ctest (every label)
#   asan   AddressSanitizer + UndefinedBehaviorSanitizer build of the core, the
#          filters and their tests (build-asan): ctest -L 'core|filters'
#   tsan   ThreadSanitizer build of the core and its tests (build-tsan), the
#          core's loops on plain threads (Core/support/Parallel.h): the core tests that
#          compare thread counts or run pieces as threads
#   fuzz   LeavenFuzz, libFuzzer with Clang and ASan + UBSan (else a seeded
#          random driver), for LEAVEN_FUZZ_SECONDS (60) (build-fuzz): ctest -L fuzz
#
#   bash scripts/run-tests.sh [extra ctest arguments for the main job, e.g. -L python]
#
# LEAVEN_TEST_JOBS (default "main asan tsan fuzz"; "main" alone when extra
# ctest arguments are given) picks the jobs, e.g. LEAVEN_TEST_JOBS=main.
# LEAVEN_BUILD_DIR (default build) overrides the main job's build folder,
# LEAVEN_JOBS (default 2) the build and test parallelism. The sanitizers'
# suppression files are in Testing/Sanitizers.
set -uo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${LEAVEN_BUILD_DIR:-$root/build}"
jobs="${LEAVEN_JOBS:-2}"
if [ "$#" -gt 0 ]; then
  test_jobs="${LEAVEN_TEST_JOBS:-main}"
else
  test_jobs="${LEAVEN_TEST_JOBS:-main asan tsan fuzz}"
fi
supp="$root/Testing/Sanitizers"

if [ "$(id -u)" -eq 0 ]; then
  bash "$root/scripts/install-deps.sh" || exit 1
elif command -v sudo >/dev/null 2>&1; then
  sudo bash "$root/scripts/install-deps.sh" || exit 1
else
  echo "run-tests: not root and no sudo; assuming the packages of scripts/install-deps.sh are installed" >&2
fi

# Configure, build the given targets (all when none), run ctest with the given arguments.
#   run_build DIR "CMAKE ARGS" "TARGETS" CTEST_ARGS...
run_build() {
  local dir="$1" config="$2" targets="$3"
  shift 3
  # shellcheck disable=SC2086
  cmake -S "$root" -B "$dir" $config || return 1
  local target_args=()
  for t in $targets; do target_args+=(--target "$t"); done
  nice cmake --build "$dir" --parallel "$jobs" "${target_args[@]}" || return 1
  (cd "$dir" && ctest --output-on-failure -j "$jobs" "$@")
}

job_main() {
  run_build "$build" "-DCMAKE_BUILD_TYPE=Release -DLEAVEN_BUILD_PARAVIEW=ON -DLEAVEN_BUILD_TESTING=ON
    -DLEAVEN_WARNINGS=ON -DLEAVEN_WARNINGS_AS_ERRORS=${LEAVEN_WERROR:-ON}" "" "$@"
}

job_asan() {
  # The filters' tests load ParaView's VTK, which is not instrumented: only
  # the project's code is checked. No GUI, Python or command-line parts.
  ASAN_OPTIONS="detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1" \
  LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0" \
  UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$supp/ubsan.supp" \
  run_build "$root/build-asan" "-DCMAKE_BUILD_TYPE=RelWithDebInfo -DLEAVEN_BUILD_PARAVIEW=ON -DLEAVEN_BUILD_GUI=OFF
    -DLEAVEN_BUILD_TESTING=ON -DLEAVEN_SANITIZE=address,undefined" "LeavenCoreTests LeavenFilterTests" -L 'core|filters'
}

job_tsan() {
  TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$supp/tsan.supp" \
  run_build "$root/build-tsan" "-DCMAKE_BUILD_TYPE=RelWithDebInfo -DLEAVEN_BUILD_PARAVIEW=OFF -DLEAVEN_BUILD_TESTING=ON
    -DLEAVEN_SANITIZE=thread" "LeavenCoreTests" -L core -R 'Thread|Deterministic|Parallel|Pieces'
}

job_fuzz() {
  (
    # libFuzzer comes with Clang (clang-14 and libclang-rt-14-dev on Debian 12).
    if command -v clang++-14 >/dev/null 2>&1; then
      export CC=clang-14 CXX=clang++-14
    elif command -v clang++ >/dev/null 2>&1; then
      export CC=clang CXX=clang++
    fi
    export ASAN_OPTIONS="detect_leaks=1"
    export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$supp/ubsan.supp"
    run_build "$root/build-fuzz" "-DCMAKE_BUILD_TYPE=RelWithDebInfo -DLEAVEN_BUILD_PARAVIEW=OFF -DLEAVEN_BUILD_TESTING=OFF
      -DLEAVEN_BUILD_FUZZ=ON -DLEAVEN_FUZZ_SECONDS=${LEAVEN_FUZZ_SECONDS:-60} -DLEAVEN_SANITIZE=address,undefined" \
      "LeavenFuzz" -L fuzz
  )
}

failed=()
summary=()
for job in $test_jobs; do
  if ! declare -F "job_$job" >/dev/null; then
    echo "run-tests: unknown job '$job' (main asan tsan fuzz)" >&2
    exit 2
  fi
  echo "run-tests: === job $job ==="
  start=$(date +%s)
  if [ "$job" = main ]; then
    "job_$job" "$@"
  else
    "job_$job"
  fi
  status=$?
  seconds=$(( $(date +%s) - start ))
  if [ "$status" -eq 0 ]; then
    summary+=("$job: passed in ${seconds} s")
  else
    summary+=("$job: FAILED (status $status) after ${seconds} s")
    failed+=("$job")
  fi
done

echo "run-tests: === summary ==="
printf 'run-tests:   %s\n' "${summary[@]}"
if [ "${#failed[@]}" -gt 0 ]; then
  echo "run-tests: failed jobs: ${failed[*]}" >&2
  exit 1
fi
