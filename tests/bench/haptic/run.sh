#!/usr/bin/env bash
# Period jitter of haptic_console's 1 kHz loop while the rest of the system runs in
# simulation: starts vehicle_io (sim), vision and control when they are in BIN_DIR, then
# haptic_console (sim device, simulated operator) for SECONDS, twice: with normal
# scheduling and with loop.rt_priority (SCHED_FIFO). Each console prints its loop
# statistics when it stops; this script prints p50 / p99 / max of the period.
#   tests/bench/haptic/run.sh [BIN_DIR] [SECONDS]
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../../.." && pwd)"
BIN="${1:-$ROOT/build/bin}"
SECS="${2:-10}"
export CYCLONEDDS_URI="file://$ROOT/deploy/cyclonedds/loopback.xml"
export COHELM_DOMAIN="${COHELM_DOMAIN:-91}"
export COHELM_SOURCE_DIR="$ROOT"
[ -x "$BIN/haptic_console" ] || { echo "no haptic_console in $BIN" >&2; exit 1; }
LOGS="$(mktemp -d)"
pids=()
cleanup() {
  for p in "${pids[@]:-}"; do kill -TERM "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$LOGS"
}
trap cleanup EXIT

running=()
for s in vehicle_io vision control; do
  if [ -x "$BIN/$s" ]; then
    "$BIN/$s" >"$LOGS/$s.log" 2>&1 &
    pids+=($!)
    running+=("$s")
  fi
done
# Up to 20 s each: on a loaded machine a service can take several seconds to be ready.
for s in "${running[@]:-}"; do
  [ -n "$s" ] || continue
  for _ in $(seq 200); do grep -q "\] ready" "$LOGS/$s.log" && break; sleep 0.1; done
  grep -q "\] ready" "$LOGS/$s.log" || { echo "$s did not start:"; cat "$LOGS/$s.log"; exit 1; }
done
echo "other services: ${running[*]:-none}; ${SECS} s per run; load average $(cut -d' ' -f1-3 /proc/loadavg)"

measure() {
  local label="$1"
  shift
  "$BIN/haptic_console" --set console.stats_period_s=0 "$@" >"$LOGS/console.log" 2>&1 &
  local pid=$!
  sleep "$SECS"
  kill -INT "$pid"
  wait "$pid" || true
  local line
  line=$(grep "haptic loop statistics" "$LOGS/console.log" || true)
  [ -n "$line" ] || { echo "$label: no statistics line:"; cat "$LOGS/console.log"; return 1; }
  local rt
  rt=$(grep -o "SCHED_FIFO priority [0-9]* for the haptic loop denied" "$LOGS/console.log" || true)
  echo "$line" | awk -v label="$label" '{
    for (i = 1; i <= NF; i++) {
      if ($i == "cycles") n = $(i - 1)
      if ($i == "period") s = "period"
      if ($i == "lateness") s = "late"
      if ($i == "work") s = "work"
      if ($i == "p50" || $i == "p99" || $i == "max" || $i == "min") v[s, $i] = $(i + 1)
      if ($i == "periods") lp = $(i - 1)
    }
    printf "%s: period p50 %s ms  p99 %s ms  max %s ms  min %s ms  (%s cycles); wake-up lateness p99 %s ms; work p99 %s ms; periods > 1.5 ms: %s\n",
      label, v["period", "p50"], v["period", "p99"], v["period", "max"], v["period", "min"], n, v["late", "p99"],
      v["work", "p99"], lp
  }'
  [ -z "$rt" ] || echo "  ($rt)"
  if grep -q "participant .* of population" "$LOGS/console.log"; then
    echo "  (the simulated operator drove: $(grep -c 'target .* seen' "$LOGS/console.log") targets judged)"
  fi
}

# Baseline in the same run: normal scheduling without the loop thread's preparation
# (loop_thread.hpp: nice, mlockall, stack), then with it (the defaults), then SCHED_FIFO.
measure "normal, unprepared  " --set loop.rt_priority=0 --set loop.nice=0 --set loop.lock_memory=false
measure "normal scheduling   " --set loop.rt_priority=0
measure "SCHED_FIFO prio 80  " --set loop.rt_priority=80

# The same with the operator display at its full rate (30 Hz, HUD on) on an X server of its
# own: the display draws on its own thread, so the loop's figures should match the first run.
if command -v Xvfb >/dev/null 2>&1; then
  n=150
  while [ -e "/tmp/.X11-unix/X$n" ] || [ -e "/tmp/.X$n-lock" ]; do n=$((n + 1)); done
  Xvfb ":$n" -screen 0 1280x1024x24 -nolisten tcp >/dev/null 2>&1 &
  pids+=($!)
  for _ in $(seq 50); do [ -e "/tmp/.X11-unix/X$n" ] && break; sleep 0.1; done
  DISPLAY=":$n" measure "display 30 Hz + HUD " --display --set display.rate_hz=30 --set loop.rt_priority=0
  drawn=$(grep -o "display: [0-9]* frames drawn, [0-9]* decode errors, longest draw [0-9.]* ms" "$LOGS/console.log" || true)
  if [ -n "$drawn" ]; then
    frames=$(echo "$drawn" | awk '{print $2}')
    echo "  ($drawn: $(awk -v f="$frames" -v s="$SECS" 'BEGIN { printf "%.1f", f / s }') frames/s over the run)"
  else
    echo "  (no display statistics line)"
  fi
else
  echo "display run skipped: no Xvfb"
fi
