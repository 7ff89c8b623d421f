#!/usr/bin/env bash
# Fuzzes the scene parser with libFuzzer (clang, ASan, UBSan), seeded with every scene file of
# the project. Usage: tools/fuzz.sh [SECONDS] (default 60). Exits non-zero on any finding; the
# input that caused it is written to $build/fuzz-artifacts/.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=${1:-60}
build=${FIXEDLIGHT_FUZZ_BUILD_DIR:-$root/build-fuzz}
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DFL_FUZZ=ON "-DCMAKE_CXX_FLAGS=$flags" "-DCMAKE_C_FLAGS=$flags" >/dev/null
cmake --build "$build" --target fl_scene_fuzz -j"$(nproc)" >/dev/null
# The working corpus grows run by run; the seeds are the corpus scenes and the parser's test files.
rm -rf "$build/fuzz-artifacts"
mkdir -p "$build/fuzz-corpus" "$build/fuzz-artifacts"
find "$root/scenes/corpus" "$root/scenes/tests/data" -name '*.scn' -size -64k -exec cp -n {} "$build/fuzz-corpus/" \;
echo "fuzzing the scene parser for $seconds s (seeds: $(ls "$build/fuzz-corpus" | wc -l) files)"
export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
"$build/bin/fl_scene_fuzz" "$build/fuzz-corpus" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -max_len=65536 -print_final_stats=1 -artifact_prefix="$build/fuzz-artifacts/" 2>&1 |
  grep -E "^#[0-9]+ *(DONE|pulse)|^stat::|ERROR|SUMMARY|Test unit written|==[0-9]+==|deadly|crash|timeout|leak|out-of-memory" || true
# libFuzzer's exit status is lost in the pipe: a finding leaves an artifact.
if compgen -G "$build/fuzz-artifacts/*" >/dev/null; then
  echo "fuzz: findings in $build/fuzz-artifacts/:" >&2
  ls "$build/fuzz-artifacts" >&2
  exit 1
fi
echo "fuzz: no crash, hang, leak or sanitizer report in $seconds s"
