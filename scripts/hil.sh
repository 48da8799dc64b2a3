#!/usr/bin/env bash
# Hardware-in-the-loop on this machine (docs/hil.md): a short lockstep mission of kestrel_flight
# against kestrel_hil_host (the simulated PX4 on a pseudo-terminal), first with the host build,
# then with the aarch64 build under qemu-aarch64 when that build exists. Prints the tracking
# rate, collisions and link statistics of each.
#   scripts/hil.sh [SECONDS]      (mission time after take-off, default 10)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-10}"
host_bin=build/host/bin/kestrel_hil_host
if [[ ! -x build/host/bin/kestrel_flight || ! -x "$host_bin" ]]; then
  [[ -f build/host/CMakeCache.txt ]] || cmake --preset host >/dev/null
  cmake --build --preset host -j "$(nproc)" --target kestrel_flight kestrel_hil_host
fi
if [[ -f build/aarch64/CMakeCache.txt && ! -x build/aarch64/bin/kestrel_flight ]]; then
  cmake --build --preset aarch64 -j "$(nproc)" --target kestrel_flight || true
fi

status=0
run() {
  local name="$1"
  shift
  echo "== HIL, $name: ${seconds} s mission in lockstep"
  local start=$SECONDS
  if HIL_DURATION="$seconds" HIL_MIN_TRACKING="${HIL_MIN_TRACKING:-0.5}" \
    tests/hil/run_hil_mission.sh "$host_bin" "$@"; then
    echo "   ($name: $((SECONDS - start)) s wall)"
  else
    echo "   ($name: FAILED after $((SECONDS - start)) s wall)"
    status=1
  fi
  echo
}

run "host kestrel_flight" build/host/bin/kestrel_flight
if [[ -x build/aarch64/bin/kestrel_flight ]]; then
  if command -v qemu-aarch64 >/dev/null; then
    run "aarch64 kestrel_flight under qemu" build/aarch64/bin/kestrel_flight \
      qemu-aarch64 -L /usr/aarch64-linux-gnu
  else
    echo "== aarch64: qemu-aarch64 not installed (scripts/setup.sh installs it); skipped"
  fi
else
  echo "== aarch64: build/aarch64/bin/kestrel_flight not built (cmake --preset aarch64); skipped"
fi
exit $status
