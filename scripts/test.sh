#!/usr/bin/env bash
# Sets up (if needed), builds and runs the tests: every test in the host build, all but *Slow* in
# the sanitizer build, and the tests of what flies in the aarch64 and armhf builds under qemu;
# then the fuzz smoke runs and the worst-case timing check (scripts/wcet.sh).
# Prints each ctest summary and how long every stage took; exits non-zero on any failure.
set -uo pipefail
cd "$(dirname "$0")/.."

export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/kestrel-ccache}"
export CCACHE_MAXSIZE="${CCACHE_MAXSIZE:-5G}"
jobs=$(nproc)
failures=()
summary=()

stage() {  # stage NAME COMMAND...
  local name=$1
  shift
  local start=$SECONDS
  echo "=== $name"
  if "$@"; then
    summary+=("$(printf '%-28s ok      %4ds' "$name" $((SECONDS - start)))")
  else
    summary+=("$(printf '%-28s FAILED  %4ds' "$name" $((SECONDS - start)))")
    failures+=("$name")
  fi
}

build() { cmake --preset "$1" >/dev/null && cmake --build --preset "$1" -j "$jobs"; }
run_ctest() { ctest --preset "$1" -j "$jobs" 2>&1 | tail -n 40; return "${PIPESTATUS[0]}"; }

stage setup scripts/setup.sh || true
[[ ${#failures[@]} -eq 0 ]] || { printf '%s\n' "${summary[@]}"; exit 1; }

stage format scripts/check_format.sh
stage core-header-policy scripts/check_core_headers.sh
for preset in host host-debug aarch64 armhf; do
  stage "build $preset" build "$preset"
  if [[ " ${failures[*]} " != *" build $preset "* ]]; then
    stage "test $preset" run_ctest "$preset"
  fi
done
stage "fuzz smoke" scripts/fuzz.sh --smoke
# The worst-case check (every stage within its task budget, every lane within its tick or
# deadline) on the host build just made; the report goes to a scratch file, not docs/.
wcet_check() {
  local out
  out=$(mktemp)
  KESTREL_WCET_OUT="$out" scripts/wcet.sh | tail -n 3
  local rc=${PIPESTATUS[0]}
  rm -f "$out"
  return "$rc"
}
stage "worst-case timing" wcet_check
arm_binaries() {
  local listing
  listing=$(file build/aarch64/bin/*) || return 1
  echo "$listing"
  ! grep -v "ARM aarch64" <<<"$listing" | grep -q .
}
stage "aarch64 binaries are Arm" arm_binaries

echo
echo "=== summary"
printf '%s\n' "${summary[@]}"
if [[ ${#failures[@]} -gt 0 ]]; then
  echo "FAILED: ${failures[*]}"
  exit 1
fi
echo "all stages passed"
