#!/usr/bin/env bash
# The test command: set-up, build, then every test (unit tests, the freeglut fidelity test, the
# compiled-as-C test and every corpus scene compared with OSMesa under both drivers), then the
# scene parser under libFuzzer for FIXEDLIGHT_FUZZ_SECONDS (default 60; 0 skips it).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/tools/setup.sh"
build=${FIXEDLIGHT_BUILD_DIR:-$root/build}
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j"$(nproc)"
ctest --test-dir "$build" -j"$(nproc)" --output-on-failure "$@"
fuzz_seconds=${FIXEDLIGHT_FUZZ_SECONDS:-60}
if [ "$fuzz_seconds" != 0 ]; then "$root/tools/fuzz.sh" "$fuzz_seconds"; fi
