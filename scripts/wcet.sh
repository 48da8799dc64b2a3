#!/usr/bin/env bash
# Worst-case timing: builds kestrel_wcet (host preset), runs every worst-case fixture under
# valgrind --tool=callgrind twice per board (with that board's defaults.params, so its work
# budgets; instruction counts must repeat exactly), and writes docs/timing_budget.md: per stage
# and board the worst-case instruction count (measured on x86-64), the estimated time on the
# board's CPU, the task's declared budget and the margin, plus the check of both scheduler
# lanes. Exits non-zero when a stage's or a task's estimated worst case exceeds its declared
# budget, a lane's budgets do not fit it, or a count does not repeat.
# KESTREL_WCET_BUILD_DIR=<dir> uses an already configured host build directory instead of the
# preset's (engineers sharing a tree build in their own directories); KESTREL_WCET_OUT=<file>
# writes the report there instead of docs/timing_budget.md (scripts/test.sh checks only).
set -euo pipefail
cd "$(dirname "$0")/.."

if [[ -n "${KESTREL_WCET_BUILD_DIR:-}" ]]; then
  build_dir=$KESTREL_WCET_BUILD_DIR
  cmake --build "$build_dir" --target kestrel_wcet >/dev/null
else
  build_dir=build/host
  cmake --preset host >/dev/null
  cmake --build --preset host --target kestrel_wcet >/dev/null
fi
runner="$build_dir/bin/kestrel_wcet"
[[ -x $runner ]] || { echo "wcet: $runner not built" >&2; exit 1; }
command -v valgrind >/dev/null || { echo "wcet: valgrind not installed" >&2; exit 1; }

boards=(sitl_x86_64 jetson_orin_nx rpi4)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
results="$work/results.jsonl"
: >"$results"
for board in "${boards[@]}"; do
  params="boards/$board/defaults.params"
  for fixture in $("$runner" --list); do
    counts=()
    for attempt in 1 2; do
      out="$work/$board.$fixture.$attempt.out"
      if ! valgrind --tool=callgrind --instr-atstart=no --callgrind-out-file="$out" \
          "$runner" --params "$params" "$fixture" >"$work/$fixture.json" 2>"$work/$fixture.err"; then
        echo "wcet: $fixture ($board params) failed (counters over budget or setup error):" >&2
        cat "$work/$fixture.json" "$work/$fixture.err" >&2
        status=1
      fi
      counts+=("$(awk '/^totals:/ {print $2; exit}' "$out")")
    done
    if [[ "${counts[0]}" != "${counts[1]}" ]]; then
      echo "wcet: $fixture ($board): instruction counts differ between runs: ${counts[*]}" >&2
      status=1
    fi
    printf '%-15s %-14s %12s instructions\n' "$board" "$fixture" "${counts[0]}"
    jq -c --arg board "$board" --argjson ir "${counts[0]}" --argjson ir2 "${counts[1]}" \
      '. + {params_board: $board, instructions: $ir, instructions_repeat: $ir2}' \
      "$work/$fixture.json" >>"$results"
  done
done

out_file=${KESTREL_WCET_OUT:-docs/timing_budget.md}
python3 scripts/wcet_report.py "$results" "$out_file" || status=1
echo "wrote $out_file"
exit $status
