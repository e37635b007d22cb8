#!/usr/bin/env bash
# Sliding under compression across a pre-cracked joint (tests/scenes/sliding_joint.prm,
# issue 9): the joint's faces are handed from the law to contact while pressed
# together, and the upper block must go on riding on the lower one:
#  - after 5 mm of slip (2.5 edges) its cap has sunk by less than 1 % of an edge
#    since sliding began (a lost contact lets it sink by the block's whole height);
#  - the force that pulls it is Coulomb's, 600 N x tan 30 deg = 346.4 N, within 3 %
#    over the last half of the slip (the damped dynamics of a 1 m/s pull: ~1 %);
#  - faces were handed over (released edges > 0), penetration stays below 1 % of an
#    edge and the energy balance within 1e-3.
# Usage: sliding_joint.sh SOLVER SCENE.prm
set -u
solver="$1" scene="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp -r "$(dirname "$scene")/data" "$work/"
cp "$scene" "$work/scene.prm"
"$solver" run "$work/scene.prm" --output "$work/out" --quiet > "$work/log" 2>&1 || { echo "FAIL: run: $(cat "$work/log")"; exit 1; }
python3 - "$work/out" <<'PY'
import csv, json, math, os, sys
out = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(out, "time_series.csv"))))
s = json.load(open(os.path.join(out, "summary.json")))
x = [float(r["disp_x_m[cap]"]) for r in rows]
y = [float(r["disp_y_m[cap]"]) for r in rows]
fx = [float(r["force_x_N[cap]"]) for r in rows]
start = next(i for i, v in enumerate(x) if v > 1e-6)
edge = 2e-3
bad = 0
def check(name, ok, text):
    global bad
    print(("ok   " if ok else "FAIL ") + name + ": " + text)
    bad |= not ok
sink = y[-1] - y[start]
check("slip", x[-1] > 4.9e-3, f"{x[-1] * 1e3:.3f} mm")
check("rides", abs(sink) < 0.01 * edge, f"cap moved {sink * 1e6:+.3f} um in y while sliding (1 % of an edge: {0.01 * edge * 1e6:.0f} um)")
late = [f for f, v in zip(fx, x) if v > 0.5 * x[-1]]
mean = sum(late) / len(late)
coulomb = 600 * math.tan(math.radians(30))
check("coulomb", abs(mean / coulomb - 1) < 0.03, f"pull {mean:.1f} N vs 600 N tan 30 = {coulomb:.1f} N ({100 * (mean / coulomb - 1):+.2f} %)")
c = s["contact"]
check("handed_over", c["released_interface_edges"] > 0, f"{c['released_interface_edges']} joint edges released to contact")
check("penetration", c["max_penetration_per_edge"] < 0.01, f"{c['max_penetration_per_edge']:.1e} of an edge")
check("energy", s["energy_balance_error_max"] < 1e-3, f"max {s['energy_balance_error_max']:.1e}")
sys.exit(bad)
PY
