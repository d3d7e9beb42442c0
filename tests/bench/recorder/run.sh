#!/usr/bin/env bash
# Recorder cost for the demo, MCAP against CSV+JPEG in the same run (same samples, same
# process): disk rate of each format, and the recording thread's CPU split by format (from
# the thread CPU clock around each path, stored by the recorder in meta.json "cost").
# tests/bench/recorder/run.sh [RUN_DIR]: a finished demo run (default: runs a fresh
# ./cohelm demo --modes CC into a temporary folder).
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../../.." && pwd)"
run="${1:-}"
if [ -z "$run" ]; then
  run="$(mktemp -d /tmp/cohelm_bench_recorder.XXXXXX)"
  "$ROOT/cohelm" demo --modes CC --out "$run" >/dev/null
fi
/usr/bin/python3 - "$run/recording" <<'PY'
import json, os, sys
d = sys.argv[1]
m = json.load(open(os.path.join(d, "meta.json")))
dur = (m["stopped_unix_ns"] - m["started_unix_ns"]) * 1e-9
c = m["cost"]
csv_files = 0
for root, _, files in os.walk(d):
    for f in files:
        if f.endswith(".csv") or root.endswith("camera_image"):
            csv_files += os.path.getsize(os.path.join(root, f))
mcap = os.path.getsize(os.path.join(d, "recording.mcap"))
print(f"recording {dur:.1f} s, {m['mcap']['messages']} messages, {m['mcap']['chunks']} chunks")
print(f"disk: CSV+JPEG {csv_files / dur / 1e6:.3f} MB/s ({csv_files / 1e6:.1f} MB), "
      f"MCAP {mcap / dur / 1e6:.3f} MB/s ({mcap / 1e6:.1f} MB): ratio MCAP/CSV+JPEG {mcap / csv_files:.2f}")
print(f"CPU (recording thread): CSV+JPEG {c['csv_jpeg_cpu_s'] / dur * 100:.2f} %, "
      f"MCAP {c['mcap_cpu_s'] / dur * 100:.2f} % of one core: ratio {c['mcap_cpu_s'] / c['csv_jpeg_cpu_s']:.2f}")
print(f"CPU (whole recorder process, both formats + DDS): {c['process_cpu_s'] / dur * 100:.1f} % of one core")
PY
