# Sourced by tools/demo.sh --containers: the same demo with every service as its own container
# of docker/docker-compose.yml (profiles robot + surface on this one machine, host networking,
# loopback Cyclone config), the trial runner as a one-shot container of the same file. Replaces
# demo.sh's start and stop_all and sets its TRIAL command; wait_ready, the analysis and the
# report stay demo.sh's. The run folder is mounted into the containers at its own path, so
# every path in the arguments means the same inside and out.
# shellcheck shell=bash
# shellcheck source=tools/containers.sh
source "$ROOT/tools/containers.sh"
ct_require
[ ${#display[@]} -eq 0 ] || { echo "demo: --display is not available with --containers (no X server in the containers)" >&2; exit 2; }
[ -z "$secure" ] || { echo "demo: --secure is not available with --containers yet" >&2; exit 2; }

out="$(cd "$out" && pwd)"
export COHELM_IMAGE_LOG="$out/logs/image.log"
ct_image
export COHELM_PROJECT="${COHELM_PROJECT:-cohelmdemo$$}"
export COMPOSE_PROFILES=robot,surface
export COHELM_RUNS_DIR="$out"
export COHELM_DDS_CONFIG=loopback.xml
# The services run as the image's user cohelm (uid 10001): they write into the run folder.
ct_owner="$(stat -c %u:%g "$out")"
chown 10001:10001 "$out"
echo "demo: containers from $COHELM_IMAGE, compose project $COHELM_PROJECT"

# start NAME ARGS..: the service's container, with ARGS as COHELM_<NAME>_ARGS (paths into
# this checkout's deploy/ become the image's /opt/cohelm/deploy); pid[NAME] follows its log.
start() {
  local name="$1" a args=() cid
  shift
  for a in "$@"; do
    case "$a" in *[[:space:]]*) echo "demo: an argument with spaces cannot go into a container: $a" >&2; return 1 ;; esac
    args+=("${a//"$ROOT"\/deploy\//\/opt\/cohelm\/deploy\/}")
  done
  export "COHELM_${name^^}_ARGS=${args[*]}"
  ct_compose up -d --no-deps --no-build "$name" >>"$out/logs/compose.log" 2>&1 ||
    { echo "demo: could not start the container of $name:" >&2; tail -n 20 "$out/logs/compose.log" >&2; return 1; }
  cid="$(ct_container "$COHELM_PROJECT" "$name")"
  podman logs -f "$cid" >"$out/logs/$name.log" 2>&1 &
  pid[$name]=$!
  order+=("$name")
}

ct_stopped=""
stop_all() {
  [ -z "$ct_stopped" ] || return 0
  ct_stopped=1
  local rc=0 name cid st
  ct_compose stop -t 5 >>"$out/logs/compose.log" 2>&1 || rc=1
  for name in "${order[@]}"; do
    cid="$(ct_container "$COHELM_PROJECT" "$name")"
    st="$(podman inspect -f '{{.State.ExitCode}}' "$cid" 2>/dev/null || echo gone)"
    wait "${pid[$name]}" 2>/dev/null || true
    if [ "$st" != 0 ]; then
      echo "demo: $name's container exited with status $st (log: $out/logs/$name.log)" >&2
      tail -n 20 "$out/logs/$name.log" >&2 || true
      rc=1
    else
      echo "demo: $name stopped cleanly"
    fi
  done
  ct_compose down --remove-orphans >>"$out/logs/compose.log" 2>&1 || rc=1
  ct_api_stop
  local left
  left="$(ct_leftovers "$COHELM_PROJECT")"
  [ -z "$left" ] || { echo "demo: left behind by compose: $left" >&2; rc=1; }
  chown -R "$ct_owner" "$out"
  return $rc
}
# Whatever ends the demo (a failure under set -e, Ctrl-C), the containers go.
trap 'stop_all >/dev/null 2>&1 || true' EXIT

TRIAL=(ct_compose run --rm --no-deps -T trial)
