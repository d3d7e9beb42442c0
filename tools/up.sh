#!/usr/bin/env bash
# Starts cohelm's services on this machine over DDS until Ctrl-C, then stops them cleanly.
#   ./cohelm up [SERVICE ...] [-- EXTRA ARGS FOR EVERY SERVICE]
# Default: vehicle_io (sim), vision, control, haptic_console (simulated operator), recorder.
# Without CYCLONEDDS_URI, everything stays on loopback (deploy/cyclonedds/loopback.xml).
# Ctrl-C (SIGINT) or SIGTERM: every service gets SIGTERM, logs its clean stop and exits; the
# script exits 0 when every service exited 0 (else with the first non-zero status). A service
# that ends by itself is reported and the others keep running.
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
for s in "${services[@]}"; do
  [ -x "$BIN/$s" ] || { echo "cohelm up: no service '$s' in $BIN" >&2; exit 2; }
done

# Each service writes into a FIFO read by its own prefixing sed, so that $! is the service's
# PID (not the pipeline's last command) and the signals below reach the service itself. The
# seds ignore SIGINT/SIGTERM: a Ctrl-C on the terminal reaches the whole process group, and a
# sed that died first would leave the services writing their last lines into a closed pipe.
fifo_dir="$(mktemp -d)"
declare -A pid
declare -A done_rc
seds=()
rc=0
finish() {
  local s st
  for s in "${services[@]}"; do
    [ -n "${done_rc[$s]:-}" ] && continue
    st=0
    wait "${pid[$s]}" || st=$?
    done_rc[$s]=$st
    if [ "$st" -eq 0 ]; then echo "cohelm up: $s stopped (exit 0)"; else
      [ "$rc" -ne 0 ] || rc=$st
      echo "cohelm up: $s exited with status $st" >&2
    fi
  done
  for p in "${seds[@]}"; do wait "$p" 2>/dev/null || true; done
  rm -rf "$fifo_dir"
}
stop_all() {
  trap '' INT TERM
  echo "cohelm up: stopping ${services[*]}"
  local s
  for s in "${services[@]}"; do
    [ -n "${done_rc[$s]:-}" ] || kill -TERM "${pid[$s]}" 2>/dev/null || true
  done
  finish
  exit "$rc"
}
trap stop_all INT TERM

for s in "${services[@]}"; do
  mkfifo "$fifo_dir/$s"
  (trap '' INT TERM; exec sed -u "s/^/[$s] /" <"$fifo_dir/$s") &
  seds+=($!)
  "$BIN/$s" "${extra[@]}" >"$fifo_dir/$s" 2>&1 </dev/null &
  pid[$s]=$!
done
echo "cohelm up: ${services[*]} running on domain ${COHELM_DOMAIN:-default}; Ctrl-C stops them"

# Wait for services ending by themselves (each wakes this loop) until none is left; a signal
# interrupts the wait and runs stop_all.
left=${#services[@]}
while [ "$left" -gt 0 ]; do
  wait -n "${pid[@]}" 2>/dev/null || true
  for s in "${services[@]}"; do
    [ -n "${done_rc[$s]:-}" ] && continue
    if ! kill -0 "${pid[$s]}" 2>/dev/null; then
      st=0; wait "${pid[$s]}" || st=$?
      done_rc[$s]=$st
      left=$((left - 1))
      # state first, then the message: a signal right after the message must see it
      [ "$st" -eq 0 ] || [ "$rc" -ne 0 ] || rc=$st
      echo "cohelm up: $s ended by itself with status $st; the others keep running" >&2
    fi
  done
done
finish
exit "$rc"
