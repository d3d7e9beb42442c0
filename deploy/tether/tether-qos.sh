#!/usr/bin/env bash
# Shapes this machine's egress onto the tether to RATE and gives cohelm's small user-data
# packets (commands, state, camera feedback) priority over everything else (DDS
# discovery, the camera's large IP-fragmented frames, MAVLink, RTP video). Run it on both the
# robot's companion computer and the surface machine, with RATE a little below what the tether
# really carries (measure it: iperf3 over the Fathom-X), so that the queue forms here, where
# it is ordered, and not in the modem, where it is not.
#
#   deploy/tether/tether-qos.sh IF RATE_KBIT [QUEUE_MS]   shape IF to RATE_KBIT kbit/s
#   deploy/tether/tether-qos.sh IF off                    remove it
#
# Why: with unicast discovery over the tether (robot.xml / surface.xml), every participant
# sends its SPDP to every possible participant index on the peer (MaxAutoParticipantIndex, 20):
# bursts of about 8 KB every few seconds, 70 ms of a 1 Mbit/s link, and a command queued
# behind one waits that long. Measured with tests/field/tether.py at 1 Mbit/s: commands p99
# 40-62 ms, max 80 ms behind a plain FIFO shaper; see services/vehicle_io/README.md for the
# figures with this script.
#
# Classification (tc u32 on the IP header, no DSCP needed: Cyclone DDS 0.10 does not mark
# packets): a UDP datagram that is not fragmented (MF clear, offset 0) and goes to an odd port
# is high priority. With DDS's default port mapping (7400 + 250 * domain + 10/11 + 2 * index)
# user-data unicast ports are odd and discovery (metatraffic) ports even; the camera's frames
# are fragmented, so all of their IP fragments go to the low band. Each band drops from its
# tail beyond QUEUE_MS of the rate (default 50 ms), so an overfull camera stream shows up as
# loss at the receiver (camera/feedback), which is what the video budget adapts to.
set -euo pipefail
if [ $# -lt 2 ]; then
  sed -n '2,12p' "$0" >&2
  exit 2
fi
dev="$1"
if [ "$2" = off ]; then
  tc qdisc del dev "$dev" root 2>/dev/null || true
  exit 0
fi
rate="$2"
queue_ms="${3:-50}"
case "$rate$queue_ms" in
  *[!0-9]*)
    echo "tether-qos: RATE_KBIT and QUEUE_MS must be whole numbers (got '$rate', '$queue_ms')" >&2
    exit 2
    ;;
esac
if [ "$rate" -lt 64 ] || [ "$queue_ms" -lt 5 ]; then
  echo "tether-qos: RATE_KBIT >= 64 and QUEUE_MS >= 5 (got $rate, $queue_ms)" >&2
  exit 2
fi
limit=$((rate * 1000 / 8 * queue_ms / 1000 + 4000))  # bytes: QUEUE_MS of the rate plus the bucket
tc qdisc del dev "$dev" root 2>/dev/null || true
# htb (Debian's kernels here have htb and tbf, not prio): one class at the rate; under it the
# high band with all of the rate guaranteed and the low band with a token 8 kbit/s that may
# borrow whatever the high band leaves. Small buckets (4 KB): a burst is short.
hi=$((rate - 8))
tc qdisc add dev "$dev" root handle 1: htb default 20
tc class add dev "$dev" parent 1: classid 1:1 htb rate "${rate}kbit" ceil "${rate}kbit" burst 4k cburst 4k
tc class add dev "$dev" parent 1:1 classid 1:10 htb rate "${hi}kbit" ceil "${rate}kbit" burst 4k cburst 4k prio 0 quantum 1514
tc class add dev "$dev" parent 1:1 classid 1:20 htb rate 8kbit ceil "${rate}kbit" burst 4k cburst 4k prio 1 quantum 1514
tc qdisc add dev "$dev" parent 1:10 handle 10: bfifo limit "$limit"
tc qdisc add dev "$dev" parent 1:20 handle 20: bfifo limit "$limit"
tc filter add dev "$dev" parent 1: protocol ip prio 1 u32 \
  match ip protocol 17 0xff match u16 0 0x3fff at 6 match ip dport 1 0x0001 flowid 1:10
