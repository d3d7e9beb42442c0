#!/usr/bin/env bash
# camera_source receiving ardusub_sim's H.264 RTP stream (640 x 480, 30 Hz, 2 Mbit/s,
# keyframe every 1 s) for SECONDS: CPU of camera_source and of its decoder process and of
# the sender (as % of one core, utime + stime from /proc/PID/stat over the measurement),
# the frame rate on camera/image, and the decoder lag camera_source logs at the end (last
# packet of a frame relayed -> decoded frame out).
#   tests/bench/camera_source/run.sh [SECONDS]   (default 20; env BIN, COHELM_DOMAIN default 198)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../../.." && pwd)"
BIN="${BIN:-$repo/build/bin}"
seconds="${1:-20}"
export COHELM_DOMAIN="${COHELM_DOMAIN:-198}"
export CYCLONEDDS_URI="${CYCLONEDDS_URI:-file://$repo/deploy/cyclonedds/loopback.xml}"
export COHELM_SOURCE_DIR="$repo"
port=25390
log="$(mktemp -d)"
"$BIN/camera_source" --set stream.port=$port --set camera.calibration=ardusub_sim >"$log/cs.log" 2>&1 &
cs=$!
"$BIN/ardusub_sim" --gcs 127.0.0.1:25391 --scenario u_path --video-port $port >"$log/as.log" 2>&1 &
as=$!
trap 'kill $cs $as 2>/dev/null || true; rm -rf "$log"' EXIT
for _ in $(seq 100); do grep -q 'STREAMING' "$log/cs.log" && break; sleep 0.2; done
sleep 2
dec=$(cat "/proc/$cs/task/$cs/children" | awk '{print $1}')
ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }
hz=$(getconf CLK_TCK)
c0=$(ticks $cs); d0=$(ticks $dec); a0=$(ticks $as); t0=$(date +%s.%N)
"$BIN/cohelm-topic" hz camera/image --duration "$seconds" 2>/dev/null | tail -n 1 || true
c1=$(ticks $cs); d1=$(ticks $dec); a1=$(ticks $as); t1=$(date +%s.%N)
pct() { awk -v a="$1" -v b="$2" -v t0="$t0" -v t1="$t1" -v hz="$hz" 'BEGIN { printf "%.1f", 100 * (b - a) / hz / (t1 - t0) }'; }
echo "camera_source CPU: $(pct "$c0" "$c1") % of one core (node: relay, JPEG, DDS), decoder $(pct "$d0" "$d1") % (camera_decoder: depay + avdec_h264 + BGR), over $(awk -v a="$t0" -v b="$t1" 'BEGIN{printf "%.1f", b-a}') s"
echo "sender CPU (ardusub_sim: render + x264enc): $(pct "$a0" "$a1") % of one core"
kill -TERM $cs; wait $cs || true
kill -TERM $as; wait $as || true
grep -h "decoder lag\|stopping:" "$log/cs.log" | sed 's/^.*\] //'
