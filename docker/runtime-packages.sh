#!/bin/sh
# The Debian packages that own the shared libraries the given binaries load (ldd, then
# dpkg -S), one a line, sorted: what the runtime image installs. Run in the image's build
# stage (docker/Dockerfile); on the host it prints the same for build/bin.
#   docker/runtime-packages.sh BINARY...
set -eu
[ $# -gt 0 ] || { echo "usage: $0 BINARY..." >&2; exit 2; }
for bin in "$@"; do
  ldd "$bin" | awk '$2 == "=>" && $3 ~ /^\// { print $3 } $1 ~ /^\// { print $1 }'
done | sort -u | while read -r lib; do
  real="$(readlink -f "$lib")"
  # usrmerge: the package database may know the file under /lib or under /usr/lib
  for p in "$lib" "$real" "/usr$lib" "/usr$real" "${lib#/usr}" "${real#/usr}"; do
    if owner="$(dpkg -S "$p" 2>/dev/null)"; then
      echo "${owner%%:*}"
      continue 2
    fi
  done
  echo "runtime-packages: no Debian package owns $lib" >&2
  exit 1
done | sort -u
