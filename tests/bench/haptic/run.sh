#!/usr/bin/env bash
# Period jitter of haptic_console's 1 kHz loop while the rest of the system runs in
# simulation: starts vehicle_io (sim), vision and control when they are in BIN_DIR, then
# haptic_console (sim device, simulated operator) for SECONDS, twice: with normal
# scheduling and with loop.rt_priority (SCHED_FIFO). Each console prints its loop
# statistics when it stops; this script prints p50 / p99 / max of the period.
# The floor in the same run: beside every console run a bare_sleeper (bare_sleeper.cpp: only
# clock_nanosleep to 1 kHz absolute deadlines, the loop thread's set-up, no DDS) runs for the
# same time with the same loop.* keys; the script prints its figures under the console's and
# the ratios console / floor. On a VM the floor's max is the host's stalls plus the
# scheduler's: a console max means something only beside it.
#   tests/bench/haptic/run.sh [BIN_DIR] [SECONDS]
# env: HAPTIC_SERVICES (the services beside the console, default "vehicle_io vision control"),
# HAPTIC_DEFAULTS (the loop.* keys of the "normal scheduling" row, default the deploy file's),
# HAPTIC_VARIANTS (extra rows, see below), HAPTIC_DISPLAY=0 (no display row), COHELM_DOMAIN.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../../.." && pwd)"
BIN="${1:-$ROOT/build/bin}"
SECS="${2:-10}"
export CYCLONEDDS_URI="file://$ROOT/deploy/cyclonedds/loopback.xml"
export COHELM_DOMAIN="${COHELM_DOMAIN:-191}"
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
# HAPTIC_SERVICES: which services run beside the console (default all three; "" none).
for s in ${HAPTIC_SERVICES-vehicle_io vision control}; do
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

# One figure line of a statistics line (the console's or the floor's, the same format).
figures() {
  awk -v label="$1" '{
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
}
field() { grep -o "period p50 [0-9.]* ms p99 [0-9.]* ms max [0-9.]*" | awk -v k="$1" '{ if (k == "p99") print $6; else print $9 }'; }

# measure LABEL KEY=VALUE... : the console with --set loop.KEY=VALUE for each, and beside it
# the floor with the same keys.
measure() {
  local label="$1"
  shift
  local sets=() k
  for k in "$@"; do sets+=(--set "loop.$k"); done
  local extra=()
  [ -z "${CONSOLE_EXTRA:-}" ] || read -r -a extra <<<"$CONSOLE_EXTRA"
  "$BIN/haptic_console" --set console.stats_period_s=0 "${sets[@]}" "${extra[@]}" >"$LOGS/console.log" 2>&1 &
  local pid=$!
  local floor_pid=""
  if [ -x "$BIN/bare_sleeper" ]; then
    "$BIN/bare_sleeper" seconds="$SECS" "$@" >"$LOGS/floor.log" 2>&1 &
    floor_pid=$!
  fi
  sleep "$SECS"
  kill -INT "$pid"
  wait "$pid" || true
  [ -z "$floor_pid" ] || wait "$floor_pid" || true
  local line
  line=$(grep "haptic loop statistics" "$LOGS/console.log" || true)
  [ -n "$line" ] || { echo "$label: no statistics line:"; cat "$LOGS/console.log"; return 1; }
  echo "$line" | figures "$label"
  local cpu
  cpu=$(grep -o "haptic loop thread CPU .*" "$LOGS/console.log" || true)
  [ -z "$cpu" ] || echo "  ($cpu)"
  local rt
  rt=$(grep -o "SCHED_FIFO priority [0-9]* for the haptic loop denied" "$LOGS/console.log" || true)
  [ -z "$rt" ] || echo "  ($rt)"
  if grep -q "participant .* of population" "$LOGS/console.log"; then
    echo "  (the simulated operator drove: $(grep -c 'target .* seen' "$LOGS/console.log") targets judged)"
  fi
  if [ -n "$floor_pid" ]; then
    local fl
    fl=$(grep "bare sleeper statistics" "$LOGS/floor.log" || true)
    if [ -n "$fl" ]; then
      echo "$fl" | figures "  floor, same keys   "
      echo "  (floor: $(echo "$fl" | grep -o "thread CPU .*"))"
      awk -v cp="$(echo "$line" | field p99)" -v cm="$(echo "$line" | field max)" \
        -v fp="$(echo "$fl" | field p99)" -v fm="$(echo "$fl" | field max)" \
        'BEGIN { printf "  console / floor: p99 %.2f, max %.2f\n", cp / fp, cm / fm }'
    else
      echo "  (no floor statistics: $(cat "$LOGS/floor.log"))"
    fi
  fi
}

# Baseline in the same run: normal scheduling without the loop thread's preparation
# (loop_thread.hpp), then with the preparation of the last stop (nice, mlockall), then the
# defaults (deploy/config/haptic_console.yaml, less its SCHED_FIFO), then SCHED_FIFO.
UNPREPARED=(rt_priority=0 nice=0 lock_memory=false slice_us=0 cpu=-1 spin_us=0)
LAST_STOP=(rt_priority=0 nice=-10 lock_memory=true slice_us=0 cpu=-1 spin_us=0)
DEFAULTS=(rt_priority=0 ${HAPTIC_DEFAULTS:-nice=-10 lock_memory=true slice_us=100 cpu=-1 spin_us=0})
measure "normal, unprepared  " "${UNPREPARED[@]}"
measure "normal, last stop's " "${LAST_STOP[@]}"
measure "normal scheduling   " "${DEFAULTS[@]}"
if [ -n "${HAPTIC_VARIANTS:-}" ]; then
  # Extra rows: HAPTIC_VARIANTS="label:key=v,key=v;label:..." (the README's study of the keys).
  IFS=';' read -r -a variants <<<"$HAPTIC_VARIANTS"
  for v in "${variants[@]}"; do
    IFS=',' read -r -a kv <<<"${v#*:}"
    measure "$(printf '%-20s' "${v%%:*}")" rt_priority=0 "${kv[@]}"
  done
fi
measure "SCHED_FIFO prio 80  " "${DEFAULTS[@]/rt_priority=0/rt_priority=80}"

# The same with the operator display at its full rate (30 Hz, HUD on) on an X server of its
# own: the display draws on its own thread, so the loop's figures should match the first run.
if [ "${HAPTIC_DISPLAY:-1}" = 0 ]; then
  echo "display run skipped: HAPTIC_DISPLAY=0"
elif command -v Xvfb >/dev/null 2>&1; then
  n=150
  while [ -e "/tmp/.X11-unix/X$n" ] || [ -e "/tmp/.X$n-lock" ]; do n=$((n + 1)); done
  Xvfb ":$n" -screen 0 1280x1024x24 -nolisten tcp >/dev/null 2>&1 &
  pids+=($!)
  for _ in $(seq 50); do [ -e "/tmp/.X11-unix/X$n" ] && break; sleep 0.1; done
  CONSOLE_EXTRA="--display --set display.rate_hz=30 ${HAPTIC_DISPLAY_EXTRA:-}" DISPLAY=":$n" \
    measure "display 30 Hz + HUD " "${DEFAULTS[@]}"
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
