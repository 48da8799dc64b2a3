#!/usr/bin/env bash
# The main job, end to end on this machine: set up what is missing, build the host release, and
# run the largest piece of Kestrel that exists. Until the closed-loop simulator lands
# (kestrel_sim), that is the board report and the target-prediction benchmark (paper Table I).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake --preset host >/dev/null
cmake --build --preset host -j "$(nproc)"
echo
echo "== kestrel_info: the board this build is for, its footprint and parameters"
build/host/bin/kestrel_info
echo
echo "== kestrel_bench predict --quick: target motion prediction, the paper's Table I protocol"
echo "   (the closed-loop simulator is not built yet; this is the largest end-to-end piece that exists;"
echo "    the full table is 'build/host/bin/kestrel_bench predict', see docs/benchmarks.md)"
build/host/bin/kestrel_bench predict --quick
