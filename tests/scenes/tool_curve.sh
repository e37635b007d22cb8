#!/usr/bin/env bash
# A tool given as a Gmsh physical curve (tool_curve.prm): the outline is taken from
# the mesh, the run completes, the platen travels the prescribed 5 um, pushes the
# block down, and its time-series columns and outline frames (tools.pvd) are there.
# Usage: tool_curve.sh SOLVER
set -euo pipefail
solver="$1"
here="$(cd "$(dirname "$0")" && pwd)"
out="$(mktemp -d)/run"
trap 'rm -rf "$(dirname "$out")"' EXIT
"$solver" run "$here/tool_curve.prm" --output "$out" --quiet
head -1 "$out/time_series.csv" | grep -q 'tool_work_J\[platen\]' || { echo "FAIL: no tool columns"; exit 1; }
# The platen's outline is in the field output, one frame per bulk frame.
frames="$(grep -c '<DataSet' "$out/tools.pvd")"
[ "$frames" -eq "$(grep -c '<DataSet' "$out/bulk.pvd")" ] && [ "$frames" -gt 1 ] ||
  { echo "FAIL: tools.pvd has $frames frames"; exit 1; }
echo "ok   tools.pvd: $frames frames"
python3 - "$out/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
t = s["tools"]["platen"]
checks = [
    ("status", s["status"] == "completed", s["status"]),
    ("platen travel 5 um", abs(t["final_displacement_y_m"] + 5e-6) < 5e-9, "%.6e m" % t["final_displacement_y_m"]),
    ("pushes the block down", t["final_force_y_N"] < 0, "%.4g N" % t["final_force_y_N"]),
    ("its work is positive", t["work_J"] > 0, "%.4g J" % t["work_J"]),
    ("energy balance at the end < 1 %", s["energy_balance_error"] < 0.01, "%.2e" % s["energy_balance_error"]),
]
failed = 0
for name, ok, value in checks:
    print(("ok   " if ok else "FAIL ") + name + ": " + value)
    failed += not ok
print("%d passed, %d failed" % (len(checks) - failed, failed))
sys.exit(1 if failed else 0)
PY
