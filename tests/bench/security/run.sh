#!/usr/bin/env bash
# The cost of DDS Security, plain vs secured in one run on loopback (same machine, same
# build, alternating so that background load hits both alike):
#  1. round trip of a VelocityCommand (bench_dds_roundtrip, command profile), ROUNDS rounds
#     of N each, plain / secured as `security init` makes it (per-topic submessage ENCRYPT) /
#     per-topic submessage and payload ENCRYPT (the payload encrypted twice) / RTPS-message
#     protection instead (rtps ENCRYPT, topics NONE); ratios of the medians (target <= 1.5);
#  2. camera/image stream (bench_security_stream) at the camera's 30 Hz: 40 kB (JPEG-sized)
#     and 921.6 kB (raw 640x480 RGB) frames, plain and with the camera's payload ENCRYPT,
#     SIGN or NONE (the governance choice of `security init --camera-protection`): frames
#     delivered, latency and CPU of both sides;
#  3. CPU of each service of the demo, idle loop running (camera, vision, control, console
#     1 kHz, recorder), plain vs secured, over SECONDS.
#   tests/bench/security/run.sh [BUILD_DIR] [N] [ROUNDS] [SECONDS]
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../../.." && pwd)"
BUILD="${1:-$ROOT/build}"
N="${2:-5000}"
ROUNDS="${3:-3}"
SECONDS_CPU="${4:-20}"
BIN="$BUILD/bin"
export CYCLONEDDS_URI="file://$ROOT/deploy/cyclonedds/loopback.xml"
export COHELM_DOMAIN="${COHELM_DOMAIN:-196}"
unset COHELM_SECURITY_DIR COHELM_SECURITY_ROLE
TMP="$(mktemp -d /tmp/cohelm-bench-security-XXXXXX)"
pids=()
cleanup() { for p in "${pids[@]:-}"; do kill "$p" 2>/dev/null || true; done; rm -rf "$TMP"; }
trap cleanup EXIT

# Material: one directory per camera protection; the benchmark's own topics bench/ping and
# bench/pong are granted to the cohelm-topic role and re-signed (the edit-and-sign path).
for prot in ENCRYPT SIGN NONE; do
  "$ROOT/tools/security.sh" init "$TMP/$prot" --camera-protection "$prot" >/dev/null
  sed -i 's|<publish><topics>|<publish><topics><topic>bench/*</topic>|; s|<subscribe><topics>|<subscribe><topics><topic>bench/*</topic>|' \
    "$TMP/$prot/cohelm-topic/permissions.xml"
  "$ROOT/tools/security.sh" sign "$TMP/$prot"
done
cp -a "$TMP/ENCRYPT" "$TMP/RTPS"
sed -i 's|<rtps_protection_kind>NONE|<rtps_protection_kind>ENCRYPT|; s|<metadata_protection_kind>ENCRYPT|<metadata_protection_kind>NONE|' \
  "$TMP/RTPS/governance.xml"
"$ROOT/tools/security.sh" sign "$TMP/RTPS"
cp -a "$TMP/ENCRYPT" "$TMP/TWICE"
sed -i 's|<data_protection_kind>NONE|<data_protection_kind>ENCRYPT|' "$TMP/TWICE/governance.xml"
"$ROOT/tools/security.sh" sign "$TMP/TWICE"
median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }

echo "== 1. VelocityCommand round trip, $ROUNDS x $N, plain and secured alternating"
roundtrip() {  # SECDIR|""  -> prints the median
  local env=()
  [ -n "$1" ] && env=(COHELM_SECURITY_DIR="$1" COHELM_SECURITY_ROLE=cohelm-topic)
  env "${env[@]}" "$BIN/bench_dds_roundtrip" pong & pids+=($!)
  local out
  out=$(env "${env[@]}" "$BIN/bench_dds_roundtrip" ping "$N")
  kill "${pids[-1]}"; wait "${pids[-1]}" 2>/dev/null || true; unset 'pids[-1]'
  echo "$out" >&2
  echo "$out" | sed -E 's/.*median ([0-9.]+) us.*/\1/'
}
plain_m=(); sec_m=(); rtps_m=(); twice_m=()
for r in $(seq "$ROUNDS"); do
  echo -n "plain        #$r: " >&2; plain_m+=("$(roundtrip "")")
  echo -n "secured      #$r: " >&2; sec_m+=("$(roundtrip "$TMP/ENCRYPT")")
  echo -n "secured rtps #$r: " >&2; rtps_m+=("$(roundtrip "$TMP/RTPS")")
  echo -n "payload too  #$r: " >&2; twice_m+=("$(roundtrip "$TMP/TWICE")")
done
pm=$(printf '%s\n' "${plain_m[@]}" | median)
sm=$(printf '%s\n' "${sec_m[@]}" | median)
rm_=$(printf '%s\n' "${rtps_m[@]}" | median)
tm=$(printf '%s\n' "${twice_m[@]}" | median)
awk -v p="$pm" -v s="$sm" -v r="$rm_" -v t="$tm" -v l="$(cut -d' ' -f1 /proc/loadavg)" 'BEGIN {
  printf "round trip median of medians: plain %.1f us, secured %.1f us (ratio %.2f); alternatives: rtps-protected %.1f us (%.2f), payload encrypted too %.1f us (%.2f); target <= 1.5; load average %s\n", p, s, s / p, r, r / p, t, t / p, l }'

echo "== 2. camera/image stream"
stream() {  # LABEL SECDIR|"" BYTES HZ SECONDS
  local env=()
  [ -n "$2" ] && env=(COHELM_SECURITY_DIR="$2")
  env "${env[@]}" "$BIN/bench_security_stream" sub "$5" >"$TMP/sub.out" 2>&1 & local sp=$!
  pids+=($sp)
  local po
  po=$(env "${env[@]}" "$BIN/bench_security_stream" pub "$3" "$4" "$(awk -v s="$5" 'BEGIN{print s + 2}')" 2>&1)
  wait "$sp" || true; unset 'pids[-1]'
  printf '%-22s %s\n%-22s %s\n' "$1" "$po" "" "$(cat "$TMP/sub.out")"
}
for spec in "40000 30 8" "921600 30 8"; do
  read -r bytes hz secs <<<"$spec"
  echo "-- $bytes bytes per frame, $hz Hz"
  stream "plain" "" "$bytes" "$hz" "$secs"
  for prot in ENCRYPT SIGN NONE; do stream "secured, camera $prot" "$TMP/$prot" "$bytes" "$hz" "$secs"; done
done

echo "== 3. CPU of the services over $SECONDS_CPU s (idle loop: no trial), plain vs secured"
services=(vehicle_io vision control haptic_console recorder)
cpu_ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }
cpu_run() {  # LABEL SECDIR|""
  local env=() name t0=() t1=() i
  [ -n "$2" ] && env=(COHELM_SECURITY_DIR="$2")
  local spids=()
  for name in "${services[@]}"; do
    local args=()
    [ "$name" = haptic_console ] && args=(--device sim)
    [ "$name" = recorder ] && args=(--out "$TMP/rec-$1")
    env "${env[@]}" COHELM_SOURCE_DIR="$ROOT" "$BIN/$name" "${args[@]}" >"$TMP/$name-$1.log" 2>&1 &
    spids+=($!); pids+=($!)
  done
  for i in "${!services[@]}"; do
    local t=0
    until grep -q '\] ready' "$TMP/${services[$i]}-$1.log"; do
      sleep 0.2; t=$((t + 1)); [ $t -lt 150 ] || { echo "${services[$i]} not ready:"; cat "$TMP/${services[$i]}-$1.log"; exit 1; }
    done
  done
  sleep 3
  for i in "${!services[@]}"; do t0[$i]=$(cpu_ticks "${spids[$i]}"); done
  sleep "$SECONDS_CPU"
  for i in "${!services[@]}"; do t1[$i]=$(cpu_ticks "${spids[$i]}"); done
  local hz; hz=$(getconf CLK_TCK)
  for i in "${!services[@]}"; do
    kill -TERM "${spids[$i]}"
    echo "${services[$i]} $(awk -v a="${t0[$i]}" -v b="${t1[$i]}" -v hz="$hz" -v s="$SECONDS_CPU" 'BEGIN{printf "%.1f", 100 * (b - a) / hz / s}')"
  done >"$TMP/cpu-$1"
  for p in "${spids[@]}"; do wait "$p" 2>/dev/null || true; done
  pids=()
}
cpu_run plain ""
cpu_run secured "$TMP/ENCRYPT"
printf '%-16s %10s %10s %7s\n' service "plain %" "secured %" ratio
join "$TMP/cpu-plain" "$TMP/cpu-secured" | awk '{printf "%-16s %10.1f %10.1f %7.2f\n", $1, $2, $3, ($2 > 0 ? $3 / $2 : 0)}'
