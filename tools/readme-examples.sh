#!/usr/bin/env bash
# Runs the README's "Three ways in" examples exactly as written (CTest: "readme: the three ways in"):
# the lines of the shell block that follows the marker `<!-- examples: tools/readme-examples.sh -->`,
# from the project root, with the build folder's programs (build/bin/ in the README) taken from
# BUILD_DIR and the example folder /tmp/fl-example/ replaced by a private temporary folder. Every
# command must exit 0; the first that does not fails the script with its output.
#
#   tools/readme-examples.sh [BUILD_DIR]      (default: build)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The block: from the marker's next ```sh fence to its closing fence.
mapfile -t lines < <(awk '
  /<!-- examples: tools\/readme-examples.sh -->/ { armed = 1; next }
  armed && /^```sh$/ { inside = 1; armed = 0; next }
  inside && /^```$/ { exit }
  inside { print }
' "$root/README.md")
[ ${#lines[@]} -gt 0 ] || { echo "readme-examples: no example block after the marker in README.md" >&2; exit 2; }

cd "$root"
ran=0
for line in "${lines[@]}"; do
  command=${line%%#*}                       # comments are for the reader
  [ -n "${command// /}" ] || continue
  command=${command//\/tmp\/fl-example/$work}
  command=${command//build\/bin\//$build\/bin\/}
  echo "+ $line"
  if ! output=$(bash -c "$command" 2>&1); then
    echo "$output"
    echo "readme-examples: failed: $line" >&2
    exit 1
  fi
  echo "$output" | tail -n 3
  ran=$((ran + 1))
done
echo "readme-examples: $ran commands ran"
[ "$ran" -ge 5 ] || { echo "readme-examples: expected at least 5 commands" >&2; exit 1; }
