#!/usr/bin/env bash
# vehicle_io --backend mavlink against bench_mavlink (a minimal vehicle + a 50 Hz command
# writer): MANUAL_CONTROL rate and jitter, command -> MANUAL_CONTROL latency, and the CPU
# time vehicle_io used over the measurement, as % of one core (from /proc/PID/stat).
#   tests/bench/mavlink/run.sh [SECONDS]   (default 30; env BIN, COHELM_DOMAIN default 197)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../../.." && pwd)"
BIN="${BIN:-$repo/build/bin}"
seconds="${1:-30}"
export COHELM_DOMAIN="${COHELM_DOMAIN:-197}"
export CYCLONEDDS_URI="${CYCLONEDDS_URI:-file://$repo/deploy/cyclonedds/loopback.xml}"
port=24797
"$BIN/vehicle_io" --backend mavlink --set mavlink.host=127.0.0.1 --set mavlink.port=$port \
  --set rates.stats_period_s=0 --log-level warn &
vio=$!
trap 'kill $vio 2>/dev/null || true' EXIT
sleep 2
ticks() { awk '{print $14 + $15}' "/proc/$vio/stat"; }
hz=$(getconf CLK_TCK)
"$BIN/bench_mavlink" $port "$seconds" &
bench=$!
sleep 3  # the bench's warm-up (arming, first commands)
c0=$(ticks); t0=$(date +%s.%N)
wait $bench
c1=$(ticks); t1=$(date +%s.%N)
awk -v c0="$c0" -v c1="$c1" -v t0="$t0" -v t1="$t1" -v hz="$hz" \
  'BEGIN { printf "vehicle_io CPU: %.1f %% of one core over %.1f s (utime+stime)\n", 100 * (c1 - c0) / hz / (t1 - t0), t1 - t0 }'
kill -TERM $vio; wait $vio || true
