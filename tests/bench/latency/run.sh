#!/usr/bin/env bash
# The latency budget from camera to thrusters, the whole chain in one run on loopback:
# vehicle_io (sim), vision, control, haptic_console (sim device, simulated operator) and the
# recorder run for SECONDS, twice: control as it is (event-driven) and, as the baseline,
# purely periodic (control.max_rate_hz = control.rate_hz = 50). Each recording goes through
# tools/latency.py. Beside them, the floor: ddsperf's round trip of a sample the size of the
# recorded frames (topic KS, the one with a sized payload; reliable, waitset), in the same run. Prints per hop median /
# p99 / max, the hop's median over the floor's, and the two targets.
#   tests/bench/latency/run.sh [BUILD_DIR] [SECONDS]
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../../.." && pwd)"
BUILD="${1:-${COHELM_BUILD_DIR:-$ROOT/build}}"
BIN="$BUILD/bin"
SECS="${2:-20}"
PY=/usr/bin/python3
export CYCLONEDDS_URI="file://$ROOT/deploy/cyclonedds/loopback.xml"
export COHELM_DOMAIN="${COHELM_DOMAIN:-192}"
export COHELM_SOURCE_DIR="$ROOT"
# shellcheck source=../ddsperf.sh
. "$ROOT/tests/bench/ddsperf.sh"
WORK="$(mktemp -d)"
pids=()
cleanup() {
  for p in "${pids[@]:-}"; do kill -TERM "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$WORK"
}
trap cleanup EXIT

# One run of the chain; $1 label, the rest --set options for control.
chain() {
  local label="$1"
  shift
  local dir="$WORK/$label"
  mkdir -p "$dir/logs"
  pids=()
  "$BIN/vehicle_io" >"$dir/logs/vehicle_io.log" 2>&1 & pids+=($!)
  "$BIN/vision" >"$dir/logs/vision.log" 2>&1 & pids+=($!)
  "$BIN/control" --set control.default_mode=cc "$@" >"$dir/logs/control.log" 2>&1 & pids+=($!)
  "$BIN/haptic_console" --device sim >"$dir/logs/haptic_console.log" 2>&1 & pids+=($!)
  "$BIN/recorder" --out "$dir/recording" >"$dir/logs/recorder.log" 2>&1 & pids+=($!)
  local t=0 s
  for s in vehicle_io vision control haptic_console recorder; do
    until grep -q '\] ready' "$dir/logs/$s.log" 2>/dev/null; do
      sleep 0.2; t=$((t + 1))
      [ $t -lt 300 ] || { echo "$s not ready within 60 s:"; tail -20 "$dir/logs/$s.log"; exit 1; }
    done
  done
  sleep "$SECS"
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" || true; done
  pids=()
  "$PY" "$ROOT/tools/latency.py" "$dir" --json "$dir/latency.json" >"$dir/latency.md"
}

echo "chain: ${SECS} s per run; load average $(cut -d' ' -f1-3 /proc/loadavg)"
chain event
chain periodic --set control.max_rate_hz=50

# The floor: ddsperf round trip of a frame-sized sample (median JPEG size of the run).
size=$(find "$WORK/event/recording/camera_image" -name '*.jpg' -printf '%s\n' 2>/dev/null | sort -n |
  awk '{a[NR]=$1} END {if (NR) print a[int((NR+1)/2)]; else print 18000}')
read -r floor_us floor99_us < <(ddsperf_rtt "$COHELM_DOMAIN" $((SECS / 2 + 4)) KS "$size")
[ -n "${floor_us:-}" ] || exit 1
# What the frame hop is made of: render and render + JPEG of the same 640x480 frames with
# OpenCV's default threads (as vehicle_io), in the same run.
render=$("$BIN/bench_render" u_path 200 2>/dev/null | awk '$1 == "640x480" && $2 == "default" && $3 == "render" {r = $4} $1 == "640x480" && $2 == "default" && $3 == "render+jpeg85" {j = $4} END {print r + 0, j + 0}')

"$PY" - "$WORK/event/latency.json" "$WORK/periodic/latency.json" "$floor_us" "$floor99_us" "$size" $render <<'PYEOF'
import json, sys
ev = {h["hop"]: h for h in json.load(open(sys.argv[1]))}
pe = {h["hop"]: h for h in json.load(open(sys.argv[2]))}
floor_ms, floor99_ms, size = float(sys.argv[3]) / 1e3, float(sys.argv[4]) / 1e3, int(sys.argv[5])
print(f"floor: ddsperf round trip of a {size} B sample (KS, reliable, waitset): median {floor_ms:.3f} ms, "
      f"p99 {floor99_ms:.3f} ms")
print(f"{'hop':44s} {'n':>6s} {'p50 ms':>8s} {'p99 ms':>8s} {'max ms':>8s} {'p50/floor':>9s}   "
      f"periodic control: {'p50':>6s} {'p99':>6s}")
for name, h in ev.items():
    p = pe.get(name, {})
    print(f"{name:44s} {h['n']:6d} {h['p50_ms']:8.2f} {h['p99_ms']:8.2f} {h['max_ms']:8.2f} "
          f"{h['p50_ms'] / floor_ms:9.1f}   {'':18s}{p.get('p50_ms', float('nan')):6.2f} "
          f"{p.get('p99_ms', float('nan')):6.2f}")
render_ms, render_jpeg_ms = float(sys.argv[6]), float(sys.argv[7])
cap = ev["capture -> received by vision"]["p50_ms"]
rest = cap - render_jpeg_ms - floor_ms / 2
print(f"capture -> received by vision, median {cap:.2f} ms = render {render_ms:.2f} + JPEG "
      f"{render_jpeg_ms - render_ms:.2f} (bench_render medians) + DDS one way {floor_ms / 2:.3f} (half the floor) "
      f"+ the rest {rest:.2f} ms (wake-ups, the reniced camera thread, scheduling"
      + ("; < 0: the parts were timed at other moments of a loaded machine)" if rest < 0 else ")"))
tot, obs = ev["capture -> control/command (total)"], ev["vision/path -> control/command"]
print(f"target capture -> command p99 <= 10 ms: {tot['p99_ms']:.2f} ms "
      f"({'met' if tot['p99_ms'] <= 10 else 'NOT met'}; periodic {pe['capture -> control/command (total)']['p99_ms']:.2f} ms)")
print(f"target observation -> command p99 <= 1 ms: {obs['p99_ms']:.2f} ms "
      f"({'met' if obs['p99_ms'] <= 1 else 'NOT met'}; periodic {pe['vision/path -> control/command']['p99_ms']:.2f} ms)")
# One DDS hop plus control's step against the floor's spread in the same run: on a loaded
# machine the round trip's own p99 moves by 10x between runs, so the ratio tells more.
print(f"observation -> command p99 / floor p99 {obs['p99_ms'] / floor99_ms:.1f}, p50 / floor p50 "
      f"{obs['p50_ms'] / floor_ms:.1f} (the hop is one way, the floor a round trip)")
PYEOF
