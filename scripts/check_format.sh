#!/usr/bin/env bash
# Fails when any C++ source differs from what clang-format 14 makes of it (.clang-format).
set -euo pipefail
cd "$(dirname "$0")/.."
format=$(command -v clang-format-14 || command -v clang-format)
mapfile -t files < <(git ls-files --cached --others --exclude-standard -- '*.cpp' '*.hpp' '*.h')
bad=0
for f in "${files[@]}"; do
  [[ -f "$f" ]] || continue
  if ! diff -q <("$format" --style=file "$f") "$f" >/dev/null; then
    echo "format: $f differs from clang-format (run: $format -i $f)"
    bad=1
  fi
done
[[ $bad -eq 0 ]] && echo "format: ${#files[@]} files clean"
exit $bad
