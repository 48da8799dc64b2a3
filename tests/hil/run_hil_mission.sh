#!/usr/bin/env bash
# One lockstep HIL mission: kestrel_hil_host and kestrel_flight --no-rt over a pty and the HIL
# socket, then the host's JSON summary is checked. Used by ctest (label `hil`) and scripts/hil.sh.
#
#   run_hil_mission.sh HOST_BIN FLIGHT_BIN [RUNNER ...]
#     RUNNER: a command prefix for the flight binary, e.g. qemu-aarch64 -L /usr/aarch64-linux-gnu
#   environment: HIL_DURATION (mission seconds after take-off, default 4),
#     HIL_MIN_TRACKING (tracking-rate floor, default 0.6), HIL_WORK_DIR (kept if set),
#     HIL_SCENARIO (scenario file; default: the built-in default scenario),
#     HIL_REPLAY (a kestrel_replay binary: the flight side's log, flight.klog, must replay
#     identically; docs/flight_log.md)
# Exit 0 when the mission completed with tracking >= the floor, no collision, no CRC errors on
# either side and offboard entered through the handshake; 1 otherwise.
set -euo pipefail
host_bin="$1"
flight_bin="$2"
shift 2
runner=("$@")
duration="${HIL_DURATION:-4}"
floor="${HIL_MIN_TRACKING:-0.6}"
if [[ -n "${HIL_WORK_DIR:-}" ]]; then
  work="$HIL_WORK_DIR"
  mkdir -p "$work"
else
  work="$(mktemp -d /tmp/kestrel-hil.XXXXXX)"
  trap 'rm -rf "$work"' EXIT
fi
scenario_args=()
[[ -n "${HIL_SCENARIO:-}" ]] && scenario_args=(--scenario "$HIL_SCENARIO")

"$host_bin" --hil-socket "$work/hil.sock" --link "$work/autopilot" --duration "$duration" \
  --summary "$work/summary.json" --flight-params "$work/flight.params" --quiet \
  --connect-timeout 120 ${scenario_args[@]+"${scenario_args[@]}"} >"$work/host.log" 2>&1 &
host_pid=$!
for _ in $(seq 100); do
  [[ -e "$work/autopilot" && -e "$work/flight.params" ]] && break
  sleep 0.1
done
flight_rc=0
${runner[@]+"${runner[@]}"} "$flight_bin" --uart "$work/autopilot" --hil-socket "$work/hil.sock" \
  --params "$work/flight.params" --no-rt --start --log "$work/flight.klog" \
  >"$work/flight.log" 2>&1 || flight_rc=$?
host_rc=0
wait "$host_pid" || host_rc=$?
cat "$work/host.log"
if [[ $flight_rc -ne 0 || ! -s "$work/summary.json" ]]; then
  echo "kestrel_flight exited with $flight_rc; its last lines:"
  tail -n 20 "$work/flight.log"
fi
[[ -s "$work/summary.json" ]] || { echo "FAIL: no summary (host exit $host_rc)"; exit 1; }

failures=$(jq -r --argjson floor "$floor" '
  [ (if .completed then empty else "mission not completed: \(.error)" end),
    (if .tracking_rate >= $floor then empty else "tracking rate \(.tracking_rate) < \($floor)" end),
    (if .collisions == 0 then empty else "\(.collisions) collisions" end),
    (if .link.crc_errors == 0 then empty else "host MAVLink CRC errors: \(.link.crc_errors)" end),
    (if .flight_link == null then "no link figures from the flight side"
     elif .flight_link.crc_errors == 0 then empty
     else "flight MAVLink CRC errors: \(.flight_link.crc_errors)" end),
    (if .socket.crc_errors == 0 then empty else "socket CRC errors: \(.socket.crc_errors)" end),
    (if .offboard.via_handshake then empty else "offboard not entered via the handshake" end)
  ] | .[]' "$work/summary.json")
if [[ $flight_rc -ne 0 ]]; then failures+=$'\n'"kestrel_flight exit code $flight_rc"; fi
if [[ -n "${HIL_REPLAY:-}" ]] && ! "$HIL_REPLAY" "$work/flight.klog" --quiet >"$work/replay.log" 2>&1; then
  failures+=$'\n'"the flight log does not replay identically: $(tail -n 1 "$work/replay.log")"
fi
if [[ -n "${failures//[$'\n ']/}" ]]; then
  echo "FAIL:"
  echo "$failures" | sed '/^$/d; s/^/  /'
  exit 1
fi
echo "PASS: tracking $(jq .tracking_rate "$work/summary.json") >= $floor, no collision," \
  "no CRC errors, offboard via the handshake"
