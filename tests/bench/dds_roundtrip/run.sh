#!/usr/bin/env bash
# Round-trip latency through common/dds vs Cyclone's own ddsperf ping/pong, in one run,
# on loopback, same machine, same QoS class (reliable, keep last 1, waitset).
#   tests/bench/dds_roundtrip/run.sh [BUILD_DIR] [N]
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../../.." && pwd)"
BUILD="${1:-$ROOT/build}"
N="${2:-10000}"
export CYCLONEDDS_URI="file://$ROOT/deploy/cyclonedds/loopback.xml"
export COHELM_DOMAIN="${COHELM_DOMAIN:-90}"
pids=()
cleanup() { for p in "${pids[@]:-}"; do kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT

"$BUILD/bin/bench_dds_roundtrip" pong & pids+=($!)
ours=$("$BUILD/bin/bench_dds_roundtrip" ping "$N")
kill "${pids[0]}"; wait "${pids[0]}" 2>/dev/null || true; pids=()
echo "$ours"

# ddsperf: K32 (seq, key, 24 octets = 32 bytes, close to VelocityCommand's 56), reliable.
secs=$(( N / 15000 + 4 ))
ddsperf -i "$COHELM_DOMAIN" -D $((secs + 2)) -T K32 pong waitset >/dev/null 2>&1 & pids+=($!)
sleep 0.3
out=$(ddsperf -i "$COHELM_DOMAIN" -D "$secs" -T K32 ping waitset 2>&1 || true)
# Per-second lines carry "50% Xus" and "99% Yus"; skip the first second (discovery,
# warm-up) and take the median over the seconds of each.
per_sec=$(echo "$out" | awk '/ size [0-9]+ mean/ {m="";p=""; for(i=1;i<=NF;i++){if($i=="50%")m=$(i+1); if($i=="99%")p=$(i+1)}; gsub("us","",m); gsub("us","",p); print m, p}' | tail -n +2)
[ -n "$per_sec" ] || { echo "ddsperf produced no latency lines:"; echo "$out"; exit 1; }
median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
# ddsperf reports half the round trip ((t_now - t_sent) / 2 in its process_pong); double
# it so that both lines are round trips.
dmed=$(echo "$per_sec" | awk '{print 2 * $1}' | median)
dp99=$(echo "$per_sec" | awk '{print 2 * $2}' | median)
echo "ddsperf ping/pong roundtrip (2 x its reported latency): median ${dmed} us  p99 ${dp99} us (medians over its 1-s reports)"
omed=$(echo "$ours" | sed -E 's/.*median ([0-9.]+) us.*/\1/')
awk -v a="$omed" -v b="$dmed" 'BEGIN { if (b > 0) printf "ratio cohelm_dds / ddsperf median: %.2f (target <= 1.2)\n", a / b }'
