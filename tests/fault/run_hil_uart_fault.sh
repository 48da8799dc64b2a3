#!/usr/bin/env bash
# HIL with uart_corruption (docs/faults.md): runs tests/hil/run_hil_mission.sh on a scenario
# that corrupts and loses pty bytes both ways, ignores its verdict (it demands zero CRC errors)
# and checks instead that the faults acted, both sides counted CRC errors, and the link
# recovered: the mission completed, offboard was entered once and never dropped, no collision.
#   run_hil_uart_fault.sh HOST_BIN FLIGHT_BIN SCENARIO
set -euo pipefail
host_bin="$1"
flight_bin="$2"
scenario="$3"
work="$(mktemp -d /tmp/kestrel-hil-fault.XXXXXX)"
trap 'rm -rf "$work"' EXIT
HIL_WORK_DIR="$work" HIL_SCENARIO="$scenario" HIL_DURATION="${HIL_DURATION:-6}" \
  "$(dirname "$0")/../hil/run_hil_mission.sh" "$host_bin" "$flight_bin" || true
echo "(the verdict above is run_hil_mission.sh's, which demands zero CRC errors; ignored here)"
[[ -s "$work/summary.json" ]] || { echo "FAIL: no summary"; exit 1; }
failures=$(jq -r '
  [ (if .completed then empty else "mission not completed: \(.error)" end),
    (if .collisions == 0 then empty else "\(.collisions) collisions" end),
    (if (.faults.uart_bytes_corrupted_tx + .faults.uart_bytes_lost_tx) > 0 then empty
     else "no byte corrupted or lost towards the flight side" end),
    (if (.faults.uart_bytes_corrupted_rx + .faults.uart_bytes_lost_rx) > 0 then empty
     else "no byte corrupted or lost towards the host" end),
    (if .flight_link == null then "no link figures from the flight side"
     elif .flight_link.crc_errors > 0 then empty else "the flight side counted no CRC error" end),
    (if .link.crc_errors + .link.sequence_lost > 0 then empty
     else "the host counted no CRC error or lost frame" end),
    (if .offboard.entries == 1 and .offboard.dropouts == 0 then empty
     else "offboard entries \(.offboard.entries), drop-outs \(.offboard.dropouts)" end)
  ] | .[]' "$work/summary.json")
if [[ -n "${failures//[$'\n ']/}" ]]; then
  echo "FAIL:"
  echo "$failures" | sed '/^$/d; s/^/  /'
  exit 1
fi
echo "PASS: uart faults $(jq -c .faults "$work/summary.json"), CRC errors host" \
  "$(jq .link.crc_errors "$work/summary.json") flight $(jq .flight_link.crc_errors "$work/summary.json")," \
  "mission completed, offboard kept"
