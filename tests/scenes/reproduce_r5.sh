#!/usr/bin/env bash
# `cfm reproduce R5 --quick` end to end on CI-sized joints: the shipped
# prm/joint_shear.prm on the 2 mm tooth meshes of tests/scenes/data (joint A:
# joint_small.geo; joint AB: meshes/joint_shear_AB.geo with the same sizes), the
# contact penalty per node scaled to the 2 mm edges, 1.9 mm of shear. Checks:
#  - the four runs complete and every judged row passes (exit 0): joint A at 0.39
#    MPa slides on Patton's sigma_n tan(35 + 15 deg) within 3 % with dilation
#    tan 15 deg within 10 %, penetration < 5 % of an edge, energy within 1 %;
#  - joint AB peaks below Patton for its 30 deg flank (0.836 MPa at 0.39 MPa): its
#    30 deg tooth breaks before the joint slides on it (the thesis: "the 30 deg
#    tooth breaks and subsequently the 15 deg one is mobilized");
#  - the curves are drawn (shear_stress_*.png, dilation_*.png);
#  - started again, it runs nothing and writes the same report.
# Usage: reproduce_r5.sh SOLVER PRM_DIR DATA_DIR
set -u
solver="$1" prm="$2" data="$3"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/prm" "$work/meshes"
sed -e 's|Contact stiffness \[N/m\]      = 2.5e8|Contact stiffness [N/m]      = 5e8|' "$prm/joint_shear.prm" > "$work/prm/joint_shear.prm"
grep -q "= 5e8" "$work/prm/joint_shear.prm" || { echo "FAIL: the scene's contact stiffness line changed"; exit 1; }
cp "$data/joint_small.geo" "$work/meshes/joint_shear.geo"
sed -e 's/^L = 100; H = 40; band = 2;/L = 100; H = 15; band = 2;/' -e 's/^tooth_size = 1; /tooth_size = 2; /' \
  -e 's/^size = 4; /size = 6; /' "$prm/../meshes/joint_shear_AB.geo" > "$work/meshes/joint_shear_AB.geo"
for line in '^L = 100; H = 15;' '^tooth_size = 2;' '^size = 6;'; do
  grep -q "$line" "$work/meshes/joint_shear_AB.geo" || { echo "FAIL: the AB mesh's size lines changed ($line)"; exit 1; }
done
"$solver" reproduce R5 --quick --output "$work/out" --prm-dir "$work/prm" > "$work/log" 2>&1
code=$?
[ $code = 0 ] || { echo "FAIL: reproduce R5 exit $code"; cat "$work/log"; exit 1; }
cp "$work/out/report.json" "$work/first.json"
"$solver" reproduce R5 --quick --output "$work/out" --prm-dir "$work/prm" > "$work/log2" 2>&1 ||
  { echo "FAIL: second start"; cat "$work/log2"; exit 1; }
python3 - "$work" <<'PY'
import json, os, sys
work = sys.argv[1]
out = os.path.join(work, "out")
failed = 0
def check(ok, what):
    global failed
    print(("ok   " if ok else "FAIL ") + what)
    failed += not ok
r = json.load(open(os.path.join(out, "report.json")))
rows = {x["quantity"]: x for x in r["rows"]}
check(r["all_pass"], "every judged row passes")
p = rows.get("joint A, 0.39 MPa: Patton plateau tau [MPa]")
check(p is not None and p["pass"] is True, "joint A slides on Patton's line: %s" % (p and p["cfm"]))
ab = rows.get("joint AB, 0.39 MPa: peak tau / sigma_n tan(phi_j + i)")
check(ab is not None and ab["cfm"] < 0.95, "joint AB peaks below Patton for 30 deg: %s" % (ab and ab["cfm"]))
for f in ["shear_stress_0.39MPa.png", "shear_stress_1.47MPa.png", "dilation_0.39MPa.png", "dilation_1.47MPa.png"]:
    check(os.path.getsize(os.path.join(out, f)) > 1000, f)
log2 = open(os.path.join(work, "log2")).read()
check("done before, kept" in log2 and "done in" not in log2, "a second start runs nothing")
check(json.load(open(os.path.join(work, "first.json")))["rows"] == r["rows"], "and writes the same report")
sys.exit(1 if failed else 0)
PY
