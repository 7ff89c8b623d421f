#!/usr/bin/env bash
# Makes the apitrace traces of the corpus's C programs (scenes/corpus/*.c -> *.trace), the way the
# committed ones were made: each program compiled with $CC (cc) and $FIXEDLIGHT_CFLAGS against
# freeglut, run under `apitrace trace` on a private Xvfb display, its PROGRAM.events delivered as
# real X input with xdotool (a key press per `key`, a click per `click`), then ESC, which the
# corpus's programs quit on (another program gets SIGTERM 3 s later; apitrace writes the trace out).
# Not part of the tests (they read the committed traces); it needs apitrace, xvfb and xdotool:
#   apt-get install apitrace xvfb xauth xdotool freeglut3-dev
#
#   tools/trace-programs.sh [PROGRAM.c ...]      (default: every scenes/corpus/*.c)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
for tool in apitrace xvfb-run xdotool cc; do
  command -v "$tool" >/dev/null || { echo "trace-programs: $tool is missing" >&2; exit 2; }
done
programs=("$@")
[ ${#programs[@]} -gt 0 ] || programs=("$root"/scenes/corpus/*.c)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The events file as xdotool commands (one line each), relative to the program's window.
xdotool_script() {
  local events=$1
  [ -f "$events" ] || return 0
  sed -e 's/#.*//' "$events" | while read -r verb a b c d; do
    case "$verb" in
      "") ;;
      key) echo "key $( [ "$a" = ESC ] && echo Escape || echo "$a")" ;;
      click)
        case "$a" in left) n=1 ;; middle) n=2 ;; right) n=3 ;; *) echo "trace-programs: $events: button $a" >&2; exit 2 ;; esac
        echo "mousemove --window \$WID $b $c"
        echo "click $n" ;;
      *) echo "trace-programs: $events: '$verb' cannot be sent as X input" >&2; exit 2 ;;
    esac
  done
}

for src in "${programs[@]}"; do
  name=$(basename "$src" .c)
  dir=$(cd "$(dirname "$src")" && pwd)
  # shellcheck disable=SC2086  # FIXEDLIGHT_CFLAGS is words, as for fixedlight compare prog.c
  ${CC:-cc} -o "$work/$name" "$src" ${FIXEDLIGHT_CFLAGS:-} -lglut -lGLU -lGL -lm
  xdotool_script "$dir/$name.events" > "$work/$name.xdo"
  cat > "$work/$name.run" <<EOF
#!/bin/sh
cd "$dir"
apitrace trace -o "$work/$name.trace" "$work/$name" >"$work/$name.log" 2>&1 &
pid=\$!
WID=\$(xdotool search --sync --onlyvisible --name "." | head -n 1)  # the only named window on this display
sleep 1
xdotool mousemove --window \$WID 10 10
while read -r line; do
  eval "xdotool \$line"
  sleep 0.4
done < "$work/$name.xdo"
xdotool key Escape
# A program that does not quit on ESC gets SIGTERM after 3 s (apitrace writes out the trace on it).
for i in 1 2 3 4 5 6; do kill -0 \$pid 2>/dev/null || break; sleep 0.5; done
pkill -TERM -f "^$work/$name\$" 2>/dev/null || true
wait \$pid || true
EOF
  chmod +x "$work/$name.run"
  timeout 120 xvfb-run -a -s "-screen 0 640x480x24" "$work/$name.run"
  mv "$work/$name.trace" "$dir/$name.trace"
  echo "$dir/$name.trace: $(apitrace dump "$dir/$name.trace" | grep -c -E 'glXSwapBuffers|glFlush\(\)') swaps or flushes"
done
