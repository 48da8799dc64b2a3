#!/usr/bin/env bash
# kestrel_sim --log and kestrel_replay end to end, with the replay tool's exit codes:
# 0 for an intact identical log, 1 for a damaged one (its intact part replayed), 2 for a file
# that is not a flight log.
#   replay_cli.sh SIM_BIN REPLAY_BIN SCENARIO
set -euo pipefail
sim_bin="$1"
replay_bin="$2"
scenario="$3"
work="$(mktemp -d /tmp/kestrel-replay-cli.XXXXXX)"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$sim_bin" --scenario "$scenario" --duration 0.5 --quiet --report "$work/sim" \
  --log "$work/m.klog" >/dev/null
rc=0
"$replay_bin" "$work/m.klog" --csv "$work/csv" --report "$work/report" >"$work/out.txt" || rc=$?
cat "$work/out.txt"
[[ $rc -eq 0 ]] || fail "intact log: exit $rc"
grep -q identical "$work/out.txt" || fail "no 'identical' in the summary"
for f in csv/cycles.csv csv/setpoints.csv csv/commands.csv csv/truth.csv report/report.json \
  report/report.html; do
  [[ -s "$work/$f" ]] || fail "missing $f"
done
# Truth: one row per recorded 10 Hz sample after the header, the vehicle's distance to the person.
truth_rows=$(($(wc -l <"$work/csv/truth.csv") - 1))
[[ $truth_rows -ge 4 ]] || fail "truth.csv: $truth_rows samples for a 0.5 s mission"
awk -F, 'NR > 1 && ($9 < 0 || $9 > 20) { bad = 1 } END { exit bad }' "$work/csv/truth.csv" ||
  fail "truth.csv: a distance out of range"
# The loss analysis reads it: one mission, its flown time from the samples.
"$(dirname "$0")/../../scripts/mission_losses.py" "$work/csv" >"$work/losses.txt"
grep -q "^1 missions, " "$work/losses.txt" || fail "mission_losses.py: $(cat "$work/losses.txt")"
[[ "$(jq .replay.identical "$work/report/report.json")" == "true" ]] || fail "report.json: not identical"

size=$(stat -c %s "$work/m.klog")
head -c $((size / 2)) "$work/m.klog" >"$work/cut.klog"
rc=0
"$replay_bin" "$work/cut.klog" >"$work/cut.txt" || rc=$?
cat "$work/cut.txt"
[[ $rc -eq 1 ]] || fail "truncated log: exit $rc, expected 1"
grep -q "log damaged: offset" "$work/cut.txt" || fail "truncated log: no offset in the message"
grep -q identical "$work/cut.txt" || fail "truncated log: the intact part did not replay identically"

head -c 100 /dev/zero >"$work/zero.klog"
rc=0
"$replay_bin" "$work/zero.klog" 2>"$work/zero.txt" || rc=$?
[[ $rc -eq 2 ]] || fail "not a log: exit $rc, expected 2"
echo "PASS"
