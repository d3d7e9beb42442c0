#!/usr/bin/env bash
# The mutation check (by hand, not in CI: see tests/mutation/README.md for how long it takes).
# Each mutation of tests/mutation/mutations.yaml is applied to a scratch copy of this
# checkout, the targets it names are built, its tests run; it must be caught.
#   tests/mutation/run.sh [--only ID[,ID..]] [--keep] [--scratch DIR]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
exec /usr/bin/python3 "$ROOT/tests/mutation/mutate.py" --root "$ROOT" "$@"
