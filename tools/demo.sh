#!/usr/bin/env bash
# The demo: the whole closed loop in simulation, as separate processes over DDS on loopback.
# Starts vehicle_io (sim), vision, control, haptic_console (simulated operator) and the
# recorder; runs the scenario once in MC and once in CC with the same simulated participant;
# stops every process cleanly; writes runs/<stamp>/ (runs/latest points to it) with the logs,
# the recording, summary.json and report.md with plots and the latency budget (latency.md,
# latency.json, figures/latency.png); prints the latency table and a summary table.
#   ./cohelm demo [--display] [--scenario NAME] [--participant N] [--seed S] [--out DIR] [--secure [SECDIR]]
#                 [--containers] [--backend sim|mavlink]
# --containers runs every service as its own container of docker/docker-compose.yml (podman,
# docker-compose; tools/containers_demo.sh), building the images first if needed.
# --backend mavlink flies the simulator through the real vehicle interfaces: ardusub_sim (the
# ArduSub stand-in) speaks MAVLink to vehicle_io --backend mavlink and streams its camera as
# H.264 RTP to camera_source, which feeds vision (README: "Running on a real vehicle").
# --secure runs every process with DDS Security: with the material in SECDIR (made by
# `./cohelm security init`) or, without SECDIR, with fresh material made in OUT/security.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BIN="${COHELM_BUILD_DIR:-$ROOT/build}/bin"
PY=/usr/bin/python3

scenario=u_path
participant=1
seed=1
display=()
out=""
modes="MC,CC"
secure=""
secdir=""
containers=""
backend=sim
while [ $# -gt 0 ]; do
  case "$1" in
    --display) display=(--display) ;;
    --scenario) scenario="$2"; shift ;;
    --participant) participant="$2"; shift ;;
    --seed) seed="$2"; shift ;;
    --out) out="$2"; shift ;;
    --modes) modes="$2"; shift ;;
    --secure)
      secure=1
      if [ $# -gt 1 ] && [ "${2#-}" = "$2" ]; then secdir="$2"; shift; fi ;;
    --containers) containers=1 ;;
    --backend) backend="$2"; shift
      [ "$backend" = sim ] || [ "$backend" = mavlink ] || { echo "demo: --backend sim or mavlink" >&2; exit 2; } ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    *) echo "demo: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done

if [ "$backend" = mavlink ] && [ -n "$secure" ]; then
  echo "demo: --secure with --backend mavlink is not supported (ardusub_sim's simulator bus has no identity)" >&2; exit 2
fi

export CYCLONEDDS_URI="${CYCLONEDDS_URI:-file://$ROOT/deploy/cyclonedds/loopback.xml}"
export COHELM_SOURCE_DIR="$ROOT"
# A domain of its own unless one is given, so a demo does not talk to another one.
export COHELM_DOMAIN="${COHELM_DOMAIN:-$((100 + $$ % 100))}"

if [ -z "$out" ]; then
  stamp="$(date -u +%Y%m%d-%H%M%S)"
  mkdir -p "$ROOT/runs"
  out="$ROOT/runs/$stamp"
  mkdir -p "$out"
  ln -sfn "$stamp" "$ROOT/runs/latest"
fi
mkdir -p "$out/logs"
if [ -n "$secure" ]; then
  if [ -z "$secdir" ]; then
    secdir="$out/security"
    "$ROOT/tools/security.sh" init "$secdir" --days 2 >"$out/logs/security.log" 2>&1 ||
      { echo "demo: could not make the security material:" >&2; cat "$out/logs/security.log" >&2; exit 1; }
  fi
  export COHELM_SECURITY_DIR="$(cd "$secdir" && pwd)"
  unset COHELM_SECURITY_ROLE
fi

declare -A pid
order=()
start() {
  local name="$1"; shift
  "$BIN/$name" "$@" >"$out/logs/$name.log" 2>&1 &
  pid[$name]=$!
  order+=("$name")
}

stop_all() {
  local rc=0 name
  for name in "${order[@]}"; do kill -TERM "${pid[$name]}" 2>/dev/null || true; done
  for name in "${order[@]}"; do
    local st=0
    wait "${pid[$name]}" || st=$?
    if [ "$st" -ne 0 ]; then
      echo "demo: $name exited with status $st (log: $out/logs/$name.log)" >&2
      tail -n 20 "$out/logs/$name.log" >&2 || true
      rc=1
    else
      echo "demo: $name stopped cleanly"
    fi
  done
  return $rc
}
trap 'stop_all >/dev/null 2>&1 || true; exit 130' INT TERM

wait_ready() {
  local name="$1" t=0
  until grep -qE '\] ready|^\[ardusub_sim\] [0-9.]+ ready' "$out/logs/$name.log" 2>/dev/null; do
    if ! kill -0 "${pid[$name]}" 2>/dev/null; then
      echo "demo: $name died during start-up:" >&2; tail -n 30 "$out/logs/$name.log" >&2; return 1
    fi
    sleep 0.2; t=$((t + 1))
    [ $t -lt 300 ] || { echo "demo: $name not ready within 60 s" >&2; return 1; }
  done
}

TRIAL=("$BIN/trial")
if [ -n "$containers" ] && [ "$backend" = mavlink ]; then
  echo "demo: --backend mavlink is not available with --containers yet (no ardusub_sim or camera_source container)" >&2
  exit 2
fi
# shellcheck source=tools/containers_demo.sh
[ -z "$containers" ] || source "$ROOT/tools/containers_demo.sh"

echo "demo: backend $backend, scenario $scenario, participant $participant, DDS domain $COHELM_DOMAIN, output $out${secure:+, DDS Security from $COHELM_SECURITY_DIR}"
if [ "$backend" = mavlink ]; then
  # The vehicle behind MAVLink and H.264 (ports of this demo's own, off BlueOS's 14550/5600
  # so that two demos or a real vehicle's link do not collide).
  mav_port=$((14600 + COHELM_DOMAIN % 100)); video_port=$((5700 + COHELM_DOMAIN % 100))
  echo "demo: backend mavlink: ardusub_sim -> MAVLink 127.0.0.1:$mav_port -> vehicle_io; H.264 RTP :$video_port -> camera_source"
  start ardusub_sim --gcs "127.0.0.1:$mav_port" --scenario "$scenario" --video-port "$video_port" --bus
  start vehicle_io --backend mavlink --set "sim.scenario=$scenario" --set mavlink.host=127.0.0.1 --set "mavlink.port=$mav_port"
  start camera_source --set "stream.port=$video_port" --set camera.calibration=ardusub_sim
else
  start vehicle_io --set "sim.scenario=$scenario"
fi
start vision
start control
start haptic_console --device sim "${display[@]}"
start recorder --out "$out/recording" --meta "backend=$backend" --meta "scenario=$scenario" --meta "participant=$participant" --meta "seed=$seed" \
  --meta-config "vehicle_io=$ROOT/deploy/config/vehicle_io.yaml" --meta-config "vision=$ROOT/deploy/config/vision.yaml" \
  --meta-config "control=$ROOT/deploy/config/control.yaml" \
  --meta-config "haptic_console=$ROOT/deploy/config/haptic_console.yaml"
for name in "${order[@]}"; do
  if ! wait_ready "$name"; then stop_all || true; exit 1; fi
done
echo "demo: all services ready; running the trials ($modes)"

trial_rc=0
"${TRIAL[@]}" live --modes "$modes" --participant "$participant" --seed "$seed" --scenario "$scenario" --out "$out" \
  2>&1 | tee "$out/logs/trial.log" || trial_rc=$?
services_rc=0
stop_all || services_rc=$?
[ "$trial_rc" -eq 0 ] || { echo "demo: the trial runner failed ($trial_rc)" >&2; exit 1; }
[ "$services_rc" -eq 0 ] || { echo "demo: a service did not stop cleanly" >&2; exit 1; }

if ! "$PY" "$ROOT/tools/analyze.py" "$out" >"$out/logs/analyze.log" 2>&1; then
  echo "demo: the report could not be made:" >&2; cat "$out/logs/analyze.log" >&2; exit 1
fi
# The latency budget from camera to thrusters (tools/latency.py), appended to the report.
if "$PY" "$ROOT/tools/latency.py" "$out" --plot "$out/figures/latency.png" --json "$out/latency.json" \
  >"$out/latency.md" 2>"$out/logs/latency.log"; then
  {
    printf '\n## Latency budget, camera to thrusters\n\n'
    printf 'Per hop from the recording (`./cohelm latency %s`), all stamps CLOCK_REALTIME on this machine.\n\n' "$out"
    tail -n +3 "$out/latency.md"
    printf '\n![latency per hop](figures/latency.png)\n'
  } >>"$out/report.md"
  tail -n +3 "$out/latency.md"
else
  echo "demo: the latency budget could not be made:" >&2; cat "$out/logs/latency.log" >&2; exit 1
fi
"$PY" "$ROOT/tools/analyze.py" "$out" --summary-only
echo "demo: report $out/report.md"
