#!/usr/bin/env bash
# The conformance command: set-up, build, then compare every scene of scenes/corpus with OSMesa
# under llvmpipe and softpipe, print the summary and write the report folder (default: report/).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/tools/setup.sh"
build=${FIXEDLIGHT_BUILD_DIR:-$root/build}
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j"$(nproc)" --target fixedlight fl-reference
cd "$root"
exec "$build/bin/fixedlight" conform scenes/corpus --driver both -j "${FIXEDLIGHT_JOBS:-$(nproc)}" \
  --report "${FIXEDLIGHT_REPORT_DIR:-report}" "$@"
