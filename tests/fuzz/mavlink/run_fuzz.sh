#!/usr/bin/env bash
# Builds the MAVLink parser fuzz target with clang (-fsanitize=fuzzer,address,undefined, the
# codec's sources compiled in so that they are instrumented) and runs it for a bounded time
# from the seed corpus tests/fuzz/mavlink/corpus.
#   run_fuzz.sh [--build-only] [seconds]      (default 60 s; env CXX, OUT, WORK)
# New interesting inputs go to a scratch corpus under $WORK; crashes to $WORK/artifacts.
# Copy a crash into tests/fuzz/mavlink/corpus to keep it in the replay test.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../../.." && pwd)"
build_only=0
if [[ "${1:-}" == "--build-only" ]]; then build_only=1; shift; fi
seconds="${1:-60}"
CXX="${CXX:-clang++}"
WORK="${WORK:-/tmp/cohelm_fuzz_mavlink}"
OUT="${OUT:-$WORK/fuzz_mavlink}"
mkdir -p "$WORK" "$(dirname "$OUT")"
echo "building $OUT with $CXX"
"$CXX" -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -fno-omit-frame-pointer -I"$repo" "$here/fuzz_parser.cpp" \
  "$repo/services/vehicle_io/core/mavlink/codec.cpp" "$repo/services/vehicle_io/core/mavlink/messages.cpp" \
  -o "$OUT"
[[ $build_only == 1 ]] && exit 0
corpus="$WORK/corpus"
mkdir -p "$corpus" "$WORK/artifacts"
cp -n "$here"/corpus/* "$corpus"/ 2>/dev/null || true
set +e
"$OUT" "$corpus" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=1024 -max_len=4096 \
  -artifact_prefix="$WORK/artifacts/" -print_final_stats=1 >"$WORK/fuzz.log" 2>&1
status=$?
set -e
tail -n 25 "$WORK/fuzz.log"
if [[ $status != 0 ]]; then
  echo "fuzzer exited with status $status (artifacts in $WORK/artifacts)"
  exit "$status"
fi
echo "no crash in ${seconds}s; corpus now $(ls "$corpus" | wc -l) inputs"
