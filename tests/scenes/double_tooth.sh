#!/usr/bin/env bash
# Long-sliding stress test (issue 3): the double-tooth joint of prm/double_tooth.prm
# sheared by 10 mm under 1 MPa. The run must complete (no NaN, no blow-up), the
# sheared side must have travelled 10 mm, no contact may sink deeper than 5 % of an
# edge, and the energy balance must close within 1 %.
# Usage: double_tooth.sh SOLVER SCENE.prm
set -euo pipefail
solver="$1" scene="$2"
out="$(mktemp -d)/run"
trap 'rm -rf "$(dirname "$out")"' EXIT
"$solver" run "$scene" --output "$out" --quiet
python3 - "$out/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
c = s["contact"]
shear = s["tools"]["pusher"]["final_displacement_x_m"]
checks = [
    ("status", s["status"] == "completed", s["status"]),
    ("pusher travel >= 10 mm", shear >= 0.00999, "%.4f mm" % (1e3 * shear)),
    ("penetration < 5 % of an edge", c["max_penetration_per_edge"] < 0.05, "%.2e" % c["max_penetration_per_edge"]),
    ("energy balance error (max) < 1 %", s["energy_balance_error_max"] < 0.01, "%.2e" % s["energy_balance_error_max"]),
]
print("double tooth: %d steps, broken %d of %d points, %d interface edges released, %d searches, "
      "friction work %.3g J, contact %.1f s of %.1f s" % (s["steps"], s["interfaces"]["broken"],
      s["interfaces"]["total"], c["released_interface_edges"], c["searches"], c["friction_work_J"],
      c["seconds"], s["wall_time_s"]))
failed = 0
for name, ok, value in checks:
    print(("ok   " if ok else "FAIL ") + name + ": " + value)
    failed += not ok
print("%d passed, %d failed" % (len(checks) - failed, failed))
sys.exit(1 if failed else 0)
PY
