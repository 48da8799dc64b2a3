#!/usr/bin/env bash
# The main job, end to end on this machine: set up what is missing, build the host release, and
# fly the default simulated mission (the paper's medium case: a random 140-obstacle forest, a
# runner at 1.5 / 2.9 m/s mean / max, 40 s), then say where its report is.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake --preset host >/dev/null
cmake --build --preset host -j "$(nproc)"
echo
echo "== kestrel_info: the board this build is for, its footprint and parameters"
build/host/bin/kestrel_info | head -n 40
echo
echo "== kestrel_sim: one closed-loop mission (scenario, seed and duration can be chosen: --help)"
report_dir="${KESTREL_REPORT_DIR:-$PWD/kestrel-report}"
build/host/bin/kestrel_sim --report "$report_dir"
echo
echo "open $report_dir/report.html in a browser for the map, the paths and the timing plots"
