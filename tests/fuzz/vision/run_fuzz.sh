#!/usr/bin/env bash
# Builds the vision fuzz target with clang (-fsanitize=fuzzer,address, the core's sources
# compiled in so that they are instrumented) and runs it for a bounded time from the seed
# corpus: tests/fuzz/vision/corpus plus the rendered golden JPEGs of tests/data/vision.
#   run_fuzz.sh [--build-only] [seconds]      (default 60 s; env CXX, OUT, JOBS)
# New interesting inputs go to a scratch corpus under $WORK (default /tmp); crashes to
# $WORK/artifacts. Copy a crash into tests/fuzz/vision/corpus to keep it in the replay test.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../../.." && pwd)"
build_only=0
if [[ "${1:-}" == "--build-only" ]]; then build_only=1; shift; fi
seconds="${1:-60}"
CXX="${CXX:-clang++}"
WORK="${WORK:-/tmp/cohelm_fuzz_vision}"
OUT="${OUT:-$WORK/fuzz_vision}"
mkdir -p "$WORK" "$(dirname "$OUT")"

src=(
  "$here/fuzz_process.cpp"
  "$repo/services/vision/core/colour_mask.cpp"
  "$repo/services/vision/core/frame_decoder.cpp"
  "$repo/services/vision/core/tape_detector.cpp"
  "$repo/services/vision/core/tag_detector.cpp"
  "$repo/services/vision/core/vision_pipeline.cpp"
  "$repo/common/geometry/camera.cpp"
  "$repo/common/geometry/path.cpp"
)
echo "building $OUT with $CXX"
# shellcheck disable=SC2046
"$CXX" -std=c++20 -O1 -g -fsanitize=fuzzer,address -fno-omit-frame-pointer -I"$repo" \
  $(pkg-config --cflags opencv4 apriltag) "${src[@]}" -o "$OUT" \
  $(pkg-config --libs opencv4 apriltag)
[[ $build_only == 1 ]] && exit 0

corpus="$WORK/corpus"
mkdir -p "$corpus" "$WORK/artifacts"
cp -n "$here"/corpus/* "$corpus"/ 2>/dev/null || true
# The golden JPEGs behind a JPEG mode byte (0), the way the target reads its input.
for f in "$repo"/tests/data/vision/*.jpg; do
  seed="$corpus/golden_$(basename "$f")"
  [[ -e $seed ]] || { printf '\x00' > "$seed"; cat "$f" >> "$seed"; }
done
# libjpeg's "Corrupt JPEG data" warnings are expected noise; keep only the fuzzer's lines.
set +e
"$OUT" "$corpus" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=200000 \
  -artifact_prefix="$WORK/artifacts/" -print_final_stats=1 >"$WORK/fuzz.log" 2>&1
status=$?
set -e
grep -v '^Corrupt JPEG data' "$WORK/fuzz.log" | tail -n 25
if [[ $status != 0 ]]; then
  echo "fuzzer exited with status $status (artifacts in $WORK/artifacts)"
  exit "$status"
fi
echo "no crash in ${seconds}s; corpus now $(ls "$corpus" | wc -l) inputs"
