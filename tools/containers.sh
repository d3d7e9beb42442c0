#!/usr/bin/env bash
# cohelm's containers on this machine: Debian's podman (rootful, runc, the settings of
# docker/containers.conf), driven by Debian's docker-compose 1.29 through podman's Docker API
# (../shared/FIELD.md section 6). Executed or sourced (tools/demo.sh --containers, the tests).
#   tools/containers.sh image           make the images if needed; print the tag and sizes
#   tools/containers.sh compose ARGS..  docker-compose on docker/docker-compose.yml, with a
#                                       podman API service for the duration of the call
#   tools/containers.sh leftovers PROJ  list containers, pods, networks of a compose project
# Images: the base docker.io/library/debian:12 is debootstrap'ed from Debian's mirror when it
# is missing (no registry needed); localhost/cohelm:<git describe> is built from
# docker/Dockerfile and also tagged cohelm:src-<hash of the build context>, so that an
# unchanged tree is never rebuilt (and podman's layer cache keeps the package layers, keyed on
# docker/build-packages.txt and the runtime package list).
# Environment: COHELM_CONTAINERS_KEEP_API=1 keeps no API service (DOCKER_HOST given).
set -euo pipefail
CT_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
CT_COMPOSE_FILE="$CT_ROOT/docker/docker-compose.yml"
CT_BASE=docker.io/library/debian:12
CT_MIRROR="${COHELM_DEBIAN_MIRROR:-http://deb.debian.org/debian}"
export CONTAINERS_CONF="$CT_ROOT/docker/containers.conf"
# The files the image is made of: its build context (.dockerignore lets only these in) and the
# Dockerfile. The compose file and these scripts are not in it: editing them rebuilds nothing.
CT_CONTEXT=(CMakeLists.txt cmake common deploy idl services tools/CMakeLists.txt tools/topic
  docker/Dockerfile docker/build-packages.txt docker/runtime-packages.sh)

ct_die() { echo "containers: $*" >&2; exit 1; }
ct_log() { echo "containers: $*" >&2; }

# Fails naming the Debian package when a program is missing (./cohelm deps installs them).
ct_require() {
  local prog pkg
  for prog in podman:podman runc:runc docker-compose:docker-compose debootstrap:debootstrap; do
    pkg="${prog#*:}"; prog="${prog%%:*}"
    PATH="/usr/sbin:/usr/bin:/sbin:/bin:$PATH" command -v "$prog" >/dev/null 2>&1 ||
      ct_die "$prog not found: install the Debian package $pkg (./cohelm deps)"
  done
  [ "$(id -u)" -eq 0 ] || ct_die "needs root (rootful podman: host networking and runc on this machine's cgroups)"
}

ct_version() {
  git -C "$CT_ROOT" describe --tags --always --dirty 2>/dev/null || echo unknown
}

# sha256 of the build context: every file (tracked or new, not ignored) under CT_CONTEXT.
ct_context_hash() {
  (cd "$CT_ROOT" && git ls-files -co --exclude-standard -z -- "${CT_CONTEXT[@]}" | sort -z |
    xargs -0 sha256sum | sha256sum | cut -c1-16)
}

ct_base_image() {
  podman image exists "$CT_BASE" && return 0
  ct_log "no $CT_BASE here: making it with debootstrap from $CT_MIRROR (a few minutes)"
  local dir
  dir="$(mktemp -d /var/tmp/cohelm-rootfs.XXXXXX)"
  if ! debootstrap --variant=minbase bookworm "$dir" "$CT_MIRROR" >"$dir.log" 2>&1; then
    tail -n 20 "$dir.log" >&2; rm -rf "$dir" "$dir.log"; ct_die "debootstrap failed"
  fi
  # The suites of Debian's own image: the release, its updates and the security archive.
  rm -f "$dir/etc/apt/sources.list"
  cat >"$dir/etc/apt/sources.list.d/debian.sources" <<EOF
Types: deb
URIs: $CT_MIRROR
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: ${CT_MIRROR%/debian}/debian-security
Suites: bookworm-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
  rm -rf "$dir"/var/cache/apt/archives/*.deb "$dir"/var/lib/apt/lists/*
  tar -C "$dir" -c . | podman import --change 'CMD ["/bin/bash"]' - "$CT_BASE" >/dev/null
  rm -rf "$dir" "$dir.log"
}

# Sets COHELM_IMAGE to the app image of this tree, building it when no image of the same
# build context exists.
ct_image() {
  ct_require
  local hash version t0
  hash="$(ct_context_hash)"
  version="$(ct_version)"
  if ! podman image exists "localhost/cohelm:src-$hash"; then
    ct_base_image
    ct_log "building localhost/cohelm:$version (context $hash; log in ${COHELM_IMAGE_LOG:-the terminal})"
    t0=$SECONDS
    local log="${COHELM_IMAGE_LOG:-/dev/stderr}" cache
    # A persistent compiler cache for the build stage: the host's ccache directory (its own
    # entries rarely hit: the image's Debian packages can be newer than the host's; the image
    # builds' entries do), else one of ours.
    cache="$(ccache -k cache_dir 2>/dev/null || true)"
    [ -n "$cache" ] || cache=/var/tmp/cohelm-ccache
    mkdir -p "$cache"
    if ! podman build --network host --layers -f "$CT_ROOT/docker/Dockerfile" -v "$cache:/ccache" \
      --build-arg "JOBS=$(nproc)" --build-arg "VERSION=$version" \
      -t "localhost/cohelm:src-$hash" "$CT_ROOT" >>"$log" 2>&1; then
      [ "$log" = /dev/stderr ] || tail -n 30 "$log" >&2
      ct_die "the image build failed"
    fi
    ct_log "image built in $((SECONDS - t0)) s"
  fi
  podman tag "localhost/cohelm:src-$hash" "localhost/cohelm:$version" localhost/cohelm:latest
  export COHELM_IMAGE="localhost/cohelm:$version"
}

# podman's Docker API on a socket of this call; docker-compose talks to it (DOCKER_HOST).
CT_API_PID=""
CT_API_DIR=""
ct_api_start() {
  [ -z "$CT_API_PID" ] || return 0
  if [ -n "${COHELM_CONTAINERS_KEEP_API:-}" ] && [ -n "${DOCKER_HOST:-}" ]; then return 0; fi
  CT_API_DIR="$(mktemp -d /tmp/cohelm-podman-api.XXXXXX)"
  # In a session of its own: Ctrl-C in the terminal must not end it before the containers
  # are stopped through it (ct_api_stop ends it).
  setsid podman system service --time=0 "unix://$CT_API_DIR/podman.sock" >"$CT_API_DIR/service.log" 2>&1 &
  CT_API_PID=$!
  export DOCKER_HOST="unix://$CT_API_DIR/podman.sock"
  local i
  for i in $(seq 1 100); do
    [ -S "$CT_API_DIR/podman.sock" ] && return 0
    kill -0 "$CT_API_PID" 2>/dev/null || { cat "$CT_API_DIR/service.log" >&2; ct_die "podman system service died"; }
    sleep 0.1
  done
  ct_die "podman's API socket did not appear within 10 s"
}

ct_api_stop() {
  [ -n "$CT_API_PID" ] || return 0
  kill -TERM "$CT_API_PID" 2>/dev/null || true
  wait "$CT_API_PID" 2>/dev/null || true
  rm -rf "$CT_API_DIR"
  CT_API_PID=""
  CT_API_DIR=""
}

# docker-compose on the project's file; COHELM_PROJECT names the project (default: .env's).
ct_compose() {
  ct_api_start
  local p=()
  [ -z "${COHELM_PROJECT:-}" ] || p=(-p "$COHELM_PROJECT")
  docker-compose -f "$CT_COMPOSE_FILE" "${p[@]}" "$@"
}

# The container of SERVICE in project PROJ (empty when there is none).
ct_container() {
  podman ps -a -q --filter "label=com.docker.compose.project=$1" --filter "label=com.docker.compose.service=$2" | head -n 1
}

# What a compose project left behind: containers, pods and networks (nothing when clean).
ct_leftovers() {
  local proj="$1"
  podman ps -a --filter "label=com.docker.compose.project=$proj" --format 'container {{.Names}} {{.Status}}'
  podman pod ps --filter "label=com.docker.compose.project=$proj" --format 'pod {{.Name}}'
  podman network ls --filter "label=com.docker.compose.project=$proj" --format 'network {{.Name}}'
}

ct_main() {
  local verb="${1:-}"
  [ $# -gt 0 ] && shift
  case "$verb" in
    image)
      ct_image
      podman images --filter reference=localhost/cohelm --filter reference="$CT_BASE" \
        --format '{{.Repository}}:{{.Tag}} {{.Size}}'
      echo "$COHELM_IMAGE" ;;
    compose)
      ct_require
      trap ct_api_stop EXIT
      [ -n "${COHELM_IMAGE:-}" ] || ct_image >/dev/null
      ct_compose "$@" ;;
    leftovers) ct_leftovers "$@" ;;
    *) sed -n '2,16p' "${BASH_SOURCE[0]}" >&2; exit 2 ;;
  esac
}

if [ "${BASH_SOURCE[0]}" = "$0" ]; then ct_main "$@"; fi
