#!/usr/bin/env bash
# Fuzzes with libFuzzer (clang, ASan, UBSan) under a memory limit. Usage:
#   tools/fuzz.sh [SECONDS] [parser|command|both]     (default: 60 both)
# `parser`: the scene parser alone (scenes/fuzz/scene_parser_fuzz.cpp). `command`: the whole
# command path (conformance/fuzz/command_path_fuzz.cpp): parse, replay, the engine in every
# arithmetic, every diff, defect recognition and the reports, against a reference stub, and
# reference-result bytes through the reader that validates them. `both` gives each half the time.
# Seeds: every scene file of the project, and fl-reference's real results for the command
# target's fixed scene. Exits non-zero on any finding; the input that caused it is written to
# $build/fuzz-artifacts/.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=${1:-60}
which=${2:-both}
case "$which" in parser | command | both) ;; *) echo "fuzz.sh: unknown target '$which' (parser, command or both)" >&2; exit 2 ;; esac
case "$seconds" in '' | *[!0-9]*) echo "fuzz.sh: SECONDS must be a whole number, not '$seconds'" >&2; exit 2 ;; esac
build=${FIXEDLIGHT_FUZZ_BUILD_DIR:-$root/build-fuzz}
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DFL_FUZZ=ON "-DCMAKE_CXX_FLAGS=$flags" "-DCMAKE_C_FLAGS=$flags" >/dev/null
targets=()
[ "$which" != command ] && targets+=(fl_scene_fuzz)
[ "$which" != parser ] && targets+=(fl_command_fuzz fl-reference)
cmake --build "$build" --target "${targets[@]}" -j"$(nproc)" >/dev/null
rm -rf "$build/fuzz-artifacts"
mkdir -p "$build/fuzz-artifacts"
export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

# run TARGET CORPUS SECONDS: one libFuzzer run, its findings in fuzz-artifacts/.
run() {
  echo "fuzzing $1 for $3 s (corpus: $(ls "$2" | wc -l) files)"
  # -rss_limit_mb: the process; -malloc_limit_mb: any one allocation (a scene that asks for more
  # than its limits allow must be refused before it allocates).
  "$build/bin/$1" "$2" -max_total_time="$3" -timeout=20 -rss_limit_mb=2560 -malloc_limit_mb=1024 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$build/fuzz-artifacts/$1-" 2>&1 |
    grep -E "^#[0-9]+ *(DONE|pulse)|^stat::|ERROR|SUMMARY|Test unit written|==[0-9]+==|deadly|crash|timeout|leak|out-of-memory" || true
}

seed_scenes() {
  mkdir -p "$1"
  find "$root/scenes/corpus" "$root/scenes/tests/data" "$root/conformance/tests/scenes" -name '*.scn' -size -64k \
    -exec cp -n {} "$1/" \;
}

share=$seconds
[ "$which" = both ] && share=$(((seconds + 1) / 2))
if [ "$which" != command ]; then
  seed_scenes "$build/fuzz-corpus"
  run fl_scene_fuzz "$build/fuzz-corpus" "$share"
fi
if [ "$which" != parser ]; then
  corpus="$build/fuzz-corpus-command"
  seed_scenes "$corpus"
  # Real reference results for the fixed scene, from both drivers: the reader's valid inputs.
  # (softpipe as the tool runs it: without draw's LLVM path, which crashes inside libLLVM in a
  # clang-ASan process.)
  for driver in llvmpipe softpipe; do
    draw_llvm=$([ "$driver" = softpipe ] && echo 0 || echo 1)
    ASAN_OPTIONS=detect_leaks=0 GALLIUM_DRIVER=$driver DRAW_USE_LLVM=$draw_llvm "$build/bin/fl-reference" \
      "$root/conformance/fuzz/reference_result_scene.scn" >"$corpus/result-$driver.bin" 2>/dev/null ||
      rm -f "$corpus/result-$driver.bin"
  done
  run fl_command_fuzz "$corpus" "$share"
fi

# libFuzzer's exit status is lost in the pipe: a finding leaves an artifact.
if compgen -G "$build/fuzz-artifacts/*" >/dev/null; then
  echo "fuzz: findings in $build/fuzz-artifacts/:" >&2
  ls "$build/fuzz-artifacts" >&2
  exit 1
fi
echo "fuzz: no crash, hang, leak, memory past the limits or sanitizer report in $seconds s ($which)"
