#!/usr/bin/env bash
# Does a replay of recording.mcap reproduce the live run? Replays the camera, vehicle state,
# scenario and operator input of a demo recording (from MCAP) into fresh vision and control
# processes, records what they publish, and compares with what the live run recorded:
# vision per frame (matched by frame_seq), control commands and status at matched times.
# tests/bench/recorder/replay_reproduces.sh RUN_DIR [BUILD_DIR]
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../../.." && pwd)"
run="$1"
BIN="${2:-$ROOT/build}/bin"
export CYCLONEDDS_URI="${CYCLONEDDS_URI:-file://$ROOT/deploy/cyclonedds/loopback.xml}"
export COHELM_DOMAIN="${COHELM_DOMAIN:-$((200 + $$ % 30))}"
out="$(mktemp -d /tmp/cohelm_replay_check.XXXXXX)"
pids=()
cleanup() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT
"$BIN/vision" >"$out/vision.log" 2>&1 & pids+=($!)
"$BIN/control" >"$out/control.log" 2>&1 & pids+=($!)
"$BIN/recorder" --out "$out/rec" --set record.camera_every_n=0 >"$out/recorder.log" 2>&1 & pids+=($!)
for log in vision control recorder; do
  for _ in $(seq 150); do grep -q "\] ready" "$out/$log.log" && break; sleep 0.2; done
done
"$BIN/recorder" --replay "$run/recording" --source mcap \
  --topics camera/image,vehicle/state,mission/path,operator/input >"$out/replay.log" 2>&1
sleep 1
cleanup
pids=()
/usr/bin/python3 - "$run/recording" "$out/rec" <<'PY'
import csv, sys, bisect, math
live, rep = sys.argv[1], sys.argv[2]
def rows(d, name):
    with open(f"{d}/{name}.csv") as f:
        return list(csv.DictReader(f))
# Vision: the same frame must give the same observation.
lv = {r["frame_seq"]: r for r in rows(live, "vision_path")}
rv = {r["frame_seq"]: r for r in rows(rep, "vision_path")}
common = sorted(set(lv) & set(rv), key=int)
worst = {k: 0.0 for k in ("e2_m", "e3_rad", "rho_1_m")}
valid_same = 0
for s in common:
    valid_same += lv[s]["valid"] == rv[s]["valid"]
    for k in worst:
        worst[k] = max(worst[k], abs(float(lv[s][k]) - float(rv[s][k])))
print(f"vision: {len(common)} frames in both (live {len(lv)}, replay {len(rv)}); valid equal in "
      f"{valid_same}; max |diff| e2 {worst['e2_m']:.2e} m, e3 {worst['e3_rad']:.2e} rad, rho {worst['rho_1_m']:.2e} 1/m")
# Control: align on the first camera frame each recording received, compare commands at the
# nearest time (control runs on its own clock, so samples are not one to one).
t0l = int(rows(live, "camera_image")[0]["recv_ns"])
t0r = int(rows(rep, "camera_image")[0]["recv_ns"])
def series(d, t0, name, field):
    rs = rows(d, name)
    return [(int(r["recv_ns"]) - t0) * 1e-9 for r in rs], [float(r[field]) for r in rs]
for name, field in (("control_command", "omega_rad_s"), ("control_command", "v_xi_m_s"), ("control_status", "e2_m")):
    tl, vl = series(live, t0l, name, field)
    tr, vr = series(rep, t0r, name, field)
    d2, n = 0.0, 0
    scale = max(abs(v) for v in vl) or 1.0
    for t, v in zip(tl, vl):
        i = bisect.bisect_left(tr, t)
        if i >= len(tr) or t < tr[0]:
            continue
        j = min((k for k in (i - 1, i) if 0 <= k < len(tr)), key=lambda k: abs(tr[k] - t))
        d2 += (vr[j] - v) ** 2
        n += 1
    print(f"control {name}.{field}: {n} samples compared, RMS diff {math.sqrt(d2 / max(n, 1)):.3g} "
          f"(live range +-{scale:.3g})")
PY
echo "replay outputs in $out"
