#!/usr/bin/env bash
# A straight Mode-I crack on an isotropic mesh (issue 10 item 6): the square plate of
# mode1/plate.prm, meshed by Gmsh's Delaunay (Algorithm 5), with a 6 mm slit through
# its centre at 15 deg, under a uniaxial strain along the slit's normal. The load is
# symmetric about the slit's line, so LEFM's crack runs on along it (K_II = 0); the
# mesh adds a zigzag of edge directions, whose mean is zero when they are isotropic.
#  - the run prints the edge-direction figure of the breakable region, below the
#    threshold 0.15, and no anisotropy warning;
#  - the crack grows from both tips (>= 10 failed points on each side of the centre)
#    to at least 80 % of the way to the outline (10.35 mm from the centre along
#    15 deg): a direction of a few points would say nothing;
#  - the principal axis of the failed points' positions (crack_points.csv) is within
#    5 deg of 15 deg, and their centroid within 1 mm (2.5 edges) of the slit's line.
#    Independent zigzag alone would move the axis by ~ (h/2) / sqrt(sum r^2) ~ 0.2
#    deg (h = 0.4 mm, ~70 points at r = 3..10 mm), but a crack path wanders as a
#    whole: 10 Delaunay meshes of this plate and of an edge-notched one (h = 0.36 to
#    0.44 mm) gave errors up to 3 deg. On Frontal-Delaunay meshes of this plate the
#    crack is drawn to the nearest lattice line, 6-9 deg off (doc/model-notes.md):
#    5 deg lies between;
#  - the energy balance holds within 1 %.
# With a third argument 6 the same scene also runs on a Frontal-Delaunay mesh
# (Algorithm 6) and its numbers are printed beside, not checked: how far that
# mesh steers the crack is Gmsh's doing, measured in doc/model-notes.md.
# Usage: mode1_direction.sh SOLVER SCENE.prm [6]
set -u
solver="$1" scene="$2" compare="${3:-}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
bad=0
run() { # NAME ALGORITHM
  local name="$1" algorithm="$2"
  "$solver" run "$scene" --output "$work/$name" --set "Mesh/Geometry parameters = Algorithm = $algorithm" \
    > "$work/$name.log" 2>&1 || { echo "FAIL: run $name: $(cat "$work/$name.log")"; exit 1; }
  python3 - "$work/$name" "$name (Algorithm $algorithm)" "$work/$name.log" "$([ "$algorithm" = 5 ] && echo check)" <<'PY'
import csv, json, math, os, sys
out, name, log, check = sys.argv[1], sys.argv[2], open(sys.argv[3]).read(), sys.argv[4] == "check"
alpha, centre, reach = 15.0, (0.01, 0.01), 0.010 / math.cos(math.radians(15))
s = json.load(open(os.path.join(out, "summary.json")))
pts = [(float(r["x_m"]), float(r["y_m"])) for r in csv.DictReader(open(os.path.join(out, "crack_points.csv")))
       if float(r["failure_s"]) >= 0]
bad = 0
def report(what, ok, text):
    global bad
    print((("ok   " if ok else "FAIL ") if check else "     ") + name + " " + what + ": " + text)
    bad |= check and not ok
line = [l for l in log.splitlines() if l.startswith("edge directions inside breakable regions: ")]
figure = float(line[0].split("anisotropy ")[1].split()[0]) if line else float("nan")
warned = "the edge directions are anisotropic" in log
report("mesh", figure < 0.15 and not warned, f"edge-direction figure {figure:.3f} (threshold 0.15), warning: {'yes' if warned else 'no'}")
n = len(pts)
t = (math.cos(math.radians(alpha)), math.sin(math.radians(alpha)))
along = [(p[0] - centre[0]) * t[0] + (p[1] - centre[1]) * t[1] for p in pts]
sides = (sum(a < 0 for a in along), sum(a > 0 for a in along))
length = s["crack"]["final_length_m"]
report("length", min(sides) >= 10 and length >= 0.8 * reach,
       f"furthest tip {length * 1e3:.2f} mm from the centre (outline {reach * 1e3:.2f} mm), failed points {sides[0]} + {sides[1]}")
if n < 2:
    sys.exit(1 if check else 0)
mx = sum(p[0] for p in pts) / n; my = sum(p[1] for p in pts) / n
sxx = sum((p[0] - mx) ** 2 for p in pts); syy = sum((p[1] - my) ** 2 for p in pts)
sxy = sum((p[0] - mx) * (p[1] - my) for p in pts)
angle = 0.5 * math.degrees(math.atan2(2 * sxy, sxx - syy))   # principal axis, (-90, 90]
report("direction", abs(angle - alpha) < 5, f"principal axis of the failed points {angle:.2f} deg (slit {alpha:.0f} deg, tolerance 5)")
offset = -(mx - centre[0]) * t[1] + (my - centre[1]) * t[0]
report("offset", abs(offset) < 1e-3, f"centroid {offset * 1e3:+.3f} mm off the slit's line")
e = s["energy_balance_error_max"]
report("energy", e < 0.01, f"balance error max {e:.1e}")
sys.exit(bad)
PY
  [ $? = 0 ] || bad=1
}
run isotropic 5
[ "$compare" = 6 ] && run frontal 6
exit $bad
