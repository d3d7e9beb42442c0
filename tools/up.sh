#!/usr/bin/env bash
# Starts cohelm's services on this machine over DDS until Ctrl-C, then stops them cleanly.
#   ./cohelm up [SERVICE ...] [-- EXTRA ARGS FOR EVERY SERVICE]
# Default: vehicle_io (sim), vision, control, haptic_console (simulated operator), recorder.
# Without CYCLONEDDS_URI, everything stays on loopback (deploy/cyclonedds/loopback.xml).
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BIN="${COHELM_BUILD_DIR:-$ROOT/build}/bin"
export CYCLONEDDS_URI="${CYCLONEDDS_URI:-file://$ROOT/deploy/cyclonedds/loopback.xml}"
export COHELM_SOURCE_DIR="$ROOT"

services=()
extra=()
while [ $# -gt 0 ]; do
  if [ "$1" = "--" ]; then shift; extra=("$@"); break; fi
  services+=("$1"); shift
done
[ ${#services[@]} -gt 0 ] || services=(vehicle_io vision control haptic_console recorder)

pids=()
stop_all() {
  trap - INT TERM
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  local rc=0
  for p in "${pids[@]}"; do wait "$p" || rc=$?; done
  exit "$rc"
}
trap stop_all INT TERM

for s in "${services[@]}"; do
  [ -x "$BIN/$s" ] || { echo "cohelm up: no service '$s' in $BIN" >&2; stop_all; }
  "$BIN/$s" "${extra[@]}" 2>&1 | sed -u "s/^/[$s] /" &
  pids+=($!)
done
echo "cohelm up: ${services[*]} running on domain ${COHELM_DOMAIN:-default}; Ctrl-C stops them"
wait
