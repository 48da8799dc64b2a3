#!/usr/bin/env bash
# core/ and hal/ are portable flight code: they may include their own headers, Eigen, libccd and a
# fixed list of standard headers that need no OS. Anything else (OS, threads, I/O, heap containers)
# fails this check, which ctest runs as base.core_header_policy.
set -euo pipefail
root="${1:-$(cd "$(dirname "$0")/.." && pwd)}"
allowed='^(algorithm|array|atomic|cassert|cfloat|charconv|climits|cmath|cstddef|cstdint|cstring|initializer_list|iterator|limits|new|numeric|type_traits|utility|Eigen/.*|ccd/.*)$'
status=0
while IFS= read -r -d '' file; do
  while IFS= read -r line; do
    header=$(sed -E 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*<([^>]+)>.*/\1/' <<<"$line")
    if ! [[ "$header" =~ $allowed ]]; then
      echo "core header policy: ${file#"$root"/} includes <$header>" >&2
      status=1
    fi
  done < <(grep -E '^[[:space:]]*#[[:space:]]*include[[:space:]]*<' "$file" || true)
  # Quoted includes stay inside core/, hal/ (interfaces) or the board directory.
  while IFS= read -r header; do
    if [[ "$header" == *..* || "$header" == platform_linux/* ]]; then
      echo "core header policy: ${file#"$root"/} includes \"$header\" (platform code or outside the tree)" >&2
      status=1
    fi
  done < <(grep -E '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' "$file" | sed -E 's/.*"([^"]+)".*/\1/' || true)
  if grep -nE '\b(throw|try|catch|dynamic_cast|typeid)\b' "$file" | grep -vE '^\S+:\s*//' >/dev/null; then
    echo "core header policy: ${file#"$root"/} uses exceptions or RTTI" >&2
    status=1
  fi
done < <(find "$root/core" "$root/hal" -type f \( -name '*.hpp' -o -name '*.cpp' -o -name '*.h' \) -print0)
if [[ $status -eq 0 ]]; then
  echo "core header policy: ok ($(find "$root/core" "$root/hal" -type f \( -name '*.hpp' -o -name '*.cpp' \) | wc -l) files)"
fi
exit $status
