#!/usr/bin/env python3
"""Writes docs/timing_budget.md from the fixture results of scripts/wcet.sh.

Input: one JSON line per (board params, fixture) with the fixture's work counters and its
callgrind instruction count. Exit status 1 when a stage, a task or a lane is over its budget.
"""
import json
import re
import sys

# Instructions of an Arm build relative to the x86-64 count of the same code (assumption: A64
# executes ~1.2x, 32-bit armhf ~1.3x as many instructions as x86-64 on this double-heavy code).
ARM_RATIO = {"x86_64": 1.0, "aarch64": 1.2, "armhf": 1.3}
DETECTIONS_PER_SENSE = 16  # tracker::kDetectionsPerPoll: each accepted detection may refit
BOARDS = ["sitl_x86_64", "jetson_orin_nx", "rpi4"]
CONTROL = ["link", "setpoint", "health"]
PLANNING = ["sense", "plan"]


def board(name):
    text = open(f"boards/{name}/board_config.hpp").read()

    def num(key):
        return float(re.search(rf"{key}\s*=\s*([0-9.]+)", text).group(1))

    def s(key):
        return re.search(rf'{key}\s*=\s*"([^"]*)"', text).group(1)

    b = {"name": name, "arch": s("kArch"), "cpu": s("kCpuClass"), "ghz": num("kCpuClockGhz"),
         "ipc": num("kAssumedInstructionsPerCycle")}
    for t in ["Link", "Sense", "Plan", "Setpoint", "Health"]:
        b[t.lower() + "_us"] = int(num(f"k{t}BudgetUs"))
        b[t.lower() + "_hz"] = int(num(f"k{t}Hz"))
    params = {}
    for line in open(f"boards/{name}/defaults.params"):
        parts = line.split("#")[0].split()
        if len(parts) == 2:
            params[parts[0]] = parts[1]
    b["params"] = params
    return b


def est_us(ir, b):
    return ir * ARM_RATIO[b["arch"]] / (b["ipc"] * b["ghz"] * 1e3)


def main(results_path, out_path):
    rows = [json.loads(l) for l in open(results_path) if l.strip()]
    boards = [board(n) for n in BOARDS]
    by = {(r["params_board"], r["fixture"]): r for r in rows}
    fixtures = []
    for r in rows:
        if r["fixture"] not in fixtures:
            fixtures.append(r["fixture"])

    def ir(b, name):
        r = by.get((b["name"], name))
        return r["instructions"] if r else None

    def tasks(b):
        out = {}
        if ir(b, "map") is not None and ir(b, "predict") is not None:
            out["sense"] = ("map + %d x predict" % DETECTIONS_PER_SENSE,
                            ir(b, "map") + DETECTIONS_PER_SENSE * ir(b, "predict"))
        # A cycle tracks, tracks guided along a grid path (stuck) or re-locates: one of the
        # three. Its plans share one work budget (PlanningPipeline::begin_cycle): the
        # stand-off and the retreat plan one hybrid A* budget and one back-end budget, the
        # grid search (the re-location's with the repair's bridges, or the guided plan's) one
        # grid budget. Up to two corridors (the retreat plan; a failed join). One safe-stop
        # check, of the plan that is committed. Up to two brakes (a failed plan's, then the
        # safety net's). The near-unknown layer is rebuilt once, when the cycle starts (the
        # other fixtures build theirs in setup).
        search = max(ir(b, "search_budget") or 0, ir(b, "grid_relocate") or 0,
                     ir(b, "grid_guided") or 0)
        out["plan"] = ("unknown_layer + max(search_budget, grid_relocate, grid_guided)"
                       " + 2 x corridor + backend + safe_stop + 2 x emergency_brake",
                       (ir(b, "unknown_layer") or 0) + search + 2 * (ir(b, "corridor") or 0) +
                       (ir(b, "backend") or 0) + (ir(b, "safe_stop") or 0) +
                       2 * (ir(b, "emergency_brake") or 0))
        return out

    failed = []
    lines = []
    w = lines.append
    w("# Worst-case timing budget")
    w("")
    w("Written by `scripts/wcet.sh` (do not edit by hand). Each stage runs once on its purpose-made")
    w("worst input (`tests/wcet/fixtures/`), under `valgrind --tool=callgrind`, instrumented only")
    w("around the stage; every count was measured twice and repeated exactly.")
    w("")
    w("- Instruction counts are measured on **x86-64** (host build, Release, board sitl_x86_64")
    w("  capacities), once per board with **that board's `defaults.params`** (its work budgets:")
    w("  pixel skip, expansions, evaluations).")
    w("- Estimated time = instructions x ratio / (IPC x clock). Ratio of Arm to x86-64 instruction")
    w("  counts (assumed, not measured): aarch64 %.1f, armhf %.1f. IPC and clock: the board's"
      % (ARM_RATIO["aarch64"], ARM_RATIO["armhf"]))
    w("  `kAssumedInstructionsPerCycle` and `kCpuClockGhz`.")
    w("- Capacities: jetson_orin_nx has the same capacities as sitl_x86_64; rpi4's are all smaller")
    w("  or equal (map 128x128, rays 20000, nodes 8000, pieces 16, L-BFGS 64/8), so the counts at")
    w("  sitl capacities are used for rpi4 unscaled: an upper bound, not a measurement of the rpi4")
    w("  build.")
    w("- The plan task is composed of its stages' worst cases: a cycle tracks, tracks guided along")
    w("  a grid path (stuck far from the target) or re-locates, and every plan it tries shares one")
    w("  hybrid A*, one grid A* and one back-end budget, so the worst cycle is one rebuild of the")
    w("  near-unknown layer (at the cycle's start; every unknown column within the near radius")
    w("  at the top speed), one search, guided")
    w("  grid search or re-location, two corridors, one back-end call at its budget and the")
    w("  safe-stop check of the plan it commits (brakes from its end and from every earlier")
    w("  point tried, all failing) and two brakes of the vehicle (a failed plan's, then the")
    w("  safety net's; each the straight brake, the brake after the committed trajectory's")
    w("  end and the brake along it, all failing). The safety checks of a cycle (the committed")
    w("  trajectory and a brake after it against the map, at most")
    w("  `tracker_safety_max_samples` samples) and the state machine are not in a fixture (see")
    w("  the margin).")
    w("- Cache misses, interrupts and the OS are not modelled; the margin must cover them.")
    w("")
    w("## Work counters (machine-independent)")
    w("")
    w("| board params | fixture | task | status | counters (value / budget) | instructions (x86-64) |")
    w("|---|---|---|---|---|---:|")
    for r in rows:
        cs = ", ".join("%s %d%s" % (k, v["value"], "" if v["budget"] < 0 else " / %d" % v["budget"])
                       for k, v in r["counters"].items())
        w("| %s | %s | %s | %s | %s | %d |" % (r["params_board"], r["fixture"], r["task"],
                                              r["status"], cs, r["instructions"]))
    w("")
    w("## Per stage and board")
    w("")
    w("| stage | board | CPU | clock GHz | IPC | instructions | est. µs | task budget µs | margin |")
    w("|---|---|---|---:|---:|---:|---:|---:|---:|")
    for name in fixtures:
        for b in boards:
            r = by.get((b["name"], name))
            if r is None:
                continue
            t = r["task"]
            budget = b.get(t + "_us") if t != "tick" else None
            e = est_us(r["instructions"], b)
            if budget:
                margin = "%.0f%%" % (100.0 * (budget - e) / budget)
                if e > budget:
                    failed.append("%s on %s: %.0f µs > %d µs" % (name, b["name"], e, budget))
            else:
                margin = "-"
            w("| %s | %s | %s | %.1f | %.1f | %d | %.1f | %s | %s |"
              % (name, b["name"], b["cpu"], b["ghz"], b["ipc"], r["instructions"], e,
                 budget if budget else "-", margin))
    w("")
    w("## Per task and board")
    w("")
    w("| task | composed of | board | instructions | est. µs | declared µs | margin |")
    w("|---|---|---|---:|---:|---:|---:|")
    for t in PLANNING:
        for b in boards:
            what, n = tasks(b)[t]
            e = est_us(n, b)
            budget = b[t + "_us"]
            if e > budget:
                failed.append("task %s on %s: %.0f µs > %d µs" % (t, b["name"], e, budget))
            w("| %s | %s | %s | %d | %.1f | %d | %.0f%% |"
              % (t, what, b["name"], n, e, budget, 100.0 * (budget - e) / budget))
    w("")
    w("## Lanes")
    w("")
    w("The scheduler has two lanes (`core/sched/scheduler.hpp`). The **control lane** (link,")
    w("setpoint, health) admits its due tasks while their declared budgets fit in the tick. The")
    w("**planning lane** (sense, plan) runs in its own thread on the flight computer. A plan is")
    w("published to the control lane when it ends and stitches onto the committed trajectory")
    w("`tracker_replan_latency_s` after its release: that is its deadline. It must not lie beyond")
    w("the next plan's release (the shortest gap between two releases: the plan period rounded")
    w("down to whole ticks), and sense + plan must fit before it (both checked at start-up). The")
    w("lane is non-preemptive, so a plan may wait for one sense run first: its worst response is")
    w("sense + plan.")
    w("")
    w("| board | tick µs | control lane: link + setpoint + health µs | scheduler overhead µs | shortest gap between plans µs | deadline (replan latency) µs | sense + plan declared µs | worst response est. µs | margin | planning utilisation (est. x rate) |")
    w("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for b in boards:
        tick = int(1e6 / b["link_hz"])
        control = sum(b[t + "_us"] for t in CONTROL)
        if control > tick:
            failed.append("%s: control lane budgets %d µs exceed the %d µs tick"
                          % (b["name"], control, tick))
        gap = int(1e6 / b["plan_hz"]) // tick * tick
        deadline = round(float(b["params"]["tracker_replan_latency_s"]) * 1e6)
        declared = b["sense_us"] + b["plan_us"]
        if deadline > gap:
            failed.append("%s: replan latency %d µs beyond the next plan's release (%d µs)"
                          % (b["name"], deadline, gap))
        if declared > deadline:
            failed.append("%s: sense + plan budgets %d µs exceed the deadline %d µs"
                          % (b["name"], declared, deadline))
        ts = tasks(b)
        response = est_us(ts["sense"][1], b) + est_us(ts["plan"][1], b)
        if response > deadline:
            failed.append("%s: planning lane worst response %.0f µs > %d µs"
                          % (b["name"], response, deadline))
        util = (est_us(ts["sense"][1], b) * b["sense_hz"] + est_us(ts["plan"][1], b) * b["plan_hz"]) / 1e6
        sched = est_us(ir(b, "scheduler"), b) if ir(b, "scheduler") is not None else float("nan")
        w("| %s | %d | %d | %.2f | %d | %d | %d | %.0f | %.0f%% | %.2f |"
          % (b["name"], tick, control, sched, gap, deadline, declared, response,
             100.0 * (deadline - response) / deadline, util))
    w("")
    w("Utilisation above 1 means that if every frame and every plan were at its worst at once,")
    w("sense would skip frames (counted as skipped periods; the map integrates the newest frame);")
    w("the map's worst frame turns thousands of voxels occupied, which the next frame of the same")
    w("scene does not repeat. The plan's deadline is the check above.")
    w("")
    w("## Work budgets per board")
    w("")
    keys = ["map_pixel_skip", "search_max_expansions", "search_grid_max_expansions",
            "tracker_guide_max_expansions",
            "backend_max_evaluations", "backend_max_call_evaluations", "tracker_replan_latency_s"]
    w("| parameter | " + " | ".join(b["name"] for b in boards) + " |")
    w("|---|" + "---|" * len(boards))
    for k in keys:
        w("| `%s` | %s |" % (k, " | ".join(b["params"].get(k, "-") for b in boards)))
    w("| sense / plan rate Hz | %s |" % " | ".join("%d / %d" % (b["sense_hz"], b["plan_hz"]) for b in boards))
    w("")
    w("## What would fit")
    w("")
    w("Work per unit of each budget on the board's own parameters, and how many units fit if the")
    w("stage had its task's whole declared budget (linear in the unit; fixed costs ignored).")
    w("")
    units = [("map", "rays_cast", "rays per frame"),
             ("search_budget", "expansions", "search_max_expansions"),
             ("grid_relocate", "expansions", "search_grid_max_expansions"),
             ("grid_guided", "expansions", "tracker_guide_max_expansions"),
             ("backend", "lbfgs_evaluations", "back-end evaluations of one call")]
    w("| stage | unit | " + " | ".join("per unit / fits on %s" % b["name"] for b in boards) + " |")
    w("|---|---|" + "---:|" * len(boards))
    for name, counter, label in units:
        cells = []
        for b in boards:
            r = by.get((b["name"], name))
            n = r["counters"].get(counter, {}).get("value", 0) if r else 0
            if n <= 0:
                cells.append("-")
                continue
            per = r["instructions"] / n
            instr = b[r["task"] + "_us"] * b["ipc"] * b["ghz"] * 1e3 / ARM_RATIO[b["arch"]]
            cells.append("%.0f / %d" % (per, int(instr / per)))
        w("| %s | %s | %s |" % (name, label, " | ".join(cells)))
    w("")
    w("## Result")
    w("")
    if failed:
        w("**Over budget:**")
        w("")
        for f in failed:
            w("- " + f)
    else:
        w("Every stage and task fits its declared budget, and every lane its tick or deadline, on")
        w("every board.")
    w("")
    open(out_path, "w").write("\n".join(lines))
    for f in failed:
        print("wcet: over budget: " + f, file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
