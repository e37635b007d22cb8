#!/usr/bin/env bash
# A run's output opens in ParaView (pvbatch, no X server): see paraview_open.py.
# Usage: paraview_open.sh SOLVER SCENE.prm PVBATCH
set -euo pipefail
solver="$1" scene="$2" pvbatch="$3"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$solver" run "$scene" --output "$work/out" --quiet
"$pvbatch" "$(dirname "$0")/paraview_open.py" "$work/out" 2>&1 | grep -v '^\[\|^$'
exit "${PIPESTATUS[0]}"
