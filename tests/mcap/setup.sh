#!/bin/bash
# Installs the pinned npm packages of tests/mcap (package-lock.json) into DEST/node_modules
# for the MCAP tests; does nothing when DEST already holds exactly that lockfile's install.
set -euo pipefail
src="$(cd "$(dirname "$0")" && pwd)"
dest="$1"
mkdir -p "$dest"
if [[ -f "$dest/node_modules/.installed-lock.json" ]] && cmp -s "$src/package-lock.json" "$dest/node_modules/.installed-lock.json"; then
  echo "npm packages of tests/mcap already installed in $dest"
  exit 0
fi
cp "$src/package.json" "$src/package-lock.json" "$dest/"
cd "$dest"
npm ci --no-audit --no-fund --loglevel=error
cp package-lock.json node_modules/.installed-lock.json
echo "installed the npm packages of tests/mcap into $dest"
