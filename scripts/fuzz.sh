#!/bin/sh
# libFuzzer targets (fuzz/) in build-asan (clang, ASan + UBSan, coverage).
#   scripts/fuzz.sh [SECONDS]   run each target SECONDS (default 15) on a
#                               corpus seeded with the bundled files
# A crash leaves its input as build-asan/fuzz-out/<target>/crash-*; the script
# then fails. Corpora (build-asan/fuzz-corpus/<target>) grow across runs.
# Nothing is written outside build-asan. Expects build-asan configured by
# scripts/sanitizers.sh (clang, PLUMB_SANITIZE=address, PLUMB_BUILD_FUZZ=ON).
set -eu
cd "$(dirname "$0")/.."
seconds="${1:-15}"
tree=build-asan
targets="fuzz_bvh fuzz_trc fuzz_c3d fuzz_opensim fuzz_gltf fuzz_json fuzz_step"
if ! grep -q '^PLUMB_BUILD_FUZZ:BOOL=ON' "$tree/CMakeCache.txt" 2>/dev/null; then
  echo "fuzz.sh: $tree is not a fuzzing tree; run scripts/sanitizers.sh (it configures it)" >&2
  exit 2
fi
cmake --build "$tree" -j"$(nproc)" --target $targets
# Leaks count as findings; a UBSan report aborts (-fno-sanitize-recover).
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"

seed() {  # seed TARGET FILE... : copy the files into the target's corpus
  t="$1"; shift
  mkdir -p "$tree/fuzz-corpus/$t"
  for f in "$@"; do cp "$f" "$tree/fuzz-corpus/$t/seed-$(basename "$f")"; done
}
seed fuzz_bvh tests/data/bvh/*.bvh
seed fuzz_trc tests/data/markers/*.trc tests/data/fuzz/trc_*.trc
seed fuzz_c3d tests/data/markers/*.c3d
seed fuzz_opensim tests/data/markers/*.mot tests/data/markers/*.sto tests/data/fuzz/mot_*.mot
seed fuzz_gltf tests/data/gltf/*.glb tests/data/gltf/*.gltf
seed fuzz_json fuzz/seeds/*.json
# The marker definitions: the reader's selector byte (2) before the text.
for f in adapters/markers_model/examples/*.json tests/data/markers_model/*.json; do
  mkdir -p "$tree/fuzz-corpus/fuzz_json"
  { printf '\002'; cat "$f"; } > "$tree/fuzz-corpus/fuzz_json/seed-markers-$(basename "$f")"
done
seed fuzz_step tests/data/fuzz/step_*.bin  # raw pose bytes: inputs that once crashed
seed fuzz_json tests/data/fuzz/json_*.bin  # selector byte + text: inputs that once crashed

status=0
for t in $targets; do
  mkdir -p "$tree/fuzz-out/$t"
  # -rss_limit_mb bounds memory per input; -timeout flags a slow input
  # (quadratic parsing) as a failure. ASan's leak check is on.
  if ! "$tree/fuzz/$t" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -max_len=65536 \
       -print_final_stats=1 -artifact_prefix="$tree/fuzz-out/$t/" "$tree/fuzz-corpus/$t" \
       >"$tree/fuzz-out/$t.log" 2>&1; then
    echo "$t: FAILED (see $tree/fuzz-out/$t.log)"; tail -40 "$tree/fuzz-out/$t.log"; status=1
  else
    # The last status line (executions, cov, ft, corpus) and the run's totals.
    echo "$t: $(grep -E '^#[0-9]+' "$tree/fuzz-out/$t.log" | tail -1) |" \
      "$(grep -E '^stat::(number_of_executed_units|peak_rss_mb)' "$tree/fuzz-out/$t.log" | tr '\n' ' ')"
  fi
done
exit $status
