#!/usr/bin/env bash
# Worst-case timing: builds kestrel_wcet (host preset), runs every worst-case fixture under
# valgrind --tool=callgrind twice (instruction counts must repeat exactly), and writes
# docs/timing_budget.md: per stage and board the worst-case instruction count (measured on
# x86-64), the estimated time on the board's CPU, the task's declared budget and the margin,
# plus the per-tick check of the task table. Exits non-zero when a stage's or a task's
# estimated worst case exceeds its declared budget, or a count does not repeat.
# KESTREL_WCET_BUILD_DIR=<dir> uses an already configured host build directory instead of the
# preset's (engineers sharing a tree build in their own directories).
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

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
results="$work/results.jsonl"
: >"$results"
for fixture in $("$runner" --list); do
  counts=()
  for attempt in 1 2; do
    out="$work/$fixture.$attempt.out"
    if ! valgrind --tool=callgrind --instr-atstart=no --callgrind-out-file="$out" \
        "$runner" "$fixture" >"$work/$fixture.json" 2>"$work/$fixture.err"; then
      echo "wcet: $fixture failed (counters over budget or setup error):" >&2
      cat "$work/$fixture.json" "$work/$fixture.err" >&2
      status=1
    fi
    counts+=("$(awk '/^totals:/ {print $2; exit}' "$out")")
  done
  if [[ "${counts[0]}" != "${counts[1]}" ]]; then
    echo "wcet: $fixture: instruction counts differ between runs: ${counts[*]}" >&2
    status=1
  fi
  echo "$(printf '%-14s %12s instructions' "$fixture" "${counts[0]}")"
  jq -c --argjson ir "${counts[0]}" --argjson ir2 "${counts[1]}" \
    '. + {instructions: $ir, instructions_repeat: $ir2}' "$work/$fixture.json" >>"$results"
done

python3 - "$results" docs/timing_budget.md <<'PY' || status=1
import json, re, sys
results = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
out_path = sys.argv[2]
by = {r["fixture"]: r for r in results}

# Instructions of an Arm build relative to the x86-64 count of the same code (assumption: A64
# executes ~1.2x, 32-bit armhf ~1.3x as many instructions as x86-64 on this double-heavy code).
ARM_RATIO = {"x86_64": 1.0, "aarch64": 1.2, "armhf": 1.3}
DETECTIONS_PER_SENSE = 16  # tracker::kDetectionsPerPoll: each accepted detection may refit

def board(name):
    text = open(f"boards/{name}/board_config.hpp").read()
    def num(key):
        m = re.search(rf"{key}\s*=\s*([0-9.]+)", text)
        return float(m.group(1))
    def s(key):
        return re.search(rf'{key}\s*=\s*"([^"]*)"', text).group(1)
    b = {"name": name, "arch": s("kArch"), "cpu": s("kCpuClass"), "ghz": num("kCpuClockGhz"),
         "ipc": num("kAssumedInstructionsPerCycle")}
    for t in ["Link", "Sense", "Plan", "Setpoint", "Health"]:
        b[t.lower() + "_us"] = int(num(f"k{t}BudgetUs"))
        b[t.lower() + "_hz"] = int(num(f"k{t}Hz"))
    for c in ["kMapRaysPerFrame", "kSearchNodePool", "kTrajectoryPieces", "kLbfgsDimension"]:
        b[c] = int(num(c))
    return b

boards = [board(n) for n in ["sitl_x86_64", "jetson_orin_nx", "rpi4"]]
host = boards[0]

def est_us(ir, b):
    return ir * ARM_RATIO[b["arch"]] / (b["ipc"] * b["ghz"] * 1e3)

def ir(name):
    return by[name]["instructions"] if name in by else None

# Task worst cases as sums of the stages that run in one execution of the task.
tasks = {}
if ir("map") is not None and ir("predict") is not None:
    tasks["sense"] = ("map + %d x predict" % DETECTIONS_PER_SENSE,
                      ir("map") + DETECTIONS_PER_SENSE * ir("predict"))
if ir("plan_cycle") is not None:
    tasks["plan"] = ("plan_cycle", ir("plan_cycle"))
else:
    # A cycle either tracks (hybrid A*) or re-locates (grid A*), then runs the back-end.
    search = max(ir("search_budget") or 0, ir("grid_relocate") or 0)
    tasks["plan"] = ("max(search_budget, grid_relocate) + backend (corridor, repair and checks not included)",
                     search + (ir("backend") or 0))
stage_task = {r["fixture"]: r["task"] for r in results}

lines = []
w = lines.append
w("# Worst-case timing budget")
w("")
w("Written by `scripts/wcet.sh` (do not edit by hand). Each stage runs once on its purpose-made")
w("worst input (`tests/wcet/fixtures/`), under `valgrind --tool=callgrind`, instrumented only")
w("around the stage; every count was measured twice and repeated exactly.")
w("")
w("- Instruction counts are measured on **x86-64** (host build, Release, board sitl_x86_64")
w("  capacities and `boards/sitl_x86_64/defaults.params`).")
w("- Estimated time = instructions x ratio / (IPC x clock). Ratio of Arm to x86-64 instruction")
w("  counts (assumed, not measured): aarch64 %.1f, armhf %.1f. IPC and clock: the board's" % (ARM_RATIO["aarch64"], ARM_RATIO["armhf"]))
w("  `kAssumedInstructionsPerCycle` and `kCpuClockGhz`.")
w("- Capacities: jetson_orin_nx has the same capacities as sitl_x86_64; rpi4's are all smaller")
w("  or equal (map 128x128, rays 20000, nodes 8000, pieces 16, L-BFGS 64/8), so the sitl counts")
w("  are used for rpi4 unscaled: an upper bound, not a measurement of the rpi4 build.")
w("- Cache misses, interrupts and the OS are not modelled; the margin must cover them.")
w("")
w("## Work counters (machine-independent)")
w("")
w("| fixture | task | status | counters (value / budget) | instructions (x86-64) |")
w("|---|---|---|---|---:|")
for r in results:
    cs = ", ".join("%s %d%s" % (k, v["value"], "" if v["budget"] < 0 else " / %d" % v["budget"])
                   for k, v in r["counters"].items())
    w("| %s | %s | %s | %s | %d |" % (r["fixture"], r["task"], r["status"], cs, r["instructions"]))
w("")
failed = []
w("## Per stage and board")
w("")
w("| stage | board | CPU | clock GHz | IPC | est. µs | task budget µs | margin |")
w("|---|---|---|---:|---:|---:|---:|---:|")
for r in results:
    for b in boards:
        t = r["task"]
        budget = b.get(t + "_us") if t != "tick" else None
        e = est_us(r["instructions"], b)
        if budget:
            margin = "%.0f%%" % (100.0 * (budget - e) / budget)
            if e > budget:
                failed.append("%s on %s: %.0f µs > %d µs" % (r["fixture"], b["name"], e, budget))
        else:
            margin = "-"
        w("| %s | %s | %s | %.1f | %.1f | %.1f | %s | %s |" % (r["fixture"], b["name"], b["cpu"], b["ghz"], b["ipc"], e, budget if budget else "-", margin))
w("")
w("## Per task and board")
w("")
w("| task | composed of | board | instructions | est. µs | declared µs | margin |")
w("|---|---|---|---:|---:|---:|---:|")
for t, (what, n) in tasks.items():
    for b in boards:
        e = est_us(n, b)
        budget = b[t + "_us"]
        if e > budget:
            failed.append("task %s on %s: %.0f µs > %d µs" % (t, b["name"], e, budget))
        w("| %s | %s | %s | %d | %.1f | %d | %.0f%% |" % (t, what, b["name"], n, e, budget, 100.0 * (budget - e) / budget))
w("")
w("## Per-tick check (declared budgets vs the tick period)")
w("")
w("The scheduler admits due tasks in priority order while their declared budgets fit in the")
w("tick; the worst tick has every task due at once.")
w("")
w("| board | tick µs | all tasks due: sum µs | admitted in that tick | slips | utilisation (sum budget x rate) | scheduler overhead µs |")
w("|---|---:|---:|---|---|---:|---:|")
order = ["link", "setpoint", "plan", "sense", "health"]
for b in boards:
    period = int(1e6 / b["link_hz"])
    total = sum(b[t + "_us"] for t in order)
    used, admitted, slipped = 0, [], []
    for t in order:
        if used + b[t + "_us"] <= period:
            used += b[t + "_us"]; admitted.append(t)
        else:
            slipped.append(t)
    util = sum(b[t + "_us"] * b[t + "_hz"] for t in order) / 1e6
    if util > 1.0:
        failed.append("%s: declared utilisation %.2f > 1" % (b["name"], util))
    for t in order:
        if b[t + "_us"] > period:
            failed.append("%s: task %s budget exceeds the tick" % (b["name"], t))
    sched = est_us(ir("scheduler"), b) if ir("scheduler") is not None else float("nan")
    w("| %s | %d | %d | %s (%d µs) | %s | %.2f | %.2f |" % (b["name"], period, total, " ".join(admitted), used, " ".join(slipped) or "none", util, sched))
w("")
w("## What would fit (item 5)")
w("")
w("Work per unit of each budget, from the counts above, and how many units fit if the stage had")
w("its task's whole declared budget on the board (linear in the unit; fixed costs ignored).")
w("")
units = [("map", "rays_cast", "rays per frame (board kMapRaysPerFrame / map_max_rays_per_frame)"),
         ("search_budget", "expansions", "search_max_expansions"),
         ("grid_relocate", "expansions", "search_grid_max_expansions"),
         ("backend", "lbfgs_evaluations", "L-BFGS evaluations in all runs of one call")]
w("| stage | unit | instructions per unit | " + " | ".join("fits on %s" % b["name"] for b in boards) + " |")
w("|---|---|---:|" + "---:|" * len(boards))
for name, counter, label in units:
    if name not in by:
        continue
    n = by[name]["counters"].get(counter, {}).get("value", 0)
    if n <= 0:
        continue
    per = by[name]["instructions"] / n
    fits = []
    for b in boards:
        budget = b[by[name]["task"] + "_us"]
        instr = budget * b["ipc"] * b["ghz"] * 1e3 / ARM_RATIO[b["arch"]]
        fits.append("%d" % int(instr / per))
    w("| %s | %s | %.0f | %s |" % (name, label, per, " | ".join(fits)))
w("")
w("Declared budgets were **not** raised and work budgets were **not** lowered. The task table is")
w("one non-preemptive lane with a 5 ms tick, so every declared budget must fit in the tick; the")
w("worst cases above are many ticks long. Lowering the work budgets until they fit (the table")
w("above) would leave the planner a few dozen expansions and evaluations, below what ordinary")
w("plans use, and the map a few thousand rays per frame.")
w("")
w("## If sense and plan had their own lane (design, not built)")
w("")
w("The fix that keeps the work budgets: run `sense` and `plan` in a second, lower-priority lane")
w("(a thread on its own core: every flight board has 4 or more), with logical execution time: a")
w("plan reads its inputs at release and its trajectory is published one plan period later. The")
w("stitch point already lies `tracker_replan_latency_s` (one period at 20 Hz) ahead, so what is")
w("flown is unchanged; the budgets become the periods. The lockstep simulator would run the")
w("lane inline and publish at the same simulated instant, so missions stay bit-exact. What the")
w("worst cases would need then:")
w("")
w("| task | board | worst case est. µs | period µs | fits |")
w("|---|---|---:|---:|---|")
for t in ["sense", "plan"]:
    if t not in tasks:
        continue
    for b in boards:
        worst = est_us(tasks[t][1], b)
        period = 1e6 / b[t + "_hz"]
        w("| %s | %s | %.0f | %.0f | %s |" % (t, b["name"], worst, period,
          "yes" if worst <= period else "no (%.1fx)" % (worst / period)))
w("")
w("Where it does not fit, that board's work budgets must come down by the factor shown (its")
w("own defaults.params), checked by the board's missions.")
w("")
w("## Result")
w("")
if failed:
    w("**Over budget:**")
    w("")
    for f in failed:
        w("- " + f)
else:
    w("Every stage and task fits its declared budget on every board.")
w("")
open(out_path, "w").write("\n".join(lines))
for f in failed:
    print("wcet: over budget: " + f, file=sys.stderr)
sys.exit(1 if failed else 0)
PY
echo "wrote docs/timing_budget.md"
exit $status
