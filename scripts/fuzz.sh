#!/usr/bin/env bash
# Builds the libFuzzer targets (preset "fuzz", clang 14) and runs each from its committed corpus.
#
#   scripts/fuzz.sh [--update-corpus] [SECONDS-PER-TARGET] [TARGET...]   (default 60 s, all)
#   scripts/fuzz.sh --smoke                                              (CI: 12 s per target)
#
# New inputs go to a scratch directory ($KESTREL_FUZZ_WORK, default /tmp/kestrel-fuzz-$USER),
# never into tests/fuzz/corpus; with --update-corpus the interesting ones are merged back
# (libFuzzer -merge=1, which keeps only inputs adding coverage). A crash, leak, sanitizer report
# or timeout fails the run; its input is left in the scratch directory (crash-*, timeout-*,
# leak-*), to be minimized (-minimize_crash=1) and added to the corpus as a regression.
# KESTREL_FUZZ_BUILD_DIR builds somewhere other than the preset's build/fuzz.
set -euo pipefail
cd "$(dirname "$0")/.."

all_targets=(mavlink_parser scenario_parser params_parser predictor_stream)
seconds=60
update=0
targets=()
for arg in "$@"; do
  case "$arg" in
    --smoke) seconds=12 ;;
    --update-corpus) update=1 ;;
    -h | --help)
      sed -n '2,12p' "$0"
      exit 0
      ;;
    *[!0-9]*) targets+=("$arg") ;;
    *) seconds=$arg ;;
  esac
done
[[ ${#targets[@]} -gt 0 ]] || targets=("${all_targets[@]}")
for t in "${targets[@]}"; do
  [[ " ${all_targets[*]} " == *" $t "* ]] || { echo "fuzz.sh: unknown target '$t' (known: ${all_targets[*]})" >&2; exit 2; }
done

export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/kestrel-ccache}"
jobs=$(nproc)
build_start=$SECONDS
if [[ -n "${KESTREL_FUZZ_BUILD_DIR:-}" ]]; then
  build_dir=$KESTREL_FUZZ_BUILD_DIR
  cmake --preset fuzz -B "$build_dir" >/dev/null
  cmake --build "$build_dir" -j "$jobs" --target "${targets[@]/#/kestrel_fuzz_}"
else
  build_dir=build/fuzz
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz -j "$jobs"
fi
echo "fuzz.sh: build took $((SECONDS - build_start)) s"

work=${KESTREL_FUZZ_WORK:-/tmp/kestrel-fuzz-${USER:-$(id -un)}}
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
failed=()
# As many targets at a time as there are cores (each has a core for its whole time); each
# target's output is printed once its batch is done.
fuzz_target() {  # fuzz_target NAME: fuzzes it, merges if asked; exit status 1 on a finding
  local t=$1 corpus=tests/fuzz/corpus/$1 scratch=$work/$1 start=$SECONDS
  mkdir -p "$scratch/new" "$corpus"
  echo "=== fuzz $t: ${seconds} s from $(find "$corpus" -type f | wc -l) corpus inputs"
  # The scratch directory comes first: libFuzzer writes new inputs into the first directory.
  if ! "$build_dir/bin/kestrel_fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$scratch/" "$scratch/new" "$corpus" \
    >"$scratch/log.txt" 2>&1; then
    tail -n 40 "$scratch/log.txt"
    echo "fuzz $t: FAILED; inputs: $(ls "$scratch"/crash-* "$scratch"/timeout-* "$scratch"/leak-* \
      "$scratch"/oom-* 2>/dev/null | tr '\n' ' ')"
    return 1
  fi
  grep -E "^stat::(number_of_executed_units|new_units_added|peak_rss_mb)" "$scratch/log.txt" || true
  echo "fuzz $t: ok ($((SECONDS - start)) s)"
  if [[ $update -eq 1 ]]; then
    local before
    before=$(find "$corpus" -type f | wc -l)
    "$build_dir/bin/kestrel_fuzz_$t" -merge=1 "$corpus" "$scratch/new" >"$scratch/merge.txt" 2>&1
    echo "fuzz $t: corpus $before -> $(find "$corpus" -type f | wc -l) inputs"
  fi
}

mkdir -p "$work"
for ((first = 0; first < ${#targets[@]}; first += jobs)); do
  batch=("${targets[@]:first:jobs}")
  pids=()
  for t in "${batch[@]}"; do
    fuzz_target "$t" >"$work/$t.out" 2>&1 &
    pids+=($!)
  done
  for i in "${!batch[@]}"; do
    wait "${pids[$i]}" || failed+=("${batch[$i]}")
    cat "$work/${batch[$i]}.out"
  done
done

if [[ ${#failed[@]} -gt 0 ]]; then
  echo "fuzz.sh: FAILED: ${failed[*]} (scratch: $work)"
  exit 1
fi
echo "fuzz.sh: all targets ok"
