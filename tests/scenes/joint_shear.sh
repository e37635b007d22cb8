#!/usr/bin/env bash
# Rock-joint direct shear (prm/joint_shear.prm, R5), CI-sized: the shipped scene on
# tests/scenes/data/joint_small.geo (2 mm tooth mesh, 15 mm halves; the contact
# penalty per node scaled to the 2 mm edges), sheared 3 mm at 100 mm/s under 0.39
# MPa. Before the tooth is crushed, the upper half rides up the 15 deg flank and
# the joint slides with its own friction, so (Patton's law):
#  - the shear stress on the plateau (1-2.9 mm of shear) is sigma_n tan(phi_j + i)
#    = 0.39 MPa x tan(35 + 15 deg) = 0.4648 MPa, within 3 % (the damped stick-slip of
#    a servo-held rigid body: the plateau's scatter is 1.5 %);
#  - the dilation rises at tan 15 deg = 0.268 per unit of shear, within 10 % (the
#    flank's elastic compression and the penalty's overlap lower it: 3 % here);
#  - the normal stress is held at 0.39 MPa within 1 % by the servo;
#  - the upper half does not pass into the lower (penetration < 5 % of an edge),
#    and the energy balance holds within 1 %.
# Usage: joint_shear.sh SOLVER SCENE.prm DATA_DIR
set -u
solver="$1" scene="$2" data="$3"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/data" && cp "$data/joint_small.geo" "$work/data/"
sed -e 's|../meshes/joint_shear.geo|data/joint_small.geo|' "$scene" > "$work/scene.prm"
"$solver" run "$work/scene.prm" --output "$work/out" --quiet \
  --set "Simulation/End time [s] = 0.042" --set "Simulation/Contact stiffness [N/m] = 5e8" \
  --set "Output/Field output interval [s] = 0" > "$work/log" 2>&1 || { echo "FAIL: run: $(cat "$work/log")"; exit 1; }
python3 - "$work/out" <<'PY'
import csv, json, math, os, sys
out = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(out, "time_series.csv"))))
s = json.load(open(os.path.join(out, "summary.json")))
sd = [float(r["shear_displacement_m"]) for r in rows]
tau = [float(r["shear_stress_Pa"]) for r in rows]
sn = [float(r["normal_stress_Pa"]) for r in rows]
dil = [float(r["dilation_m"]) for r in rows]
plateau = [i for i in range(len(rows)) if 1e-3 <= sd[i] <= 2.9e-3]
mean = sum(tau[i] for i in plateau) / len(plateau)
xs, ys = [sd[i] for i in plateau], [dil[i] for i in plateau]
mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
normal = sum(sn[i] for i in plateau) / len(plateau)
patton = 0.39e6 * math.tan(math.radians(35 + 15))
bad = 0
def check(name, ok, text):
    global bad
    print(("ok   " if ok else "FAIL ") + name + ": " + text)
    bad |= not ok
check("sheared", sd[-1] > 2.95e-3, f"{sd[-1] * 1e3:.2f} mm")
check("patton", abs(mean / patton - 1) < 0.03, f"plateau {mean / 1e6:.4f} MPa vs 0.39 tan 50 deg = {patton / 1e6:.4f} MPa ({100 * (mean / patton - 1):+.2f} %) over {len(plateau)} samples")
check("dilation", abs(slope / math.tan(math.radians(15)) - 1) < 0.10, f"dilation rate {slope:.4f} vs tan 15 deg = {math.tan(math.radians(15)):.4f}")
check("servo", abs(normal / 0.39e6 - 1) < 0.01, f"normal stress {normal / 1e6:.4f} MPa")
c = s["contact"]
check("penetration", c["max_penetration_per_edge"] < 0.05, f"{c['max_penetration_per_edge']:.1e} of an edge")
check("energy", s["energy_balance_error_max"] < 0.01, f"max {s['energy_balance_error_max']:.1e}")
check("plots", all(open(os.path.join(out, f), "rb").read(8) == b"\x89PNG\r\n\x1a\n" for f in ("shear_stress.png", "dilation.png")), "shear_stress.png, dilation.png")
sys.exit(bad)
PY
