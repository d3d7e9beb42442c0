#!/usr/bin/env bash
# The paper's study: 16 simulated participants, MC and CC each, crossover with
# counterbalanced order, vision in the loop, in lockstep (no DDS); then the statistics
# and the report.   ./cohelm experiment [--participants N] [--seed S] [--out DIR] [--set k=v ...]
# ./cohelm experiment --conditions FILE [--out DIR] [--participants N]: per condition of a grid.
# With --live --participants FILE: the same design with people at a real joystick.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BIN="${COHELM_BUILD_DIR:-$ROOT/build}/bin"
export COHELM_SOURCE_DIR="$ROOT"
out=""
args=()
live=0
# --conditions FILE: the crossover per condition of a YAML grid (tools/conditions.py, issue 15).
for a in "$@"; do
  if [ "$a" = "--conditions" ]; then exec /usr/bin/python3 "$ROOT/tools/conditions.py" "$@"; fi
done
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="$2"; shift ;;
    --live) live=1 ;;
    *) args+=("$1") ;;
  esac
  shift
done
if [ -z "$out" ]; then
  stamp="$(date -u +%Y%m%d-%H%M%S)"
  out="$ROOT/runs/experiment-$stamp"
  mkdir -p "$ROOT/runs"
  ln -sfn "experiment-$stamp" "$ROOT/runs/latest"
fi
if [ "$live" -eq 1 ]; then
  exec /usr/bin/python3 "$ROOT/tools/live_study.py" --out "$out" "${args[@]}"
fi
"$BIN/trial" experiment --out "$out" "${args[@]}"
/usr/bin/python3 "$ROOT/tools/analyze.py" "$out"
/usr/bin/python3 "$ROOT/tools/analyze.py" "$out" --summary-only
echo "experiment: report $out/report.md"
