# Sourced by the benchmarks: Cyclone's ddsperf ping/pong on loopback as a reference.
# ddsperf_rtt DOMAIN SECS TOPIC [SIZE] prints "MEDIAN_US P99_US": the round trip (twice
# what ddsperf reports, (t_now - t_sent) / 2 in its process_pong), median over its 1-s
# reports after the first (discovery, warm-up). Reliable, waitset. SIZE only for topic KS.
# Returns 1 (printing ddsperf's output on stderr) when it reported nothing.
ddsperf_rtt() {
  local domain="$1" secs="$2" topic="$3" size="${4:-}"
  local ping=(ping)
  [ -z "$size" ] || ping+=(size "$size")
  ddsperf -i "$domain" -D $((secs + 2)) -T "$topic" pong waitset >/dev/null 2>&1 &
  local pong=$!
  sleep 0.3
  local out per_sec
  out=$(ddsperf -i "$domain" -D "$secs" -T "$topic" "${ping[@]}" waitset 2>&1 || true)
  wait "$pong" 2>/dev/null || true
  per_sec=$(echo "$out" | awk '/ size [0-9]+ mean/ {m="";p=""; for(i=1;i<=NF;i++){if($i=="50%")m=$(i+1); if($i=="99%")p=$(i+1)}; gsub("us","",m); gsub("us","",p); print m, p}' | tail -n +2)
  if [ -z "$per_sec" ]; then
    echo "ddsperf produced no latency lines:" >&2
    echo "$out" >&2
    return 1
  fi
  local med p99
  med=$(echo "$per_sec" | awk '{print 2 * $1}' | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
  p99=$(echo "$per_sec" | awk '{print 2 * $2}' | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
  echo "$med $p99"
}
