#!/usr/bin/env bash
# Runs every benchmark and prints its figures (they are not tests: nothing here fails on a
# slow machine). ./cohelm bench [BUILD_DIR]
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
BUILD="${1:-${COHELM_BUILD_DIR:-$ROOT/build}}"
export COHELM_SOURCE_DIR="$ROOT"
section() { printf '\n=== %s\n' "$1"; }
section "dds_roundtrip: common/dds vs ddsperf (round trip, loopback)"
"$ROOT/tests/bench/dds_roundtrip/run.sh" "$BUILD" 10000
section "sim: simulator steps per second"
"$BUILD/bin/bench_sim" --benchmark_min_time=0.2 2>&1 | grep -vE '^\*\*\*|^-+$' || true
if [ -x "$BUILD/bin/bench_render" ]; then
  section "sim: render and render + JPEG per frame"
  "$BUILD/bin/bench_render"
fi
if [ -x "$BUILD/bin/bench_vision" ]; then
  section "vision: ms per frame beside raw apriltag and bare JPEG decode"
  "$BUILD/bin/bench_vision"
fi
section "latency: camera to thrusters, per hop, event-driven vs periodic control, ddsperf floor"
"$ROOT/tests/bench/latency/run.sh" "$BUILD" 20
section "recorder: MCAP vs CSV+JPEG for the demo (disk rate, CPU), same run"
"$ROOT/tests/bench/recorder/run.sh"
if [ -x "$ROOT/tests/bench/haptic/run.sh" ]; then
  section "haptic: 1 kHz loop period jitter while the system runs"
  "$ROOT/tests/bench/haptic/run.sh" "$BUILD/bin"
fi
section "mavlink: vehicle_io --backend mavlink (MANUAL_CONTROL rate and jitter, command latency, CPU)"
BIN="$BUILD/bin" "$ROOT/tests/bench/mavlink/run.sh" 20 2>&1 | grep -E '^(MANUAL_CONTROL|command|vehicle_io CPU)' || true
section "camera_source: H.264 RTP receive (CPU of the node and its decoder, frame rate, decoder lag)"
BIN="$BUILD/bin" "$ROOT/tests/bench/camera_source/run.sh" 20
section "security: DDS Security cost, plain vs secured (round trip, camera stream, service CPU)"
"$ROOT/tests/bench/security/run.sh" "$BUILD"
