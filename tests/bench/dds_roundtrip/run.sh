#!/usr/bin/env bash
# Round-trip latency through common/dds vs Cyclone's own ddsperf ping/pong, in one run,
# on loopback, same machine, same QoS class (reliable, keep last 1, waitset).
#   tests/bench/dds_roundtrip/run.sh [BUILD_DIR] [N]
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../../.." && pwd)"
BUILD="${1:-$ROOT/build}"
N="${2:-10000}"
export CYCLONEDDS_URI="file://$ROOT/deploy/cyclonedds/loopback.xml"
export COHELM_DOMAIN="${COHELM_DOMAIN:-190}"
pids=()
cleanup() { for p in "${pids[@]:-}"; do kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT

"$BUILD/bin/bench_dds_roundtrip" pong & pids+=($!)
ours=$("$BUILD/bin/bench_dds_roundtrip" ping "$N")
kill "${pids[0]}"; wait "${pids[0]}" 2>/dev/null || true; pids=()
echo "$ours"

# ddsperf: K32 (seq, key, 24 octets = 32 bytes, close to VelocityCommand's 56), reliable.
# shellcheck source=../ddsperf.sh
. "$ROOT/tests/bench/ddsperf.sh"
read -r dmed dp99 < <(ddsperf_rtt "$COHELM_DOMAIN" $(( N / 15000 + 4 )) K32)
[ -n "${dmed:-}" ] || exit 1
echo "ddsperf ping/pong roundtrip (2 x its reported latency): median ${dmed} us  p99 ${dp99} us (medians over its 1-s reports)"
omed=$(echo "$ours" | sed -E 's/.*median ([0-9.]+) us.*/\1/')
awk -v a="$omed" -v b="$dmed" 'BEGIN { if (b > 0) printf "ratio cohelm_dds / ddsperf median: %.2f (target <= 1.2)\n", a / b }'
