#!/usr/bin/env bash
# Installs the pinned node-mavlink (package.json + package-lock.json here) into DEST
# (the build tree), once: a second run with the same lock file does nothing, so the tests
# run offline after the first install. npm ci uses ~/.npm's cache before the registry.
#   npm_setup.sh DEST
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
dest="${1:?usage: npm_setup.sh DEST}"
command -v node >/dev/null || { echo "node not found: install the Debian packages nodejs and npm (deploy/debian-packages.txt)"; exit 1; }
command -v npm >/dev/null || { echo "npm not found: install the Debian package npm (deploy/debian-packages.txt)"; exit 1; }
mkdir -p "$dest"
if [[ -f "$dest/node_modules/.cohelm-lock" ]] && cmp -s "$here/package-lock.json" "$dest/node_modules/.cohelm-lock"; then
  echo "node-mavlink already installed in $dest"
  exit 0
fi
cp "$here/package.json" "$here/package-lock.json" "$dest/"
cd "$dest"
if ! npm ci --prefer-offline --no-audit --no-fund --loglevel=error; then
  echo "npm ci failed in $dest: the npm registry is unreachable and ~/.npm has no copy of the locked packages"
  exit 1
fi
cp "$here/package-lock.json" "$dest/node_modules/.cohelm-lock"
echo "installed $(node -e 'console.log(require("node-mavlink/package.json").version)' 2>/dev/null || echo node-mavlink) into $dest"
