#!/usr/bin/env bash
# The Quick-start scene runs, writes its files, and shows a crack with a sound
# energy balance. Usage: default_scene.sh SOLVER SCENE.prm
set -euo pipefail
solver="$1" scene="$2"
out="$(mktemp -d)/run"
trap 'rm -rf "$(dirname "$out")"' EXIT
"$solver" run "$scene" --output "$out" --quiet
for f in used.prm time_series.csv summary.json bulk.pvd interfaces.pvd crack.png; do
  [ -s "$out/$f" ] || { echo "FAIL: $f missing"; exit 1; }
done
value() { grep -o "\"$1\": [^,}]*" "$out/summary.json" | head -1 | sed 's/.*: //'; }
error="$(value energy_balance_error_max)" broken="$(value broken)" total="$(value total)"
echo "energy balance error (max) $error, broken $broken of $total interface points"
# A crack across the 35 mm ligament breaks ~2 x 35/0.4 ~ 180 points at least, and
# a diffuse explosion would break thousands; the balance must hold within 1 %.
awk -v e="$error" -v b="$broken" 'BEGIN { exit !(e < 0.01 && b > 150 && b < 2000) }' ||
  { echo "FAIL: expected energy error < 1 % and 150 < broken < 2000"; exit 1; }
echo "1 passed, 0 failed"
