#!/usr/bin/env bash
# The whole test suite under AddressSanitizer and UndefinedBehaviorSanitizer: a separate build
# (build-sanitize/) with every target instrumented, then every test, as tools/test.sh runs them.
# Any sanitizer report fails the test it happens in. Usage: tools/sanitize.sh [ctest arguments].
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/tools/setup.sh"
build=${FIXEDLIGHT_SANITIZE_BUILD_DIR:-$root/build-sanitize}
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
# -O1: quick to compile, and fast enough to run the suite under the sanitizers.
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS=$flags -O1" "-DCMAKE_C_FLAGS=$flags -O1" \
  "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" >/dev/null
cmake --build "$build" -j"$(nproc)"
# Mesa's own allocations that live until exit (its screen, LLVM's JIT) are not ours to report.
suppressions="$build/lsan-suppressions.txt"
printf 'leak:libOSMesa\nleak:libgallium\nleak:libLLVM\nleak:libglapi\nleak:swrast_dri\nleak:libdrm\n' >"$suppressions"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1
export LSAN_OPTIONS=suppressions=$suppressions
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# The freeglut fidelity test runs the real freeglut with GLX under Xvfb: the X and GL libraries
# it loads are unloaded at exit, so what they keep until then shows as leaks in an unknown
# module that no suppression can name. It runs with every other check on and leak detection off.
ctest --test-dir "$build" -j"$(nproc)" --output-on-failure --timeout 1800 -E freeglut_fidelity "$@"
ASAN_OPTIONS=${ASAN_OPTIONS/detect_leaks=1/detect_leaks=0} \
  ctest --test-dir "$build" --output-on-failure --timeout 1800 -R freeglut_fidelity "$@"
