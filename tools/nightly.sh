#!/usr/bin/env bash
# The nightly run (too long for CI): set-up, build, then `fixedlight random` on thousands of seeds
# through both drivers, every failure cut down to a reproducer, and a `fixedlight stress` run of
# ten million cases. Usage: tools/nightly.sh [SEEDS] [CASES] (default 1-5000 and 10000000).
# Writes $FIXEDLIGHT_NIGHTLY_DIR (default nightly/): random.txt, random-cases/ (the reproducers),
# stress.txt, stress.json, stress-cases/. Exits 1 when a seed fails or an invariant breaks.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seeds=${1:-1-5000}
cases=${2:-10000000}
"$root/tools/setup.sh"
build=${FIXEDLIGHT_BUILD_DIR:-$root/build}
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j"$(nproc)" --target fixedlight fl-reference
out=${FIXEDLIGHT_NIGHTLY_DIR:-$root/nightly}
rm -rf "$out/random-cases" "$out/stress-cases"
mkdir -p "$out"
status=0
"$build/bin/fixedlight" random --seeds "$seeds" --driver both --out "$out/random-cases" | tee "$out/random.txt" ||
  status=1
# One reference case in 500: 20,000 softpipe comparisons per ten million cases.
"$build/bin/fixedlight" stress --cases "$cases" --osmesa-every 500 --json "$out/stress.json" \
  --out "$out/stress-cases" | tee "$out/stress.txt" || status=1
exit $status
